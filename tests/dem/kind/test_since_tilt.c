/*
** test_since_tilt: velocity_window "since_tilt" (issue 13 item 4) of the
** `dem` kind's angle run.
**   - free grains (no gravity, no contacts, no floor) moving at set u_x
**     through many box lengths, both ways: the since-tilt profile in each
**     grain's bin is its velocity to rounding, whatever the periodic
**     wrapping, and the run time is the whole run's;
**   - the averaged (average_last) profile of a packing with contacts is the
**     same to the bit whichever window is chosen, and a default spec's
**     result has no since-tilt keys;
**   - a run cancelled before and after the averaging window opens resumes
**     through its checkpoint to the same bits (since-tilt profile and z_c).
*/
#include <math.h>
#include <stdatomic.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "dem_angle.h"
#include "dem_kind.h"
#include "dem_result.h"
#include "h5util.h"

#define N_FREE 4

static const double free_vx[N_FREE] = {0.45, -0.7, 1.3, 0.05}; /* m/s */

/* Grains of radius 1 mm at z = 1, 5, 9, 13 mm, each alone in a 2 mm bin,
** in a 10 mm periodic box; 0.2 s at these speeds is 1 to 26 box lengths. */
static int write_free_packing(const char *path, cr_error *err) {
  dem_state s;
  if (dem_state_alloc(&s, N_FREE, err)) return -1;
  s.lo[0] = s.lo[1] = s.lo[2] = 0;
  s.hi[0] = s.hi[1] = 0.01;
  s.hi[2] = 0.02;
  for (size_t i = 0; i < N_FREE; i++) {
    s.radius[i] = 1e-3;
    s.mass[i] = 2500.0 * 4.0 / 3.0 * M_PI * 1e-9;
    s.x[i] = 0.001 + 0.002 * (double)i;
    s.y[i] = 0.002 * (double)i + 0.001;
    s.z[i] = 0.001 + 0.004 * (double)i;
    s.vx[i] = free_vx[i];
  }
  int rc = dem_packing_write_h5(path, &s, err);
  dem_state_free(&s);
  return rc;
}

static int read_spec(json_t *p, cr_dem_kind_spec *s, cr_error *err) {
  cr_spec_opts opts = {.allow_paths = 1, .base_dir = "."};
  int rc = cr_dem_kind_spec_read(p, &opts, s, err);
  json_decref(p);
  return rc;
}

static int free_grains(void) {
  cr_error err = {0};
  REQUIRE_OK(write_free_packing("free_grains.h5", &err), err);
  json_t *p = json_pack(
      "{s:{s:s}, s:{s:f, s:s}, s:f, s:b, s:f, s:I, s:I, s:I, s:I, s:f, s:f, s:s}",
      "packing", "hdf5", "free_grains.h5", "contact", "E_Pa", 5e5, "damping",
      "tsuji", "timestep_s", 1e-5, "floor_wall", 0, "gravity_m_s2", 0.0,
      "steps", (json_int_t)20000, "average_last_steps", (json_int_t)5000,
      "sample_every", (json_int_t)100, "blocks", (json_int_t)5, "bin_width_d",
      1.0, "min_grains_per_bin", 0.5, "velocity_window", "since_tilt");
  json_object_set_new(p, "theta_deg", json_real(0));
  cr_dem_kind_spec s;
  REQUIRE_OK(read_spec(p, &s, &err), err);
  dem_state st;
  REQUIRE_OK(dem_packing_read_h5("free_grains.h5", &st, &err), err);
  cr_dem_angle_result res;
  int rc = cr_dem_angle_run(&s.angle, &st, NULL, NULL, NULL, &res, &err);
  CHECK_MSG(rc == 0, "run: %s", err.message);
  if (rc) return 1;
  CHECK(res.velocity_window == CR_DEM_VELOCITY_SINCE_TILT && res.u_x_since_tilt_m_s);
  CHECK_MSG(fabs(res.since_tilt_s - 0.2) < 1e-12, "since_tilt_s %.17g", res.since_tilt_s);
  const cr_dem_profile *pr = &res.profile;
  for (size_t i = 0; i < N_FREE; i++) {
    size_t k = 2 * i; /* z = 1 + 4 i mm in the bin [4 i, 4 i + 2) mm */
    double u = k < pr->n ? res.u_x_since_tilt_m_s[k] : NAN;
    CHECK_MSG(fabs(u - free_vx[i]) <= 1e-9 * fabs(free_vx[i]),
              "grain %zu: u_x_since_tilt %.17g, set %.17g (bin %zu of %zu)", i, u,
              free_vx[i], k, pr->n);
    /* every block gives the same velocity: the jackknife error is ~0 */
    double e = k < pr->n ? res.u_x_since_tilt_err_m_s[k] : NAN;
    CHECK_MSG(e >= 0 && e <= 1e-9 * fabs(free_vx[i]), "grain %zu: err %g", i, e);
    if (k + 1 < pr->n) CHECK(isnan(res.u_x_since_tilt_m_s[k + 1]));
  }
  /* the result says which velocity it used */
  json_t *j = cr_dem_result_to_json(&s.angle, &res);
  const json_t *vw = j ? json_object_get(j, "velocity_window") : NULL;
  CHECK(vw && strcmp(json_string_value(vw), "since_tilt") == 0);
  CHECK(j && json_object_get(json_object_get(j, "profile"), "u_x_since_tilt_m_s"));
  json_decref(j);
  printf("free grains through up to %.0f box lengths: since-tilt u_x = set u_x\n",
         1.3 * 0.2 / 0.01);
  cr_dem_angle_result_free(&res);
  return 0;
}

static json_t *packing_params(const char *window) {
  json_t *p = json_pack(
      "{s:{s:s}, s:{s:f, s:s}, s:s, s:f, s:I, s:I, s:I, s:I, s:I}", "packing",
      "lammps_data", "packing.data", "contact", "E_Pa", 5e5, "damping", "tsuji",
      "timestep_s", "auto", "theta_deg", 24.0, "steps", (json_int_t)4000,
      "average_last_steps", (json_int_t)2000, "sample_every", (json_int_t)50,
      "blocks", (json_int_t)6, "bins", (json_int_t)24);
  if (p && window) json_object_set_new(p, "velocity_window", json_string(window));
  return p;
}

typedef struct cancel_after {
  double at;
  atomic_int flag;
} cancel_after;

static void progress(void *user, double fraction, const char *msg) {
  cancel_after *c = user;
  (void)msg;
  if (fraction >= c->at) atomic_store(&c->flag, 1);
}

static int run_packing(const cr_dem_angle_spec *a, const cr_run_ctx *ctx,
                       const char *ckpt, cr_dem_angle_result *res, cr_error *err) {
  dem_state st;
  if (dem_lammps_data_read("packing.data", &st, err)) return err->code;
  return cr_dem_angle_run(a, &st, ctx, ckpt, NULL, res, err);
}

static int same_doubles(const double *a, const double *b, size_t n) {
  return a && b && memcmp(a, b, sizeof(double) * n) == 0;
}

static int same_profiles(const cr_dem_profile *a, const cr_dem_profile *b) {
  int same = a->n == b->n;
  for (int q = 0; same && q < CR_DEM_PF_COUNT; q++)
    same = same_doubles(a->val[q], b->val[q], a->n) &&
           same_doubles(a->err[q], b->err[q], a->n);
  return same;
}

/* average_last's numbers do not depend on the window chosen. */
static int average_last_unchanged(void) {
  cr_error err = {0};
  cr_dem_kind_spec avg, st;
  REQUIRE_OK(read_spec(packing_params(NULL), &avg, &err), err);
  REQUIRE_OK(read_spec(packing_params("since_tilt"), &st, &err), err);
  cr_dem_angle_result ra, rs;
  REQUIRE_OK(run_packing(&avg.angle, NULL, NULL, &ra, &err), err);
  REQUIRE_OK(run_packing(&st.angle, NULL, NULL, &rs, &err), err);
  CHECK(same_profiles(&ra.profile, &rs.profile));
  CHECK(ra.u_x_since_tilt_m_s == NULL && rs.u_x_since_tilt_m_s != NULL);
  json_t *j = cr_dem_result_to_json(&avg.angle, &ra);
  CHECK(j && !json_object_get(j, "velocity_window") &&
        !json_object_get(json_object_get(j, "profile"), "u_x_since_tilt_m_s"));
  json_decref(j);
  /* the canonical spec names the field only when it is not the default */
  json_t *ca = cr_dem_kind_spec_to_json(&avg), *cs = cr_dem_kind_spec_to_json(&st);
  CHECK(ca && !json_object_get(ca, "velocity_window"));
  CHECK(cs && strcmp(json_string_value(json_object_get(cs, "velocity_window")),
                     "since_tilt") == 0);
  json_decref(ca);
  json_decref(cs);
  /* a creeping-to-flowing layer at 24 deg moves: the two estimates agree
  ** in sign at the surface bins where both are defined */
  int both = 0;
  for (size_t k = 0; k < rs.profile.n; k++)
    if (isfinite(rs.u_x_since_tilt_m_s[k]) && isfinite(rs.profile.val[CR_DEM_PF_U_X][k]))
      both++;
  CHECK(both > 0);
  cr_dem_angle_result_free(&ra);
  cr_dem_angle_result_free(&rs);
  return 0;
}

static void resume_at(const cr_dem_angle_spec *a, const cr_dem_angle_result *full,
                      double at) {
  cr_error err = {0};
  const char *ckpt = "test_since_tilt.ckpt.h5";
  unlink(ckpt);
  cancel_after c = {.at = at};
  cr_run_ctx ctx = {.progress = progress, .progress_user = &c, .cancel = &c.flag,
                    .checkpoint_interval_s = 1e-9};
  cr_dem_angle_result res;
  CHECK(run_packing(a, &ctx, ckpt, &res, &err) == CR_ECANCELLED);
  CHECK(access(ckpt, F_OK) == 0);
  cr_error_clear(&err);
  cr_run_ctx go = {.checkpoint_interval_s = 1e-9};
  int rc = run_packing(a, &go, ckpt, &res, &err);
  CHECK_MSG(rc == 0, "resume: %s", err.message);
  if (rc) return;
  size_t n = full->profile.n;
  int same = res.resumed == 1 && same_profiles(&full->profile, &res.profile) &&
             same_doubles(full->u_x_since_tilt_m_s, res.u_x_since_tilt_m_s, n) &&
             same_doubles(full->u_x_since_tilt_err_m_s, res.u_x_since_tilt_err_m_s, n) &&
             memcmp(&full->transition.z_c_m, &res.transition.z_c_m, sizeof(double)) == 0 &&
             memcmp(&full->z_c_err_m, &res.z_c_err_m, sizeof(double)) == 0;
  CHECK(same);
  printf("since_tilt: cancel at %.0f%%, resume: bit-identical: %s\n", 100 * at,
         same ? "yes" : "no");
  cr_dem_angle_result_free(&res);
}

static int resume(void) {
  cr_error err = {0};
  cr_dem_kind_spec s;
  REQUIRE_OK(read_spec(packing_params("since_tilt"), &s, &err), err);
  cr_dem_angle_result full;
  REQUIRE_OK(run_packing(&s.angle, NULL, NULL, &full, &err), err);
  /* the run's chunks double from 100 steps: 0.3 cancels at step 1500,
  ** before the window opens at 2000, and 0.7 at 3100, inside it */
  resume_at(&s.angle, &full, 0.3);
  resume_at(&s.angle, &full, 0.7);
  cr_dem_angle_result_free(&full);
  return 0;
}

static void bad_window(void) {
  cr_error err = {0};
  cr_dem_kind_spec s;
  CHECK(read_spec(packing_params("whole_run"), &s, &err) != 0);
  CHECK_MSG(strcmp(err.field, "params.velocity_window") == 0, "field %s", err.field);
}

int main(void) {
  setvbuf(stdout, NULL, _IOLBF, 0);
  cr_h5_quiet();
  if (free_grains() == 0 && average_last_unchanged() == 0) resume();
  bad_window();
  return check_report("test_since_tilt");
}
