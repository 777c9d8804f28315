/*
** since_tilt: whole-run velocities (issue 13 item 4; SI section 2 of the
** paper: "tracking individual particles for the full duration of each
** simulation, and also accounting for the periodic boundary condition").
**
** Each mobile grain's net x displacement from the tilt (the first frame of
** the angle's run) to the last sample, unwrapped across the periodic x
** boundary with the frames' image counts (frame.h), divided by the elapsed
** simulated time, is binned by depth on the averaging window's bins.
**
** Binning height: the grain's mean height over the run's samples (every
** sample_every steps from the tilt to the end).  The displacement over T is
** the time average of the grain's velocity along its path, so its time-
** averaged height is where that velocity belongs; a creeping grain barely
** moves in z and any choice agrees, but a grain of the flowing surface
** layer that diffused up or down would be put at the wrong depth by its
** final (or initial) height.  The same rule as the averaging window's
** displacement velocity per block (window.h).
**
** Error bars: the run is cut into the same number of time blocks as the
** averaging window (block b ends at sample floor((b+1) S / B) of the S
** planned samples) and each grain's displacement per block is kept, so the
** delete-one-block jackknife of every bin (and of z_c, u_x(z_c), mu_c, with
** the window's block b deleted at the same time for mu) works as for the
** averaged profile.  The bin weights stay those of the whole-run mean
** heights when a block is deleted: only the velocities change.
*/
#ifndef CR_DEM_SINCE_TILT_H
#define CR_DEM_SINCE_TILT_H

#include <hdf5.h>
#include <stddef.h>

#include "cr_error.h"
#include "depth_bins.h"
#include "frame.h"

typedef struct cr_dem_since_tilt cr_dem_since_tilt;

/* Starts tracking at the tilt frame: `samples` samples will follow, cut
** into `blocks` blocks (1 <= blocks <= samples). */
cr_dem_since_tilt *cr_dem_since_tilt_create(const cr_dem_frame *tilt,
                                            size_t samples, size_t blocks,
                                            cr_error *err);
void cr_dem_since_tilt_destroy(cr_dem_since_tilt *t);

/* One sample; the frame holds the same grains (by id), later in time. */
int cr_dem_since_tilt_sample(cr_dem_since_tilt *t, const cr_dem_frame *f,
                             cr_error *err);

/* Samples taken, blocks closed (a last partial block is closed by the
** profile functions' callers through cr_dem_since_tilt_finish). */
size_t cr_dem_since_tilt_samples(const cr_dem_since_tilt *t);
size_t cr_dem_since_tilt_blocks(const cr_dem_since_tilt *t);
int cr_dem_since_tilt_finish(cr_dem_since_tilt *t, cr_error *err);
/* Simulated time from the tilt to the last sample, s. */
double cr_dem_since_tilt_elapsed_s(const cr_dem_since_tilt *t);

/* u_x per bin of b, m/s: sum_g w_gk D_g / (T sum_g w_gk), D_g the net
** unwrapped displacement (the exact x_last - x_tilt for skip < 0, minus the
** grain's displacement in block `skip` otherwise, with T less that block's
** duration).  NaN where a bin holds fewer than min_grains effective grains
** (sum of weight / grain volume).  -1 on out of memory. */
int cr_dem_since_tilt_estimate(const cr_dem_since_tilt *t, const cr_dem_bins *b,
                               double min_grains, long skip, double *u_m_s);
/* The full estimate and its delete-one-block jackknife standard error
** (NaN with fewer than 2 blocks or where a deleted estimate is NaN). */
int cr_dem_since_tilt_profile(const cr_dem_since_tilt *t, const cr_dem_bins *b,
                              double min_grains, double *u_m_s,
                              double *u_err_m_s);

/* Checkpoint save / restore in an open group (caller holds cr_h5_lock);
** a restored tracker continues bit-identically. */
int cr_dem_since_tilt_write_h5(const cr_dem_since_tilt *t, hid_t group,
                               cr_error *err);
cr_dem_since_tilt *cr_dem_since_tilt_read_h5(hid_t group, cr_error *err);
/* The same in a subgroup "since_tilt" of loc: put writes nothing for t
** NULL; get sets *t NULL when there is no such subgroup.  0 or a cr_code. */
int cr_dem_since_tilt_put(hid_t loc, const cr_dem_since_tilt *t, cr_error *err);
int cr_dem_since_tilt_get(hid_t loc, cr_dem_since_tilt **t, cr_error *err);

#endif
