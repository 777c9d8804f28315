/*
** flux_fit_params: reading, checking, canonical form and presets of the
** flux_fit kind (see flux_fit.h).  The presets are Table S1 of the paper
** (shared/reference/table_s1.json); docs/landscape.md lists them.
*/
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flux_fit.h"
#include "json_build.h"
#include "json_util.h"
#include "presets.h"
#include "spec_reader.h"

#define MAX_POINTS 1000000

static const char *const LAW_NAMES[CR_FIT_LAWS] = {"glassy", "nonlinear",
                                                   "linear"};
/* The fixed parameters as canonical params store them (the old names keep
** spec hashes), and as specs spell them (a unit in the name, issue 18). */
static const char *const GLASSY_NAMES[4] = {"S_c", "q_sc", "A", "beta"};
static const char *const NONLINEAR_NAMES[2] = {"K", "S_c"};
static const cr_spec_alias GLASSY_ALIASES[] = {{"q_sc_m2_per_yr", "q_sc"}, {NULL, NULL}};
static const cr_spec_alias NONLINEAR_ALIASES[] = {{"K_m2_per_yr", "K"}, {NULL, NULL}};
/* Each fixed parameter's alias (NULL: a dimensionless one, not renamed). */
static const cr_spec_alias *const GLASSY_KEYS[4] = {NULL, &GLASSY_ALIASES[0], NULL, NULL};
static const cr_spec_alias *const NONLINEAR_KEYS[2] = {&NONLINEAR_ALIASES[0], NULL};
static const cr_spec_alias_site cr_fit_alias_sites[] = {
    {"glassy.fixed", GLASSY_ALIASES}, {"nonlinear.fixed", NONLINEAR_ALIASES}, {NULL, NULL}};

/* Table S1: by-eye critical gradient and flux at each field site; a preset
** fixes the glassy law's S_c and q_sc (merged as every kind's presets are,
** engine/common/presets.h). */
const char *const cr_fit_preset_names[] = {
    "table-s1-yoo2007", "table-s1-gabet2003", "table-s1-martin2000a",
    "table-s1-martin2000b", "table-s1-roering1999", NULL};
#define FIXED(S_c, q_sc) \
  "{\"glassy\": {\"fixed\": {\"S_c\": " S_c ", \"q_sc_m2_per_yr\": " q_sc "}}}"
static const char *const PRESET_TEXTS[] = {
    FIXED("0.229", "1.66e-4"), /* Frog's Hollow, NSW */
    FIXED("0.513", "1.11e-4"), /* Santa Ynez Valley, CA */
    FIXED("0.6", "6.5e-3"),    /* Queen Charlotte Is., group A */
    FIXED("0.4", "1.23e-3"),   /* Queen Charlotte Is., group B */
    FIXED("0.487", "2.0e-3"),  /* Oregon Coast Range */
};
static const cr_preset_table PRESETS = {cr_fit_preset_names, PRESET_TEXTS, NULL, NULL,
                                        cr_fit_alias_sites};

json_t *cr_fit_apply_preset(const json_t *params, const char *name,
                            cr_error *err) {
  return cr_preset_apply(&PRESETS, params, name, err);
}

static int positive_array(const json_t *params, const char *key, int required,
                          double **out, size_t *n, cr_error *err) {
  char field[CR_PATH_MAX];
  cr_path_key(field, "params", key);
  if (cr_spec_number_array(params, "params", key, required, 3, MAX_POINTS, out,
                           n, err) < 0)
    return -1;
  for (size_t i = 0; *out && i < *n; i++) {
    char item[CR_PATH_MAX];
    cr_path_index(item, field, i);
    if (cr_rule_gt((*out)[i], 0, item, err) < 0 ||
        cr_rule_le((*out)[i], 1e6, item, err) < 0)
      return -1;
  }
  return 0;
}

static int read_laws(const json_t *params, cr_fit_params *p, cr_error *err) {
  const json_t *laws;
  if (cr_spec_array(params, "params", "laws", 0, &laws, err) < 0) return -1;
  if (!laws) {
    p->want[0] = p->want[1] = 1;
    return 0;
  }
  if (json_array_size(laws) < 1) {
    cr_error_set(err, CR_EINVAL, "params.laws", "must name at least one law");
    return -1;
  }
  size_t i;
  json_t *v;
  json_array_foreach(laws, i, v) {
    char item[CR_PATH_MAX];
    cr_path_index(item, "params.laws", i);
    const char *s = json_string_value(v);
    int l = -1;
    for (int k = 0; s && k < CR_FIT_LAWS; k++)
      if (strcmp(s, LAW_NAMES[k]) == 0) l = k;
    if (l < 0) {
      cr_error_set(err, CR_EINVAL, item,
                   "must be one of \"glassy\", \"nonlinear\", \"linear\"%s%.64s%s",
                   s ? ", got \"" : "", s ? s : "", s ? "\"" : "");
      return -1;
    }
    if (p->want[l]) {
      cr_error_set(err, CR_EINVAL, item, "names \"%s\" twice", s);
      return -1;
    }
    p->want[l] = 1;
  }
  return 0;
}

/* A "fixed" object: each named parameter > 0 and <= its bound, under its
** name or, for one renamed to carry its unit, either spelling. */
static int read_fixed(const json_t *law_obj, const char *path,
                      const char *const *names, const cr_spec_alias *const *aliases,
                      const double *hi, size_t k, double *fixed, cr_error *err) {
  char fpath[CR_PATH_MAX];
  cr_path_key(fpath, path, "fixed");
  const json_t *fx;
  for (size_t a = 0; a < k; a++) fixed[a] = NAN;
  if (cr_spec_object(law_obj, path, "fixed", 0, &fx, err) < 0) return -1;
  if (!fx) return 0;
  const char *allowed[9] = {NULL};
  size_t n_allowed = 0;
  for (size_t a = 0; a < k; a++) {
    allowed[n_allowed++] = aliases[a] ? aliases[a]->name : names[a];
    if (aliases[a]) allowed[n_allowed++] = aliases[a]->old_name;
  }
  if (cr_spec_no_unknown_keys(fx, fpath, allowed, err) < 0) return -1;
  for (size_t a = 0; a < k; a++) {
    const char *key = aliases[a] ? cr_spec_spelling(fx, fpath, aliases[a], err) : names[a];
    if (!key) return -1;
    if (!json_object_get(fx, key)) continue;
    char field[CR_PATH_MAX];
    cr_path_key(field, fpath, key);
    if (cr_spec_number(fx, fpath, key, 1, 0, &fixed[a], err) < 0 ||
        cr_rule_gt(fixed[a], 0, field, err) < 0 ||
        cr_rule_le(fixed[a], hi[a], field, err) < 0)
      return -1;
  }
  return 0;
}

static int read_law_options(const json_t *params, cr_fit_params *p,
                            cr_error *err) {
  static const double glassy_hi[4] = {10, 1e6, 1e9, 20};
  static const double nonlinear_hi[2] = {1e6, 10};
  static const char *const gkeys[] = {"creep_form", "fixed", NULL};
  static const char *const nkeys[] = {"fixed", NULL};
  static const char *const forms[] = {"zero_at_flat", "paper", NULL};
  const json_t *g, *nl;
  json_t *empty = json_object();
  if (!empty) return cr_error_set(err, CR_ENOMEM, "params", "out of memory"), -1;
  int form = 0, rc = -1;
  if (cr_spec_object(params, "params", "glassy", 0, &g, err) == 0 &&
      cr_spec_object(params, "params", "nonlinear", 0, &nl, err) == 0 &&
      cr_spec_no_unknown_keys(g ? g : empty, "params.glassy", gkeys, err) == 0 &&
      cr_spec_enum(g ? g : empty, "params.glassy", "creep_form", 0,
                   "zero_at_flat", forms, &form, err) == 0 &&
      read_fixed(g ? g : empty, "params.glassy", GLASSY_NAMES, GLASSY_KEYS, glassy_hi, 4,
                 p->glassy_fixed, err) == 0 &&
      cr_spec_no_unknown_keys(nl ? nl : empty, "params.nonlinear", nkeys,
                              err) == 0 &&
      read_fixed(nl ? nl : empty, "params.nonlinear", NONLINEAR_NAMES, NONLINEAR_KEYS,
                 nonlinear_hi, 2, p->nonlinear_fixed, err) == 0)
    rc = 0;
  p->creep_form = form == 1 ? CR_CREEP_PAPER : CR_CREEP_ZERO_AT_FLAT;
  json_decref(empty);
  return rc;
}

/* Enough points for every law asked: at least one more than it has free
** parameters, so that a residual variance exists. */
static int enough_points(const cr_fit_params *p, cr_error *err) {
  for (int l = 0; l < CR_FIT_LAWS; l++) {
    int k = cr_fit_free_count(p, l);
    if (p->want[l] && (long)p->n < k + 1) {
      cr_error_set(err, CR_EINVAL, "params.S",
                   "the %s fit has %d free parameters and needs at least %d "
                   "points, got %zu",
                   LAW_NAMES[l], k, k + 1, p->n);
      return -1;
    }
    if (p->want[l] && k == 0) {
      cr_error_set(err, CR_EINVAL,
                   l == 0 ? "params.glassy.fixed" : "params.nonlinear.fixed",
                   "fixes every parameter of the %s law; leave one free",
                   LAW_NAMES[l]);
      return -1;
    }
  }
  return 0;
}

static int read_body(const json_t *params, cr_fit_params *p, cr_error *err) {
  static const char *const keys[] = {"S", "q", "q_err", "laws", "glassy",
                                     "nonlinear", "uncertainty",
                                     "curve_points", NULL};
  static const char *const modes[] = {"from_errors", "from_residuals", NULL};
  size_t nq = 0, ne = 0;
  long long pts;
  if (cr_spec_is_object(params, "params", err) < 0 ||
      cr_reject_nulls(params, "params", err) < 0 ||
      cr_spec_no_unknown_keys(params, "params", keys, err) < 0 ||
      positive_array(params, "S", 1, &p->S, &p->n, err) < 0 ||
      positive_array(params, "q", 1, &p->q, &nq, err) < 0 ||
      positive_array(params, "q_err", 0, &p->q_err, &ne, err) < 0)
    return -1;
  if (nq != p->n || (p->q_err && ne != p->n)) {
    cr_error_set(err, CR_EINVAL, nq != p->n ? "params.q" : "params.q_err",
                 "must have as many values as params.S (%zu), got %zu", p->n,
                 nq != p->n ? nq : ne);
    return -1;
  }
  int mode;
  if (read_laws(params, p, err) < 0 || read_law_options(params, p, err) < 0 ||
      cr_spec_enum(params, "params", "uncertainty", 0,
                   p->q_err ? "from_errors" : "from_residuals", modes, &mode,
                   err) < 0 ||
      cr_spec_integer(params, "params", "curve_points", 0, 200, &pts, err) < 0)
    return -1;
  if (pts < 2 || pts > 100000) {
    cr_error_set(err, CR_EINVAL, "params.curve_points",
                 "must be in [2, 100000], got %lld", pts);
    return -1;
  }
  p->curve_points = (long)pts;
  p->from_errors = mode == 0;
  if (p->from_errors && !p->q_err) {
    cr_error_set(err, CR_EINVAL, "params.uncertainty",
                 "\"from_errors\" needs params.q_err");
    return -1;
  }
  return enough_points(p, err);
}

int cr_fit_params_read(const json_t *params, cr_fit_params *p, cr_error *err) {
  memset(p, 0, sizeof *p);
  for (int a = 0; a < 4; a++) p->glassy_fixed[a] = NAN;
  p->nonlinear_fixed[0] = p->nonlinear_fixed[1] = NAN;
  if (!params) {
    cr_error_set(err, CR_EINVAL, "params", "is required");
    return -1;
  }
  return read_body(params, p, err);
}

void cr_fit_params_free(cr_fit_params *p) {
  free(p->S);
  free(p->q);
  free(p->q_err);
  memset(p, 0, sizeof *p);
}

static json_t *fixed_json(const double *fixed, const char *const *names,
                          size_t k) {
  json_t *o = json_object();
  int ok = o != NULL;
  for (size_t a = 0; ok && a < k; a++)
    if (!isnan(fixed[a])) cr_json_set(o, names[a], json_real(fixed[a]), &ok);
  return cr_json_done(o, ok);
}

json_t *cr_fit_params_to_json(const cr_fit_params *p) {
  json_t *laws = json_array();
  int ok = laws != NULL;
  for (int l = 0; ok && l < CR_FIT_LAWS; l++)
    if (p->want[l]) cr_json_append(laws, json_string(LAW_NAMES[l]), &ok);
  laws = cr_json_done(laws, ok); /* NULL fails the json_pack below */
  json_t *o = json_pack(
      "{s:o, s:o, s:o, s:{s:s, s:o}, s:{s:o}, s:s, s:I}", "S",
      cr_jarray(p->S, p->n), "q", cr_jarray(p->q, p->n), "laws", laws,
      "glassy", "creep_form", cr_creep_form_name(p->creep_form), "fixed",
      fixed_json(p->glassy_fixed, GLASSY_NAMES, 4), "nonlinear", "fixed",
      fixed_json(p->nonlinear_fixed, NONLINEAR_NAMES, 2), "uncertainty",
      p->from_errors ? "from_errors" : "from_residuals", "curve_points",
      (json_int_t)p->curve_points);
  if (o && p->q_err && cr_jset_array(o, "q_err", p->q_err, p->n) != 0) {
    json_decref(o);
    return NULL;
  }
  return o;
}

int cr_fit_free_count(const cr_fit_params *p, int l) {
  int k = 0;
  if (l == 0)
    for (int a = 0; a < 4; a++) k += isnan(p->glassy_fixed[a]);
  else if (l == 1)
    for (int a = 0; a < 2; a++) k += isnan(p->nonlinear_fixed[a]);
  else
    k = 1;
  return k;
}
