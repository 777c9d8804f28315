/*
** dem_angle_measure: the measurement of one inclination, whichever engine
** made the frames: open the averaging window (bins, weighting and blocks
** from the measurement spec) and, once sampling is over, analyse it into a
** cr_dem_angle_result: depth profiles with delete-one-block jackknife
** errors, the kink z_c with u_x(z_c) and mu_c and their jackknife errors
** (z_c's including the scan resolution), the surface velocity and the
** surface flow layer.
**
** The `dem` kind's run (dem_angle.h) and both engines of the sweep (native
** samples, LAMMPS dump frames, windows reloaded from a finished angle) go
** through these functions, so an angle gives the same numbers whichever
** way it was run.
*/
#ifndef CR_DEM_ANGLE_MEASURE_H
#define CR_DEM_ANGLE_MEASURE_H

#include <stddef.h>

#include "cr_error.h"
#include "dem_spec.h"
#include "frame.h"
#include "profiles.h"
#include "since_tilt.h"
#include "transition.h"
#include "window.h"

typedef struct cr_dem_angle_result {
  cr_dem_profile profile;
  cr_dem_transition transition;
  double z_c_err_m, u_x_c_err_m_s, mu_c_err;  /* jackknife over blocks */
  double surface_u_x_m_s;           /* mean u_x over the top surface_depth_d */
  double surface_flow_thickness_m;  /* cr_dem_surface_flow_thickness */
  int flowing;                      /* thickness >= flow_min_thickness_d */
  int mu_field;                     /* profile field of mu_c and the
                                    ** collapse (analysis.mu_definition) */
  double d_mean_m, rho_kg_m3;       /* of the mobile grains */
  double timestep_s, sim_time_s;    /* resolved dt; simulated time at the end */
  long long steps;
  size_t n_grains, n_mobile;
  int resumed;                      /* 1 when it continued a checkpoint */
  /* whole-run velocities (velocity_window "since_tilt", since_tilt.h): on
  ** the profile's bins, NULL when not measured; velocity_window says which
  ** u_x profile the transition (z_c, u_x(z_c), mu_c) and the collapse used */
  cr_dem_velocity_window velocity_window;
  double *u_x_since_tilt_m_s, *u_x_since_tilt_err_m_s;
  double since_tilt_s;              /* simulated time from tilt to the end */
} cr_dem_angle_result;

/* The u_x profile the transition and the collapse use (profile.n bins). */
const double *cr_dem_angle_u_x_used(const cr_dem_angle_result *res);

/* Window options of the angle's measurement spec for frame f: n_bins bins
** of bin_width_d mobile-grain diameters from floor_z_m up, weighting,
** kinetic stress, average_last_steps / sample_every samples cut into
** `blocks` blocks, and the per-grain friction's load criterion for the
** contact law's friction mu_s, 1 / (3 sqrt(1 + mu_s^2)) (window.h).  0, or
** CR_EINVAL (field "params.packing") without mobile grains. */
int cr_dem_angle_window_opts(const cr_dem_angle_spec *spec,
                             const cr_dem_frame *f, double floor_z_m,
                             cr_dem_window_opts *o, cr_error *err);

/* Opens the averaging window of spec at frame `start` (the options above).
** Returns the window (cr_dem_window_destroy it) or NULL with err. */
cr_dem_window *cr_dem_angle_open_window(const cr_dem_angle_spec *spec,
                                        const cr_dem_frame *start,
                                        double floor_z_m, cr_error *err);

/* With velocity_window "since_tilt", the whole-run tracker of spec's run
** from the tilt frame (steps / sample_every samples in `blocks` blocks) in
** *out; NULL in *out otherwise.  0 or a cr_code. */
int cr_dem_angle_open_since_tilt(const cr_dem_angle_spec *spec,
                                 const cr_dem_frame *tilt,
                                 cr_dem_since_tilt **out, cr_error *err);

/* After a resume: CR_EIO when spec asks for since_tilt but the checkpoint
** carried no since-tilt record (in the open window w, or as tilt before
** it opened), else 0. */
int cr_dem_angle_check_resumed(const cr_dem_angle_spec *spec,
                               const cr_dem_window *w,
                               const cr_dem_since_tilt *tilt, cr_error *err);

/* Finishes w and analyses it.  d_mean_m and rho_kg_m3 are the mobile
** grains' mean diameter and density (cr_dem_frame_grain_means), given
** because a window reloaded from a file has no frame.  Fills the analysis
** fields of res (profile, transition and its errors, surface velocity and
** flow layer, flowing, d_mean_m, rho_kg_m3); the caller fills the run
** fields (steps, timestep_s, sim_time_s, grains, resumed).  On success the
** caller owns res->profile (cr_dem_angle_result_free).  0 or a cr_code. */
int cr_dem_angle_analyse_means(cr_dem_window *w, const cr_dem_angle_spec *spec,
                               double d_mean_m, double rho_kg_m3,
                               double floor_z_m, cr_dem_angle_result *res,
                               cr_error *err);

/* The same with the grain means taken from `last`, any frame of the run.
** CR_EINVAL (field "params.packing") when it has no mobile grains. */
int cr_dem_angle_analyse(cr_dem_window *w, const cr_dem_frame *last,
                         const cr_dem_angle_spec *spec, double floor_z_m,
                         cr_dem_angle_result *res, cr_error *err);

void cr_dem_angle_result_free(cr_dem_angle_result *res);

#endif
