/*
** api_system: /v1/health, /v1/version and /metrics.
*/
#include <stdlib.h>

#include "api.h"
#include "disk_health.h"
#include "http_errors.h"
#include "json_build.h"
#include "kinds.h"
#include "metrics.h"
#include "store.h"
#include "worker.h"

void api_health(api_response *rs) {
  int64_t depth = 0;
  disk_status disk;
  disk_health_check(&disk);
  /* A store that cannot be read is a 500, unless the disk says why. */
  int have_depth = store_queue_depth(&depth) == 0;
  if (!have_depth && disk.problem == DISK_OK) {
    api_error(rs, 500, "internal_error", NULL, "the store cannot be read");
    return;
  }
  rs->json = json_pack("{s:s, s:i, s:i, s:o, s:{s:s, s:I, s:I}}", "status",
                       disk.problem == DISK_OK ? "ok" : "degraded", "workers",
                       workers_total(), "workers_busy", workers_busy(), "queue_depth",
                       have_depth ? json_integer((json_int_t)depth) : json_null(), "disk", "status",
                       disk_problem_name(disk.problem), "free_bytes",
                       (json_int_t)disk.free_bytes, "min_free_bytes",
                       (json_int_t)disk_health_min_free_bytes());
  int ok = rs->json != NULL;
  /* Degraded is 503, what a load balancer or supervisor acts on. */
  if (disk.problem != DISK_OK)
    cr_json_set(json_object_get(rs->json, "disk"), "message", json_string(disk.message), &ok);
  rs->status = !ok ? 500 : disk.problem == DISK_OK ? 200 : 503;
  if (!ok) api_error(rs, 500, "internal_error", NULL, "out of memory");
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
