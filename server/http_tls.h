/*
** http_tls: TLS terminated by the gate (http_gate.c) with GnuTLS, so that
** the gate reads TLS request heads and bodies as plaintext and applies to
** them every rule it applies to plain HTTP; libmicrohttpd then sees only
** plaintext, on a socketpair (http_relay.h).  The certificate and key are
** read once at start (tls.h) and loaded here once.
**
** Non-blocking, for one thread (the gate's): each call does what the
** socket allows and says "again" (errno EAGAIN) otherwise.  A send that
** came back with EAGAIN must be repeated with the same bytes (GnuTLS keeps
** the record it began); the relay's buffers do that.
*/
#ifndef CREEPD_HTTP_TLS_H
#define CREEPD_HTTP_TLS_H

#include <stddef.h>
#include <sys/types.h>

typedef struct tls_conn tls_conn;

/* Loads the server's credentials from PEM text; 0, or -1 (logged). */
int tls_gate_init(const char *cert_pem, const char *key_pem);
void tls_gate_free(void);

/* A server session on fd (non-blocking, still the caller's); NULL when
** out of memory or without credentials. */
tls_conn *tls_conn_new(int fd);
/* Advances the handshake: 1 done, 0 again later, -1 failed (close). */
int tls_conn_handshake(tls_conn *t);
/* 1 when the session's last "again" waits for the socket to take bytes. */
int tls_conn_wants_write(const tls_conn *t);
/* As recv/send: bytes, 0 at the client's end (recv), or -1 with errno
** (EAGAIN: again later; ECONNRESET: the session failed). */
ssize_t tls_conn_recv(tls_conn *t, void *buf, size_t len);
ssize_t tls_conn_send(tls_conn *t, const void *buf, size_t len);
/* Sends close_notify, best effort (never waits), then frees t. */
void tls_conn_end(tls_conn *t);

#endif
