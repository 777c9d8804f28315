/*
** fuzz_spec: libFuzzer harness of the spec validators of the three job
** kinds the daemon serves (landscape, flux_fit, dem_sweep), as
** submission.c calls them.  The first byte picks the kind; the rest is
** JSON: an object with "params" (and "preset") is an envelope, any other
** value is the params.  A validator must answer canonical params or an
** error with a field, never crash, leak or hang.
*/
#include <jansson.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "flux_fit_kind.h"
#include "landscape_kind.h"
#include "sweep_kind.h"

static const cr_kind *const kinds[] = {&cr_kind_landscape, &cr_kind_flux_fit,
                                       &cr_kind_dem_sweep};

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size < 1) return 0;
  const cr_kind *kind = kinds[data[0] % 3];
  json_error_t jerr;
  json_t *doc = json_loadb((const char *)data + 1, size - 1,
                           JSON_REJECT_DUPLICATES | JSON_DISABLE_EOF_CHECK, &jerr);
  if (!doc) return 0;
  const json_t *params = doc;
  const char *preset = NULL;
  if (json_is_object(doc) && json_object_get(doc, "params")) {
    params = json_object_get(doc, "params");
    preset = json_string_value(json_object_get(doc, "preset"));
  }
  cr_spec_opts opts = {.allow_paths = 0};
  cr_error err;
  cr_error_clear(&err);
  json_t *canonical = kind->validate(params, preset, &opts, &err);
  if (!canonical && err.code == CR_OK) abort(); /* refused without saying why */
  if (canonical) {
    /* canonical params validate to themselves (what is hashed is run) */
    cr_error again;
    cr_error_clear(&again);
    json_t *twice = kind->validate(canonical, NULL, &opts, &again);
    if (!twice || !json_equal(twice, canonical)) abort();
    json_decref(twice);
  }
  json_decref(canonical);
  json_decref(doc);
  return 0;
}
