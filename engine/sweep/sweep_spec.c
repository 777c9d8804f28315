/*
** sweep_spec: reading, checking and writing back dem_sweep params (see
** sweep_spec.h).  Each group of fields has its own reader; the rules that
** need the packing's geometry live in cr_sweep_spec_derive().
*/
#include "sweep_spec.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "contact.h"
#include "json_build.h"
#include "prepare.h"
#include "spec_reader.h"
#include "sweep_angle.h"

/* Defaults (Table S2 of the paper where it has a value). */
#define DEFAULT_DENSITY 2500.0
#define DEFAULT_GRAVITY 9.81
#define DEFAULT_DT_FRACTION 0.04   /* the paper's 7e-8 s / T_R(R_min) */
#define DEFAULT_SKIN_D 0.3         /* 0.001 m at d_mean = 3.3 mm */
#define DEFAULT_LAYER_PF 0.6       /* a settled layer (in.incline, prepare.h) */
#define DEFAULT_INSERT_PF 0.4      /* the paper's insertion packing fraction */
#define DEFAULT_BASE_D 1.2         /* in.incline: z < 1.2 d_mean freezes */
#define DEFAULT_KE_RATIO 1e-5      /* prepare.h */
#define DEFAULT_BLOCKS 10
#define DEFAULT_SETTLE_S 1.0
#define DEFAULT_SAMPLES 100
#define DEFAULT_BINS 200           /* the paper's 200 depth bins */
#define THETA_MAX_DEG 60.0
#define MIN_BOX_D 4.0              /* "a few grains" across */
#define MAX_PERTURBATIONS 16

static const char *const engine_names[] = {"native", "lammps", NULL};

/* ------------------------------------------------------------- helpers */

static int fail(cr_error *err, const char *field, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static int fail(cr_error *err, const char *field, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  cr_error_vset(err, CR_EINVAL, field, fmt, ap);
  va_end(ap);
  return -1;
}

static int present(const json_t *obj, const char *key) {
  const json_t *v = json_object_get(obj, key);
  return v && !json_is_null(v);
}

/* A number read with a default and checked to lie in [lo, hi] (open ends
** when lo_open / hi_open). */
static int number_in(const json_t *obj, const char *path, const char *key,
                     double dflt, double lo, int lo_open, double hi,
                     int hi_open, double *out, cr_error *err) {
  char field[CR_PATH_MAX];
  cr_path_key(field, path, key);
  if (cr_spec_number(obj, path, key, 0, dflt, out, err) < 0) return -1;
  if (lo_open ? cr_rule_gt(*out, lo, field, err) : cr_rule_ge(*out, lo, field, err))
    return -1;
  if (hi_open ? cr_rule_lt(*out, hi, field, err) : cr_rule_le(*out, hi, field, err))
    return -1;
  return 0;
}

static int integer_in(const json_t *obj, const char *path, const char *key,
                      long long dflt, long long lo, long long hi,
                      long long *out, cr_error *err) {
  char field[CR_PATH_MAX];
  cr_path_key(field, path, key);
  if (cr_spec_integer(obj, path, key, 0, dflt, out, err) < 0) return -1;
  if (*out < lo || *out > hi)
    return fail(err, field, "must be an integer in [%lld, %lld], got %lld", lo,
                hi, *out);
  return 0;
}

/* A duration as KEY_s (seconds) or KEY_steps; at most one of them.  Returns
** 1 when one was given, 0 when neither (span untouched), -1 on error. */
static int read_span(const json_t *obj, const char *path, const char *key_s,
                     const char *key_steps, cr_sweep_span *span,
                     cr_error *err) {
  int has_s = present(obj, key_s), has_steps = present(obj, key_steps);
  char field[CR_PATH_MAX];
  if (has_s && has_steps) {
    cr_path_key(field, path, key_steps);
    return fail(err, field, "give either %s or %s, not both", key_s, key_steps);
  }
  if (has_s) {
    cr_path_key(field, path, key_s);
    span->in_steps = 0;
    span->steps = 0;
    if (cr_spec_number(obj, path, key_s, 1, 0, &span->seconds, err) < 0) return -1;
    if (cr_rule_gt(span->seconds, 0, field, err) < 0) return -1;
    if (cr_rule_le(span->seconds, 1e7, field, err) < 0) return -1;
    return 1;
  }
  if (has_steps) {
    span->in_steps = 1;
    span->seconds = 0;
    if (integer_in(obj, path, key_steps, 0, 1, 1000000000000000LL, &span->steps,
                   err) < 0)
      return -1;
    return 1;
  }
  return 0;
}

/* A number or an array of numbers, as a malloc'd array of 1..max_len. */
static int number_list(const json_t *obj, const char *path, const char *key,
                       size_t max_len, double dflt, double **out, size_t *n,
                       cr_error *err) {
  const json_t *v = json_object_get(obj, key);
  if (!v || json_is_null(v)) {
    *out = malloc(sizeof **out);
    if (!*out) return cr_error_set(err, CR_ENOMEM, path, "out of memory"), -1;
    (*out)[0] = dflt;
    *n = 1;
    return 0;
  }
  if (json_is_number(v)) {
    *out = malloc(sizeof **out);
    if (!*out) return cr_error_set(err, CR_ENOMEM, path, "out of memory"), -1;
    *n = 1;
    if (cr_spec_number(obj, path, key, 1, 0, *out, err) < 0) {
      free(*out);
      *out = NULL;
      return -1;
    }
    return 0;
  }
  return cr_spec_number_array(obj, path, key, 1, 1, max_len, out, n, err);
}

/* Every element in [lo, hi) and no two equal. */
static int list_rules(const double *v, size_t n, const char *path,
                      const char *key, double lo, double hi, int hi_open,
                      cr_error *err) {
  char field[CR_PATH_MAX], item[CR_PATH_MAX];
  cr_path_key(field, path, key);
  for (size_t i = 0; i < n; i++) {
    cr_path_index(item, field, i);
    if (cr_rule_ge(v[i], lo, item, err) < 0) return -1;
    if (hi_open ? cr_rule_lt(v[i], hi, item, err) : cr_rule_le(v[i], hi, item, err))
      return -1;
    for (size_t j = 0; j < i; j++)
      if (v[j] == v[i])
        return fail(err, item, "repeats %s[%zu] (%.15g)", field, j, v[i]);
  }
  return 0;
}

/* ------------------------------------------------------------- grains */

static int read_grains(const json_t *params, cr_sweep_spec *s, cr_error *err) {
  static const char *const keys[] = {"count", "layer_depth_d", "diameter_m",
                                     "density_kg_m3", "layer_packing_fraction",
                                     NULL};
  const char *path = "params.grains";
  const json_t *g;
  if (cr_spec_object(params, "params", "grains", 1, &g, err) < 0) return -1;
  if (cr_spec_no_unknown_keys(g, path, keys, err) < 0) return -1;
  int has_count = present(g, "count"), has_depth = present(g, "layer_depth_d");
  if (has_count == has_depth)
    return fail(err, has_count ? "params.grains.layer_depth_d" : "params.grains.count",
                has_count ? "give either count or layer_depth_d, not both"
                          : "is required (or give params.grains.layer_depth_d)");
  s->grains_by_depth = has_depth;
  if (has_count &&
      integer_in(g, path, "count", 0, 10, 1000000000LL, &s->grain_count, err) < 0)
    return -1;
  if (has_depth && number_in(g, path, "layer_depth_d", 0, 0, 1, 1e4, 0,
                             &s->layer_depth_d, err) < 0)
    return -1;
  if (number_in(g, path, "layer_packing_fraction", DEFAULT_LAYER_PF, 0, 1,
                0.74, 0, &s->layer_packing_fraction, err) < 0)
    return -1;
  double *d;
  size_t nd;
  if (cr_spec_number_array(g, path, "diameter_m", 1, 2, 2, &d, &nd, err) < 0)
    return -1;
  s->d_min_m = d[0];
  s->d_max_m = d[1];
  free(d);
  if (cr_rule_gt(s->d_min_m, 0, "params.grains.diameter_m[0]", err) < 0 ||
      cr_rule_le(s->d_max_m, 1.0, "params.grains.diameter_m[1]", err) < 0)
    return -1;
  if (s->d_min_m > s->d_max_m)
    return fail(err, "params.grains.diameter_m",
                "the minimum diameter %.6g m is larger than the maximum %.6g m",
                s->d_min_m, s->d_max_m);
  return number_in(g, path, "density_kg_m3", DEFAULT_DENSITY, 0, 1, 1e5, 0,
                   &s->density_kg_m3, err);
}

static int read_box(const json_t *params, cr_sweep_spec *s, cr_error *err) {
  static const char *const keys[] = {"L_x_d", "L_y_d", "L_z_d", NULL};
  const char *path = "params.box";
  const json_t *b;
  if (cr_spec_object(params, "params", "box", 1, &b, err) < 0) return -1;
  if (cr_spec_no_unknown_keys(b, path, keys, err) < 0) return -1;
  if (cr_spec_number(b, path, "L_x_d", 1, 0, &s->L_x_d, err) < 0 ||
      cr_spec_number(b, path, "L_y_d", 1, 0, &s->L_y_d, err) < 0)
    return -1;
  const char *names[2] = {"params.box.L_x_d", "params.box.L_y_d"};
  double L[2] = {s->L_x_d, s->L_y_d};
  for (int i = 0; i < 2; i++) {
    if (L[i] < MIN_BOX_D)
      return fail(err, names[i],
                  "the box must be at least %.0f mean diameters across (a few "
                  "grains), got %.6g", MIN_BOX_D, L[i]);
    if (cr_rule_le(L[i], 1e5, names[i], err) < 0) return -1;
  }
  if (present(b, "L_z_d"))
    return number_in(b, path, "L_z_d", 0, 0, 1, 1e5, 0, &s->L_z_d, err);
  s->L_z_d = 0;
  return 0;
}

/* ------------------------------------------------------------- contact */

/* The law's own reader and rules (contact.h), as the dem kind's. */
static int read_contact(const json_t *params, cr_sweep_spec *s, cr_error *err) {
  const json_t *c;
  if (cr_spec_object(params, "params", "contact", 0, &c, err) < 0) return -1;
  return dem_contact_read(c, "params.contact", &s->contact, err);
}

static int read_timestep(const json_t *params, cr_sweep_spec *s, cr_error *err) {
  const json_t *v = json_object_get(params, "timestep_s");
  s->timestep_auto = 1;
  s->timestep_s = 0;
  if (v && !json_is_null(v)) {
    if (json_is_string(v)) {
      if (strcmp(json_string_value(v), "auto") != 0)
        return fail(err, "params.timestep_s",
                    "must be a number of seconds or \"auto\", got \"%.32s\"",
                    json_string_value(v));
    } else {
      s->timestep_auto = 0;
      if (cr_spec_number(params, "params", "timestep_s", 1, 0, &s->timestep_s, err) < 0 ||
          cr_rule_gt(s->timestep_s, 0, "params.timestep_s", err) < 0)
        return -1;
    }
  }
  if (!s->timestep_auto && present(params, "timestep_fraction"))
    return fail(err, "params.timestep_fraction",
                "only used with \"timestep_s\": \"auto\"");
  return number_in(params, "params", "timestep_fraction", DEFAULT_DT_FRACTION,
                   0, 1, 1, 0, &s->timestep_fraction, err);
}

static int read_skin(const json_t *params, cr_sweep_spec *s, cr_error *err) {
  int has_m = present(params, "skin_m"), has_d = present(params, "skin_d");
  if (has_m && has_d)
    return fail(err, "params.skin_d", "give either skin_m or skin_d, not both");
  s->skin_in_m = has_m;
  if (has_m)
    return number_in(params, "params", "skin_m", 0, 0, 1, 1.0, 0, &s->skin, err);
  return number_in(params, "params", "skin_d", DEFAULT_SKIN_D, 0, 1, 10, 0,
                   &s->skin, err);
}

/* ------------------------------------------------------------- packing */

static int read_prepare(const json_t *p, const char *path, long long seed,
                        cr_sweep_prepare *pr, cr_error *err) {
  static const char *const keys[] = {"settle_s", "settle_steps",
                                     "insert_packing_fraction", "ke_ratio",
                                     "base_height_d", "seed", NULL};
  json_t *empty = json_object();
  if (!p) p = empty;
  int rc = -1;
  pr->settle.in_steps = 0;
  pr->settle.seconds = DEFAULT_SETTLE_S;
  pr->settle.steps = 0;
  if (cr_spec_is_object(p, path, err) == 0 &&
      cr_spec_no_unknown_keys(p, path, keys, err) == 0 &&
      read_span(p, path, "settle_s", "settle_steps", &pr->settle, err) >= 0 &&
      number_in(p, path, "insert_packing_fraction", DEFAULT_INSERT_PF, 0, 1,
                0.5, 0, &pr->insert_packing_fraction, err) == 0 &&
      number_in(p, path, "ke_ratio", DEFAULT_KE_RATIO, 0, 0, 1, 0, &pr->ke_ratio,
                err) == 0 &&
      number_in(p, path, "base_height_d", DEFAULT_BASE_D, 0, 0, 10, 0,
                &pr->base_height_d, err) == 0 &&
      integer_in(p, path, "seed", seed, 0, 1LL << 53, &pr->seed, err) == 0)
    rc = 0;
  json_decref(empty);
  return rc;
}

static int valid_id(const char *id) {
  size_t n = strlen(id);
  if (n == 0 || n >= CR_SWEEP_ID_MAX || id[0] == '.' || id[0] == '-') return 0;
  for (size_t i = 0; i < n; i++) {
    char c = id[i];
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
          (c >= '0' && c <= '9') || c == '-' || c == '_' || c == '.'))
      return 0;
  }
  return 1;
}

static int read_packing(const json_t *params, const cr_spec_opts *opts,
                        cr_sweep_spec *s, cr_error *err) {
  static const char *const keys[] = {"prepare", "id", "file", NULL};
  const json_t *pk, *top_prepare = json_object_get(params, "prepare");
  if (json_is_null(top_prepare)) top_prepare = NULL;
  if (cr_spec_object(params, "params", "packing", 0, &pk, err) < 0) return -1;
  if (pk && cr_spec_no_unknown_keys(pk, "params.packing", keys, err) < 0) return -1;
  int n_src = 0;
  for (int i = 0; pk && keys[i]; i++) n_src += present(pk, keys[i]);
  if (n_src > 1)
    return fail(err, "params.packing",
                "give one of \"prepare\", \"id\" or \"file\", not several");
  if (pk && n_src == 0)
    return fail(err, "params.packing", "give one of \"prepare\", \"id\" or \"file\"");
  const json_t *id = pk ? json_object_get(pk, "id") : NULL;
  const json_t *file = pk ? json_object_get(pk, "file") : NULL;
  const json_t *prep = pk ? json_object_get(pk, "prepare") : NULL;
  if (json_is_null(id)) id = NULL;
  if (json_is_null(file)) file = NULL;
  if (json_is_null(prep)) prep = NULL;
  if (top_prepare && (prep || id || file))
    return fail(err, "params.prepare",
                prep ? "give the preparation once: params.prepare or "
                       "params.packing.prepare"
                     : "not used when params.packing names a packing");
  if (id) {
    if (!json_is_string(id) || !valid_id(json_string_value(id)))
      return fail(err, "params.packing.id",
                  "must be a packing id (1-127 characters of A-Z a-z 0-9 . _ -)");
    s->packing = CR_SWEEP_PACKING_ID;
    snprintf(s->packing_id, sizeof s->packing_id, "%s", json_string_value(id));
    return 0;
  }
  if (file) {
    if (!opts || !opts->allow_paths)
      return fail(err, "params.packing.file",
                  "server paths are not accepted; upload the packing (POST "
                  "/v1/packings) and name it with params.packing.id");
    if (!json_is_string(file) || !json_string_value(file)[0])
      return fail(err, "params.packing.file", "must be a file name");
    const char *f = json_string_value(file);
    int w = (f[0] == '/' || !opts->base_dir || !opts->base_dir[0])
                ? snprintf(s->packing_path, sizeof s->packing_path, "%s", f)
                : snprintf(s->packing_path, sizeof s->packing_path, "%s/%s",
                           opts->base_dir, f);
    if (w < 0 || (size_t)w >= sizeof s->packing_path)
      return fail(err, "params.packing.file", "path too long");
    /* The canonical form names the resolved path, so that run() needs no
    ** base directory. */
    snprintf(s->packing_file, sizeof s->packing_file, "%s", s->packing_path);
    s->packing = CR_SWEEP_PACKING_FILE;
    return 0;
  }
  s->packing = CR_SWEEP_PACKING_PREPARE;
  return read_prepare(prep ? prep : top_prepare,
                      prep ? "params.packing.prepare" : "params.prepare",
                      s->seed, &s->prepare, err);
}

/* ------------------------------------------------------------- the runs */

/* Sampling and binning, with the rules of the dem kind's measurement block
** (engine/dem/angle/dem_spec.h) where the names are the same. */
static int read_measure(const json_t *params, cr_sweep_spec *s, cr_error *err) {
  static const char *const weightings[] = {"volume", "centre", NULL};
  int has_n = present(params, "samples"), has_every = present(params, "sample_every");
  if (has_n && has_every)
    return fail(err, "params.sample_every", "give either samples or sample_every, not both");
  s->samples_by_interval = has_every;
  if (has_every &&
      integer_in(params, "params", "sample_every", 0, 1, 1000000000000LL,
                 &s->sample_every, err) < 0)
    return -1;
  if (!has_every && integer_in(params, "params", "samples", DEFAULT_SAMPLES, 2,
                               1000000, &s->samples, err) < 0)
    return -1;
  if (integer_in(params, "params", "blocks", DEFAULT_BLOCKS, 2, 1000, &s->blocks, err) < 0)
    return -1;
  if (!has_every && s->blocks > s->samples)
    return fail(err, "params.blocks", "%lld blocks need at least as many samples "
                "(params.samples is %lld)", s->blocks, s->samples);
  return cr_spec_enum(params, "params", "bin_weighting", 0, "volume", weightings,
                      &s->bin_weighting, err) ||
                 cr_spec_bool(params, "params", "stress_kinetic", 0, 1,
                              &s->stress_kinetic, err) ||
                 number_in(params, "params", "min_grains_per_bin", 1.0, 0, 0, 1e6,
                           0, &s->min_grains_per_bin, err)
             ? -1
             : 0;
}

static int read_runs(const json_t *params, const cr_sweep_limits *lim,
                     cr_sweep_spec *s, cr_error *err) {
  if (!present(params, "theta_deg"))
    return fail(err, "params.theta_deg", "is required");
  if (number_list(params, "params", "theta_deg", (size_t)lim->max_angle_runs, 0,
                  &s->theta_deg, &s->n_theta, err) < 0)
    return -1;
  if (list_rules(s->theta_deg, s->n_theta, "params", "theta_deg", 0,
                 THETA_MAX_DEG, 1, err) < 0)
    return -1;
  if (number_list(params, "params", "perturbation_m", MAX_PERTURBATIONS, 0,
                  &s->perturbation_m, &s->n_perturbation, err) < 0)
    return -1;
  if (list_rules(s->perturbation_m, s->n_perturbation, "params",
                 "perturbation_m", 0, 1.0, 0, err) < 0)
    return -1;
  if (s->n_theta * s->n_perturbation > (size_t)lim->max_angle_runs)
    return fail(err, "params.perturbation_m",
                "%zu angles x %zu amplitudes = %zu runs; this server allows at "
                "most %d per sweep", s->n_theta, s->n_perturbation,
                s->n_theta * s->n_perturbation, lim->max_angle_runs);
  if (integer_in(params, "params", "perturbation_every", 1, 1, 1000000000LL,
                 &s->perturbation_every, err) < 0)
    return -1;
  int r = read_span(params, "params", "run_s", "run_steps", &s->run, err);
  if (r < 0) return -1;
  if (r == 0) return fail(err, "params.run_s", "is required (or give run_steps)");
  r = read_span(params, "params", "average_last_s", "average_last_steps",
                &s->average, err);
  if (r < 0) return -1;
  if (r == 0) { /* default: the second half of the run */
    s->average = s->run;
    s->average.seconds /= 2;
    s->average.steps = s->run.steps > 1 ? s->run.steps / 2 : 1;
  }
  if (s->run.in_steps == s->average.in_steps) {
    int longer = s->run.in_steps ? s->average.steps > s->run.steps
                                 : s->average.seconds > s->run.seconds;
    if (longer)
      return fail(err, s->average.in_steps ? "params.average_last_steps"
                                           : "params.average_last_s",
                  "the averaging window (%.6g) is longer than the run (%.6g)",
                  s->average.in_steps ? (double)s->average.steps : s->average.seconds,
                  s->run.in_steps ? (double)s->run.steps : s->run.seconds);
  }
  if (read_measure(params, s, err) < 0) return -1;
  int has_bins = present(params, "bins"), has_width = present(params, "bin_width_d");
  if (has_bins && has_width)
    return fail(err, "params.bin_width_d", "give either bins or bin_width_d, not both");
  s->bins_by_width = has_width;
  if (has_width)
    return number_in(params, "params", "bin_width_d", 0, 0, 1, 100, 0,
                     &s->bin_width_d, err);
  return integer_in(params, "params", "bins", DEFAULT_BINS, 1, 10000, &s->bins,
                    err);
}

static int read_analysis(const json_t *params, cr_sweep_spec *s, cr_error *err) {
  const json_t *a;
  cr_dem_analysis_spec_default(&s->analysis);
  if (cr_spec_object(params, "params", "analysis", 0, &a, err) < 0) return -1;
  return a ? cr_dem_spec_read_analysis(a, "params.analysis", &s->analysis, err)
           : 0;
}

/* side_walls: the dem kind's reader (rough allowed: the preparation builds
** them); the rules on the box are in check_side_walls. */
static int read_side_walls(const json_t *params, cr_sweep_spec *s, cr_error *err) {
  return cr_dem_spec_read_side_walls(params, 1, &s->side_walls, err);
}

static int read_execution(const json_t *params, const cr_sweep_limits *lim,
                          cr_sweep_spec *s, cr_error *err) {
  int engine;
  if (cr_spec_enum(params, "params", "engine", 0, "native", engine_names,
                   &engine, err) < 0)
    return -1;
  s->engine = (cr_sweep_engine)engine;
  if (integer_in(params, "params", "threads_per_angle", 1, 1,
                 lim->max_threads_per_angle, &s->threads_per_angle, err) < 0)
    return -1;
  if (cr_spec_integer(params, "params", "mpi_ranks", 0, 1, &s->mpi_ranks, err) < 0)
    return -1;
  if (s->mpi_ranks < 1)
    return fail(err, "params.mpi_ranks", "must be >= 1, got %lld", s->mpi_ranks);
  if (s->engine == CR_SWEEP_ENGINE_NATIVE && s->mpi_ranks > 1)
    return fail(err, "params.mpi_ranks",
                "only used with \"engine\": \"lammps\" (the native engine "
                "uses threads_per_angle)");
  if (s->engine == CR_SWEEP_ENGINE_LAMMPS &&
      s->contact.damping != DEM_DAMPING_TSUJI)
    return fail(err, "params.contact.damping",
                "engine \"lammps\" runs LAMMPS 29 Sep 2021, which has no "
                "\"coeff_restitution\" damping; set \"damping\": \"tsuji\" "
                "(its restitution 0.01 rebounds with e ~ 0.125; use tsuji with "
                "the native engine too to compare)");
  if (present(params, "checkpoint_interval_s"))
    return number_in(params, "params", "checkpoint_interval_s", 0, 1, 0, 1e6, 0,
                     &s->checkpoint_interval_s, err);
  s->checkpoint_interval_s = 0;
  return 0;
}

/* velocity_window: the dem kind's reader; "since_tilt" needs every grain
** from the tilt on, and the LAMMPS backend dumps frames only over the
** averaging window, so it is refused there rather than failing later. */
static int read_velocity_window(const json_t *params, cr_sweep_spec *s,
                                cr_error *err) {
  if (cr_dem_spec_read_velocity_window(params, "params", &s->velocity_window,
                                       err) < 0)
    return -1;
  if (s->engine == CR_SWEEP_ENGINE_LAMMPS &&
      s->velocity_window == CR_DEM_VELOCITY_SINCE_TILT)
    return fail(err, "params.velocity_window",
                "\"since_tilt\" is not available with \"engine\": \"lammps\" "
                "(its dumps cover only the averaging window); use the native "
                "engine or \"average_last\"");
  return 0;
}

/* perturbation_fraction and perturbation_interval_s (the engine's rules,
** dem.h).  After read_execution: the LAMMPS backend kicks a whole group
** (displace_atoms), so it cannot kick a share chosen per kick. */
static int read_sparse_perturbation(const json_t *params, cr_sweep_spec *s,
                                    cr_error *err) {
  if (present(params, "perturbation_interval_s") &&
      present(params, "perturbation_every"))
    return fail(err, "params.perturbation_interval_s",
                "give either perturbation_interval_s or perturbation_every, "
                "not both");
  if (number_in(params, "params", "perturbation_fraction", 1.0, 0, 1, 1, 0,
                &s->perturbation_fraction, err) < 0)
    return -1;
  s->perturbation_interval_s = 0;
  if (present(params, "perturbation_interval_s") &&
      number_in(params, "params", "perturbation_interval_s", 0, 0, 1, 1e7, 0,
                &s->perturbation_interval_s, err) < 0)
    return -1;
  if (s->engine == CR_SWEEP_ENGINE_LAMMPS && s->perturbation_fraction < 1)
    return fail(err, "params.perturbation_fraction",
                "engine \"lammps\" displaces every mobile grain at a kick "
                "(displace_atoms on a group); a fraction below 1 needs "
                "\"engine\": \"native\"");
  return 0;
}

/* The interval in steps at the resolved dt (dem_perturbation_interval_steps:
** nearest, halves up; shorter than dt is refused). */
static int derive_sparse_perturbation(cr_sweep_spec *s, double dt,
                                      cr_error *err) {
  s->perturbation_interval_steps = 0;
  if (s->perturbation_interval_s <= 0) return 0;
  long steps;
  if (dem_perturbation_interval_steps(s->perturbation_interval_s, dt, &steps,
                                      err))
    return -1;
  s->perturbation_interval_steps = steps;
  return 0;
}

/* Written only when not at their defaults, so that the canonical params
** (and hash) of a spec without them are unchanged; an interval replaces
** perturbation_every. */
static void sparse_perturbation_json(json_t *o, const cr_sweep_spec *s,
                                     int *ok) {
  if (s->perturbation_fraction != 1.0)
    cr_json_set(o, "perturbation_fraction",
                json_real(s->perturbation_fraction), ok);
  if (s->perturbation_interval_s > 0) {
    if (json_object_del(o, "perturbation_every")) *ok = 0;
    cr_json_set(o, "perturbation_interval_s",
                json_real(s->perturbation_interval_s), ok);
  }
}

/* ------------------------------------------------------------- tilt */

static const char *const tilt_mode_names[] = {"sudden", "ramp", NULL};
/* in cr_sweep_chain order after NONE */
static const char *const chain_names[] = {"up", "down", NULL};

/* A chain runs theta_deg in the order given, which must be its direction. */
static int chain_order(const cr_sweep_spec *s, cr_error *err) {
  int up = s->tilt.chain == CR_SWEEP_CHAIN_UP;
  if (s->n_theta < 2)
    return fail(err, "params.tilt.chain",
                "a chain needs at least two angles in params.theta_deg, got %zu",
                s->n_theta);
  for (size_t i = 1; i < s->n_theta; i++)
    if (up ? !(s->theta_deg[i] > s->theta_deg[i - 1])
           : !(s->theta_deg[i] < s->theta_deg[i - 1])) {
      char item[CR_PATH_MAX];
      cr_path_index(item, "params.theta_deg", i);
      return fail(err, item, "a chain \"%s\" runs the angles in the order given: "
                  "list them %s (%.6g after %.6g)", chain_names[s->tilt.chain - 1],
                  up ? "ascending" : "descending", s->theta_deg[i], s->theta_deg[i - 1]);
    }
  return 0;
}

/* params.tilt; needs the theta list and the engine (read_runs,
** read_execution). */
static int read_tilt(const json_t *params, cr_sweep_spec *s, cr_error *err) {
  static const char *const keys[] = {"mode", "rate_deg_per_s", "chain", NULL};
  const char *path = "params.tilt";
  const json_t *t;
  memset(&s->tilt, 0, sizeof s->tilt);
  if (cr_spec_object(params, "params", "tilt", 0, &t, err) < 0) return -1;
  if (!t) return 0;
  if (cr_spec_no_unknown_keys(t, path, keys, err) < 0) return -1;
  int mode;
  if (cr_spec_enum(t, path, "mode", 0, "sudden", tilt_mode_names, &mode, err) < 0)
    return -1;
  s->tilt.mode = (cr_sweep_tilt_mode)mode;
  int has_rate = present(t, "rate_deg_per_s");
  if (s->tilt.mode == CR_SWEEP_TILT_RAMP && !has_rate)
    return fail(err, "params.tilt.rate_deg_per_s", "is required with \"mode\": \"ramp\"");
  if (s->tilt.mode != CR_SWEEP_TILT_RAMP && has_rate)
    return fail(err, "params.tilt.rate_deg_per_s", "only used with \"mode\": \"ramp\"");
  if (has_rate && number_in(t, path, "rate_deg_per_s", 0, 0, 1, 1e9, 0,
                            &s->tilt.rate_deg_per_s, err) < 0)
    return -1;
  if (present(t, "chain")) {
    int chain;
    if (cr_spec_enum(t, path, "chain", 1, NULL, chain_names, &chain, err) < 0) return -1;
    s->tilt.chain = (cr_sweep_chain)(chain + 1);
    if (chain_order(s, err) < 0) return -1;
  }
  int history = s->tilt.mode != CR_SWEEP_TILT_SUDDEN || s->tilt.chain != CR_SWEEP_CHAIN_NONE;
  if (history && s->engine == CR_SWEEP_ENGINE_LAMMPS)
    return fail(err, "params.tilt",
                "engine \"lammps\" tilts each angle suddenly from the packing's "
                "data file (which holds no contact history); a ramp or a chain "
                "needs \"engine\": \"native\"");
  return 0;
}

size_t cr_sweep_spec_prev_run(const cr_sweep_spec *s, size_t k) {
  if (s->tilt.chain == CR_SWEEP_CHAIN_NONE || k < s->n_perturbation) return (size_t)-1;
  return k - s->n_perturbation; /* the same amplitude, the previous theta */
}

double cr_sweep_spec_start_theta(const cr_sweep_spec *s, size_t k) {
  size_t prev = cr_sweep_spec_prev_run(s, k);
  return prev == (size_t)-1 ? 0.0 : s->theta_deg[prev / s->n_perturbation];
}

long long cr_sweep_spec_ramp_steps(const cr_sweep_spec *s, size_t k) {
  if (s->tilt.mode != CR_SWEEP_TILT_RAMP || !(s->d.timestep_s > 0)) return 0;
  double dtheta = fabs(s->theta_deg[k / s->n_perturbation] - cr_sweep_spec_start_theta(s, k));
  return llround(dtheta / (s->tilt.rate_deg_per_s * s->d.timestep_s));
}

/* The ramp is part of each run; the averaging window must start after it. */
static int check_ramps(const cr_sweep_spec *s, cr_error *err) {
  long long before_window = s->d.run_steps - s->d.average_steps;
  for (size_t k = 0; k < cr_sweep_spec_runs(s); k++) {
    long long n = cr_sweep_spec_ramp_steps(s, k);
    if (n > before_window)
      return fail(err, "params.tilt.rate_deg_per_s",
                  "the ramp from %.6g to %.6g deg at %.6g deg/s takes %lld steps "
                  "(%.6g s), more than the %lld steps before the averaging window; "
                  "tilt faster, run longer or average over less",
                  cr_sweep_spec_start_theta(s, k), s->theta_deg[k / s->n_perturbation],
                  s->tilt.rate_deg_per_s, n, (double)n * s->d.timestep_s, before_window);
  }
  return 0;
}

/* Written only when not the default (sudden, no chain), so that the
** canonical params and hashes of sweeps without it stay as they were. */
static void tilt_json(json_t *o, const cr_sweep_spec *s, int *ok) {
  if (s->tilt.mode == CR_SWEEP_TILT_SUDDEN && s->tilt.chain == CR_SWEEP_CHAIN_NONE) return;
  json_t *t = json_object();
  if (!t) *ok = 0;
  cr_json_set(t, "mode", json_string(tilt_mode_names[s->tilt.mode]), ok);
  if (s->tilt.mode == CR_SWEEP_TILT_RAMP)
    cr_json_set(t, "rate_deg_per_s", json_real(s->tilt.rate_deg_per_s), ok);
  if (s->tilt.chain != CR_SWEEP_CHAIN_NONE)
    cr_json_set(t, "chain", json_string(chain_names[s->tilt.chain - 1]), ok);
  cr_json_set(o, "tilt", t, ok);
}

/* ------------------------------------------------------------- entry */

static const char *const top_keys[] = {
    "grains", "box", "contact", "floor_wall", "gravity_m_s2", "timestep_s",
    "timestep_fraction", "skin_m", "skin_d", "packing", "prepare", "theta_deg",
    "run_s", "run_steps", "average_last_s", "average_last_steps", "samples",
    "sample_every", "blocks", "bins", "bin_width_d", "bin_weighting",
    "stress_kinetic", "min_grains_per_bin", "perturbation_m",
    "perturbation_every", "seed", "engine", "threads_per_angle", "mpi_ranks",
    "checkpoint_interval_s", "analysis", "velocity_window", "perturbation_fraction",
    "perturbation_interval_s", "side_walls", "tilt", NULL};

int cr_sweep_spec_read(const json_t *params, const cr_spec_opts *opts,
                       const cr_sweep_limits *limits, cr_sweep_spec *s,
                       cr_error *err) {
  memset(s, 0, sizeof *s);
  if (cr_spec_is_object(params, "params", err) < 0 ||
      cr_spec_no_unknown_keys(params, "params", top_keys, err) < 0)
    return -1;
  int rc = -1;
  if (integer_in(params, "params", "seed", 1, 0, 1LL << 53, &s->seed, err) == 0 &&
      read_packing(params, opts, s, err) == 0) {
    int prepared = s->packing == CR_SWEEP_PACKING_PREPARE;
    if (!prepared && present(params, "grains"))
      fail(err, "params.grains",
           "not used when params.packing names a packing (the packing fixes "
           "the grains)");
    else if (!prepared && present(params, "box"))
      fail(err, "params.box",
           "not used when params.packing names a packing (the packing fixes "
           "the box)");
    else if ((!prepared || (read_grains(params, s, err) == 0 &&
                            read_box(params, s, err) == 0)) &&
             read_contact(params, s, err) == 0 &&
             cr_spec_bool(params, "params", "floor_wall", 0, 1, &s->floor_wall, err) == 0 &&
             number_in(params, "params", "gravity_m_s2", DEFAULT_GRAVITY, 0, 1,
                       1000, 0, &s->gravity_m_s2, err) == 0 &&
             read_timestep(params, s, err) == 0 && read_skin(params, s, err) == 0 &&
             read_runs(params, limits, s, err) == 0 &&
             read_analysis(params, s, err) == 0 &&
             read_side_walls(params, s, err) == 0 &&
             read_execution(params, limits, s, err) == 0 &&
             read_velocity_window(params, s, err) == 0 &&
             read_sparse_perturbation(params, s, err) == 0 &&
             read_tilt(params, s, err) == 0)
      rc = 0;
  }
  if (rc < 0) cr_sweep_spec_free(s);
  return rc;
}

void cr_sweep_spec_free(cr_sweep_spec *s) {
  free(s->theta_deg);
  free(s->perturbation_m);
  s->theta_deg = s->perturbation_m = NULL;
  s->n_theta = s->n_perturbation = 0;
}

/* ------------------------------------------------------------- derive */

double cr_sweep_rayleigh_time_s(double radius_m, double density_kg_m3,
                                 double E_Pa, double poisson) {
  return dem_rayleigh_time_s(radius_m, density_kg_m3, E_Pa, poisson);
}

double cr_sweep_mean_grain_volume_m3(double d_min_m, double d_max_m) {
  if (d_max_m - d_min_m < 1e-12 * d_max_m) return M_PI / 6.0 * pow(d_min_m, 3);
  /* <d^3> of a uniform distribution: (b^4 - a^4) / (4 (b - a)) */
  double d3 = (pow(d_max_m, 4) - pow(d_min_m, 4)) / (4.0 * (d_max_m - d_min_m));
  return M_PI / 6.0 * d3;
}

static long long planned_count(const cr_sweep_spec *s) {
  if (!s->grains_by_depth) return s->grain_count;
  double d_mean = 0.5 * (s->d_min_m + s->d_max_m);
  return (long long)cr_dem_prepare_grains_for_depth(
      s->layer_depth_d, s->d_min_m, s->d_max_m, s->L_x_d * d_mean,
      s->L_y_d * d_mean, s->layer_packing_fraction);
}

void cr_sweep_spec_planned_geometry(const cr_sweep_spec *s, cr_sweep_geometry *g) {
  memset(g, 0, sizeof *g);
  g->d_min_m = s->d_min_m;
  g->d_max_m = s->d_max_m;
  g->d_mean_m = 0.5 * (s->d_min_m + s->d_max_m);
  g->density_kg_m3 = s->density_kg_m3;
  g->n_grains = g->n_mobile = planned_count(s);
  g->L_x_m = s->L_x_d * g->d_mean_m;
  g->L_y_m = s->L_y_d * g->d_mean_m;
  g->side_walls = s->side_walls.type; /* the preparation builds them */
}

/* Steps of a span at time step dt; field names the span's key. */
static int span_steps(const cr_sweep_span *sp, double dt, const char *field,
                      long long *out, cr_error *err) {
  if (sp->in_steps) { *out = sp->steps; return 0; }
  double n = sp->seconds / dt;
  if (n < 1)
    return fail(err, field, "%.6g s is shorter than one time step (%.6g s)",
                sp->seconds, dt);
  if (n > 1e15) return fail(err, field, "%.6g s is more than 1e15 steps", sp->seconds);
  *out = llround(n);
  return 0;
}

static int check_fit(const cr_sweep_spec *s, const cr_sweep_geometry *g,
                     cr_error *err) {
  if (s->packing != CR_SWEEP_PACKING_PREPARE || s->L_z_d <= 0) return 0;
  const char *field = s->grains_by_depth ? "params.grains.layer_depth_d"
                                         : "params.grains.count";
  double area = g->L_x_m * g->L_y_m;
  double room = s->prepare.insert_packing_fraction * area * s->L_z_d * g->d_mean_m /
                cr_sweep_mean_grain_volume_m3(g->d_min_m, g->d_max_m);
  if ((double)g->n_grains > room)
    return fail(err, field,
                "%lld grains do not fit: a box %.6g x %.6g x %.6g d_mean holds at "
                "most %.0f at the insertion packing fraction %.3g; raise "
                "params.box.L_z_d or use fewer grains", g->n_grains, s->L_x_d,
                s->L_y_d, s->L_z_d, floor(room), s->prepare.insert_packing_fraction);
  return 0;
}

/* The neighbour search's cells (the engine's rule, dem_cells_across):
** two across x and a periodic y, every periodic image pair distinct; one
** between side walls. */
static int check_box(const cr_sweep_spec *s, const cr_sweep_geometry *g,
                     double skin_m, cr_error *err) {
  double cut = dem_neighbour_cutoff_m(0.5 * g->d_max_m, skin_m);
  int y_cells = s->side_walls.type == DEM_WALLS_NONE ? 2 : 1;
  const char *fx = s->packing == CR_SWEEP_PACKING_PREPARE ? "params.box.L_x_d"
                                                          : "params.packing";
  const char *fy = s->packing == CR_SWEEP_PACKING_PREPARE ? "params.box.L_y_d"
                                                          : "params.packing";
  if (dem_cells_across(g->L_x_m, cut) < 2)
    return fail(err, fx, "the box is %.6g m long in x; it must be at least "
                "2 (d_max + skin) = %.6g m", g->L_x_m, 2 * cut);
  if (dem_cells_across(g->L_y_m, cut) < y_cells)
    return fail(err, fy, "the box is %.6g m wide in y; it must be at least "
                "%s = %.6g m", g->L_y_m, y_cells == 2 ? "2 (d_max + skin)" : "d_max + skin",
                y_cells * cut);
  return 0;
}

/* Side walls need a box 3 d_max wide (the engine's rule,
** dem_params_check_box), and a packing built for the same walls: grains
** of a periodic packing straddle y = 0 and would overlap a plane, and one
** built between walls would be cut at its edges in a periodic run. */
static int check_side_walls(const cr_sweep_spec *s, const cr_sweep_geometry *g,
                            cr_error *err) {
  const cr_dem_side_walls_spec *w = &s->side_walls;
  static const char *const words[] = {"periodic in y", "for flat side walls",
                                       "for rough side walls"};
  if (g->side_walls != w->type)
    return fail(err, "params.side_walls",
                "the packing was built %s, but the spec asks %s; use a packing "
                "prepared with the same side_walls", words[g->side_walls],
                w->type == DEM_WALLS_NONE ? "for y periodic (no side_walls)"
                                          : words[w->type]);
  if (w->type == DEM_WALLS_NONE) return 0;
  dem_params p;
  dem_params_default(&p);
  cr_dem_side_walls_planes(w, &p.side_walls);
  double lo[3] = {0, 0, 0}, hi[3] = {g->L_x_m, g->L_y_m, 0};
  if (dem_params_check_box(&p, lo, hi, 0.5 * g->d_max_m, err)) return -1;
  /* rough walls: room for three grains between the two frozen layers */
  double free_y = g->L_y_m - 2 * w->thickness_d * g->d_mean_m;
  if (w->type == DEM_WALLS_ROUGH && s->packing == CR_SWEEP_PACKING_PREPARE &&
      free_y < 3 * g->d_max_m)
    return fail(err, "params.side_walls.thickness_d",
                "two wall layers %.6g d_mean thick leave %.6g m of the %.6g m "
                "box for mobile grains, less than 3 d_max = %.6g m",
                w->thickness_d, free_y, g->L_y_m, 3 * g->d_max_m);
  return 0;
}

/* A loaded packing at the time step, by the engine start's rules on the
** same grains: the speeds (dem_packing_check_step) and the Rayleigh time
** of the grain dem_timestep_resolve takes (a mobile grain lighter than the
** smallest one may have a shorter one).  Refused here, so that an accepted
** sweep never fails on them; named on the time step when the spec gives
** one, else on the packing. */
static int check_packing_step(const cr_sweep_spec *s, const cr_sweep_geometry *g,
                              double dt_s, cr_error *err) {
  if (!g->has_step_figures) return 0;
  const char *field = !s->timestep_auto ? "params.timestep_s"
                      : s->packing == CR_SWEEP_PACKING_ID ? "params.packing.id"
                                                         : "params.packing.file";
  double tr = dem_packing_rayleigh_time_s(&g->step, s->contact.E_Pa, s->contact.poisson);
  if (dt_s > tr)
    return fail(err, field,
                "a time step of %.6g s is above the Rayleigh time %.6g s of the "
                "packing's grain of radius %.6g m and density %.6g kg/m^3 (the "
                "shortest of its mobile grains)", dt_s, tr, g->step.rayleigh_r_m,
                g->step.rayleigh_density_kg_m3);
  return dem_packing_check_step(&g->step, dt_s, field, err) ? -1 : 0;
}

/* The engine's own checker (dem_params_check, which every engine start
** runs) on the parameters each run will be given: whatever it refuses is
** refused here, not when a worker starts the run. */
static int check_engine_params(const cr_sweep_spec *s, cr_error *err) {
  for (size_t k = 0; k < cr_sweep_spec_runs(s); k++) {
    cr_dem_angle_spec a;
    cr_sweep_angle_spec_of(s, k, &a);
    if (dem_params_check(&a.sim, err)) return -1;
  }
  return 0;
}

/* The server's limits on grains, cost and MPI ranks, after the rules of
** the spec itself.  The cost comes before the ranks: a sweep this server
** cannot afford (the paper-fig2 preset on a small machine) is refused for
** what it costs, not for the ranks it asks of a cluster. */
static int check_cost(const cr_sweep_spec *s, cr_sweep_derived *d,
                      const cr_sweep_limits *lim, cr_error *err) {
  double runs = (double)cr_sweep_spec_runs(s);
  double steps = (double)d->settle_steps + runs * (double)d->run_steps;
  d->grain_steps = (double)d->geo.n_grains * steps;
  if (d->geo.n_grains > lim->max_grains)
    return fail(err, s->packing == CR_SWEEP_PACKING_PREPARE
                         ? (s->grains_by_depth ? "params.grains.layer_depth_d"
                                               : "params.grains.count")
                         : "params.packing",
                "%lld grains; this server allows at most %lld",
                d->geo.n_grains, lim->max_grains);
  if (d->grain_steps > lim->max_grain_steps)
    return fail(err, "params",
                "estimated cost %lld grains x %.4g steps (%lld preparation + "
                "%.0f runs x %lld) = %.4g grain-steps exceeds this server's "
                "limit of %.4g grain-steps; use fewer grains, angles, "
                "amplitudes or a shorter run", d->geo.n_grains, steps,
                d->settle_steps, runs, d->run_steps, d->grain_steps,
                lim->max_grain_steps);
  if (s->mpi_ranks > lim->max_mpi_ranks)
    return fail(err, "params.mpi_ranks",
                "%lld MPI ranks requested; this server allows at most %d",
                s->mpi_ranks, lim->max_mpi_ranks);
  return 0;
}

int cr_sweep_spec_derive(cr_sweep_spec *s, const cr_sweep_geometry *geo,
                         const cr_sweep_limits *lim, cr_error *err) {
  cr_sweep_derived *d = &s->d;
  memset(d, 0, sizeof *d);
  d->geo = *geo;
  d->rayleigh_time_s = cr_sweep_rayleigh_time_s(0.5 * geo->d_min_m,
                                                geo->density_kg_m3,
                                                s->contact.E_Pa,
                                                s->contact.poisson);
  d->timestep_s = s->timestep_auto ? s->timestep_fraction * d->rayleigh_time_s
                                   : s->timestep_s;
  if (d->timestep_s > d->rayleigh_time_s)
    return fail(err, "params.timestep_s",
                "%.6g s is above the Rayleigh time %.6g s of the smallest grain "
                "(use \"auto\" or at most ~0.1 of it)", d->timestep_s,
                d->rayleigh_time_s);
  if (check_packing_step(s, geo, d->timestep_s, err) < 0) return -1;
  d->skin_m = s->skin_in_m ? s->skin : s->skin * geo->d_mean_m;
  if (check_box(s, geo, d->skin_m, err) < 0) return -1;
  if (check_side_walls(s, geo, err) < 0) return -1;
  if (span_steps(&s->run, d->timestep_s, "params.run_s", &d->run_steps, err) < 0)
    return -1;
  const char *avg_field = s->average.in_steps ? "params.average_last_steps"
                                              : "params.average_last_s";
  if (span_steps(&s->average, d->timestep_s, avg_field, &d->average_steps, err) < 0)
    return -1;
  if (d->average_steps > d->run_steps)
    return fail(err, avg_field,
                "the averaging window (%lld steps) is longer than the run (%lld "
                "steps)", d->average_steps, d->run_steps);
  if (s->samples_by_interval) {
    if (s->sample_every > d->average_steps)
      return fail(err, "params.sample_every",
                  "%lld steps between samples is longer than the averaging "
                  "window (%lld steps)", s->sample_every, d->average_steps);
    if (d->average_steps / s->sample_every < s->blocks)
      return fail(err, "params.blocks",
                  "%lld blocks need at least as many samples; the window holds "
                  "%lld", s->blocks, d->average_steps / s->sample_every);
    d->sample_every_steps = s->sample_every;
  } else {
    if (s->samples > d->average_steps)
      return fail(err, "params.samples",
                  "%lld samples do not fit in an averaging window of %lld steps",
                  s->samples, d->average_steps);
    d->sample_every_steps = d->average_steps / s->samples;
  }
  if (s->packing == CR_SWEEP_PACKING_PREPARE &&
      span_steps(&s->prepare.settle, d->timestep_s,
                 s->prepare.settle.in_steps ? "params.prepare.settle_steps"
                                            : "params.prepare.settle_s",
                 &d->settle_steps, err) < 0)
    return -1;
  d->bin_width_m = s->bins_by_width ? s->bin_width_d * geo->d_mean_m : 0;
  if (derive_sparse_perturbation(s, d->timestep_s, err) < 0) return -1;
  for (size_t i = 0; i < s->n_perturbation; i++) {
    char item[CR_PATH_MAX];
    cr_path_index(item, "params.perturbation_m", i);
    if (s->perturbation_m[i] > 0.1 * geo->d_min_m)
      return fail(err, item, "%.6g m is more than a tenth of the smallest "
                  "diameter (%.6g m); the paper uses 0.005 d_mean",
                  s->perturbation_m[i], geo->d_min_m);
  }
  if (check_fit(s, geo, err) < 0) return -1;
  if (check_ramps(s, err) < 0) return -1;
  if (check_engine_params(s, err) < 0) return -1;
  return check_cost(s, d, lim, err);
}

size_t cr_sweep_spec_runs(const cr_sweep_spec *s) {
  return s->n_theta * s->n_perturbation;
}

void cr_sweep_spec_run_pair(const cr_sweep_spec *s, size_t k, double *theta,
                            double *amp) {
  *theta = s->theta_deg[k / s->n_perturbation];
  *amp = s->perturbation_m[k % s->n_perturbation];
}

/* ------------------------------------------------------------- canonical */

/* Every builder below clears *ok on a failed step (json_build.h), so the
** canonical params are whole or NULL, never an object with a member
** silently missing (its hash would name another spec). */
static void span_json(json_t *obj, const char *key_s, const char *key_steps,
                      const cr_sweep_span *sp, int *ok) {
  if (sp->in_steps)
    cr_json_set(obj, key_steps, json_integer(sp->steps), ok);
  else
    cr_json_set(obj, key_s, json_real(sp->seconds), ok);
}

static json_t *array_json(const double *v, size_t n) {
  json_t *a = json_array();
  int ok = a != NULL;
  for (size_t i = 0; ok && i < n; i++) cr_json_append(a, json_real(v[i]), &ok);
  return cr_json_done(a, ok);
}

static json_t *packing_json(const cr_sweep_spec *s) {
  if (s->packing == CR_SWEEP_PACKING_ID)
    return json_pack("{s:s}", "id", s->packing_id);
  if (s->packing == CR_SWEEP_PACKING_FILE)
    return json_pack("{s:s}", "file", s->packing_file);
  const cr_sweep_prepare *p = &s->prepare;
  json_t *prep = json_pack("{s:f,s:f,s:f,s:I}", "insert_packing_fraction",
                           p->insert_packing_fraction, "ke_ratio", p->ke_ratio,
                           "base_height_d", p->base_height_d, "seed",
                           (json_int_t)p->seed);
  int ok = prep != NULL;
  if (ok) span_json(prep, "settle_s", "settle_steps", &p->settle, &ok);
  prep = cr_json_done(prep, ok);
  return prep ? json_pack("{s:o}", "prepare", prep) : NULL;
}

/* grains and box: only for a packing this sweep prepares. */
static void geometry_json(json_t *o, const cr_sweep_spec *s, int *ok) {
  json_t *g = json_pack("{s:[f,f],s:f,s:f}", "diameter_m", s->d_min_m,
                        s->d_max_m, "density_kg_m3", s->density_kg_m3,
                        "layer_packing_fraction", s->layer_packing_fraction);
  if (s->grains_by_depth)
    cr_json_set(g, "layer_depth_d", json_real(s->layer_depth_d), ok);
  else
    cr_json_set(g, "count", json_integer(s->grain_count), ok);
  cr_json_set(o, "grains", g, ok);
  json_t *b = json_pack("{s:f,s:f}", "L_x_d", s->L_x_d, "L_y_d", s->L_y_d);
  if (s->L_z_d > 0) cr_json_set(b, "L_z_d", json_real(s->L_z_d), ok);
  cr_json_set(o, "box", b, ok);
}

json_t *cr_sweep_spec_to_json(const cr_sweep_spec *s) {
  json_t *o = json_object();
  int ok = o != NULL;
  if (!ok) return NULL;
  if (s->packing == CR_SWEEP_PACKING_PREPARE) geometry_json(o, s, &ok);
  cr_json_set(o, "contact", dem_contact_to_json(&s->contact), &ok);
  cr_json_set(o, "floor_wall", json_boolean(s->floor_wall), &ok);
  cr_json_set(o, "gravity_m_s2", json_real(s->gravity_m_s2), &ok);
  if (s->timestep_auto) {
    cr_json_set(o, "timestep_s", json_string("auto"), &ok);
    cr_json_set(o, "timestep_fraction", json_real(s->timestep_fraction), &ok);
  } else {
    cr_json_set(o, "timestep_s", json_real(s->timestep_s), &ok);
  }
  cr_json_set(o, s->skin_in_m ? "skin_m" : "skin_d", json_real(s->skin), &ok);
  cr_json_set(o, "packing", packing_json(s), &ok);
  cr_json_set(o, "theta_deg", array_json(s->theta_deg, s->n_theta), &ok);
  span_json(o, "run_s", "run_steps", &s->run, &ok);
  span_json(o, "average_last_s", "average_last_steps", &s->average, &ok);
  if (s->samples_by_interval)
    cr_json_set(o, "sample_every", json_integer(s->sample_every), &ok);
  else
    cr_json_set(o, "samples", json_integer(s->samples), &ok);
  cr_json_set(o, "blocks", json_integer(s->blocks), &ok);
  cr_json_set(o, "bin_weighting", json_string(s->bin_weighting ? "centre" : "volume"), &ok);
  cr_json_set(o, "stress_kinetic", json_boolean(s->stress_kinetic), &ok);
  cr_json_set(o, "min_grains_per_bin", json_real(s->min_grains_per_bin), &ok);
  if (s->bins_by_width)
    cr_json_set(o, "bin_width_d", json_real(s->bin_width_d), &ok);
  else
    cr_json_set(o, "bins", json_integer(s->bins), &ok);
  cr_json_set(o, "perturbation_m", array_json(s->perturbation_m, s->n_perturbation), &ok);
  cr_json_set(o, "perturbation_every", json_integer(s->perturbation_every), &ok);
  cr_json_set(o, "seed", json_integer(s->seed), &ok);
  cr_json_set(o, "engine", json_string(engine_names[s->engine]), &ok);
  cr_json_set(o, "threads_per_angle", json_integer(s->threads_per_angle), &ok);
  cr_json_set(o, "mpi_ranks", json_integer(s->mpi_ranks), &ok);
  if (s->checkpoint_interval_s > 0)
    cr_json_set(o, "checkpoint_interval_s", json_real(s->checkpoint_interval_s), &ok);
  cr_json_set(o, "analysis", cr_dem_analysis_to_json(&s->analysis), &ok);
  if (s->velocity_window != CR_DEM_VELOCITY_AVERAGE_LAST)
    cr_json_set(o, "velocity_window",
                json_string(cr_dem_velocity_window_names[s->velocity_window]), &ok);
  sparse_perturbation_json(o, s, &ok);
  /* only with walls: specs without them keep their canonical form (hash) */
  if (s->side_walls.type != DEM_WALLS_NONE)
    cr_json_set(o, "side_walls",
                cr_dem_side_walls_to_json(&s->side_walls, s->contact.friction), &ok);
  tilt_json(o, s, &ok);
  return cr_json_done(o, ok);
}
