/*
** window: per-block, per-bin accumulation of velocities, stresses and grain
** volume over an averaging window (see window.h).
*/
#include "window.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "window_impl.h"
#include "free_all.h"

void cr_dem_window_opts_default(cr_dem_window_opts *o) {
  o->n_bins = 200;
  o->bin_width_m = 0;
  o->z_lo_m = 0;
  o->z_hi_m = NAN;
  o->weighting = CR_DEM_WEIGHT_VOLUME;
  o->samples_per_block = 10;
  o->stress_kinetic = 1;
  o->grain_mu_min_load = 0;
}

static int cmp_ll(const void *a, const void *b) {
  long long x = *(const long long *)a, y = *(const long long *)b;
  return (x > y) - (x < y);
}

static long find_slot(const cr_dem_window *w, long long id) {
  size_t lo = 0, hi = w->n_grains;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (w->ids[mid] < id) lo = mid + 1;
    else hi = mid;
  }
  return (lo < w->n_grains && w->ids[lo] == id) ? (long)lo : -1;
}

static long slot_of(cr_dem_window *w, const cr_dem_frame *f, size_t i) {
  size_t g = w->guess[i];
  if (g < w->n_grains && w->ids[g] == f->id[i]) return (long)g;
  long s = find_slot(w, f->id[i]);
  if (s >= 0) w->guess[i] = (size_t)s;
  return s;
}

static double sphere_volume(double r) { return 4.0 / 3.0 * M_PI * r * r * r; }

void cr_dem_window_destroy(cr_dem_window *w) {
  if (!w) return;
  CR_FREE_ALL(w->ids, w->mobile, w->x0u, w->x_last, w->zsum, w->radius,
              w->guess, w->cur, w->kin, w->vmean, w->wbin, w->wval,
              w->block_sum, w->block_dur, w->block_ns, w->block_nss);
  cr_dem_since_tilt_destroy(w->since_tilt);
  free(w);
}

int cr_dem_window_alloc_(cr_dem_window *w, size_t n, cr_error *err) {
  size_t nb = w->bins.n;
  w->n_grains = n;
  w->ids = malloc(sizeof(long long) * (n ? n : 1));
  w->mobile = calloc(n ? n : 1, 1);
  w->x0u = calloc(n ? n : 1, sizeof(double));
  w->x_last = calloc(n ? n : 1, sizeof(double));
  w->zsum = calloc(n ? n : 1, sizeof(double));
  w->radius = calloc(n ? n : 1, sizeof(double));
  w->guess = calloc(n ? n : 1, sizeof(size_t));
  w->cur = calloc((size_t)CR_DEM_WQ_COUNT * nb, sizeof(double));
  w->kin = calloc((size_t)KIN_COUNT * nb, sizeof(double));
  w->vmean = calloc((size_t)3 * nb, sizeof(double));
  if (!w->ids || !w->mobile || !w->x0u || !w->x_last || !w->zsum ||
      !w->radius || !w->guess || !w->cur || !w->kin || !w->vmean)
    return cr_error_set(err, CR_ENOMEM, "", "window: out of memory"), -1;
  return 0;
}

int cr_dem_window_scratch_(cr_dem_window *w, double r, cr_error *err) {
  size_t need = cr_dem_bins_max_span(&w->bins, r);
  if (need <= w->wcap) return 0;
  long *b = realloc(w->wbin, sizeof(long) * need);
  if (b) w->wbin = b;
  double *v = realloc(w->wval, sizeof(double) * need);
  if (v) w->wval = v;
  if (!b || !v) return cr_error_set(err, CR_ENOMEM, "", "window: out of memory"), -1;
  w->wcap = need;
  return 0;
}

static double layer_top(const cr_dem_frame *f) {
  double top = -INFINITY;
  for (size_t i = 0; i < f->n; i++)
    if (cr_dem_frame_mobile(f, i)) top = fmax(top, f->z[i] + f->radius[i]);
  return top;
}

static int setup_bins(cr_dem_window *w, const cr_dem_frame *f, cr_error *err) {
  const cr_dem_window_opts *o = &w->opts;
  w->top_m = layer_top(f);
  double hi = isnan(o->z_hi_m) ? w->top_m : o->z_hi_m;
  size_t n = o->n_bins;
  if (o->bin_width_m > 0) {
    n = cr_dem_bins_count_for_width(o->z_lo_m, hi, o->bin_width_m);
    hi = o->z_lo_m + (double)n * o->bin_width_m;
  }
  if (cr_dem_bins_init(&w->bins, n, o->z_lo_m, hi, f->L_x_m * f->L_y_m,
                       o->weighting) != 0)
    return cr_error_set(err, CR_EINVAL, "",
                        "window: no valid bins (%zu bins on [%g, %g] m, "
                        "box area %g m^2)",
                        n, o->z_lo_m, hi, f->L_x_m * f->L_y_m),
           -1;
  return 0;
}

static int record_start(cr_dem_window *w, const cr_dem_frame *f,
                        cr_error *err) {
  for (size_t i = 0; i < f->n; i++) w->ids[i] = f->id[i];
  qsort(w->ids, f->n, sizeof(long long), cmp_ll);
  for (size_t i = 1; i < f->n; i++)
    if (w->ids[i] == w->ids[i - 1])
      return cr_error_set(err, CR_EINVAL, "", "window: duplicate grain id %lld",
                          w->ids[i]),
             -1;
  double rmax = 0;
  for (size_t i = 0; i < f->n; i++) {
    long s = find_slot(w, f->id[i]);
    w->guess[i] = (size_t)s;
    w->mobile[s] = (unsigned char)cr_dem_frame_mobile(f, i);
    w->x0u[s] = w->x_last[s] = cr_dem_frame_unwrapped_x(f, i);
    w->radius[s] = f->radius[i];
    rmax = fmax(rmax, f->radius[i]);
  }
  w->t_block_start = w->t_last = f->t_s;
  return cr_dem_window_scratch_(w, rmax, err);
}

cr_dem_window *cr_dem_window_create(const cr_dem_window_opts *o,
                                    const cr_dem_frame *start, cr_error *err) {
  if (o->samples_per_block < 1) {
    cr_error_set(err, CR_EINVAL, "", "window: samples_per_block must be >= 1");
    return NULL;
  }
  if (start->n < 1) {
    cr_error_set(err, CR_EINVAL, "", "window: the packing has no grains");
    return NULL;
  }
  cr_dem_window *w = calloc(1, sizeof *w);
  if (!w) {
    cr_error_set(err, CR_ENOMEM, "", "window: out of memory");
    return NULL;
  }
  w->opts = *o;
  if (setup_bins(w, start, err) != 0 || cr_dem_window_alloc_(w, start->n, err) != 0 ||
      record_start(w, start, err) != 0) {
    cr_dem_window_destroy(w);
    return NULL;
  }
  return w;
}

/* Mass-weighted mean velocity of the mobile grains whose centre lies in each
** bin, for the per-grain kinetic stress (bins without grains: 0). */
static void bin_mean_velocities(cr_dem_window *w, const cr_dem_frame *f) {
  size_t nb = w->bins.n;
  double *vm = w->vmean, *mass = w->kin; /* kin is free between samples */
  memset(vm, 0, sizeof(double) * 3 * nb);
  memset(mass, 0, sizeof(double) * nb);
  for (size_t i = 0; i < f->n; i++) {
    if (!cr_dem_frame_mobile(f, i)) continue;
    long k = cr_dem_bin_of(&w->bins, f->z[i]);
    if (k < 0) continue;
    mass[k] += f->mass[i];
    vm[k] += f->mass[i] * f->vx[i];
    vm[nb + (size_t)k] += f->mass[i] * f->vy[i];
    vm[2 * nb + (size_t)k] += f->mass[i] * f->vz[i];
  }
  for (size_t k = 0; k < nb; k++)
    for (int a = 0; a < 3; a++)
      vm[a * nb + k] = mass[k] > 0 ? vm[a * nb + k] / mass[k] : 0.0;
  memset(mass, 0, sizeof(double) * nb);
}

/* Grain i's own friction ratio -W_xz / (tr W / 3) (see window.h); NAN when
** its stress has no compressive trace or too small a one for its size. */
static double grain_mu(const cr_dem_window *w, const cr_dem_frame *f,
                       size_t i) {
  const double *vir = f->virial + 6 * i;
  double W[6]; /* xx yy zz xy xz yz, compression positive */
  for (int c = 0; c < 6; c++) W[c] = -vir[c];
  long k = w->opts.stress_kinetic ? cr_dem_bin_of(&w->bins, f->z[i]) : -1;
  if (k >= 0) {
    size_t nb = w->bins.n;
    double dv[3] = {f->vx[i] - w->vmean[k], f->vy[i] - w->vmean[nb + (size_t)k],
                    f->vz[i] - w->vmean[2 * nb + (size_t)k]};
    static const int a[6] = {0, 1, 2, 0, 0, 1}, b[6] = {0, 1, 2, 1, 2, 2};
    for (int c = 0; c < 6; c++) W[c] += f->mass[i] * dv[a[c]] * dv[b[c]];
  }
  double p = (W[0] + W[1] + W[2]) / 3.0;
  if (!(p > 0)) return NAN;
  if (w->opts.grain_mu_min_load > 0) {
    double norm2 = W[0] * W[0] + W[1] * W[1] + W[2] * W[2] +
                   2 * (W[3] * W[3] + W[4] * W[4] + W[5] * W[5]);
    if (p < w->opts.grain_mu_min_load * sqrt(norm2)) return NAN;
  }
  return -W[4] / p;
}

/* Adds grain i's weights into the open block and the kinetic scratch. */
static void add_grain(cr_dem_window *w, const cr_dem_frame *f, size_t i,
                      int mobile) {
  size_t nb = w->bins.n;
  size_t m = cr_dem_grain_weights(&w->bins, f->z[i], f->radius[i], w->wbin,
                                  w->wval, w->wcap);
  double V = sphere_volume(f->radius[i]);
  const double *vir = f->virial ? f->virial + 6 * i : NULL;
  double mu_i = (vir && mobile) ? grain_mu(w, f, i) : NAN;
  for (size_t j = 0; j < m; j++) {
    size_t k = (size_t)w->wbin[j];
    double wv = w->wval[j], share = wv / V;
    w->cur[CR_DEM_WQ_VOL_ALL * nb + k] += wv;
    if (!mobile) continue;
    w->cur[CR_DEM_WQ_W_INST * nb + k] += wv;
    w->cur[CR_DEM_WQ_U_INST * nb + k] += wv * f->vx[i];
    w->cur[CR_DEM_WQ_N_EFF * nb + k] += share;
    if (!vir) continue;
    for (int c = 0; c < 6; c++)
      w->cur[(CR_DEM_WQ_S_XX + c) * nb + k] -= share * vir[c];
    if (isfinite(mu_i)) {
      w->cur[CR_DEM_WQ_W_GRAIN * nb + k] += wv;
      w->cur[CR_DEM_WQ_MU_GRAIN * nb + k] += wv * mu_i;
    }
    if (!w->opts.stress_kinetic) continue;
    double fm = share * f->mass[i], v[3] = {f->vx[i], f->vy[i], f->vz[i]};
    double *kin = w->kin;
    kin[KIN_F * nb + k] += fm;
    kin[KIN_VX * nb + k] += fm * v[0];
    kin[KIN_VY * nb + k] += fm * v[1];
    kin[KIN_VZ * nb + k] += fm * v[2];
    kin[KIN_XX * nb + k] += fm * v[0] * v[0];
    kin[KIN_YY * nb + k] += fm * v[1] * v[1];
    kin[KIN_ZZ * nb + k] += fm * v[2] * v[2];
    kin[KIN_XY * nb + k] += fm * v[0] * v[1];
    kin[KIN_XZ * nb + k] += fm * v[0] * v[2];
    kin[KIN_YZ * nb + k] += fm * v[1] * v[2];
  }
}

/* Kinetic stress of this sample about each bin's mean velocity:
** sum f v_a v_b - (sum f v_a)(sum f v_b) / sum f; resets the scratch. */
static void add_kinetic(cr_dem_window *w) {
  size_t nb = w->bins.n;
  double *kin = w->kin;
  static const int pa[6] = {KIN_VX, KIN_VY, KIN_VZ, KIN_VX, KIN_VX, KIN_VY};
  static const int pb[6] = {KIN_VX, KIN_VY, KIN_VZ, KIN_VY, KIN_VZ, KIN_VZ};
  for (size_t k = 0; k < nb; k++) {
    double F = kin[KIN_F * nb + k];
    if (F > 0)
      for (int c = 0; c < 6; c++)
        w->cur[(CR_DEM_WQ_S_XX + c) * nb + k] +=
            kin[(KIN_XX + c) * nb + k] -
            kin[pa[c] * nb + k] * kin[pb[c] * nb + k] / F;
  }
  memset(kin, 0, sizeof(double) * KIN_COUNT * nb);
}

static int push_block(cr_dem_window *w, double duration, cr_error *err) {
  size_t q = (size_t)CR_DEM_WQ_COUNT * w->bins.n;
  if (w->n_blocks == w->blocks_cap) {
    size_t cap = w->blocks_cap ? 2 * w->blocks_cap : 8;
    double *s = realloc(w->block_sum, sizeof(double) * q * cap);
    if (s) w->block_sum = s;
    double *d = realloc(w->block_dur, sizeof(double) * cap);
    if (d) w->block_dur = d;
    size_t *a = realloc(w->block_ns, sizeof(size_t) * cap);
    if (a) w->block_ns = a;
    size_t *b = realloc(w->block_nss, sizeof(size_t) * cap);
    if (b) w->block_nss = b;
    if (!s || !d || !a || !b)
      return cr_error_set(err, CR_ENOMEM, "", "window: out of memory"), -1;
    w->blocks_cap = cap;
  }
  memcpy(w->block_sum + q * w->n_blocks, w->cur, sizeof(double) * q);
  w->block_dur[w->n_blocks] = duration;
  w->block_ns[w->n_blocks] = w->pending;
  w->block_nss[w->n_blocks] = w->pending_stress;
  w->n_blocks++;
  memset(w->cur, 0, sizeof(double) * q);
  return 0;
}

/* Ends the open block at the latest sample: displacement velocities binned at
** each grain's mean height over the block, then the block is stored. */
static int close_block(cr_dem_window *w, cr_error *err) {
  double T = w->t_last - w->t_block_start;
  if (!(T > 0))
    return cr_error_set(err, CR_EINVAL, "",
                        "window: block of non-positive duration %g s", T),
           -1;
  size_t nb = w->bins.n;
  for (size_t s = 0; s < w->n_grains; s++) {
    if (!w->mobile[s]) continue;
    double v = (w->x_last[s] - w->x0u[s]) / T;
    double zm = w->zsum[s] / (double)w->pending;
    size_t m = cr_dem_grain_weights(&w->bins, zm, w->radius[s], w->wbin,
                                    w->wval, w->wcap);
    for (size_t j = 0; j < m; j++) {
      size_t k = (size_t)w->wbin[j];
      w->cur[CR_DEM_WQ_W_DISP * nb + k] += w->wval[j];
      w->cur[CR_DEM_WQ_U_DISP * nb + k] += w->wval[j] * v;
    }
    w->x0u[s] = w->x_last[s];
    w->zsum[s] = 0;
  }
  if (push_block(w, T, err) != 0) return -1;
  w->t_block_start = w->t_last;
  w->pending = w->pending_stress = 0;
  return 0;
}

int cr_dem_window_sample(cr_dem_window *w, const cr_dem_frame *f,
                         cr_error *err) {
  if (f->n != w->n_grains)
    return cr_error_set(err, CR_EINVAL, "",
                        "window: frame has %zu grains, the window %zu", f->n,
                        w->n_grains),
           -1;
  if (!(f->t_s > w->t_last))
    return cr_error_set(err, CR_EINVAL, "",
                        "window: sample time %.17g s not after %.17g s",
                        f->t_s, w->t_last),
           -1;
  if (f->virial && w->opts.stress_kinetic) bin_mean_velocities(w, f);
  for (size_t i = 0; i < f->n; i++) {
    long s = slot_of(w, f, i);
    if (s < 0)
      return cr_error_set(err, CR_EINVAL, "",
                          "window: grain id %lld not in the window", f->id[i]),
             -1;
    w->x_last[s] = cr_dem_frame_unwrapped_x(f, i);
    if (w->mobile[s]) w->zsum[s] += f->z[i];
    add_grain(w, f, i, w->mobile[s]);
  }
  if (f->virial && w->opts.stress_kinetic) add_kinetic(w);
  if (w->since_tilt && cr_dem_since_tilt_sample(w->since_tilt, f, err) != 0)
    return -1;
  w->t_last = f->t_s;
  w->pending++;
  if (f->virial) w->pending_stress++;
  if (w->pending < w->opts.samples_per_block) return 0;
  return close_block(w, err);
}

int cr_dem_window_finish(cr_dem_window *w, cr_error *err) {
  return w->pending ? close_block(w, err) : 0;
}

void cr_dem_window_adopt_since_tilt(cr_dem_window *w, cr_dem_since_tilt *t) {
  cr_dem_since_tilt_destroy(w->since_tilt);
  w->since_tilt = t;
}

cr_dem_since_tilt *cr_dem_window_since_tilt(const cr_dem_window *w) {
  return w->since_tilt;
}

const cr_dem_bins *cr_dem_window_bins(const cr_dem_window *w) {
  return &w->bins;
}

double cr_dem_window_top_m(const cr_dem_window *w) { return w->top_m; }

size_t cr_dem_window_block_count(const cr_dem_window *w) {
  return w->n_blocks;
}

size_t cr_dem_window_pending_samples(const cr_dem_window *w) {
  return w->pending;
}

int cr_dem_window_get_block(const cr_dem_window *w, size_t b,
                        cr_dem_window_block *out) {
  if (b >= w->n_blocks) return -1;
  out->duration_s = w->block_dur[b];
  out->n_samples = w->block_ns[b];
  out->n_stress_samples = w->block_nss[b];
  out->sum = w->block_sum + (size_t)CR_DEM_WQ_COUNT * w->bins.n * b;
  return 0;
}
