/*
 * defaults.h -- the default value of every model parameter, in one place:
 * the modules' *_opts_default() (tension.c, flatten.c, t1.c,
 * init_lattice.c) and the run scene's defaults (io/scene.c) both take them
 * from here, so a scene that sets nothing runs the modules' defaults.
 * Values: reference_code.md §2.6 (the parameter table), except the T1
 * criterion (the paper's exact Delaunay criterion, eq:Delaunay).  Internal,
 * not installed.
 */
#ifndef TDV_DEFAULTS_H
#define TDV_DEFAULTS_H

/* Time step, tau: the reference's 500 steps of 2.5 tau. */
#define TDV_DEFAULT_DT 0.005

/* [tension] power_cutoff g = T^n - cutoff T^(n+1) - rate Tp (the code's). */
#define TDV_DEFAULT_N 4.0
#define TDV_DEFAULT_CUTOFF 0.3
/* [passive] rate, 1/tau: decay of Tp, and (unless [passive] ring_rate says
   otherwise) homeostasis of the ring: the reference's one k. */
#define TDV_DEFAULT_PASSIVE_RATE 6.0

/* [t1]: the exact in-circle criterion, no refractory period (the code's
   0.06 and 20 steps are scene choices). */
#define TDV_DEFAULT_T1_THRESHOLD 0.0
#define TDV_DEFAULT_T1_REFRACTORY 0
/* [t1] in the elastic model ([cells] model = elastic): the reference's
   signed-length threshold and re-flip ban (reference §4.1). */
#define TDV_DEFAULT_ELASTIC_T1_THRESHOLD 0.06
#define TDV_DEFAULT_ELASTIC_T1_REFRACTORY 20

/* [flatten]: area modulus, gradient tolerance relative to the mean target
   (why 1e-8: flatten.c), Newton solves before a step fails; relax, 1/tau:
   intrinsic to geometric tensions, e^-2 per step at dt = 0.005
   (reference §2.3). */
#define TDV_DEFAULT_MU_AREA 0.01
/* [flatten] mu_collapse: the anti-collapse modulus, the reference's
   100 mu_A (reference §3.1). */
#define TDV_DEFAULT_MU_COLLAPSE 1.0
#define TDV_DEFAULT_GTOL 1e-8
#define TDV_DEFAULT_MAX_ITER 50
#define TDV_DEFAULT_RELAX 400.0

/* [initial]: 26 x 42 (the reference's "bridge" packing, 1092 points),
   initial shear s = 0.2 (lattice and germ band, reference §6.4), Gaussian
   noise 0.1 on lattices and 0.075 on hard disks (§6), packing fraction
   0.7 of the disks. */
#define TDV_DEFAULT_NX 26
#define TDV_DEFAULT_NY 42
#define TDV_DEFAULT_SHEAR 0.2
#define TDV_DEFAULT_LATTICE_NOISE 0.1
#define TDV_DEFAULT_DISK_NOISE 0.075
#define TDV_DEFAULT_RHO 0.7

#endif /* TDV_DEFAULTS_H */
