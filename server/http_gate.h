/*
** http_gate: the front of the HTTP server.  It accepts every connection
** itself and holds it until its request head is complete, then hands it to
** libmicrohttpd (MHD_add_connection).  While it holds a connection it
** enforces what MHD 0.9.75 cannot:
**   - a total deadline for the head (headers_timeout_s), not an idle timer
**     that one byte every 20 s resets;
**   - a global and a per-address connection limit that shed the newest idle
**     connection (one still sending its head; of the busiest address when
**     the global limit is hit) to admit a new one, so that a flood of slow
**     clients cannot lock out others, /v1/health included;
**   - the strict head check of http_head.c, a bounded head size, and the
**     body limits of a declared Content-Length;
**   - for a chunked body, its syntax, its limit and its deadline: such a
**     request is relayed through a socketpair (http_relay.h), so that MHD
**     reads only chunks the gate wrote;
** and answers each refusal with the JSON error object (MHD's own error
** pages are HTML), then drains what the client still sends for a moment
** before closing, so that it reads the answer instead of a reset.
** Each answer closes its connection (http.c adds "Connection: close"), so
** every request passes here.  Over TLS the gate is the TLS server
** (http_tls.h): it decrypts the head itself, applies all of the above to
** it, and relays every TLS request to MHD in plaintext (http_relay.h), so
** that each refusal is the JSON error object over TLS too.
*/
#ifndef CREEPD_HTTP_GATE_H
#define CREEPD_HTTP_GATE_H

#include <microhttpd.h>
#include <stddef.h>

#include "api.h"

typedef struct gate_limits {
  int headers_timeout_s;
  int connection_limit;          /* all connections, held here or by MHD */
  int per_ip_connection_limit;   /* of one address (Unix-socket peers: none) */
  size_t max_header_bytes;
  size_t max_body_bytes, max_upload_bytes;
  int body_timeout_s;            /* a relayed chunked body's (http_relay.h) */
  int idle_timeout_s;            /* a relay on which nothing moves is closed */
} gate_limits;

typedef struct gate_listener {
  int fd;                        /* listening, owned by the gate from here on */
  struct MHD_Daemon *mhd;        /* started with MHD_USE_NO_LISTEN_SOCKET, plaintext */
  int tls;                       /* the gate terminates TLS (tls_gate_init first) */
} gate_listener;

/* Starts the gate's thread on n listeners (at most 2). */
int gate_start(const gate_limits *lim, const gate_listener *ls, int n);
/* Stops accepting and closes the connections still held (before MHD stops). */
void gate_stop(void);

/* Answers rs (an error) on fd, a duplicate of an MHD connection's socket
** that the caller gives away, then drains and closes it as the gate does
** its own refusals: for an answer MHD 0.9.75 cannot queue (in the middle of
** a body).  Plain connections only; frees rs.  Any thread. */
void gate_refuse_fd(int fd, api_response *rs);

/* MHD_OPTION_NOTIFY_CONNECTION: counts the connections MHD holds, by address. */
void gate_notify_connection(void *cls, struct MHD_Connection *c, void **socket_context,
                            enum MHD_ConnectionNotificationCode code);

#endif
