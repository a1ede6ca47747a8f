/*
 * checkpoint.c -- the checkpoint file (tdv_checkpoint.h): blocks framed by
 * text lines, a checksum over everything before it, written atomically.
 * Reading loads the whole file, checks the checksum first, then indexes
 * the blocks in place.
 */
#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "tdv/tdv_checkpoint.h"
#include "tdv/tdv_file.h"

/* Longest item name: longer than any name of the state, short enough for
 * one message. */
#define NAME_MAX_CHARS 63

/* FNV-1a, 64 bits: a checksum against truncation and stray writes (not
 * against an adversary), one multiplication a byte. */
#define FNV_OFFSET UINT64_C(0xcbf29ce484222325)
#define FNV_PRIME UINT64_C(0x100000001b3)

static uint64_t fnv1a(uint64_t h, const void *data, size_t n) {
  const unsigned char *p = data;
  for (size_t i = 0; i < n; i++) h = (h ^ p[i]) * FNV_PRIME;
  return h;
}

static int good_name(const char *s) {
  size_t n = s ? strlen(s) : 0;
  if (n == 0 || n > NAME_MAX_CHARS) return 0;
  for (size_t i = 0; i < n; i++)
    if (s[i] <= ' ' || s[i] > '~') return 0;
  return 1;
}

/* fwrite that also folds the bytes into the checksum. */
static int put(FILE *fp, uint64_t *h, const void *data, size_t n) {
  *h = fnv1a(*h, data, n);
  return fwrite(data, 1, n, fp) == n;
}

static int put_line(FILE *fp, uint64_t *h, const char *fmt, const char *s, size_t v) {
  char line[NAME_MAX_CHARS + 64];
  int len = snprintf(line, sizeof line, fmt, s, v);
  return len > 0 && (size_t)len < sizeof line && put(fp, h, line, (size_t)len);
}

tdv_status tdv_checkpoint_write(const char *path, const char *revision,
                                const tdv_checkpoint_item *items, size_t n, tdv_err *err) {
  tdv_file_atomic af;
  uint64_t h = FNV_OFFSET;
  char head[512];
  int ok, len;
  tdv_status st;
  if (!path || !revision || (n && !items))
    return TDV_FAIL(err, TDV_EINVAL, "checkpoint: NULL argument");
  len = snprintf(head, sizeof head, "tdv checkpoint %d\nrevision %s\nitems %zu\n",
                 TDV_CHECKPOINT_VERSION, revision, n);
  if (len < 0 || (size_t)len >= sizeof head || strchr(revision, '\n'))
    return TDV_FAIL(err, TDV_EINVAL, "checkpoint: revision too long or not one line");
  for (size_t i = 0; i < n; i++)
    if (!good_name(items[i].name) || (items[i].bytes && !items[i].data))
      return TDV_FAIL(err, TDV_EINVAL, "checkpoint: item %zu: bad name or no data", i);
  if ((st = tdv_file_atomic_open(&af, path, err)) != TDV_OK) return st;
  ok = put(af.fp, &h, head, (size_t)len);
  for (size_t i = 0; i < n && ok; i++)
    ok = put_line(af.fp, &h, "%s %zu\n", items[i].name, items[i].bytes) &&
         put(af.fp, &h, items[i].data, items[i].bytes) && put(af.fp, &h, "\n", 1);
  ok = ok && fprintf(af.fp, "checksum %016" PRIx64 "\n", h) > 0;
  if (!ok) {
    tdv_file_atomic_discard(&af);
    return TDV_FAIL(err, TDV_EIO, "checkpoint %.200s: write failed: %s", path, strerror(errno));
  }
  return tdv_file_atomic_commit(&af, err);
}

typedef struct block {
  char name[NAME_MAX_CHARS + 1];
  size_t bytes;
  const unsigned char *data;
} block;

struct tdv_checkpoint {
  unsigned char *text; /* the whole file */
  char revision[256];
  size_t n;
  block *blocks;
};

void tdv_checkpoint_close(tdv_checkpoint *c) {
  if (!c) return;
  free(c->text);
  free(c->blocks);
  free(c);
}

const char *tdv_checkpoint_revision(const tdv_checkpoint *c) { return c->revision; }

/* The line at *pos (without its '\n') into line[cap]; advances *pos.
 * 0 when there is no complete line or it does not fit. */
static int next_line(const unsigned char *text, size_t size, size_t *pos, char *line,
                     size_t cap) {
  const unsigned char *nl = memchr(text + *pos, '\n', size - *pos);
  size_t len;
  if (!nl) return 0;
  len = (size_t)(nl - (text + *pos));
  if (len >= cap) return 0;
  memcpy(line, text + *pos, len);
  line[len] = '\0';
  *pos += len + 1;
  return 1;
}

static unsigned char *read_all(const char *path, size_t *size, tdv_err *err) {
  FILE *fp = fopen(path, "rb");
  unsigned char *buf = NULL;
  long end;
  if (!fp) {
    TDV_FAIL(err, TDV_EIO, "checkpoint %.200s: cannot open: %s", path, strerror(errno));
    return NULL;
  }
  if (fseek(fp, 0, SEEK_END) != 0 || (end = ftell(fp)) < 0 || fseek(fp, 0, SEEK_SET) != 0) {
    fclose(fp);
    TDV_FAIL(err, TDV_EIO, "checkpoint %.200s: cannot read", path);
    return NULL;
  }
  *size = (size_t)end;
  buf = tdvi_calloc(*size + 1, 1, "checkpoint text", err);
  if (buf && fread(buf, 1, *size, fp) != *size) {
    free(buf);
    buf = NULL;
    TDV_FAIL(err, TDV_EIO, "checkpoint %.200s: read error: %s", path, strerror(errno));
  }
  fclose(fp);
  return buf;
}

/* Index the blocks of c->text[size] after the checksum has been checked. */
static tdv_status parse(tdv_checkpoint *c, const char *path, size_t size, size_t body,
                        tdv_err *err) {
  char line[512];
  size_t pos = 0, n;
  int version;
  if (!next_line(c->text, size, &pos, line, sizeof line) ||
      sscanf(line, "tdv checkpoint %d", &version) != 1 || version != TDV_CHECKPOINT_VERSION)
    return TDV_FAIL(err, TDV_EPARSE, "checkpoint %.200s: not a version %d checkpoint", path,
                    TDV_CHECKPOINT_VERSION);
  if (!next_line(c->text, size, &pos, line, sizeof line) || strncmp(line, "revision ", 9) ||
      strlen(line + 9) >= sizeof c->revision)
    return TDV_FAIL(err, TDV_EPARSE, "checkpoint %.200s: no revision line", path);
  memcpy(c->revision, line + 9, strlen(line + 9) + 1);
  if (!next_line(c->text, size, &pos, line, sizeof line) || sscanf(line, "items %zu", &n) != 1 ||
      n > body)
    return TDV_FAIL(err, TDV_EPARSE, "checkpoint %.200s: no item count", path);
  if (!(c->blocks = tdvi_calloc(n ? n : 1, sizeof *c->blocks, "checkpoint index", err)))
    return TDV_ENOMEM;
  for (c->n = 0; c->n < n; c->n++) {
    block *b = &c->blocks[c->n];
    char fmt[32];
    snprintf(fmt, sizeof fmt, "%%%ds %%zu", NAME_MAX_CHARS);
    if (!next_line(c->text, size, &pos, line, sizeof line) ||
        sscanf(line, fmt, b->name, &b->bytes) != 2 || b->bytes > body - pos ||
        pos + b->bytes >= body || c->text[pos + b->bytes] != '\n')
      return TDV_FAIL(err, TDV_EPARSE, "checkpoint %.200s: item %zu malformed", path, c->n);
    b->data = c->text + pos;
    pos += b->bytes + 1;
  }
  if (pos != body)
    return TDV_FAIL(err, TDV_EPARSE, "checkpoint %.200s: bytes after the last item", path);
  return TDV_OK;
}

tdv_checkpoint *tdv_checkpoint_open(const char *path, tdv_err *err) {
  tdv_checkpoint *c;
  size_t size = 0, body;
  char line[64];
  uint64_t want, got;
  tdv_status st;
  if (!path) {
    TDV_FAIL(err, TDV_EINVAL, "checkpoint: NULL path");
    return NULL;
  }
  if (!(c = tdvi_calloc(1, sizeof *c, "checkpoint", err))) return NULL;
  if (!(c->text = read_all(path, &size, err))) {
    tdv_checkpoint_close(c);
    return NULL;
  }
  /* The last line is the checksum of everything before it. */
  body = size;
  if (body > 0 && c->text[body - 1] == '\n') body--;
  while (body > 0 && c->text[body - 1] != '\n') body--;
  {
    size_t pos = body;
    int ok = next_line(c->text, size, &pos, line, sizeof line) && pos == size &&
             sscanf(line, "checksum %" SCNx64, &want) == 1;
    got = fnv1a(FNV_OFFSET, c->text, body);
    if (!ok || want != got) {
      TDV_FAIL(err, TDV_EPARSE, "checkpoint %.200s: %s", path,
               ok ? "checksum mismatch (corrupted)" : "no checksum line (truncated)");
      tdv_checkpoint_close(c);
      return NULL;
    }
  }
  st = parse(c, path, size, body, err);
  if (st != TDV_OK) {
    tdv_checkpoint_close(c);
    return NULL;
  }
  return c;
}

const void *tdv_checkpoint_find(const tdv_checkpoint *c, const char *name, size_t *bytes) {
  for (size_t i = 0; c && name && i < c->n; i++)
    if (!strcmp(c->blocks[i].name, name)) {
      if (bytes) *bytes = c->blocks[i].bytes;
      return c->blocks[i].data;
    }
  return NULL;
}

tdv_status tdv_checkpoint_fill(const tdv_checkpoint *c, const tdv_checkpoint_item *items,
                               size_t n, tdv_err *err) {
  if (!c || (n && !items)) return TDV_FAIL(err, TDV_EINVAL, "checkpoint: NULL argument");
  for (size_t i = 0; i < n || i < c->n; i++) {
    if (i >= c->n)
      return TDV_FAIL(err, TDV_EPARSE, "checkpoint: no item '%s'", items[i].name);
    if (i >= n || strcmp(c->blocks[i].name, items[i].name))
      return TDV_FAIL(err, TDV_EPARSE, "checkpoint: item %zu is '%s', the run needs '%s'", i,
                      c->blocks[i].name, i < n ? items[i].name : "(none)");
    if (c->blocks[i].bytes != items[i].bytes)
      return TDV_FAIL(err, TDV_EPARSE, "checkpoint: item '%s' holds %zu bytes, the run needs %zu",
                      items[i].name, c->blocks[i].bytes, items[i].bytes);
    if (items[i].bytes) memcpy(items[i].data, c->blocks[i].data, items[i].bytes);
  }
  return TDV_OK;
}
