/*
** api_events: GET /v1/events, the caller's stream of job changes
** (docs/web.md, "The event stream").  The answer is the open stream; http.c
** sends it with http_events.c.  Over a stream limit the answer is 429,
** naming the limit as the quotas do (limit, limit_value).
*/
#include "api.h"

#include "events.h"
#include "http_errors.h"
#include "json_build.h"

static void too_many(api_response *rs, const char *limit, int value, const char *whose) {
  api_error(rs, 429, "too_many_requests", NULL,
            "%s %d event streams open, the limit of %s = %d; close one (a tab) first", whose,
            value, limit, value);
  rs->retry_after_s = 10;
  json_t *e = json_object_get(rs->json, "error");
  int ok = e != NULL;
  cr_json_set(e, "limit", json_string(limit), &ok);
  cr_json_set(e, "limit_value", json_integer(value), &ok);
  if (!ok) api_error(rs, 500, "internal_error", NULL, "out of memory");
}

void api_events(const api_request *rq, api_response *rs) {
  events_stream *s = NULL;
  int total = 0, per_user = 0;
  events_limits(&total, &per_user);
  switch (events_stream_open(rq->caller, rq->last_event_id, &s)) {
  case EVENTS_OK:
    rs->status = 200;
    rs->stream = s;
    rs->content_type = "text/event-stream";
    return;
  case EVENTS_TOO_MANY_FOR_USER:
    too_many(rs, "max_event_streams_per_user", per_user, "you have");
    return;
  case EVENTS_TOO_MANY:
    too_many(rs, "max_event_streams", total, "the daemon has");
    return;
  case EVENTS_STOPPING:
    api_error(rs, 503, "unavailable", NULL, "creepd is shutting down; connect again later");
    return;
  case EVENTS_NOMEM:
    api_error(rs, 500, "internal_error", NULL, "out of memory");
    return;
  }
}
