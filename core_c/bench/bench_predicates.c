/*
 * bench_predicates.c -- `tdv bench`, predicates and constructions: the cost
 * of exact signs and exactly rounded circumcentres against plain doubles,
 * and the errors of plain doubles, on random and adversarial inputs (see
 * bench_predicates.h for the files and the protocol).
 *
 * Both modes are reached through the geometry table (tdv_geom_cgal), as a
 * run reaches them; filter.csv weighs the bridge's filter against CGAL's
 * Epick predicates alone (tdvcg_orient2d_cgal, tdvcg_incircle_cgal, which
 * this file reaches through the bridge's header).  The truth is the GMP
 * oracle, independent of CGAL.  Timing lives here, in app code, never in the library or the tests.
 */
#define _POSIX_C_SOURCE 200809L

#include "bench_predicates.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_rng.h>

#include "app.h"
#include "oracle_gmp.h"
#include "tdv/tdv_geom.h"
#include "tdv/tdv_version.h"
#include "tdvcg/tdvcg.h"

/* Configurations generated, checked and timed together: 4096 in-circle
 * quadruples are 256 KiB, so a block stays in the L2 cache and the timing
 * measures the predicate, not memory. */
#define BLOCK 4096

#define PATH_CHARS 4096

/* Largest nudge, in ulps, of the near-degenerate inputs ("a few ulps"). */
#define NUDGE_ULPS 4

/* The degeneracy series: perturbations 2^-k, k = 0..DEGEN_KMAX (below
 * 2^-52 the move is under an ulp of the coordinates). */
#define DEGEN_KMAX 52

typedef struct sizes {
  long blocks;       /* per predicates.csv row */
  long degen_blocks; /* per degeneracy point */
  long tri_blocks;   /* per constructions.csv row */
  int repeats;       /* best of, predicates */
  int tri_repeats;   /* best of, constructions (an exact one costs ~10 us) */
} sizes;

/* quick: 25 blocks = 102400 >= 10^5 calls; full: 2442 = 10002432 >= 10^7. */
static const sizes kQuick = {25, 2, 2, 5, 3};
static const sizes kFull = {2442, 25, 50, 3, 3};

typedef int (*orient_fn)(const double a[2], const double b[2], const double c[2]);
typedef int (*incircle_fn)(const double a[2], const double b[2], const double c[2],
                           const double d[2]);

/* One configuration: up to four points; orient2d uses the first three. */
typedef struct quad {
  double p[4][2];
} quad;

static double now_ns(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec * 1e9 + (double)t.tv_nsec;
}

static int fail(const char *what, const char *path) {
  fprintf(stderr, "tdv bench: predicates: %s%s%s\n", what, path ? " " : "", path ? path : "");
  return TDV_EXIT_FAILED;
}

/* ------------------------------------------------------------- inputs */

static double uniform(gsl_rng *r, double lo, double hi) {
  return lo + (hi - lo) * gsl_rng_uniform(r);
}

/* Integer in [-m, m], m < 2^31. */
static long integer(gsl_rng *r, long m) {
  return (long)gsl_rng_uniform_int(r, 2 * (unsigned long)m + 1) - m;
}

/* Integer in [-2^bits, 2^bits), bits <= 62, from two 32-bit draws (mt19937
 * gives 32 bits per draw; gsl_rng_uniform_int stops at 2^32). */
static int64_t integer_wide(gsl_rng *r, int bits) {
  const uint64_t u = ((uint64_t)gsl_rng_get(r) << 32) | (uint64_t)gsl_rng_get(r);
  return (int64_t)(u >> (63 - bits)) - ((int64_t)1 << bits);
}

/* x moved by a random number of ulps in [-NUDGE_ULPS, NUDGE_ULPS]. */
static double nudge(gsl_rng *r, double x) {
  long k = integer(r, NUDGE_ULPS);
  for (; k > 0; --k) x = nextafter(x, INFINITY);
  for (; k < 0; ++k) x = nextafter(x, -INFINITY);
  return x;
}

static void gen_random(gsl_rng *r, quad *q) {
  int i;
  for (i = 0; i < 4; ++i) {
    q->p[i][0] = gsl_rng_uniform(r);
    q->p[i][1] = gsl_rng_uniform(r);
  }
}

/* Four points on a circle (centre in [-1, 1]^2, radius in [0.1, 1]), each
 * rounded to doubles, then d moved by a few ulps per coordinate. */
static void gen_near_circle(gsl_rng *r, quad *q) {
  const double cx = uniform(r, -1, 1), cy = uniform(r, -1, 1), rad = uniform(r, 0.1, 1);
  int i;
  for (i = 0; i < 4; ++i) {
    const double t = uniform(r, 0, 6.283185307179586);
    q->p[i][0] = cx + rad * cos(t);
    q->p[i][1] = cy + rad * sin(t);
  }
  q->p[3][0] = nudge(r, q->p[3][0]);
  q->p[3][1] = nudge(r, q->p[3][1]);
}

/* The corners A, A + v, A + v + m v', A + m v' of a rectangle (v' = v
 * turned by 90 degrees, m in 1..4) with integer coordinates below 2^28 in
 * magnitude, times 2^-27, in a random cyclic order: exactly co-circular,
 * every coordinate exact, and the products of the naive determinant have
 * more than 53 bits.  d = p[3]; its opposite corner is p[1]. */
static void gen_rectangle(gsl_rng *r, quad *q) {
  const long X = integer(r, 1L << 26), Y = integer(r, 1L << 26);
  long p = 0, s = 0, m, cx[4], cy[4];
  int i, shift;
  while (p == 0 && s == 0) {
    p = integer(r, 1L << 24);
    s = integer(r, 1L << 24);
  }
  m = 1 + (long)gsl_rng_uniform_int(r, 4);
  cx[0] = X, cy[0] = Y;
  cx[1] = X + p, cy[1] = Y + s;
  cx[2] = X + p - m * s, cy[2] = Y + s + m * p;
  cx[3] = X - m * s, cy[3] = Y + m * p;
  shift = (int)gsl_rng_uniform_int(r, 4);
  for (i = 0; i < 4; ++i) {
    const int j = (i + shift) % 4;
    q->p[i][0] = ldexp((double)cx[j], -27);
    q->p[i][1] = ldexp((double)cy[j], -27);
  }
}

/* a, b in [-1, 1]^2; c = a + t (b - a) rounded, t in [-1, 2], then moved by
 * a few ulps per coordinate. */
static void gen_near_line(gsl_rng *r, quad *q) {
  const double t = uniform(r, -1, 2);
  int k;
  memset(q, 0, sizeof *q);
  for (k = 0; k < 2; ++k) {
    q->p[0][k] = uniform(r, -1, 1);
    q->p[1][k] = uniform(r, -1, 1);
  }
  for (k = 0; k < 2; ++k) q->p[2][k] = nudge(r, q->p[0][k] + t * (q->p[1][k] - q->p[0][k]));
}

/* Three multiples t_i q of one integer direction q (|q| <= 2^10 per
 * component), t_i = m_i 2^e_i with |m_i| <= 2^40 and e_i in [-80, -50]:
 * exactly collinear (on a line through the origin), every coordinate exact
 * (m_i q fits 51 bits), but the differences p_i - p_j span up to 70 bits
 * and round, so the plain-double determinant is not always 0. */
static void gen_lattice_line(gsl_rng *r, quad *q) {
  long qx = 0, qy = 0;
  int i;
  memset(q, 0, sizeof *q);
  while (qx == 0 && qy == 0) {
    qx = integer(r, 1L << 10);
    qy = integer(r, 1L << 10);
  }
  for (i = 0; i < 3; ++i) {
    const int64_t m = integer_wide(r, 40);
    const int e = -50 - (int)gsl_rng_uniform_int(r, 31);
    q->p[i][0] = ldexp((double)(m * qx), e);
    q->p[i][1] = ldexp((double)(m * qy), e);
  }
}

/* An exactly co-circular rectangle with d moved radially, away from or
 * toward the centre, by the relative amount 2^-k (one rounding). */
static void gen_degenerate_k(gsl_rng *r, quad *q, int k) {
  const double sign = gsl_rng_uniform_int(r, 2) ? 1.0 : -1.0;
  int c;
  gen_rectangle(r, q);
  for (c = 0; c < 2; ++c) {
    /* The centre is the midpoint of the diagonal p[1] p[3]; sums and
     * halves of these 28-bit values are exact, and so is d - centre. */
    const double centre = (q->p[1][c] + q->p[3][c]) / 2;
    q->p[3][c] += sign * ldexp(q->p[3][c] - centre, -k);
  }
}

/* ------------------------------------------------------ timed loops */

typedef struct block {
  quad *q;           /* [BLOCK] */
  signed char *want; /* [BLOCK] oracle signs */
  signed char *got;  /* [BLOCK] */
} block;

/* One timed pass over the block; got[] receives the signs.  The volatile
 * sink keeps the compiler from dropping the calls.  Returns nanoseconds. */
static double time_orient(orient_fn f, const block *b) {
  volatile int sink = 0;
  int acc = 0, i;
  const double t0 = now_ns();
  for (i = 0; i < BLOCK; ++i) {
    const int s = f(b->q[i].p[0], b->q[i].p[1], b->q[i].p[2]);
    b->got[i] = (signed char)s;
    acc += s;
  }
  const double t = now_ns() - t0;
  sink = acc;
  (void)sink;
  return t;
}

static double time_incircle(incircle_fn f, const block *b) {
  volatile int sink = 0;
  int acc = 0, i;
  const double t0 = now_ns();
  for (i = 0; i < BLOCK; ++i) {
    const int s = f(b->q[i].p[0], b->q[i].p[1], b->q[i].p[2], b->q[i].p[3]);
    b->got[i] = (signed char)s;
    acc += s;
  }
  const double t = now_ns() - t0;
  sink = acc;
  (void)sink;
  return t;
}

static long count_wrong(const block *b) {
  long w = 0;
  int i;
  for (i = 0; i < BLOCK; ++i) w += b->got[i] != b->want[i];
  return w;
}

/* Totals of one (predicate, inputs) pair, both modes on the same inputs. */
typedef struct tally {
  long calls;
  double ns[2]; /* naive, exact */
  long wrong[2];
} tally;

/* Generate one block with gen (or the degeneracy generator at k >= 0) and
 * fill the oracle signs; then time both tables, alternating naive and exact
 * passes so that both see the same machine, best of `repeats` each; the
 * signs of the first pass are checked. */
static void run_block(int incircle, void (*gen)(gsl_rng *, quad *), int k, gsl_rng *r,
                      const tdv_geom *tables[2], const block *b, int repeats, tally *t) {
  double best[2] = {INFINITY, INFINITY};
  int i, mode, rep;
  for (i = 0; i < BLOCK; ++i) {
    quad *q = &b->q[i];
    if (gen) gen(r, q);
    else gen_degenerate_k(r, q, k);
    b->want[i] = (signed char)(incircle ? tdv_oracle_incircle(q->p[0], q->p[1], q->p[2], q->p[3])
                                        : tdv_oracle_orient2d(q->p[0], q->p[1], q->p[2]));
  }
  for (rep = 0; rep < repeats; ++rep)
    for (mode = 0; mode < 2; ++mode) {
      const double ns = incircle ? time_incircle(tables[mode]->incircle, b)
                                 : time_orient(tables[mode]->orient2d, b);
      if (ns < best[mode]) best[mode] = ns;
      if (rep == 0) t->wrong[mode] += count_wrong(b);
    }
  for (mode = 0; mode < 2; ++mode) t->ns[mode] += best[mode];
  t->calls += BLOCK;
}

/* A sign table's file dir/name with its header line, and the generator of
   its inputs; on failure nothing stays open. */
static int open_table(const char *dir, const char *name, const char *header,
                      char path[PATH_CHARS], FILE **f, gsl_rng **r) {
  *r = gsl_rng_alloc(gsl_rng_mt19937);
  if (!*r) return fail("out of memory", NULL);
  snprintf(path, PATH_CHARS, "%s/%s", dir, name);
  *f = fopen(path, "w");
  if (!*f) {
    gsl_rng_free(*r);
    return fail("cannot write", path);
  }
  fprintf(*f, "%s\n", header);
  return TDV_EXIT_OK;
}

static const char *const kMode[2] = {"naive", "exact"};

/* A table of signs (predicates.csv, filter.csv): both predicates on the
   three kinds of inputs, the two tables named modes[2]. */
static int write_signs(const char *dir, const char *name, const char *const modes[2],
                       const sizes *sz, const tdv_geom *tables[2], const block *b) {
  static const char *const inputs[3] = {"random", "near_degenerate", "cocircular"};
  void (*const gens[2][3])(gsl_rng *, quad *) = {
      {gen_random, gen_near_line, gen_lattice_line},
      {gen_random, gen_near_circle, gen_rectangle}};
  static const char *const preds[2] = {"orient2d", "incircle"};
  char path[PATH_CHARS];
  gsl_rng *r;
  FILE *f;
  int pred, in, mode;
  if (open_table(dir, name, "predicate,mode,inputs,calls,ns_per_call,wrong", path, &f, &r) !=
      TDV_EXIT_OK)
    return TDV_EXIT_FAILED;
  for (pred = 0; pred < 2; ++pred)
    for (in = 0; in < 3; ++in) {
      tally t = {0, {0, 0}, {0, 0}};
      long blk;
      /* A fixed seed per row: the same inputs in every run. */
      gsl_rng_set(r, (unsigned long)(1 + 3 * pred + in));
      for (blk = 0; blk < sz->blocks; ++blk)
        run_block(pred, gens[pred][in], -1, r, tables, b, sz->repeats, &t);
      for (mode = 0; mode < 2; ++mode)
        fprintf(f, "%s,%s,%s,%ld,%.17g,%ld\n", preds[pred], modes[mode], inputs[in], t.calls,
                t.ns[mode] / (double)t.calls, t.wrong[mode]);
    }
  gsl_rng_free(r);
  if ((ferror(f) | fclose(f)) != 0) return fail("cannot write", path);
  return TDV_EXIT_OK;
}

static int write_degeneracy(const char *dir, const sizes *sz, const tdv_geom *tables[2],
                            const block *b) {
  char path[PATH_CHARS];
  gsl_rng *r;
  FILE *f;
  int k, mode;
  if (open_table(dir, "degeneracy.csv", "k,perturbation,mode,calls,ns_per_call,wrong", path, &f,
                 &r) != TDV_EXIT_OK)
    return TDV_EXIT_FAILED;
  for (k = 0; k <= DEGEN_KMAX; ++k) {
    tally t = {0, {0, 0}, {0, 0}};
    long blk;
    gsl_rng_set(r, (unsigned long)(100 + k));
    for (blk = 0; blk < sz->degen_blocks; ++blk)
      run_block(1, NULL, k, r, tables, b, sz->repeats, &t);
    for (mode = 0; mode < 2; ++mode)
      fprintf(f, "%d,%.17g,%s,%ld,%.17g,%ld\n", k, ldexp(1.0, -k), kMode[mode], t.calls,
              t.ns[mode] / (double)t.calls, t.wrong[mode]);
  }
  gsl_rng_free(r);
  if ((ferror(f) | fclose(f)) != 0) return fail("cannot write", path);
  return TDV_EXIT_OK;
}

/* -------------------------------------------------------- constructions */

/* A triangle of centre in [1, 2]^2, circumradius in [0.25, 1], vertex
 * angles 120 degrees apart each moved by up to 0.3 rad: every angle above
 * 40 degrees. */
static void gen_well_shaped(gsl_rng *r, double t[6]) {
  const double cx = uniform(r, 1, 2), cy = uniform(r, 1, 2), rad = uniform(r, 0.25, 1);
  const double t0 = uniform(r, 0, 6.283185307179586);
  int i;
  for (i = 0; i < 3; ++i) {
    const double a = t0 + 2.0943951023931957 * i + uniform(r, -0.3, 0.3);
    t[2 * i] = cx + rad * cos(a);
    t[2 * i + 1] = cy + rad * sin(a);
  }
}

/* a, b in [1, 2]^2 and c above the midpoint of ab by h |ab|, h = 2^-s with
 * s uniform in [10, 40]: aspect ratios 10^-3 to 10^-12, centres far out. */
static void gen_skinny(gsl_rng *r, double t[6]) {
  const double h = exp2(-uniform(r, 10, 40)) * (gsl_rng_uniform_int(r, 2) ? 1 : -1);
  int k;
  for (k = 0; k < 4; ++k) t[k] = uniform(r, 1, 2);
  t[4] = (t[0] + t[2]) / 2 - h * (t[3] - t[1]);
  t[5] = (t[1] + t[3]) / 2 + h * (t[2] - t[0]);
}

/* Doubles mapped to integers in their order (-0 and +0 both 0), so that
 * the difference of two keys counts the doubles between them. */
static int64_t ordered(double x) {
  int64_t i;
  memcpy(&i, &x, sizeof i);
  return i < 0 ? -(i & INT64_MAX) : i;
}

static double ulps(double x, double y) {
  const int64_t d = ordered(x) - ordered(y);
  return (double)(d < 0 ? -d : d);
}

typedef struct cstats {
  long count, failed;
  double ns, max_ulps, sum_ulps;
} cstats;

/* One block of triangles tri[6 BLOCK] with their true centres truth[2 BLOCK]
 * through g->circumcenter: best-of timing, then the ulp distances. */
static void run_construction_block(const tdv_geom *g, const double *tri, const double *truth,
                                   double *out, int repeats, cstats *s) {
  volatile double sink = 0;
  double best = INFINITY;
  long bad = 0;
  int rep, i;
  for (rep = 0; rep < repeats; ++rep) {
    double acc = 0;
    bad = 0;
    const double t0 = now_ns();
    for (i = 0; i < BLOCK; ++i) {
      bad += g->circumcenter(tri + 6 * i, tri + 6 * i + 2, tri + 6 * i + 4, out + 2 * i, NULL) !=
             TDV_OK;
      acc += out[2 * i];
    }
    const double t = now_ns() - t0;
    sink += acc;
    if (t < best) best = t;
  }
  (void)sink;
  for (i = 0; i < BLOCK; ++i) {
    const double ex = ulps(out[2 * i], truth[2 * i]), ey = ulps(out[2 * i + 1], truth[2 * i + 1]);
    const double e = ex > ey ? ex : ey;
    if (e > s->max_ulps) s->max_ulps = e;
    s->sum_ulps += e;
  }
  s->ns += best;
  s->count += BLOCK;
  s->failed += bad;
}

static int write_constructions(const char *dir, const sizes *sz, const tdv_geom *tables[2]) {
  static const char *const names[2] = {"well_shaped", "skinny"};
  static const char *const modes[2] = {"double", "exact"};
  void (*const gens[2])(gsl_rng *, double *) = {gen_well_shaped, gen_skinny};
  char path[PATH_CHARS];
  double *tri = malloc(sizeof(double) * 10 * BLOCK);
  gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
  FILE *f = NULL;
  int kind, mode, status = TDV_EXIT_OK;
  if (!tri || !r) status = fail("out of memory", NULL);
  snprintf(path, sizeof path, "%s/constructions.csv", dir);
  if (status == TDV_EXIT_OK && !(f = fopen(path, "w"))) status = fail("cannot write", path);
  if (f) fputs("triangles,mode,count,max_ulps,mean_ulps,ns_per_call\n", f);
  for (kind = 0; kind < 2 && status == TDV_EXIT_OK; ++kind) {
    cstats s[2];
    long blk;
    int i;
    memset(s, 0, sizeof s);
    gsl_rng_set(r, (unsigned long)(200 + kind));
    for (blk = 0; blk < sz->tri_blocks && status == TDV_EXIT_OK; ++blk) {
      double *truth = tri + 6 * BLOCK, *out = tri + 8 * BLOCK;
      for (i = 0; i < BLOCK && status == TDV_EXIT_OK; ++i) {
        gens[kind](r, tri + 6 * i);
        if (tdv_oracle_circumcenter(tri + 6 * i, tri + 6 * i + 2, tri + 6 * i + 4,
                                    truth + 2 * i) != 0)
          status = fail("a generated triangle is degenerate", NULL);
      }
      for (mode = 0; mode < 2 && status == TDV_EXIT_OK; ++mode)
        run_construction_block(tables[mode], tri, truth, out, sz->tri_repeats, &s[mode]);
    }
    for (mode = 0; mode < 2 && status == TDV_EXIT_OK; ++mode) {
      if (s[mode].failed) {
        status = fail("circumcenter failed on a non-degenerate triangle", NULL);
        break;
      }
      fprintf(f, "%s,%s,%ld,%.17g,%.17g,%.17g\n", names[kind], modes[mode], s[mode].count,
              s[mode].max_ulps, s[mode].sum_ulps / (double)s[mode].count,
              s[mode].ns / (double)s[mode].count);
    }
  }
  if (f && (ferror(f) | fclose(f)) != 0 && status == TDV_EXIT_OK)
    status = fail("cannot write", path);
  gsl_rng_free(r);
  free(tri);
  return status;
}

/* ----------------------------------------------------------------- meta */

static int write_meta(const char *dir, const sizes *sz, int quick) {
  char path[PATH_CHARS];
  FILE *f;
  snprintf(path, sizeof path, "%s/predicates.meta", dir);
  f = fopen(path, "w");
  if (!f) return fail("cannot write", path);
  fprintf(f,
          "; what predicates.csv, constructions.csv and degeneracy.csv hold\n"
          "[bench]\nrevision = %s\nquick = %d\nblock = %d\nrepeats = %d\n"
          "calls_per_row = %ld\ncalls_per_degeneracy_point = %ld\n"
          "triangles_per_row = %ld\nconstruction_repeats = %d\n",
          tdv_revision(), quick ? 1 : 0, BLOCK, sz->repeats, sz->blocks * BLOCK,
          sz->degen_blocks * BLOCK, sz->tri_blocks * BLOCK, sz->tri_repeats);
  fputs("\n[protocol]\n"
        "inputs = generated before timing, gsl_rng mt19937, fixed seed per row\n"
        "timing = clock_gettime(CLOCK_MONOTONIC) around the calls of one block; naive and "
        "exact passes alternate; best of repeats per block and mode; block times summed\n"
        "tables = tdv_geom_cgal: naive = plain double determinants, exact = filtered exact "
        "predicates; double / exact circumcentres\n"
        "truth = GMP rationals (oracle_gmp.h), not timed\n"
        "\n[predicates.csv]\n"
        "random = points uniform in [0, 1)^2\n"
        "near_degenerate = incircle: four points on a circle rounded to doubles, d moved by up "
        "to 4 ulps per coordinate; orient2d: c on segment ab rounded, moved by up to 4 ulps\n"
        "cocircular = incircle: corners of exact lattice rectangles (sign 0); orient2d: "
        "exactly collinear points t q, q an integer direction, t dyadic of mixed "
        "magnitudes (sign 0)\n"
        "ns_per_call = nanoseconds per call\n"
        "wrong = calls whose sign differs from the oracle's\n"
        "\n[filter.csv]\n"
        "inputs = those of predicates.csv\n"
        "filter = the exact table: the bridge's semi-static filter (filter.hpp), CGAL when "
        "it abstains\n"
        "cgal = CGAL's Epick predicates alone (their own static and interval filters)\n"
        "\n[constructions.csv]\n"
        "well_shaped = circumradius 0.25 to 1 about [1, 2]^2, every angle above 40 degrees\n"
        "skinny = apex 2^-10 to 2^-40 edge lengths above the midpoint of the edge\n"
        "max_ulps, mean_ulps = doubles between the computed and the correctly rounded true "
        "centre, the larger of x and y\n"
        "\n[degeneracy.csv]\n"
        "inputs = cocircular rectangles with d moved radially by perturbation = 2^-k of its "
        "distance to the centre, outward or inward at random, rounded once\n",
        f);
  if ((ferror(f) | fclose(f)) != 0) return fail("cannot write", path);
  return TDV_EXIT_OK;
}

int tdv_bench_predicates(const char *outdir, int quick) {
  const sizes *sz = quick ? &kQuick : &kFull;
  static const char *const filter_modes[2] = {"filter", "cgal"};
  tdv_geom naive, exact, cgal;
  const tdv_geom *tables[2], *filter_tables[2];
  block b;
  int status;
  tdv_geom_cgal(&naive, TDV_PREDICATES_NAIVE, TDV_CONSTRUCTIONS_DOUBLE);
  tdv_geom_cgal(&exact, TDV_PREDICATES_EXACT, TDV_CONSTRUCTIONS_EXACT);
  tables[0] = &naive;
  tables[1] = &exact;
  cgal = exact;
  cgal.orient2d = tdvcg_orient2d_cgal;
  cgal.incircle = tdvcg_incircle_cgal;
  filter_tables[0] = &exact;
  filter_tables[1] = &cgal;
  b.q = malloc(sizeof *b.q * BLOCK);
  b.want = malloc(BLOCK);
  b.got = malloc(BLOCK);
  if (!b.q || !b.want || !b.got) status = fail("out of memory", NULL);
  else status = write_meta(outdir, sz, quick);
  if (status == TDV_EXIT_OK) status = write_signs(outdir, "predicates.csv", kMode, sz, tables, &b);
  if (status == TDV_EXIT_OK)
    status = write_signs(outdir, "filter.csv", filter_modes, sz, filter_tables, &b);
  if (status == TDV_EXIT_OK) status = write_degeneracy(outdir, sz, tables, &b);
  if (status == TDV_EXIT_OK) status = write_constructions(outdir, sz, tables);
  free(b.q);
  free(b.want);
  free(b.got);
  return status;
}
