/*
** job_json: store row -> API job object (see job_json.h).
*/
#include "job_json.h"

#include <stdio.h>

#include "json_build.h"
#include "path_scrub.h"
#include "timeutil.h"

static json_t *timestamp(int64_t ms) {
  if (ms <= 0) return json_null();
  char text[32];
  time_format_rfc3339(ms, text);
  return json_string(text);
}

static json_t *error_object(const job_row *r) {
  if (!r->error_code[0]) return json_null();
  /* Where an engine's error becomes the API's: its server paths go. */
  char message[1024];
  path_scrub(r->error_message ? r->error_message : r->error_code, message, sizeof message);
  json_t *e = json_pack("{s:s, s:s}", "code", r->error_code, "message", message);
  int ok = e != NULL;
  if (r->error_field[0]) cr_json_set(e, "field", json_string(r->error_field), &ok);
  return cr_json_done(e, ok);
}

static json_t *links(int64_t id) {
  char self[48], result[64], h5[64];
  snprintf(self, sizeof self, "/v1/jobs/%lld", (long long)id);
  snprintf(result, sizeof result, "%s/result", self);
  snprintf(h5, sizeof h5, "%s/result.h5", self);
  return json_pack("{s:s, s:s, s:s}", "self", self, "result", result, "result_h5", h5);
}

/* The store wrote the text from valid JSON, so NULL here is out of memory. */
static json_t *parsed(const char *text) {
  return text ? json_loads(text, 0, NULL) : json_object();
}

/* A kind's detailed progress (a sweep: phase, workers, angles[]) joins the
** plain fields; the plain ones win.  -1 when out of memory. */
static int add_detail(json_t *progress, const char *detail) {
  if (!detail) return 0;
  json_t *d = json_loads(detail, 0, NULL);
  int ok = d != NULL;
  const char *key;
  json_t *v;
  if (json_is_object(d))
    json_object_foreach(d, key, v)
      if (ok && !json_object_get(progress, key) && json_object_set(progress, key, v) != 0)
        ok = 0;
  json_decref(d);
  return ok ? 0 : -1;
}

json_t *job_to_json(const job_row *r, int full) {
  json_t *progress = json_pack(
      "{s:f, s:s, s:o}", "fraction", r->progress_fraction, "message",
      r->progress_message, "eta_s",
      r->has_eta ? json_real(r->eta_s < 0 ? 0 : r->eta_s) : json_null());
  if (!progress || add_detail(progress, r->progress_detail) < 0) {
    json_decref(progress);
    return NULL;
  }
  json_t *j = json_pack(
      "{s:I, s:s, s:o, s:i, s:s, s:o, s:o, s:o, s:o}", "id", (json_int_t)r->id,
      "kind", r->kind, "name", r->name ? json_string(r->name) : json_null(),
      "priority", r->priority, "state", job_state_name(r->state), "progress",
      progress, "created_at",
      timestamp(r->created_at_ms), "started_at", timestamp(r->started_at_ms),
      "finished_at", timestamp(r->finished_at_ms));
  int ok = j != NULL;
  if (full) {
    cr_json_set(j, "spec", parsed(r->spec), &ok);
    cr_json_set(j, "params", parsed(r->params), &ok);
    cr_json_set(j, "after", r->after ? parsed(r->after) : json_array(), &ok);
    cr_json_set(j, "queue_position",
                r->queue_position > 0 ? json_integer(r->queue_position) : json_null(), &ok);
  }
  cr_json_set(j, "spec_hash", json_string(r->spec_hash), &ok);
  cr_json_set(j, "error", error_object(r), &ok);
  cr_json_set(j, "reused_from", r->reused_from > 0 ? json_integer(r->reused_from) : json_null(),
              &ok);
  cr_json_set(j, "owner", r->owner[0] ? json_string(r->owner) : json_null(), &ok);
  cr_json_set(j, "shared", json_boolean(r->shared), &ok);
  cr_json_set(j, "purged_at", timestamp(r->purged_at_ms), &ok);
  cr_json_set(j, "links", links(r->id), &ok);
  return cr_json_done(j, ok);
}
