/*
** landscape_presets: the named parameter sets of the landscape kind, and how
** a spec's params override them.  Values and their provenance (paper or
** assumed) are documented in docs/landscape.md; keep the two in step.
*/
#include <string.h>

#include "json_build.h"
#include "landscape_params.h"
#include "spec_reader.h"

/* Fig. 5 and S8: Oregon Coast Range, 20 Myr of uplift from a flat start. */
static const char OCR_FIG5[] =
    "{\"length_m\": 40.0, \"cells\": 40, \"base_level_m\": 0.0,"
    " \"density_ratio\": 2.0,"
    " \"schedule\": [{\"duration_yr\": 2.0e7, \"uplift_m_per_yr\": 7.5e-5}],"
    " \"flux_law\": {\"type\": \"glassy\", \"S_c\": 0.5, \"q_sc\": 2.0e-3,"
    "               \"A\": 222.0, \"beta\": 2.5, \"creep_form\": \"zero_at_flat\"},"
    " \"initial\": {\"type\": \"flat\"}, \"scheme\": \"implicit\","
    " \"snapshots_yr\": [1.0e5, 1.0e6, 2.0e7], \"stop_at_steady\": false}";

/* Fig. S7: Santa Ynez Valley, 25 kyr of uplift then 16.5 kyr without. */
static const char SANTA_YNEZ_FIGS7[] =
    "{\"length_m\": 30.0, \"cells\": 40, \"base_level_m\": 0.0,"
    " \"density_ratio\": 2.0,"
    " \"schedule\": [{\"duration_yr\": 25000.0, \"uplift_m_per_yr\": 5.0e-4},"
    "              {\"duration_yr\": 16500.0, \"uplift_m_per_yr\": 0.0}],"
    " \"flux_law\": {\"type\": \"glassy\", \"S_c\": 0.513, \"q_sc\": 1.11e-4,"
    "               \"A\": 9010.0, \"beta\": 1.5, \"creep_form\": \"zero_at_flat\"},"
    " \"initial\": {\"type\": \"flat\"}, \"scheme\": \"implicit\","
    " \"snapshots_yr\": [25000.0, 41500.0], \"stop_at_steady\": false}";

json_t *cr_landscape_preset(const char *name) {
  const char *text = NULL;
  if (name && strcmp(name, "ocr-fig5") == 0) text = OCR_FIG5;
  if (name && strcmp(name, "santa-ynez-figS7") == 0) text = SANTA_YNEZ_FIGS7;
  return text ? json_loads(text, 0, NULL) : NULL;
}

static const char *type_of(const json_t *obj) {
  return json_string_value(json_object_get(obj, "type"));
}

/* A law of another type shares no parameters with the preset's law, and an
** initial profile or observed profile is one thing: those replace. */
static int replaces(const json_t *base, const json_t *over, const char *key) {
  const json_t *b = json_object_get(base, key), *o = json_object_get(over, key);
  if (!o) return 0;
  if (strcmp(key, "flux_law") != 0) return 1;
  const char *tb = type_of(b), *to = type_of(o);
  return to && (!tb || strcmp(tb, to) != 0);
}

json_t *cr_landscape_apply_preset(const json_t *params, const char *preset,
                                  cr_error *err) {
  if (!preset) {
    if (!params) return cr_error_set(err, CR_EINVAL, "params", "is required"), NULL;
    json_t *copy = json_deep_copy(params);
    if (!copy) cr_error_set(err, CR_ENOMEM, "params", "out of memory");
    return copy;
  }
  json_t *base = cr_landscape_preset(preset);
  if (!base) {
    cr_error_set(err, CR_EINVAL, "preset",
                 "must be one of \"ocr-fig5\", \"santa-ynez-figS7\", got "
                 "\"%.64s\"",
                 preset);
    return NULL;
  }
  if (!params) return base;
  if (cr_spec_is_object(params, "params", err) < 0) {
    json_decref(base);
    return NULL;
  }
  json_t *merged = cr_json_merge(base, params);
  static const char *const whole[] = {"flux_law", "initial", "observed", NULL};
  int ok = merged != NULL;
  for (int i = 0; ok && whole[i]; i++)
    if (replaces(base, params, whole[i]))
      cr_json_set(merged, whole[i], json_deep_copy(json_object_get(params, whole[i])), &ok);
  merged = cr_json_done(merged, ok);
  json_decref(base);
  if (!merged) cr_error_set(err, CR_ENOMEM, "params", "out of memory");
  return merged;
}
