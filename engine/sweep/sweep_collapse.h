/*
** sweep_collapse: what a sweep concludes over its angles, per perturbation
** amplitude (the paper's Figs. 3B, S2, S3), from the analysis library's fits
** (engine/dem/analysis/sweep_analysis.h):
**   - the collapse: every usable bin of every angle whose kink was found, as
**     (mu/mu_c, u_x/u_x(z_c)) of its own angle;
**   - the creep branch fit y = exp(k (x - 1)) on x < 1, and the flow branch
**     fit y = A (x - 1)^beta on CR_SWEEP_FLOW_X_LO < x, with beta_err the
**     leave-one-angle-out jackknife when 3 or more angles contribute (the
**     points of one angle are correlated), else the regression error;
**   - mu_c of the sweep: the mean of the angles' mu_c, with its standard
**     error over angles;
**   - mu/mu_c against the inertial number, bin by bin (Fig. S3);
**   - the bulk angle of repose: the smallest angle whose profile has a
**     surface flow layer (the dem kind's criterion: inertial number >=
**     analysis.flow_inertial_min over at least analysis.flow_min_thickness_d
**     mean diameters from the top down), with the largest angle below it
**     without one and their midpoint;
**   - with params.tilt.chain, theta_start (up) or theta_stop (down) of the
**     chain at this amplitude, by the same flags (sweep_hysteresis.h).
*/
#ifndef CR_SWEEP_COLLAPSE_H
#define CR_SWEEP_COLLAPSE_H

#include <hdf5.h>
#include <jansson.h>

#include "cr_error.h"
#include "dem_angle.h"
#include "sweep_analysis.h"
#include "sweep_hysteresis.h"
#include "sweep_spec.h"

/* Lower end of the flow-branch fit in mu/mu_c (sweep_analysis.h: just above
** 1 the data tend to 1 while the power law tends to 0). */
#define CR_SWEEP_FLOW_X_LO 1.05

typedef struct cr_sweep_collapse {
  double perturbation_m;
  size_t n_runs;                   /* angles at this amplitude */
  size_t n_finished;               /* ... that finished (have a result) */
  size_t runs_used;                /* ... with a kink (mu_c > 0) */
  size_t n;                        /* collapse points */
  double *x, *y;                   /* mu/mu_c, u_x/u_x(z_c) */
  double *point_theta_deg;
  int *point_run;
  size_t n_inertial;
  double *inertial, *mu_ratio, *inertial_theta_deg;
  cr_dem_creep_fit creep;
  int creep_ok;
  cr_dem_flow_fit flow;
  int flow_ok;
  double mu_c, mu_c_err;
  cr_dem_repose repose;
  cr_dem_velocity_window velocity_window; /* the u_x of z_c and the points */
  cr_sweep_hysteresis hysteresis;  /* tilt.chain: theta_start / theta_stop */
} cr_sweep_collapse;

/* res[k] is run k's result or NULL (failed / not run); only the runs at
** amplitude A are used. */
int cr_sweep_collapse_compute(const cr_sweep_spec *s, double A,
                              const cr_dem_angle_result *const *res,
                              cr_sweep_collapse *out, cr_error *err);
void cr_sweep_collapse_free(cr_sweep_collapse *c);

json_t *cr_sweep_collapse_to_json(const cr_sweep_collapse *c);
/* What the flow-branch fit used, or why it was not fitted (beta is NaN):
** written beside the NaNs of the HDF5 file. */
void cr_sweep_collapse_flow_reason(const cr_sweep_collapse *c, char *out, size_t n);
/* Why mu_c (or its spread) is missing: no angle, or one, with a transition. */
void cr_sweep_collapse_mu_c_reason(const cr_sweep_collapse *c, char *out, size_t n);
/* Why the repose angle is missing (NaN): no finished angle flows. */
void cr_sweep_collapse_repose_reason(const cr_sweep_collapse *c, char *out, size_t n);
/* Why flow_fit.beta_err_runs is missing beside a flow fit. */
#define CR_SWEEP_NO_JACKKNIFE                                                  \
  "the leave-one-angle-out error needs 3 or more angles in the flow fit"
/* Datasets and attributes in an open group (caller holds cr_h5_lock). */
int cr_sweep_collapse_write_h5(hid_t g, const cr_sweep_collapse *c);

#endif
