/*
** spec_reader: typed, path-aware reading of JSON job specs (see spec_reader.h).
*/
#include "spec_reader.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "json_build.h"
#include "suggest.h"

void cr_path_key(char out[CR_PATH_MAX], const char *parent, const char *key) {
  int w = (parent && parent[0]) ? snprintf(out, CR_PATH_MAX, "%s.%s", parent, key)
                                : snprintf(out, CR_PATH_MAX, "%s", key);
  (void)w; /* over-long paths are truncated, never overflowed */
}

void cr_path_index(char out[CR_PATH_MAX], const char *parent, size_t i) {
  int w = snprintf(out, CR_PATH_MAX, "%s[%zu]", parent ? parent : "", i);
  (void)w;
}

static const char *json_type_name(const json_t *v) {
  switch (json_typeof(v)) {
  case JSON_OBJECT: return "an object";
  case JSON_ARRAY: return "an array";
  case JSON_STRING: return "a string";
  case JSON_INTEGER: return "an integer";
  case JSON_REAL: return "a number";
  case JSON_TRUE:
  case JSON_FALSE: return "a boolean";
  case JSON_NULL: return "null";
  }
  return "unknown";
}

int cr_spec_is_object(const json_t *obj, const char *path, cr_error *err) {
  if (obj && json_is_object(obj)) return 0;
  cr_error_set(err, CR_EINVAL, path, "must be an object, got %s",
               obj ? json_type_name(obj) : "nothing");
  return -1;
}

int cr_spec_no_unknown_keys(const json_t *obj, const char *path,
                            const char *const *allowed, cr_error *err) {
  const char *key;
  json_t *value;
  json_object_foreach((json_t *)obj, key, value) {
    (void)value;
    int known = 0;
    for (const char *const *a = allowed; *a; a++)
      if (strcmp(*a, key) == 0) { known = 1; break; }
    if (!known) {
      char field[CR_PATH_MAX];
      cr_path_key(field, path, key);
      char hint[CR_PATH_MAX];
      cr_error_set(err, CR_EINVAL, field, "unknown field%s",
                   cr_suggest_text(hint, sizeof hint, key, allowed));
      return -1;
    }
  }
  return 0;
}

/* Looks key up; 1 = present, 0 = absent and optional, -1 = error. */
static int lookup(const json_t *obj, const char *path, const char *key,
                  int required, const json_t **v, char field[CR_PATH_MAX],
                  cr_error *err) {
  cr_path_key(field, path, key);
  *v = json_object_get(obj, key);
  if (*v && !json_is_null(*v)) return 1;
  if (!required) return 0;
  cr_error_set(err, CR_EINVAL, field, "is required");
  return -1;
}

static int as_number(const json_t *v, const char *field, double *out,
                     cr_error *err) {
  if (!json_is_number(v)) {
    cr_error_set(err, CR_EINVAL, field, "must be a number, got %s",
                 json_type_name(v));
    return -1;
  }
  double d = json_number_value(v);
  if (!isfinite(d)) {
    cr_error_set(err, CR_EINVAL, field, "must be finite");
    return -1;
  }
  *out = d;
  return 0;
}

int cr_spec_number(const json_t *obj, const char *path, const char *key,
                   int required, double dflt, double *out, cr_error *err) {
  const json_t *v;
  char field[CR_PATH_MAX];
  int r = lookup(obj, path, key, required, &v, field, err);
  if (r < 0) return -1;
  if (r == 0) { *out = dflt; return 0; }
  return as_number(v, field, out, err);
}

int cr_spec_integer(const json_t *obj, const char *path, const char *key,
                    int required, long long dflt, long long *out,
                    cr_error *err) {
  const json_t *v;
  char field[CR_PATH_MAX];
  int r = lookup(obj, path, key, required, &v, field, err);
  if (r < 0) return -1;
  if (r == 0) { *out = dflt; return 0; }
  if (json_is_integer(v)) { *out = json_integer_value(v); return 0; }
  double d;
  if (as_number(v, field, &d, err) < 0) return -1;
  if (d != floor(d) || fabs(d) > 9.0e15) {
    cr_error_set(err, CR_EINVAL, field, "must be an integer, got %.15g", d);
    return -1;
  }
  *out = (long long)d;
  return 0;
}

int cr_spec_bool(const json_t *obj, const char *path, const char *key,
                 int required, int dflt, int *out, cr_error *err) {
  const json_t *v;
  char field[CR_PATH_MAX];
  int r = lookup(obj, path, key, required, &v, field, err);
  if (r < 0) return -1;
  if (r == 0) { *out = dflt; return 0; }
  if (!json_is_boolean(v)) {
    cr_error_set(err, CR_EINVAL, field, "must be a boolean, got %s",
                 json_type_name(v));
    return -1;
  }
  *out = json_is_true(v);
  return 0;
}

int cr_spec_enum(const json_t *obj, const char *path, const char *key,
                 int required, const char *dflt, const char *const *choices,
                 int *index, cr_error *err) {
  const json_t *v;
  char field[CR_PATH_MAX];
  int r = lookup(obj, path, key, required, &v, field, err);
  if (r < 0) return -1;
  const char *s = dflt;
  if (r == 1) {
    if (!json_is_string(v)) {
      cr_error_set(err, CR_EINVAL, field, "must be a string, got %s",
                   json_type_name(v));
      return -1;
    }
    s = json_string_value(v);
  }
  return cr_rule_one_of(s, choices, field, index, err);
}

int cr_rule_one_of(const char *s, const char *const *choices, const char *field,
                   int *index, cr_error *err) {
  for (int i = 0; choices[i]; i++)
    if (s && strcmp(s, choices[i]) == 0) { *index = i; return 0; }
  char list[512] = "";
  for (int i = 0; choices[i]; i++) {
    size_t used = strlen(list);
    int w = snprintf(list + used, sizeof list - used, "%s\"%s\"",
                     i ? ", " : "", choices[i]);
    (void)w;
  }
  cr_error_set(err, CR_EINVAL, field, "must be one of %s, got \"%.64s\"", list,
               s ? s : "");
  return -1;
}

int cr_spec_number_array(const json_t *obj, const char *path, const char *key,
                         int required, size_t min_len, size_t max_len,
                         double **out, size_t *n, cr_error *err) {
  const json_t *v;
  char field[CR_PATH_MAX];
  *out = NULL;
  *n = 0;
  int r = lookup(obj, path, key, required, &v, field, err);
  if (r <= 0) return r;
  if (!json_is_array(v)) {
    cr_error_set(err, CR_EINVAL, field, "must be an array of numbers, got %s",
                 json_type_name(v));
    return -1;
  }
  size_t len = json_array_size(v);
  if (len < min_len || len > max_len) {
    cr_error_set(err, CR_EINVAL, field,
                 "must have between %zu and %zu elements, got %zu", min_len,
                 max_len, len);
    return -1;
  }
  double *a = malloc((len ? len : 1) * sizeof *a);
  if (!a) return cr_error_set(err, CR_ENOMEM, field, "out of memory"), -1;
  for (size_t i = 0; i < len; i++) {
    char item[CR_PATH_MAX];
    cr_path_index(item, field, i);
    if (as_number(json_array_get(v, i), item, &a[i], err) < 0) {
      free(a);
      return -1;
    }
  }
  *out = a;
  *n = len;
  return 0;
}

static int typed_child(const json_t *obj, const char *path, const char *key,
                       int required, const json_t **out, int want_object,
                       cr_error *err) {
  const json_t *v;
  char field[CR_PATH_MAX];
  *out = NULL;
  int r = lookup(obj, path, key, required, &v, field, err);
  if (r <= 0) return r;
  if (want_object ? !json_is_object(v) : !json_is_array(v)) {
    cr_error_set(err, CR_EINVAL, field, "must be %s, got %s",
                 want_object ? "an object" : "an array", json_type_name(v));
    return -1;
  }
  *out = v;
  return 0;
}

int cr_spec_object(const json_t *obj, const char *path, const char *key,
                   int required, const json_t **out, cr_error *err) {
  return typed_child(obj, path, key, required, out, 1, err);
}

int cr_spec_array(const json_t *obj, const char *path, const char *key,
                  int required, const json_t **out, cr_error *err) {
  return typed_child(obj, path, key, required, out, 0, err);
}

static int rule(int ok, const char *op, double bound, double v,
                const char *field, cr_error *err) {
  if (ok) return 0;
  cr_error_set(err, CR_EINVAL, field, "must be %s %.15g, got %.15g", op, bound,
               v);
  return -1;
}

int cr_rule_gt(double v, double b, const char *f, cr_error *e) { return rule(v > b, ">", b, v, f, e); }
int cr_rule_ge(double v, double b, const char *f, cr_error *e) { return rule(v >= b, ">=", b, v, f, e); }
int cr_rule_lt(double v, double b, const char *f, cr_error *e) { return rule(v < b, "<", b, v, f, e); }
int cr_rule_le(double v, double b, const char *f, cr_error *e) { return rule(v <= b, "<=", b, v, f, e); }

int cr_rule_range(double v, double lo, double hi, const char *field,
                  cr_error *err) {
  if (v >= lo && v <= hi) return 0;
  cr_error_set(err, CR_EINVAL, field, "must be in [%.15g, %.15g], got %.15g",
               lo, hi, v);
  return -1;
}

json_t *cr_json_merge(const json_t *base, const json_t *over) {
  if (!json_is_object(base) || !json_is_object(over))
    return json_deep_copy(over ? over : base);
  json_t *out = json_deep_copy(base);
  int ok = out != NULL;
  const char *key;
  json_t *value;
  json_object_foreach((json_t *)over, key, value) {
    if (!ok) break;
    json_t *mine = json_object_get(out, key);
    json_t *merged = (json_is_object(mine) && json_is_object(value))
                         ? cr_json_merge(mine, value)
                         : json_deep_copy(value);
    cr_json_set(out, key, merged, &ok);
  }
  return cr_json_done(out, ok);
}

const char *cr_spec_spelling(const json_t *obj, const char *path, const cr_spec_alias *a,
                             cr_error *err) {
  int has_new = json_object_get(obj, a->name) != NULL;
  if (!json_object_get(obj, a->old_name)) return a->name;
  if (!has_new) return a->old_name;
  char field[CR_PATH_MAX];
  cr_path_key(field, path, a->old_name);
  cr_error_set(err, CR_EINVAL, field, "is the old name of %s; give one of them, not both", a->name);
  return NULL;
}

/* The object at a dotted path below root ("" is root); NULL if absent. */
static json_t *object_at(json_t *root, const char *at) {
  json_t *obj = root;
  char seg[CR_PATH_MAX];
  while (obj && *at) {
    size_t n = strcspn(at, ".");
    snprintf(seg, sizeof seg, "%.*s", (int)n, at);
    obj = json_object_get(obj, seg);
    at += n + (at[n] == '.');
  }
  return json_is_object(obj) ? obj : NULL;
}

int cr_spec_respell_like(json_t *base, const json_t *params, const cr_spec_alias_site *sites) {
  for (const cr_spec_alias_site *site = sites; site->at; site++) {
    json_t *b = object_at(base, site->at), *p = object_at((json_t *)params, site->at);
    for (const cr_spec_alias *a = site->aliases; b && p && a->name; a++) {
      json_t *v = json_object_get(b, a->name);
      if (!v || !json_object_get(p, a->old_name)) continue;
      if (json_object_set(b, a->old_name, v) < 0 || json_object_del(b, a->name) < 0) return -1;
    }
  }
  return 0;
}
