/*
** steady_exact: the exact steady state (see steady_exact.h).
*/
#include "steady_exact.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void cr_steady_exact_free(cr_steady_exact *se) {
  free(se->z_m);
  free(se->S);
  free(se->q);
  memset(se, 0, sizeof *se);
}

static void no_inverse(const cr_hillslope *hs, double U, double q, double x,
                       cr_steady_exact *out) {
  double q_min = hs->law.q_sc / 2.718281828459045235360287;
  out->exists = 0;
  snprintf(out->reason, sizeof out->reason,
           "no steady state: with creep_form \"paper\" the law gives |q| >= "
           "q_sc/e = %.6g m^2/yr for every S != 0, so the steady flux q = "
           "(rho_r/rho_s) U x = %.6g m^2/yr at x = %.6g m (and everywhere "
           "within %.6g m of the divide) has no inverse",
           q_min, q, x, q_min / (hs->density_ratio * U));
}

/* Where the exact profile reaches S_c: x = q(S_c) / ((rho_r/rho_s) U);
** NAN, with why in out->x_c_reason, where it does not. */
static double exact_x_c(const cr_hillslope *hs, double U, cr_steady_exact *out) {
  double S_c = cr_flux_S_c(&hs->law);
  if (hs->law.type != CR_LAW_GLASSY || U <= 0.0) {
    snprintf(out->x_c_reason, sizeof out->x_c_reason, "%s",
             U <= 0.0 ? "no uplift: the exact profile is flat"
                      : "only the glassy law's exact profile reaches S_c (the nonlinear "
                        "law's approaches it, the linear law has none)");
    return NAN;
  }
  double x = cr_flux_q(&hs->law, S_c) / (hs->density_ratio * U);
  if (x <= hs->length_m) return x;
  snprintf(out->x_c_reason, sizeof out->x_c_reason,
           "the exact profile stays below S_c on the whole hillslope: it would reach it at "
           "x = q(S_c) / ((rho_r/rho_s) U) = %.6g m, beyond length_m %.6g m", x, hs->length_m);
  return NAN;
}

int cr_steady_exact_compute(const cr_hillslope *hs, double U,
                            cr_steady_exact *out) {
  memset(out, 0, sizeof *out);
  size_t N = hs->N;
  out->U_m_per_yr = U;
  out->x_c_m = NAN;
  out->z_m = calloc(N, sizeof(double));
  out->S = calloc(N + 1, sizeof(double));
  out->q = calloc(N + 1, sizeof(double));
  if (!out->z_m || !out->S || !out->q) return -1;
  double source = hs->density_ratio * U;
  for (size_t j = 0; j <= N; j++) {
    double x = cr_hs_x_face(hs, j);
    out->q[j] = source * x;
    if (cr_flux_inverse(&hs->law, out->q[j], &out->S[j]) < 0) {
      no_inverse(hs, U, out->q[j], x, out);
      return 0;
    }
  }
  out->z_m[N - 1] = hs->base_level_m + out->S[N] * 0.5 * hs->dx_m;
  for (size_t i = N - 1; i-- > 0;)
    out->z_m[i] = out->z_m[i + 1] + out->S[i + 1] * hs->dx_m;
  out->exists = 1;
  out->x_c_m = exact_x_c(hs, U, out);
  return 0;
}
