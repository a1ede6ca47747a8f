/*
 * sim.c -- a run of the tension-driven Voronoi model: state, the order of
 * work in one time step, and the measurements of an output row.
 * PAPER: alg:tissue-sim.  Owns the mesh, the tensions, the run's one gsl_rng
 * and every workspace (allocated once, in tdv_sim_alloc).  Does not write
 * files (app/cmd_run.c does) and does not print.
 */
#define _POSIX_C_SOURCE 200809L /* open_memstream */

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <errno.h>
#include <string.h>

#include <gsl/gsl_rng.h>

#include "internal.h"
#include "tdv/tdv_checkpoint.h"
#include "tdv/tdv_cycles.h"
#include "tdv/tdv_elastic.h"
#include "tdv/tdv_events.h"
#include "tdv/tdv_exchange.h"
#include "tdv/tdv_flatten.h"
#include "tdv/tdv_gauge.h"
#include "tdv/tdv_init.h"
#include "tdv/tdv_measure.h"
#include "tdv/tdv_mesh_io.h"
#include "tdv/tdv_sim.h"
#include "tdv/tdv_t1.h"
#include "tdv/tdv_tension.h"
#include "tdv/tdv_version.h"
#include "tdv/tdv_voronoi.h"

struct tdv_sim {
  tdv_scene scene;
  const tdv_geom *geo;
  gsl_rng *rng;

  tdv_mesh *mesh, *backup;     /* current state, and the state before the step */
  tdv_fields *fields, *backup_fields;

  unsigned char *ring;         /* [nf] homeostatic boundary ring ([passive] ring) */
  tdv_cycles *cycles;          /* T1 cycles of the faces: the run's q0 */
  tdv_tension_opts tension;
  tdv_flatten_opts flatten;
  tdv_flatten_ws *flatten_ws;
  tdv_flatten_report flatten_report;
  double *lbar;                /* [ne] flattening targets */
  double *area_target;         /* [nf] area pull targets ([flatten] area_pull) */
  tdv_t1_opts t1;
  tdv_t1_ws *t1_ws;
  int64_t *last_flip;          /* [ne] step of each edge's last flip */
  tdv_idx *flipped;            /* [flipped_cap] edges flipped by the last T1 stage */
  tdv_idx flipped_cap, nflipped;
  tdv_sim_hook hook;
  void *hook_ctx;
  double *cc;                  /* [2nf] cell vertices at the last measurement */
  tdv_measure_ws *measure;
  tdv_events *events;          /* the last T1 stage's flips ([output] events = 1) */

  int32_t sizes[3];            /* nv, ne, nf */
  int64_t step;
  int64_t t1_total, t1_since_row, refused_since_row, step_at_row;
  double t1_cos_sum, t1_sin_sum; /* cos, sin 2 theta of the listed flips since the row */
  int64_t t1_axes;              /* how many */
  int measured;

  /* the boundary exchange ([passive] boundary = exchange) */
  int exchange;
  int64_t exchanges[3];         /* exits, entries, refused entries since t = 0 */

  /* the elastic model ([cells] model = elastic): cc is then state */
  int elastic;
  tdv_elastic_opts elastic_opts;
  tdv_elastic_ws *elastic_ws;
  tdv_elastic_report elastic_report;
  double *backup_cc;           /* [2nf] cell vertices before the step */
  double *pins;                /* [2nv] pinned walls: held centroids (NaN: free) */
  double *centroids;           /* [2nv] scratch of the isogonal strain */
  double *file_cells;          /* [2nf] kind = file: the file's cell vertices */
};

/* The checkpoint's blocks beyond the state: the scene it was written with,
   then the state, then the caller's own.  At most this many of the state. */
#define SIM_STATE_ITEMS 32

/* Every piece of state the run continues from, as the blocks of its
   checkpoint (tdv_checkpoint.h) in a fixed order: a resumed run reads them
   back into the same places.  A new piece of run state is one line here.
   Workspaces and what is recomputed from these (cell vertices of the
   Voronoi model, LTCs, the backup of a step) are not state; the elastic
   model's cell vertices, pins and last solve report are. */
static tdv_status state_items(tdv_sim *s, tdv_checkpoint_item *it, size_t *n, tdv_err *err) {
  tdv_mesh *m = s->mesh;
  const size_t nv = (size_t)m->nv, ne = (size_t)m->ne, nhe = 2 * ne, nf = (size_t)m->nf;
  void *solver;
  size_t solver_bytes, k = 0;
  tdv_status st = tdv_flatten_ws_save(s->flatten_ws, s->geo, &solver, &solver_bytes, err);
  if (st != TDV_OK) return st;
#define STATE(name, ptr, count) \
  (it[k++] = (tdv_checkpoint_item){(name), (void *)(ptr), (count) * sizeof *(ptr)})
  STATE("sizes", s->sizes, 3);
  STATE("step", &s->step, 1);
  STATE("t1_total", &s->t1_total, 1);
  STATE("t1_since_row", &s->t1_since_row, 1);
  STATE("refused_since_row", &s->refused_since_row, 1);
  STATE("step_at_row", &s->step_at_row, 1);
  STATE("measured", &s->measured, 1);
  STATE("mesh.x", m->x, nv);
  STATE("mesh.y", m->y, nv);
  STATE("mesh.vert_he", m->vert_he, nv);
  STATE("mesh.he_next", m->he_next, nhe);
  STATE("mesh.he_prev", m->he_prev, nhe);
  STATE("mesh.he_orig", m->he_orig, nhe);
  STATE("mesh.he_face", m->he_face, nhe);
  STATE("mesh.face_he", m->face_he, nf);
  STATE("tension.T", s->fields->T, nhe);
  STATE("tension.Tp", s->fields->Tp, nhe);
  STATE("ring", s->ring, nf);
  STATE("t1.last_flip", s->last_flip, ne);
  STATE("flatten.report", &s->flatten_report, 1);
  STATE("flatten.solver", (unsigned char *)solver, solver_bytes);
  STATE("measure.reference", tdv_measure_reference_of(s->measure), 1);
  STATE("rng", (unsigned char *)gsl_rng_state(s->rng), gsl_rng_size(s->rng));
  {
    size_t nlow;
    double *low = tdv_cycles_minima(s->cycles, &nlow);
    STATE("cycles.minima", low, nlow);
    STATE("cycles.totals", tdv_cycles_totals_of(s->cycles), 1);
  }
  STATE("t1_axes.since_row", &s->t1_axes, 1);
  STATE("t1_axes.cos_sum", &s->t1_cos_sum, 1);
  STATE("t1_axes.sin_sum", &s->t1_sin_sum, 1);
  if (s->exchange) STATE("exchange.counts", s->exchanges, 3);
  if (s->elastic) {
    STATE("elastic.cells", s->cc, 2 * nf);
    STATE("elastic.pins", s->pins, 2 * nv);
    STATE("elastic.report", &s->elastic_report, 1);
  }
#undef STATE
  *n = k;
  return TDV_OK;
}

const tdv_mesh *tdv_sim_mesh(const tdv_sim *s) { return s->mesh; }
const tdv_fields *tdv_sim_fields(const tdv_sim *s) { return s->fields; }
int64_t tdv_sim_step_count(const tdv_sim *s) { return s->step; }
const double *tdv_sim_cell_vertices(const tdv_sim *s) { return s->cc; }
const unsigned char *tdv_sim_ring(const tdv_sim *s) { return s->ring; }

void tdv_sim_set_hook(tdv_sim *s, tdv_sim_hook fn, void *ctx) {
  s->hook = fn;
  s->hook_ctx = ctx;
}

const tdv_idx *tdv_sim_last_flips(const tdv_sim *s, tdv_idx *n) {
  *n = s->nflipped < s->flipped_cap ? s->nflipped : s->flipped_cap;
  return s->flipped;
}

static void enter_stage(tdv_sim *s, tdv_sim_stage st) {
  if (s->hook) s->hook(s->hook_ctx, st);
}
const tdv_ltc *tdv_sim_ltc(const tdv_sim *s) { return tdv_measure_ltc(s->measure); }

/* The scene's parameters as the options of each stage. */
static void configure(tdv_sim *s) {
  const tdv_scene *sc = &s->scene;
  s->tension = tdv_tension_opts_default();
  s->tension.law = sc->law == TDV_SCENE_LAW_POWER ? TDV_LAW_POWER : TDV_LAW_POWER_CUTOFF;
  s->tension.n = sc->n;
  s->tension.cutoff = sc->cutoff;
  s->tension.rate = sc->passive_rate;
  s->tension.ring_rate = sc->ring_rate;
  s->tension.dt = sc->dt;
  if (sc->has_source) {
    s->tension.source_strength = sc->source_strength;
    s->tension.source_angle = sc->source_angle;
  }
  s->flatten = tdv_flatten_opts_default();
  s->flatten.mu_A = sc->mu_area;
  s->flatten.mu_collapse = sc->mu_collapse;
  s->flatten.gtol = sc->gtol;
  s->flatten.max_iter = sc->max_iter;
  s->flatten.predict = sc->predict;
  s->t1 = tdv_t1_opts_default();
  s->t1.threshold = sc->t1_threshold;
  s->t1.refractory = sc->t1_refractory;
  s->t1.observe = sc->events ? tdv_events_observe : NULL;
  s->elastic = sc->cells_model == TDV_CELLS_ELASTIC;
  s->exchange = sc->boundary == TDV_BOUNDARY_EXCHANGE;
  s->elastic_opts = tdv_elastic_opts_default();
  if (s->elastic) {
    tdv_elastic_opts *o = &s->elastic_opts;
    o->mu = sc->cells_mu;
    o->lambda = sc->cells_lambda;
    o->iso = sc->cells_iso;
    o->iso_angle = sc->cells_iso_angle;
    o->angle_penalty = sc->cells_angle_penalty;
    o->eps_shape = sc->cells_eps_shape;
    o->eps_angle = sc->cells_eps_angle;
    o->ring_modulus = sc->cells_ring_modulus;
    o->boundary_modulus = sc->cells_boundary_modulus;
    o->tol = sc->cells_tol;
    o->max_iter = sc->cells_max_iter;
    o->walls = !sc->has_walls ? TDV_WALLS_NONE
               : sc->walls_kind == 0 ? TDV_WALLS_SLIP_Y
                                     : TDV_WALLS_PINNED;
    o->wall_position = sc->walls_position;
    o->wall_weight = sc->walls_weight;
  }
}

/* The initial tension triangulation, its tensions and its boundary ring:
   a mesh file brings the ring it was written with (a static ring stays the
   one of its t = 0); a new patch takes the faces touching its boundary. */
static tdv_status build_initial(tdv_sim *s, tdv_err *err) {
  const tdv_scene *sc = &s->scene;
  if (sc->initial_kind == TDV_INITIAL_FILE) {
    tdv_mesh_io_faces faces;
    tdv_status st = tdv_mesh_io_read(sc->file, s->geo, &s->mesh, &s->fields, &faces, err);
    s->ring = faces.ring;
    s->file_cells = faces.cell_vertices;
    faces.ring = NULL;
    faces.cell_vertices = NULL;
    tdv_mesh_io_faces_free(&faces);
    /* a dynamic ring is the current topology's, whatever the file holds */
    if (st == TDV_OK && sc->ring == TDV_RING_DYNAMIC) tdv_tension_ring(s->mesh, s->ring);
    return st;
  }
  {
    tdv_init_opts o = tdv_init_opts_default();
    o.kind = sc->initial_kind == TDV_INITIAL_HARD_DISKS ? TDV_INIT_HARD_DISKS : TDV_INIT_LATTICE;
    o.nx = sc->nx;
    o.ny = sc->ny;
    o.shear = sc->shear;
    o.lattice_noise = sc->noise;
    o.disk_noise = sc->noise;
    o.rho = sc->rho;
    tdv_init_disks_reference_chains(o.rho, &o.n_chains, &o.chain_length);
    s->mesh = tdv_init_build(&o, s->geo, s->rng, err);
    if (!s->mesh) return err ? err->code : TDV_EINVAL;
    s->fields = tdv_fields_alloc(2 * s->mesh->ne, err);
    s->ring = tdvi_calloc((size_t)s->mesh->nf, 1, "boundary ring", err);
    if (!s->fields || !s->ring) return TDV_ENOMEM;
    tdv_fields_set_geometric(s->fields, s->mesh);
    tdv_tension_ring(s->mesh, s->ring);
  }
  return TDV_OK;
}

/* The free slots a boundary exchange takes its entering faces from: as
   many edge and face slots as the initial outline has edges (the mesh
   keeps every id, tdv_mesh.h).  The free half-edges' tensions are 0 and
   the free faces' ring flags 0 until a face enters. */
static tdv_status reserve_exchange_slots(tdv_sim *s, tdv_err *err) {
  const tdv_mesh *m = s->mesh;
  tdv_idx nb = 0;
  tdv_mesh *bigger;
  tdv_fields *fields;
  unsigned char *ring;
  for (tdv_idx e = 0; e < m->ne; e++) nb += !tdv_mesh_edge_interior(m, e);
  bigger = tdv_mesh_reserve(m, nb, nb, err);
  fields = tdv_fields_alloc(2 * (m->ne + nb), err);
  ring = tdvi_calloc((size_t)(m->nf + nb), 1, "boundary ring", err);
  if (!bigger || !fields || !ring) {
    tdv_mesh_free(bigger);
    tdv_fields_free(fields);
    free(ring);
    return err ? err->code : TDV_ENOMEM;
  }
  memcpy(fields->T, s->fields->T, 2 * (size_t)m->ne * sizeof *fields->T);
  memcpy(fields->Tp, s->fields->Tp, 2 * (size_t)m->ne * sizeof *fields->Tp);
  memcpy(ring, s->ring, (size_t)m->nf);
  tdv_mesh_free(s->mesh);
  tdv_fields_free(s->fields);
  free(s->ring);
  s->mesh = bigger;
  s->fields = fields;
  s->ring = ring;
  return TDV_OK;
}

static tdv_status alloc_workspaces(tdv_sim *s, tdv_err *err) {
  const tdv_mesh *m = s->mesh;
  tdv_idx e;
  s->backup = tdv_mesh_clone(m, err);
  if (!s->backup) return TDV_ENOMEM;
  s->backup_fields = tdv_fields_alloc(s->fields->nhe, err);
  s->flatten_ws = tdv_flatten_ws_alloc(m->nv, m->ne, m->nf, err);
  s->measure = tdv_measure_ws_alloc(m->nv, m->ne, m->nf, err);
  s->t1_ws = tdv_t1_ws_alloc(m->ne, err);
  s->cycles = tdv_cycles_alloc(m->nf, err);
  s->lbar = tdvi_calloc((size_t)m->ne, sizeof *s->lbar, "flattening targets", err);
  s->area_target = tdvi_calloc((size_t)m->nf, sizeof *s->area_target, "area targets", err);
  s->last_flip = tdvi_calloc((size_t)m->ne, sizeof *s->last_flip, "T1 refractory clock", err);
  s->cc = tdvi_calloc(2 * (size_t)m->nf, sizeof *s->cc, "cell vertices", err);
  /* One stage flips each edge a few times at most before the cap; the list
     keeps the first flipped_cap flips. */
  s->flipped_cap = m->ne;
  s->flipped = tdvi_calloc((size_t)s->flipped_cap, sizeof *s->flipped, "flip list", err);
  if (!s->backup_fields || !s->flatten_ws || !s->measure || !s->t1_ws || !s->cycles || !s->lbar || !s->area_target ||
      !s->last_flip || !s->cc || !s->flipped)
    return TDV_ENOMEM;
  if (s->elastic) {
    s->elastic_ws = tdv_elastic_ws_alloc(m, err);
    s->backup_cc = tdvi_calloc(2 * (size_t)m->nf, sizeof *s->backup_cc, "cell vertices", err);
    s->pins = tdvi_calloc(2 * (size_t)m->nv, sizeof *s->pins, "pinned cells", err);
    s->centroids = tdvi_calloc(2 * (size_t)m->nv, sizeof *s->centroids, "cell centroids", err);
    if (!s->elastic_ws || !s->backup_cc || !s->pins || !s->centroids) return TDV_ENOMEM;
    for (size_t i = 0; i < 2 * (size_t)m->nv; i++) s->pins[i] = NAN;
    s->t1.cells = s->cc;
  }
  if (s->scene.events) {
    if (!(s->events = tdv_events_alloc(m->ne, s->cycles, s->geo, err))) return TDV_ENOMEM;
    if (s->elastic) tdv_events_use_cells(s->events, s->cc);
    s->t1.observe_ctx = s->events;
  }
  for (e = 0; e < m->ne; e++) s->last_flip[e] = INT64_MIN;
  s->sizes[0] = m->nv;
  s->sizes[1] = m->ne;
  s->sizes[2] = m->nf;
  return TDV_OK;
}

/* The sim without its state: scene, options, the seeded generator. */
static tdv_sim *sim_new(const tdv_scene *sc, const tdv_geom *geo, tdv_err *err) {
  tdv_sim *s = tdvi_calloc(1, sizeof *s, "simulation", err);
  if (!s) return NULL;
  s->scene = *sc;
  s->geo = geo;
  configure(s);
  s->rng = tdvi_alloc_fault() ? NULL : gsl_rng_alloc(gsl_rng_mt19937);
  if (!s->rng) {
    TDV_FAIL(err, TDV_ENOMEM, "sim: out of memory for the random number generator");
    tdv_sim_free(s);
    return NULL;
  }
  gsl_rng_set(s->rng, (unsigned long)sc->seed);
  return s;
}

/* The problem of the cell-shape solve in the current state. */
static tdv_elastic_problem elastic_problem(const tdv_sim *s) {
  tdv_elastic_problem p = {s->mesh, s->ring, s->pins, &s->elastic_opts};
  return p;
}

/* The elastic model's first cell vertices: a mesh file's as they are (a
   restart continues with them), otherwise the solve from the
   circumcentres; then the cells pinned walls hold, and the check that
   slip walls leave cells between them (a scene error: exit 2). */
static tdv_status initial_cells(tdv_sim *s, tdv_err *err) {
  const tdv_mesh *m = s->mesh;
  const tdv_elastic_problem p = elastic_problem(s);
  tdv_status st = TDV_OK;
  if (s->file_cells)
    memcpy(s->cc, s->file_cells, 2 * (size_t)m->nf * sizeof *s->cc);
  else if ((st = tdv_voronoi_vertices(m, s->geo, s->cc, err)) == TDV_OK)
    st = tdv_elastic_solve(s->elastic_ws, &p, s->geo, s->cc, &s->elastic_report, err);
  if (st != TDV_OK) return st;
  if (s->elastic_opts.walls == TDV_WALLS_PINNED) {
    tdv_idx n;
    tdv_elastic_pin(m, s->cc, s->pins, &n);
  }
  if (s->elastic_opts.walls == TDV_WALLS_SLIP_Y &&
      tdv_elastic_cells_inside(m, s->cc, s->elastic_opts.wall_position) == 0)
    return TDV_FAIL(err, TDV_EPARSE, "%s = %g leaves no cell inside the walls",
                    s->scene.walls_position_where[0] ? s->scene.walls_position_where
                                                     : "[walls] position",
                    s->elastic_opts.wall_position);
  return TDV_OK;
}

tdv_sim *tdv_sim_alloc(const tdv_scene *sc, const tdv_geom *geo, tdv_err *err) {
  tdv_sim *s = sim_new(sc, geo, err);
  tdv_status st;
  if (!s) return NULL;
  st = build_initial(s, err);
  if (st == TDV_OK && s->exchange) st = reserve_exchange_slots(s, err);
  if (st == TDV_OK) st = tdv_tension_opts_check(&s->tension, err);
  if (st == TDV_OK) st = tdv_flatten_opts_check(&s->flatten, err);
  if (st == TDV_OK && s->elastic) st = tdv_elastic_opts_check(&s->elastic_opts, err);
  if (st == TDV_OK) st = alloc_workspaces(s, err);
  if (st == TDV_OK && s->elastic) st = initial_cells(s, err);
  if (st != TDV_OK) {
    tdv_sim_free(s);
    return NULL;
  }
  return s;
}

void tdv_sim_free(tdv_sim *s) {
  if (!s) return;
  gsl_rng_free(s->rng);
  tdv_mesh_free(s->mesh);
  tdv_mesh_free(s->backup);
  tdv_fields_free(s->fields);
  tdv_fields_free(s->backup_fields);
  free(s->ring);
  tdv_flatten_ws_free(s->flatten_ws);
  free(s->area_target);
  tdv_measure_ws_free(s->measure);
  tdv_t1_ws_free(s->t1_ws);
  tdv_cycles_free(s->cycles);
  free(s->lbar);
  free(s->last_flip);
  free(s->cc);
  free(s->flipped);
  tdv_events_free(s->events);
  tdv_elastic_ws_free(s->elastic_ws);
  free(s->backup_cc);
  free(s->pins);
  free(s->centroids);
  free(s->file_cells);
  free(s);
}

/* dst <- src for two meshes of the same sizes (flips never change sizes). */
static void copy_state(tdv_mesh *dst, tdv_fields *dfields, const tdv_mesh *src,
                       const tdv_fields *sfields) {
  size_t nv = (size_t)src->nv, nhe = 2 * (size_t)src->ne, nf = (size_t)src->nf;
  memcpy(dst->x, src->x, nv * sizeof *dst->x);
  memcpy(dst->y, src->y, nv * sizeof *dst->y);
  memcpy(dst->vert_he, src->vert_he, nv * sizeof *dst->vert_he);
  memcpy(dst->he_next, src->he_next, nhe * sizeof *dst->he_next);
  memcpy(dst->he_prev, src->he_prev, nhe * sizeof *dst->he_prev);
  memcpy(dst->he_orig, src->he_orig, nhe * sizeof *dst->he_orig);
  memcpy(dst->he_face, src->he_face, nhe * sizeof *dst->he_face);
  memcpy(dst->face_he, src->face_he, nf * sizeof *dst->face_he);
  memcpy(dfields->T, sfields->T, nhe * sizeof *dfields->T);
  memcpy(dfields->Tp, sfields->Tp, nhe * sizeof *dfields->Tp);
}

/* Every face strictly counter-clockwise after the flattening (exact sign):
   an inverted tension triangle has no force-balanced cell vertex. */
static tdv_status check_orientation(const tdv_sim *s, tdv_err *err) {
  const tdv_mesh *m = s->mesh;
  tdv_idx f;
  for (f = 0; f < m->nf; f++) {
    if (!tdv_mesh_face_live(m, f)) continue;
    tdv_idx h = m->face_he[f], a = m->he_orig[h], b = m->he_orig[m->he_next[h]],
            c = m->he_orig[m->he_prev[h]];
    double pa[2] = {m->x[a], m->y[a]}, pb[2] = {m->x[b], m->y[b]}, pc[2] = {m->x[c], m->y[c]};
    if (s->geo->orient2d(pa, pb, pc) <= 0)
      return TDV_FAIL(err, TDV_EDEGEN, "face %d (vertices %d %d %d) is inverted or flat", f, a,
                      b, c);
  }
  return TDV_OK;
}

/* Add the axes of the edges flipped in this step to the row's sums: the
   edge as it was before the flip (its endpoints in the topology of the
   step's start, which only the T1 stage changes), at the current positions.
   An edge flipped twice in one stage counts its first kite twice. */
static void add_flip_axes(tdv_sim *s) {
  tdv_idx n, i;
  const tdv_idx *fl = tdv_sim_last_flips(s, &n);
  for (i = 0; i < n; i++) {
    const tdv_idx a = s->backup->he_orig[2 * fl[i]], b = s->backup->he_orig[2 * fl[i] + 1];
    const double dx = s->mesh->x[b] - s->mesh->x[a], dy = s->mesh->y[b] - s->mesh->y[a];
    const double l2 = dx * dx + dy * dy;
    s->t1_cos_sum += (dx * dx - dy * dy) / l2;
    s->t1_sin_sum += 2 * dx * dy / l2;
  }
  s->t1_axes += n;
}

/* Prefix the message of a failed stage with the step and the stage name. */
static tdv_status stage_failed(tdv_sim *s, const char *stage, tdv_status st, tdv_err *err) {
  if (err) {
    /* The stage's message keeps as much of its text as fits after the
       prefix; truncation is accepted (the prefix matters most). */
    char inner[sizeof err->msg], prefix[64];
    size_t np;
    memcpy(inner, err->msg, sizeof inner);
    np = (size_t)snprintf(prefix, sizeof prefix, "step %lld %s: ", (long long)(s->step + 1),
                          stage);
    memcpy(err->msg, prefix, np);
    memcpy(err->msg + np, inner, sizeof err->msg - np - 1);
    err->msg[sizeof err->msg - 1] = '\0';
    err->code = st;
  }
  copy_state(s->mesh, s->fields, s->backup, s->backup_fields);
  if (s->elastic) memcpy(s->cc, s->backup_cc, 2 * (size_t)s->mesh->nf * sizeof *s->cc);
  s->nflipped = 0;
  if (s->events) tdv_events_start(s->events, s->step, (double)s->step * s->scene.dt);
  enter_stage(s, TDV_STAGE_DONE);
  return st;
}

/* PAPER: alg:tissue-sim -- the order of work in one step, written once. */
tdv_status tdv_sim_step(tdv_sim *s, tdv_err *err) {
  tdv_t1_report t1 = {0, 0};
  tdv_exchange_report exchanged = {0, 0, 0};
  tdv_gauge_map map;
  tdv_status st;
  copy_state(s->backup, s->backup_fields, s->mesh, s->fields);
  if (s->elastic) memcpy(s->backup_cc, s->cc, 2 * (size_t)s->mesh->nf * sizeof *s->cc);

  enter_stage(s, TDV_STAGE_TENSION);
  /* 1. Feedback on each triangle's own half-edge tensions (eq:tension-dyn);
        the boundary ring is homeostatic.  The static ring (the
        reference's) was fixed at t = 0; a dynamic one is the faces touching
        the boundary of the topology the previous step left. */
  st = tdv_tension_step(s->mesh, s->fields, s->ring, &s->tension, err);
  if (st != TDV_OK) return stage_failed(s, "tension", st, err);
  /* 2. Flattening: positions fit the targets, the mean of the two
        half-edges ([flatten] boundary_target says for boundary edges). */
  enter_stage(s, TDV_STAGE_FLATTEN);
  st = tdv_flatten_targets(s->mesh, s->fields, (tdv_boundary_target)s->scene.boundary_target,
                           s->lbar, err);
  /* the reference's absolute pull needs no array (bit for bit as before) */
  s->flatten.area_target = s->scene.area_pull == TDV_AREA_PULL_ABSOLUTE ? NULL : s->area_target;
  if (st == TDV_OK && s->flatten.area_target)
    st = tdv_flatten_area_targets(s->mesh, s->ring, (tdv_area_pull)s->scene.area_pull,
                                  s->flatten.A0, s->area_target, err);
  if (st == TDV_OK)
    st = tdv_flatten_solve(s->mesh, s->lbar, s->geo, &s->flatten, s->flatten_ws,
                           &s->flatten_report, err);
  if (st == TDV_OK) st = check_orientation(s, err);
  if (st != TDV_OK) return stage_failed(s, "flatten", st, err);
  /* 3. Intrinsic tensions relax toward the geometric lengths. */
  enter_stage(s, TDV_STAGE_RELAX);
  st = tdv_flatten_relax(s->mesh, s->fields, s->scene.relax, s->scene.dt, err);
  if (st != TDV_OK) return stage_failed(s, "relax", st, err);
  /* 4. Cell vertices.  Voronoi: the dual depends on the positions alone,
        so it is built when the state is measured; step 5 decides on the
        same positions with the exact in-circle predicate, the sign of the
        Voronoi interface length (eq:Delaunay).  Elastic: the cell vertices
        minimise the shape, angle and wall energy with the tension
        vertices fixed, warm-started from the previous step's. */
  if (s->elastic) {
    const tdv_elastic_problem p = elastic_problem(s);
    enter_stage(s, TDV_STAGE_CELLS);
    st = tdv_elastic_solve(s->elastic_ws, &p, s->geo, s->cc, &s->elastic_report, err);
    if (st != TDV_OK) return stage_failed(s, "cells", st, err);
  }
  /* 5. T1s: most negative interface first, handover onto the new edge;
        elastic: on the signed elastic interface, the flipped kite's two
        cell vertices rotated by 90 degrees as the next solve's start. */
  enter_stage(s, TDV_STAGE_T1);
  if (s->events) tdv_events_start(s->events, s->step + 1, (double)(s->step + 1) * s->scene.dt);
  st = tdv_t1_stage(s->mesh, s->fields, s->geo, &s->t1, s->step + 1, s->last_flip, s->flipped,
                    s->flipped_cap, s->t1_ws, &t1, err);
  if (st != TDV_OK) return stage_failed(s, "t1", st, err);
  s->nflipped = t1.flips;
  /* 5b. Boundary exchange: boundary faces whose cell vertex lies outside
        leave, corners past 3 pi / 2 take a face in (tdv_exchange.h). */
  if (s->exchange) {
    st = tdv_exchange_stage(s->mesh, s->fields, s->ring, s->last_flip, s->geo, &exchanged, err);
    if (st != TDV_OK) return stage_failed(s, "exchange", st, err);
  }
  /* 6. Gauge: the previous step's area, centre and orientation. */
  enter_stage(s, TDV_STAGE_GAUGE);
  st = tdv_gauge_apply(s->mesh, s->backup->x, s->backup->y, &map, err);
  if (st != TDV_OK) return stage_failed(s, "gauge", st, err);
  if (s->elastic) tdv_gauge_map_points(&map, s->cc, s->mesh->nf);
  /* The faces this step's flips recreated end one T1 cycle and start the
     next; the last thing that can fail, so a failure leaves the ring and
     the cycles as they were. */
  st = tdv_cycles_step(s->cycles, s->backup, s->mesh, s->geo, err);
  if (st != TDV_OK) return stage_failed(s, "cycles", st, err);
  if (s->scene.ring == TDV_RING_DYNAMIC) tdv_tension_ring(s->mesh, s->ring);

  enter_stage(s, TDV_STAGE_DONE);
  s->step++;
  s->t1_total += t1.flips;
  s->t1_since_row += t1.flips;
  s->refused_since_row += t1.refused;
  s->exchanges[0] += exchanged.exits;
  s->exchanges[1] += exchanged.entries;
  s->exchanges[2] += exchanged.refused;
  add_flip_axes(s);
  return TDV_OK;
}

tdv_status tdv_sim_measure(tdv_sim *s, tdv_sim_row *row, tdv_err *err) {
  tdv_measure ms;
  tdv_patch_shape patch;
  tdv_status st = tdv_sim_update_cells(s, err);
  double interval;
  if (st == TDV_OK) st = tdv_measure_take(s->measure, s->mesh, s->geo, s->cc, !s->measured, &ms, err);
  if (st == TDV_OK) st = tdv_measure_patch(s->mesh, s->ring, &patch, err);
  if (st != TDV_OK) return st;
  interval = (double)(s->step - s->step_at_row) * s->scene.dt;
  memset(row, 0, sizeof *row);
  row->step = s->step;
  row->t = (double)s->step * s->scene.dt;
  row->cells = ms.cells;
  row->t1_total = s->t1_total;
  row->t1_rate = interval > 0 ? (double)s->t1_since_row / ((double)ms.cells * interval) : 0;
  row->q = ms.q;
  row->N = ms.N;
  row->Q = ms.Q;
  row->theta = ms.theta;
  row->elongation = ms.elongation;
  row->aspect_ratio = ms.aspect_ratio;
  row->bowties = ms.bowties;
  row->flatten_residual = s->flatten_report.rms_edge;
  row->flatten_iterations = s->flatten_report.iterations;
  row->t1_refused = (tdv_idx)s->refused_since_row;
  row->perimeter = patch.perimeter;
  row->isoperimetric = patch.isoperimetric;
  row->ring_fraction = patch.ring_fraction;
  row->boundary_active = patch.boundary_active;
  row->boundary_obtuse = patch.boundary_obtuse;
  row->boundary_angle = patch.boundary_angle;
  tdv_cycles_result(s->cycles, &row->t1_cycles, &row->q_reset);
  if (s->t1_axes > 0) {
    row->t1_Nx = s->t1_cos_sum / (double)s->t1_axes;
    row->t1_Ny = s->t1_sin_sum / (double)s->t1_axes;
  }
  if (s->elastic) {
    row->elastic = 1;
    row->bowties = tdv_elastic_bowties(s->mesh, s->cc, s->geo);
    tdv_elastic_iso_strain(s->mesh, s->cc, s->centroids, &row->iso_strain, &row->iso_angle);
    row->elastic_energy = s->elastic_report.energy;
    row->elastic_residual = s->elastic_report.residual;
    row->elastic_iterations = s->elastic_report.iterations;
  }
  if (s->exchange) {
    row->exchange = 1;
    row->exits = s->exchanges[0];
    row->entries = s->exchanges[1];
    row->entries_refused = s->exchanges[2];
  }
  s->t1_cos_sum = s->t1_sin_sum = 0;
  s->t1_axes = 0;
  s->t1_since_row = 0;
  s->refused_since_row = 0;
  s->step_at_row = s->step;
  s->measured = 1;
  return TDV_OK;
}

#define ROW_COLUMNS                                                                             \
  "step,t,cells,t1_total,t1_rate,q,N,Q,theta,elongation,aspect_ratio,bowties,"                  \
  "flatten_residual,flatten_iterations,t1_refused,perimeter,isoperimetric,ring_fraction,"       \
  "boundary_active,boundary_obtuse,boundary_angle,t1_cycles,q_reset,t1_Nx,t1_Ny"

#define EXCHANGE_COLUMNS ",boundary_exits,boundary_entries,boundary_refused"

const char *tdv_sim_row_header(const tdv_sim *s) {
  if (s && s->exchange) return ROW_COLUMNS EXCHANGE_COLUMNS;
  return s && s->elastic ? ROW_COLUMNS
         ",iso_strain,iso_angle,elastic_energy,elastic_residual,elastic_iterations"
                         : ROW_COLUMNS;
}

tdv_status tdv_sim_row_write(FILE *out, const tdv_sim_row *r, tdv_err *err) {
  int n = fprintf(out,
                  "%lld,%.17g,%d,%lld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%.17g,%d,%d,"
                  "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%lld,%.17g,%.17g,%.17g",
                  (long long)r->step, r->t, r->cells, (long long)r->t1_total, r->t1_rate, r->q,
                  r->N, r->Q, r->theta, r->elongation, r->aspect_ratio, r->bowties,
                  r->flatten_residual, r->flatten_iterations, r->t1_refused, r->perimeter,
                  r->isoperimetric, r->ring_fraction, r->boundary_active, r->boundary_obtuse,
                  r->boundary_angle, (long long)r->t1_cycles, r->q_reset, r->t1_Nx, r->t1_Ny);
  if (n >= 0 && r->elastic)
    n = fprintf(out, ",%.17g,%.17g,%.17g,%.17g,%d", r->iso_strain, r->iso_angle,
                r->elastic_energy, r->elastic_residual, r->elastic_iterations);
  if (n >= 0 && r->exchange)
    n = fprintf(out, ",%lld,%lld,%lld", (long long)r->exits, (long long)r->entries,
                (long long)r->entries_refused);
  if (n >= 0) n = fputc('\n', out) == EOF ? -1 : 0;
  if (n < 0) return TDV_FAIL(err, TDV_EIO, "series: write failed: %s", strerror(errno));
  return TDV_OK;
}

const tdv_event *tdv_sim_last_events(const tdv_sim *s, tdv_idx *n) {
  *n = 0;
  return s->events ? tdv_events_list(s->events, n) : NULL;
}

tdv_status tdv_sim_update_cells(tdv_sim *s, tdv_err *err) {
  /* the elastic cell vertices are state, kept up to date by the step */
  return s->elastic ? TDV_OK : tdv_voronoi_vertices(s->mesh, s->geo, s->cc, err);
}

/* ---- checkpoint and resume ---------------------------------------------- */

/* The resolved scene as text (tdv_scene_write), the checkpoint's first
   block: a resumed run must have been given the scene it stopped with. */
static tdv_status scene_text(const tdv_scene *sc, char **text, size_t *len, tdv_err *err) {
  FILE *fp = tdvi_alloc_fault() ? NULL : open_memstream(text, len);
  tdv_status st;
  if (!fp) return TDV_FAIL(err, TDV_ENOMEM, "sim: no memory for the scene text");
  st = tdv_scene_write(fp, sc, err);
  if (fclose(fp) != 0 && st == TDV_OK) st = TDV_FAIL(err, TDV_ENOMEM, "sim: scene text");
  if (st != TDV_OK) {
    free(*text);
    *text = NULL;
  }
  return st;
}

/* items[0] the scene, then the state, then extra[nextra]. */
static tdv_status all_items(tdv_sim *s, char *scene, size_t scene_len,
                            const tdv_checkpoint_item *extra, size_t nextra,
                            tdv_checkpoint_item **items, size_t *n, tdv_err *err) {
  size_t ns = 0;
  tdv_status st;
  if (nextra && !extra) return TDV_FAIL(err, TDV_EINVAL, "sim: NULL extra items");
  *items = tdvi_calloc(1 + SIM_STATE_ITEMS + nextra, sizeof **items, "checkpoint items", err);
  if (!*items) return TDV_ENOMEM;
  (*items)[0] = (tdv_checkpoint_item){"scene", scene, scene_len};
  if ((st = state_items(s, *items + 1, &ns, err)) != TDV_OK) return st;
  for (size_t i = 0; i < nextra; i++) (*items)[1 + ns + i] = extra[i];
  *n = 1 + ns + nextra;
  return TDV_OK;
}

tdv_status tdv_sim_checkpoint(tdv_sim *s, const char *path, const tdv_checkpoint_item *extra,
                              size_t nextra, tdv_err *err) {
  char *scene = NULL;
  size_t len = 0, n = 0;
  tdv_checkpoint_item *items = NULL;
  tdv_status st = scene_text(&s->scene, &scene, &len, err);
  if (st == TDV_OK) st = all_items(s, scene, len, extra, nextra, &items, &n, err);
  if (st == TDV_OK) st = tdv_checkpoint_write(path, tdv_revision(), items, n, err);
  free(items);
  free(scene);
  return st;
}

/* The first line where two texts differ (1-based). */
static int first_difference(const char *a, size_t na, const char *b, size_t nb) {
  int line = 1;
  for (size_t i = 0; i < na && i < nb && a[i] == b[i]; i++) line += a[i] == '\n';
  return line;
}

/* The checkpoint c was written by this build for the scene of s. */
static tdv_status check_origin(const tdv_sim *s, const tdv_checkpoint *c, const char *path,
                               const char *scene, size_t len, tdv_err *err) {
  size_t saved_len = 0;
  const char *saved = tdv_checkpoint_find(c, "scene", &saved_len);
  if (strcmp(tdv_checkpoint_revision(c), tdv_revision()))
    return TDV_FAIL(err, TDV_EPARSE,
                    "sim: checkpoint %.200s was written by tdv %.40s, this is %.40s", path,
                    tdv_checkpoint_revision(c), tdv_revision());
  if (!saved)
    return TDV_FAIL(err, TDV_EPARSE, "sim: checkpoint %.200s holds no scene", path);
  if (saved_len != len || memcmp(saved, scene, len))
    return TDV_FAIL(err, TDV_EPARSE,
                    "sim: the scene %.200s differs from the one checkpoint %.200s was written "
                    "with (line %d of the resolved scene)",
                    s->scene.path, path, first_difference(saved, saved_len, scene, len));
  return TDV_OK;
}

/* The mesh, tensions and ring arrays of the checkpoint's sizes. */
static tdv_status alloc_state(tdv_sim *s, const tdv_checkpoint *c, const char *path,
                              tdv_err *err) {
  size_t bytes = 0;
  int32_t sz[3];
  const void *p = tdv_checkpoint_find(c, "sizes", &bytes);
  if (!p || bytes != sizeof sz)
    return TDV_FAIL(err, TDV_EPARSE, "sim: checkpoint %.200s holds no mesh sizes", path);
  memcpy(sz, p, sizeof sz);
  if (!(s->mesh = tdv_mesh_alloc_empty(sz[0], sz[1], sz[2], err))) return TDV_EPARSE;
  s->fields = tdv_fields_alloc(2 * s->mesh->ne, err);
  s->ring = tdvi_calloc((size_t)s->mesh->nf, 1, "boundary ring", err);
  return s->fields && s->ring ? TDV_OK : TDV_ENOMEM;
}

tdv_sim *tdv_sim_resume(const tdv_scene *sc, const tdv_geom *geo, const char *path,
                        const tdv_checkpoint_item *extra, size_t nextra, tdv_err *err) {
  tdv_sim *s = sim_new(sc, geo, err);
  tdv_checkpoint *c = NULL;
  tdv_checkpoint_item *items = NULL;
  char *scene = NULL;
  size_t len = 0, n = 0;
  tdv_status st = s ? TDV_OK : TDV_ENOMEM;
  if (st == TDV_OK && !(c = tdv_checkpoint_open(path, err))) st = err ? err->code : TDV_EIO;
  if (st == TDV_OK) st = scene_text(&s->scene, &scene, &len, err);
  if (st == TDV_OK) st = check_origin(s, c, path, scene, len, err);
  if (st == TDV_OK) st = alloc_state(s, c, path, err);
  if (st == TDV_OK) st = alloc_workspaces(s, err);
  if (st == TDV_OK) st = all_items(s, scene, len, extra, nextra, &items, &n, err);
  if (st == TDV_OK) st = tdv_checkpoint_fill(c, items, n, err);
  if (st == TDV_OK) st = tdv_mesh_check(s->mesh, geo, err);
  if (st == TDV_OK) st = tdv_flatten_ws_restore(s->flatten_ws, geo, err);
  free(items);
  free(scene);
  tdv_checkpoint_close(c);
  if (st != TDV_OK) {
    tdv_sim_free(s);
    return NULL;
  }
  return s;
}
