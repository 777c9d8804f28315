/*
** spec_reader: typed, path-aware reading of JSON job specs.
**
** Every kind (landscape, flux_fit, dem, dem_sweep) validates its params with
** these helpers so that all errors read the same way:
**     params.flux_law.beta: must be > 0, got -1
** Readers return 0 on success and -1 with *err filled.  An absent optional key
** yields the default.  Numbers must be JSON numbers (not strings, not bools)
** and finite; integers must be JSON integers (or reals with no fraction).
*/
#ifndef CR_SPEC_READER_H
#define CR_SPEC_READER_H

#include <jansson.h>
#include <stddef.h>

#include "cr_error.h"

#define CR_PATH_MAX 256

/* "parent.key" (or "key" when parent is empty) and "parent[i]". */
void cr_path_key(char out[CR_PATH_MAX], const char *parent, const char *key);
void cr_path_index(char out[CR_PATH_MAX], const char *parent, size_t i);

/* obj must be an object whose keys all appear in the NULL-terminated list. */
int cr_spec_is_object(const json_t *obj, const char *path, cr_error *err);
int cr_spec_no_unknown_keys(const json_t *obj, const char *path,
                            const char *const *allowed, cr_error *err);

int cr_spec_number(const json_t *obj, const char *path, const char *key,
                   int required, double dflt, double *out, cr_error *err);
int cr_spec_integer(const json_t *obj, const char *path, const char *key,
                    int required, long long dflt, long long *out, cr_error *err);
int cr_spec_bool(const json_t *obj, const char *path, const char *key,
                 int required, int dflt, int *out, cr_error *err);
/* A string that must be one of choices (NULL-terminated); *index is its slot. */
int cr_spec_enum(const json_t *obj, const char *path, const char *key,
                 int required, const char *dflt, const char *const *choices,
                 int *index, cr_error *err);
/* An array of finite numbers, min_len..max_len long; *out is malloc'd (NULL
** when absent and optional). */
int cr_spec_number_array(const json_t *obj, const char *path, const char *key,
                         int required, size_t min_len, size_t max_len,
                         double **out, size_t *n, cr_error *err);
/* Sub-object or array, borrowed reference; NULL when absent and optional. */
int cr_spec_object(const json_t *obj, const char *path, const char *key,
                   int required, const json_t **out, cr_error *err);
int cr_spec_array(const json_t *obj, const char *path, const char *key,
                  int required, const json_t **out, cr_error *err);

/* Rules on an already-read value; field is the full path. */
int cr_rule_gt(double v, double bound, const char *field, cr_error *err);
int cr_rule_ge(double v, double bound, const char *field, cr_error *err);
int cr_rule_lt(double v, double bound, const char *field, cr_error *err);
int cr_rule_le(double v, double bound, const char *field, cr_error *err);
/* lo <= v <= hi */
int cr_rule_range(double v, double lo, double hi, const char *field, cr_error *err);
/* s is one of choices (NULL-terminated); *index is its slot.  Otherwise
** "FIELD: must be one of "a", "b", got "s"" (cr_spec_enum's words). */
int cr_rule_one_of(const char *s, const char *const *choices, const char *field,
                   int *index, cr_error *err);

/* A field renamed to carry its unit ("q_sc" -> "q_sc_m2_per_yr"); the old
** name stays accepted (docs/landscape.md, "Units in names"). */
typedef struct cr_spec_alias {
  const char *name;     /* the documented name */
  const char *old_name; /* accepted on input */
} cr_spec_alias;

/* The spelling obj uses for a: name, or old_name when only that is given
** (name when neither is); NULL with err set when both are.  Readers read
** the key it returns, so that an error names what the spec says. */
const char *cr_spec_spelling(const json_t *obj, const char *path, const cr_spec_alias *a,
                             cr_error *err);

/* Where renamed fields sit: a dotted path of objects below params
** ("flux_law", "glassy.fixed"; "" for params itself) and their aliases,
** ending with {NULL}. */
typedef struct cr_spec_alias_site {
  const char *at;
  const cr_spec_alias *aliases;
} cr_spec_alias_site;

/* Before a preset (base, the kind's own text, which uses the new names)
** is merged under a spec's params: each field the spec spells the old way
** is renamed so in base, so that the merge never holds both spellings. */
int cr_spec_respell_like(json_t *base, const json_t *params, const cr_spec_alias_site *sites);

/* Deep merge for presets: a new object, base's keys overridden by over's;
** nested objects merge, anything else (arrays included) is replaced. */
json_t *cr_json_merge(const json_t *base, const json_t *over);

#endif
