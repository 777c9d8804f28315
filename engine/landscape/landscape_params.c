/*
** landscape_params: reading, checking and canonical writing of the landscape
** kind's params (see landscape_params.h).  The ranges here and in
** schemas/landscape.schema.json are the same; tests/landscape checks that.
*/
#include "landscape_params.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "json_build.h"
#include "json_util.h"
#include "spec_reader.h"

#define MAX_PHASES 1000
#define MAX_SNAPSHOTS 1000
#define MAX_CELLS 1000000L
#define MAX_OBSERVED 1000000

/* A number with a lower bound (exclusive or not) and an inclusive upper one. */
static int num_range(const json_t *obj, const char *path, const char *key,
                     int required, double dflt, double lo, int lo_exclusive,
                     double hi, double *out, cr_error *err) {
  char field[CR_PATH_MAX];
  cr_path_key(field, path, key);
  if (cr_spec_number(obj, path, key, required, dflt, out, err) < 0) return -1;
  if (lo_exclusive ? cr_rule_gt(*out, lo, field, err) < 0
                   : cr_rule_ge(*out, lo, field, err) < 0)
    return -1;
  return cr_rule_le(*out, hi, field, err);
}

static int int_range(const json_t *obj, const char *path, const char *key,
                     long long dflt, long long lo, long long hi,
                     long long *out, cr_error *err) {
  char field[CR_PATH_MAX];
  cr_path_key(field, path, key);
  if (cr_spec_integer(obj, path, key, 0, dflt, out, err) < 0) return -1;
  if (*out < lo || *out > hi) {
    cr_error_set(err, CR_EINVAL, field, "must be in [%lld, %lld], got %lld",
                 lo, hi, *out);
    return -1;
  }
  return 0;
}

/* Each element of a[0..n) in [lo, hi]. */
static int each_in(const double *a, size_t n, double lo, double hi,
                   const char *field, cr_error *err) {
  for (size_t i = 0; i < n; i++) {
    char item[CR_PATH_MAX];
    cr_path_index(item, field, i);
    if (cr_rule_range(a[i], lo, hi, item, err) < 0) return -1;
  }
  return 0;
}

static int strictly_increasing(const double *a, size_t n, const char *field,
                               cr_error *err) {
  for (size_t i = 1; i < n; i++)
    if (!(a[i] > a[i - 1])) {
      char item[CR_PATH_MAX];
      cr_path_index(item, field, i);
      cr_error_set(err, CR_EINVAL, item,
                   "must be greater than the previous value %.15g, got %.15g",
                   a[i - 1], a[i]);
      return -1;
    }
  return 0;
}

enum { ALIAS_D, ALIAS_K, ALIAS_Q_SC };
static const cr_spec_alias LAW_ALIASES[] = {
    [ALIAS_D] = {"D_m2_per_yr", "D"}, [ALIAS_K] = {"K_m2_per_yr", "K"},
    [ALIAS_Q_SC] = {"q_sc_m2_per_yr", "q_sc"}, {NULL, NULL}};
const cr_spec_alias_site cr_landscape_alias_sites[] = {{"flux_law", LAW_ALIASES}, {NULL, NULL}};

/* A law's field of unit m^2/yr, by whichever name the spec gives it. */
static int law_m2_per_yr(const json_t *fl, const char *path, int alias, double *out,
                         cr_error *err) {
  const char *key = cr_spec_spelling(fl, path, &LAW_ALIASES[alias], err);
  return key ? num_range(fl, path, key, 1, 0, 0, 1, 1e6, out, err) : -1;
}

static int read_law(const json_t *params, cr_flux_law *law, cr_error *err) {
  const char *path = "params.flux_law";
  const json_t *fl;
  if (cr_spec_object(params, "params", "flux_law", 1, &fl, err) < 0) return -1;
  static const char *const types[] = {"linear", "nonlinear", "glassy", NULL};
  int t;
  if (cr_spec_enum(fl, path, "type", 1, NULL, types, &t, err) < 0) return -1;
  memset(law, 0, sizeof *law);
  law->type = (cr_law_type)t;
  if (law->type == CR_LAW_LINEAR) {
    static const char *const keys[] = {"type", "D_m2_per_yr", "D", NULL};
    if (cr_spec_no_unknown_keys(fl, path, keys, err) < 0) return -1;
    return law_m2_per_yr(fl, path, ALIAS_D, &law->D, err);
  }
  if (law->type == CR_LAW_NONLINEAR) {
    static const char *const keys[] = {"type", "K_m2_per_yr", "K", "S_c", NULL};
    if (cr_spec_no_unknown_keys(fl, path, keys, err) < 0) return -1;
    if (law_m2_per_yr(fl, path, ALIAS_K, &law->K, err) < 0) return -1;
    return num_range(fl, path, "S_c", 1, 0, 0, 1, 10, &law->S_c, err);
  }
  static const char *const keys[] = {"type", "S_c", "q_sc_m2_per_yr", "q_sc", "A",
                                     "beta", "creep_form", NULL};
  if (cr_spec_no_unknown_keys(fl, path, keys, err) < 0) return -1;
  static const char *const forms[] = {"zero_at_flat", "paper", NULL};
  int form;
  if (num_range(fl, path, "S_c", 1, 0, 0, 1, 10, &law->S_c, err) < 0 ||
      law_m2_per_yr(fl, path, ALIAS_Q_SC, &law->q_sc, err) < 0 ||
      num_range(fl, path, "A", 1, 0, 0, 1, 1e9, &law->A, err) < 0 ||
      num_range(fl, path, "beta", 1, 0, 0, 1, 20, &law->beta, err) < 0 ||
      cr_spec_enum(fl, path, "creep_form", 0, "zero_at_flat", forms, &form,
                   err) < 0)
    return -1;
  law->creep_form = form == 1 ? CR_CREEP_PAPER : CR_CREEP_ZERO_AT_FLAT;
  return 0;
}

static int read_schedule(const json_t *params, cr_landscape_params *p,
                         cr_error *err) {
  const json_t *sched;
  if (cr_spec_array(params, "params", "schedule", 1, &sched, err) < 0)
    return -1;
  size_t n = json_array_size(sched);
  if (n < 1 || n > MAX_PHASES) {
    cr_error_set(err, CR_EINVAL, "params.schedule",
                 "must have between 1 and %d phases, got %zu", MAX_PHASES, n);
    return -1;
  }
  p->schedule = calloc(n, sizeof *p->schedule);
  if (!p->schedule)
    return cr_error_set(err, CR_ENOMEM, "params.schedule", "out of memory"), -1;
  p->n_phases = n;
  static const char *const keys[] = {"duration_yr", "uplift_m_per_yr", NULL};
  for (size_t i = 0; i < n; i++) {
    char path[CR_PATH_MAX];
    cr_path_index(path, "params.schedule", i);
    const json_t *ph = json_array_get(sched, i);
    if (cr_spec_is_object(ph, path, err) < 0 ||
        cr_spec_no_unknown_keys(ph, path, keys, err) < 0 ||
        num_range(ph, path, "duration_yr", 1, 0, 0, 1, 1e10,
                  &p->schedule[i].duration_yr, err) < 0 ||
        num_range(ph, path, "uplift_m_per_yr", 1, 0, 0, 0, 1.0,
                  &p->schedule[i].uplift_m_per_yr, err) < 0)
      return -1;
  }
  double total = cr_landscape_total_yr(p);
  return cr_rule_le(total, 1e10, "params.schedule", err) < 0 ? -1 : 0;
}

/* Face gradients of an initial profile must stay below a nonlinear law's
** S_c: above it the law has no flux, and no solver can start there. */
static int initial_below_limit(const cr_landscape_params *p, cr_error *err) {
  double S_lim = cr_flux_S_limit(&p->law);
  if (!isfinite(S_lim)) return 0;
  double dx = p->length_m / (double)p->cells;
  for (long j = 1; j <= p->cells; j++) {
    double S = j < p->cells
                   ? (p->initial_z_m[j - 1] - p->initial_z_m[j]) / dx
                   : (p->initial_z_m[j - 1] - p->base_level_m) / (0.5 * dx);
    if (fabs(S) >= S_lim) {
      cr_error_set(err, CR_EINVAL, "params.initial.z_m",
                   "face gradient %.6g at x = %.6g m is at or above the "
                   "nonlinear law's S_c = %.6g, where its flux is infinite",
                   S, (double)j * dx, S_lim);
      return -1;
    }
  }
  return 0;
}

static int read_initial(const json_t *params, cr_landscape_params *p,
                        cr_error *err) {
  const char *path = "params.initial";
  const json_t *ini;
  if (cr_spec_object(params, "params", "initial", 0, &ini, err) < 0) return -1;
  if (!ini) return 0;
  static const char *const types[] = {"flat", "profile", "job", NULL};
  int t;
  if (cr_spec_enum(ini, path, "type", 1, NULL, types, &t, err) < 0) return -1;
  if (t == 0) {
    static const char *const keys[] = {"type", NULL};
    return cr_spec_no_unknown_keys(ini, path, keys, err);
  }
  if (t == 2) {
    static const char *const keys[] = {"type", "job_id", NULL};
    long long id;
    if (cr_spec_no_unknown_keys(ini, path, keys, err) < 0 ||
        cr_spec_integer(ini, path, "job_id", 1, 0, &id, err) < 0)
      return -1;
    cr_error_set(err, CR_EINVAL, "params.initial.type",
                 "\"job\" must be resolved by the daemon (it replaces it with "
                 "{\"type\": \"profile\", \"z_m\": [...]} from job %lld's "
                 "final profile) before the engine sees it",
                 id);
    return -1;
  }
  static const char *const keys[] = {"type", "z_m", NULL};
  size_t n;
  char field[CR_PATH_MAX];
  cr_path_key(field, path, "z_m");
  if (cr_spec_no_unknown_keys(ini, path, keys, err) < 0 ||
      cr_spec_number_array(ini, path, "z_m", 1, 3, MAX_CELLS, &p->initial_z_m,
                           &n, err) < 0 ||
      each_in(p->initial_z_m, n, -1e6, 1e6, field, err) < 0)
    return -1;
  if ((long)n != p->cells) {
    cr_error_set(err, CR_EINVAL, field,
                 "must have one value per cell (params.cells = %ld), got %zu",
                 p->cells, n);
    return -1;
  }
  return initial_below_limit(p, err);
}

static int read_solver(const json_t *params, cr_landscape_params *p,
                       cr_error *err) {
  const char *path = "params.solver";
  const json_t *sv;
  if (cr_spec_object(params, "params", "solver", 0, &sv, err) < 0) return -1;
  json_t *empty = json_object();
  if (!empty) return cr_error_set(err, CR_ENOMEM, path, "out of memory"), -1;
  const json_t *o = sv ? sv : empty;
  static const char *const keys[] = {"courant", "error_tol_m", "dt_max_yr",
                                     "max_steps", NULL};
  int rc = -1;
  if (cr_spec_no_unknown_keys(o, path, keys, err) == 0 &&
      num_range(o, path, "courant", 0, 0.3, 0, 1, 0.5, &p->courant, err) == 0 &&
      num_range(o, path, "error_tol_m", 0, 1e-3, 0, 1, 1e3, &p->error_tol_m,
                err) == 0 &&
      num_range(o, path, "dt_max_yr", 0, cr_landscape_total_yr(p), 0, 1, 1e10,
                &p->dt_max_yr, err) == 0 &&
      int_range(o, path, "max_steps", 100000000LL, 1, 1000000000000LL,
                &p->max_steps, err) == 0)
    rc = 0;
  json_decref(empty);
  return rc;
}

static int read_snapshots(const json_t *params, cr_landscape_params *p,
                          cr_error *err) {
  const char *field = "params.snapshots_yr";
  if (cr_spec_number_array(params, "params", "snapshots_yr", 0, 0,
                           MAX_SNAPSHOTS, &p->snapshots_yr, &p->n_snapshots,
                           err) < 0 ||
      each_in(p->snapshots_yr, p->n_snapshots, 0, 1e10, field, err) < 0 ||
      strictly_increasing(p->snapshots_yr, p->n_snapshots, field, err) < 0)
    return -1;
  double total = cr_landscape_total_yr(p);
  for (size_t i = 0; i < p->n_snapshots; i++)
    if (p->snapshots_yr[i] > total) {
      char item[CR_PATH_MAX];
      cr_path_index(item, field, i);
      cr_error_set(err, CR_EINVAL, item,
                   "must be inside the run (<= %.15g yr, the schedule's "
                   "total duration), got %.15g",
                   total, p->snapshots_yr[i]);
      return -1;
    }
  return 0;
}

static int read_observed(const json_t *params, cr_landscape_params *p,
                         cr_error *err) {
  const char *path = "params.observed";
  const json_t *ob;
  if (cr_spec_object(params, "params", "observed", 0, &ob, err) < 0) return -1;
  if (!ob) return 0;
  static const char *const keys[] = {"x_m", "z_m", "S", NULL};
  cr_observed *o = &p->observed;
  size_t nx, nz = 0, ns = 0;
  if (cr_spec_no_unknown_keys(ob, path, keys, err) < 0 ||
      cr_spec_number_array(ob, path, "x_m", 1, 2, MAX_OBSERVED, &o->x_m, &nx,
                           err) < 0 ||
      cr_spec_number_array(ob, path, "z_m", 0, 2, MAX_OBSERVED, &o->z_m, &nz,
                           err) < 0 ||
      cr_spec_number_array(ob, path, "S", 0, 2, MAX_OBSERVED, &o->S, &ns,
                           err) < 0)
    return -1;
  if (!o->z_m && !o->S) {
    cr_error_set(err, CR_EINVAL, path, "needs z_m or S (or both) beside x_m");
    return -1;
  }
  if ((o->z_m && nz != nx) || (o->S && ns != nx)) {
    cr_error_set(err, CR_EINVAL, o->z_m && nz != nx ? "params.observed.z_m"
                                                    : "params.observed.S",
                 "must have as many values as params.observed.x_m (%zu), got "
                 "%zu",
                 nx, o->z_m && nz != nx ? nz : ns);
    return -1;
  }
  o->n = nx;
  if (each_in(o->x_m, nx, 0, p->length_m, "params.observed.x_m", err) < 0 ||
      strictly_increasing(o->x_m, nx, "params.observed.x_m", err) < 0 ||
      (o->z_m && each_in(o->z_m, nx, -1e6, 1e6, "params.observed.z_m", err) < 0) ||
      (o->S && each_in(o->S, nx, -100, 100, "params.observed.S", err) < 0))
    return -1;
  return 0;
}

static int read_body(const json_t *params, cr_landscape_params *p,
                     cr_error *err) {
  static const char *const keys[] = {
      "length_m", "cells", "base_level_m", "density_ratio", "schedule",
      "flux_law", "initial", "scheme", "solver", "snapshots_yr",
      "stop_at_steady", "steady_tol", "steady_state_exact", "observed",
      "result_max_points", NULL};
  static const char *const schemes[] = {"implicit", "explicit", NULL};
  static const char *const exacts[] = {"auto", "require", "skip", NULL};
  long long cells, maxpts;
  int scheme, exact;
  if (cr_spec_is_object(params, "params", err) < 0 ||
      cr_reject_nulls(params, "params", err) < 0 ||
      cr_spec_no_unknown_keys(params, "params", keys, err) < 0 ||
      num_range(params, "params", "length_m", 1, 0, 0, 1, 1e6, &p->length_m,
                err) < 0 ||
      int_range(params, "params", "cells", 40, 3, MAX_CELLS, &cells, err) < 0 ||
      num_range(params, "params", "base_level_m", 0, 0, -1e5, 0, 1e5,
                &p->base_level_m, err) < 0 ||
      num_range(params, "params", "density_ratio", 0, 2.0, 0, 1, 100,
                &p->density_ratio, err) < 0 ||
      read_schedule(params, p, err) < 0 || read_law(params, &p->law, err) < 0)
    return -1;
  p->cells = (long)cells;
  if (read_initial(params, p, err) < 0 ||
      cr_spec_enum(params, "params", "scheme", 0, "implicit", schemes, &scheme,
                   err) < 0 ||
      read_solver(params, p, err) < 0 || read_snapshots(params, p, err) < 0 ||
      cr_spec_bool(params, "params", "stop_at_steady", 0, 0, &p->stop_at_steady,
                   err) < 0 ||
      num_range(params, "params", "steady_tol", 0, 1e-6, 0, 1, 1.0,
                &p->steady_tol, err) < 0 ||
      cr_spec_enum(params, "params", "steady_state_exact", 0, "auto", exacts,
                   &exact, err) < 0 ||
      read_observed(params, p, err) < 0 ||
      int_range(params, "params", "result_max_points", 2001, 3, 2000001,
                &maxpts, err) < 0)
    return -1;
  p->scheme = (cr_scheme)scheme;
  p->exact = (cr_exact_mode)exact;
  p->result_max_points = (long)maxpts;
  return 0;
}

int cr_landscape_params_read(const json_t *params, cr_landscape_params *p,
                             cr_error *err) {
  memset(p, 0, sizeof *p);
  if (!params) {
    cr_error_set(err, CR_EINVAL, "params", "is required");
    return -1;
  }
  return read_body(params, p, err);
}

void cr_landscape_params_free(cr_landscape_params *p) {
  if (!p) return;
  free(p->schedule);
  free(p->initial_z_m);
  free(p->snapshots_yr);
  free(p->observed.x_m);
  free(p->observed.z_m);
  free(p->observed.S);
  memset(p, 0, sizeof *p);
}

double cr_landscape_total_yr(const cr_landscape_params *p) {
  double t = 0;
  for (size_t i = 0; i < p->n_phases; i++) t += p->schedule[i].duration_yr;
  return t;
}

json_t *cr_flux_law_to_json(const cr_flux_law *law) {
  json_t *o = json_object();
  int ok = o != NULL;
  cr_json_set(o, "type", json_string(cr_law_type_name(law->type)), &ok);
  switch (law->type) {
  case CR_LAW_LINEAR:
    cr_json_set(o, "D", json_real(law->D), &ok);
    break;
  case CR_LAW_NONLINEAR:
    cr_json_set(o, "K", json_real(law->K), &ok);
    cr_json_set(o, "S_c", json_real(law->S_c), &ok);
    break;
  case CR_LAW_GLASSY:
    cr_json_set(o, "S_c", json_real(law->S_c), &ok);
    cr_json_set(o, "q_sc", json_real(law->q_sc), &ok);
    cr_json_set(o, "A", json_real(law->A), &ok);
    cr_json_set(o, "beta", json_real(law->beta), &ok);
    cr_json_set(o, "creep_form", json_string(cr_creep_form_name(law->creep_form)), &ok);
    break;
  }
  return cr_json_done(o, ok);
}

static json_t *schedule_json(const cr_landscape_params *p) {
  json_t *a = json_array();
  int ok = a != NULL;
  for (size_t i = 0; ok && i < p->n_phases; i++)
    cr_json_append(a, json_pack("{s:f, s:f}", "duration_yr", p->schedule[i].duration_yr,
                                "uplift_m_per_yr", p->schedule[i].uplift_m_per_yr),
                   &ok);
  return cr_json_done(a, ok);
}

static json_t *initial_json(const cr_landscape_params *p) {
  if (!p->initial_z_m) return json_pack("{s:s}", "type", "flat");
  json_t *o = json_pack("{s:s}", "type", "profile");
  int ok = o && cr_jset_array(o, "z_m", p->initial_z_m, (size_t)p->cells) == 0;
  return cr_json_done(o, ok);
}

static json_t *observed_json(const cr_observed *o) {
  json_t *j = json_object();
  int ok = j && cr_jset_array(j, "x_m", o->x_m, o->n) == 0 &&
           (!o->z_m || cr_jset_array(j, "z_m", o->z_m, o->n) == 0) &&
           (!o->S || cr_jset_array(j, "S", o->S, o->n) == 0);
  return cr_json_done(j, ok);
}

json_t *cr_landscape_params_to_json(const cr_landscape_params *p) {
  static const char *const exacts[] = {"auto", "require", "skip"};
  json_t *o = json_pack(
      "{s:f, s:I, s:f, s:f, s:o, s:o, s:o, s:s, s:{s:f, s:f, s:f, s:I}, s:o, "
      "s:b, s:f, s:s, s:I}",
      "length_m", p->length_m, "cells", (json_int_t)p->cells, "base_level_m",
      p->base_level_m, "density_ratio", p->density_ratio, "schedule",
      schedule_json(p), "flux_law", cr_flux_law_to_json(&p->law), "initial",
      initial_json(p), "scheme",
      p->scheme == CR_SCHEME_EXPLICIT ? "explicit" : "implicit", "solver",
      "courant", p->courant, "error_tol_m", p->error_tol_m, "dt_max_yr",
      p->dt_max_yr, "max_steps", (json_int_t)p->max_steps, "snapshots_yr",
      cr_jarray(p->snapshots_yr, p->n_snapshots), "stop_at_steady",
      p->stop_at_steady, "steady_tol", p->steady_tol, "steady_state_exact",
      exacts[p->exact], "result_max_points", (json_int_t)p->result_max_points);
  int ok = o != NULL;
  if (p->observed.n > 0) cr_json_set(o, "observed", observed_json(&p->observed), &ok);
  return cr_json_done(o, ok);
}
