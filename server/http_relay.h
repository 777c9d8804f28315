/*
** http_relay: a request with a chunked body, passed to libmicrohttpd
** through the gate (http_gate.c).  libmicrohttpd 0.9.75 answers a broken
** chunk stream with its own HTML page and counts an oversized chunked
** body only when it ends; so such a request is not handed over with the
** client's socket.  The gate gives MHD one end of a socketpair instead
** (with the client's address, so that per-address limits, logs and the
** audit still see the client) and relays:
**   - up: the head as it came, then the body read by http_chunked.c and
**     written again as plain chunks, no extensions, no trailers; the body
**     limit (max_body_bytes, max_upload_bytes) and body_timeout_s are kept
**     here, before MHD sees a byte too many;
**   - down: MHD's answer, copied back as it comes.
** A broken chunk stream is refused with 400 naming the rule, an oversized
** body with 413 as soon as a chunk's size passes the limit, a late one
** with 408; these answers are the gate's (the JSON error object), made
** only while MHD has not begun its own (a "100 Continue" aside), and sent
** once MHD has let the half-read request go (an upload's file removed).  Memory
** is bounded: a few buffers per relay, never the body.
**
** Over TLS (http_tls.h) every request is relayed, chunked or not: the
** client's side is a TLS session, whose head the gate has already read
** and decrypted (relay_client.read); a body of a declared length goes up
** as it came, up to that length.
**
** On the Unix-socket listener MHD would see the socketpair's credentials,
** the daemon's own: the relay keeps the client's (SO_PEERCRED, read at
** accept), and relay_client_cred gives them to peer_auth.c.
**
** The gate's thread only: all but relay_client_cred.  Both sockets are non-blocking; nothing here blocks.
*/
#ifndef CREEPD_HTTP_RELAY_H
#define CREEPD_HTTP_RELAY_H

#include <stddef.h>
#include <stdint.h>
#include <sys/socket.h>
#include <sys/types.h>

#include "api.h"
#include "http_tls.h"

#define RELAY_TAG 0x72656c61 /* the first int of an epoll item that is a relay's */

typedef struct relay relay;

typedef struct relay_end {   /* an epoll item: a relay's client or MHD socket */
  int tag;                   /* RELAY_TAG */
  relay *relay;
} relay_end;

typedef struct relay_client {
  int fd;
  tls_conn *tls;             /* NULL: plain; else the caller's, used until relay_close */
  const char *read;          /* TLS: the bytes read already, the head first */
  size_t read_len;
} relay_client;

typedef struct relay_limits {
  int chunked;               /* else the body is content_length bytes (or none) */
  uint64_t content_length;
  size_t max_body_bytes;     /* this request's: max_upload_bytes for uploads */
  int upload;
  int body_timeout_s;        /* from now, the head's end */
  double idle_timeout_s;     /* nothing moves while it waits for the client: closed */
  size_t max_trailer_bytes;
  int unix_peer;             /* the Unix-socket listener: carry SO_PEERCRED */
} relay_limits;

/* What a relay has come to. */
typedef enum relay_state {
  RELAY_GOING,
  RELAY_FINISHED,            /* MHD's answer is all sent: linger, close */
  RELAY_REFUSED,             /* answer *refusal, linger, close */
  RELAY_GONE                 /* a side went away: close */
} relay_state;

/* Relays the client, whose head (head_len bytes) is still unread in its
** plain socket or the first bytes of c->read, through epoll set ep;
** *mhd_fd: the socket to give MHD.  NULL, with errno, when it cannot (the
** client is untouched then). */
relay *relay_open(int ep, const relay_client *c, size_t head_len, const relay_limits *lim,
                  int *mhd_fd);
/* The client's TLS session (NULL if plain): the caller ends it. */
tls_conn *relay_tls(const relay *r);
/* The inode of the socket MHD was given (for the gate's count of MHD's
** connections). */
ino_t relay_mhd_ino(const relay *r);
relay_state relay_on_event(relay_end *e, uint32_t events, api_response *refusal);
relay_state relay_on_tick(relay *r, double now_s, api_response *refusal);
/* Closes r's end of the socketpair and returns the client's fd, both out
** of the epoll set.  r itself stays until relay_free (events for it may
** still be in the gate's batch: they are ignored). */
int relay_close(relay *r);
int relay_closed(const relay *r);
void relay_free(relay *r);

/* For peer_auth: 0 and the client's credentials when fd is the MHD end of
** a relay's socketpair; -1 if it is not (or no longer) one.  Any thread. */
int relay_client_cred(int fd, struct ucred *out);

#endif
