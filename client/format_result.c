/*
** format_result: readable result summaries (see format.h).  Each kind
** writes its own (cr_kind.format_result, next to the kind in its engine);
** creepctl finds it through the kind registry, so adding a kind touches no
** file here.  A kind without one, or not built in, is printed as indented
** JSON.
*/
#include "format.h"
#include "kinds.h"

void ctl_format_result(FILE *out, const char *kind, const json_t *result) {
  if (!kind) kind = json_string_value(json_object_get(result, "kind"));
  kinds_init();
  const cr_kind *k = kind ? kinds_find(kind, NULL) : NULL;
  if (k && k->format_result && json_is_object(result)) {
    k->format_result(result, out);
    return;
  }
  ctl_format_json(out, result);
}
