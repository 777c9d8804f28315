/*
** api_events: GET /v1/events, the caller's stream of job changes
** (docs/web.md, "The event stream").  The answer is the open stream; http.c
** sends it with http_events.c.  Over a limit the answer is 429 naming it.
*/
#include "api.h"

#include "events.h"
#include "http_errors.h"

void api_events(const api_request *rq, api_response *rs) {
  events_stream *s = NULL;
  switch (events_stream_open(rq->caller, rq->last_event_id, &s)) {
  case EVENTS_OK:
    rs->status = 200;
    rs->stream = s;
    rs->content_type = "text/event-stream";
    return;
  case EVENTS_TOO_MANY_FOR_USER:
    api_error(rs, 429, "too_many_streams", NULL,
              "you have max_event_streams_per_user event streams open; close one first");
    break;
  case EVENTS_TOO_MANY:
    api_error(rs, 429, "too_many_streams", NULL,
              "the daemon has max_event_streams event streams open; try again later");
    break;
  case EVENTS_STOPPING:
    api_error(rs, 503, "stopping", NULL, "the daemon is stopping");
    break;
  case EVENTS_NOMEM:
    api_error(rs, 500, "internal_error", NULL, "out of memory");
    return;
  }
  rs->retry_after_s = 10;
}
