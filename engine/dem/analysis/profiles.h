/*
** profiles: depth profiles with error bars from a closed averaging window
** (issue 4 item 8, SI sections 2 and 4).
**
** For each bin, from the window's block sums (window.h):
**   n_grains     mean effective number of mobile grains in the bin per sample
**   u_x          displacement-based mean downslope velocity, m/s (volume-
**                weighted = mass-weighted for one grain density)
**   u_x_inst     mean instantaneous downslope velocity, m/s
**   sigma_ab     stress, Pa, compression positive: sum of per-grain W_ab
**                (= -LAMMPS stress/atom virial [+ kinetic]) / bin volume,
**                averaged over stress samples
**   sigma_n      (sigma_xx + sigma_yy + sigma_zz) / 3, Pa
**   mu           -sigma_xz / sigma_n.  With compression positive and the
**                slope pulling +x, sigma_xz of a layer loaded by gravity is
**                negative (steady state: sigma_xz / sigma_zz = -tan theta),
**                so the minus makes mu the paper's positive friction
**                coefficient tau / sigma_n.
**   mu_grain     the paper's per-grain friction: the volume-weighted mean
**                over grains and stress samples of each grain's own ratio
**                -W_xz,i / (tr W_i / 3) (window.h).  Not equal to mu: a mean
**                of ratios weights lightly loaded grains as much as force
**                chains.
**   phi          packing fraction: grain volume (all grains, frozen base
**                included) in the bin / bin volume
**   shear_rate   du_x/dz by central differences of u_x (one-sided next to
**                an end or an undefined neighbour), 1/s
**   inertial     I = |shear_rate| d_mean / sqrt(sigma_n / rho)
** Bins with fewer than min_grains effective mobile grains per sample get NaN
** for everything but n_grains and phi.
**
** Errors: delete-one-block jackknife over the window's time blocks,
** se = sqrt((B-1)/B sum_b (q_(-b) - mean)^2), for every field (derived ones
** such as mu and I included, which is what makes their error bars honest).
** For plain means this equals the usual standard error of block means.
** NaN with fewer than 2 blocks, or when a deleted-block estimate is NaN.
*/
#ifndef CR_DEM_PROFILES_H
#define CR_DEM_PROFILES_H

#include <stddef.h>

#include "cr_error.h"
#include "frame.h"
#include "window.h"

enum {
  CR_DEM_PF_N_GRAINS = 0,
  CR_DEM_PF_U_X,
  CR_DEM_PF_U_X_INST,
  CR_DEM_PF_SIGMA_XX,
  CR_DEM_PF_SIGMA_YY,
  CR_DEM_PF_SIGMA_ZZ,
  CR_DEM_PF_SIGMA_XY,
  CR_DEM_PF_SIGMA_XZ,
  CR_DEM_PF_SIGMA_YZ,
  CR_DEM_PF_SIGMA_N,
  CR_DEM_PF_MU,
  CR_DEM_PF_MU_GRAIN,
  CR_DEM_PF_PHI,
  CR_DEM_PF_SHEAR_RATE,
  CR_DEM_PF_INERTIAL,
  CR_DEM_PF_COUNT
};

typedef struct cr_dem_field_info {
  const char *name;        /* dataset / JSON key, units in the name */
  const char *units;
  const char *description;
} cr_dem_field_info;

extern const cr_dem_field_info cr_dem_profile_fields[CR_DEM_PF_COUNT];

typedef struct cr_dem_profile_opts {
  double rho_kg_m3;   /* grain material density (inertial number) */
  double d_mean_m;    /* mean grain diameter (inertial number) */
  double min_grains;  /* default 1 */
} cr_dem_profile_opts;

typedef struct cr_dem_profile {
  size_t n;                          /* bins */
  double z_lo_m, dz_m, top_m;        /* bins and layer top at window start */
  double window_s;                   /* sum of block durations */
  size_t n_blocks, n_samples, n_stress_samples;
  double *z_m;                       /* bin centres, height above the floor */
  double *val[CR_DEM_PF_COUNT];
  double *err[CR_DEM_PF_COUNT];
  double *mem_;
} cr_dem_profile;

/* Mean diameter (number average) and density (total mass / total volume) of
** the mobile grains of a frame; -1 when there are none. */
int cr_dem_frame_grain_means(const cr_dem_frame *f, double *d_mean_m,
                             double *rho_kg_m3);

/* Profiles and jackknife errors of the window's closed blocks (call
** cr_dem_window_finish first).  p is filled (free with cr_dem_profile_free). */
int cr_dem_profile_compute(const cr_dem_window *w,
                           const cr_dem_profile_opts *o, cr_dem_profile *p,
                           cr_error *err);
void cr_dem_profile_free(cr_dem_profile *p);

/* The estimate with block `skip` left out (skip < 0: all blocks) into
** val[q][k] (caller-provided, CR_DEM_PF_COUNT arrays of n bins); for
** jackknifing quantities derived from whole profiles, such as z_c. */
int cr_dem_profile_estimate(const cr_dem_window *w,
                            const cr_dem_profile_opts *o, long skip,
                            double *const val[CR_DEM_PF_COUNT]);

/* Mean u_x of the surface layer: the bins that overlap the top depth_m of
** the layer (below the window's top_m) pooled into one, so the grains'
** displacement velocities over their weights, whatever the bin width.
** Averaging bin by bin left it undefined when bins thinner than a grain
** each held fewer than min_grains, as the sparse top bins of a small layer
** do; the threshold now applies to the pooled band.  NaN when the band
** holds fewer than o->min_grains grains per sample, or none.  Returns -1
** when out of memory, else 0. */
int cr_dem_profile_surface_u_x(const cr_dem_window *w,
                               const cr_dem_profile_opts *o, double depth_m,
                               double *u_x_m_s);

#endif
