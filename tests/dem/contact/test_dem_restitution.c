/*
** test_dem_restitution: the damping constants give the restitution they
** promise in a binary head-on Hertz collision.
**
**   coeff_restitution: measured e within 1% of the requested one for
**     e = 0.01 .. 0.9 and impact speeds 0.01, 0.1, 1 m/s (E = 50 GPa,
**     d = 3.3 mm) at dt = T_R / 400.  The calibration is of the continuous
**     collision; velocity Verlet with a velocity-dependent force is first
**     order in dt, and at the paper's dt = 0.04 T_R the discrete e falls
**     short by up to 8% at e = 0.01, v = 1 m/s (docs/dem-engine.md), so the
**     test uses a step where the discretisation error is < 0.6%.
**   the calibration itself: e(alpha(e)) = e to 1e-7 for the scaled ODE.
**   tsuji: alpha(0.01) = 1.231104 (LAMMPS polynomial); its measured e is
**     compared with LAMMPS itself in test_dem_lammps_restitution.py.
*/
#include <math.h>
#include <stdio.h>

#include "dem_test.h"
#include "restitution.h"

int main(void) {
  const double es[] = {0.01, 0.05, 0.125, 0.3, 0.5, 0.7, 0.9};
  const double vs[] = {0.01, 0.1, 1.0};
  for (size_t a = 0; a < sizeof es / sizeof es[0]; a++) {
    double alpha = dem_restitution_alpha(es[a], 0);
    double back = dem_restitution_of_alpha(alpha, 0);
    CHECK_MSG(fabs(back - es[a]) < 1e-7, "e=%g: e(alpha)=%.10g", es[a], back);
    double alpha_l = dem_restitution_alpha(es[a], 1);
    double back_l = dem_restitution_of_alpha(alpha_l, 1);
    CHECK_MSG(fabs(back_l - es[a]) < 1e-7, "limit_damping e=%g: e(alpha)=%.10g",
          es[a], back_l);
  }
  CHECK_MSG(dem_restitution_alpha(1.0, 0) == 0.0, "e=1 needs no damping");
  CHECK_MSG(fabs(dem_damping_alpha(DEM_DAMPING_TSUJI, 0.01) - 1.231104) < 1e-6,
        "tsuji alpha(0.01) = %.7f", dem_damping_alpha(DEM_DAMPING_TSUJI, 0.01));

  const double d = 0.0033, E = 5e10, nu = 0.45;
  double tr = dem_rayleigh_time_s(0.5 * d, 2500, E, nu);
  dem_params p;
  dem_params_default(&p);
  p.contact.E_Pa = E;
  p.contact.poisson = nu;
  p.contact.damping = DEM_DAMPING_COEFF_RESTITUTION;
  p.timestep_s = tr / 400;
  printf("coeff_restitution, E = %g Pa, d = %g m, dt = T_R/400 = %.3g s\n", E,
         d, p.timestep_s);
  printf("%8s %8s %10s %9s\n", "e", "v (m/s)", "measured", "rel.err");
  for (size_t a = 0; a < sizeof es / sizeof es[0]; a++)
    for (size_t b = 0; b < sizeof vs / sizeof vs[0]; b++) {
      p.contact.restitution = es[a];
      double e = dem_test_collide(&p, d, vs[b], 1e-9, NULL);
      double rel = (e - es[a]) / es[a];
      printf("%8.3f %8.2f %10.6f %9.2e\n", es[a], vs[b], e, rel);
      CHECK_MSG(fabs(rel) < 0.01, "e=%g v=%g measured %g", es[a], vs[b], e);
    }
  /* e = 1, no friction: elastic, nothing lost */
  p.contact.restitution = 1.0;
  p.contact.friction = 0.0;
  double e1 = dem_test_collide(&p, d, 0.1, 1e-9, NULL);
  CHECK_MSG(fabs(e1 - 1.0) < 1e-6, "e=1 measured %.9f", e1);
  return check_report("test_dem_restitution");
}
