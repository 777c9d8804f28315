/*
** presets: looking up a kind's preset and laying a spec's params over it
** (see presets.h).
*/
#include "presets.h"

#include <string.h>

#include "json_build.h"
#include "spec_reader.h"

static int listed(const char *const *list, const char *key) {
  for (size_t i = 0; list && list[i]; i++)
    if (strcmp(list[i], key) == 0) return 1;
  return 0;
}

json_t *cr_preset_params(const cr_preset_table *t, const char *name) {
  for (size_t i = 0; name && t->names[i]; i++)
    if (strcmp(t->names[i], name) == 0) return json_loads(t->params[i], 0, NULL);
  return NULL;
}

static const char *type_of(const json_t *obj) {
  return json_string_value(json_object_get(obj, "type"));
}

/* Does over's member key replace base's whole instead of merging into it? */
static int replaces(const cr_preset_table *t, const json_t *base,
                    const json_t *over, const char *key) {
  if (listed(t->whole, key)) return 1;
  if (!listed(t->typed, key)) return 0;
  const char *tb = type_of(json_object_get(base, key));
  const char *to = type_of(json_object_get(over, key));
  return to && (!tb || strcmp(tb, to) != 0);
}

json_t *cr_preset_apply(const cr_preset_table *t, const json_t *params,
                        const char *name, cr_error *err) {
  if (!name) {
    if (!params) return cr_error_set(err, CR_EINVAL, "params", "is required"), NULL;
    json_t *copy = json_deep_copy(params);
    if (!copy) cr_error_set(err, CR_ENOMEM, "params", "out of memory");
    return copy;
  }
  int slot;
  if (cr_rule_one_of(name, t->names, "preset", &slot, err) < 0) return NULL;
  json_t *base = json_loads(t->params[slot], 0, NULL);
  if (!base) {
    cr_error_set(err, CR_EINTERNAL, "preset", "preset \"%s\" does not load", name);
    return NULL;
  }
  if (!params) return base;
  if (cr_spec_is_object(params, "params", err) < 0) {
    json_decref(base);
    return NULL;
  }
  if (t->aliases && cr_spec_respell_like(base, params, t->aliases) < 0) {
    json_decref(base);
    cr_error_set(err, CR_ENOMEM, "params", "out of memory");
    return NULL;
  }
  json_t *merged = cr_json_merge(base, params);
  int ok = merged != NULL;
  const char *key;
  json_t *value;
  json_object_foreach((json_t *)params, key, value) {
    if (ok && replaces(t, base, params, key))
      cr_json_set(merged, key, json_deep_copy(value), &ok);
  }
  merged = cr_json_done(merged, ok);
  json_decref(base);
  if (!merged) cr_error_set(err, CR_ENOMEM, "params", "out of memory");
  return merged;
}
