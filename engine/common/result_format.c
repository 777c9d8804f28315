/*
** result_format: shared pieces of the kinds' creepctl summaries (see
** result_format.h).
*/
#include "result_format.h"

#include <string.h>

void cr_format_number(char *buf, size_t n, const json_t *v) {
  if (json_is_integer(v)) snprintf(buf, n, "%lld", (long long)json_integer_value(v));
  else if (json_is_real(v)) snprintf(buf, n, "%.6g", json_real_value(v));
  else if (json_is_true(v)) snprintf(buf, n, "yes");
  else if (json_is_false(v)) snprintf(buf, n, "no");
  else if (json_is_string(v)) snprintf(buf, n, "%s", json_string_value(v));
  else snprintf(buf, n, "-");
}

void cr_format_row(FILE *out, const char *label, const char *value) {
  fprintf(out, "  %-20s %s\n", label, value);
}

void cr_format_row_number(FILE *out, const char *label, const json_t *v, const char *unit) {
  char buf[64];
  cr_format_number(buf, sizeof buf, v);
  if (json_is_number(v) && unit && *unit) {
    size_t n = strlen(buf);
    snprintf(buf + n, sizeof buf - n, " %s", unit);
  }
  cr_format_row(out, label, buf);
}

void cr_result_reason_if_null(json_t *obj, const char *key, const char *reason, int *ok) {
  if (!*ok || !json_is_null(json_object_get(obj, key)) || !reason) return;
  char name[128];
  snprintf(name, sizeof name, "%s_reason", key);
  if (json_object_set_new(obj, name, json_string(reason)) != 0) *ok = 0;
}

void cr_format_measured(char *buf, size_t n, const json_t *obj, const char *key) {
  char name[128];
  snprintf(name, sizeof name, "%s_reason", key);
  const char *reason = json_string_value(json_object_get(obj, name));
  if (json_is_null(json_object_get(obj, key)) && reason) snprintf(buf, n, "- (%s)", reason);
  else cr_format_number(buf, n, json_object_get(obj, key));
}
