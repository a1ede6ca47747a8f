/*
 * tdv_scene.h -- the scene of `tdv run`: every model parameter in one plain
 * struct, loaded strictly from an INI file (tdv_ini.h).
 *
 * Sections and keys are a contract scripts rely on (DESIGN §5, issue "tdv
 * run").  Defaults are the reference code's values (reference_code.md
 * §2.6) except the T1 criterion, whose default is the paper's exact
 * Delaunay criterion (threshold 0).  A component whose section is absent is
 * not modelled: [source] (the external nematic field).  All other sections
 * always apply with their defaults.  Units: time in tau, tensions
 * dimensionless (mean edge length 1 at t = 0), angles in radians.
 */
#ifndef TDV_SCENE_H
#define TDV_SCENE_H

#include <stdio.h>

#include "tdv_geom.h"
#include "tdv_ini.h"
#include "tdv_status.h"

typedef enum tdv_initial_kind {
  TDV_INITIAL_LATTICE = 0,    /* perturbed triangular lattice, then shear */
  TDV_INITIAL_HARD_DISKS = 1, /* event-chain Monte Carlo hard disks */
  TDV_INITIAL_FILE = 2        /* a final.mesh of an earlier run */
} tdv_initial_kind;

typedef enum tdv_ring_mode {
  TDV_RING_STATIC = 0, /* the faces touching the boundary at t = 0, by id */
  TDV_RING_DYNAMIC = 1 /* the faces touching the boundary, every step */
} tdv_ring_mode;

typedef enum tdv_boundary_mode {
  TDV_BOUNDARY_FIXED = 0,   /* the outline keeps its vertices (the reference's) */
  TDV_BOUNDARY_EXCHANGE = 1 /* faces leave and enter at the boundary (tdv_exchange.h) */
} tdv_boundary_mode;

typedef enum tdv_tension_law_choice {
  TDV_SCENE_LAW_POWER_CUTOFF = 0, /* g = T^n - cutoff T^(n+1) - rate Tp (code) */
  TDV_SCENE_LAW_POWER = 1         /* f = Tbar (T / Tbar)^n (paper) */
} tdv_tension_law_choice;

#define TDV_SCENE_PATH_MAX 512

/** Marks "noise not given": it then resolves to the kind's reference value
 *  (lattice 0.1, hard disks 0.075) when the scene is loaded. */
#define TDV_SCENE_NOISE_DEFAULT (-1.0)

/** Marks "ring_rate not given": it then resolves to [passive] rate, the
 *  reference's single k (reference §2.6). */
#define TDV_SCENE_RING_RATE_DEFAULT (-1.0)

/** Mark "[t1] threshold / refractory not given": they then resolve to the
 *  model's default (Voronoi: the exact criterion, 0 and 0; elastic: the
 *  reference's 0.06 and 20 steps, since an in-circle test says nothing
 *  about elastic cells). */
#define TDV_SCENE_T1_THRESHOLD_DEFAULT (-1.0)
#define TDV_SCENE_T1_REFRACTORY_DEFAULT (-1)

typedef enum tdv_cells_model {
  TDV_CELLS_VORONOI = 0, /* circumcentres (the TDV model) */
  TDV_CELLS_ELASTIC = 1  /* the elastic energy (tdv_elastic.h) */
} tdv_cells_model;

/** Where a key was given, for messages about combinations: "path:line:
 *  [section] key" or "--set section.key"; "" when not given. */
#define TDV_SCENE_WHERE_MAX 600

typedef struct tdv_scene {
  /* [run] */
  int seed;          /* required; seeds the run's one gsl_rng (mt19937) */
  double duration;   /* tau */
  double dt;         /* tau */
  int output_every;  /* steps between rows of series.csv */
  /* [initial] */
  int initial_kind;  /* tdv_initial_kind */
  int nx, ny;        /* lattice: points per row, rows; hard disks: disks */
  double noise;      /* Gaussian noise per coordinate, lattice spacings */
  double shear;      /* s: diag(sqrt(1+s), 1/sqrt(1+s)) on tension vertices */
  double rho;        /* hard disks: packing fraction */
  char file[TDV_SCENE_PATH_MAX]; /* kind = file: the final.mesh to load */
  /* [tension] */
  int law;           /* tdv_tension_law_choice */
  double n;          /* feedback exponent */
  double cutoff;     /* saturation coefficient of power_cutoff */
  /* [passive] */
  double passive_rate; /* 1/tau: decay of passive tension */
  double ring_rate;    /* 1/tau: homeostasis of the boundary ring (= passive_rate
                          unless given) */
  int ring;            /* tdv_ring_mode of the homeostatic boundary ring */
  int boundary;        /* tdv_boundary_mode */
  /* [t1] */
  double t1_threshold; /* 0: exact in-circle; > 0: signed length <= value */
  int t1_refractory;   /* steps before a flipped edge may flip again */
  /* [flatten] */
  double relax;        /* 1/tau: intrinsic -> geometric relaxation; inf = reset */
  double mu_area;      /* modulus of the area pull toward A0 = sqrt(3)/4 */
  double mu_collapse;  /* modulus of the anti-collapse term below A0 / 4 */
  int boundary_target; /* tdv_boundary_target (tdv_flatten.h) */
  int area_pull;       /* tdv_area_pull (tdv_flatten.h) */
  double gtol;         /* stop when max |gradient| <= gtol */
  int max_iter;        /* Gauss-Newton iterations before TDV_ENOCONV */
  int predict;         /* 1: start from the last flattening's displacement
                          added (tdv_flatten_opts predict); 0: from the
                          positions, as before the predictor */
  /* [geometry] */
  int predicates;      /* tdv_predicates */
  int constructions;   /* tdv_constructions */
  /* [source] (optional component) */
  int has_source;
  double source_strength; /* |N_S|, 1/tau */
  double source_angle;    /* axis of N_S, radians */
  /* [cells] (optional; absent: the Voronoi model, at no cost) */
  int has_cells;
  int cells_model;        /* tdv_cells_model */
  double cells_mu, cells_lambda;  /* shape shear and bulk moduli */
  double cells_iso, cells_iso_angle; /* anisotropy of S0 and its axis, radians */
  double cells_angle_penalty;     /* Lambda of 1 - e.t */
  double cells_eps_shape, cells_eps_angle; /* length mollifiers */
  double cells_ring_modulus, cells_boundary_modulus; /* moduli pattern */
  double cells_tol;       /* largest cell-vertex move at convergence */
  int cells_max_iter;     /* damped Newton iterations before the run fails */
  /* [walls] (optional, elastic only; absent: free patch) */
  int has_walls;
  int walls_kind;         /* 0 slip_y, 1 pinned */
  double walls_position;  /* slip_y: |y| of the walls */
  double walls_weight;    /* penalty weight */
  char elastic_only_where[TDV_SCENE_WHERE_MAX]; /* first elastic-only key given */
  char walls_position_where[TDV_SCENE_WHERE_MAX]; /* where [walls] position was given */
  /* [output] */
  int pictures;        /* write first.png / final.png (1) or not (0) */
  int events;          /* write events.csv, one row per T1 (1) or not (0) */
  int frames;          /* K > 0: frames/frame_<i>.png every K output rows (0: none) */

  const char *path;    /* the file it was loaded from (labels messages) */
} tdv_scene;

/** The defaults (seed 0, which a file must override: [run] seed is
 *  required when loading; noise unresolved until load). */
tdv_scene tdv_scene_default(void);

/** The schema of the scene file (static storage). */
const tdv_ini_schema *tdv_scene_schema(void);

/** Load path over the defaults (sc from tdv_scene_default).  TDV_EIO /
 *  TDV_EPARSE with "<path>:<line>: ...".  sc->path points at path
 *  afterwards (the caller keeps it alive).  Call tdv_scene_finish after the
 *  command-line overrides. */
tdv_status tdv_scene_load(const char *path, tdv_scene *sc, tdv_err *err);

/** Apply one "section.key=value" override (same checks as the file). */
tdv_status tdv_scene_set(tdv_scene *sc, const char *assignment, tdv_err *err);

/** After load and overrides: resolve the defaults that depend on other keys
 *  (noise on the kind, ring_rate on rate), then the combination checks that
 *  a single key's range cannot express: dt <= duration; duration a whole
 *  number of steps of dt (to 1e-9 relative round-off; refused, not
 *  rounded); kind = file needs [initial] file; TDV_EPARSE naming the keys. */
tdv_status tdv_scene_finish(tdv_scene *sc, tdv_err *err);

/** Write the resolved scene (loads back to the same values). */
tdv_status tdv_scene_write(FILE *out, const tdv_scene *sc, tdv_err *err);

/** Number of steps the run makes: duration / dt (a whole number after
 *  tdv_scene_finish), rounded to remove its round-off. */
long tdv_scene_steps(const tdv_scene *sc);

#endif /* TDV_SCENE_H */
