/*
** dem_test: shared fixtures of the DEM engine tests (dem_test.h).
*/
#include "dem_test.h"

#include <stdlib.h>
#include <string.h>

double dem_test_collide(const dem_params *p0, double d_m, double v_rel,
                        double gap, long *steps_out) {
  dem_params p = *p0;
  p.floor_wall = 0;
  p.gravity_m_s2 = 0;
  cr_error err = {0};
  dem_state s;
  if (dem_state_alloc(&s, 2, &err)) return NAN;
  double r = 0.5 * d_m;
  for (int d = 0; d < 3; d++) {
    s.lo[d] = -20 * d_m;
    s.hi[d] = 20 * d_m;
  }
  for (int i = 0; i < 2; i++) {
    s.radius[i] = r;
    s.mass[i] = dem_sphere_mass(r, 2500);
    s.x[i] = (i ? 1 : -1) * (r + 0.5 * gap);
    s.vx[i] = (i ? -0.5 : 0.5) * v_rel;
  }
  dem_sim *sim = dem_sim_create(&p, &s, &err);
  if (!sim) {
    fprintf(stderr, "collide: %s\n", err.message);
    return NAN;
  }
  const dem_state *st = dem_sim_state(sim);
  /* run until the grains separate again, in chunks */
  long steps = 0, chunk = 200;
  int touched = 0;
  while (steps < 50000000) {
    if (dem_sim_run(sim, chunk, NULL, NULL, &err)) {
      fprintf(stderr, "collide: %s\n", err.message);
      dem_sim_destroy(sim);
      return NAN;
    }
    steps += chunk;
    size_t a = st->x[0] < st->x[1] ? 0 : 1, b = 1 - a;
    double dist = st->x[b] - st->x[a];
    if (dist < 2 * r) touched = 1;
    if (touched && dist > 2 * r + gap) break;
  }
  size_t a = st->x[0] < st->x[1] ? 0 : 1, b = 1 - a;
  double e = (st->vx[b] - st->vx[a]) / v_rel;
  if (steps_out) *steps_out = steps;
  dem_sim_destroy(sim);
  return e;
}

int dem_test_random_gas(dem_state *s, size_t n, double lx, double ly,
                        double lz, unsigned seed, cr_error *err) {
  if (dem_state_alloc(s, n, err)) return -1;
  s->lo[0] = s->lo[1] = s->lo[2] = 0;
  s->hi[0] = lx, s->hi[1] = ly, s->hi[2] = lz;
  srand(seed);
  for (size_t i = 0; i < n; i++) {
    double d = 0.0026 + 0.0016 * rand() / (double)RAND_MAX;
    s->radius[i] = 0.5 * d;
    s->mass[i] = dem_sphere_mass(s->radius[i], 2500);
    for (int tries = 0;; tries++) {
      if (tries > 100000) {
        dem_state_free(s);
        return cr_error_set(err, CR_EINVAL, "", "box too full");
      }
      double x = lx * rand() / ((double)RAND_MAX + 1);
      double y = ly * rand() / ((double)RAND_MAX + 1);
      double z = s->radius[i] + (lz - 2 * s->radius[i]) * rand() / (double)RAND_MAX;
      int ok = 1;
      for (size_t j = 0; j < i && ok; j++) {
        double dx = fabs(x - s->x[j]), dy = fabs(y - s->y[j]), dz = z - s->z[j];
        if (dx > 0.5 * lx) dx = lx - dx;
        if (dy > 0.5 * ly) dy = ly - dy;
        double rs = s->radius[i] + s->radius[j];
        ok = dx * dx + dy * dy + dz * dz > rs * rs;
      }
      if (ok) {
        s->x[i] = x, s->y[i] = y, s->z[i] = z;
        break;
      }
    }
  }
  return 0;
}
