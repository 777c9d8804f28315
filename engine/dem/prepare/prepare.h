/*
** prepare: a packing for the inclined-layer runs, the paper's protocol (SI
** section 1) and in.incline's prep mode:
**   1. random non-overlapping insertion of N spheres, diameters uniform in
**      [d_min, d_max] (as in.incline draws them), into the periodic L_x x L_y
**      box above the floor, in a column of height H chosen so that the grains
**      fill insert_packing_fraction of it (largest grains first, random
**      sequential addition with a cell grid; if a grain finds no room after
**      max_attempts tries the column is raised by 5% and the search goes on,
**      so the achieved fraction, reported, can fall below the target);
**   2. raining from rest under gravity (theta = 0, floor wall on);
**   3. relaxation until the mean kinetic energy (translational + rotational)
**      per mobile grain is below ke_ratio * m_mean g d_mean, checked every
**      check_every steps once the free-fall time sqrt(2 H / g) has passed,
**      or until settle_s of simulated time (the time limit);
**   4. grains with centres below floor + base_height_d * d_mean become the
**      frozen rough base (type 2), and every velocity and angular velocity is
**      zeroed (in.incline does the same before write_data).
** Side walls (sim.side_walls flat): insertion keeps every centre in
** [R, L_y - R] and the rain and relaxation run between the two planes, so
** the packing rests against them.  Rough walls (rough_wall_d > 0, with the
** planes on): after step 3 the grains whose centres lie within
** rough_wall_d * d_mean of either plane freeze too (type 2), a layer of
** grains glued to each plane as the base is glued to the floor; the planes
** stay behind them in the runs so that nothing leaks through the gaps.
** The result is a dem_state ready for dem_lammps_data_write /
** dem_packing_write_h5 (cr_dem_prepare_write does both).
**
** Checkpoints: when ctx->checkpoint_dir is set, the settling loop writes
** CR_DEM_PREPARE_CHECKPOINT there every ctx->checkpoint_interval_s of wall
** time and at a cancel, and a later call with the same spec continues from
** it; the packing is then bit-identical to an uninterrupted preparation
** (same thread count).  The caller removes the file once it has stored the
** packing.
*/
#ifndef CR_DEM_PREPARE_H
#define CR_DEM_PREPARE_H

#include <stddef.h>
#include <stdint.h>

#include "cr_error.h"
#include "dem.h"
#include "run_ctx.h"

#define CR_DEM_PREPARE_CHECKPOINT "packing.prepare-checkpoint.h5"

typedef struct cr_dem_prepare_spec {
  size_t grains;
  double d_min_m, d_max_m;
  double density_kg_m3;
  double L_x_m, L_y_m;
  double insert_packing_fraction;  /* 0.4 */
  size_t max_attempts;             /* per grain before raising the column */
  dem_params sim;                  /* contact, dt, gravity, skin, threads;
                                   ** theta and perturbation are ignored */
  double settle_s;                 /* time limit */
  double ke_ratio;                 /* 1e-5 */
  long long check_every;           /* steps, 1000 */
  double base_height_d;            /* 1.2 */
  double rough_wall_d;             /* > 0: rough side walls this thick (d_mean;
                                   ** needs sim.side_walls); 0: none */
  uint64_t seed;
} cr_dem_prepare_spec;

typedef struct cr_dem_prepare_report {
  double insert_height_m;          /* column height used */
  double insert_packing_fraction;  /* achieved */
  long long steps;
  double settle_time_s;
  double ke_per_grain_J, ke_threshold_J;
  int reached_ke;                  /* 0: stopped by the time limit */
  size_t frozen;                   /* base and wall grains */
  size_t frozen_wall;              /* of which rough side walls' */
  double layer_top_m;              /* max (z + r) */
  double d_mean_m;
} cr_dem_prepare_report;

/* Defaults: the paper's grains (d 2.6-4.2 mm, 2500 kg/m^3), 0.4 insertion,
** 10000 attempts, settle 1 s, ke_ratio 1e-5, check every 1000, base 1.2 d,
** seed 1; sim from dem_params_default.  grains and the box must be set. */
void cr_dem_prepare_spec_default(cr_dem_prepare_spec *s);

/* Grain count for a settled layer depth_d mean diameters deep at packing
** fraction phi (the paper's settled ~0.6; in.incline uses 0.6). */
size_t cr_dem_prepare_grains_for_depth(double depth_d, double d_min_m,
                                       double d_max_m, double L_x_m,
                                       double L_y_m, double phi);

/* Steps 1-3 separately, for tests: random insertion into *out.  The cancel
** flag of ctx (may be NULL) is polled every few thousand tries:
** CR_ECANCELLED. */
int cr_dem_prepare_insert(const cr_dem_prepare_spec *s, const cr_run_ctx *ctx,
                          dem_state *out, cr_dem_prepare_report *rep, cr_error *err);

int cr_dem_prepare(const cr_dem_prepare_spec *s, const cr_run_ctx *ctx,
                   dem_state *out, cr_dem_prepare_report *rep, cr_error *err);

/* Writes the packing as HDF5 and/or LAMMPS data (either path may be NULL). */
int cr_dem_prepare_write(const dem_state *s, const char *h5_path,
                         const char *data_path, cr_error *err);

#endif
