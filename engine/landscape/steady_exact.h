/*
** steady_exact: the exact steady state of the finite-volume hillslope.
**
** At steady state the cell balance gives q = (rho_r/rho_s) U x_face at every
** face (q = 0 at the divide), so S = q^-1((rho_r/rho_s) U x_face) face by
** face, and z follows by summing S over the same face spacing from base
** level: z[N-1] = z_b + S[N] dx/2, z[i-1] = z[i] + S[i] dx.  A converged run
** of any N matches it at every face to solver precision.  The gradients are
** also the continuum solution's at those points.
*/
#ifndef CR_STEADY_EXACT_H
#define CR_STEADY_EXACT_H

#include "hillslope.h"

typedef struct cr_steady_exact {
  int exists;
  char reason[384]; /* why not, when !exists */
  double U_m_per_yr;
  double *z_m; /* N */
  double *S;   /* N+1 */
  double *q;   /* N+1, m^2/yr */
  double x_c_m; /* where the exact profile reaches S_c; NAN if nowhere */
  char x_c_reason[256]; /* why x_c_m is NAN */
} cr_steady_exact;

/* 0 (exists or not), or -1 with no memory. */
int cr_steady_exact_compute(const cr_hillslope *hs, double U_m_per_yr,
                            cr_steady_exact *out);
void cr_steady_exact_free(cr_steady_exact *se);

#endif
