/*
** http_events: sends an event stream (events.h) as a libmicrohttpd
** callback response.  A stream with nothing to send suspends its
** connection, so an idle page costs no MHD thread and no polling; the hub
** resumes it when there is an event or a keep-alive comment to write.
*/
#ifndef CREEPD_HTTP_EVENTS_H
#define CREEPD_HTTP_EVENTS_H

#include <microhttpd.h>

#include "api.h"

/* The response for rs->stream (taken from rs); NULL on failure (the stream
** is closed). */
struct MHD_Response *http_events_response(struct MHD_Connection *c, api_response *rs);

/* events_check_fn of the daemon: authorization still resolves to user_id. */
int http_events_still_allowed(const char *authorization, int64_t user_id);

#endif
