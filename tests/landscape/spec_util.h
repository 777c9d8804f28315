/*
** spec_util: shared by the landscape test programs: read a spec file and
** find its kind (landscape or flux_fit).
*/
#ifndef CR_TEST_SPEC_UTIL_H
#define CR_TEST_SPEC_UTIL_H

#include <jansson.h>
#include <stdio.h>
#include <string.h>

#include "cr_error.h"
#include "flux_fit_kind.h"
#include "kind.h"
#include "landscape_kind.h"
#include "spec_reader.h"

static inline const cr_kind *spec_kind(const char *name) {
  if (name && strcmp(name, "landscape") == 0) return &cr_kind_landscape;
  if (name && strcmp(name, "flux_fit") == 0) return &cr_kind_flux_fit;
  return NULL;
}

/* Checks the spec envelope {"kind", "name"?, "priority"?, "reuse"?,
** "preset"?, "params"} as the schema does, then validates the params.
** Returns canonical params or NULL with *err. */
static inline json_t *spec_validate(const json_t *spec, const cr_kind **kind,
                                    cr_error *err) {
  static const char *const keys[] = {"kind", "name", "priority", "reuse",
                                     "preset", "params", NULL};
  static const char *const kinds[] = {"landscape", "flux_fit", NULL};
  int k;
  if (cr_spec_is_object(spec, "", err) < 0 ||
      cr_spec_no_unknown_keys(spec, "", keys, err) < 0 ||
      cr_spec_enum(spec, "", "kind", 1, NULL, kinds, &k, err) < 0)
    return NULL;
  *kind = spec_kind(kinds[k]);
  const json_t *name = json_object_get(spec, "name");
  const json_t *prio = json_object_get(spec, "priority");
  const json_t *reuse = json_object_get(spec, "reuse");
  const json_t *preset = json_object_get(spec, "preset");
  const json_t *params = json_object_get(spec, "params");
  if (name && !json_is_string(name))
    return cr_error_set(err, CR_EINVAL, "name", "must be a string"), NULL;
  if (prio && !json_is_integer(prio))
    return cr_error_set(err, CR_EINVAL, "priority", "must be an integer"), NULL;
  if (reuse && !json_is_boolean(reuse))
    return cr_error_set(err, CR_EINVAL, "reuse", "must be a boolean"), NULL;
  if (preset && !json_is_string(preset))
    return cr_error_set(err, CR_EINVAL, "preset", "must be a string"), NULL;
  if (params && !json_is_object(params))
    return cr_error_set(err, CR_EINVAL, "params", "must be an object"), NULL;
  cr_spec_opts opts = {.allow_paths = 0};
  return (*kind)->validate(params, preset ? json_string_value(preset) : NULL,
                           &opts, err);
}

/* Reads the spec file at path and validates it (spec_validate).  NULL with
** *unreadable = 1 (the reason on stderr) if it is not JSON, else NULL with
** *err if it is invalid. */
static inline json_t *spec_file_validate(const char *path, const cr_kind **kind,
                                         int *unreadable, cr_error *err) {
  json_error_t jerr;
  json_t *spec = json_load_file(path, 0, &jerr);
  *unreadable = !spec;
  if (!spec) {
    fprintf(stderr, "%s:%d: %s\n", path, jerr.line, jerr.text);
    return NULL;
  }
  cr_error_clear(err);
  *kind = NULL;
  json_t *params = spec_validate(spec, kind, err);
  json_decref(spec);
  return params;
}

#endif
