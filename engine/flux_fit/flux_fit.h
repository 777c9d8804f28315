/*
** flux_fit: least-squares fits of flux laws to field (S, q) pairs, in log q.
**
** Fitted laws: glassy (S_c, q_sc, A, beta; creep form as chosen), nonlinear
** (K, S_c) and linear (D).  Residuals are (ln q_model(S_i) - ln q_i)/sigma_i
** with sigma_i = q_err_i / q_i when errors are given, else 1.  Parameters are
** searched as logarithms (all are positive) from several starts (the kink at
** S_c makes chi2 multi-modal); the covariance is (J^T J)^-1 at the best
** solution, times chi2/dof when uncertainty is "from_residuals", and is
** carried to the parameters themselves to first order.  Beside it, each
** free parameter gets a profile-likelihood interval (chi2, minimized over
** the others, within 1 of its minimum; within chi2/dof for
** "from_residuals"), which follows the curved valley that the glassy law's
** corner at S_c and its S_c-A-beta correlation make.  With all four glassy
** parameters free and data short of ~2 S_c neither bar is honest; fixing
** beta restores both (docs/landscape.md, tests/flux_fit/test_flux_fit.c).
** Any parameter can be held fixed (Table S1's by-eye S_c and q_sc).
*/
#ifndef CR_FLUX_FIT_H
#define CR_FLUX_FIT_H

#include <jansson.h>
#include <stddef.h>

#include "cr_error.h"
#include "flux_law.h"

#define CR_FIT_LAWS 3 /* glassy, nonlinear, linear: the order of "laws" */

typedef struct cr_fit_params {
  size_t n;
  double *S, *q, *q_err; /* q_err NULL when not given */
  int want[CR_FIT_LAWS];
  cr_creep_form creep_form;
  double glassy_fixed[4];    /* S_c, q_sc, A, beta; NAN = fitted */
  double nonlinear_fixed[2]; /* K, S_c; NAN = fitted */
  int from_errors;           /* uncertainty from q_err, not the scatter */
  long curve_points;
  int skip_profile;          /* internal: no profile intervals (refits) */
} cr_fit_params;

typedef struct cr_fit_result {
  int attempted, ok;
  char message[256];
  size_t n_params;
  const char *names[4];
  double value[4], sigma[4]; /* sigma NAN when fixed or not identifiable */
  double lo[4], hi[4];       /* profile-likelihood 1-sigma interval */
  int fixed[4];
  double cov[16];            /* natural parameters, n_params x n_params */
  double chi2, rms_log_residual;
  long dof;
  int iterations, converged, identifiable;
  cr_flux_law law;           /* the fitted law, ready to evaluate */
} cr_fit_result;

int cr_fit_params_read(const json_t *params, cr_fit_params *p, cr_error *err);
void cr_fit_params_free(cr_fit_params *p);
json_t *cr_fit_params_to_json(const cr_fit_params *p);
json_t *cr_fit_apply_preset(const json_t *params, const char *preset,
                            cr_error *err);
/* Names of the presets, NULL-terminated. */
extern const char *const cr_fit_preset_names[];

/* Fits law l (0 glassy, 1 nonlinear, 2 linear) to the data. */
void cr_fit_law(const cr_fit_params *p, int l, cr_fit_result *out);
int cr_fit_free_count(const cr_fit_params *p, int l);

#endif
