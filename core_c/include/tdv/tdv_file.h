/*
 * tdv_file.h -- files replaced atomically: written under a temporary name
 * in the same folder, then renamed over the target, so that a reader (or a
 * run resumed after a kill) sees the old file whole or the new one whole,
 * never a truncated one.  final.mesh, checkpoints, a run's status and a
 * sweep's summary are written this way.
 */
#ifndef TDV_FILE_H
#define TDV_FILE_H

#include <stdio.h>

#include "tdv_status.h"

#define TDV_FILE_PATH_MAX 1024

/** A file being written: fp is open on tmp until commit or discard. */
typedef struct tdv_file_atomic {
  FILE *fp;
  char path[TDV_FILE_PATH_MAX];     /* the target */
  char tmp[TDV_FILE_PATH_MAX + 32]; /* "<path>.tmp<pid>", same folder */
} tdv_file_atomic;

/** Open a temporary file beside path for writing (permissions 0666 less
 *  the umask).  TDV_EINVAL for a NULL or too long path, TDV_EIO naming the
 *  file when it cannot be created; af->fp is NULL then. */
tdv_status tdv_file_atomic_open(tdv_file_atomic *af, const char *path, tdv_err *err);

/** Flush, sync and close the temporary file and rename it over the
 *  target.  On failure (TDV_EIO naming the file: a write error earlier on
 *  af->fp, a full disk, a failed rename) the temporary is removed and the
 *  target keeps its old contents.  af->fp is NULL afterwards. */
tdv_status tdv_file_atomic_commit(tdv_file_atomic *af, tdv_err *err);

/** Close and remove the temporary file, leaving the target as it was;
 *  no-op when af->fp is NULL. */
void tdv_file_atomic_discard(tdv_file_atomic *af);

#endif /* TDV_FILE_H */
