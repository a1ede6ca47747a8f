/*
 * fuzz_mesh.c -- libFuzzer target for mesh files (src/io/mesh_io.c), read
 * as `[initial] kind = file` and `tdv case` read them: each input is
 * written to a scratch file and read with a plain-double orientation (the
 * fuzzer exercises the parser and the checks, not the exactness of a sign).
 *
 * Beyond "no crash, no sanitizer report" it checks the reader's contract:
 * the status is TDV_OK, TDV_EPARSE or TDV_EIO (TDV_ENOMEM tolerated) with
 * a message and nothing returned; an accepted file is a mesh that passes
 * tdv_mesh_check (one oriented disk), and written back by
 * tdv_mesh_io_write_path it reads again to the same positions, faces and
 * tensions, bit for bit.  A broken property aborts, which libFuzzer
 * reports as a crash with the input saved.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tdv/tdv_fields.h"
#include "tdv/tdv_mesh.h"
#include "tdv/tdv_mesh_io.h"

static int orient_double(const double a[2], const double b[2], const double c[2]) {
  const double det = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  return (det > 0) - (det < 0);
}

/* The input as a file: the reader takes a path. */
static void write_input(const char *path, const uint8_t *data, size_t size) {
  FILE *f = fopen(path, "wb");
  if (!f || fwrite(data, 1, size, f) != size || fclose(f) != 0) abort();
}

static void check_failure(tdv_status st, const tdv_err *err, const tdv_mesh *m,
                          const tdv_fields *f) {
  if (st != TDV_EPARSE && st != TDV_EIO && st != TDV_ENOMEM) abort();
  if (err->code != st || err->msg[0] == '\0' || m || f) abort();
}

/* Same bits: positions, faces (as read: face ids are kept) and tensions. */
static void check_same(const tdv_mesh *a, const tdv_fields *fa, const tdv_mesh *b,
                       const tdv_fields *fb) {
  if (a->nv != b->nv || a->nf != b->nf || a->ne != b->ne) abort();
  if (memcmp(a->x, b->x, (size_t)a->nv * sizeof *a->x) ||
      memcmp(a->y, b->y, (size_t)a->nv * sizeof *a->y))
    abort();
  for (tdv_idx f = 0; f < a->nf; f++)
    if (a->he_orig[a->face_he[f]] != b->he_orig[b->face_he[f]]) abort();
  if (memcmp(fa->T, fb->T, (size_t)fa->nhe * sizeof *fa->T) ||
      memcmp(fa->Tp, fb->Tp, (size_t)fa->nhe * sizeof *fa->Tp))
    abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char in[64], out[64];
  tdv_geom geo;
  tdv_mesh *m = NULL, *m2 = NULL;
  tdv_fields *f = NULL, *f2 = NULL;
  tdv_mesh_io_faces faces, faces2;
  tdv_err err = {0};
  tdv_status st;
  snprintf(in, sizeof in, "/tmp/tdv_fuzz_mesh_%ld.mesh", (long)getpid());
  snprintf(out, sizeof out, "/tmp/tdv_fuzz_mesh_%ld.back", (long)getpid());
  write_input(in, data, size);
  memset(&geo, 0, sizeof geo);
  geo.orient2d = orient_double;
  st = tdv_mesh_io_read(in, &geo, &m, &f, &faces, &err);
  if (st != TDV_OK) {
    check_failure(st, &err, m, f);
    return 0;
  }
  if (!m || !f || tdv_mesh_check(m, &geo, &err) != TDV_OK) abort();
  st = tdv_mesh_io_write_path(out, m, f, faces.cell_vertices, faces.ring, "fuzz", &err);
  if (st == TDV_OK) {
    err = (tdv_err){0};
    if (tdv_mesh_io_read(out, &geo, &m2, &f2, &faces2, &err) != TDV_OK) abort();
    check_same(m, f, m2, f2);
    tdv_mesh_io_faces_free(&faces2);
  } else if (st != TDV_ERANGE && st != TDV_ENOMEM) {
    abort(); /* only a non-finite cell centroid (ERANGE) may keep it from being written */
  }
  tdv_mesh_free(m);
  tdv_fields_free(f);
  tdv_mesh_free(m2);
  tdv_fields_free(f2);
  tdv_mesh_io_faces_free(&faces);
  return 0;
}
