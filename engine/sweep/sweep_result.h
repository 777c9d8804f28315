/*
** sweep_result: a sweep's results, as one HDF5 file and as the result JSON.
**
** HDF5 (units as attributes on every dataset):
**   /                        attrs kind, engine, params (canonical JSON),
**                            repose_angle_deg, beta, beta_err, mu_c, ...
**   /theta_deg=T/perturbation_m=A/   one group per run: the dem kind's
**                            layout (engine/dem/angle/dem_result.h: attrs
**                            theta_deg, timestep_s, steps, ...; groups
**                            profile/, transition/, normalized/) plus attrs
**                            engine, wall_s, state ("done" or "failed",
**                            then error)
**   /collapse/perturbation_m=A/      per amplitude: mu_over_mu_c,
**                            u_over_u_c, point_theta_deg, inertial_number,
**                            inertial_mu_over_mu_c, ...; attrs beta,
**                            beta_err, mu_c, repose_angle_deg, ...
**   /packing                 the packing every angle started from
** JSON: {"kind": "dem_sweep", "engine", "angles": [...], "collapse": {...},
**        "repose_angle_deg", "collapse_by_perturbation": [...], "packing",
**        "derived", "wall_s", "failed_angles", "partial"} (docs/sweep.md).
*/
#ifndef CR_SWEEP_RESULT_H
#define CR_SWEEP_RESULT_H

#include <jansson.h>

#include "cr_error.h"
#include "dem.h"
#include "dem_angle.h"
#include "prepare.h"
#include "sweep_collapse.h"
#include "sweep_spec.h"

typedef struct cr_sweep_run_outcome {
  int done;                          /* 1: res holds the result */
  const char *state;                 /* "done" "failed" "cancelled" "pending" */
  const char *error;                 /* failed: the message */
  const cr_dem_angle_result *res;
  const cr_dem_angle_spec *angle;
  const char *engine;
  double wall_s;
  const char *dir;                   /* the angle's work directory (its end state) */
} cr_sweep_run_outcome;

typedef struct cr_sweep_outcome {
  const cr_sweep_spec *spec;
  const json_t *params;              /* canonical */
  size_t n;
  const cr_sweep_run_outcome *runs;  /* run k */
  size_t n_collapses;                /* one per amplitude, spec order */
  const cr_sweep_collapse *collapses;
  const dem_state *packing;          /* may be NULL (not written then) */
  const cr_dem_prepare_report *prep; /* NULL unless prepared by this run */
  double wall_s;
  int partial;                       /* cancelled: only finished angles */
} cr_sweep_outcome;

int cr_sweep_result_write_h5(const char *path, const cr_sweep_outcome *o,
                             cr_error *err);
json_t *cr_sweep_result_json(const cr_sweep_outcome *o);

#endif
