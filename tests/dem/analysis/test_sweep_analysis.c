/*
** test_sweep_analysis: the collapse fits on synthetic sweeps with known
** exponents (creep branch y = exp(k (x - 1)) with k = 3, flow branch
** y = 20 (x - 1)^2.5, 5% multiplicative noise, 4 runs of 40 points): the
** fitted k and beta agree with the truth within 3 standard errors, and the
** standard errors agree with the scatter of the estimates over 200 sweeps
** (so the error bars mean what they say); plus mu(I) points, the surface
** flow layer criterion and the repose angle.
*/
#include <stdint.h>
#include <stdlib.h>

#include "check.h"
#include "sweep_analysis.h"
#include "test_rng.h"

#define RUNS 4
#define PER 40
#define N (RUNS * PER)

/* Half the points of each run on the creep branch (x in [0.6, 1)), half on
** the flow branch (x in (1.05, 2]). */
static void sweep(double *x, double *y, int *run) {
  for (int r = 0; r < RUNS; r++)
    for (int i = 0; i < PER; i++) {
      int j = r * PER + i;
      run[j] = 10 + r;
      if (i < PER / 2) {
        x[j] = 0.6 + 0.4 * uniform01() * 0.999;
        y[j] = exp(3.0 * (x[j] - 1));
      } else {
        x[j] = 1.05 + 0.95 * uniform01();
        y[j] = 20 * pow(x[j] - 1, 2.5);
      }
      y[j] *= exp(0.05 * normal());
    }
}

static void fits_and_errors(void) {
  double x[N], y[N];
  int run[N];
  double sb = 0, sb2 = 0, se = 0, sej = 0, sk = 0, sk2 = 0, sek = 0;
  int M = 200, within = 0;
  for (int s = 0; s < M; s++) {
    sweep(x, y, run);
    cr_dem_flow_fit f;
    cr_dem_creep_fit c;
    CHECK(cr_dem_fit_flow_branch(x, y, run, N, 1.0, INFINITY, &f) == 0);
    CHECK(cr_dem_fit_creep_branch(x, y, N, -INFINITY, &c) == 0);
    CHECK(f.n_used == N / 2 && f.n_runs == RUNS && c.n_used == N / 2);
    within += fabs(f.beta - 2.5) <= 3 * f.beta_err;
    sb += f.beta;
    sb2 += f.beta * f.beta;
    se += f.beta_err;
    sej += f.beta_err_runs;
    sk += c.k;
    sk2 += c.k * c.k;
    sek += c.k_err;
    if (s == 0) {
      CHECK_NEAR(f.beta, 2.5, 3 * f.beta_err, 0);
      CHECK_NEAR(f.log_A, log(20.0), 0.1, 0);
      CHECK_NEAR(c.k, 3.0, 3 * c.k_err, 0);
    }
  }
  double mb = sb / M, sdb = sqrt(sb2 / M - mb * mb);
  double mk = sk / M, sdk = sqrt(sk2 / M - mk * mk);
  printf("beta: mean %.4f, scatter %.4f, mean beta_err %.4f, mean "
         "beta_err_runs %.4f; k: mean %.4f, scatter %.4f, mean k_err %.4f; "
         "%d/%d within 3 se\n",
         mb, sdb, se / M, sej / M, mk, sdk, sek / M, within, M);
  CHECK_NEAR(mb, 2.5, 0.01, 0);
  CHECK_NEAR(mk, 3.0, 0.02, 0);
  CHECK_NEAR(se / M, sdb, 0, 0.2);
  CHECK_NEAR(sej / M, sdb, 0, 0.5);
  CHECK_NEAR(sek / M, sdk, 0, 0.2);
  CHECK(within >= M * 95 / 100);
}

static void fit_ranges(void) {
  double x[5] = {0.9, 1.0, 1.2, 1.5, 2.0}, y[5];
  for (int i = 0; i < 5; i++) y[i] = x[i] > 1 ? 3 * pow(x[i] - 1, 1.7) : 1;
  cr_dem_flow_fit f;
  CHECK(cr_dem_fit_flow_branch(x, y, NULL, 5, 1.0, INFINITY, &f) == 0);
  CHECK_NEAR(f.beta, 1.7, 1e-12, 0);
  CHECK(f.n_used == 3 && f.n_runs == 1 && isnan(f.beta_err_runs));
  CHECK(cr_dem_fit_flow_branch(x, y, NULL, 5, 1.3, INFINITY, &f) == -1);
  CHECK(isnan(f.beta));
  cr_dem_creep_fit c;
  CHECK(cr_dem_fit_creep_branch(x, y, 5, -INFINITY, &c) == -1); /* 1 point */
}

static void inertial_and_repose(void) {
  double mu[6] = {0.3, 0.33, NAN, 0.4, 0.5, 0.6};
  double I[6] = {1e-6, 1e-4, 1e-3, 0, 1e-2, 5e-2}, Io[6], mo[6];
  size_t m = cr_dem_mu_vs_inertial(mu, I, 6, 0.3, Io, mo);
  CHECK(m == 4);
  CHECK_NEAR(mo[3], 2.0, 1e-15, 0);
  CHECK_NEAR(Io[2], 1e-2, 0, 1e-15);
  /* surface layer: 4 bins (one NaN skipped inside) of I >= 1e-3 */
  double prof[10] = {1e-7, 1e-7, 1e-6, 1e-4, 2e-3, 5e-3, NAN, 1e-2, 3e-2, NAN};
  CHECK_NEAR(cr_dem_surface_flow_thickness(prof, 10, 0.5, 1e-3), 2.5, 1e-15, 0);
  CHECK_NEAR(cr_dem_surface_flow_thickness(prof, 10, 0.5, 0.02), 0.5, 1e-15, 0);
  CHECK(cr_dem_surface_flow_thickness(prof, 10, 0.5, 0.1) == 0.0);
  double theta[5] = {28, 20, 26, 24, 22};
  int flowing[5] = {1, 0, 1, 0, 0};
  cr_dem_repose r;
  cr_dem_repose_angle(theta, flowing, 5, &r);
  CHECK(r.theta_deg == 26 && r.below_deg == 24 && r.estimate_deg == 25);
  int none[5] = {0};
  cr_dem_repose_angle(theta, none, 5, &r);
  CHECK(isnan(r.theta_deg) && isnan(r.estimate_deg));
  int all[5] = {1, 1, 1, 1, 1};
  cr_dem_repose_angle(theta, all, 5, &r);
  CHECK(r.theta_deg == 20 && isnan(r.below_deg) && r.estimate_deg == 20);
}

int main(void) {
  rng_state = 0x853c49e6748fea9bull;
  fits_and_errors();
  fit_ranges();
  inertial_and_repose();
  return check_report("test_sweep_analysis");
}
