/*
** test_dem_walls: the flat side walls against hand-computed numbers.
**   - Two grains pressed into the y = lo and y = hi walls by delta, sliding
**     along x, no gravity, no floor: after the setup evaluation each has
**     exactly the Hertz normal force of the 29 Sep 2021 wall law along the
**     wall's normal and no tangential force (zero history); after one
**     step, the Hertz force at the new overlap with its normal damping,
**     and a tangential force capped at mu_w |F_n| against the sliding,
**     with the torque -R n x F_t; with the walls' friction left
**     at NaN, mu_w is the grains' friction.  The two grains sit at the
**     same x and z, 1.8 R apart through the y boundary: periodic in y they
**     would touch, so any y image left in the list would show.
**   - A gas thrown at the walls for 3000 steps: no grain centre leaves
**     [lo, hi) in y, no image count changes, and grains do hit the walls.
**   - The parameter rules: friction < 0 and a box narrower than 3 d_max
**     are refused with the field named.
*/
#include <math.h>
#include <string.h>

#include "dem_test.h"

#define E_PA 5e6
#define NU 0.45
#define E_REST 0.01

static void pressed_pair(dem_state *s, double R, double delta) {
  cr_error err = {0};
  dem_state_alloc(s, 2, &err);
  s->lo[0] = s->lo[1] = s->lo[2] = 0;
  s->hi[0] = 0.03, s->hi[1] = 4 * (2 * R), s->hi[2] = 0.03;
  double y[2] = {s->lo[1] + R - delta, s->hi[1] - R + delta};
  for (int i = 0; i < 2; i++) {
    s->radius[i] = R;
    s->mass[i] = dem_sphere_mass(R, 2500);
    s->x[i] = 0.01, s->y[i] = y[i], s->z[i] = 0.01;
    s->vx[i] = 1.0; /* sliding along +x: far above the Coulomb limit */
  }
}

/* Relative difference, exact zero against zero. */
static double rel(double got, double want) {
  if (want == 0) return fabs(got);
  return fabs(got - want) / fabs(want);
}

static int check_pressed(double wall_mu, double grain_mu) {
  const double R = 0.00165, delta = 1e-5;
  dem_state s;
  pressed_pair(&s, R, delta);
  dem_params p;
  dem_params_default(&p);
  p.contact.E_Pa = E_PA;
  p.contact.poisson = NU;
  p.contact.restitution = E_REST;
  p.contact.damping = DEM_DAMPING_TSUJI;
  p.contact.friction = grain_mu;
  p.gravity_m_s2 = 0;
  p.floor_wall = 0;
  p.timestep_s = 1e-6;
  p.side_walls.type = DEM_SIDE_WALLS_FLAT;
  p.side_walls.friction = wall_mu;
  cr_error err = {0};
  dem_sim *sim = dem_sim_create(&p, &s, &err);
  REQUIRE_OK(sim == NULL, err);
  /* the wall law by hand: k_n = E/(2(1-nu)) 4/3, a = sqrt(R delta),
  ** F_n = k_n a delta - eta_n v_n with eta_n = alpha sqrt(m k_n a);
  ** tangential: xi = v_t dt after the first step, trial
  ** -(k_t a xi + eta_t v_t), capped at mu |F_n| against the sliding */
  double mu = isnan(wall_mu) ? grain_mu : wall_mu;
  double kn = E_PA / (2 * (1 - NU)) * (4.0 / 3.0);
  double m = dem_sphere_mass(R, 2500), dt = p.timestep_s;
  double alpha = dem_damping_alpha(DEM_DAMPING_TSUJI, E_REST);
  /* setup evaluation (LAMMPS run 0): the history is not advanced, and a
  ** zero history gives no tangential force however fast the sliding */
  REQUIRE_OK(dem_sim_run(sim, 0, NULL, NULL, &err), err);
  const dem_state *st = dem_sim_state(sim);
  double a0 = sqrt(R * delta), Fn0 = kn * a0 * delta;
  double f0[2];
  for (size_t i = 0; i < 2; i++) {
    double ny = st->y[i] < 0.5 * st->hi[1] ? 1.0 : -1.0; /* lo: +y, hi: -y */
    f0[st->id[i] - 1] = st->fy[i];
    CHECK_MSG(rel(st->fy[i], ny * Fn0) < 1e-12 && st->fx[i] == 0 &&
              st->fz[i] == 0 && st->tz[i] == 0,
          "setup: grain %zu f = (%g, %.17g, %g), hand (0, %.17g, 0)", i,
          st->fx[i], st->fy[i], st->fz[i], ny * Fn0);
  }
  double y0[2];
  for (size_t i = 0; i < 2; i++) y0[st->id[i] - 1] = st->y[i];
  REQUIRE_OK(dem_sim_run(sim, 1, NULL, NULL, &err), err);
  st = dem_sim_state(sim);
  for (size_t i = 0; i < 2; i++) {
    size_t k0 = (size_t)st->id[i] - 1; /* by id: slots may be re-sorted */
    double ny = st->y[i] < 0.5 * st->hi[1] ? 1.0 : -1.0;
    double wall = ny > 0 ? st->lo[1] : st->hi[1];
    /* velocity Verlet: the force is evaluated at y1 with the half-step v */
    double vy = 0.5 * dt / m * f0[k0], y1 = y0[k0] + dt * vy;
    double d = R - fabs(y1 - wall), a = sqrt(R * d);
    double eta = alpha * sqrt(m * kn * a);
    double Fn = kn * a * d - eta * (vy * ny);
    CHECK_MSG(eta * 1.0 > 10 * mu * Fn, "the case must slide (eta v %g, mu F_n %g)",
          eta, mu * Fn);
    double want_f[3] = {-mu * fabs(Fn), ny * Fn, 0.0};
    /* T = -R n x F_t with n = (0, ny, 0), F_t = (-mu |F_n|, 0, 0) */
    double want_t[3] = {0.0, 0.0, -R * (ny * mu * fabs(Fn))};
    double got_f[3] = {st->fx[i], st->fy[i], st->fz[i]};
    double got_t[3] = {st->tx[i], st->ty[i], st->tz[i]};
    for (int k = 0; k < 3; k++) {
      CHECK_MSG(rel(got_f[k], want_f[k]) < 1e-12,
            "mu %g grain %zu f[%d] = %.17g, hand %.17g", mu, i, k, got_f[k],
            want_f[k]);
      CHECK_MSG(rel(got_t[k], want_t[k]) < 1e-12,
            "mu %g grain %zu t[%d] = %.17g, hand %.17g", mu, i, k, got_t[k],
            want_t[k]);
    }
    if (i == 0)
      printf("pressed grains, wall friction %g: F_n %.6g N, F_t %.6g N as "
             "by hand\n", mu, Fn, mu * fabs(Fn));
  }
  CHECK_MSG(dem_sim_contacts(sim, NULL) == 2, "%zu contacts, want the 2 walls",
        dem_sim_contacts(sim, NULL));
  dem_sim_destroy(sim);
  return 0;
}

typedef struct bounds {
  size_t outside, touching, image_moves;
} bounds;

static int watch(void *user, dem_sim *sim, cr_error *err) {
  (void)err;
  bounds *b = user;
  const dem_state *s = dem_sim_state(sim);
  for (size_t i = 0; i < s->n; i++) {
    b->outside += !(s->y[i] >= s->lo[1] && s->y[i] < s->hi[1]);
    b->image_moves += s->iy[i] != 0;
    b->touching += s->type[i] != DEM_TYPE_FROZEN &&
                   (s->y[i] - s->lo[1] < s->radius[i] ||
                    s->hi[1] - s->y[i] < s->radius[i]);
  }
  return 0;
}

static int check_confined(void) {
  dem_state s;
  cr_error err = {0};
  const double margin = 0.0022; /* R_max: the gas starts clear of the walls */
  REQUIRE_OK(dem_test_random_gas(&s, 200, 0.03, 0.012, 0.06, 5, &err), err);
  for (size_t i = 0; i < s.n; i++) {
    s.y[i] += margin;
    s.vy[i] = (s.y[i] < 0.006 + margin ? -1.0 : 1.0) * (0.5 + 0.01 * (i % 50));
  }
  s.hi[1] += 2 * margin;
  dem_params p;
  dem_params_default(&p);
  p.contact.E_Pa = E_PA;
  p.contact.damping = DEM_DAMPING_TSUJI;
  p.theta_deg = 26;
  p.side_walls.type = DEM_SIDE_WALLS_FLAT;
  dem_sim *sim = dem_sim_create(&p, &s, &err);
  REQUIRE_OK(sim == NULL, err);
  bounds b = {0};
  dem_observer obs = {.every = 10, .fn = watch, .user = &b};
  REQUIRE_OK(dem_sim_run(sim, 3000, &obs, NULL, &err), err);
  printf("gas between the walls: %zu grain-samples on a wall, %zu outside, "
         "%zu with a y image\n", b.touching, b.outside, b.image_moves);
  CHECK_MSG(b.touching > 100, "the gas must hit the walls");
  CHECK_MSG(b.outside == 0, "%zu grain-samples outside the walls", b.outside);
  CHECK_MSG(b.image_moves == 0, "%zu grain-samples wrapped in y", b.image_moves);
  dem_sim_destroy(sim);
  return 0;
}

static int check_rules(void) {
  dem_params p;
  dem_params_default(&p);
  p.side_walls.type = DEM_SIDE_WALLS_FLAT;
  p.side_walls.friction = -0.1;
  cr_error err = {0};
  CHECK_MSG(dem_params_check(&p, &err) != 0 &&
            strcmp(err.field, "params.side_walls.friction") == 0,
        "friction -0.1: %s: %s", err.field, err.message);
  p.side_walls.friction = NAN;
  cr_error_clear(&err);
  CHECK_MSG(dem_params_check(&p, &err) == 0, "NaN friction (the grains'): %s",
        err.message);
  double lo[3] = {0, 0, 0}, hi[3] = {0.1, 0.0125, 0.1};
  CHECK_MSG(dem_params_check_box(&p, lo, hi, 0.0021, &err) != 0 &&
            strcmp(err.field, "params.side_walls") == 0,
        "box 0.0125 m < 3 d_max: %s: %s", err.field, err.message);
  cr_error_clear(&err);
  hi[1] = 0.0126;
  CHECK_MSG(dem_params_check_box(&p, lo, hi, 0.0021, &err) == 0,
        "box of exactly 3 d_max: %s", err.message);
  p.side_walls.type = DEM_SIDE_WALLS_NONE;
  hi[1] = 0.001;
  CHECK_MSG(dem_params_check_box(&p, lo, hi, 0.0021, &err) == 0,
        "no walls, no width rule: %s", err.message);
  /* the engine applies the rule too */
  dem_state s;
  pressed_pair(&s, 0.00165, 1e-5);
  s.hi[1] = 5 * 0.00165;
  dem_params_default(&p);
  p.contact.E_Pa = E_PA;
  p.side_walls.type = DEM_SIDE_WALLS_FLAT;
  cr_error_clear(&err);
  dem_sim *sim = dem_sim_create(&p, &s, &err);
  CHECK_MSG(sim == NULL && strcmp(err.field, "params.side_walls") == 0,
        "narrow box accepted by dem_sim_create (%s)", err.message);
  dem_sim_destroy(sim);
  return 0;
}

int main(void) {
  int rc = check_pressed(0.2, 0.5) | check_pressed(NAN, 0.5) |
           check_confined() | check_rules();
  int report = check_report("test_dem_walls");
  return rc || report ? 1 : 0;
}
