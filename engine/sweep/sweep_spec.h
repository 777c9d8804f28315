/*
** sweep_spec: the dem_sweep params, read and checked field by field.
**
** A spec is read in two stages.  cr_sweep_spec_read() checks every field on
** its own and the rules between fields that need no packing (ranges, the
** seconds-or-steps forms, diameters, box, theta list, engine, ranks).  Then
** the packing's geometry is known (from grains/box for a prepared packing,
** from the file for an uploaded one) and cr_sweep_spec_derive() resolves the
** time step, the step counts and the bin count, checks the rules that need
** them (averaging window within the run, grains that fit) and the server's
** limits on cost and then on MPI ranks, and fills spec->d.
** cr_sweep_spec_to_json() writes the canonical, fully-defaulted params (what
** the daemon stores and hashes); reading it back gives the same spec.
** Field names and units: docs/sweep.md, schemas/dem_sweep.schema.json.
*/
#ifndef CR_SWEEP_SPEC_H
#define CR_SWEEP_SPEC_H

#include <jansson.h>
#include <stdint.h>

#include "cr_error.h"
#include "dem_spec.h"
#include "kind.h"
#include "sweep_limits.h"

typedef enum { CR_SWEEP_ENGINE_NATIVE = 0, CR_SWEEP_ENGINE_LAMMPS = 1 } cr_sweep_engine;

typedef enum {
  CR_SWEEP_PACKING_PREPARE = 0, /* prepared once by this sweep */
  CR_SWEEP_PACKING_ID = 1,      /* uploaded / earlier sweep's, via resolver */
  CR_SWEEP_PACKING_FILE = 2     /* a local file (creepd run only) */
} cr_sweep_packing_source;

/* A duration given either in simulated seconds or in steps. */
typedef struct cr_sweep_span {
  int in_steps;     /* 1: steps given; 0: seconds given */
  double seconds;
  long long steps;
} cr_sweep_span;

/* The preparation protocol (engine/dem/prepare/prepare.h). */
typedef struct cr_sweep_prepare {
  cr_sweep_span settle;            /* time limit of raining and relaxing */
  double insert_packing_fraction;  /* random insertion, ~0.4 (paper) */
  double ke_ratio;                 /* stop when KE per grain < this m g d */
  double base_height_d;            /* grains below this height (d_mean) freeze */
  long long seed;                  /* insertion RNG */
} cr_sweep_prepare;

/* What the packing fixes, known after it is prepared or loaded. */
typedef struct cr_sweep_geometry {
  long long n_grains, n_mobile;
  double d_min_m, d_max_m, d_mean_m;
  double density_kg_m3;            /* of the smallest grain, for T_R */
  double L_x_m, L_y_m;
  dem_walls_kind side_walls;       /* what the packing was built for in y */
  dem_packing_step_figures step;       /* a loaded packing's fastest grains */
  int has_step_figures;                  /* 0: a packing this sweep prepares */
} cr_sweep_geometry;

/* Numbers resolved from the spec and the geometry. */
typedef struct cr_sweep_derived {
  cr_sweep_geometry geo;
  double timestep_s;
  double rayleigh_time_s;          /* of the smallest grain */
  long long settle_steps;          /* 0 with a loaded packing */
  long long run_steps, average_steps, sample_every_steps;
  double skin_m;
  double bin_width_m;              /* 0: bins counts fixed */
  double grain_steps;              /* the cost estimate */
} cr_sweep_derived;

/* Tilt history (params.tilt, docs/sweep.md "Tilt history"): how gravity
** turns to each angle's theta, and whether the angles run as a chain, each
** from the final state of the previous one in the list. */
typedef enum { CR_SWEEP_TILT_SUDDEN = 0, CR_SWEEP_TILT_RAMP = 1 } cr_sweep_tilt_mode;
typedef enum {
  CR_SWEEP_CHAIN_NONE = 0,         /* independent angles, from the packing */
  CR_SWEEP_CHAIN_UP = 1,           /* theta_deg ascending, one after another */
  CR_SWEEP_CHAIN_DOWN = 2          /* theta_deg descending */
} cr_sweep_chain;
typedef struct cr_sweep_tilt {
  cr_sweep_tilt_mode mode;
  double rate_deg_per_s;           /* ramp: deg per simulated second */
  cr_sweep_chain chain;
} cr_sweep_tilt;

#define CR_SWEEP_ID_MAX 128
#define CR_SWEEP_PATH_MAX 4096

typedef struct cr_sweep_spec {
  /* grains (prepare only) */
  int grains_by_depth;             /* 1: layer_depth_d given, else count */
  long long grain_count;
  double layer_depth_d, layer_packing_fraction;
  double d_min_m, d_max_m, density_kg_m3;
  /* box (prepare only), in d_mean; L_z_d 0: as high as the insertion needs */
  double L_x_d, L_y_d, L_z_d;
  dem_contact_params contact;      /* params.contact, read by its law */
  int floor_wall;
  double gravity_m_s2;
  int timestep_auto;
  double timestep_s, timestep_fraction;
  int skin_in_m;                   /* 1: skin_m given, else skin_d */
  double skin;
  /* packing */
  cr_sweep_packing_source packing;
  char packing_id[CR_SWEEP_ID_MAX];
  char packing_file[CR_SWEEP_PATH_MAX]; /* FILE: the path, resolved */
  char packing_path[CR_SWEEP_PATH_MAX]; /* FILE: under base_dir; ID: resolved */
  cr_sweep_prepare prepare;
  /* the runs */
  double *theta_deg;
  size_t n_theta;
  double *perturbation_m;
  size_t n_perturbation;
  long long perturbation_every;    /* steps */
  /* sparse, timed perturbation (issue 13 item 2; read_sparse_perturbation):
  ** dem_params.perturbation_fraction and _interval_s of every run */
  double perturbation_fraction;    /* (0, 1]; 1: every mobile grain */
  double perturbation_interval_s;  /* > 0: a kick every this many s instead
                                   ** of perturbation_every; 0: steps */
  long long perturbation_interval_steps; /* derive: round(interval / dt) */
  cr_sweep_span run, average;
  int samples_by_interval;         /* 1: sample_every given, else samples */
  long long samples;               /* samples per window ... */
  long long sample_every;          /* ... or steps between samples */
  long long blocks;                /* time blocks for the error bars */
  int bins_by_width;
  long long bins;
  double bin_width_d;
  int bin_weighting;               /* cr_dem_weighting: 0 volume, 1 centre */
  int stress_kinetic;              /* add the kinetic stress */
  double min_grains_per_bin;
  cr_dem_analysis_spec analysis;   /* params.analysis, the dem kind's rules */
  /* params.side_walls (the dem kind's reader): none = y periodic; flat or
  ** rough walls at y = 0 and L_y of a prepared packing, or at the y bounds
  ** of a packing built for the same walls */
  cr_dem_side_walls_spec side_walls;
  long long seed;
  cr_sweep_engine engine;
  long long threads_per_angle, mpi_ranks;
  double checkpoint_interval_s;    /* 0: the daemon's (ctx), else 300 s */
  /* velocity_window (issue 13 item 4): which u_x the transition and the
  ** collapse use; since_tilt is native only (read_velocity_window) */
  cr_dem_velocity_window velocity_window;
  /* tilt history (read_tilt); default sudden, no chain: today's sweep */
  cr_sweep_tilt tilt;
  cr_sweep_derived d;              /* after cr_sweep_spec_derive */
} cr_sweep_spec;

/* Reads params (may be NULL only to fail: the sweep needs a theta list and a
** run length).  On failure returns -1 with err naming the field. */
int cr_sweep_spec_read(const json_t *params, const cr_spec_opts *opts,
                       const cr_sweep_limits *limits, cr_sweep_spec *spec,
                       cr_error *err);
void cr_sweep_spec_free(cr_sweep_spec *spec);

/* Geometry a prepared packing will have (from grains and box). */
void cr_sweep_spec_planned_geometry(const cr_sweep_spec *spec,
                                    cr_sweep_geometry *geo);
/* Resolves and checks everything that depends on geo; fills spec->d. */
int cr_sweep_spec_derive(cr_sweep_spec *spec, const cr_sweep_geometry *geo,
                         const cr_sweep_limits *limits, cr_error *err);

/* Canonical params (new reference). */
json_t *cr_sweep_spec_to_json(const cr_sweep_spec *spec);

/* Presets (sweep_presets.c; docs/sweep.md, "Presets"): the params to read
** for a spec's "preset" and "params" (engine/common/presets.h: no preset,
** params as given; an unknown name, 422 on "preset" listing the names).
** New reference, or NULL with *err. */
json_t *cr_sweep_apply_preset(const json_t *params, const char *preset, cr_error *err);
/* Their names, NULL-terminated. */
extern const char *const cr_sweep_preset_names[];

/* Number of (theta, amplitude) runs and the pair of run k: theta-major, so
** run k = i_theta * n_perturbation + i_amplitude. */
size_t cr_sweep_spec_runs(const cr_sweep_spec *spec);
void cr_sweep_spec_run_pair(const cr_sweep_spec *spec, size_t k,
                            double *theta_deg, double *perturbation_m);

/* Tilt history of run k (tilt.chain: one chain per amplitude, its runs in
** the order of theta_deg).  prev_run: the run whose final state run k
** starts from, or (size_t)-1 when it starts from the packing; start_theta:
** the slope gravity turns from (the previous run's theta, else 0: the
** packing was settled level); ramp_steps (after derive): the steps of run
** k's ramp, 0 for a sudden tilt. */
size_t cr_sweep_spec_prev_run(const cr_sweep_spec *spec, size_t k);
double cr_sweep_spec_start_theta(const cr_sweep_spec *spec, size_t k);
long long cr_sweep_spec_ramp_steps(const cr_sweep_spec *spec, size_t k);

/* Rayleigh time of a sphere, s (the formula of dem_rayleigh_time_s). */
double cr_sweep_rayleigh_time_s(double radius_m, double density_kg_m3,
                                 double E_Pa, double poisson);
/* Mean volume of a sphere with diameter uniform in [d_min, d_max], m^3. */
double cr_sweep_mean_grain_volume_m3(double d_min_m, double d_max_m);

#endif
