/*
** window_impl: the accumulator's layout, shared by window.c (accumulation)
** and window_io.c (checkpoint save/restore).  Not for other users.
*/
#ifndef CR_DEM_WINDOW_IMPL_H
#define CR_DEM_WINDOW_IMPL_H

#include "window.h"

/* Kinetic-stress scratch per bin and sample: sum f, sum f v (3), sum f v v
** (6), with f = mass share of the grain in the bin. */
enum { KIN_F = 0, KIN_VX, KIN_VY, KIN_VZ, KIN_XX, KIN_YY, KIN_ZZ, KIN_XY,
       KIN_XZ, KIN_YZ, KIN_COUNT };

struct cr_dem_window {
  cr_dem_window_opts opts;
  cr_dem_bins bins;
  double top_m;
  size_t n_grains;
  long long *ids;       /* sorted grain ids; a grain's slot is its index */
  unsigned char *mobile;/* per slot, from the start frame */
  double *x0u;          /* unwrapped x at the current block's start */
  double *x_last;       /* unwrapped x at the latest sample */
  double *zsum;         /* sum of heights over the block's samples */
  double *radius;       /* per slot, from the start frame (sizes are fixed) */
  size_t *guess;        /* frame index -> slot, last seen (speeds lookup) */
  double t_block_start, t_last;
  size_t pending, pending_stress;
  double *cur;          /* CR_DEM_WQ_COUNT x n_bins sums of the open block */
  double *kin;          /* KIN_COUNT x n_bins scratch */
  double *vmean;        /* 3 x n_bins: this sample's bin mean velocities */
  long *wbin;           /* weight scratch for one grain */
  double *wval;
  size_t wcap;
  size_t n_blocks, blocks_cap;
  double *block_sum;    /* n_blocks x CR_DEM_WQ_COUNT x n_bins */
  double *block_dur;
  size_t *block_ns, *block_nss;
  cr_dem_since_tilt *since_tilt; /* adopted whole-run tracker, or NULL */
};

/* Allocates the per-grain (n) and per-bin (w->bins.n) arrays. */
int cr_dem_window_alloc_(cr_dem_window *w, size_t n, cr_error *err);
/* Grows the per-grain weight scratch for grains up to radius r. */
int cr_dem_window_scratch_(cr_dem_window *w, double r, cr_error *err);

#endif
