/*
** test_dem_kind: the `dem` kind end to end on the prepared 300-grain packing
** (fixture dem_packing: packing.data and packing.h5 in the working dir).
**   - outputs: result.h5 (profiles with units), final.data (same grains,
**     frozen base untouched), JSON summary with the keys;
**   - physics of the measurement: a layer at theta = 10 deg is static, so in
**     its interior sigma_zz(z) equals the weight above, rho g cos(theta)
**     int_z^top phi dz', and -sigma_xz / sigma_zz equals tan(theta);
**   - the same packing as LAMMPS data and as HDF5 gives identical results;
**   - cancel mid-window, resume from the checkpoint: bit-identical profiles.
** Bad specs, the daemon's path rule, the canonical side_walls and the
** canonical sparse-perturbation fields are tested too.
*/
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "dem_angle.h"
#include "dem_kind.h"
#include "h5util.h"

static json_t *params_for(const char *packing_key, const char *file,
                          double theta, long long steps) {
  return json_pack("{s:{s:s}, s:{s:f, s:s}, s:s, s:f, s:I, s:I, s:I, s:I, s:I}",
                   "packing", packing_key, file, "contact", "E_Pa", 5e5,
                   "damping", "tsuji", "timestep_s", "auto", "theta_deg", theta,
                   "steps", (json_int_t)steps, "average_last_steps",
                   (json_int_t)(steps / 2), "sample_every", (json_int_t)50,
                   "blocks", (json_int_t)6, "bins", (json_int_t)24);
}

static json_t *run_kind(json_t *params, const char *dir, cr_error *err) {
  cr_spec_opts opts = {.allow_paths = 1, .base_dir = "."};
  json_t *canon = cr_kind_dem.validate(params, NULL, &opts, err), *res = NULL;
  json_decref(params);
  if (!canon) return NULL;
  mkdir(dir, 0755);
  char h5[512];
  snprintf(h5, sizeof h5, "%s/result.h5", dir);
  if (cr_kind_dem.run(canon, NULL, h5, &res, err) != 0) res = NULL;
  json_decref(canon);
  return res;
}

static double num(const json_t *o, const char *key) {
  const json_t *v = json_object_get(o, key);
  return json_is_number(v) ? json_number_value(v) : NAN;
}

static double at(const json_t *prof, const char *key, size_t k) {
  const json_t *v = json_array_get(json_object_get(prof, key), k);
  return json_is_number(v) ? json_number_value(v) : NAN;
}

static void check_outputs(const json_t *r, const char *dir) {
  CHECK(strcmp(json_string_value(json_object_get(r, "kind")), "dem") == 0);
  CHECK(num(r, "theta_deg") == 10.0);
  const json_t *prof = json_object_get(r, "profile");
  const char *keys[] = {"z_m", "u_x_m_s", "u_x_inst_m_s", "mu", "packing_fraction",
                        "inertial_number", "shear_rate_1_s", "sigma_xz_Pa", "mu_err"};
  for (size_t i = 0; i < sizeof keys / sizeof *keys; i++)
    CHECK(json_array_size(json_object_get(prof, keys[i])) == 24);
  CHECK(json_object_get(r, "z_c_m") && json_object_get(r, "mu_c") &&
        json_object_get(r, "u_x_c_m_s") && json_object_get(r, "surface_u_x_m_s"));
  /* result.h5: a profile dataset with its units */
  char path[512];
  snprintf(path, sizeof path, "%s/result.h5", dir);
  cr_h5_lock();
  hid_t f = cr_h5_open_read(path);
  CHECK(f >= 0);
  double *u = NULL;
  size_t n = 0;
  if (f >= 0) {
    CHECK(cr_h5_read_doubles(f, "profile/u_x_m_s", &u, &n) == 0 && n == 24);
    hid_t ds = H5Dopen2(f, "profile/u_x_m_s", H5P_DEFAULT);
    CHECK(ds >= 0 && H5Aexists(ds, "units") > 0);
    if (ds >= 0) H5Dclose(ds);
    double zc;
    CHECK(H5Aexists_by_name(f, "transition", "z_c_m", H5P_DEFAULT) > 0);
    hid_t g = H5Gopen2(f, "transition", H5P_DEFAULT);
    CHECK(g >= 0 && cr_h5_read_attr_double(g, "z_c_m", &zc) == 0);
    if (g >= 0) H5Gclose(g);
    H5Fclose(f);
  }
  cr_h5_unlock();
  free(u);
  /* final.data: the same grains; the frozen base has not moved */
  dem_state a, b;
  cr_error err = {0};
  snprintf(path, sizeof path, "%s/final.data", dir);
  CHECK(dem_lammps_data_read("packing.data", &a, &err) == 0);
  CHECK(dem_lammps_data_read(path, &b, &err) == 0);
  CHECK(a.n == 300 && b.n == 300);
  int moved = 0, found = 0;
  for (size_t i = 0; i < a.n && b.n == a.n; i++)
    for (size_t j = 0; j < b.n; j++)
      if (b.id[j] == a.id[i]) {
        found++;
        if (a.type[i] == DEM_TYPE_FROZEN)
          moved += a.x[i] != b.x[j] || a.z[i] != b.z[j] || b.type[j] != DEM_TYPE_FROZEN;
      }
  CHECK(found == 300 && moved == 0);
  dem_state_free(&a);
  dem_state_free(&b);
}

/* Static layer: sigma_zz = weight above, -sigma_xz/sigma_zz = tan(theta). */
static void stress_balance(const json_t *r) {
  const json_t *prof = json_object_get(r, "profile"), *run = json_object_get(r, "run");
  double rho = num(run, "rho_kg_m3"), d = num(run, "d_mean_m"), dz = num(run, "dz_m");
  double top = num(run, "layer_top_m"), th = 10 * M_PI / 180;
  size_t n = json_array_size(json_object_get(prof, "z_m"));
  double above = 0; /* int phi dz from the top down to the bin's centre */
  int checked = 0;
  for (size_t k = n; k-- > 0;) {
    double phi = at(prof, "packing_fraction", k), z = at(prof, "z_m", k);
    above += phi * dz / 2;
    if (z > 2.5 * d && z < top - 1.5 * d) {
      double w = rho * 9.81 * cos(th) * above, szz = at(prof, "sigma_zz_Pa", k);
      double ratio = -at(prof, "sigma_xz_Pa", k) / szz;
      printf("z = %.4f m: sigma_zz %.1f Pa, weight above %.1f Pa; "
             "-sigma_xz/sigma_zz %.4f (tan theta %.4f)\n", z, szz, w, ratio, tan(th));
      CHECK_NEAR(szz, w, 0, 0.15);
      CHECK_NEAR(ratio, tan(th), 0.03, 0);
      checked++;
    }
    above += phi * dz / 2;
  }
  CHECK(checked >= 5);
  /* a static layer: displacement velocities far below sqrt(g d) */
  CHECK(fabs(num(r, "surface_u_x_m_s")) < 1e-3 * sqrt(9.81 * d));
}

/* The HDF5 copy of the packing holds the grains in the engine's slot order
** (the LAMMPS data file sorts them by id), so force sums run in another order
** and the runs part in the last bits: the profiles must agree within their
** error bars, and the stress of the static layer to 1%. */
static void same_as_hdf5(const json_t *r_data) {
  cr_error err = {0};
  json_t *r = run_kind(params_for("hdf5", "packing.h5", 10, 8000), "out_h5", &err);
  CHECK(r != NULL);
  if (!r) { fprintf(stderr, "%s\n", err.message); return; }
  json_t *pa = json_object_get(r_data, "profile"), *pb = json_object_get(r, "profile");
  size_t n = json_array_size(json_object_get(pa, "z_m")), compared = 0;
  double worst = 0;
  for (size_t k = 0; k < n; k++) {
    double a = at(pa, "sigma_zz_Pa", k), b = at(pb, "sigma_zz_Pa", k);
    double ea = at(pa, "mu_err", k), eb = at(pb, "mu_err", k);
    double ma = at(pa, "mu", k), mb = at(pb, "mu", k);
    if (!isfinite(a) || !isfinite(b) || !(at(pa, "n_grains", k) > 5)) continue;
    CHECK_NEAR(b, a, 0, 0.01);
    CHECK(fabs(ma - mb) <= 3 * sqrt(ea * ea + eb * eb) + 1e-9);
    worst = fmax(worst, fabs(b - a) / a);
    compared++;
  }
  printf("lammps_data vs hdf5 packing: %zu bins, worst sigma_zz difference %.2g\n",
         compared, worst);
  CHECK(compared >= 10);
  json_decref(r);
}

typedef struct cancel_after {
  atomic_int flag;
  double at;
} cancel_after;

static void progress(void *user, double fraction, const char *msg) {
  cancel_after *c = user;
  (void)msg;
  if (fraction >= c->at) atomic_store(&c->flag, 1);
}

static int angle_run(const cr_dem_angle_spec *sp, const cr_run_ctx *ctx,
                     const char *ckpt, cr_dem_angle_result *res, cr_error *err) {
  dem_state st;
  if (dem_lammps_data_read("packing.data", &st, err)) return err->code;
  return cr_dem_angle_run(sp, &st, ctx, ckpt, NULL, res, err);
}

static void checkpoint_resume(void) {
  json_t *p = params_for("lammps_data", "packing.data", 24, 3000);
  cr_dem_kind_spec s;
  cr_spec_opts opts = {.allow_paths = 1, .base_dir = "."};
  cr_error err = {0};
  CHECK(cr_dem_kind_spec_read(p, &opts, &s, &err) == 0);
  json_decref(p);
  cr_dem_angle_result full, resumed;
  CHECK(angle_run(&s.angle, NULL, NULL, &full, &err) == 0);
  const char *ckpt = "test_dem_kind.ckpt.h5";
  unlink(ckpt);
  cancel_after c = {.at = 0.5};
  cr_run_ctx ctx = {.progress = progress, .progress_user = &c, .cancel = &c.flag,
                    .checkpoint_interval_s = 1e-9};
  CHECK(angle_run(&s.angle, &ctx, ckpt, &resumed, &err) == CR_ECANCELLED);
  CHECK(access(ckpt, F_OK) == 0);
  cr_error_clear(&err);
  cr_run_ctx go = {.checkpoint_interval_s = 1e-9};
  CHECK(angle_run(&s.angle, &go, ckpt, &resumed, &err) == 0);
  if (err.code) { fprintf(stderr, "%s\n", err.message); return; }
  CHECK(resumed.resumed == 1 && access(ckpt, F_OK) != 0);
  int same = full.profile.n == resumed.profile.n;
  for (int q = 0; same && q < CR_DEM_PF_COUNT; q++)
    same = memcmp(full.profile.val[q], resumed.profile.val[q],
                  sizeof(double) * full.profile.n) == 0 &&
           memcmp(full.profile.err[q], resumed.profile.err[q],
                  sizeof(double) * full.profile.n) == 0;
  CHECK(same);
  CHECK(memcmp(&full.transition.z_c_m, &resumed.transition.z_c_m, sizeof(double)) == 0);
  printf("cancel at %.0f%%, resume: profiles bit-identical: %s\n", 100 * c.at,
         same ? "yes" : "no");
  cr_dem_angle_result_free(&full);
  cr_dem_angle_result_free(&resumed);
}

static void bad_specs(void) {
  cr_error err = {0};
  json_t *p = params_for("lammps_data", "packing.data", 10, 2000);
  cr_spec_opts daemon = {.allow_paths = 0};
  CHECK(cr_kind_dem.validate(p, NULL, &daemon, &err) == NULL);
  CHECK(strcmp(err.field, "params.packing") == 0 &&
        strstr(err.message, "server paths are not accepted; upload a packing"));
  struct { const char *key; json_t *value; const char *field; } cases[] = {
      {"average_last_steps", json_integer(3000), "params.average_last_steps"},
      {"sample_every", json_integer(2000), "params.sample_every"},
      {"timestep_s", json_real(1e-2), "params.timestep_s"}, /* > Rayleigh time */
      {"packing", json_pack("{s:s}", "lammps_data", "nope.data"), "params.packing.lammps_data"},
      {"packing", json_pack("{s:s}", "hdf5", "packing.data"), "params.packing.hdf5"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
    json_t *q = json_deep_copy(p);
    json_object_set_new(q, cases[i].key, cases[i].value);
    cr_spec_opts opts = {.allow_paths = 1, .base_dir = "."};
    cr_error_clear(&err);
    json_t *c = cr_kind_dem.validate(q, NULL, &opts, &err);
    CHECK(c == NULL && err.code == CR_EINVAL);
    if (strcmp(err.field, cases[i].field) != 0)
      fprintf(stderr, "case %zu: field %s, want %s (%s)\n", i, err.field,
              cases[i].field, err.message), check_failures++;
    json_decref(c);
    json_decref(q);
  }
  json_decref(p);
}

/* side_walls in the canonical form: the walls' friction resolved to the
** grains' (0.5 here), or absent altogether without walls (so the canonical
** form of every spec without them is what it was). */
static void side_walls_canonical(void) {
  cr_spec_opts opts = {.allow_paths = 1, .base_dir = "."};
  cr_error err = {0};
  json_t *p = params_for("lammps_data", "packing.data", 10, 2000);
  json_t *c = cr_kind_dem.validate(p, NULL, &opts, &err);
  CHECK(c != NULL && json_object_get(c, "side_walls") == NULL);
  json_decref(c);
  json_object_set_new(p, "side_walls", json_pack("{s:s}", "type", "flat"));
  c = cr_kind_dem.validate(p, NULL, &opts, &err);
  const json_t *w = c ? json_object_get(c, "side_walls") : NULL;
  CHECK(w && strcmp(json_string_value(json_object_get(w, "type")), "flat") == 0 &&
        num(w, "friction") == 0.5);
  json_decref(c);
  json_object_set_new(p, "side_walls",
                      json_pack("{s:s, s:f}", "type", "flat", "friction", 0.25));
  c = cr_kind_dem.validate(p, NULL, &opts, &err);
  w = c ? json_object_get(c, "side_walls") : NULL;
  CHECK(w && num(w, "friction") == 0.25);
  /* the canonical form reads back to itself */
  json_t *again = c ? cr_kind_dem.validate(c, NULL, &opts, &err) : NULL;
  CHECK(again && json_equal(again, c));
  json_decref(again);
  json_decref(c);
  json_decref(p);
}

/* perturbation_fraction and perturbation_interval_s in the canonical form:
** absent at their defaults (the canonical form of older specs is what it
** was), present when given, the interval then instead of
** perturbation_every; the canonical form reads back to itself. */
static void sparse_perturbation_canonical(void) {
  cr_spec_opts opts = {.allow_paths = 1, .base_dir = "."};
  cr_error err = {0};
  json_t *p = params_for("lammps_data", "packing.data", 10, 2000);
  json_object_set_new(p, "perturbation_m", json_real(1e-5));
  json_t *c = cr_kind_dem.validate(p, NULL, &opts, &err);
  CHECK(c && !json_object_get(c, "perturbation_fraction") &&
        !json_object_get(c, "perturbation_interval_s") &&
        json_object_get(c, "perturbation_every"));
  json_decref(c);
  json_object_set_new(p, "perturbation_fraction", json_real(0.25));
  json_object_set_new(p, "perturbation_interval_s", json_real(1e-4));
  c = cr_kind_dem.validate(p, NULL, &opts, &err);
  CHECK_MSG(c != NULL, "sparse spec refused: %s", err.message);
  CHECK(c && num(c, "perturbation_fraction") == 0.25 &&
        num(c, "perturbation_interval_s") == 1e-4 &&
        !json_object_get(c, "perturbation_every"));
  json_t *again = c ? cr_kind_dem.validate(c, NULL, &opts, &err) : NULL;
  CHECK(again && json_equal(again, c));
  json_decref(again);
  json_decref(c);
  json_decref(p);
}

int main(void) {
  setvbuf(stdout, NULL, _IOLBF, 0);
  cr_h5_quiet();
  cr_error err = {0};
  json_t *r = run_kind(params_for("lammps_data", "packing.data", 10, 8000), "out_data", &err);
  CHECK(r != NULL);
  if (!r) {
    fprintf(stderr, "%s\n", err.message);
    return check_report("test_dem_kind");
  }
  check_outputs(r, "out_data");
  stress_balance(r);
  same_as_hdf5(r);
  json_decref(r);
  checkpoint_resume();
  bad_specs();
  side_walls_canonical();
  sparse_perturbation_canonical();
  return check_report("test_dem_kind");
}
