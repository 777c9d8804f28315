/*
** test_dem_checkpoint: bit-identical reruns and checkpoint/resume.
** A tilted, perturbed, frictional packing with a frozen base runs 600 steps
** (rebuilds and sorts happen; an observer samples the virial every 100
** steps).  For 1 and for 2 threads:
**   - a second identical run gives the same bits (positions, images,
**     velocities, spins, forces, torques and the sampled virials);
**   - 300 steps, checkpoint, a new sim from the file, 300 more steps give
**     the same bits as the uninterrupted run, and a caller's dataset added
**     through the checkpoint hook reads back unchanged;
**   - the simulated time is the same bits whichever way the run was cut
**     (one call, chunks of 100 for the observer, a checkpoint), and is
**     step x dt exactly.
** The same with flat side walls (friction 0.3), grains thrown at them:
** the walls' contact histories cross the checkpoint (grains touch a wall
** there) and the resume is bit-identical.
** The same with sparse, timed kicks (perturbation_fraction 0.3,
** perturbation_interval_s 2.6 dt: 30% of the mobile grains every 3 steps,
** a new set each kick): the resume is bit-identical.
** Two threads on one list across the checkpoint: the resume keeps the
** build's split of the rows between the threads.
** The clock (1 thread): after a change of dt at step k the time is
** t(k) + (step - k) dt_new; a checkpoint keeps it; a format 1 checkpoint
** (time_s only) still reads, resuming from its time_s; an unknown format
** fails with a message naming it.
*/
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hdf5.h>

#include "dem_test.h"
#include "h5util.h"

#define N 300
#define STEPS 600

typedef struct snap {
  double v[N][18];
  double virial_sum[6];
  int observed;
} snap;

static void take(const dem_sim *simc, snap *sn) {
  dem_sim *sim = (dem_sim *)simc;
  const dem_state *s = dem_sim_state(sim);
  for (size_t i = 0; i < s->n; i++) {
    double *r = sn->v[s->id[i] - 1];
    double vals[18] = {s->x[i], s->y[i], s->z[i], s->ix[i], s->iy[i], s->iz[i],
                       s->vx[i], s->vy[i], s->vz[i], s->wx[i], s->wy[i],
                       s->wz[i], s->fx[i], s->fy[i], s->fz[i], s->tx[i],
                       s->ty[i], s->tz[i]};
    memcpy(r, vals, sizeof vals);
  }
}

static int observe(void *user, dem_sim *sim, cr_error *err) {
  (void)err;
  snap *sn = user;
  const dem_state *s = dem_sim_state(sim);
  /* order-independent only up to round-off, so sum in id order */
  double *by_id = calloc(6 * s->n, sizeof *by_id);
  if (!by_id) return CR_ENOMEM;
  for (size_t i = 0; i < s->n; i++)
    memcpy(by_id + 6 * (s->id[i] - 1), s->virial + 6 * i, 6 * sizeof(double));
  for (size_t i = 0; i < s->n; i++)
    for (int k = 0; k < 6; k++) sn->virial_sum[k] += by_id[6 * i + k];
  free(by_id);
  sn->observed++;
  return 0;
}

/* 1: make() builds the walled variant (side walls, friction 0.3). */
static int g_walls;
/* 1: make() kicks 30% of the mobile grains every 2.6 dt (3 steps). */
static int g_sparse;
/* The walled box: the gas of the periodic one, moved clear of the walls
** by WALL_MARGIN_M (about R_max), in a box 2 WALL_MARGIN_M wider in y. */
#define WALL_MARGIN_M 0.0022

/* skin_m 2e-5 with perturbation rebuilds every few steps; calm (level,
** no perturbation, skin_m 1e-3, a shallower box) settles into a packing
** that keeps one list for hundreds of steps. */
static dem_sim *make_with(int threads, int calm, cr_error *err) {
  dem_state s;
  if (dem_test_random_gas(&s, N, 0.024, 0.0135, calm ? 0.08 : 0.1, 21, err))
    return NULL;
  srand(4);
  for (size_t i = 0; i < s.n; i++) {
    s.radius[i] *= 1.05;
    if (s.z[i] < 0.004) s.type[i] = DEM_TYPE_FROZEN;
    else s.vz[i] = -0.3 * rand() / RAND_MAX;
  }
  if (g_walls) {
    double mid = 0.5 * s.hi[1];
    for (size_t i = 0; i < s.n; i++) {
      s.y[i] += WALL_MARGIN_M;
      /* towards the nearer wall, up to 1 m/s */
      if (s.type[i] != DEM_TYPE_FROZEN)
        s.vy[i] = (s.y[i] < mid + WALL_MARGIN_M ? -1.0 : 1.0) * rand() /
                  RAND_MAX;
    }
    s.hi[1] += 2 * WALL_MARGIN_M;
  }
  dem_params p;
  dem_params_default(&p);
  p.contact.E_Pa = 5e6;
  p.contact.damping = DEM_DAMPING_TSUJI;
  p.theta_deg = calm ? 0 : 26;
  p.skin_m = calm ? 1e-3 : 2e-5;
  p.sort_every = 3;
  p.perturbation_m = calm ? 0 : 1e-6;
  p.perturbation_every = 3;
  p.seed = 77;
  p.threads = threads;
  if (g_walls) {
    p.side_walls.type = DEM_SIDE_WALLS_FLAT;
    p.side_walls.friction = 0.3;
  }
  if (g_sparse) {
    double dt;
    if (dem_timestep_resolve(&p, &s, &dt, err)) {
      dem_state_free(&s);
      return NULL;
    }
    p.perturbation_every = 1; /* the interval replaces it */
    p.perturbation_fraction = 0.3;
    p.perturbation_interval_s = 2.6 * dt;
  }
  return dem_sim_create(&p, &s, err);
}

/* Mobile grains overlapping a side wall (y - lo < R or hi - y < R). */
static size_t on_side_walls(dem_sim *sim) {
  const dem_state *s = dem_sim_state(sim);
  size_t k = 0;
  for (size_t i = 0; i < s->n; i++)
    k += s->type[i] != DEM_TYPE_FROZEN &&
         (s->y[i] - s->lo[1] < s->radius[i] || s->hi[1] - s->y[i] < s->radius[i]);
  return k;
}

static dem_sim *make(int threads, cr_error *err) {
  return make_with(threads, 0, err);
}

static int run(dem_sim *sim, long steps, snap *sn, cr_error *err) {
  dem_observer obs = {.every = 100, .need_virial = 1, .fn = observe, .user = sn};
  return dem_sim_run(sim, steps, &obs, NULL, err);
}

static const double user_data[4] = {1.5, -2.25, 3e-300, 42};

static int hook_write(void *user, hid_t g, cr_error *err) {
  (void)user;
  if (cr_h5_write_doubles(g, "accumulator", user_data, 4, "1", "test"))
    return cr_error_set(err, CR_EIO, "", "hook write failed");
  return 0;
}

static int hook_read(void *user, hid_t g, cr_error *err) {
  double *v;
  size_t n;
  if (cr_h5_read_doubles(g, "accumulator", &v, &n))
    return cr_error_set(err, CR_EIO, "", "hook read failed");
  *(int *)user = n == 4 && memcmp(v, user_data, sizeof user_data) == 0;
  free(v);
  return 0;
}

static int same(const snap *a, const snap *b, const char *what) {
  int ok = memcmp(a->v, b->v, sizeof a->v) == 0 &&
           memcmp(a->virial_sum, b->virial_sum, sizeof a->virial_sum) == 0 &&
           a->observed == b->observed;
  CHECK_MSG(ok, "%s: not bit-identical", what);
  return ok;
}

static int one_thread_count(int threads, const char *dir) {
  cr_error err = {0};
  static snap a, b, c;
  memset(&a, 0, sizeof a), memset(&b, 0, sizeof b), memset(&c, 0, sizeof c);
  dem_sim *sa = make(threads, &err);
  REQUIRE_OK(sa == NULL, err);
  REQUIRE_OK(run(sa, STEPS, &a, &err), err);
  take(sa, &a);
  double t_one_call = dem_sim_time_s(sa);
  CHECK_MSG(t_one_call == (double)STEPS * dem_sim_timestep(sa),
        "time %.17g s is not %d x dt", t_one_call, STEPS);
  printf("threads %d: %lld builds, %lld sorts, %d observations\n", threads,
         dem_sim_rebuild_count(sa), dem_sim_sort_count(sa), a.observed);
  CHECK_MSG(dem_sim_rebuild_count(sa) > 5 && dem_sim_sort_count(sa) > 1,
        "the run must rebuild and sort");
  dem_sim_destroy(sa);

  dem_sim *sb = make(threads, &err);
  REQUIRE_OK(sb == NULL, err);
  REQUIRE_OK(run(sb, STEPS, &b, &err), err);
  take(sb, &b);
  dem_sim_destroy(sb);
  same(&a, &b, "rerun");

  char path[512];
  snprintf(path, sizeof path, "%s/ckpt_%d.h5", dir, threads);
  dem_sim *sc = make(threads, &err);
  REQUIRE_OK(sc == NULL, err);
  REQUIRE_OK(run(sc, STEPS / 2, &c, &err), err);
  if (g_walls) {
    size_t k = on_side_walls(sc);
    printf("walls, threads %d: %zu grains on the side walls at the "
           "checkpoint\n", threads, k);
    CHECK_MSG(k > 0, "no grain touches a side wall at the checkpoint");
  }
  dem_checkpoint_hook hook = {hook_write, hook_read, NULL};
  REQUIRE_OK(dem_checkpoint_write(sc, path, &hook, &err), err);
  dem_sim_destroy(sc);
  int user_ok = 0;
  hook.user = &user_ok;
  dem_sim *sr = dem_checkpoint_read(path, 0, &hook, &err);
  REQUIRE_OK(sr == NULL, err);
  CHECK_MSG(user_ok, "hook dataset did not read back");
  CHECK_MSG(dem_sim_step(sr) == STEPS / 2, "resumed at step %lld",
        dem_sim_step(sr));
  REQUIRE_OK(run(sr, STEPS - STEPS / 2, &c, &err), err);
  take(sr, &c);
  CHECK_MSG(dem_sim_time_s(sr) == t_one_call,
        "resumed run ends at %.17g s, the uninterrupted one at %.17g s",
        dem_sim_time_s(sr), t_one_call);
  dem_sim_destroy(sr);
  same(&a, &c, "checkpoint resume");
  unlink(path);
  return 0;
}

/* Two threads, one list for the whole run: the resumed runs (from the
** settled state, then from halfway) use the list built before the
** checkpoints, so they must split the rows between the threads as that
** build did (from overlaps the restored list no longer holds), or contacts
** land in the other thread's sum and the bits differ. */
static int check_partition_kept(const char *dir) {
  enum { SETTLE = 36000, HALF = 150 };
  cr_error err = {0};
  static snap a, c;
  memset(&a, 0, sizeof a), memset(&c, 0, sizeof c);
  char base[512], mid[512];
  snprintf(base, sizeof base, "%s/ckpt_settled.h5", dir);
  snprintf(mid, sizeof mid, "%s/ckpt_calm.h5", dir);
  /* the uninterrupted run goes on in memory from the settled state, on the
  ** partition its last build made */
  dem_sim *sa = make_with(2, 1, &err);
  REQUIRE_OK(sa == NULL, err);
  REQUIRE_OK(dem_sim_run(sa, SETTLE, NULL, NULL, &err), err);
  size_t contacts = dem_sim_contacts(sa, NULL);
  CHECK_MSG(contacts > N, "settled packing has %zu contacts", contacts);
  REQUIRE_OK(dem_checkpoint_write(sa, base, NULL, &err), err);
  long long builds = dem_sim_rebuild_count(sa);
  REQUIRE_OK(run(sa, 2 * HALF, &a, &err), err);
  take(sa, &a);
  CHECK_MSG(dem_sim_rebuild_count(sa) == builds,
        "the calm run rebuilt its list; the test needs one list throughout");
  dem_sim_destroy(sa);

  dem_sim *sc = dem_checkpoint_read(base, 0, NULL, &err);
  REQUIRE_OK(sc == NULL, err);
  REQUIRE_OK(run(sc, HALF, &c, &err), err);
  REQUIRE_OK(dem_checkpoint_write(sc, mid, NULL, &err), err);
  dem_sim_destroy(sc);
  dem_sim *sr = dem_checkpoint_read(mid, 0, NULL, &err);
  REQUIRE_OK(sr == NULL, err);
  REQUIRE_OK(run(sr, HALF, &c, &err), err);
  take(sr, &c);
  dem_sim_destroy(sr);
  same(&a, &c, "calm checkpoint resume on 2 threads");
  unlink(base);
  unlink(mid);
  return 0;
}

/* Rewrites /sim of a checkpoint as format `format` without the format 2
** clock attributes (what a format 1 file holds). */
static int downgrade(const char *path, long long format) {
  hid_t f = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
  if (f < 0) return -1;
  hid_t g = H5Gopen2(f, "sim", H5P_DEFAULT);
  int rc = g < 0 || H5Adelete(g, "format") < 0 ||
           cr_h5_attr_int(g, "format", format) != 0 ||
           H5Adelete(g, "time0_s") < 0 || H5Adelete(g, "step_time0") < 0;
  if (g >= 0) H5Gclose(g);
  /* nor the format 5 params (read as their defaults) */
  hid_t pg = rc ? -1 : H5Gopen2(f, "params", H5P_DEFAULT);
  rc = rc || pg < 0 || H5Adelete(pg, "perturbation_fraction") < 0 ||
       H5Adelete(pg, "perturbation_interval_s") < 0;
  if (pg >= 0) H5Gclose(pg);
  if (H5Fclose(f) < 0) rc = 1;
  return rc ? -1 : 0;
}

static int check_clock(const char *dir) {
  cr_error err = {0};
  dem_sim *sim = make(1, &err);
  REQUIRE_OK(sim == NULL, err);
  double dt1 = dem_sim_timestep(sim);
  REQUIRE_OK(dem_sim_run(sim, 10, NULL, NULL, &err), err);
  dem_params p = *dem_sim_params(sim);
  p.timestep_s = 0.5 * dt1;
  REQUIRE_OK(dem_sim_set_params(sim, &p, &err), err);
  double dt2 = dem_sim_timestep(sim);
  CHECK_MSG(dt2 == 0.5 * dt1, "dt %.17g s, asked for %.17g s", dt2, 0.5 * dt1);
  REQUIRE_OK(dem_sim_run(sim, 3, NULL, NULL, &err), err);
  REQUIRE_OK(dem_sim_run(sim, 4, NULL, NULL, &err), err);
  double want = 10 * dt1 + 7 * dt2;
  CHECK_MSG(dem_sim_time_s(sim) == want, "after a dt change: %.17g s, want %.17g s",
        dem_sim_time_s(sim), want);
  p.theta_deg = 27; /* same dt: the clock goes on as it was */
  REQUIRE_OK(dem_sim_set_params(sim, &p, &err), err);
  REQUIRE_OK(dem_sim_run(sim, 5, NULL, NULL, &err), err);
  want = 10 * dt1 + 12 * dt2;
  CHECK_MSG(dem_sim_time_s(sim) == want, "after a theta change: %.17g s, want %.17g s",
        dem_sim_time_s(sim), want);

  char path[512];
  snprintf(path, sizeof path, "%s/clock.h5", dir);
  REQUIRE_OK(dem_checkpoint_write(sim, path, NULL, &err), err);
  dem_sim *sr = dem_checkpoint_read(path, 0, NULL, &err);
  REQUIRE_OK(sr == NULL, err);
  REQUIRE_OK(dem_sim_run(sim, 6, NULL, NULL, &err), err);
  REQUIRE_OK(dem_sim_run(sr, 6, NULL, NULL, &err), err);
  CHECK_MSG(dem_sim_time_s(sr) == dem_sim_time_s(sim) &&
            dem_sim_time_s(sr) == 10 * dt1 + 18 * dt2,
        "resumed clock %.17g s, uninterrupted %.17g s", dem_sim_time_s(sr),
        dem_sim_time_s(sim));
  dem_sim_destroy(sr);

  /* format 1: the clock restarts from the stored time_s at the stored step */
  double t_file = 10 * dt1 + 12 * dt2;
  REQUIRE_OK(downgrade(path, 1), err);
  sr = dem_checkpoint_read(path, 0, NULL, &err);
  REQUIRE_OK(sr == NULL, err);
  CHECK_MSG(dem_sim_step(sr) == 22 && dem_sim_time_s(sr) == t_file,
        "format 1 resumed at step %lld, %.17g s", dem_sim_step(sr),
        dem_sim_time_s(sr));
  REQUIRE_OK(dem_sim_run(sr, 6, NULL, NULL, &err), err);
  CHECK_MSG(dem_sim_time_s(sr) == t_file + 6 * dt2, "format 1 clock: %.17g s",
        dem_sim_time_s(sr));
  dem_sim_destroy(sr);

  REQUIRE_OK(dem_checkpoint_write(sim, path, NULL, &err), err);
  REQUIRE_OK(downgrade(path, 99), err);
  cr_error_clear(&err);
  sr = dem_checkpoint_read(path, 0, NULL, &err);
  CHECK_MSG(sr == NULL && strstr(err.message, "format 99") != NULL,
        "format 99: %s", sr ? "read" : err.message);
  dem_sim_destroy(sr);
  dem_sim_destroy(sim);
  unlink(path);
  return 0;
}

int main(void) {
  cr_h5_quiet();
  char dir[] = "/tmp/dem_ckpt_XXXXXX";
  if (!mkdtemp(dir)) return 1;
  int rc = one_thread_count(1, dir) | one_thread_count(2, dir) |
           check_partition_kept(dir) | check_clock(dir);
  g_walls = 1;
  rc |= one_thread_count(1, dir) | one_thread_count(2, dir);
  g_walls = 0;
  g_sparse = 1;
  rc |= one_thread_count(1, dir) | one_thread_count(2, dir);
  rmdir(dir);
  int failed = check_report("test_dem_checkpoint");
  return rc || failed ? 1 : 0;
}
