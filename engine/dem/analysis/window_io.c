/*
** window_io: checkpoint save/restore of a window accumulator (see window.h),
** so that a resumed run's profiles are bit-identical to an uninterrupted one.
** Doubles are stored as IEEE binary64, which round-trips exactly.
*/
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "h5util.h"
#include "window_impl.h"

/* 2: per-grain friction sums (CR_DEM_WQ_W_GRAIN, MU_GRAIN); 3: may hold a
** "since_tilt" group (since_tilt.h).  Format 2 files are still read. */
#define WINDOW_FORMAT 3
#define WINDOW_FORMAT_OLDEST 2

static int put_attrs(const cr_dem_window *w, hid_t g) {
  const cr_dem_window_opts *o = &w->opts;
  int rc = 0;
  rc |= cr_h5_attr_int(g, "format", WINDOW_FORMAT);
  rc |= cr_h5_attr_int(g, "opt_n_bins", (long long)o->n_bins);
  rc |= cr_h5_attr_double(g, "opt_bin_width_m", o->bin_width_m);
  rc |= cr_h5_attr_double(g, "opt_z_lo_m", o->z_lo_m);
  rc |= cr_h5_attr_double(g, "opt_z_hi_m", o->z_hi_m);
  rc |= cr_h5_attr_int(g, "opt_weighting", (long long)o->weighting);
  rc |= cr_h5_attr_int(g, "opt_samples_per_block", (long long)o->samples_per_block);
  rc |= cr_h5_attr_int(g, "opt_stress_kinetic", o->stress_kinetic);
  rc |= cr_h5_attr_double(g, "opt_grain_mu_min_load", o->grain_mu_min_load);
  rc |= cr_h5_attr_int(g, "bins_n", (long long)w->bins.n);
  rc |= cr_h5_attr_double(g, "bins_z_lo_m", w->bins.z_lo_m);
  rc |= cr_h5_attr_double(g, "bins_dz_m", w->bins.dz_m);
  rc |= cr_h5_attr_double(g, "bins_area_m2", w->bins.area_m2);
  rc |= cr_h5_attr_double(g, "top_m", w->top_m);
  rc |= cr_h5_attr_double(g, "t_block_start_s", w->t_block_start);
  rc |= cr_h5_attr_double(g, "t_last_s", w->t_last);
  rc |= cr_h5_attr_int(g, "pending", (long long)w->pending);
  rc |= cr_h5_attr_int(g, "pending_stress", (long long)w->pending_stress);
  rc |= cr_h5_attr_int(g, "n_blocks", (long long)w->n_blocks);
  rc |= cr_h5_attr_int(g, "n_grains", (long long)w->n_grains);
  return rc ? -1 : 0;
}

static int put_sizes(hid_t g, const char *name, const size_t *v, size_t n) {
  long long *t = malloc(sizeof(long long) * (n ? n : 1));
  if (!t) return -1;
  for (size_t i = 0; i < n; i++) t[i] = (long long)v[i];
  int rc = cr_h5_write_ints(g, name, t, n, NULL, NULL);
  free(t);
  return rc;
}

int cr_dem_window_write_h5(const cr_dem_window *w, hid_t g, cr_error *err) {
  size_t n = w->n_grains, q = (size_t)CR_DEM_WQ_COUNT * w->bins.n;
  long long *mob = malloc(sizeof(long long) * (n ? n : 1));
  int rc = mob ? put_attrs(w, g) : -1;
  if (mob) for (size_t i = 0; i < n; i++) mob[i] = w->mobile[i];
  if (rc == 0) rc |= cr_h5_write_ints(g, "ids", w->ids, n, NULL, NULL);
  if (rc == 0) rc |= cr_h5_write_ints(g, "mobile", mob, n, NULL, NULL);
  if (rc == 0) rc |= cr_h5_write_doubles(g, "x0u", w->x0u, n, "m", NULL);
  if (rc == 0) rc |= cr_h5_write_doubles(g, "x_last", w->x_last, n, "m", NULL);
  if (rc == 0) rc |= cr_h5_write_doubles(g, "zsum", w->zsum, n, "m", NULL);
  if (rc == 0) rc |= cr_h5_write_doubles(g, "radius", w->radius, n, "m", NULL);
  if (rc == 0) rc |= cr_h5_write_doubles(g, "cur", w->cur, q, NULL, NULL);
  if (rc == 0)
    rc |= cr_h5_write_doubles(g, "block_sum", w->block_sum, q * w->n_blocks,
                              NULL, NULL);
  if (rc == 0)
    rc |= cr_h5_write_doubles(g, "block_dur", w->block_dur, w->n_blocks, "s",
                              NULL);
  if (rc == 0) rc |= put_sizes(g, "block_ns", w->block_ns, w->n_blocks);
  if (rc == 0) rc |= put_sizes(g, "block_nss", w->block_nss, w->n_blocks);
  if (rc == 0 && cr_dem_since_tilt_put(g, w->since_tilt, err) != 0) {
    free(mob);
    return -1;
  }
  free(mob);
  if (rc) return cr_error_set(err, CR_EIO, "", "window: checkpoint write failed"), -1;
  return 0;
}

static int get_size(hid_t g, const char *name, size_t *out) {
  long long v;
  if (cr_h5_read_attr_int(g, name, &v) != 0 || v < 0) return -1;
  *out = (size_t)v;
  return 0;
}

static int get_attrs(cr_dem_window *w, hid_t g, size_t *n) {
  cr_dem_window_opts *o = &w->opts;
  long long fmt = 0, weighting = 0, kin = 0;
  int rc = 0;
  rc |= cr_h5_read_attr_int(g, "format", &fmt);
  rc |= get_size(g, "opt_n_bins", &o->n_bins);
  rc |= cr_h5_read_attr_double(g, "opt_bin_width_m", &o->bin_width_m);
  rc |= cr_h5_read_attr_double(g, "opt_z_lo_m", &o->z_lo_m);
  rc |= cr_h5_read_attr_double(g, "opt_z_hi_m", &o->z_hi_m);
  rc |= cr_h5_read_attr_int(g, "opt_weighting", &weighting);
  rc |= get_size(g, "opt_samples_per_block", &o->samples_per_block);
  rc |= cr_h5_read_attr_int(g, "opt_stress_kinetic", &kin);
  rc |= cr_h5_read_attr_double(g, "opt_grain_mu_min_load", &o->grain_mu_min_load);
  rc |= get_size(g, "bins_n", &w->bins.n);
  rc |= cr_h5_read_attr_double(g, "bins_z_lo_m", &w->bins.z_lo_m);
  rc |= cr_h5_read_attr_double(g, "bins_dz_m", &w->bins.dz_m);
  rc |= cr_h5_read_attr_double(g, "bins_area_m2", &w->bins.area_m2);
  rc |= cr_h5_read_attr_double(g, "top_m", &w->top_m);
  rc |= cr_h5_read_attr_double(g, "t_block_start_s", &w->t_block_start);
  rc |= cr_h5_read_attr_double(g, "t_last_s", &w->t_last);
  rc |= get_size(g, "pending", &w->pending);
  rc |= get_size(g, "pending_stress", &w->pending_stress);
  rc |= get_size(g, "n_blocks", &w->n_blocks);
  rc |= get_size(g, "n_grains", n);
  if (rc || fmt < WINDOW_FORMAT_OLDEST || fmt > WINDOW_FORMAT || w->bins.n < 1 || o->samples_per_block < 1 ||
      (weighting != CR_DEM_WEIGHT_VOLUME && weighting != CR_DEM_WEIGHT_CENTRE))
    return -1;
  o->weighting = (cr_dem_weighting)weighting;
  w->bins.weighting = o->weighting;
  o->stress_kinetic = kin != 0;
  return 0;
}

static int get_ints(hid_t g, const char *name, long long **out, size_t n) {
  size_t m;
  if (cr_h5_read_ints(g, name, out, &m) != 0) return -1;
  if (m == n) return 0;
  free(*out);
  *out = NULL;
  return -1;
}

static int get_blocks(cr_dem_window *w, hid_t g) {
  size_t nb = w->n_blocks, q = (size_t)CR_DEM_WQ_COUNT * w->bins.n;
  size_t cap = nb ? nb : 1;
  w->block_sum = malloc(sizeof(double) * q * cap);
  w->block_dur = malloc(sizeof(double) * cap);
  w->block_ns = malloc(sizeof(size_t) * cap);
  w->block_nss = malloc(sizeof(size_t) * cap);
  if (!w->block_sum || !w->block_dur || !w->block_ns || !w->block_nss) return -1;
  w->blocks_cap = cap;
  long long *ns = NULL, *nss = NULL;
  int rc = cr_h5_read_doubles_exact(g, "block_sum", w->block_sum, q * nb);
  rc |= cr_h5_read_doubles_exact(g, "block_dur", w->block_dur, nb);
  if (rc == 0) rc |= get_ints(g, "block_ns", &ns, nb);
  if (rc == 0) rc |= get_ints(g, "block_nss", &nss, nb);
  for (size_t b = 0; rc == 0 && b < nb; b++) {
    w->block_ns[b] = (size_t)ns[b];
    w->block_nss[b] = (size_t)nss[b];
  }
  free(ns);
  free(nss);
  return rc;
}

static int get_grains(cr_dem_window *w, hid_t g, size_t n) {
  long long *ids = NULL, *mob = NULL;
  int rc = get_ints(g, "ids", &ids, n);
  if (rc == 0) rc = get_ints(g, "mobile", &mob, n);
  for (size_t i = 0; rc == 0 && i < n; i++) {
    w->ids[i] = ids[i];
    w->mobile[i] = mob[i] != 0;
  }
  free(ids);
  free(mob);
  if (rc == 0) rc |= cr_h5_read_doubles_exact(g, "x0u", w->x0u, n);
  if (rc == 0) rc |= cr_h5_read_doubles_exact(g, "x_last", w->x_last, n);
  if (rc == 0) rc |= cr_h5_read_doubles_exact(g, "zsum", w->zsum, n);
  if (rc == 0) rc |= cr_h5_read_doubles_exact(g, "radius", w->radius, n);
  if (rc == 0)
    rc |= cr_h5_read_doubles_exact(g, "cur", w->cur, (size_t)CR_DEM_WQ_COUNT * w->bins.n);
  return rc;
}

cr_dem_window *cr_dem_window_read_h5(hid_t g, cr_error *err) {
  cr_dem_window *w = calloc(1, sizeof *w);
  size_t n = 0;
  if (!w) {
    cr_error_set(err, CR_ENOMEM, "", "window: out of memory");
    return NULL;
  }
  int rc = get_attrs(w, g, &n);
  if (rc == 0) rc = cr_dem_window_alloc_(w, n, err) ? -2 : 0;
  if (rc == 0) rc = get_grains(w, g, n);
  if (rc == 0) rc = get_blocks(w, g);
  if (rc == 0) {
    double rmax = 0;
    for (size_t i = 0; i < n; i++) rmax = fmax(rmax, w->radius[i]);
    rc = cr_dem_window_scratch_(w, rmax, err) ? -2 : 0;
  }
  if (rc == 0 && cr_dem_since_tilt_get(g, &w->since_tilt, err) != 0) rc = -2;
  if (rc != 0) {
    if (rc == -1)
      cr_error_set(err, CR_EIO, "", "window: checkpoint is incomplete or corrupt");
    cr_dem_window_destroy(w);
    return NULL;
  }
  return w;
}
