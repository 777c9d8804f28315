/*
** restitution: calibration of the `coeff_restitution` damping constant.
**
** With eta_n = alpha sqrt(m* k_n a) the head-on Hertz collision, scaled by
** its impact speed, is the one ODE
**     u'' = -u^(3/2) - alpha u^(1/4) u',   u(0) = 0, u'(0) = 1,
** whose rebound speed e(alpha) = -u'(t_end) does not depend on speed,
** modulus, radius or mass.  dem_restitution_alpha inverts it numerically
** (docs/dem-engine.md, "Restitution calibration").
*/
#ifndef CR_DEM_RESTITUTION_H
#define CR_DEM_RESTITUTION_H

/* Rebound speed of the scaled collision for a damping constant alpha.
** limit_damping: no attractive normal force (LAMMPS keyword). */
double dem_restitution_of_alpha(double alpha, int limit_damping);
/* alpha >= 0 with e(alpha) = e to 1e-9, for 1e-3 <= e <= 1; -1 outside. */
double dem_restitution_alpha(double e, int limit_damping);

#define DEM_RESTITUTION_MIN 1e-3

#endif
