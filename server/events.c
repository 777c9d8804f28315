/*
** events: the ring of recent events and the open streams (see events.h).
**
** Event ids are "BOOT-SEQ": BOOT is the hub's start time in ms, SEQ counts
** events from 1.  A Last-Event-ID from an earlier daemon (another BOOT), or
** older than the ring, cannot be resumed from: that stream starts with a
** "reset" event, whose id is the newest one, so the page re-reads the list
** and goes on from there.
*/
#include "events.h"

#include <errno.h>
#include <inttypes.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "auth.h"
#include "log.h"
#include "timeutil.h"

/* The first bytes of every stream: a comment (so the client has the
** headers at once) and the reconnection delay EventSource-like clients use. */
static const char stream_greeting[] = ": creepd events\nretry: 3000\n\n";
static const char keepalive_comment[] = ": keep-alive\n\n";
static const char lifetime_comment[] =
    ": this stream has lived event_stream_lifetime_s; reconnect with Last-Event-ID\n\n";

typedef struct ring_entry {
  uint64_t seq;      /* 0: empty */
  char *text;        /* the whole "id: ...\nevent: ...\ndata: ...\n\n" */
  size_t len;
  int64_t owner_id;
  int shared;
} ring_entry;

struct events_stream {
  events_stream *prev, *next;
  uint64_t serial;     /* unique among the streams of this run */
  user_info user;
  char *credential;    /* NULL: not rechecked */
  int revoked;         /* its credential no longer holds: it ends */
  uint64_t next_seq;   /* the next ring event this stream looks at */
  int reset_due;
  char *out;           /* what is being sent, from out_off */
  size_t out_len, out_off;
  double last_write_s;
  double opened_s;
  int ending;          /* its lifetime is over: the comment, then the end */
  int parked;
  events_cb wake;
  void *wake_arg;
};

static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;
static pthread_cond_t tick_cond = PTHREAD_COND_INITIALIZER;
static events_config cfg_g = {15.0, 64, 8, NULL, 0};
static ring_entry ring[EVENTS_RING_SIZE];
static uint64_t next_seq_g = 1;
static int64_t boot_ms;
static events_stream *streams;
static int n_streams, stopping, ticker_running;
static uint64_t next_serial = 1;
static pthread_t ticker;

static uint64_t oldest_seq(void) {
  return next_seq_g > EVENTS_RING_SIZE ? next_seq_g - EVENTS_RING_SIZE : 1;
}

static void format_id(uint64_t seq, char out[32]) {
  snprintf(out, 32, "%" PRId64 "-%" PRIu64, boot_ms, seq);
}

void events_last_id(char out[32]) {
  pthread_mutex_lock(&lock);
  if (next_seq_g > 1) format_id(next_seq_g - 1, out);
  else out[0] = '\0';
  pthread_mutex_unlock(&lock);
}

/* Wakes every parked stream for which due(s, now) holds; under the lock. */
static void wake_where(int (*due)(const events_stream *, double), double now) {
  for (events_stream *s = streams; s; s = s->next) {
    if (!s->parked || !due(s, now)) continue;
    s->parked = 0;
    if (s->wake) s->wake(s->wake_arg);
  }
}

static int always(const events_stream *s, double now) { (void)s; (void)now; return 1; }
static int lifetime_over(const events_stream *s, double now) {
  return cfg_g.lifetime_s > 0 && now - s->opened_s >= cfg_g.lifetime_s;
}
/* A parked stream the ticker wakes: its keep-alive comment or its end is due. */
static int tick_due(const events_stream *s, double now) {
  return now - s->last_write_s >= cfg_g.keepalive_s || lifetime_over(s, now);
}

void events_publish(const char *type, const char *data, int64_t owner_id, int shared) {
  pthread_mutex_lock(&lock);
  if (boot_ms == 0) boot_ms = time_now_ms();
  char id[32];
  format_id(next_seq_g, id);
  size_t len = strlen(id) + strlen(type) + strlen(data) + 24;
  char *text = malloc(len);
  if (!text) {
    pthread_mutex_unlock(&lock);
    log_error(0, "events: out of memory; a %s event is lost", type);
    return;
  }
  int head = snprintf(text, len, "id: %s\nevent: %s\ndata: ", id, type);
  int n = head + snprintf(text + head, len - (size_t)head, "%s\n\n", data);
  /* A newline in data would end the event early: data is one JSON line. */
  for (char *p = text + head; p < text + n - 2; p++)
    if (*p == '\n') *p = ' ';
  ring_entry *e = &ring[next_seq_g % EVENTS_RING_SIZE];
  free(e->text);
  *e = (ring_entry){next_seq_g, text, (size_t)n, owner_id, shared};
  next_seq_g++;
  wake_where(always, 0);
  pthread_mutex_unlock(&lock);
}

/* Where a stream that sent last_event_id starts; 1 if it can resume. */
static int resume_point(const char *last_event_id, uint64_t *next) {
  long long boot;
  unsigned long long seq;
  char extra;
  if (sscanf(last_event_id, "%lld-%llu%c", &boot, &seq, &extra) != 2) return 0;
  if (boot != boot_ms || seq >= next_seq_g || seq + 1 < oldest_seq()) return 0;
  *next = seq + 1;
  return 1;
}

static int user_streams(int64_t user_id) {
  int n = 0;
  for (events_stream *s = streams; s; s = s->next) n += s->user.id == user_id;
  return n;
}

events_open_result events_stream_open(const user_info *caller, const char *last_event_id,
                                      events_stream **out) {
  *out = NULL;
  pthread_mutex_lock(&lock);
  events_open_result rc = EVENTS_OK;
  if (boot_ms == 0) boot_ms = time_now_ms();
  if (stopping) rc = EVENTS_STOPPING;
  else if (n_streams >= cfg_g.max_streams) rc = EVENTS_TOO_MANY;
  else if (user_streams(caller->id) >= cfg_g.max_streams_per_user) rc = EVENTS_TOO_MANY_FOR_USER;
  events_stream *s = rc == EVENTS_OK ? calloc(1, sizeof *s) : NULL;
  char *greeting = s ? strdup(stream_greeting) : NULL;
  if (rc == EVENTS_OK && !greeting) {
    free(s);
    rc = EVENTS_NOMEM;
  }
  if (rc == EVENTS_OK) {
    s->user = *caller;
    s->serial = next_serial++;
    s->next_seq = next_seq_g;
    if (last_event_id && last_event_id[0] && !resume_point(last_event_id, &s->next_seq))
      s->reset_due = 1;
    s->out = greeting;
    s->out_len = strlen(greeting);
    s->last_write_s = s->opened_s = time_mono_s();
    s->next = streams;
    if (streams) streams->prev = s;
    streams = s;
    n_streams++;
    *out = s;
  }
  pthread_mutex_unlock(&lock);
  return rc;
}

int events_stream_set_credential(events_stream *s, const char *credential) {
  char *copy = credential ? strdup(credential) : NULL;
  if (credential && !copy) return -1;
  pthread_mutex_lock(&lock);
  free(s->credential);
  s->credential = copy;
  pthread_mutex_unlock(&lock);
  return 0;
}

void events_stream_set_wake(events_stream *s, events_cb wake, void *arg) {
  pthread_mutex_lock(&lock);
  s->wake = wake;
  s->wake_arg = arg;
  pthread_mutex_unlock(&lock);
}

static void set_out(events_stream *s, char *text, size_t len) {
  free(s->out);
  s->out = text;
  s->out_len = len;
  s->out_off = 0;
}

/* A reset event: the stream goes on from the newest event. */
static int fill_reset(events_stream *s, const char *reason) {
  char id[32];
  format_id(next_seq_g - 1, id);
  char *text = malloc(128);
  if (!text) return 0;
  int n = snprintf(text, 128, "id: %s\nevent: reset\ndata: {\"reason\": \"%s\"}\n\n", id, reason);
  set_out(s, text, (size_t)n);
  s->reset_due = 0;
  s->next_seq = next_seq_g;
  return 1;
}

/* Puts the stream's next piece in s->out; 0 if there is none now.  A
** stream past its lifetime gets the comment that says so instead, once:
** it ends only between two events. */
static int fill(events_stream *s, double now) {
  if (s->ending) return 0;
  if (lifetime_over(s, now)) {
    char *text = strdup(lifetime_comment);
    if (!text) return 0;
    set_out(s, text, strlen(text));
    s->ending = 1;
    return 1;
  }
  if (s->reset_due) return fill_reset(s, "the events after Last-Event-ID are no longer kept");
  if (s->next_seq < oldest_seq()) return fill_reset(s, "the stream fell behind");
  for (; s->next_seq < next_seq_g; s->next_seq++) {
    const ring_entry *e = &ring[s->next_seq % EVENTS_RING_SIZE];
    if (!auth_can_read(&s->user, e->owner_id, e->shared)) continue;
    char *text = malloc(e->len);
    if (!text) return 0; /* tried again at the next wake */
    memcpy(text, e->text, e->len);
    set_out(s, text, e->len);
    s->next_seq++;
    return 1;
  }
  if (now - s->last_write_s >= cfg_g.keepalive_s) {
    char *text = strdup(keepalive_comment);
    if (!text) return 0;
    set_out(s, text, strlen(text));
    s->last_write_s = now; /* one comment, not a buffer full */
    return 1;
  }
  return 0;
}

ssize_t events_stream_read(events_stream *s, char *buf, size_t max, events_cb park,
                           void *arg) {
  pthread_mutex_lock(&lock);
  double now = time_mono_s();
  size_t n = 0;
  while (n < max) {
    if (s->out_off == s->out_len && (stopping || s->revoked || !fill(s, now))) break;
    size_t k = s->out_len - s->out_off;
    if (k > max - n) k = max - n;
    memcpy(buf + n, s->out + s->out_off, k);
    s->out_off += k;
    n += k;
  }
  ssize_t rc = (ssize_t)n;
  if (n > 0) {
    s->last_write_s = now;
  } else if (stopping || s->revoked || s->ending) {
    rc = -1;
  } else {
    s->parked = 1;
    if (park) park(arg);
  }
  pthread_mutex_unlock(&lock);
  return rc;
}

void events_stream_close(events_stream *s) {
  if (!s) return;
  pthread_mutex_lock(&lock);
  if (s->prev) s->prev->next = s->next;
  else streams = s->next;
  if (s->next) s->next->prev = s->prev;
  n_streams--;
  pthread_cond_broadcast(&tick_cond);
  pthread_mutex_unlock(&lock);
  free(s->out);
  free(s->credential);
  free(s);
}

void events_limits(int *max_streams, int *max_streams_per_user) {
  pthread_mutex_lock(&lock);
  *max_streams = cfg_g.max_streams;
  *max_streams_per_user = cfg_g.max_streams_per_user;
  pthread_mutex_unlock(&lock);
}

int events_stream_count(void) {
  pthread_mutex_lock(&lock);
  int n = n_streams;
  pthread_mutex_unlock(&lock);
  return n;
}

/* Deadline now + s on the realtime clock that the condition waits on. */
static struct timespec after_s(double s) {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  long long ns = ts.tv_nsec + (long long)(s * 1e9);
  ts.tv_sec += (time_t)(ns / 1000000000LL);
  ts.tv_nsec = (long)(ns % 1000000000LL);
  return ts;
}

typedef struct recheck_item {
  uint64_t serial;
  int64_t user_id;
  char *credential;
} recheck_item;

/* Ends the streams whose credential no longer holds.  Called with the lock
** held; drops it while the credentials are checked (a store read each). */
static void recheck(void) {
  recheck_item *items = n_streams > 0 ? calloc((size_t)n_streams, sizeof *items) : NULL;
  size_t n = 0;
  for (events_stream *s = streams; items && s; s = s->next) {
    char *credential = s->credential ? strdup(s->credential) : NULL;
    if (credential) items[n++] = (recheck_item){s->serial, s->user.id, credential};
  }
  pthread_mutex_unlock(&lock);
  for (size_t i = 0; i < n; i++)
    if (cfg_g.still_allowed(items[i].credential, items[i].user_id)) items[i].serial = 0;
  pthread_mutex_lock(&lock);
  for (size_t i = 0; i < n; i++) {
    for (events_stream *s = streams; items[i].serial && s; s = s->next) {
      if (s->serial != items[i].serial) continue;
      s->revoked = 1;
      if (s->parked && s->wake) {
        s->parked = 0;
        s->wake(s->wake_arg);
      }
    }
    free(items[i].credential);
  }
  free(items);
}

/* Wakes streams whose keep-alive comment is due (a connection that went
** away is noticed when that comment cannot be written), and every
** keep-alive period ends the streams of revoked tokens. */
static void *ticker_main(void *arg) {
  (void)arg;
  double period_s = cfg_g.keepalive_s / 4 < 1.0 ? cfg_g.keepalive_s / 4 : 1.0;
  if (cfg_g.lifetime_s > 0 && cfg_g.lifetime_s / 4 < period_s) period_s = cfg_g.lifetime_s / 4;
  double last_check_s = time_mono_s();
  pthread_mutex_lock(&lock);
  while (!stopping) {
    struct timespec until = after_s(period_s);
    int rc = pthread_cond_timedwait(&tick_cond, &lock, &until);
    if (rc != 0 && rc != ETIMEDOUT) break;
    double now = time_mono_s();
    wake_where(tick_due, now);
    if (cfg_g.still_allowed && now - last_check_s >= cfg_g.keepalive_s) {
      last_check_s = now;
      recheck();
    }
  }
  pthread_mutex_unlock(&lock);
  return NULL;
}

int events_start(const events_config *cfg) {
  pthread_mutex_lock(&lock);
  cfg_g = *cfg;
  stopping = 0;
  if (boot_ms == 0) boot_ms = time_now_ms();
  pthread_mutex_unlock(&lock);
  int rc = pthread_create(&ticker, NULL, ticker_main, NULL);
  if (rc != 0) {
    log_error(0, "events: cannot start the keep-alive thread: %s", strerror(rc));
    return -1;
  }
  ticker_running = 1;
  return 0;
}

void events_stop(double wait_s) {
  pthread_mutex_lock(&lock);
  stopping = 1;
  wake_where(always, 0);
  pthread_cond_broadcast(&tick_cond);
  struct timespec until = after_s(wait_s);
  while (n_streams > 0 && pthread_cond_timedwait(&tick_cond, &lock, &until) == 0) {}
  if (n_streams > 0) log_warn(0, "events: %d stream(s) still open at the stop", n_streams);
  pthread_mutex_unlock(&lock);
  if (ticker_running) pthread_join(ticker, NULL);
  ticker_running = 0;
}
