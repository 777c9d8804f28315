/*
** test_transition: the kink finder on synthetic velocity profiles with a
** known z_c: a two-exponential profile (recovered to the scan resolution
** without noise, within one bin with 5% multiplicative noise for 30 seeds),
** an exponential creep tail under a curved dense-flow branch (within one
** bin), noise-dominated deep bins (excluded by the SNR cut), mu_c by
** interpolation, the normalized curve, and too-short profiles.
*/
#include <stdint.h>
#include <stdlib.h>

#include "check.h"
#include "test_rng.h"
#include "transition.h"

#define NB 100
static const double d = 0.0033, H = 20 * 0.0033;


static void grid(double *z) {
  for (int k = 0; k < NB; k++) z[k] = (k + 0.5) * H / NB;
}

/* ln u piecewise linear: decay length 2 d below z_c, d/2 above. */
static void two_exponential(const double *z, double z_c, double noise,
                            double *u) {
  for (int k = 0; k < NB; k++) {
    double s = z[k] < z_c ? 1 / (2 * d) : 2 / d;
    u[k] = 1e-3 * exp(s * (z[k] - z_c)) * exp(noise * normal());
  }
}

/* creep tail u_c exp((z - z_c)/lambda) below; above, a dense flow: either
** Bagnold-like, u_c + A ((H - z_c)^1.5 - (H - z)^1.5), surface speed 100
** u_c, or linear, u_c + 50 u_c (z - z_c)/(H - z_c). */
static void creep_and_flow(const double *z, double z_c, int bagnold,
                           double noise, double *u) {
  double u_c = 1e-3, A = 100 * u_c / pow(H - z_c, 1.5);
  for (int k = 0; k < NB; k++) {
    double s = z[k] - z_c;
    double flow = bagnold ? u_c + A * (pow(H - z_c, 1.5) - pow(H - z[k], 1.5))
                          : u_c + 50 * u_c * s / (H - z_c);
    double v = s < 0 ? u_c * exp(s / (1.5 * d)) : flow;
    u[k] = v * exp(noise * normal());
  }
}

static void exact_two_exponential(void) {
  double z[NB], u[NB], mu[NB];
  grid(z);
  double z_c = 0.6137 * H;
  two_exponential(z, z_c, 0, u);
  for (int k = 0; k < NB; k++) mu[k] = 0.45 - 2.0 * (z[k] - 0.5 * H);
  cr_dem_kink_opts o;
  cr_dem_kink_opts_default(&o);
  o.flow_branch = CR_DEM_FLOW_LOG_LINEAR;
  cr_dem_transition t;
  CHECK(cr_dem_find_transition(z, u, NULL, mu, NB, &o, &t) == 0);
  CHECK(t.found);
  double dz = H / NB;
  CHECK_NEAR(t.z_c_m, z_c, dz / o.refine, 0);
  CHECK_NEAR(t.u_x_c_m_s, 1e-3, 0, 0.02);
  CHECK_NEAR(t.creep_length_m, 2 * d, 0, 0.02);
  CHECK_NEAR(t.flow_slope_1_m, 2 / d, 0, 0.02);
  CHECK_NEAR(t.mu_c, 0.45 - 2.0 * (t.z_c_m - 0.5 * H), 1e-12, 0);
  CHECK(t.sse < 1e-3 * t.sse_one_line);
  CHECK(t.n_used == NB && t.n_below + t.n_above == NB);
  /* the default (AUTO) finds the same kink with the log-space branch */
  cr_dem_kink_opts_default(&o);
  CHECK(cr_dem_find_transition(z, u, NULL, mu, NB, &o, &t) == 0);
  CHECK_NEAR(t.z_c_m, z_c, dz / o.refine, 0);
  CHECK(t.flow_model == CR_DEM_FLOW_LOG_QUADRATIC);
  CHECK_NEAR(t.flow_curvature * d * d, 0, 1e-3, 0);
  /* normalized curve: (mu/mu_c, u/u_c) passes through (1, 1) */
  double x[NB], y[NB];
  size_t m = cr_dem_normalized_curve(u, mu, NB, &t, x, y);
  CHECK(m == NB);
  int kc = (int)(z_c / dz);
  double xi = x[kc] + (x[kc + 1] - x[kc]) * (z_c - z[kc]) / dz;
  CHECK_NEAR(xi, 1.0, 1e-3, 0);
}

/* shape 0: two exponentials, 1: creep + Bagnold, 2: creep + linear flow */
static void noisy(int shape, cr_dem_flow_branch model) {
  double z[NB], u[NB];
  grid(z);
  double dz = H / NB, worst = 0;
  cr_dem_kink_opts o;
  cr_dem_kink_opts_default(&o);
  o.flow_branch = model;
  rng_state = 0x9e3779b97f4a7c15ull + (uint64_t)shape;
  for (int seed = 0; seed < 30; seed++) {
    double z_c = (0.45 + 0.3 * uniform01()) * H;
    if (shape) creep_and_flow(z, z_c, shape == 1, 0.05, u);
    else two_exponential(z, z_c, 0.05, u);
    cr_dem_transition t;
    CHECK(cr_dem_find_transition(z, u, NULL, NULL, NB, &o, &t) == 0);
    CHECK(t.found);
    worst = fmax(worst, fabs(t.z_c_m - z_c));
    CHECK(isnan(t.mu_c));
  }
  static const char *names[] = {"two exponentials", "creep + Bagnold flow",
                                "creep + linear flow"};
  printf("%s, flow branch %s: worst |z_c error| over 30 noisy profiles = "
         "%.3f bins\n", names[shape], cr_dem_flow_branch_names[model],
         worst / dz);
  CHECK(worst <= dz);
}

/* Deep bins with noise larger than the signal (some negative) are left out
** by the SNR cut and do not move the kink. */
static void snr_cut(void) {
  double z[NB], u[NB], e[NB];
  grid(z);
  double z_c = 0.55 * H, dz = H / NB;
  two_exponential(z, z_c, 0, u);
  rng_state = 42;
  for (int k = 0; k < NB; k++) {
    e[k] = 0.05 * u[k] + 1e-6;
    u[k] += 1e-6 * normal() * 3; /* absolute noise floor */
  }
  cr_dem_kink_opts o;
  cr_dem_kink_opts_default(&o);
  cr_dem_transition t;
  CHECK(cr_dem_find_transition(z, u, e, NULL, NB, &o, &t) == 0);
  CHECK(t.found && t.n_used < NB);
  CHECK_NEAR(t.z_c_m, z_c, dz, 0);
  /* a height window also restricts the fit */
  o.z_min_m = 0.3 * H;
  CHECK(cr_dem_find_transition(z, u, e, NULL, NB, &o, &t) == 0);
  CHECK_NEAR(t.z_c_m, z_c, dz, 0);
}

static void too_short(void) {
  double z[6] = {1, 2, 3, 4, 5, 6}, u[6] = {1, 2, 4, 8, 16, 32};
  cr_dem_kink_opts o;
  cr_dem_kink_opts_default(&o);
  cr_dem_transition t;
  CHECK(cr_dem_find_transition(z, u, NULL, NULL, 6, &o, &t) == 0);
  CHECK(!t.found && isnan(t.z_c_m));
  o.min_points_each_side = 2; /* quadratic needs 3 */
  CHECK(cr_dem_find_transition(z, u, NULL, NULL, 6, &o, &t) == -1);
  double zi[4] = {0, 1, 2, 3}, fi[4] = {0, NAN, 2, 3};
  CHECK_NEAR(cr_dem_interp(zi, fi, 4, 0.5), 0.5, 1e-15, 0); /* 0..2 skips NaN */
  CHECK(isnan(cr_dem_interp(zi, fi, 4, 3.5)));
  CHECK_NEAR(cr_dem_interp(zi, fi, 4, 3.0), 3.0, 1e-15, 0);
}

int main(void) {
  exact_two_exponential();
  noisy(0, CR_DEM_FLOW_LOG_LINEAR);
  noisy(0, CR_DEM_FLOW_AUTO);
  noisy(1, CR_DEM_FLOW_AUTO);
  noisy(2, CR_DEM_FLOW_AUTO);
  noisy(1, CR_DEM_FLOW_POLY2);
  snr_cut();
  too_short();
  return check_report("test_transition");
}
