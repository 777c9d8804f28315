/*
** test_dem_neighbor: the Verlet half list against brute force, with
** periodic images in x and y and polydisperse radii.
**   1. after a build the list holds exactly the pairs (with their image)
**      within R_i + R_j + skin, each once (brute force over 9 images);
**   2. the forces of the setup evaluation equal the brute-force sum of the
**      contact law over all touching pairs;
**   3. while grains move (no rebuild yet) every touching pair is listed,
**      and is among the candidates the force loop screened (screen.c),
**      on 1 and on 2 threads; every entry's touch flag says whether it
**      touches; also for two grains closing head-on, whose gap closes
**      twice as fast as either moves; and a grain reaching the floor
**      between builds meets the floor wall;
**   4. contact history survives rebuilds and spatial sorts: a run with a
**      tiny skin (a rebuild and sort nearly every step) follows a run with a
**      wide skin to round-off, with friction on (lost history would show as
**      O(1) differences in the tangential forces).
** The box is 13.5 mm wide in y, only 1.2 x the 2 (2 R_max + skin) minimum,
** so that images matter.
*/
#include <stdlib.h>
#include <string.h>

#include "dem_internal.h"
#include "dem_test.h"

#define N 160
#define LX 0.021
#define LY 0.0135
#define LZ 0.06

static int image_code(int sx, int sy) { return (sx + 1) * 3 + (sy + 1); }

/* Is (i, j with image code) or (j, i with the opposite image) listed?
** Returns how many times. */
static int listed(const dem_sim *sim, int i, int j, int code) {
  int opp = image_code(-(code / 3 - 1), -(code % 3 - 1)), count = 0;
  const dem_nlist *nl = &sim->nl;
  for (int p = nl->first[i]; p < nl->first[i + 1]; p++)
    if (nl->jn[p] == j && nl->shift[p] == code) count++;
  for (int p = nl->first[j]; p < nl->first[j + 1]; p++)
    if (nl->jn[p] == i && nl->shift[p] == opp) count++;
  return count;
}

/* Distance between i and the image (sx, sy) of j. */
static double dist(const dem_state *s, int i, int j, int sx, int sy) {
  double dx = s->x[i] - (s->x[j] + sx * (s->hi[0] - s->lo[0]));
  double dy = s->y[i] - (s->y[j] + sy * (s->hi[1] - s->lo[1]));
  double dz = s->z[i] - s->z[j];
  return sqrt(dx * dx + dy * dy + dz * dz);
}

static void check_list_exact(const dem_sim *sim) {
  const dem_state *s = &sim->s;
  size_t want = 0;
  for (int i = 0; i < (int)s->n; i++)
    for (int j = i + 1; j < (int)s->n; j++)
      for (int sx = -1; sx <= 1; sx++)
        for (int sy = -1; sy <= 1; sy++) {
          double cut = s->radius[i] + s->radius[j] + sim->p.skin_m;
          if (dist(s, i, j, sx, sy) > cut) continue;
          want++;
          int c = listed(sim, i, j, image_code(sx, sy));
          CHECK_MSG(c == 1, "pair %d-%d image (%d,%d) listed %d times", i, j, sx,
                sy, c);
        }
  CHECK_MSG(sim->nl.npairs == want, "list has %zu entries, brute force %zu",
        sim->nl.npairs, want);
}

static void check_touching_listed(const dem_sim *sim) {
  const dem_state *s = &sim->s;
  for (int i = 0; i < (int)s->n; i++)
    for (int j = i + 1; j < (int)s->n; j++)
      for (int sx = -1; sx <= 1; sx++)
        for (int sy = -1; sy <= 1; sy++)
          if (dist(s, i, j, sx, sy) < s->radius[i] + s->radius[j])
            CHECK_MSG(listed(sim, i, j, image_code(sx, sy)) == 1,
                  "touching pair %d-%d not listed", i, j);
}

/* After a step (no perturbation: positions are those of its evaluation)
** every touching entry is a candidate of the thread owning its row, and
** every entry's touch flag is whether it touches. */
static size_t touching_screened(const dem_sim *sim);

static void check_touching_screened(const dem_sim *sim) {
  CHECK_MSG(touching_screened(sim) > 0, "the packing must have contacts");
}

/* The same check where no contact is required yet. */
static void check_touching_screened_any(const dem_sim *sim) {
  touching_screened(sim);
}

/* Every touching entry is a candidate of its row's thread and every touch
** flag is right; returns the touching entries. */
static size_t touching_screened(const dem_sim *sim) {
  const dem_state *s = &sim->s;
  const dem_nlist *nl = &sim->nl;
  unsigned char *cand = calloc(nl->npairs + 1, 1);
  for (int t = 0; t < sim->nthreads; t++) {
    const dem_worker *w = &sim->workers[t];
    for (size_t k = 0; k < w->cand_n; k++) {
      CHECK_MSG(w->cand_i[k] >= (int)w->p0 && w->cand_i[k] < (int)w->p1,
            "thread %d holds a candidate of row %d", t, w->cand_i[k]);
      cand[w->cand_p[k]] = 1;
    }
  }
  size_t touching = 0;
  for (size_t i = 0; i < s->n; i++)
    for (int p = nl->first[i]; p < nl->first[i + 1]; p++) {
      int j = nl->jn[p], code = nl->shift[p];
      int t = dist(s, (int)i, j, code / 3 - 1, code % 3 - 1) <
              s->radius[i] + s->radius[j];
      touching += (size_t)t;
      CHECK_MSG(nl->touch[p] == t, "entry %d of row %zu: touch flag %d, touching %d",
            p, i, nl->touch[p], t);
      CHECK_MSG(!t || cand[p], "touching entry %d of row %zu was not screened", p,
            i);
    }
  free(cand);
  return touching;
}

/* Setup forces against the law summed over all touching pairs. */
static void check_forces(const dem_sim *sim) {
  const dem_state *s = &sim->s;
  size_t n = s->n;
  double *f = calloc(6 * n, sizeof *f), fmax = 0;
  for (int i = 0; i < (int)n; i++)
    for (int j = i + 1; j < (int)n; j++)
      for (int sx = -1; sx <= 1; sx++)
        for (int sy = -1; sy <= 1; sy++) {
          double ox = sx * (s->hi[0] - s->lo[0]), oy = sy * (s->hi[1] - s->lo[1]);
          dem_pair_in in = {
              .delx = s->x[i] - (s->x[j] + ox), .dely = s->y[i] - (s->y[j] + oy),
              .delz = s->z[i] - s->z[j], .radi = s->radius[i],
              .radj = s->radius[j], .mi = s->mass[i], .mj = s->mass[j],
              .vi = {s->vx[i], s->vy[i], s->vz[i]},
              .vj = {s->vx[j], s->vy[j], s->vz[j]},
              .wi = {s->wx[i], s->wy[i], s->wz[i]},
              .wj = {s->wx[j], s->wy[j], s->wz[j]}};
          in.rsq = in.delx * in.delx + in.dely * in.dely + in.delz * in.delz;
          double rs = in.radi + in.radj;
          if (!(in.rsq < rs * rs)) continue;
          double h[3] = {0, 0, 0};
          dem_pair_out out;
          sim->law->pair(sim->coeffs, &in, h, 0, &out);
          for (int k = 0; k < 3; k++) {
            f[6 * i + k] += out.f[k];
            f[6 * j + k] -= out.f[k];
            f[6 * i + 3 + k] += out.ti[k];
            f[6 * j + 3 + k] += out.tj[k];
          }
        }
  for (size_t i = 0; i < 6 * n; i++) fmax = fmax > fabs(f[i]) ? fmax : fabs(f[i]);
  double worst = 0;
  for (size_t i = 0; i < n; i++) {
    double got[6] = {s->fx[i], s->fy[i], s->fz[i], s->tx[i], s->ty[i], s->tz[i]};
    for (int k = 0; k < 6; k++) {
      double d = fabs(got[k] - f[6 * i + k]) / fmax;
      if (d > worst) worst = d;
    }
  }
  printf("setup forces vs brute force: max |diff| / max|F| = %.2e\n", worst);
  CHECK_MSG(worst < 1e-12, "forces differ by %.3e of the largest", worst);
  CHECK_MSG(fmax > 0, "the packing must have contacts");
  free(f);
}

static dem_sim *make_threads(double skin, int sort_every, int threads,
                             cr_error *err) {
  dem_state s;
  if (dem_test_random_gas(&s, N, LX, LY, LZ, 5, err)) return NULL;
  srand(9);
  for (size_t i = 0; i < s.n; i++) {
    s.radius[i] *= 1.08; /* overlaps: contacts everywhere */
    s.vx[i] = 0.05 * (2.0 * rand() / RAND_MAX - 1);
    s.vy[i] = 0.05 * (2.0 * rand() / RAND_MAX - 1);
    s.vz[i] = 0.05 * (2.0 * rand() / RAND_MAX - 1);
    s.wx[i] = 10 * (2.0 * rand() / RAND_MAX - 1);
  }
  dem_params p;
  dem_params_default(&p);
  p.contact.E_Pa = 5e5;
  p.contact.damping = DEM_DAMPING_TSUJI;
  p.gravity_m_s2 = 0;
  p.floor_wall = 0;
  p.skin_m = skin;
  p.sort_every = sort_every;
  p.threads = threads;
  return dem_sim_create(&p, &s, err);
}

static dem_sim *make(double skin, int sort_every, cr_error *err) {
  return make_threads(skin, sort_every, 1, err);
}

/* n grains of radius R (density 2500) at rest at the origin of a 12 mm
** box; the caller places them. */
static int equal_grains(dem_state *s, size_t n, double R) {
  cr_error err = {0};
  if (dem_state_alloc(s, n, &err)) {
    CHECK_MSG(0, "%s", err.message);
    return -1;
  }
  for (int d = 0; d < 3; d++) s->lo[d] = 0, s->hi[d] = 0.012;
  for (size_t i = 0; i < n; i++) {
    s->radius[i] = R;
    s->mass[i] = 2500 * 4.0 / 3.0 * M_PI * R * R * R;
  }
  return 0;
}

/* A few grains without gravity at E = 5e5 Pa, from s (taken over). */
static dem_sim *weightless(dem_state *s, double skin, int floor_wall) {
  cr_error err = {0};
  dem_params p;
  dem_params_default(&p);
  p.contact.E_Pa = 5e5;
  p.gravity_m_s2 = 0;
  p.floor_wall = floor_wall;
  p.skin_m = skin;
  dem_sim *sim = dem_sim_create(&p, s, &err);
  CHECK_MSG(sim != NULL, "%s", err.message);
  return sim;
}

/* Two grains closing head-on, each at the same speed, in an otherwise
** still box: their gap closes twice as fast as either grain moves, so the
** screen must add the row grain's own displacement to the team's largest
** (with the largest alone, the pair touches before its row is screened).
** Each moves 0.3 skin before contact, under the skin/2 that rebuilds. */
static void closing_pair(void) {
  const double R = 1e-3, skin = 1e-3, gap = 0.6 * skin, v = 0.01;
  cr_error err = {0};
  dem_state s;
  if (equal_grains(&s, 3, R)) return;
  double x[3] = {0.003, 0.003 + 2 * R + gap, 0.009}, y[3] = {0.004, 0.004, 0.009};
  for (size_t i = 0; i < 3; i++) s.x[i] = x[i], s.y[i] = y[i], s.z[i] = 0.005;
  s.vx[0] = v, s.vx[1] = -v;
  dem_sim *sim = weightless(&s, skin, 0);
  if (!sim) return;
  int touched = 0;
  for (int k = 0; k < 200 && !touched && !check_failures; k++) {
    CHECK_MSG(dem_sim_run(sim, 20, NULL, NULL, &err) == 0, "%s", err.message);
    CHECK_MSG(dem_sim_rebuild_count(sim) == 1, "the list was rebuilt (%lld)",
          dem_sim_rebuild_count(sim));
    check_touching_screened_any(sim);
    touched = dem_sim_contacts(sim, NULL) > 0;
  }
  CHECK_MSG(touched, "the pair never touched");
  dem_sim_destroy(sim);
}

/* A grain 0.45 skin above floor contact at the build, falling: it reaches
** the floor before it has moved skin/2, so no rebuild comes first, and the
** floor wall must already know it (dem_sim_index_floor) to stop it. */
static void floor_approach(void) {
  const double R = 1e-3, skin = 1e-3, v = 0.02;
  cr_error err = {0};
  dem_state s;
  if (equal_grains(&s, 1, R)) return;
  s.x[0] = s.y[0] = 0.006;
  s.z[0] = R + 0.45 * skin;
  s.vz[0] = -v;
  dem_sim *sim = weightless(&s, skin, 1);
  if (!sim) return;
  const dem_state *st = dem_sim_state(sim);
  int bounced = 0;
  for (int k = 0; k < 400 && !bounced; k++) {
    CHECK_MSG(dem_sim_run(sim, 10, NULL, NULL, &err) == 0, "%s", err.message);
    CHECK_MSG(st->z[0] > 0.5 * R, "the grain sank to z = %g m", st->z[0]);
    bounced = st->vz[0] > 0;
  }
  CHECK_MSG(bounced, "the grain never bounced off the floor");
  CHECK_MSG(dem_sim_rebuild_count(sim) == 1, "%lld builds: the test needs one",
        dem_sim_rebuild_count(sim));
  dem_sim_destroy(sim);
}

int main(void) {
  cr_error err = {0};
  closing_pair();
  floor_approach();
  dem_sim *sim = make(0.001, 1, &err);
  REQUIRE_OK(sim == NULL, err);
  REQUIRE_OK(dem_sim_run(sim, 0, NULL, NULL, &err), err);
  check_list_exact(sim);
  check_forces(sim);
  long long builds = dem_sim_rebuild_count(sim);
  for (int k = 0; k < 20; k++) {
    REQUIRE_OK(dem_sim_run(sim, 25, NULL, NULL, &err), err);
    check_touching_listed(sim);
    check_touching_screened(sim);
    if (k % 5 == 4) { /* force a build here and check it */
      dem_sim_state_changed(sim);
      REQUIRE_OK(dem_sim_run(sim, 0, NULL, NULL, &err), err);
      check_list_exact(sim);
    }
  }
  printf("moving: %lld builds in 500 steps\n",
         dem_sim_rebuild_count(sim) - builds);
  dem_sim_destroy(sim);

  /* the same on two threads, each screening its own rows */
  dem_sim *two = make_threads(0.001, 1, 2, &err);
  REQUIRE_OK(two == NULL, err);
  for (int k = 0; k < 8; k++) {
    REQUIRE_OK(dem_sim_run(two, 25, NULL, NULL, &err), err);
    check_touching_screened(two);
  }
  dem_sim_destroy(two);

  /* history across rebuilds: tiny skin vs wide skin */
  dem_sim *a = make(2e-6, 1, &err), *b = make(0.002, 0, &err);
  REQUIRE_OK(a == NULL || b == NULL, err);
  REQUIRE_OK(dem_sim_run(a, 400, NULL, NULL, &err), err);
  REQUIRE_OK(dem_sim_run(b, 400, NULL, NULL, &err), err);
  printf("tiny skin: %lld builds, %lld sorts; wide skin: %lld builds\n",
         dem_sim_rebuild_count(a), dem_sim_sort_count(a),
         dem_sim_rebuild_count(b));
  CHECK_MSG(dem_sim_rebuild_count(a) > 100, "tiny skin must rebuild often");
  const dem_state *sa = dem_sim_state(a), *sb = dem_sim_state(b);
  long long *slot = calloc(N + 1, sizeof *slot);
  for (size_t i = 0; i < sb->n; i++) slot[sb->id[i]] = (long long)i;
  double dv = 0, dw = 0, vmax = 0, wmax = 0;
  for (size_t i = 0; i < sa->n; i++) {
    size_t k = (size_t)slot[sa->id[i]];
    double ua = dem_state_unwrapped_x(sa, i), ub = dem_state_unwrapped_x(sb, k);
    CHECK_MSG(fabs(ua - ub) < 1e-12, "grain %lld x differs by %g", sa->id[i],
          ua - ub);
    dv = fmax(dv, fabs(sa->vx[i] - sb->vx[k]) + fabs(sa->vy[i] - sb->vy[k]) +
                      fabs(sa->vz[i] - sb->vz[k]));
    dw = fmax(dw, fabs(sa->wx[i] - sb->wx[k]) + fabs(sa->wy[i] - sb->wy[k]) +
                      fabs(sa->wz[i] - sb->wz[k]));
    vmax = fmax(vmax, fabs(sb->vx[i]) + fabs(sb->vy[i]) + fabs(sb->vz[i]));
    wmax = fmax(wmax, fabs(sb->wx[i]) + fabs(sb->wy[i]) + fabs(sb->wz[i]));
  }
  printf("after 400 steps: max |dv| = %.2e (of %.2e), max |dw| = %.2e (of "
         "%.2e)\n", dv, vmax, dw, wmax);
  CHECK_MSG(dv < 1e-9 * vmax && dw < 1e-9 * wmax, "histories diverged");
  free(slot);
  dem_sim_destroy(a);
  dem_sim_destroy(b);
  return check_report("test_dem_neighbor");
}
