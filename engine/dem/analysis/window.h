/*
** window: accumulation of one averaging window of a DEM run (issue 4 item
** 8; SI section 2 of the paper), from frames sampled every k steps.
**
** What is accumulated, per depth bin (depth_bins.h) and per time block:
**   - displacement-based velocity (the paper's method): each mobile grain's
**     unwrapped x displacement over the block divided by the block duration,
**     binned at the grain's mean height over the block's samples.  Start
**     positions are taken when the window opens and at each block boundary;
**     periodic x is undone with the image counts.  Right for creep, where
**     vibration swamps instantaneous velocities.
**   - instantaneous velocity v_x at every sample.
**   - stress: per-grain contact virial (frame.virial, LAMMPS convention) with
**     the sign flipped to compression positive, plus, when stress_kinetic is
**     set, the kinetic part m (v - <v>)(v - <v>) with <v> the bin's mass-
**     weighted mean velocity at that sample.  (LAMMPS `compute stress/atom
**     NULL virial` is contact only: compare with stress_kinetic = 0.)
**   - per-grain friction (the paper's definition, main text and SI 2): each
**     mobile grain's own ratio mu_i = -W_xz,i / ((W_xx,i + W_yy,i + W_zz,i)/3)
**     from its per-grain stress W_i (contact virial, plus, when
**     stress_kinetic is set, m (v - <v>)(v - <v>) about the mean velocity of
**     the bin holding its centre), averaged over grains and stress samples
**     with the grain's volume weights.  A ratio is taken only where it is
**     bounded: when tr(W)/3 >= grain_mu_min_load * |W| (Frobenius norm).
**     Contacts that push (normal force >= 0) with tangential force at most
**     mu_s times the normal one give tr(W)/3 >= |W| / (3 sqrt(1 + mu_s^2)),
**     and so does the kinetic part; only grains holding tensile normal
**     forces (the damping of unloading contacts) or none at all fall below,
**     and their ratio is a near 0/0 that swamps a bin's mean (seen in dense
**     flows).  The default 0 keeps every grain with a positive trace.
**     This average of ratios is not the ratio of the bin's averaged
**     stresses: equal weight per grain emphasises the lightly loaded,
**     randomly oriented contacts over the strong force chains.
**   - grain volume of all grains, frozen ones included (packing fraction),
**     and the effective number of mobile grains.
** Frozen (type 2) grains contribute to the packing fraction only.
**
** The window is cut into blocks of samples_per_block samples; block sums are
** kept separately so that profiles.h can give jackknife standard errors.
** A block is closed when it is full, and cr_dem_window_finish closes a last
** partial one.
*/
#ifndef CR_DEM_WINDOW_H
#define CR_DEM_WINDOW_H

#include <hdf5.h>
#include <stddef.h>

#include "cr_error.h"
#include "depth_bins.h"
#include "frame.h"
#include "since_tilt.h"

typedef struct cr_dem_window_opts {
  size_t n_bins;           /* used when bin_width_m <= 0 */
  double bin_width_m;      /* > 0: bins of this width instead */
  double z_lo_m;           /* bottom of bin 0 (0: the floor) */
  double z_hi_m;           /* top of the last bin; NAN: the top of the layer
                           ** when the window opens, max (z + r) over mobile
                           ** grains (raised to a whole number of bins when
                           ** bin_width_m is given) */
  cr_dem_weighting weighting;
  size_t samples_per_block;
  int stress_kinetic;
  double grain_mu_min_load;  /* see "per-grain friction" above; 0: none */
} cr_dem_window_opts;

/* 200 bins from the floor to the layer top, volume weighting, 10 samples per
** block, kinetic stress on. */
void cr_dem_window_opts_default(cr_dem_window_opts *o);

typedef struct cr_dem_window cr_dem_window;

/* Opens a window at frame `start` (its time and positions are the first
** block's start). */
cr_dem_window *cr_dem_window_create(const cr_dem_window_opts *o,
                                    const cr_dem_frame *start, cr_error *err);
void cr_dem_window_destroy(cr_dem_window *w);
/* Adds one sample; the frame must hold the same grains (by id) as start.
** Its time must be later than the block's start. */
int cr_dem_window_sample(cr_dem_window *w, const cr_dem_frame *f,
                         cr_error *err);
/* Closes a partial last block (if any samples are pending). */
int cr_dem_window_finish(cr_dem_window *w, cr_error *err);

/* Quantities summed per block and bin (see block_sum). */
enum {
  CR_DEM_WQ_W_DISP = 0,  /* sum of weights (m^3) for displacement velocity */
  CR_DEM_WQ_U_DISP,      /* sum of weight * displacement velocity */
  CR_DEM_WQ_W_INST,      /* sum over samples of mobile weights */
  CR_DEM_WQ_U_INST,      /* sum over samples of weight * v_x */
  CR_DEM_WQ_N_EFF,       /* sum over samples of weight / grain volume */
  CR_DEM_WQ_VOL_ALL,     /* sum over samples of weights of all grains */
  CR_DEM_WQ_S_XX,        /* sum over stress samples of (weight/V) W_ab,  */
  CR_DEM_WQ_S_YY,        /* W = -virial [+ kinetic], N m, compression +  */
  CR_DEM_WQ_S_ZZ,
  CR_DEM_WQ_S_XY,
  CR_DEM_WQ_S_XZ,
  CR_DEM_WQ_S_YZ,
  CR_DEM_WQ_W_GRAIN,     /* sum over stress samples of weights of grains
                         ** with a per-grain friction ratio */
  CR_DEM_WQ_MU_GRAIN,    /* sum of weight * mu_i */
  CR_DEM_WQ_COUNT
};

typedef struct cr_dem_window_block {
  double duration_s;       /* time from block start to its last sample */
  size_t n_samples;        /* samples in the block */
  size_t n_stress_samples; /* of which carried a virial */
  const double *sum;       /* CR_DEM_WQ_COUNT x n_bins, [q * n_bins + k] */
} cr_dem_window_block;

const cr_dem_bins *cr_dem_window_bins(const cr_dem_window *w);
double cr_dem_window_top_m(const cr_dem_window *w); /* layer top at start */
size_t cr_dem_window_block_count(const cr_dem_window *w); /* closed blocks */
int cr_dem_window_get_block(const cr_dem_window *w, size_t b,
                        cr_dem_window_block *out);
size_t cr_dem_window_pending_samples(const cr_dem_window *w);

/* Whole-run velocities (velocity_window "since_tilt", since_tilt.h): the
** window takes the tracker over (it is destroyed with the window), feeds it
** every sample after its own, and carries it through checkpoints and the
** finished angle's file.  NULL when none was adopted. */
void cr_dem_window_adopt_since_tilt(cr_dem_window *w, cr_dem_since_tilt *t);
cr_dem_since_tilt *cr_dem_window_since_tilt(const cr_dem_window *w);

/* Saves / restores the complete accumulator (for checkpoints) in an open
** HDF5 group; the caller holds cr_h5_lock.  A restored window continues
** bit-identically. */
int cr_dem_window_write_h5(const cr_dem_window *w, hid_t group, cr_error *err);
cr_dem_window *cr_dem_window_read_h5(hid_t group, cr_error *err);

#endif
