/*
 * file.c -- files replaced atomically (tdv_file.h): a temporary file in
 * the target's folder, synced, then renamed over the target (rename(2) is
 * atomic within one file system, and the same folder is one).
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "internal.h"
#include "tdv/tdv_file.h"

tdv_status tdv_file_atomic_open(tdv_file_atomic *af, const char *path, tdv_err *err) {
  int fd;
  if (!af) return TDV_FAIL(err, TDV_EINVAL, "file: NULL argument");
  af->fp = NULL;
  if (!path || strlen(path) >= sizeof af->path)
    return TDV_FAIL(err, TDV_EINVAL, "file: path NULL or longer than %d bytes",
                    (int)sizeof af->path - 1);
  memcpy(af->path, path, strlen(path) + 1);
  /* The process id keeps two writers of one target apart; a temporary left
     by a killed process of the same id is simply overwritten. */
  snprintf(af->tmp, sizeof af->tmp, "%s.tmp%ld", path, (long)getpid());
  fd = open(af->tmp, O_WRONLY | O_CREAT | O_TRUNC, 0666);
  if (fd < 0 || !(af->fp = fdopen(fd, "w"))) {
    int e = errno;
    if (fd >= 0) close(fd);
    return TDV_FAIL(err, TDV_EIO, "file %.200s: cannot create: %s", af->tmp, strerror(e));
  }
  return TDV_OK;
}

tdv_status tdv_file_atomic_commit(tdv_file_atomic *af, tdv_err *err) {
  int bad;
  if (!af || !af->fp) return TDV_FAIL(err, TDV_EINVAL, "file: commit of a file not open");
  bad = fflush(af->fp) != 0 || ferror(af->fp) || fsync(fileno(af->fp)) != 0;
  bad |= fclose(af->fp) != 0;
  af->fp = NULL;
  if (!bad && rename(af->tmp, af->path) == 0) return TDV_OK;
  {
    int e = errno;
    remove(af->tmp);
    return TDV_FAIL(err, TDV_EIO, "file %.200s: cannot write: %s", af->path, strerror(e));
  }
}

void tdv_file_atomic_discard(tdv_file_atomic *af) {
  if (!af || !af->fp) return;
  fclose(af->fp);
  af->fp = NULL;
  remove(af->tmp);
}
