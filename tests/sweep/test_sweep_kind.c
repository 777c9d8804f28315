/*
** test_sweep_kind: a small dem_sweep end to end through the cr_kind table on
** the native engine.
**
** Checks: the result JSON has the shape; the HDF5 file has a group
** per angle and amplitude with units; grain volume is conserved by the
** packing-fraction profile (the integral of phi over the bins times the
** cross-section equals the packing's grain volume); the steep angle flows
** faster than the gentle one; the packing is kept next to the result and
** the work directory is cleared; a rerun from the kept packing by id on two
** workers gives, angle for angle, the same bits as the first; progress reports reach 1 with a per-angle message; bad inputs are
** refused by validate with their field; a sweep whose only angle does not
** flow says why each missing value is missing (every null has its reason,
** in the JSON and beside the NaNs of the HDF5 file).
*/
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>

#include "check.h"
#include "null_reasons.h"
#include "sweep_fixture.h"
#include "sweep_limits.h"
#include "sweep_progress.h"

static char *tmp;
static char progress_last[2048];
static double progress_max;
static int hook_calls;
static pthread_mutex_t progress_mu = PTHREAD_MUTEX_INITIALIZER;

static void on_progress(void *user, double fraction, const char *message) {
  (void)user;
  pthread_mutex_lock(&progress_mu);
  if (fraction > progress_max) progress_max = fraction;
  snprintf(progress_last, sizeof progress_last, "%s", message);
  pthread_mutex_unlock(&progress_mu);
}

/* The detailed progress the daemon stores: two angles, each with its state. */
static void on_detail(void *user, double fraction, const char *message, double eta_s,
                      const json_t *detail) {
  (void)user;
  (void)eta_s;
  const json_t *angles = json_object_get(detail, "angles");
  CHECK(fraction >= 0 && fraction <= 1 && message != NULL);
  CHECK(json_array_size(angles) == 2);
  CHECK(json_is_string(json_object_get(json_array_get(angles, 0), "state")));
  CHECK(json_is_string(json_object_get(detail, "phase")));
  hook_calls++;
}

static char resolved[512];
static int resolver(void *user, const char *id, char *path, size_t n, cr_error *err) {
  (void)user;
  if (strcmp(id, "kept-1") != 0)
    return cr_error_set(err, CR_EINVAL, "params.packing.id", "no packing \"%s\"", id), -1;
  snprintf(path, n, "%s", resolved);
  return 0;
}

static void check_shape(const json_t *res) {
  CHECK_STR(json_string_value(json_object_get(res, "kind")), "dem_sweep");
  json_t *angles = json_object_get(res, "angles");
  CHECK_INT(json_array_size(angles), 2);
  size_t i;
  json_t *a;
  json_array_foreach(angles, i, a) {
    CHECK_STR(json_string_value(json_object_get(a, "state")), "done");
    CHECK(json_is_number(json_object_get(a, "theta_deg")));
    CHECK(json_object_get(a, "z_c_m") && json_object_get(a, "u_x_c_m_s") &&
          json_object_get(a, "mu_c") && json_object_get(a, "surface_u_x_m_s"));
    json_t *p = json_object_get(a, "profile");
    const char *keys[] = {"z_m", "u_x_m_s", "mu", "packing_fraction", "inertial_number"};
    for (int k = 0; k < 5; k++)
      CHECK_MSG(json_array_size(json_object_get(p, keys[k])) == 10, "profile.%s", keys[k]);
  }
  json_t *c = json_object_get(res, "collapse");
  CHECK(json_is_object(c) && json_object_get(c, "beta") && json_object_get(c, "beta_err") &&
        json_object_get(c, "mu_c") && json_is_array(json_object_get(c, "points")));
  CHECK(json_object_get(res, "repose_angle_deg") != NULL);
  CHECK_INT(json_integer_value(json_object_get(res, "failed_angles")), 0);
  CHECK(json_is_false(json_object_get(res, "partial")));
}

/* Sum of phi dz L_x L_y = grain volume: the bins cover the whole layer.
** What escapes them is the caps of base grains pressed below the floor
** plane (~pi delta^2 r each, delta ~ 1e-5 m at E = 5 MPa) and grains rising
** above the window-start top: a few 1e-6 of the volume here. */
static void check_volume(const char *h5, const json_t *res) {
  json_t *pk = json_object_get(res, "packing");
  double Lx = json_number_value(json_object_get(pk, "L_x_m"));
  double Ly = json_number_value(json_object_get(pk, "L_y_m"));
  size_t n_r, n_m;
  double *r = fixture_read(h5, "packing/radius", &n_r);
  CHECK(r && n_r == (size_t)json_integer_value(json_object_get(pk, "grains")));
  /* mobile = all but the frozen base, as each angle's run counts them */
  json_t *run = json_object_get(json_array_get(json_object_get(res, "angles"), 0), "run");
  CHECK_INT(json_integer_value(json_object_get(pk, "mobile_grains")),
            json_integer_value(json_object_get(run, "mobile_grains")));
  CHECK_INT(json_integer_value(json_object_get(pk, "mobile_grains")),
            json_integer_value(json_object_get(pk, "grains")) -
                json_integer_value(json_object_get(pk, "frozen_grains")));
  /* one vocabulary (docs/grains.md): a prepared packing inserts what was
  ** requested, freezes its base out of it; d_mean_m is the mobile grains' */
  CHECK_INT(json_integer_value(json_object_get(pk, "requested_grains")),
            json_integer_value(json_object_get(pk, "grains")));
  CHECK(json_object_get(json_object_get(pk, "prepare"), "frozen") == NULL);
  CHECK_NEAR(json_number_value(json_object_get(pk, "d_mean_m")),
             json_number_value(json_object_get(run, "d_mean_m")), 0, 1e-12);
  double V = 0;
  for (size_t i = 0; r && i < n_r; i++) V += 4.0 / 3.0 * M_PI * r[i] * r[i] * r[i];
  free(r);
  const char *groups[] = {"theta_deg=10/perturbation_m=0/profile",
                          "theta_deg=35/perturbation_m=0/profile"};
  for (int g = 0; g < 2; g++) {
    char name[256];
    snprintf(name, sizeof name, "%s/packing_fraction", groups[g]);
    double *phi = fixture_read(h5, name, &n_m);
    snprintf(name, sizeof name, "%s/z_m", groups[g]);
    size_t nz;
    double *z = fixture_read(h5, name, &nz);
    CHECK_MSG(phi && z && n_m == 10 && nz == 10, "%s", groups[g]);
    if (phi && z && nz > 1) {
      double dz = z[1] - z[0], sum = 0;
      for (size_t k = 0; k < n_m; k++) sum += phi[k] * dz * Lx * Ly;
      CHECK_MSG(fabs(sum - V) <= 1e-4 * V, "%s: sum phi dz A = %.12g, grain volume %.12g",
                groups[g], sum, V);
    }
    free(phi);
    free(z);
  }
}

static double surface_u(const json_t *res, int i) {
  return json_number_value(json_object_get(json_array_get(json_object_get(res, "angles"), i),
                                           "surface_u_x_m_s"));
}

/* String attribute NAME of group GROUP of the result file, "" when absent. */
static void h5_attr(const char *h5, const char *group, const char *name, char *out, size_t n) {
  out[0] = '\0';
  cr_h5_lock();
  hid_t f = cr_h5_open_read(h5);
  hid_t g = f >= 0 ? H5Gopen2(f, group, H5P_DEFAULT) : -1;
  if (g >= 0) {
    if (cr_h5_read_attr_string(g, name, out, n) != 0) out[0] = '\0';
    H5Gclose(g);
  }
  if (f >= 0) H5Fclose(f);
  cr_h5_unlock();
}

/* Each null measured value of the angle has, in its HDF5 transition group,
** the NaN's NAME_reason in the JSON's words. */
static void check_angle_h5_reasons(const char *h5, const json_t *a) {
  static const char *const keys[] = {"z_c_m", "z_c_err_m", "u_x_c_m_s", "u_x_c_err_m_s",
                                     "mu_c", "mu_c_err", "surface_u_x_m_s"};
  char group[128], name[64], why[512];
  snprintf(group, sizeof group, "theta_deg=%.10g/perturbation_m=0/transition",
           json_number_value(json_object_get(a, "theta_deg")));
  for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
    if (!json_is_null(json_object_get(a, keys[i]))) continue;
    snprintf(name, sizeof name, "%s_reason", keys[i]);
    h5_attr(h5, group, name, why, sizeof why);
    CHECK_STR(why, json_string_value(json_object_get(a, name)));
  }
}

/* 3. A gentle angle (1 deg) alone, from the kept packing: it does not flow, so
** the sweep has no repose angle, and every null of its result says why. */
static void check_gentle_only(const json_t *byid, const char *out1) {
  json_t *p = json_deep_copy(byid);
  json_object_set_new(p, "theta_deg", json_pack("[f]", 1.0));
  char out[600], h5[700], why[512], missing[2048] = "";
  snprintf(out, sizeof out, "%s/gentle", out1);
  json_t *r;
  cr_error err;
  cr_progress_detail_fn detail = fixture_detail;
  fixture_detail = NULL; /* on_detail expects the two angles */
  int rc = fixture_run(p, out, 1, NULL, NULL, NULL, &r, &err);
  fixture_detail = detail;
  CHECK_MSG(rc == 0, "gentle run: %s", err.message);
  json_decref(p);
  if (rc) return;
  const json_t *a = json_array_get(json_object_get(r, "angles"), 0);
  CHECK_MSG(json_is_false(json_object_get(a, "flowing")), "theta 1 flows: the premise fails");
  CHECK(json_is_null(json_object_get(r, "repose_angle_deg")));
  const char *repose = json_string_value(json_object_get(r, "repose_angle_deg_reason"));
  CHECK_HAS(repose, "none of the 1 finished angle has a surface flow layer");
  const json_t *c = json_object_get(r, "collapse");
  CHECK_STR(json_string_value(json_object_get(json_object_get(c, "repose"), "below_deg_reason")),
            repose);
  CHECK(json_is_null(json_object_get(c, "mu_c_err")));
  CHECK_HAS(json_string_value(json_object_get(c, "mu_c_err_reason")), "angle");
  int n = null_reasons_missing(r, "", NULL, missing, sizeof missing);
  CHECK_MSG(n == 0, "nulls without a reason: %s", missing);
  snprintf(h5, sizeof h5, "%s/result.h5", out);
  h5_attr(h5, "/", "repose_angle_deg_reason", why, sizeof why);
  CHECK_STR(why, repose);
  check_angle_h5_reasons(h5, a);
  fprintf(stderr, "gentle only: repose: %s\n", repose);
  json_decref(r);
}

int main(void) {
  cr_h5_quiet();
  tmp = fixture_tmpdir("test_sweep_kind");
  CHECK(tmp != NULL);
  fixture_detail = on_detail;
  json_t *params = fixture_params(NULL);
  cr_error err;
  char out1[512], out2[512], path[700];
  snprintf(out1, sizeof out1, "%s/one", tmp);
  snprintf(out2, sizeof out2, "%s/byid", tmp);

  /* 1. One worker, end to end. */
  json_t *r1;
  int rc = fixture_run(params, out1, 1, NULL, on_progress, NULL, &r1, &err);
  CHECK_MSG(rc == 0, "run: %s", err.message);
  if (rc == 0) {
    check_shape(r1);
    snprintf(path, sizeof path, "%s/result.h5", out1);
    check_volume(path, r1);
    double u_low = surface_u(r1, 0), u_high = surface_u(r1, 1);
    fprintf(stderr, "surface u_x: theta 10: %.3g m/s, theta 35: %.3g m/s\n", u_low, u_high);
    CHECK(u_high > 10 * fabs(u_low));
    snprintf(path, sizeof path, "%s/packing.h5", out1);
    CHECK(access(path, R_OK) == 0);
    snprintf(path, sizeof path, "%s/checkpoint/packing.h5", out1);
    CHECK(access(path, F_OK) != 0);
    snprintf(path, sizeof path, "%s/checkpoint/angle-000", out1);
    CHECK(access(path, F_OK) != 0);
    CHECK_NEAR(progress_max, 1.0, 1e-12, 0);
    CHECK(strstr(progress_last, "theta=10: 1.00, theta=35: 1.00") != NULL);
    CHECK(hook_calls > 0);
    fprintf(stderr, "last progress: %s\n", progress_last);
  }

  /* 2. The kept packing by id, on two workers: the same packing and seeds,
  ** and each angle independent of the scheduling, so the same bits. */
  snprintf(resolved, sizeof resolved, "%s/packing.h5", out1);
  cr_kind_host host = {resolver, NULL};
  fixture_host = &host;
  json_t *byid = fixture_params("\"packing\": {\"id\": \"kept-1\"}");
  json_object_del(byid, "grains");
  json_object_del(byid, "box");
  json_object_del(byid, "prepare");
  json_t *r2;
  rc = fixture_run(byid, out2, 2, NULL, NULL, NULL, &r2, &err);
  CHECK_MSG(rc == 0, "run by id: %s", err.message);
  if (rc == 0 && r1) {
    CHECK_STR(json_string_value(json_object_get(json_object_get(r2, "packing"), "source")), "id");
    json_t *a = fixture_science(r1), *b = fixture_science(r2);
    CHECK_MSG(json_equal(a, b), "the same packing by id on two workers gave other results");
    json_decref(a);
    json_decref(b);
  }
  check_gentle_only(byid, out1);

  /* An unknown id is a validation error naming the field. */
  json_object_set_new(json_object_get(byid, "packing"), "id", json_string("nope"));
  cr_spec_opts opts = {.allow_paths = 0, .host = &host};
  cr_error_clear(&err);
  CHECK(cr_kind_dem_sweep.validate(byid, NULL, &opts, &err) == NULL);
  CHECK_STR(err.field, "params.packing.id");
  opts.host = NULL;
  fixture_host = NULL;
  cr_error_clear(&err);
  json_object_set_new(json_object_get(byid, "packing"), "id", json_string("kept-1"));
  CHECK(cr_kind_dem_sweep.validate(byid, NULL, &opts, &err) == NULL);
  CHECK(strstr(err.message, "daemon") != NULL);
  json_decref(byid);

  /* 4. An unknown preset (test_sweep_presets has the known ones). */
  cr_error_clear(&err);
  CHECK(cr_kind_dem_sweep.validate(params, "paper", &opts, &err) == NULL);
  CHECK_STR(err.field, "preset");
  CHECK_HAS(err.message, "paper-fig2-small");

  json_decref(r1);
  json_decref(r2);
  json_decref(params);
  fixture_detail = NULL;
  if (!check_failures) fixture_rmdir(tmp);
  free(tmp);
  return check_report("test_sweep_kind");
}
