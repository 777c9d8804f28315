/*
** test_dem_energy: with e = 1 (no damping) and no friction the integrator
** conserves the total energy (kinetic + rotational + Hertz elastic of the
** contacts and the floor + gravitational from the floor up) of a gas of
** colliding grains: to 1e-6 relative over 10^4 steps at dt = 0.02 T_R, and
** the error falls at least 4x when dt is halved (second order: a bug in a
** force or in the integrator would leave an O(1) or O(dt) error instead).
** At the paper's 0.04 T_R the same gas drifts ~9e-6 (docs/dem-engine.md).
** The gas: 60 grains in a 20 x 20 mm periodic column above the floor,
** random speeds of 0.3 m/s, E = 5 MPa so that 10^4 steps hold many
** collisions (the error per collision depends on dt / T_R, not on E).
*/
#include <stdio.h>
#include <stdlib.h>

#include "dem_test.h"

static double total(const dem_energy *e) {
  return e->kinetic_J + e->rotational_J + e->elastic_J + e->gravity_J;
}

/* Max |E(t) - E(0)| / E(0) over 10^4 steps at dt = fraction * T_R. */
static double drift(double fraction, long long *contacts) {
  cr_error err = {0};
  dem_state s;
  if (dem_test_random_gas(&s, 60, 0.02, 0.02, 0.06, 3, &err)) return NAN;
  srand(11);
  for (size_t i = 0; i < s.n; i++) {
    s.vx[i] = 0.3 * (2.0 * rand() / RAND_MAX - 1);
    s.vy[i] = 0.3 * (2.0 * rand() / RAND_MAX - 1);
    s.vz[i] = 0.3 * (2.0 * rand() / RAND_MAX - 1);
    s.wz[i] = 20.0 * (2.0 * rand() / RAND_MAX - 1); /* kept: no friction */
  }
  dem_params p;
  dem_params_default(&p);
  p.contact.E_Pa = 5e6;
  p.contact.restitution = 1.0;
  p.contact.friction = 0.0;
  p.timestep_fraction = fraction;
  dem_sim *sim = dem_sim_create(&p, &s, &err);
  if (!sim || dem_sim_run(sim, 0, NULL, NULL, &err)) {
    fprintf(stderr, "energy: %s\n", err.message);
    dem_sim_destroy(sim);
    return NAN;
  }
  dem_energy e0, e;
  dem_sim_energy(sim, &e0);
  double E0 = total(&e0), worst = 0;
  *contacts = 0;
  for (int k = 0; k < 100; k++) {
    if (dem_sim_run(sim, 100, NULL, NULL, &err)) {
      fprintf(stderr, "energy: %s\n", err.message);
      worst = NAN;
      break;
    }
    dem_sim_energy(sim, &e);
    *contacts += (long long)dem_sim_contacts(sim, NULL);
    double rel = fabs(total(&e) - E0) / fabs(E0);
    if (rel > worst) worst = rel;
  }
  printf("dt = %.3f T_R: E0 = %.9e J (kinetic %.3e), max |dE|/E0 = %.2e, "
         "contacts sampled %lld\n",
         fraction, E0, e0.kinetic_J, worst, *contacts);
  dem_sim_destroy(sim);
  return worst;
}

int main(void) {
  long long c1, c2;
  double d1 = drift(0.02, &c1), d2 = drift(0.01, &c2);
  CHECK_MSG(d1 < 1e-6, "energy drift %.3e at dt = 0.02 T_R", d1);
  CHECK_MSG(d2 < d1 / 4, "halving dt: drift %.3e -> %.3e (want >= 4x less)", d1,
        d2);
  CHECK_MSG(c1 > 10 && c2 > 10, "the gas must collide (saw %lld, %lld)", c1, c2);
  return check_report("test_dem_energy");
}
