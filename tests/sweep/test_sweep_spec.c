/*
** test_sweep_spec: dem_sweep params validation without running anything.
**
** The example spec is accepted and its canonical form reads back to
** itself; the derived numbers (auto time step, step counts, cost) equal the
** closed forms; and every entry of the bad-input table is refused naming the
** field the user must fix, with the words that say why.
*/
#include <jansson.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "sweep_spec.h"

static const char *base_json =
    "{\"grains\": {\"count\": 4000, \"diameter_m\": [0.0026, 0.0042], "
    "\"density_kg_m3\": 2500},"
    " \"box\": {\"L_x_d\": 30, \"L_y_d\": 6},"
    " \"contact\": {\"model\": \"hertz_mindlin\", \"E_Pa\": 5e7, \"poisson\": 0.45,"
    " \"friction\": 0.5, \"restitution\": 0.01},"
    " \"timestep_s\": \"auto\", \"prepare\": {\"settle_s\": 1.0},"
    " \"theta_deg\": [20, 24, 26, 28], \"run_s\": 5.0, \"average_last_s\": 2.0,"
    " \"bins\": 40, \"perturbation_m\": [0, 1e-5], \"seed\": 1, \"engine\": \"native\"}";

/* Deep merge where a null in the patch deletes the key. */
static json_t *patched(const json_t *base, const json_t *patch) {
  json_t *out = json_deep_copy(base);
  const char *key;
  json_t *v;
  json_object_foreach((json_t *)patch, key, v) {
    json_t *mine = json_object_get(out, key);
    if (json_is_null(v))
      json_object_del(out, key);
    else if (json_is_object(v) && json_is_object(mine))
      json_object_set_new(out, key, patched(mine, v));
    else
      json_object_set(out, key, v);
  }
  return out;
}

static cr_sweep_limits test_limits(void) {
  cr_sweep_limits l;
  cr_sweep_limits_default(&l);
  l.max_mpi_ranks = 4;
  l.max_grain_steps = 1e12;
  return l;
}

/* Full validation of a prepared-packing spec: read, plan, derive. */
static int validate(const json_t *params, int allow_paths, cr_sweep_spec *s,
                    cr_error *err) {
  cr_sweep_limits l = test_limits();
  cr_spec_opts opts = {.allow_paths = allow_paths, .base_dir = "/base"};
  cr_error_clear(err);
  if (cr_sweep_spec_read(params, &opts, &l, s, err) < 0) return -1;
  if (s->packing != CR_SWEEP_PACKING_PREPARE) return 0;
  cr_sweep_geometry g;
  cr_sweep_spec_planned_geometry(s, &g);
  if (cr_sweep_spec_derive(s, &g, &l, err) < 0) {
    cr_sweep_spec_free(s);
    return -1;
  }
  return 0;
}

static void test_example(const json_t *base) {
  cr_sweep_spec s;
  cr_error err;
  CHECK_MSG(validate(base, 0, &s, &err) == 0, "%s", err.message);
  CHECK_INT(cr_sweep_spec_runs(&s), 8);
  double th, amp;
  cr_sweep_spec_run_pair(&s, 5, &th, &amp);
  CHECK(th == 26 && amp == 1e-5);
  /* dt = 0.04 T_R(R_min): T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766) */
  double G = 5e7 / (2 * 1.45);
  double T_R = M_PI * 0.0013 * sqrt(2500 / G) / (0.1631 * 0.45 + 0.8766);
  CHECK_NEAR(s.d.rayleigh_time_s, T_R, 1e-15, 0);
  CHECK_NEAR(s.d.timestep_s, 0.04 * T_R, 1e-18, 0);
  CHECK_INT(s.d.run_steps, llround(5.0 / (0.04 * T_R)));
  CHECK_INT(s.d.average_steps, llround(2.0 / (0.04 * T_R)));
  CHECK_INT(s.d.settle_steps, llround(1.0 / (0.04 * T_R)));
  CHECK_INT(s.d.sample_every_steps, s.d.average_steps / 100);
  CHECK_NEAR(s.d.skin_m, 0.3 * 0.0034, 1e-15, 0);
  CHECK_NEAR(s.d.grain_steps, 4000.0 * (s.d.settle_steps + 8.0 * s.d.run_steps), 1, 0);
  CHECK(s.d.geo.L_x_m == 30 * 0.0034 && s.d.geo.L_y_m == 6 * 0.0034);
  /* Canonical form: fully defaulted, and a fixed point. */
  json_t *canon = cr_sweep_spec_to_json(&s);
  CHECK_STR(json_string_value(json_object_get(json_object_get(canon, "contact"),
                                              "damping")), "coeff_restitution");
  CHECK(json_object_get(json_object_get(canon, "packing"), "prepare") != NULL);
  CHECK(json_object_get(canon, "prepare") == NULL);
  cr_sweep_spec s2;
  CHECK_MSG(validate(canon, 0, &s2, &err) == 0, "%s", err.message);
  json_t *canon2 = cr_sweep_spec_to_json(&s2);
  CHECK(json_equal(canon, canon2));
  CHECK(s2.d.run_steps == s.d.run_steps && s2.d.timestep_s == s.d.timestep_s);
  json_decref(canon);
  json_decref(canon2);
  cr_sweep_spec_free(&s2);
  cr_sweep_spec_free(&s);
}

static void test_good_variants(const json_t *base) {
  static const char *const patches[] = {
      /* layer depth instead of a count; steps instead of seconds */
      "{\"grains\": {\"count\": null, \"layer_depth_d\": 12}, \"run_s\": null,"
      " \"run_steps\": 20000, \"average_last_s\": null, \"average_last_steps\": 5000}",
      /* LAMMPS with its only restitution model, 2 ranks, explicit dt */
      "{\"engine\": \"lammps\", \"mpi_ranks\": 2, \"contact\": {\"damping\": \"tsuji\"},"
      " \"timestep_s\": 2e-6}",
      /* a single angle as a number, a packing id, bins by width */
      "{\"theta_deg\": 26, \"grains\": null, \"box\": null, \"prepare\": null,"
      " \"packing\": {\"id\": \"pk-0001.h5\"}, \"bins\": null, \"bin_width_d\": 0.5}",
      /* the preparation under packing, the default averaging window */
      "{\"prepare\": null, \"packing\": {\"prepare\": {\"settle_steps\": 1000}},"
      " \"average_last_s\": null, \"theta_deg\": [0, 59.9]}",
      NULL};
  for (int i = 0; patches[i]; i++) {
    json_t *p = json_loads(patches[i], 0, NULL);
    json_t *params = patched(base, p);
    cr_sweep_spec s;
    cr_error err;
    CHECK_MSG(validate(params, 0, &s, &err) == 0, "variant %d: %s", i, err.message);
    if (err.code == CR_OK) {
      json_t *canon = cr_sweep_spec_to_json(&s);
      cr_sweep_spec s2;
      CHECK_MSG(validate(canon, 0, &s2, &err) == 0, "variant %d canon: %s", i,
                err.message);
      json_t *canon2 = err.code == CR_OK ? cr_sweep_spec_to_json(&s2) : NULL;
      CHECK_MSG(canon2 && json_equal(canon, canon2), "variant %d not a fixed point", i);
      if (i == 0) {
        CHECK_INT(s.d.run_steps, 20000);
        CHECK_INT(s.d.average_steps, 5000);
        /* 12 d_mean of layer at packing fraction 0.6 over 30 x 6 d_mean */
        double d = 0.0034, V = M_PI / 6 * (pow(0.0042, 4) - pow(0.0026, 4)) / (4 * 0.0016);
        CHECK_INT(s.d.geo.n_grains, (long long)ceil(0.6 * 12 * 30 * 6 * d * d * d / V));
      }
      if (i == 3) CHECK_INT(s.d.average_steps, s.d.run_steps / 2);
      if (canon2) cr_sweep_spec_free(&s2);
      json_decref(canon2);
      json_decref(canon);
      cr_sweep_spec_free(&s);
    }
    json_decref(params);
    json_decref(p);
  }
}

typedef struct bad_case {
  const char *patch;
  const char *field;
  const char *words; /* must appear in the message */
} bad_case;

static const bad_case bad_cases[] = {
    {"{\"theta_deg\": [20, 60]}", "params.theta_deg[1]", "< 60"},
    {"{\"theta_deg\": [-1]}", "params.theta_deg[0]", ">= 0"},
    {"{\"theta_deg\": [24, 24]}", "params.theta_deg[1]", "repeats"},
    {"{\"theta_deg\": \"steep\"}", "params.theta_deg", "array"},
    {"{\"theta_deg\": null}", "params.theta_deg", "required"},
    {"{\"grains\": {\"diameter_m\": [0.0042, 0.0026]}}", "params.grains.diameter_m", "larger than the maximum"},
    {"{\"grains\": {\"diameter_m\": [0, 0.0026]}}", "params.grains.diameter_m[0]", "> 0"},
    {"{\"grains\": {\"diameter_m\": [0.003]}}", "params.grains.diameter_m", "between 2 and 2"},
    {"{\"box\": {\"L_x_d\": 2}}", "params.box.L_x_d", "at least 4"},
    {"{\"box\": {\"L_y_d\": 3.9}}", "params.box.L_y_d", "a few"},
    {"{\"box\": {\"L_z_d\": 5}}", "params.grains.count", "do not fit"},
    {"{\"grains\": {\"count\": null, \"layer_depth_d\": 40}, \"box\": {\"L_z_d\": 30}}",
     "params.grains.layer_depth_d", "do not fit"},
    {"{\"grains\": {\"count\": 9000000}}", "params.grains.count", "at most 5000000"},
    {"{\"grains\": {\"layer_depth_d\": 10}}", "params.grains.layer_depth_d", "not both"},
    {"{\"grains\": null}", "params.grains", "required"},
    {"{\"run_s\": 0}", "params.run_s", "> 0"},
    {"{\"run_s\": -1}", "params.run_s", "> 0"},
    {"{\"run_s\": null}", "params.run_s", "required"},
    {"{\"run_steps\": 100}", "params.run_steps", "not both"},
    {"{\"average_last_s\": 6}", "params.average_last_s", "longer than the run"},
    {"{\"average_last_s\": 0}", "params.average_last_s", "> 0"},
    {"{\"run_s\": null, \"run_steps\": 1000, \"average_last_s\": null,"
     " \"average_last_steps\": 2000}", "params.average_last_steps", "longer than the run"},
    {"{\"average_last_s\": null, \"average_last_steps\": 3000000}",
     "params.average_last_steps", "longer than the run"},
    {"{\"prepare\": {\"settle_s\": 0}}", "params.prepare.settle_s", "> 0"},
    {"{\"prepare\": {\"settle_s\": null, \"settle_steps\": -5}}", "params.prepare.settle_steps", "integer in"},
    {"{\"prepare\": {\"base_thickness\": 1}}", "params.prepare.base_thickness", "unknown field"},
    {"{\"prepare\": {}, \"packing\": {\"prepare\": {}}}", "params.prepare", "once"},
    {"{\"timestep_s\": -1e-6}", "params.timestep_s", "> 0"},
    {"{\"timestep_s\": 1e-3}", "params.timestep_s", "Rayleigh time"},
    {"{\"timestep_s\": \"fast\"}", "params.timestep_s", "auto"},
    {"{\"timestep_s\": 1e-6, \"timestep_fraction\": 0.1}", "params.timestep_fraction", "auto"},
    {"{\"timestep_fraction\": 0}", "params.timestep_fraction", "> 0"},
    {"{\"engine\": \"gromacs\"}", "params.engine", "\"native\", \"lammps\""},
    {"{\"engine\": \"lammps\"}", "params.contact.damping", "tsuji"},
    {"{\"engine\": \"lammps\", \"contact\": {\"damping\": \"tsuji\"}, \"mpi_ranks\": 64}",
     "params.mpi_ranks", "at most 4"},
    {"{\"mpi_ranks\": 2}", "params.mpi_ranks", "only used with"},
    {"{\"mpi_ranks\": 0}", "params.mpi_ranks", ">= 1"},
    {"{\"threads_per_angle\": 0}", "params.threads_per_angle", "integer in"},
    {"{\"run_s\": 200}", "params", "estimated cost 4000 grains x"},
    {"{\"thetas\": [1]}", "params.thetas", "unknown field"},
    {"{\"contact\": {\"poisson\": 0.51}}", "params.contact.poisson", "[-0.99, 0.5]"},
    {"{\"contact\": {\"restitution\": 0, \"damping\": \"tsuji\"}}", "params.contact.restitution", "(0, 1]"},
    {"{\"contact\": {\"restitution\": 0.0005}}", "params.contact.restitution", "[0.001, 1]"},
    {"{\"contact\": {\"E_Pa\": \"5e7\"}}", "params.contact.E_Pa", "must be a number"},
    {"{\"contact\": {\"model\": \"hooke\"}}", "params.contact.model", "hertz_mindlin"},
    {"{\"contact\": {\"damping\": \"viscoelastic\"}}", "params.contact.damping", "tsuji"},
    {"{\"perturbation_m\": [-1e-5]}", "params.perturbation_m[0]", ">= 0"},
    {"{\"perturbation_m\": [0, 1e-3]}", "params.perturbation_m[1]", "tenth of the smallest"},
    {"{\"perturbation_m\": [0, 0]}", "params.perturbation_m[1]", "repeats"},
    {"{\"perturbation_every\": 0}", "params.perturbation_every", "integer in"},
    {"{\"packing\": {\"file\": \"pack.data\"}, \"grains\": null, \"box\": null,"
     " \"prepare\": null}", "params.packing.file", "server paths are not accepted"},
    {"{\"packing\": {\"id\": \"../etc/passwd\"}, \"grains\": null, \"box\": null,"
     " \"prepare\": null}", "params.packing.id", "packing id"},
    {"{\"packing\": {\"id\": \"pk1\"}, \"prepare\": null}", "params.grains", "not used"},
    {"{\"packing\": {\"id\": \"pk1\", \"file\": \"x\"}, \"grains\": null, \"box\": null,"
     " \"prepare\": null}", "params.packing", "not several"},
    {"{\"packing\": {\"id\": \"pk1\"}, \"grains\": null, \"box\": null}", "params.prepare", "not used"},
    {"{\"samples\": 1000000}", "params.samples", "do not fit"},
    {"{\"samples\": 1}", "params.samples", "integer in"},
    {"{\"samples\": 5}", "params.blocks", "at least as many samples"},
    {"{\"samples\": 100, \"sample_every\": 10}", "params.sample_every", "not both"},
    {"{\"samples\": null, \"sample_every\": 500000}", "params.blocks", "window holds 1"},
    {"{\"samples\": null, \"sample_every\": 5000000}", "params.sample_every", "longer than the averaging"},
    {"{\"blocks\": 1}", "params.blocks", "integer in"},
    {"{\"bin_weighting\": \"mass\"}", "params.bin_weighting", "\"volume\", \"centre\""},
    {"{\"min_grains_per_bin\": -1}", "params.min_grains_per_bin", ">= 0"},
    {"{\"prepare\": {\"ke_ratio\": 2}}", "params.prepare.ke_ratio", "<= 1"},
    {"{\"bins\": 0}", "params.bins", "integer in"},
    {"{\"bins\": 40.5}", "params.bins", "integer"},
    {"{\"bin_width_d\": 0.5}", "params.bin_width_d", "not both"},
    {"{\"checkpoint_interval_s\": 0}", "params.checkpoint_interval_s", ">= 1"},
    {"{\"seed\": -1}", "params.seed", "integer in"},
    {"{\"floor_wall\": 1}", "params.floor_wall", "boolean"},
    {"{\"skin_m\": 0.001, \"skin_d\": 0.3}", "params.skin_d", "not both"},
    {NULL, NULL, NULL}};

/* Every case of table refused as it says; returns the count. */
static int check_bad_cases(const json_t *base, const bad_case *table) {
  int n = 0;
  for (const bad_case *c = table; c->patch; c++, n++) {
    json_error_t jerr;
    json_t *p = json_loads(c->patch, 0, &jerr);
    CHECK_MSG(p != NULL, "case %d does not parse: %s", n, jerr.text);
    if (!p) continue;
    json_t *params = patched(base, p);
    cr_sweep_spec s;
    cr_error err;
    int rc = validate(params, 0, &s, &err);
    CHECK_MSG(rc < 0, "case %d (%s) was accepted", n, c->patch);
    if (rc == 0) cr_sweep_spec_free(&s);
    CHECK_MSG(err.code == CR_EINVAL, "case %d: code %d", n, err.code);
    CHECK_MSG(strcmp(err.field, c->field) == 0, "case %d: field \"%s\", expected "
              "\"%s\" (%s)", n, err.field, c->field, err.message);
    CHECK_MSG(strstr(err.message, c->words) != NULL,
              "case %d: \"%s\" lacks \"%s\"", n, err.message, c->words);
    json_decref(params);
    json_decref(p);
  }
  return n;
}

static void test_bad_table(const json_t *base) {
  int n = check_bad_cases(base, bad_cases);
  /* Not an object at all. */
  json_t *arr = json_array();
  cr_sweep_spec s;
  cr_error err;
  CHECK(validate(arr, 0, &s, &err) < 0 && strcmp(err.field, "params") == 0);
  json_decref(arr);
  CHECK(validate(NULL, 0, &s, &err) < 0 && strcmp(err.field, "params") == 0);
  fprintf(stderr, "test_sweep_spec: %d bad inputs checked\n", n);
}

/* Sparse, timed perturbation (issue 13 item 2): absent, the canonical
** params are those of before (no new key); given, the interval becomes
** round(interval / dt) steps (3.4 dt: 3), the canonical form carries both
** fields instead of perturbation_every and reads back to itself; the bad
** inputs name their field. */
static const bad_case sparse_bad_cases[] = {
    {"{\"perturbation_fraction\": 0}", "params.perturbation_fraction", "> 0"},
    {"{\"perturbation_fraction\": 1.5}", "params.perturbation_fraction", "<= 1"},
    {"{\"perturbation_interval_s\": 0.001, \"perturbation_every\": 5}",
     "params.perturbation_interval_s", "not both"},
    {"{\"perturbation_interval_s\": 1e-9}", "params.perturbation_interval_s",
     "shorter than the time step"},
    {"{\"engine\": \"lammps\", \"contact\": {\"damping\": \"tsuji\"},"
     " \"perturbation_fraction\": 0.5}", "params.perturbation_fraction",
     "\"native\""},
    {NULL, NULL, NULL}};

static void test_sparse_perturbation(const json_t *base) {
  cr_sweep_spec s;
  cr_error err;
  CHECK_MSG(validate(base, 0, &s, &err) == 0, "%s", err.message);
  if (err.code != CR_OK) return;
  json_t *canon = cr_sweep_spec_to_json(&s);
  CHECK(canon && json_object_get(canon, "perturbation_every") &&
        !json_object_get(canon, "perturbation_fraction") &&
        !json_object_get(canon, "perturbation_interval_s"));
  CHECK(s.perturbation_fraction == 1 && s.perturbation_interval_s == 0 &&
        s.perturbation_interval_steps == 0);
  double dt = s.d.timestep_s;
  json_decref(canon);
  cr_sweep_spec_free(&s);
  json_t *p = json_pack("{s:f, s:f}", "perturbation_fraction", 0.05,
                        "perturbation_interval_s", 3.4 * dt);
  json_t *params = patched(base, p);
  CHECK_MSG(validate(params, 0, &s, &err) == 0, "sparse: %s", err.message);
  if (err.code == CR_OK) {
    CHECK_INT(s.perturbation_interval_steps, 3);
    canon = cr_sweep_spec_to_json(&s);
    CHECK(canon && !json_object_get(canon, "perturbation_every") &&
          json_real_value(json_object_get(canon, "perturbation_fraction")) == 0.05 &&
          json_real_value(json_object_get(canon, "perturbation_interval_s")) ==
              3.4 * dt);
    cr_sweep_spec s2;
    CHECK_MSG(validate(canon, 0, &s2, &err) == 0, "sparse canon: %s", err.message);
    if (err.code == CR_OK) {
      json_t *canon2 = cr_sweep_spec_to_json(&s2);
      CHECK_MSG(json_equal(canon, canon2), "sparse canonical not a fixed point");
      json_decref(canon2);
      cr_sweep_spec_free(&s2);
    }
    json_decref(canon);
    cr_sweep_spec_free(&s);
  }
  json_decref(params);
  json_decref(p);
  int n = check_bad_cases(base, sparse_bad_cases);
  fprintf(stderr, "test_sweep_spec: %d sparse-perturbation bad inputs checked\n", n);
}

static void test_file_packing(const json_t *base) {
  json_t *p = json_loads("{\"packing\": {\"file\": \"pack.data\"}, \"grains\": null,"
                         " \"box\": null, \"prepare\": null}", 0, NULL);
  json_t *params = patched(base, p);
  cr_sweep_spec s;
  cr_error err;
  CHECK_MSG(validate(params, 1, &s, &err) == 0, "%s", err.message);
  CHECK_STR(s.packing_path, "/base/pack.data");
  json_t *canon = cr_sweep_spec_to_json(&s);
  CHECK_STR(json_string_value(json_object_get(json_object_get(canon, "packing"), "file")),
            "/base/pack.data");
  json_decref(canon);
  cr_sweep_spec_free(&s);
  json_decref(params);
  json_decref(p);
}

int main(void) {
  json_error_t jerr;
  json_t *base = json_loads(base_json, 0, &jerr);
  CHECK_MSG(base != NULL, "base spec: %s", jerr.text);
  if (!base) return check_report("test_sweep_spec");
  test_example(base);
  test_good_variants(base);
  test_bad_table(base);
  test_file_packing(base);
  test_sparse_perturbation(base);
  json_decref(base);
  return check_report("test_sweep_spec");
}
