/*
** events: the server-sent event hub behind GET /v1/events (docs/web.md,
** "The event stream").  Publishers (job_events.c) append events to a
** bounded in-memory ring; each open stream reads the ring from its own
** position, skipping events its user may not read.  Nothing here blocks on
** a client: a stream that falls more than the ring behind is told to
** "reset" (re-read the job list) instead of holding events for it.
**
** The hub knows nothing of libmicrohttpd.  A stream with nothing to send
** parks through the park callback (http_events.c suspends the connection
** there) and is woken through its wake callback (the connection resumed),
** both called under the hub's lock so that a wake can never come before its
** park.  Streams are woken when an event arrives, when their keep-alive
** comment is due and when the hub shuts down.
*/
#ifndef CREEPD_EVENTS_H
#define CREEPD_EVENTS_H

#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

#include "users.h"

/* Events kept for Last-Event-ID resumes (docs/web.md). */
#define EVENTS_RING_SIZE 1024

/* 1 if credential (what the stream was opened with) still authenticates
** user_id; 0 ends the stream.  Called off the hub's lock. */
typedef int (*events_check_fn)(const char *credential, int64_t user_id);

typedef struct events_config {
  double keepalive_s;      /* a comment line after this long without output */
  int max_streams;         /* open streams, every user together */
  int max_streams_per_user;
  /* Checked every keepalive_s for each stream with a credential: a revoked
  ** or replaced token ends its streams.  NULL: never checked. */
  events_check_fn still_allowed;
  /* A stream ends, between two events and after a comment saying so, once
  ** it has been open this long (0: never), so that the client reconnects
  ** with Last-Event-ID: no connection lives for ever, behind a proxy or
  ** not. */
  double lifetime_s;
} events_config;

typedef enum {
  EVENTS_OK = 0,
  EVENTS_TOO_MANY,          /* max_streams open */
  EVENTS_TOO_MANY_FOR_USER, /* max_streams_per_user open for this user */
  EVENTS_STOPPING,          /* the daemon is stopping */
  EVENTS_NOMEM
} events_open_result;

typedef struct events_stream events_stream;
typedef void (*events_cb)(void *arg);

/* Starts the hub and its keep-alive ticker; 0 or -1. */
int events_start(const events_config *cfg);
/* Ends every stream (their next read returns -1) and waits, up to
** wait_s, for them to be closed; then stops the ticker. */
void events_stop(double wait_s);

/* Appends an event of type (e.g. "job") with data (one line of JSON) for
** readers allowed to see a job of owner_id (0: none) and shared. */
void events_publish(const char *type, const char *data, int64_t owner_id, int shared);

/* Opens a stream for caller.  last_event_id (NULL: none) is the
** Last-Event-ID the client sent: the stream then starts after that event
** if the ring still holds it, else with a "reset" event. */
events_open_result events_stream_open(const user_info *caller, const char *last_event_id,
                                      events_stream **out);
/* Keeps a copy of the credential the stream was opened with (the
** Authorization header), for events_config.still_allowed. */
int events_stream_set_credential(events_stream *s, const char *credential);
/* wake(arg) is called, under the hub's lock, when a parked stream has
** something to send. */
void events_stream_set_wake(events_stream *s, events_cb wake, void *arg);
/* Copies up to max bytes of what the stream has to send into buf: > 0
** bytes; 0 when there is nothing yet (park(arg) was called under the lock
** and wake will follow); -1 when the stream has ended. */
ssize_t events_stream_read(events_stream *s, char *buf, size_t max, events_cb park,
                           void *arg);
/* Frees the stream (its connection has closed). */
void events_stream_close(events_stream *s);

/* The configured stream limits (for the 429 that names them). */
void events_limits(int *max_streams, int *max_streams_per_user);
/* Open streams, for /metrics and the tests. */
int events_stream_count(void);
/* The id of the newest event ("" before the first), into out[32]. */
void events_last_id(char out[32]);

#endif
