/*
** since_tilt: per-grain net displacement from the tilt, its time blocks and
** its depth profile (see since_tilt.h).
*/
#include "since_tilt.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "h5util.h"
#include "free_all.h"

#define SINCE_TILT_FORMAT 1

struct cr_dem_since_tilt {
  size_t n;              /* grains */
  size_t planned, n_blocks_planned; /* S samples in B blocks */
  long long *ids;        /* sorted; a grain's slot is its index */
  unsigned char *mobile;
  double *radius;
  double *x_tilt;        /* unwrapped x at the tilt */
  double *x_block;       /* unwrapped x at the open block's start */
  double *x_last;        /* unwrapped x at the latest sample */
  double *zsum;          /* sum of heights over the samples */
  double *disp;          /* n x B: displacement in each closed block */
  double *block_dur;     /* B durations, s */
  size_t *guess;         /* frame index -> slot, last seen */
  size_t samples, blocks;
  double t_tilt, t_block, t_last;
};

static int cmp_ll(const void *a, const void *b) {
  long long x = *(const long long *)a, y = *(const long long *)b;
  return (x > y) - (x < y);
}

static long find_slot(const cr_dem_since_tilt *t, long long id) {
  long long *p = bsearch(&id, t->ids, t->n, sizeof(long long), cmp_ll);
  return p ? (long)(p - t->ids) : -1;
}

void cr_dem_since_tilt_destroy(cr_dem_since_tilt *t) {
  if (!t) return;
  CR_FREE_ALL(t->ids, t->mobile, t->radius, t->x_tilt, t->x_block, t->x_last,
              t->zsum, t->disp, t->block_dur, t->guess, t);
}

static cr_dem_since_tilt *alloc_tracker(size_t n, size_t samples, size_t blocks,
                                        cr_error *err) {
  cr_dem_since_tilt *t = calloc(1, sizeof *t);
  size_t m = n ? n : 1;
  if (t) {
    t->n = n;
    t->planned = samples;
    t->n_blocks_planned = blocks;
    t->ids = malloc(sizeof(long long) * m);
    t->mobile = calloc(m, 1);
    t->radius = calloc(m, sizeof(double));
    t->x_tilt = calloc(m, sizeof(double));
    t->x_block = calloc(m, sizeof(double));
    t->x_last = calloc(m, sizeof(double));
    t->zsum = calloc(m, sizeof(double));
    t->disp = calloc(m * blocks, sizeof(double));
    t->block_dur = calloc(blocks, sizeof(double));
    t->guess = calloc(m, sizeof(size_t));
  }
  if (!t || !t->ids || !t->mobile || !t->radius || !t->x_tilt || !t->x_block ||
      !t->x_last || !t->zsum || !t->disp || !t->block_dur || !t->guess) {
    cr_dem_since_tilt_destroy(t);
    cr_error_set(err, CR_ENOMEM, "", "since_tilt: out of memory");
    return NULL;
  }
  return t;
}

cr_dem_since_tilt *cr_dem_since_tilt_create(const cr_dem_frame *f,
                                            size_t samples, size_t blocks,
                                            cr_error *err) {
  if (f->n < 1 || blocks < 1 || samples < blocks) {
    cr_error_set(err, CR_EINVAL, "",
                 "since_tilt: %zu grains, %zu samples in %zu blocks", f->n,
                 samples, blocks);
    return NULL;
  }
  cr_dem_since_tilt *t = alloc_tracker(f->n, samples, blocks, err);
  if (!t) return NULL;
  for (size_t i = 0; i < f->n; i++) t->ids[i] = f->id[i];
  qsort(t->ids, f->n, sizeof(long long), cmp_ll);
  for (size_t i = 1; i < f->n; i++)
    if (t->ids[i] == t->ids[i - 1]) {
      cr_error_set(err, CR_EINVAL, "", "since_tilt: duplicate grain id %lld",
                   t->ids[i]);
      cr_dem_since_tilt_destroy(t);
      return NULL;
    }
  for (size_t i = 0; i < f->n; i++) {
    size_t s = (size_t)find_slot(t, f->id[i]);
    t->guess[i] = s;
    t->mobile[s] = (unsigned char)cr_dem_frame_mobile(f, i);
    t->radius[s] = f->radius[i];
    t->x_tilt[s] = t->x_block[s] = t->x_last[s] = cr_dem_frame_unwrapped_x(f, i);
  }
  t->t_tilt = t->t_block = t->t_last = f->t_s;
  return t;
}

/* The sample that ends block b: floor((b + 1) S / B). */
static size_t block_end(const cr_dem_since_tilt *t, size_t b) {
  return (size_t)(((unsigned long long)(b + 1) * t->planned) / t->n_blocks_planned);
}

static void close_block(cr_dem_since_tilt *t) {
  size_t b = t->blocks, B = t->n_blocks_planned;
  for (size_t s = 0; s < t->n; s++) {
    t->disp[s * B + b] = t->x_last[s] - t->x_block[s];
    t->x_block[s] = t->x_last[s];
  }
  t->block_dur[b] = t->t_last - t->t_block;
  t->t_block = t->t_last;
  t->blocks++;
}

int cr_dem_since_tilt_sample(cr_dem_since_tilt *t, const cr_dem_frame *f,
                             cr_error *err) {
  if (f->n != t->n || !(f->t_s > t->t_last) || t->samples >= t->planned)
    return cr_error_set(err, CR_EINVAL, "",
                        "since_tilt: sample %zu of %zu (%zu grains at %.17g s) "
                        "does not follow the last (%zu grains at %.17g s)",
                        t->samples + 1, t->planned, f->n, f->t_s, t->n,
                        t->t_last),
           -1;
  for (size_t i = 0; i < f->n; i++) {
    size_t s = t->guess[i];
    if (s >= t->n || t->ids[s] != f->id[i]) {
      long k = find_slot(t, f->id[i]);
      if (k < 0)
        return cr_error_set(err, CR_EINVAL, "",
                            "since_tilt: grain id %lld was not there at the tilt",
                            f->id[i]),
               -1;
      s = t->guess[i] = (size_t)k;
    }
    t->x_last[s] = cr_dem_frame_unwrapped_x(f, i);
    t->zsum[s] += f->z[i];
  }
  t->t_last = f->t_s;
  t->samples++;
  if (t->samples == block_end(t, t->blocks)) close_block(t);
  return 0;
}

size_t cr_dem_since_tilt_samples(const cr_dem_since_tilt *t) { return t->samples; }
size_t cr_dem_since_tilt_blocks(const cr_dem_since_tilt *t) { return t->blocks; }
double cr_dem_since_tilt_elapsed_s(const cr_dem_since_tilt *t) {
  return t->t_last - t->t_tilt;
}

int cr_dem_since_tilt_finish(cr_dem_since_tilt *t, cr_error *err) {
  if (t->samples == 0)
    return cr_error_set(err, CR_EINVAL, "", "since_tilt: no samples after the tilt"),
           -1;
  if (t->t_last > t->t_block && t->blocks < t->n_blocks_planned) close_block(t);
  return 0;
}

int cr_dem_since_tilt_estimate(const cr_dem_since_tilt *t, const cr_dem_bins *b,
                               double min_grains, long skip, double *u_m_s) {
  size_t nb = b->n, B = t->n_blocks_planned, span = 0;
  double T = t->t_last - t->t_tilt;
  if (skip >= 0) T -= t->block_dur[skip];
  for (size_t s = 0; s < t->n; s++)
    if (t->mobile[s]) {
      size_t m = cr_dem_bins_max_span(b, t->radius[s]);
      if (m > span) span = m;
    }
  double *sum = calloc(3 * nb + 1, sizeof(double));
  long *kb = malloc(sizeof(long) * (span ? span : 1));
  double *wv = malloc(sizeof(double) * (span ? span : 1));
  if (!sum || !kb || !wv) {
    free(sum);
    free(kb);
    free(wv);
    return -1;
  }
  double *wsum = sum, *usum = sum + nb, *neff = sum + 2 * nb;
  for (size_t s = 0; s < t->n; s++) {
    if (!t->mobile[s] || t->samples == 0) continue;
    double D = t->x_last[s] - t->x_tilt[s];
    if (skip >= 0) D -= t->disp[s * B + (size_t)skip];
    double r = t->radius[s], V = 4.0 / 3.0 * M_PI * r * r * r;
    size_t m = cr_dem_grain_weights(b, t->zsum[s] / (double)t->samples, r, kb,
                                    wv, span);
    for (size_t j = 0; j < m; j++) {
      size_t k = (size_t)kb[j];
      wsum[k] += wv[j];
      usum[k] += wv[j] * D;
      neff[k] += wv[j] / V;
    }
  }
  for (size_t k = 0; k < nb; k++)
    u_m_s[k] = (T > 0 && wsum[k] > 0 && neff[k] >= min_grains)
                   ? usum[k] / (T * wsum[k])
                   : NAN;
  free(sum);
  free(kb);
  free(wv);
  return 0;
}

int cr_dem_since_tilt_profile(const cr_dem_since_tilt *t, const cr_dem_bins *b,
                              double min_grains, double *u_m_s,
                              double *u_err_m_s) {
  size_t nb = b->n, B = t->blocks;
  if (cr_dem_since_tilt_estimate(t, b, min_grains, -1, u_m_s) != 0) return -1;
  for (size_t k = 0; k < nb; k++) u_err_m_s[k] = NAN;
  if (B < 2) return 0;
  double *jk = malloc(sizeof(double) * nb * B);
  if (!jk) return -1;
  for (size_t d = 0; d < B; d++)
    if (cr_dem_since_tilt_estimate(t, b, min_grains, (long)d, jk + d * nb) != 0) {
      free(jk);
      return -1;
    }
  for (size_t k = 0; k < nb; k++) {
    double mean = 0, ss = 0;
    for (size_t d = 0; d < B; d++) mean += jk[d * nb + k] / (double)B;
    for (size_t d = 0; d < B; d++)
      ss += (jk[d * nb + k] - mean) * (jk[d * nb + k] - mean);
    u_err_m_s[k] = isfinite(mean) ? sqrt(ss * (double)(B - 1) / (double)B) : NAN;
  }
  free(jk);
  return 0;
}

/* ------------------------------------------------------------ checkpoint */

int cr_dem_since_tilt_write_h5(const cr_dem_since_tilt *t, hid_t g,
                               cr_error *err) {
  size_t n = t->n, B = t->n_blocks_planned;
  long long *mob = malloc(sizeof(long long) * (n ? n : 1));
  int rc = mob ? 0 : -1;
  for (size_t i = 0; mob && i < n; i++) mob[i] = t->mobile[i];
  rc = rc || cr_h5_attr_int(g, "format", SINCE_TILT_FORMAT) ||
       cr_h5_attr_int(g, "n_grains", (long long)n) ||
       cr_h5_attr_int(g, "planned_samples", (long long)t->planned) ||
       cr_h5_attr_int(g, "planned_blocks", (long long)B) ||
       cr_h5_attr_int(g, "samples", (long long)t->samples) ||
       cr_h5_attr_int(g, "blocks", (long long)t->blocks) ||
       cr_h5_attr_double(g, "t_tilt_s", t->t_tilt) ||
       cr_h5_attr_double(g, "t_block_s", t->t_block) ||
       cr_h5_attr_double(g, "t_last_s", t->t_last) ||
       cr_h5_write_ints(g, "ids", t->ids, n, NULL, NULL) ||
       cr_h5_write_ints(g, "mobile", mob, n, NULL, NULL) ||
       cr_h5_write_doubles(g, "radius", t->radius, n, "m", NULL) ||
       cr_h5_write_doubles(g, "x_tilt", t->x_tilt, n, "m",
                           "unwrapped x at the tilt") ||
       cr_h5_write_doubles(g, "x_block", t->x_block, n, "m", NULL) ||
       cr_h5_write_doubles(g, "x_last", t->x_last, n, "m", NULL) ||
       cr_h5_write_doubles(g, "zsum", t->zsum, n, "m", NULL) ||
       cr_h5_write_doubles(g, "disp", t->disp, n * B, "m", NULL) ||
       cr_h5_write_doubles(g, "block_dur", t->block_dur, B, "s", NULL);
  free(mob);
  if (rc)
    return cr_error_set(err, CR_EIO, "", "since_tilt: checkpoint write failed"), -1;
  return 0;
}

static int get_size(hid_t g, const char *name, size_t *out) {
  long long v;
  if (cr_h5_read_attr_int(g, name, &v) != 0 || v < 0) return -1;
  *out = (size_t)v;
  return 0;
}

static int get_grains(cr_dem_since_tilt *t, hid_t g) {
  size_t n = t->n, B = t->n_blocks_planned, mi = 0, mm = 0;
  long long *ids = NULL, *mob = NULL;
  int rc = cr_h5_read_ints(g, "ids", &ids, &mi) ||
           cr_h5_read_ints(g, "mobile", &mob, &mm) || mi != n || mm != n;
  for (size_t i = 0; !rc && i < n; i++) {
    t->ids[i] = ids[i];
    t->mobile[i] = mob[i] != 0;
  }
  free(ids);
  free(mob);
  return rc || cr_h5_read_doubles_exact(g, "radius", t->radius, n) ||
                 cr_h5_read_doubles_exact(g, "x_tilt", t->x_tilt, n) ||
                 cr_h5_read_doubles_exact(g, "x_block", t->x_block, n) ||
                 cr_h5_read_doubles_exact(g, "x_last", t->x_last, n) ||
                 cr_h5_read_doubles_exact(g, "zsum", t->zsum, n) ||
                 cr_h5_read_doubles_exact(g, "disp", t->disp, n * B) ||
                 cr_h5_read_doubles_exact(g, "block_dur", t->block_dur, B)
             ? -1
             : 0;
}

cr_dem_since_tilt *cr_dem_since_tilt_read_h5(hid_t g, cr_error *err) {
  long long fmt = 0;
  size_t n = 0, S = 0, B = 0;
  if (cr_h5_read_attr_int(g, "format", &fmt) || fmt != SINCE_TILT_FORMAT ||
      get_size(g, "n_grains", &n) || get_size(g, "planned_samples", &S) ||
      get_size(g, "planned_blocks", &B) || n < 1 || B < 1 || S < B) {
    cr_error_set(err, CR_EIO, "", "since_tilt: checkpoint record is missing or corrupt");
    return NULL;
  }
  cr_dem_since_tilt *t = alloc_tracker(n, S, B, err);
  if (!t) return NULL;
  if (get_size(g, "samples", &t->samples) || get_size(g, "blocks", &t->blocks) ||
      cr_h5_read_attr_double(g, "t_tilt_s", &t->t_tilt) ||
      cr_h5_read_attr_double(g, "t_block_s", &t->t_block) ||
      cr_h5_read_attr_double(g, "t_last_s", &t->t_last) || t->samples > S ||
      t->blocks > B || get_grains(t, g)) {
    cr_error_set(err, CR_EIO, "", "since_tilt: checkpoint record is incomplete or corrupt");
    cr_dem_since_tilt_destroy(t);
    return NULL;
  }
  for (size_t i = 0; i < n; i++) t->guess[i] = i;
  return t;
}

int cr_dem_since_tilt_put(hid_t loc, const cr_dem_since_tilt *t, cr_error *err) {
  if (!t) return 0;
  hid_t g = cr_h5_group(loc, "since_tilt");
  if (g < 0) return cr_error_set(err, CR_EIO, "", "since_tilt: group failed");
  int rc = cr_dem_since_tilt_write_h5(t, g, err);
  H5Gclose(g);
  return rc ? err->code : 0;
}

int cr_dem_since_tilt_get(hid_t loc, cr_dem_since_tilt **t, cr_error *err) {
  *t = NULL;
  if (H5Lexists(loc, "since_tilt", H5P_DEFAULT) <= 0) return 0;
  hid_t g = H5Gopen2(loc, "since_tilt", H5P_DEFAULT);
  if (g < 0) return cr_error_set(err, CR_EIO, "", "since_tilt: group failed");
  *t = cr_dem_since_tilt_read_h5(g, err);
  H5Gclose(g);
  return *t ? 0 : err->code;
}
