/*
** http: libmicrohttpd set-up and the glue between MHD callbacks and api.c.
**
** MHD runs its own epoll loop on a small thread pool
** (MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_EPOLL) without a listening
** socket of its own: http_gate.c accepts, checks each request head and hands
** the connection over (MHD_add_connection).  Each answer closes its
** connection, so that every request passes the gate.  Request bodies are
** accumulated by us up to max_body_bytes (the gate answers 413 for a
** larger declared Content-Length, and reads chunked bodies itself,
** http_relay.h) within body_timeout_s; state-changing requests from a
** foreign Origin get 403.
** Handlers only validate and enqueue, and file bodies are streamed from disk,
** so slow clients never hold a worker and the pool stays responsive.
*/
#ifndef CREEPD_HTTP_H
#define CREEPD_HTTP_H

#include "config.h"

/* Starts serving; returns 0 and the bound port (useful with port 0). */
int http_start(const creepd_config *cfg, int *bound_port);
/* Stops accepting and closes connections (in-flight handlers finish). */
void http_stop(void);

#endif
