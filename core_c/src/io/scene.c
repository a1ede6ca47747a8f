/*
 * scene.c -- the schema, defaults and combination checks of the `tdv run`
 * scene.  Parsing itself is tdv_ini's; this file only says what the keys
 * are.  Defaults: those of the modules, from defaults.h (reference_code.md
 * §2.6, except [t1] threshold = 0, the paper's exact Delaunay criterion,
 * eq:Delaunay).
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "defaults.h"
#include "internal.h"
#include "tdv/tdv_elastic.h"
#include "tdv/tdv_flatten.h"
#include "tdv/tdv_init.h"
#include "tdv/tdv_scene.h"

#define OFF(field) offsetof(tdv_scene, field)

static const char *const initial_kinds[] = {"lattice", "hard_disks", "file", NULL};
static const char *const laws[] = {"power_cutoff", "power", NULL};
static const char *const ring_modes[] = {"static", "dynamic", NULL};
static const char *const boundary_modes[] = {"fixed", "exchange", NULL};
static const char *const boundary_targets[] = {"mean", "face", NULL};
static const char *const area_pulls[] = {"absolute", "mean", "ring_free", "ring_mean", NULL};
static const char *const predicate_modes[] = {"exact", "naive", NULL};
static const char *const construction_modes[] = {"double", "exact", NULL};
static const char *const cells_models[] = {"voronoi", "elastic", NULL};
static const char *const walls_kinds[] = {"slip_y", "pinned", NULL};

static const tdv_ini_section sections[] = {
    {"run", TDV_INI_ALWAYS, "seed, duration and output cadence"},
    {"initial", TDV_INI_ALWAYS, "initial tension triangulation"},
    {"tension", TDV_INI_ALWAYS, "local positive feedback, PAPER: eq:tension-dyn"},
    {"passive", TDV_INI_ALWAYS, "viscous (passive) tension, PAPER: app:passive_tension"},
    {"t1", TDV_INI_ALWAYS, "T1 criterion, PAPER: eq:Delaunay"},
    {"flatten", TDV_INI_ALWAYS, "least-squares flattening and relaxation"},
    {"geometry", TDV_INI_ALWAYS, "predicates and constructions (DESIGN 2)"},
    {"source", OFF(has_source), "external nematic source, PAPER: eq:tension-dyn-source"},
    {"cells", OFF(has_cells), "cell vertices: Voronoi, or the elastic energy (tdv_elastic.h)"},
    {"walls", OFF(has_walls), "walls of the elastic model (absent: free patch)"},
    {"output", TDV_INI_ALWAYS, "what a run writes besides series.csv and final.mesh"},
};

/* Ranges: wide enough for any physical use, narrow enough to refuse typos
   and values for which the model is undefined (no silent clamping). */
static const tdv_ini_key keys[] = {
    {"run", "seed", TDV_INI_INT, OFF(seed), 0, 2147483647, NULL, TDV_INI_REQUIRED,
     "seed of the run's random numbers (mt19937)"},
    {"run", "duration", TDV_INI_DOUBLE, OFF(duration), 0, 1e6, NULL, 0, "simulated time, tau"},
    {"run", "dt", TDV_INI_DOUBLE, OFF(dt), 1e-9, 1, NULL, 0, "time step, tau"},
    {"run", "output_every", TDV_INI_INT, OFF(output_every), 1, 1e9, NULL, 0,
     "steps between rows of series.csv"},
    {"initial", "kind", TDV_INI_CHOICE, OFF(initial_kind), 0, 0, initial_kinds, 0,
     "lattice | hard_disks | file"},
    {"initial", "nx", TDV_INI_INT, OFF(nx), 3, TDV_INIT_MAX_SIDE, NULL, 0,
     "points per row (lattice, disks)"},
    {"initial", "ny", TDV_INI_INT, OFF(ny), 3, TDV_INIT_MAX_SIDE, NULL, 0, "rows (lattice, disks)"},
    {"initial", "noise", TDV_INI_DOUBLE, OFF(noise), 0, 0.3, NULL, 0,
     "Gaussian noise per coordinate, mean edge lengths"},
    {"initial", "shear", TDV_INI_DOUBLE, OFF(shear), -0.9, 10, NULL, 0,
     "s: tension vertices mapped by diag(sqrt(1+s), 1/sqrt(1+s))"},
    {"initial", "rho", TDV_INI_DOUBLE, OFF(rho), 0.01, 0.9, NULL, 0, "hard disks: packing fraction"},
    {"initial", "file", TDV_INI_STRING, OFF(file), 0, TDV_SCENE_PATH_MAX, NULL, 0,
     "kind = file: path of a final.mesh to start from"},
    {"tension", "law", TDV_INI_CHOICE, OFF(law), 0, 0, laws, 0, "power_cutoff (code) | power (paper)"},
    {"tension", "n", TDV_INI_DOUBLE, OFF(n), 1, 20, NULL, 0, "feedback exponent"},
    {"tension", "cutoff", TDV_INI_DOUBLE, OFF(cutoff), 0, 10, NULL, 0,
     "saturation coefficient of power_cutoff"},
    {"passive", "rate", TDV_INI_DOUBLE, OFF(passive_rate), 0, 1e4, NULL, 0,
     "decay rate of passive tension, 1/tau"},
    {"passive", "ring_rate", TDV_INI_DOUBLE, OFF(ring_rate), 0, 1e4, NULL, 0,
     "homeostasis rate of the boundary ring, 1/tau (default: rate)"},
    {"passive", "ring", TDV_INI_CHOICE, OFF(ring), 0, 0, ring_modes, 0,
     "homeostatic boundary ring: static (faces touching the boundary at t = 0, "
     "by id; the reference's) | dynamic (recomputed every step)"},
    {"passive", "boundary", TDV_INI_CHOICE, OFF(boundary), 0, 0, boundary_modes, 0,
     "fixed (the outline keeps its vertices; the reference's) | exchange (a boundary "
     "face whose cell vertex lies outside leaves, a corner past 270 degrees takes one in)"},
    {"t1", "threshold", TDV_INI_DOUBLE, OFF(t1_threshold), 0, 10, NULL, 0,
     "0: exact in-circle criterion; > 0: flip when signed interface length <= value"},
    {"t1", "refractory", TDV_INI_INT, OFF(t1_refractory), 0, 1e9, NULL, 0,
     "steps before a flipped edge may flip again"},
    {"flatten", "relax", TDV_INI_DOUBLE, OFF(relax), 0, INFINITY, NULL, TDV_INI_ALLOW_INF,
     "intrinsic-to-geometric relaxation rate, 1/tau (inf: exact reset)"},
    {"flatten", "mu_area", TDV_INI_DOUBLE, OFF(mu_area), 0, 1e3, NULL, 0,
     "modulus of the pull of every triangle area toward sqrt(3)/4"},
    {"flatten", "mu_collapse", TDV_INI_DOUBLE, OFF(mu_collapse), 0, 1e3, NULL, 0,
     "modulus of the penalty on triangle areas below sqrt(3)/16 (anti-collapse)"},
    {"flatten", "boundary_target", TDV_INI_CHOICE, OFF(boundary_target), 0, 0, boundary_targets, 0,
     "target of a boundary edge: mean of its half-edges (reference) | face (its triangle's)"},
    {"flatten", "area_pull", TDV_INI_CHOICE, OFF(area_pull), 0, 0, area_pulls, 0,
     "target of the area pull: absolute sqrt(3)/4 (reference) | mean face area | ring_free | ring_mean"},
    {"flatten", "gtol", TDV_INI_DOUBLE, OFF(gtol), 1e-15, 1, NULL, 0,
     "convergence: max |gradient| of the flattening energy"},
    {"flatten", "max_iter", TDV_INI_INT, OFF(max_iter), 1, 100000, NULL, 0,
     "Newton solves before the run fails"},
    {"flatten", "predict", TDV_INI_INT, OFF(predict), 0, 1, NULL, 0,
     "1: each flattening starts from the last one's displacement added; 0: from the positions"},
    {"geometry", "predicates", TDV_INI_CHOICE, OFF(predicates), 0, 0, predicate_modes, 0,
     "exact | naive (plain doubles, not robust)"},
    {"geometry", "constructions", TDV_INI_CHOICE, OFF(constructions), 0, 0, construction_modes, 0,
     "double | exact (rounded once)"},
    {"source", "strength", TDV_INI_DOUBLE, OFF(source_strength), 0, 100, NULL, 0,
     "magnitude of the nematic source N_S, 1/tau"},
    {"source", "angle", TDV_INI_DOUBLE, OFF(source_angle), -7, 7, NULL, 0, "axis of N_S, radians"},
    {"cells", "model", TDV_INI_CHOICE, OFF(cells_model), 0, 0, cells_models, 0,
     "voronoi (circumcentres) | elastic (shape energy + angle penalty)"},
    {"cells", "mu", TDV_INI_DOUBLE, OFF(cells_mu), 0, 1e6, NULL, 0,
     "shear modulus of the shape term mu sum (S - S0)_ab^2"},
    {"cells", "lambda", TDV_INI_DOUBLE, OFF(cells_lambda), 0, 1e6, NULL, 0,
     "bulk modulus of the shape term lambda (tr(S - S0))^2"},
    {"cells", "iso", TDV_INI_DOUBLE, OFF(cells_iso), -0.99, 0.99, NULL, 0,
     "isogonal bias: S0 = sqrt3 R diag(1 - iso, 1 + iso) R^T"},
    {"cells", "iso_angle", TDV_INI_DOUBLE, OFF(cells_iso_angle), -7, 7, NULL, 0,
     "angle of R in S0, radians (0: cells elongate along y)"},
    {"cells", "angle_penalty", TDV_INI_DOUBLE, OFF(cells_angle_penalty), 0, 1e9, NULL, 0,
     "Lambda of the angle penalty Lambda (1 - e.t) per cell interface"},
    {"cells", "eps_shape", TDV_INI_DOUBLE, OFF(cells_eps_shape), 1e-12, 1, NULL, 0,
     "eps0: l l^T / sqrt(|l|^2 + eps0^2) in the shape tensor"},
    {"cells", "eps_angle", TDV_INI_DOUBLE, OFF(cells_eps_angle), 1e-12, 1, NULL, 0,
     "eps1: the interface normalised by sqrt(|u|^2 + eps1^2)"},
    {"cells", "ring_modulus", TDV_INI_DOUBLE, OFF(cells_ring_modulus), 0, 1e6, NULL, 0,
     "factor on the moduli of cells with a ring face"},
    {"cells", "boundary_modulus", TDV_INI_DOUBLE, OFF(cells_boundary_modulus), 0, 1e6, NULL, 0,
     "further factor on cells with a face touching the boundary"},
    {"cells", "tol", TDV_INI_DOUBLE, OFF(cells_tol), 1e-15, 1, NULL, 0,
     "converged when no cell vertex moves more than this in a step"},
    {"cells", "max_iter", TDV_INI_INT, OFF(cells_max_iter), 1, 100000, NULL, 0,
     "damped Newton iterations before the run fails"},
    {"walls", "kind", TDV_INI_CHOICE, OFF(walls_kind), 0, 0, walls_kinds, TDV_INI_REQUIRED,
     "slip_y (penalty beyond y = +-position) | pinned (boundary cells held)"},
    {"walls", "position", TDV_INI_DOUBLE, OFF(walls_position), 0, 1e6, NULL, 0,
     "slip_y: |y| of the two walls, tension units"},
    {"walls", "weight", TDV_INI_DOUBLE, OFF(walls_weight), 0, 1e12, NULL, 0,
     "penalty weight of the walls (a mean over the cells)"},
    {"output", "pictures", TDV_INI_INT, OFF(pictures), 0, 1, NULL, 0,
     "1: write first.png and final.png"},
    {"output", "events", TDV_INI_INT, OFF(events), 0, 1, NULL, 0,
     "1: write events.csv, one row per T1 flip (tdv_events.h)"},
    {"output", "frames", TDV_INI_INT, OFF(frames), 0, 1000000000, NULL, 0,
     "K > 0: a picture every K output rows in frames/, and movie.mp4 where ffmpeg is installed"},
};

static const tdv_ini_schema schema = {sections, sizeof sections / sizeof sections[0], keys,
                                      sizeof keys / sizeof keys[0]};

const tdv_ini_schema *tdv_scene_schema(void) { return &schema; }

tdv_scene tdv_scene_default(void) {
  tdv_scene sc;
  memset(&sc, 0, sizeof sc);
  sc.seed = 0;
  sc.duration = 2.5; /* 500 steps of the reference (reference §0) */
  sc.dt = TDV_DEFAULT_DT;
  sc.output_every = 10;
  sc.initial_kind = TDV_INITIAL_LATTICE;
  sc.nx = TDV_DEFAULT_NX;
  sc.ny = TDV_DEFAULT_NY;
  sc.noise = TDV_SCENE_NOISE_DEFAULT;
  sc.shear = TDV_DEFAULT_SHEAR;
  sc.rho = TDV_DEFAULT_RHO;
  sc.law = TDV_SCENE_LAW_POWER_CUTOFF;
  sc.n = TDV_DEFAULT_N;
  sc.cutoff = TDV_DEFAULT_CUTOFF;
  sc.passive_rate = TDV_DEFAULT_PASSIVE_RATE;
  sc.ring_rate = TDV_SCENE_RING_RATE_DEFAULT;
  sc.ring = TDV_RING_STATIC;
  sc.boundary = TDV_BOUNDARY_FIXED;
  sc.t1_threshold = TDV_SCENE_T1_THRESHOLD_DEFAULT;
  sc.t1_refractory = TDV_SCENE_T1_REFRACTORY_DEFAULT;
  sc.relax = TDV_DEFAULT_RELAX;
  sc.mu_area = TDV_DEFAULT_MU_AREA;
  sc.mu_collapse = TDV_DEFAULT_MU_COLLAPSE;
  sc.boundary_target = TDV_BOUNDARY_TARGET_MEAN;
  sc.area_pull = TDV_AREA_PULL_ABSOLUTE;
  sc.gtol = TDV_DEFAULT_GTOL;
  sc.max_iter = TDV_DEFAULT_MAX_ITER;
  sc.predict = 1;
  sc.predicates = TDV_PREDICATES_EXACT;
  sc.constructions = TDV_CONSTRUCTIONS_DOUBLE;
  sc.has_source = 0;
  sc.source_strength = 0;
  sc.source_angle = 0;
  {
    const tdv_elastic_opts el = tdv_elastic_opts_default();
    sc.has_cells = 0;
    sc.cells_model = TDV_CELLS_VORONOI;
    sc.cells_mu = el.mu;
    sc.cells_lambda = el.lambda;
    sc.cells_iso = el.iso;
    sc.cells_iso_angle = el.iso_angle;
    sc.cells_angle_penalty = el.angle_penalty;
    sc.cells_eps_shape = el.eps_shape;
    sc.cells_eps_angle = el.eps_angle;
    sc.cells_ring_modulus = el.ring_modulus;
    sc.cells_boundary_modulus = el.boundary_modulus;
    sc.cells_tol = el.tol;
    sc.cells_max_iter = el.max_iter;
    sc.has_walls = 0;
    sc.walls_kind = 0;
    sc.walls_position = el.wall_position;
    sc.walls_weight = el.wall_weight;
  }
  sc.pictures = 1;
  sc.events = 0;
  sc.frames = 0;
  sc.path = "(defaults)";
  return sc;
}

/* The reference perturbs lattices by 0.1 and hard-disk packings by 0.075
   (reference §6); an unset noise takes the value of the kind.  Its one k
   is both the passive decay and the ring's homeostasis rate (§2.6). */
static void resolve_defaults(tdv_scene *sc) {
  if (sc->noise == TDV_SCENE_NOISE_DEFAULT)
    sc->noise = sc->initial_kind == TDV_INITIAL_HARD_DISKS ? TDV_DEFAULT_DISK_NOISE
                                                           : TDV_DEFAULT_LATTICE_NOISE;
  if (sc->ring_rate == TDV_SCENE_RING_RATE_DEFAULT) sc->ring_rate = sc->passive_rate;
  if (sc->t1_threshold == TDV_SCENE_T1_THRESHOLD_DEFAULT)
    sc->t1_threshold = sc->cells_model == TDV_CELLS_ELASTIC ? TDV_DEFAULT_ELASTIC_T1_THRESHOLD
                                                            : TDV_DEFAULT_T1_THRESHOLD;
  if (sc->t1_refractory == TDV_SCENE_T1_REFRACTORY_DEFAULT)
    sc->t1_refractory = sc->cells_model == TDV_CELLS_ELASTIC ? TDV_DEFAULT_ELASTIC_T1_REFRACTORY
                                                             : TDV_DEFAULT_T1_REFRACTORY;
}

/* duration / dt this close to an integer K is K steps: the round-off of a
   decimal duration and dt (0.6 / 0.005 = 119.99999999999999), not a
   fraction of a step. */
#define STEPS_ROUNDOFF 1e-9

/* The combination checks of tdv_scene_finish.  A duration that is no whole
   number of steps is refused rather than rounded: the run would end at
   another time than the scene says (nothing is silently clamped). */
static tdv_status validate(const tdv_scene *sc, tdv_err *err) {
  const double steps = sc->duration / sc->dt;
  if (sc->dt > sc->duration && sc->duration > 0)
    return TDV_FAIL(err, TDV_EPARSE, "scene %s: [run] dt = %g exceeds duration = %g", sc->path,
                    sc->dt, sc->duration);
  if (fabs(steps - round(steps)) > STEPS_ROUNDOFF * fmax(1.0, steps))
    return TDV_FAIL(err, TDV_EPARSE,
                    "scene %s: [run] duration = %.17g is %.17g steps of dt = %.17g, not a whole "
                    "number: make duration a multiple of dt",
                    sc->path, sc->duration, steps, sc->dt);
  if (sc->initial_kind == TDV_INITIAL_FILE && sc->file[0] == '\0')
    return TDV_FAIL(err, TDV_EPARSE, "scene %s: [initial] kind = file needs [initial] file",
                    sc->path);
  if (sc->boundary == TDV_BOUNDARY_EXCHANGE && sc->cells_model == TDV_CELLS_ELASTIC)
    return TDV_FAIL(err, TDV_EPARSE,
                    "scene %s: [passive] boundary = exchange needs [cells] model = voronoi (the "
                    "elastic cell vertices of a face that enters are not defined)",
                    sc->path);
  if (sc->elastic_only_where[0] && sc->cells_model != TDV_CELLS_ELASTIC)
    return TDV_FAIL(err, TDV_EPARSE, "scene %s: %s needs [cells] model = elastic", sc->path,
                    sc->elastic_only_where);
  return TDV_OK;
}

/* Keys that mean something only in the elastic model: every key of
   [cells] but model, and every key of [walls]. */
static int elastic_only(const char *section, const char *key) {
  return !strcmp(section, "walls") || (!strcmp(section, "cells") && strcmp(key, "model"));
}

/* After loading: where the first elastic-only key and [walls] position
   were given (the earliest line), for tdv_scene_finish and the run. */
static void note_places(tdv_scene *sc, const char *path, const int *lines) {
  int first = 0;
  for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
    if (!lines[i]) continue;
    if (elastic_only(keys[i].section, keys[i].name) && (!first || lines[i] < first)) {
      first = lines[i];
      snprintf(sc->elastic_only_where, sizeof sc->elastic_only_where, "%s:%d: [%s] %s", path,
               lines[i], keys[i].section, keys[i].name);
    }
    if (!strcmp(keys[i].section, "walls") && !strcmp(keys[i].name, "position"))
      snprintf(sc->walls_position_where, sizeof sc->walls_position_where, "%s:%d: [walls] position",
               path, lines[i]);
  }
}

tdv_status tdv_scene_load(const char *path, tdv_scene *sc, tdv_err *err) {
  int lines[sizeof keys / sizeof keys[0]] = {0};
  tdv_status s = tdv_ini_load_file(path, &schema, sc, lines, err);
  if (s != TDV_OK) return s;
  sc->path = path;
  note_places(sc, path, lines);
  return TDV_OK;
}

tdv_status tdv_scene_set(tdv_scene *sc, const char *assignment, tdv_err *err) {
  /* The section and key as tdv_ini_set reads them: the first '.' ends the
     section, blanks around the parts are ignored. */
  char section[64] = "", key[64] = "";
  tdv_status s = tdv_ini_set(assignment, &schema, sc, err);
  if (s != TDV_OK) return s;
  if (sscanf(assignment, " %63[^.= ] . %63[^= ]", section, key) == 2) {
    if (elastic_only(section, key) && !sc->elastic_only_where[0])
      snprintf(sc->elastic_only_where, sizeof sc->elastic_only_where, "--set %s.%s", section, key);
    if (!strcmp(section, "walls") && !strcmp(key, "position"))
      snprintf(sc->walls_position_where, sizeof sc->walls_position_where, "--set walls.position");
  }
  return TDV_OK;
}

tdv_status tdv_scene_finish(tdv_scene *sc, tdv_err *err) {
  resolve_defaults(sc);
  return validate(sc, err);
}

tdv_status tdv_scene_write(FILE *out, const tdv_scene *sc, tdv_err *err) {
  return tdv_ini_write(out, &schema, sc, err);
}

long tdv_scene_steps(const tdv_scene *sc) { return lround(sc->duration / sc->dt); }
