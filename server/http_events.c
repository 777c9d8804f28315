/*
** http_events: an event stream over MHD (see http_events.h).
**
** MHD calls the reader when the socket can take more.  The reader returns
** 0 only after suspending the connection (the hub's park callback, under
** its lock), so MHD never polls it; the wake callback resumes it.  When
** the client goes away MHD fails the next write (an event or keep-alive
** comment), ends the response and calls free_stream: a closed tab's
** connection is freed within about two keep-alive periods.  The stream
** keeps its Authorization header: a revoked or replaced token ends it.
*/
#include "http_events.h"

#include <stdlib.h>

#include "auth.h"
#include "events.h"
#include "log.h"

typedef struct sse_conn {
  events_stream *stream;
  struct MHD_Connection *conn;
} sse_conn;

static void park(void *arg) { MHD_suspend_connection(((sse_conn *)arg)->conn); }
static void wake(void *arg) { MHD_resume_connection(((sse_conn *)arg)->conn); }

static ssize_t read_stream(void *cls, uint64_t pos, char *buf, size_t max) {
  (void)pos;
  sse_conn *x = cls;
  ssize_t n = events_stream_read(x->stream, buf, max, park, x);
  return n < 0 ? MHD_CONTENT_READER_END_OF_STREAM : n;
}

/* events_check_fn: the token still names the user the stream is for. */
int http_events_still_allowed(const char *authorization, int64_t user_id) {
  user_info u;
  auth_result r = auth_resolve(authorization, &u);
  /* A store that cannot be read now is no revocation: checked again later. */
  return r == AUTH_ERROR || (r == AUTH_OK && u.id == user_id);
}

static void free_stream(void *cls) {
  sse_conn *x = cls;
  events_stream_close(x->stream);
  free(x);
}

struct MHD_Response *http_events_response(struct MHD_Connection *c, api_response *rs) {
  sse_conn *x = calloc(1, sizeof *x);
  events_stream *s = rs->stream;
  rs->stream = NULL;
  if (!x) {
    events_stream_close(s);
    return NULL;
  }
  x->stream = s;
  x->conn = c;
  events_stream_set_wake(s, wake, x);
  /* A caller of the Unix socket has no header: its streams are not rechecked. */
  const char *auth = MHD_lookup_connection_value(c, MHD_HEADER_KIND, MHD_HTTP_HEADER_AUTHORIZATION);
  if (events_stream_set_credential(s, auth) < 0) {
    free_stream(x);
    return NULL;
  }
  struct MHD_Response *resp =
      MHD_create_response_from_callback(MHD_SIZE_UNKNOWN, 4096, read_stream, x, free_stream);
  if (!resp) {
    log_error(0, "http: cannot create an event stream response");
    free_stream(x);
  }
  return resp;
}
