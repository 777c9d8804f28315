/*
** dem_angle: one inclination from a packing, start to finish: run the native
** engine for `steps` steps at theta, measure over the last
** average_last_steps (window.h, sampled every sample_every steps), and
** analyse (profiles with jackknife errors, the kink z_c, u_x(z_c), mu_c with
** jackknife errors, the surface velocity and the surface flow layer): the
** window and the analysis are dem_angle_measure.h, shared with the sweep.
**
** The `dem` kind runs one of these.
** With a checkpoint path, the run saves the engine state and the window
** accumulator atomically every ctx->checkpoint_interval_s of wall time (and
** when cancelled), and resumes from that file if it exists, continuing bit
** for bit (same thread count).  The path's file is removed on success.
*/
#ifndef CR_DEM_ANGLE_H
#define CR_DEM_ANGLE_H

#include "cr_error.h"
#include "dem.h"
#include "dem_angle_measure.h"
#include "dem_spec.h"
#include "run_ctx.h"

/* Runs spec on *packing (taken over: zeroed on return, even on failure).
** final_out, when not NULL, receives the final state (dem_state_free it).
** Returns 0 or a cr_code with err set (CR_ECANCELLED on cancel). */
int cr_dem_angle_run(const cr_dem_angle_spec *spec, dem_state *packing,
                     const cr_run_ctx *ctx, const char *checkpoint_path,
                     dem_state *final_out, cr_dem_angle_result *res,
                     cr_error *err);

#endif
