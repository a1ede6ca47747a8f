/*
 * tdv_checkpoint.h -- the checkpoint file: named blocks of memory, written
 * whole and atomically, read back strictly.  A stopped run writes every
 * piece of its state as one block each (tdv_sim.h lists them), and a
 * resumed run reads them back into the same places, so it continues with
 * the very bits it stopped with.
 *
 * Format version 1: text lines framing raw bytes, so `head` shows what a
 * checkpoint holds:
 *
 *   tdv checkpoint 1                 the format version
 *   revision <git revision>          the build that wrote it
 *   items <n>
 *   <name> <bytes>\n<bytes raw bytes>\n       n times
 *   checksum <16 hex digits>         FNV-1a 64 of every byte before this line
 *
 * The blocks are the memory of this build on this machine (byte order,
 * struct layout): a checkpoint is for resuming with the same tdv, not an
 * exchange format (final.mesh is that).  Names are 1..63 characters
 * without blanks.
 */
#ifndef TDV_CHECKPOINT_H
#define TDV_CHECKPOINT_H

#include <stddef.h>

#include "tdv_status.h"

#define TDV_CHECKPOINT_VERSION 1

/** One block: bytes bytes at data, saved under name. */
typedef struct tdv_checkpoint_item {
  const char *name;
  void *data;
  size_t bytes;
} tdv_checkpoint_item;

/** Write items[n] to path, replaced atomically (tdv_file.h), with revision
 *  (one line) in the header.  TDV_EINVAL (NULL, a bad name or revision),
 *  TDV_EIO naming the file; on failure path keeps its old contents. */
tdv_status tdv_checkpoint_write(const char *path, const char *revision,
                                const tdv_checkpoint_item *items, size_t n,
                                tdv_err *err);

/** A checkpoint read into memory. */
typedef struct tdv_checkpoint tdv_checkpoint;

/** Read and verify path: the version line, the structure, the checksum.
 *  NULL on failure with TDV_EIO (cannot read) or TDV_EPARSE ("checkpoint
 *  <path>: what is wrong": truncated, corrupted, another version),
 *  TDV_ENOMEM. */
tdv_checkpoint *tdv_checkpoint_open(const char *path, tdv_err *err);

/** Free; NULL is a no-op. */
void tdv_checkpoint_close(tdv_checkpoint *c);

/** The revision line of the build that wrote c. */
const char *tdv_checkpoint_revision(const tdv_checkpoint *c);

/** The block named name: its bytes (valid until close) and *bytes, or
 *  NULL when c has none. */
const void *tdv_checkpoint_find(const tdv_checkpoint *c, const char *name, size_t *bytes);

/** Copy the blocks of c into items[n]: c must hold exactly these names, in
 *  this order, each of exactly the item's size.  TDV_EPARSE naming the
 *  first item that is missing, extra or of another size (a checkpoint of
 *  another scene or build); the items are then partly written. */
tdv_status tdv_checkpoint_fill(const tdv_checkpoint *c, const tdv_checkpoint_item *items,
                               size_t n, tdv_err *err);

#endif /* TDV_CHECKPOINT_H */
