/*
** dem_spec: the params of the `dem` kind (one inclination from a packing),
** read and validated with field paths, and written back in canonical form
** (every default filled in).  The spec is documented in schemas/dem.schema.json
** and docs/dem-measurement.md.
**
** The readers of the parts are public so that the sweep kind can read the
** same contact, measurement and analysis blocks with the same rules:
**   cr_dem_spec_read_sim       contact law, time step, gravity, skin, floor,
**                              perturbation, seed, threads (dem_params)
**   cr_dem_spec_read_measure   averaging window, sampling, blocks, bins
**   cr_dem_spec_read_analysis  the "analysis" object (kink finder, surface
**                              flow criterion)
** Each reads keys of one JSON object (path is that object's JSON path) and
** leaves absent keys at their defaults.
*/
#ifndef CR_DEM_SPEC_H
#define CR_DEM_SPEC_H

#include <jansson.h>

#include "cr_error.h"
#include "dem.h"
#include "depth_bins.h"
#include "kind.h"
#include "transition.h"

/* Which u_x profile z_c, u_x(z_c), mu_c and the collapse use (issue 13
** item 4): the averaging window's (today's) or the whole-run, since-tilt
** one (engine/dem/analysis/since_tilt.h). */
typedef enum {
  CR_DEM_VELOCITY_AVERAGE_LAST = 0,
  CR_DEM_VELOCITY_SINCE_TILT = 1
} cr_dem_velocity_window;

/* "average_last", "since_tilt" (NULL-terminated, in enum order). */
extern const char *const cr_dem_velocity_window_names[];

typedef struct cr_dem_measure_spec {
  long long average_last_steps; /* window length, steps (<= steps) */
  long long sample_every;       /* steps between samples */
  long long blocks;             /* time blocks for error bars, >= 2 */
  long long bins;               /* number of depth bins (bin_width_d == 0) */
  double bin_width_d;           /* > 0: bin width in mean diameters */
  cr_dem_weighting weighting;
  int stress_kinetic;           /* add m (v - <v>)(v - <v>) */
  double min_grains;            /* per bin and sample, for a defined value */
  /* velocity_window (issue 13 item 4): read by
  ** cr_dem_spec_read_velocity_window, not by cr_dem_spec_read_measure */
  cr_dem_velocity_window velocity_window;
} cr_dem_measure_spec;

typedef struct cr_dem_analysis_spec {
  cr_dem_kink_opts kink;        /* z_min_m / z_max_m set at run time */
  double z_min_d;               /* kink search starts this high (mean d) */
  double surface_depth_d;       /* surface_u_x: mean over this top layer */
  double flow_inertial_min;     /* surface flow layer: I >= this ... */
  double flow_min_thickness_d;  /* ... over at least this thickness */
  int mu_field;                 /* friction profile of mu_c and the collapse:
                                ** CR_DEM_PF_MU_GRAIN ("per_grain", the
                                ** paper's) or CR_DEM_PF_MU ("bulk") */
} cr_dem_analysis_spec;

typedef struct cr_dem_angle_spec {
  dem_params sim;
  long long steps;
  cr_dem_measure_spec measure;
  cr_dem_analysis_spec analysis;
} cr_dem_angle_spec;

typedef enum { CR_DEM_PACKING_LAMMPS_DATA = 0, CR_DEM_PACKING_HDF5 = 1 } cr_dem_packing_format;

typedef struct cr_dem_kind_spec {
  cr_dem_packing_format packing_format;
  char packing_path[4096];      /* resolved against opts->base_dir */
  cr_dem_angle_spec angle;
} cr_dem_kind_spec;

void cr_dem_measure_spec_default(cr_dem_measure_spec *m);
void cr_dem_analysis_spec_default(cr_dem_analysis_spec *a);

int cr_dem_spec_read_sim(const json_t *obj, const char *path, dem_params *p,
                         cr_error *err);
/* steps: the run length the window must fit in. */
int cr_dem_spec_read_measure(const json_t *obj, const char *path,
                             long long steps, cr_dem_measure_spec *m,
                             cr_error *err);
int cr_dem_spec_read_analysis(const json_t *obj, const char *path,
                              cr_dem_analysis_spec *a, cr_error *err);
/* The "velocity_window" key of obj: "average_last" (default) or
** "since_tilt".  The one reader of the field for both kinds. */
int cr_dem_spec_read_velocity_window(const json_t *obj, const char *path,
                                     cr_dem_velocity_window *v, cr_error *err);

/* params.side_walls, read by both kinds with this one reader (absent:
** type DEM_WALLS_NONE, y periodic).  Flat walls: two planes with the
** grains' law and friction (NaN: the grains').  Rough walls: the same
** planes behind a layer of frozen grains, thickness_d mean diameters
** thick, that a dem_sweep's preparation builds (prepare.h); the dem kind
** passes allow_rough 0 and refuses them. */
#define CR_DEM_ROUGH_WALL_D 1.0
typedef struct cr_dem_side_walls_spec {
  dem_walls_kind type;
  double friction;     /* flat: >= 0, or NaN (the grains') */
  double thickness_d;  /* rough: wall grains' layer, in d_mean, (0, 5] */
} cr_dem_side_walls_spec;
int cr_dem_spec_read_side_walls(const json_t *params, int allow_rough,
                                cr_dem_side_walls_spec *w, cr_error *err);
/* The engine's planes for w: none, or flat at the box's y bounds (for
** rough walls behind the wall grains, with the grains' friction). */
void cr_dem_side_walls_planes(const cr_dem_side_walls_spec *w,
                              dem_side_walls *out);
/* Canonical form of walls (type != none): {"type": "flat", "friction":
** resolved} or {"type": "rough", "thickness_d": t}. */
json_t *cr_dem_side_walls_to_json(const cr_dem_side_walls_spec *w,
                                  double grains_friction);

/* The whole `dem` params object ("params").  With opts->allow_paths == 0 a
** packing path is refused. */
int cr_dem_kind_spec_read(const json_t *params, const cr_spec_opts *opts,
                          cr_dem_kind_spec *s, cr_error *err);

/* Canonical JSON of the parts and of the whole (new references).  Fields
** added after the canonical form was fixed (side_walls, velocity_window)
** are written only when they differ from their defaults, so that stored
** specs keep their hashes. */
json_t *cr_dem_sim_to_json(const dem_params *p);
json_t *cr_dem_measure_to_json(const cr_dem_measure_spec *m);
json_t *cr_dem_analysis_to_json(const cr_dem_analysis_spec *a);
json_t *cr_dem_kind_spec_to_json(const cr_dem_kind_spec *s);

#endif
