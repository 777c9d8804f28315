/*
** lm: Levenberg-Marquardt least squares for a handful of parameters, with
** the Gauss-Newton covariance at the solution.
**
** Minimizes chi2 = sum r_i(theta)^2 over theta (k <= CR_LM_MAX parameters);
** the Jacobian is taken by central differences.  A residual function may
** refuse a theta (return -1), which the search treats as chi2 = infinity.
*/
#ifndef CR_LM_H
#define CR_LM_H

#include <stddef.h>

#define CR_LM_MAX 4

typedef int (*cr_resid_fn)(void *user, const double *theta, double *r);

typedef struct cr_lm_out {
  double chi2;
  int iterations;
  int converged;    /* stopped on a negligible step, not on the limit */
  int identifiable; /* J^T J invertible at the solution */
  double cov[CR_LM_MAX * CR_LM_MAX]; /* (J^T J)^-1, row-major k x k */
} cr_lm_out;

/* theta: start in, solution out.  m residuals, k parameters.  Returns 0, or
** -1 when the start is refused or memory runs out. */
int cr_lm_fit(cr_resid_fn f, void *user, size_t m, size_t k, double *theta,
              cr_lm_out *out);

/* Profile-likelihood interval of parameter a: the theta_a on either side of
** the best fit theta_hat (chi2 = chi2_min) where chi2, minimized over the
** other parameters, has risen by delta (1 for one sigma with true errors).
** step0 is a first guess of the half-width (the linearized sigma).  *lo and
** *hi are offsets from theta_hat[a]; +-INFINITY where chi2 never rises that
** much.  Returns -1 when memory runs out. */
int cr_lm_profile(cr_resid_fn f, void *user, size_t m, size_t k,
                  const double *theta_hat, double chi2_min, size_t a,
                  double delta, double step0, double *lo, double *hi);

#endif
