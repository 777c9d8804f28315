/*
** test_lammps_backend: one angle run by LAMMPS through the backend, on a
** packing LAMMPS itself settled (lammps_fixture.h).
**
** Physics checks on a layer at rest below its angle of repose (theta = 12):
** static equilibrium of an infinite layer gives, exactly, sigma_xz/sigma_zz
** = -tan(theta) and sigma_zz(z) = g cos(theta) (mass above z) / area, so the
** profiles read back from LAMMPS's per-atom virial must show mu_xz/zz = tan
** 12 deg and the overburden; and u_x must be tiny.  Machinery checks: the
** run goes through several segments (checkpoints), progress reaches the
** last step, a cancelled angle resumes from its checkpoint to the same
** profiles, every finished angle keeps its final state (end_state.h5), 2 MPI ranks give the same statics, and failures (no binary, a
** bad packing file) come back with LAMMPS's own words.
*/
#include <jansson.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "dem.h"
#include "lammps_backend.h"
#include "lammps_fixture.h"

static char tmpdir[256];
static char data_path[512];
static cr_sweep_geometry geo;

static int make_spec(cr_sweep_spec *s, const char *extra) {
  char text[2048];
  snprintf(text, sizeof text,
           "{\"grains\": {\"count\": 300, \"diameter_m\": [0.0026, 0.0042]},"
           " \"box\": {\"L_x_d\": 10, \"L_y_d\": 4},"
           " \"contact\": {\"E_Pa\": 5e6, \"damping\": \"tsuji\"},"
           " \"theta_deg\": [12], \"run_steps\": 6000, \"average_last_steps\": 3000,"
           " \"samples\": 30, \"bins\": 12, \"engine\": \"lammps\","
           " \"prepare\": {\"settle_steps\": 1}%s}", extra ? extra : "");
  json_t *params = json_loads(text, 0, NULL);
  cr_sweep_limits lim;
  cr_sweep_limits_default(&lim);
  lim.max_mpi_ranks = 2;
  cr_error err;
  cr_error_clear(&err);
  int rc = cr_sweep_spec_read(params, NULL, &lim, s, &err);
  if (rc == 0) rc = cr_sweep_spec_derive(s, &geo, &lim, &err);
  if (rc < 0) fprintf(stderr, "spec: %s\n", err.message);
  json_decref(params);
  return rc;
}

typedef struct watcher {
  cr_sweep_angle_status *status;
  atomic_int *cancel;
  long long at_step;
  const char *checkpoint;
} watcher;

/* Cancels once the angle is past at_step and has a checkpoint. */
static void *watch(void *arg) {
  watcher *w = arg;
  for (int i = 0; i < 6000; i++) {
    if (atomic_load(&w->status->step) >= w->at_step && access(w->checkpoint, F_OK) == 0) {
      atomic_store(w->cancel, 1);
      return NULL;
    }
    usleep(5000);
  }
  return NULL;
}

/* A finished angle's final state: the last segment's write_data read back
** into DIR/end_state.h5 (every grain, the packing's types, inside the box
** in x and y), the LAMMPS file itself removed. */
static void check_end_state(const char *dir) {
  char path[700];
  snprintf(path, sizeof path, "%s/" CR_SWEEP_END_STATE, dir);
  dem_state fin;
  cr_error err;
  cr_error_clear(&err);
  CHECK_MSG(dem_packing_read_h5(path, &fin, &err) == 0, "%s: %s", path, err.message);
  if (err.code) return;
  CHECK_INT((long long)fin.n, geo.n_grains);
  long long mobile = 0, outside = 0;
  for (size_t i = 0; i < fin.n; i++) {
    mobile += fin.type[i] != DEM_TYPE_FROZEN;
    outside += !(fin.x[i] >= fin.lo[0] && fin.x[i] <= fin.hi[0] && fin.y[i] >= fin.lo[1] &&
                 fin.y[i] <= fin.hi[1] && isfinite(fin.z[i]));
  }
  CHECK_INT(mobile, geo.n_mobile);
  CHECK_INT(outside, 0);
  dem_state_free(&fin);
  snprintf(path, sizeof path, "%s/lammps/final.data", dir);
  CHECK_MSG(access(path, F_OK) != 0, "%s left behind", path);
}

/* Runs run 0 of s; on success *res holds its analysis (free it) and the
** window went through save + load on the way (the finished-angle path). */
static int run_angle(const cr_sweep_spec *s, const cr_sweep_limits *lim,
                     const char *name, atomic_int *cancel, watcher *w,
                     cr_sweep_angle_status *st, cr_dem_angle_result *res,
                     cr_error *err) {
  cr_sweep_angle_job job;
  memset(&job, 0, sizeof job);
  job.spec = s;
  job.limits = lim;
  cr_sweep_angle_spec_of(s, 0, &job.angle);
  snprintf(job.dir, sizeof job.dir, "%s/%s", tmpdir, name);
  mkdir(job.dir, 0750);
  job.packing_data = data_path;
  job.checkpoint_interval_s = 1.0;
  job.cancel = cancel;
  job.status = st;
  pthread_t th;
  char ck[700];
  snprintf(ck, sizeof ck, "%s/checkpoint.h5", job.dir);
  if (w) {
    w->status = st;
    w->cancel = cancel;
    w->checkpoint = ck;
    pthread_create(&th, NULL, watch, w);
  }
  cr_error_clear(err);
  memset(res, 0, sizeof *res);
  cr_sweep_angle_record rec;
  cr_dem_window *win = NULL;
  int rc = cr_lammps_angle_run(&job, &rec, &win, err);
  if (w) pthread_join(th, NULL);
  if (rc) return rc;
  CHECK_STR(rec.engine, "lammps");
  CHECK_INT(rec.steps, s->d.run_steps);
  CHECK_INT(rec.n_grains, geo.n_grains);
  CHECK_INT(rec.n_mobile, geo.n_mobile);
  check_end_state(job.dir);
  /* The finished-angle record: saved, loaded, analysed again: bit for bit. */
  cr_dem_angle_result direct;
  rc = cr_sweep_angle_result(&job.angle, &rec, win, &direct, err);
  CHECK_MSG(rc == 0, "%s", err->message);
  CHECK(cr_sweep_angle_save(job.dir, &rec, win, err) == 0);
  cr_dem_window_destroy(win);
  cr_sweep_angle_record rec2;
  CHECK(cr_sweep_angle_load(job.dir, &rec2, &win, err) == 0);
  CHECK(memcmp(&rec, &rec2, sizeof rec) == 0);
  rc = cr_sweep_angle_result(&job.angle, &rec2, win, res, err);
  cr_dem_window_destroy(win);
  if (rc == 0 && direct.profile.n == res->profile.n) {
    for (int q = 0; q < CR_DEM_PF_COUNT; q++)
      CHECK(memcmp(direct.profile.val[q], res->profile.val[q],
                   res->profile.n * sizeof(double)) == 0);
    CHECK(memcmp(&direct.transition, &res->transition, sizeof direct.transition) == 0);
  }
  cr_dem_angle_result_free(&direct);
  return rc;
}

/* Mass above the centre of bin k per unit area, from the packing fraction
** profile: rho sum_{j > k} phi_j dz + half of bin k. */
static double overburden(const cr_dem_profile *p, size_t k, double rho) {
  double m = 0.5 * p->val[CR_DEM_PF_PHI][k];
  for (size_t j = k + 1; j < p->n; j++) m += p->val[CR_DEM_PF_PHI][j];
  return rho * m * p->dz_m;
}

static void check_statics(const cr_dem_angle_result *r, double theta_deg,
                          const char *what) {
  const cr_dem_profile *p = &r->profile;
  double th = theta_deg * M_PI / 180;
  int checked = 0;
  if (getenv("SWEEP_TEST_VERBOSE"))
    for (size_t k = 0; k < p->n; k++)
      fprintf(stderr, "%s k=%zu z=%.4f phi=%.3f n=%.1f sxx=%.4g szz=%.4g sxz=%.4g (%.2g) ratio=%.4f ux=%.3g\n",
              what, k, p->z_m[k], p->val[CR_DEM_PF_PHI][k], p->val[CR_DEM_PF_N_GRAINS][k],
              p->val[CR_DEM_PF_SIGMA_XX][k], p->val[CR_DEM_PF_SIGMA_ZZ][k],
              p->val[CR_DEM_PF_SIGMA_XZ][k], p->err[CR_DEM_PF_SIGMA_XZ][k],
              -p->val[CR_DEM_PF_SIGMA_XZ][k] / p->val[CR_DEM_PF_SIGMA_ZZ][k],
              p->val[CR_DEM_PF_U_X][k]);
  for (size_t k = 0; k < p->n; k++) {
    double z = p->z_m[k];
    /* Bulk bins: 2 d_mean above the base, 2 below the top. */
    if (z < 1.2 * geo.d_mean_m + 2 * geo.d_mean_m || z > p->top_m - 2 * geo.d_mean_m)
      continue;
    double sxz = p->val[CR_DEM_PF_SIGMA_XZ][k], szz = p->val[CR_DEM_PF_SIGMA_ZZ][k];
    CHECK_MSG(fabs(-sxz / szz - tan(th)) < 0.04, "%s: bin %zu: -sxz/szz = %.4f, "
              "tan(theta) = %.4f", what, k, -sxz / szz, tan(th));
    double want = 9.81 * cos(th) * overburden(p, k, 2500);
    CHECK_MSG(fabs(szz - want) < 0.15 * want, "%s: bin %zu: sigma_zz %.4g Pa, "
              "overburden %.4g Pa", what, k, szz, want);
    CHECK_MSG(fabs(p->val[CR_DEM_PF_U_X][k]) < 2e-3, "%s: bin %zu: u_x %.3g m/s",
              what, k, p->val[CR_DEM_PF_U_X][k]);
    checked++;
  }
  CHECK_MSG(checked >= 3, "%s: only %d bulk bins", what, checked);
}

int main(void) {
  snprintf(tmpdir, sizeof tmpdir, "/tmp/test_lammps_backend.XXXXXX");
  if (!mkdtemp(tmpdir)) return 1;
  fixture_packing fp = {8, 3, 20, 0.0026, 0.0042, 5e6, 30000, 6e-6, 12, 10000};
  snprintf(data_path, sizeof data_path, "%s/packing.data", tmpdir);
  CHECK(fixture_make_packing(tmpdir, &fp, "packing.data") == 0);
  CHECK(fixture_geometry(data_path, &geo) == 0);
  fprintf(stderr, "packing: %lld grains (%lld mobile), %.4g x %.4g m\n",
          geo.n_grains, geo.n_mobile, geo.L_x_m, geo.L_y_m);
  cr_sweep_spec s;
  CHECK(make_spec(&s, NULL) == 0);
  cr_sweep_limits lim;
  cr_sweep_limits_default(&lim);
  atomic_int cancel = 0;
  cr_error err;

  /* 1. An uninterrupted angle. */
  cr_sweep_angle_status st = {0};
  cr_dem_angle_result full;
  int rc = run_angle(&s, &lim, "full", &cancel, NULL, &st, &full, &err);
  CHECK_MSG(rc == 0, "%s", err.message);
  CHECK_INT(atomic_load(&st.step), 6000);
  CHECK(atomic_load(&st.steps_per_s) > 0);
  if (rc == 0) {
    CHECK_INT(full.profile.n_samples, 30);
    CHECK_INT(full.profile.n_blocks, 10);
    CHECK(full.profile.n_stress_samples == 30);
    check_statics(&full, 12, "full");
  }
  /* It ran as several segments, each leaving a checkpoint. */
  char ck[700];
  snprintf(ck, sizeof ck, "%s/full/checkpoint.h5", tmpdir);
  CHECK(access(ck, F_OK) == 0);

  /* 2. Cancelled in the window, then resumed from its checkpoint. */
  cr_sweep_angle_status st2 = {0};
  cr_dem_angle_result part, resumed;
  watcher w = {0};
  w.at_step = 4000;
  rc = run_angle(&s, &lim, "resume", &cancel, &w, &st2, &part, &err);
  CHECK_MSG(rc == CR_ECANCELLED, "rc %d: %s", rc, err.message);
  atomic_store(&cancel, 0);
  long long at_cancel = atomic_load(&st2.step);
  CHECK(at_cancel >= 4000 && at_cancel < 6000);
  cr_sweep_angle_status st3 = {0};
  rc = run_angle(&s, &lim, "resume", &cancel, NULL, &st3, &resumed, &err);
  CHECK_MSG(rc == 0, "%s", err.message);
  if (rc == 0) {
    CHECK_INT(resumed.profile.n_samples, 30);
    CHECK(resumed.resumed == 1);
    check_statics(&resumed, 12, "resumed");
    /* LAMMPS restarts are not bit-identical, but the statics are the same. */
    for (size_t k = 0; k < resumed.profile.n && rc == 0; k++) {
      double a = full.profile.val[CR_DEM_PF_SIGMA_ZZ][k];
      double b = resumed.profile.val[CR_DEM_PF_SIGMA_ZZ][k];
      if (isfinite(a)) CHECK_MSG(fabs(a - b) <= 0.02 * fabs(a) + 1e-9, "bin %zu: %g vs %g", k, a, b);
    }
    cr_dem_angle_result_free(&resumed);
  }

  /* 3. Two MPI ranks. */
  cr_sweep_spec s2;
  CHECK(make_spec(&s2, ", \"mpi_ranks\": 2") == 0);
  cr_sweep_angle_status st4 = {0};
  cr_dem_angle_result mpi;
  rc = run_angle(&s2, &lim, "mpi", &cancel, NULL, &st4, &mpi, &err);
  CHECK_MSG(rc == 0, "%s", err.message);
  if (rc == 0) {
    check_statics(&mpi, 12, "mpi");
    cr_dem_angle_result_free(&mpi);
  }
  cr_sweep_spec_free(&s2);

  /* 4. Failures carry LAMMPS's words. */
  cr_sweep_limits bad = lim;
  snprintf(bad.lammps_command, sizeof bad.lammps_command, "no-such-lmp-binary");
  cr_sweep_angle_status st5 = {0};
  cr_dem_angle_result dummy;
  rc = run_angle(&s, &bad, "nobinary", &cancel, NULL, &st5, &dummy, &err);
  CHECK(rc == CR_EIO && strstr(err.message, "no-such-lmp-binary"));
  fprintf(stderr, "missing binary: %s\n", err.message);
  snprintf(data_path, sizeof data_path, "%s/no-such.data", tmpdir);
  cr_sweep_angle_status st6 = {0};
  rc = run_angle(&s, &lim, "nodata", &cancel, NULL, &st6, &dummy, &err);
  CHECK(rc == CR_EIO && strstr(err.message, "ERROR") && strstr(err.message, "no-such.data"));
  fprintf(stderr, "bad data file: %s\n", err.message);

  if (full.profile.n) cr_dem_angle_result_free(&full);
  cr_sweep_spec_free(&s);
  char cmd[512];
  snprintf(cmd, sizeof cmd, "rm -rf %s", tmpdir);
  if (!check_failures && system(cmd) != 0) fprintf(stderr, "could not remove %s\n", tmpdir);
  return check_report("test_lammps_backend");
}
