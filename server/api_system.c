/*
** api_system: /v1/health, /v1/version and /metrics.
*/
#include <stdlib.h>

#include "api.h"
#include "http_errors.h"
#include "json_build.h"
#include "kinds.h"
#include "metrics.h"
#include "store.h"
#include "worker.h"

void api_health(api_response *rs) {
  int64_t depth = 0;
  if (store_queue_depth(&depth) < 0) {
    api_error(rs, 500, "internal_error", NULL, "the store cannot be read");
    return;
  }
  rs->json = json_pack("{s:s, s:i, s:i, s:I}", "status", "ok", "workers",
                       workers_total(), "workers_busy", workers_busy(),
                       "queue_depth", (json_int_t)depth);
  rs->status = rs->json ? 200 : 500;
}

void api_version(api_response *rs) {
  json_t *kinds = json_array();
  int ok = kinds != NULL;
  for (size_t i = 0; ok && i < kinds_count(); i++) {
    unsigned flags;
    const cr_kind *k = kinds_at(i, &flags);
    if (!(flags & KIND_CLI_ONLY)) cr_json_append(kinds, json_string(k->name), &ok);
  }
  kinds = cr_json_done(kinds, ok); /* NULL: the json_pack below fails, 500 */
  rs->json = json_pack("{s:s, s:s, s:s, s:o}", "name", "creepd", "version",
                       CREEPD_VERSION, "api", "v1", "kinds", kinds);
  rs->status = rs->json ? 200 : 500;
}

void api_metrics(api_response *rs) {
  rs->text = metrics_render(&rs->text_len);
  if (!rs->text) {
    api_error(rs, 500, "internal_error", NULL, "out of memory");
    return;
  }
  rs->content_type = "text/plain; version=0.0.4; charset=utf-8";
  rs->status = 200;
}
