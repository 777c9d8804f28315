/*
** profiles: block sums -> depth profiles, with delete-one-block jackknife
** errors (see profiles.h).
*/
#include "profiles.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

const cr_dem_field_info cr_dem_profile_fields[CR_DEM_PF_COUNT] = {
    {"n_grains", "1", "mean effective number of mobile grains in the bin per sample"},
    {"u_x_m_s", "m/s", "displacement-based mean downslope velocity (unwrapped x displacement over each block / block duration)"},
    {"u_x_inst_m_s", "m/s", "mean instantaneous downslope velocity"},
    {"sigma_xx_Pa", "Pa", "stress xx, compression positive"},
    {"sigma_yy_Pa", "Pa", "stress yy, compression positive"},
    {"sigma_zz_Pa", "Pa", "stress zz, compression positive"},
    {"sigma_xy_Pa", "Pa", "stress xy, compression positive"},
    {"sigma_xz_Pa", "Pa", "stress xz, compression positive (negative under a downslope load)"},
    {"sigma_yz_Pa", "Pa", "stress yz, compression positive"},
    {"sigma_n_Pa", "Pa", "mean normal stress (sigma_xx + sigma_yy + sigma_zz)/3"},
    {"mu", "1", "local friction coefficient -sigma_xz / sigma_n"},
    {"mu_grain", "1", "mean of per-grain friction ratios -sigma_xz,i / sigma_n,i (the paper's definition)"},
    {"packing_fraction", "1", "grain volume (all grains) / bin volume"},
    {"shear_rate_1_s", "1/s", "du_x/dz, central differences"},
    {"inertial_number", "1", "|du_x/dz| d_mean / sqrt(sigma_n / rho)"},
};

int cr_dem_frame_grain_means(const cr_dem_frame *f, double *d_mean_m,
                             double *rho_kg_m3) {
  double sd = 0, sm = 0, sv = 0;
  size_t m = 0;
  for (size_t i = 0; i < f->n; i++) {
    if (!cr_dem_frame_mobile(f, i)) continue;
    double r = f->radius[i];
    sd += 2 * r;
    sm += f->mass[i];
    sv += 4.0 / 3.0 * M_PI * r * r * r;
    m++;
  }
  if (m == 0 || !(sv > 0)) return -1;
  *d_mean_m = sd / (double)m;
  *rho_kg_m3 = sm / sv;
  return 0;
}

/* Totals over blocks except skip: sums (CR_DEM_WQ_COUNT x n), samples. */
static void totals(const cr_dem_window *w, long skip, double *sum,
                   double *ns, double *nss) {
  size_t n = cr_dem_window_bins(w)->n, q = (size_t)CR_DEM_WQ_COUNT * n;
  memset(sum, 0, sizeof(double) * q);
  *ns = *nss = 0;
  for (size_t b = 0; b < cr_dem_window_block_count(w); b++) {
    if ((long)b == skip) continue;
    cr_dem_window_block blk;
    cr_dem_window_get_block(w, b, &blk);
    for (size_t i = 0; i < q; i++) sum[i] += blk.sum[i];
    *ns += (double)blk.n_samples;
    *nss += (double)blk.n_stress_samples;
  }
}

static double ratio(double a, double b) { return b > 0 ? a / b : NAN; }

static void shear_rate(const double *u, size_t n, double dz, double *g) {
  for (size_t k = 0; k < n; k++) {
    int lo = k > 0 && isfinite(u[k - 1]), hi = k + 1 < n && isfinite(u[k + 1]);
    if (lo && hi) g[k] = (u[k + 1] - u[k - 1]) / (2 * dz);
    else if (!isfinite(u[k])) g[k] = NAN;
    else if (hi) g[k] = (u[k + 1] - u[k]) / dz;
    else if (lo) g[k] = (u[k] - u[k - 1]) / dz;
    else g[k] = NAN;
  }
}

/* Fills val[][] from block totals. */
static void from_totals(const cr_dem_window *w, const cr_dem_profile_opts *o,
                        const double *sum, double ns, double nss,
                        double *const val[CR_DEM_PF_COUNT]) {
  const cr_dem_bins *b = cr_dem_window_bins(w);
  size_t n = b->n;
  double V = cr_dem_bin_volume(b);
  double min_grains = o->min_grains > 0 ? o->min_grains : 0;
#define S(q, k) sum[(size_t)(q) * n + (k)]
  for (size_t k = 0; k < n; k++) {
    double ng = ratio(S(CR_DEM_WQ_N_EFF, k), ns);
    int ok = isfinite(ng) && ng >= min_grains && ng > 0;
    val[CR_DEM_PF_N_GRAINS][k] = ng;
    val[CR_DEM_PF_PHI][k] = ratio(S(CR_DEM_WQ_VOL_ALL, k), ns * V);
    val[CR_DEM_PF_U_X][k] =
        ok ? ratio(S(CR_DEM_WQ_U_DISP, k), S(CR_DEM_WQ_W_DISP, k)) : NAN;
    val[CR_DEM_PF_U_X_INST][k] =
        ok ? ratio(S(CR_DEM_WQ_U_INST, k), S(CR_DEM_WQ_W_INST, k)) : NAN;
    for (int c = 0; c < 6; c++)
      val[CR_DEM_PF_SIGMA_XX + c][k] =
          ok ? ratio(S(CR_DEM_WQ_S_XX + c, k), nss * V) : NAN;
    double sn = (val[CR_DEM_PF_SIGMA_XX][k] + val[CR_DEM_PF_SIGMA_YY][k] +
                 val[CR_DEM_PF_SIGMA_ZZ][k]) / 3.0;
    val[CR_DEM_PF_SIGMA_N][k] = sn;
    val[CR_DEM_PF_MU][k] = sn > 0 ? -val[CR_DEM_PF_SIGMA_XZ][k] / sn : NAN;
    val[CR_DEM_PF_MU_GRAIN][k] =
        ok ? ratio(S(CR_DEM_WQ_MU_GRAIN, k), S(CR_DEM_WQ_W_GRAIN, k)) : NAN;
  }
#undef S
  shear_rate(val[CR_DEM_PF_U_X], n, b->dz_m, val[CR_DEM_PF_SHEAR_RATE]);
  for (size_t k = 0; k < n; k++) {
    double sn = val[CR_DEM_PF_SIGMA_N][k], g = val[CR_DEM_PF_SHEAR_RATE][k];
    val[CR_DEM_PF_INERTIAL][k] =
        (sn > 0 && o->rho_kg_m3 > 0)
            ? fabs(g) * o->d_mean_m / sqrt(sn / o->rho_kg_m3)
            : NAN;
  }
}

int cr_dem_profile_estimate(const cr_dem_window *w,
                            const cr_dem_profile_opts *o, long skip,
                            double *const val[CR_DEM_PF_COUNT]) {
  size_t n = cr_dem_window_bins(w)->n;
  double *sum = malloc(sizeof(double) * CR_DEM_WQ_COUNT * n);
  if (!sum) return -1;
  double ns, nss;
  totals(w, skip, sum, &ns, &nss);
  from_totals(w, o, sum, ns, nss, val);
  free(sum);
  return 0;
}

void cr_dem_profile_free(cr_dem_profile *p) {
  if (!p) return;
  free(p->mem_);
  memset(p, 0, sizeof *p);
}

static int profile_alloc(cr_dem_profile *p, size_t n) {
  memset(p, 0, sizeof *p);
  /* z, val, err, and one scratch set plus Welford sums for the jackknife */
  size_t per = 1 + 5 * (size_t)CR_DEM_PF_COUNT;
  p->mem_ = calloc(per * n, sizeof(double));
  if (!p->mem_) return -1;
  p->n = n;
  p->z_m = p->mem_;
  for (int q = 0; q < CR_DEM_PF_COUNT; q++) {
    p->val[q] = p->mem_ + n * (1 + (size_t)q);
    p->err[q] = p->mem_ + n * (1 + (size_t)CR_DEM_PF_COUNT + (size_t)q);
  }
  return 0;
}

/* Jackknife over blocks: err = sqrt((B-1)/B sum (x_b - mean)^2), Welford. */
static void jackknife(const cr_dem_window *w, const cr_dem_profile_opts *o,
                      cr_dem_profile *p) {
  size_t n = p->n, B = p->n_blocks;
  double *scratch = p->mem_ + n * (1 + 2 * (size_t)CR_DEM_PF_COUNT);
  double *mean = scratch + n * CR_DEM_PF_COUNT;
  double *m2 = mean + n * CR_DEM_PF_COUNT;
  double *loo[CR_DEM_PF_COUNT];
  for (int q = 0; q < CR_DEM_PF_COUNT; q++) loo[q] = scratch + n * (size_t)q;
  size_t nq = n * CR_DEM_PF_COUNT;
  for (size_t i = 0; i < nq; i++) mean[i] = m2[i] = 0;
  if (B < 2) {
    for (size_t i = 0; i < nq; i++) p->err[i / n][i % n] = NAN;
    return;
  }
  for (size_t b = 0; b < B; b++) {
    if (cr_dem_profile_estimate(w, o, (long)b, loo) != 0) {
      for (size_t i = 0; i < nq; i++) m2[i] = NAN;
      break;
    }
    for (size_t i = 0; i < nq; i++) {
      double x = scratch[i], d = x - mean[i];
      mean[i] += d / (double)(b + 1);
      m2[i] += d * (x - mean[i]); /* NaN propagates: no error bar */
    }
  }
  for (size_t i = 0; i < nq; i++)
    p->err[i / n][i % n] = sqrt(m2[i] * (double)(B - 1) / (double)B);
}

int cr_dem_profile_compute(const cr_dem_window *w,
                           const cr_dem_profile_opts *o, cr_dem_profile *p,
                           cr_error *err) {
  const cr_dem_bins *b = cr_dem_window_bins(w);
  if (profile_alloc(p, b->n) != 0)
    return cr_error_set(err, CR_ENOMEM, "", "profiles: out of memory"), -1;
  p->z_lo_m = b->z_lo_m;
  p->dz_m = b->dz_m;
  p->top_m = cr_dem_window_top_m(w);
  p->n_blocks = cr_dem_window_block_count(w);
  for (size_t k = 0; k < b->n; k++) p->z_m[k] = cr_dem_bin_centre(b, k);
  for (size_t i = 0; i < p->n_blocks; i++) {
    cr_dem_window_block blk;
    cr_dem_window_get_block(w, i, &blk);
    p->window_s += blk.duration_s;
    p->n_samples += blk.n_samples;
    p->n_stress_samples += blk.n_stress_samples;
  }
  if (p->n_blocks == 0) {
    cr_dem_profile_free(p);
    return cr_error_set(err, CR_EINVAL, "",
                        "profiles: the window has no closed block"),
           -1;
  }
  if (cr_dem_profile_estimate(w, o, -1, p->val) != 0) {
    cr_dem_profile_free(p);
    return cr_error_set(err, CR_ENOMEM, "", "profiles: out of memory"), -1;
  }
  jackknife(w, o, p);
  return 0;
}

/* One sum over the bins that overlap [top - depth, top]. */
static double band_total(const double *sum, size_t q, const cr_dem_bins *b,
                         double top_m, double depth_m) {
  double t = 0;
  for (size_t k = 0; k < b->n; k++) {
    double lo = b->z_lo_m + (double)k * b->dz_m, hi = lo + b->dz_m;
    if (hi > top_m - depth_m && lo < top_m) t += sum[q * b->n + k];
  }
  return t;
}

int cr_dem_profile_surface_u_x(const cr_dem_window *w,
                               const cr_dem_profile_opts *o, double depth_m,
                               double *u_x_m_s) {
  const cr_dem_bins *b = cr_dem_window_bins(w);
  double *sum = malloc(sizeof(double) * CR_DEM_WQ_COUNT * (b->n ? b->n : 1));
  if (!sum) return -1;
  double ns, nss, top_m = cr_dem_window_top_m(w);
  totals(w, -1, sum, &ns, &nss);
  double ng = ratio(band_total(sum, CR_DEM_WQ_N_EFF, b, top_m, depth_m), ns);
  double u = ratio(band_total(sum, CR_DEM_WQ_U_DISP, b, top_m, depth_m),
                   band_total(sum, CR_DEM_WQ_W_DISP, b, top_m, depth_m));
  free(sum);
  double min_grains = o->min_grains > 0 ? o->min_grains : 0;
  *u_x_m_s = isfinite(ng) && ng > 0 && ng >= min_grains ? u : NAN;
  return 0;
}
