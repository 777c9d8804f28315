/*
** api_summary: GET /v1/jobs/{id}/summary, a succeeded job's result as
** `creepctl result` prints it (the kind's cr_kind.format_result), as plain
** text, for the web page.  The same checks as GET /v1/jobs/{id}/result
** (404 for others' jobs, 409 before success) answer first.
*/
#include <stdio.h>
#include <stdlib.h>

#include "api.h"
#include "http_errors.h"
#include "kinds.h"

/* The summary parses the whole result; results over this are refused (409)
** rather than loaded per request (creepctl and the web page then show the
** downloads).  Landscape and sweep results within the validation limits of
** docs/daemon.md are far smaller. */
#define SUMMARY_MAX_RESULT_BYTES ((int64_t)64 << 20)

void api_job_summary(const api_request *rq, int64_t id, api_response *rs) {
  json_t *result = api_job_result_json(rq, id, SUMMARY_MAX_RESULT_BYTES, rs);
  if (!result) return;
  const cr_kind *k = kinds_find(json_string_value(json_object_get(result, "kind")), NULL);
  char *text = NULL;
  size_t len = 0;
  FILE *out = open_memstream(&text, &len);
  if (out) {
    if (k && k->format_result) k->format_result(result, out);
    else json_dumpf(result, out, JSON_INDENT(2));
    if (fclose(out) != 0) {
      free(text);
      text = NULL;
    }
  }
  json_decref(result);
  if (!text) {
    api_error(rs, 500, "internal_error", NULL, "out of memory");
    return;
  }
  rs->status = 200;
  rs->text = text;
  rs->text_len = len;
  rs->content_type = "text/plain; charset=utf-8";
}
