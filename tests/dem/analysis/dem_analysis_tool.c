/*
** dem_analysis_tool: command-line driver of the DEM analysis side, for the
** tests, the LAMMPS comparison and the physics check (docs/dem-physics.md).
**
**   dem_analysis_tool prepare --grains N | --depth-d H  --lx-d X --ly-d Y [--E Pa]
**       [--settle-s T] [--ke-ratio r] [--seed S] [--threads n]
**       [--data OUT.data] [--h5 OUT.h5]
**     prepares a packing (prepare.h) and prints its report as JSON.
**   dem_analysis_tool run-kind --spec SPEC.json --out DIR [--base-dir D]
**       [--checkpoint-dir C]
**     validates and runs the `dem` kind as `creepd run` would, writing
**     DIR/result.h5, DIR/final.data and DIR/result.json.
**   dem_analysis_tool dump-profiles --spec SPEC.json --dump FILE --dt S
**       --out RESULT.json
**     the measurement and analysis of the spec's params applied to a LAMMPS
**     dump (first frame: window start; each later frame: one sample).
**   dem_analysis_tool sweep-analysis [--x-lo 1.05] RESULT.json...
**     the sweep analysis (sweep_analysis.h) of several `dem` results: creep
**     and flow branch fits of the collapse, the repose angle; JSON on stdout.
*/
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dem_angle.h"
#include "dem_kind.h"
#include "dem_result.h"
#include "dem_spec.h"
#include "dump_reader.h"
#include "h5util.h"
#include "prepare.h"
#include "spec_reader.h"
#include "sweep_analysis.h"

static const char *arg(int argc, char **argv, const char *name,
                       const char *dflt) {
  for (int i = 2; i + 1 < argc; i++)
    if (strcmp(argv[i], name) == 0) return argv[i + 1];
  return dflt;
}

static int fail(const cr_error *err) {
  fprintf(stderr, "dem_analysis_tool: %s\n", err->message);
  return 1;
}

static int cmd_prepare(int argc, char **argv) {
  cr_dem_prepare_spec s;
  cr_dem_prepare_spec_default(&s);
  double d_mean = 0.5 * (s.d_min_m + s.d_max_m);
  s.grains = (size_t)atol(arg(argc, argv, "--grains", "300"));
  s.L_x_m = atof(arg(argc, argv, "--lx-d", "10")) * d_mean;
  s.L_y_m = atof(arg(argc, argv, "--ly-d", "5")) * d_mean;
  const char *depth = arg(argc, argv, "--depth-d", NULL);
  if (depth)
    s.grains = cr_dem_prepare_grains_for_depth(atof(depth), s.d_min_m, s.d_max_m,
                                               s.L_x_m, s.L_y_m, 0.6);
  s.sim.contact.E_Pa = atof(arg(argc, argv, "--E", "5e5"));
  s.settle_s = atof(arg(argc, argv, "--settle-s", "1"));
  s.ke_ratio = atof(arg(argc, argv, "--ke-ratio", "1e-5"));
  s.seed = (uint64_t)atoll(arg(argc, argv, "--seed", "1"));
  s.sim.threads = atoi(arg(argc, argv, "--threads", "1"));
  cr_error err = {0};
  dem_state st;
  cr_dem_prepare_report r;
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  if (cr_dem_prepare(&s, NULL, &st, &r, &err) ||
      cr_dem_prepare_write(&st, arg(argc, argv, "--h5", NULL),
                           arg(argc, argv, "--data", NULL), &err))
    return fail(&err);
  clock_gettime(CLOCK_MONOTONIC, &t1);
  printf("{\"grains\": %zu, \"frozen\": %zu, \"insert_height_m\": %.6g, "
         "\"insert_packing_fraction\": %.6g, \"steps\": %lld, \"settle_time_s\": %.6g, "
         "\"ke_per_grain_J\": %.6g, \"ke_threshold_J\": %.6g, \"reached_ke\": %s, "
         "\"layer_top_m\": %.6g, \"d_mean_m\": %.6g, \"wall_s\": %.3f}\n",
         st.n, r.frozen, r.insert_height_m, r.insert_packing_fraction, r.steps,
         r.settle_time_s, r.ke_per_grain_J, r.ke_threshold_J,
         r.reached_ke ? "true" : "false", r.layer_top_m, r.d_mean_m,
         (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec));
  dem_state_free(&st);
  return 0;
}

static json_t *load_params(const char *path, cr_error *err) {
  json_error_t je;
  json_t *spec = json_load_file(path, 0, &je);
  if (!spec) {
    cr_error_set(err, CR_EINVAL, "", "%s: %s", path, je.text);
    return NULL;
  }
  json_t *p = json_incref(json_object_get(spec, "params"));
  json_decref(spec);
  if (!p) cr_error_set(err, CR_EINVAL, "params", "is required");
  return p;
}

static int write_json(const char *path, json_t *j) {
  return json_dump_file(j, path, JSON_INDENT(1) | JSON_SORT_KEYS) ? -1 : 0;
}

static int cmd_run_kind(int argc, char **argv) {
  const char *spec = arg(argc, argv, "--spec", NULL);
  const char *out = arg(argc, argv, "--out", NULL);
  cr_error err = {0};
  if (!spec || !out) return fprintf(stderr, "run-kind: --spec and --out\n"), 2;
  json_t *params = load_params(spec, &err);
  if (!params) return fail(&err);
  cr_spec_opts opts = {.allow_paths = 1,
                       .base_dir = arg(argc, argv, "--base-dir", ".")};
  json_t *canon = cr_kind_dem.validate(params, NULL, &opts, &err);
  json_decref(params);
  if (!canon) return fail(&err);
  char h5[4200], js[4200];
  snprintf(h5, sizeof h5, "%s/result.h5", out);
  snprintf(js, sizeof js, "%s/result.json", out);
  cr_run_ctx ctx = {.checkpoint_dir = arg(argc, argv, "--checkpoint-dir", NULL),
                    .checkpoint_interval_s = 30};
  json_t *result = NULL;
  int rc = cr_kind_dem.run(canon, &ctx, h5, &result, &err);
  json_decref(canon);
  if (rc) return fail(&err);
  rc = write_json(js, result);
  json_decref(result);
  return rc ? 1 : 0;
}

/* The angle spec of a params object with any packing (not opened). */
static int angle_spec_of(const json_t *params, cr_dem_angle_spec *a,
                         cr_error *err) {
  memset(a, 0, sizeof *a);
  const json_t *an = json_object_get(params, "analysis");
  if (cr_dem_spec_read_sim(params, "params", &a->sim, err) ||
      cr_spec_integer(params, "params", "steps", 1, 0, &a->steps, err) ||
      cr_spec_number(params, "params", "theta_deg", 1, 0, &a->sim.theta_deg, err) ||
      cr_dem_spec_read_measure(params, "params", a->steps, &a->measure, err) ||
      cr_dem_spec_read_analysis(an, "params.analysis", &a->analysis, err))
    return -1;
  return 0;
}

static int cmd_dump_profiles(int argc, char **argv) {
  const char *spec = arg(argc, argv, "--spec", NULL);
  const char *dump = arg(argc, argv, "--dump", NULL);
  const char *out = arg(argc, argv, "--out", NULL);
  double dt = atof(arg(argc, argv, "--dt", "0"));
  cr_error err = {0};
  if (!spec || !dump || !out || !(dt > 0))
    return fprintf(stderr, "dump-profiles: --spec --dump --dt --out\n"), 2;
  json_t *params = load_params(spec, &err);
  cr_dem_angle_spec a;
  if (!params || angle_spec_of(params, &a, &err)) return fail(&err);
  json_decref(params);
  dump_reader d;
  cr_dem_window *w = NULL;
  cr_dem_angle_result res = {0};
  int rc = dump_open(&d, dump, &err), r;
  while (rc == 0 && (r = dump_next(&d, &err)) == 1) {
    cr_dem_frame f = dump_frame(&d, dt);
    cr_dem_window_opts o;
    if (!w) {
      if (cr_dem_angle_window_opts(&a, &f, a.sim.floor_z_m, &o, &err) ||
          !(w = cr_dem_window_create(&o, &f, &err)))
        rc = -1;
    } else if (cr_dem_window_sample(w, &f, &err)) {
      rc = -1;
    }
  }
  if (rc == 0 && r < 0) rc = -1;
  if (rc == 0 && !w) rc = cr_error_set(&err, CR_EIO, "", "dump has no frames");
  if (rc == 0) {
    cr_dem_frame f = dump_frame(&d, dt);
    res.steps = d.step;
    res.timestep_s = dt;
    res.sim_time_s = (double)d.step * dt;
    res.n_grains = d.n;
    rc = cr_dem_angle_analyse(w, &f, &a, a.sim.floor_z_m, &res, &err);
  }
  json_t *j = rc == 0 ? cr_dem_result_to_json(&a, &res) : NULL;
  if (j) rc = write_json(out, j);
  json_decref(j);
  cr_dem_angle_result_free(&res);
  cr_dem_window_destroy(w);
  dump_close(&d);
  return rc ? fail(&err) : 0;
}

/* Appends the normalized points of one result to x, y, run. */
static size_t add_points(const json_t *r, int tag, double *x, double *y, int *run,
                         size_t m, size_t cap) {
  const json_t *nx = json_object_get(json_object_get(r, "normalized"), "mu_over_mu_c");
  const json_t *ny = json_object_get(json_object_get(r, "normalized"), "u_over_u_c");
  for (size_t i = 0; i < json_array_size(nx) && m < cap; i++) {
    x[m] = json_number_value(json_array_get(nx, i));
    y[m] = json_number_value(json_array_get(ny, i));
    run[m++] = tag;
  }
  return m;
}

static int cmd_sweep(int argc, char **argv) {
  double x_lo = 1.05, theta[256];
  int flowing[256], nr = 0;
  size_t cap = 100000, m = 0;
  double *x = malloc(sizeof(double) * cap), *y = malloc(sizeof(double) * cap);
  int *run = malloc(sizeof(int) * cap);
  if (!x || !y || !run) return 1;
  for (int i = 2; i < argc && nr < 256; i++) {
    if (strcmp(argv[i], "--x-lo") == 0 && i + 1 < argc) {
      x_lo = atof(argv[++i]);
      continue;
    }
    json_error_t je;
    json_t *r = json_load_file(argv[i], 0, &je);
    if (!r) return fprintf(stderr, "%s: %s\n", argv[i], je.text), 1;
    theta[nr] = json_number_value(json_object_get(r, "theta_deg"));
    flowing[nr] = json_is_true(json_object_get(r, "flowing"));
    m = add_points(r, nr, x, y, run, m, cap);
    nr++;
    json_decref(r);
  }
  cr_dem_creep_fit c;
  cr_dem_flow_fit f;
  cr_dem_repose rep;
  cr_dem_fit_creep_branch(x, y, m, -INFINITY, &c);
  cr_dem_fit_flow_branch(x, y, run, m, x_lo, INFINITY, &f);
  cr_dem_repose_angle(theta, flowing, (size_t)nr, &rep);
  json_t *o = json_pack(
      "{s:I, s:{s:o, s:o, s:I}, s:{s:f, s:o, s:o, s:o, s:o, s:I, s:I}, "
      "s:{s:o, s:o, s:o}}",
      "points", (json_int_t)m, "creep", "k", cr_dem_json_number(c.k), "k_err",
      cr_dem_json_number(c.k_err), "n", (json_int_t)c.n_used, "flow", "x_lo", x_lo,
      "beta", cr_dem_json_number(f.beta), "beta_err", cr_dem_json_number(f.beta_err),
      "beta_err_runs", cr_dem_json_number(f.beta_err_runs), "log_A",
      cr_dem_json_number(f.log_A), "n", (json_int_t)f.n_used, "runs",
      (json_int_t)f.n_runs, "repose", "theta_deg", cr_dem_json_number(rep.theta_deg),
      "below_deg", cr_dem_json_number(rep.below_deg), "estimate_deg",
      cr_dem_json_number(rep.estimate_deg));
  json_dumpf(o, stdout, JSON_INDENT(1));
  putchar('\n');
  json_decref(o);
  free(x);
  free(y);
  free(run);
  return 0;
}

int main(int argc, char **argv) {
  cr_h5_quiet();
  if (argc >= 2 && strcmp(argv[1], "prepare") == 0) return cmd_prepare(argc, argv);
  if (argc >= 2 && strcmp(argv[1], "run-kind") == 0) return cmd_run_kind(argc, argv);
  if (argc >= 2 && strcmp(argv[1], "dump-profiles") == 0)
    return cmd_dump_profiles(argc, argv);
  if (argc >= 2 && strcmp(argv[1], "sweep-analysis") == 0) return cmd_sweep(argc, argv);
  fprintf(stderr, "usage: dem_analysis_tool prepare|run-kind|dump-profiles ...\n");
  return 2;
}
