/*
** json_build: checked steps for code that builds a JSON object or array
** one member at a time.  Each call takes the reference to value (as
** jansson's _new functions do, on failure too) and clears *ok when the step
** fails: value NULL from a failed constructor (out of memory, or json_real
** of a NaN), or jansson out of memory.  A builder starts with ok = 1, makes
** all its steps and checks ok once: a half-built object never escapes.
*/
#ifndef CR_JSON_BUILD_H
#define CR_JSON_BUILD_H

#include <jansson.h>

static inline void cr_json_set(json_t *obj, const char *key, json_t *value, int *ok) {
  if (json_object_set_new(obj, key, value) != 0) *ok = 0;
}

static inline void cr_json_append(json_t *arr, json_t *value, int *ok) {
  if (json_array_append_new(arr, value) != 0) *ok = 0;
}

/* obj when every step went well, else NULL (obj released). */
static inline json_t *cr_json_done(json_t *obj, int ok) {
  if (ok) return obj;
  json_decref(obj);
  return NULL;
}

#endif
