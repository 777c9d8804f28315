/*
** null_reasons: the test of issue 18's rule "a reason next to every null"
** on a whole result JSON.  A null member KEY of an object needs a string
** KEY_reason beside it; a null entry NAME of a map of numbers (a flux fit's
** sigma, interval_1sigma) needs MAP_reason.NAME beside the map.  Nulls
** inside arrays (a profile's empty bins, a curve beyond S_c) are the
** documented exception: their rule is said once in docs, not per element.
** A null KEY_reason itself (steady_state_exact_reason beside an exact
** steady state) says there is nothing to explain.
*/
#ifndef TESTS_NULL_REASONS_H
#define TESTS_NULL_REASONS_H

#include <jansson.h>
#include <stdio.h>
#include <string.h>

/* Appends the dotted path of each null without a reason to out (n bytes);
** returns how many there are. */
static inline int null_reasons_missing(const json_t *v, const char *path,
                                       const json_t *map_reasons, char *out, size_t n) {
  int missing = 0;
  char sub[512], name[160];
  if (json_is_object(v)) {
    const char *key;
    const json_t *m;
    json_object_foreach((json_t *)v, key, m) {
      snprintf(sub, sizeof sub, "%s%s%s", path, path[0] ? "." : "", key);
      snprintf(name, sizeof name, "%s_reason", key);
      /* a null KEY_reason: KEY is there, nothing to explain */
      size_t kl = strlen(key);
      int is_reason = kl > 7 && !strcmp(key + kl - 7, "_reason");
      if (json_is_null(m) && !is_reason) {
        int has = json_is_string(json_object_get(v, name)) ||
                  json_is_string(json_object_get(map_reasons, key));
        if (!has) {
          size_t len = strlen(out);
          snprintf(out + len, n - len, "%s ", sub);
          missing++;
        }
      } else {
        missing += null_reasons_missing(m, sub, json_object_get(v, name), out, n);
      }
    }
  } else if (json_is_array(v)) {
    size_t i;
    const json_t *e;
    json_array_foreach(v, i, e) {
      if (!json_is_object(e)) continue;
      snprintf(sub, sizeof sub, "%s[%zu]", path, i);
      missing += null_reasons_missing(e, sub, NULL, out, n);
    }
  }
  return missing;
}

#endif
