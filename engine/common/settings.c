/*
** settings: a kind's limits from the daemon's settings (see settings.h).
*/
#include "settings.h"

int cr_settings_number(const json_t *settings, const char *key, double *out,
                       cr_error *err) {
  const json_t *v = settings ? json_object_get(settings, key) : NULL;
  if (!v) return 0;
  if (!json_is_number(v))
    return cr_error_set(err, CR_EINVAL, key, "%s must be a number", key), -1;
  *out = json_number_value(v);
  return 0;
}
