/*
** test_events: the event hub (server/events.c) without sockets: order,
** Last-Event-ID resumes and resets, who sees which event, the stream
** limits, parking and waking, keep-alive comments, a stream that falls
** behind the ring, the end of every stream at the stop, and the end of a
** stream at its lifetime.
*/
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "check.h"
#include "events.h"

static int parks, wakes;
static int64_t revoked_user; /* still_allowed refuses this user */
static int still_allowed(const char *credential, int64_t user_id) {
  (void)credential;
  return user_id != revoked_user;
}
static void on_park(void *arg) { (void)arg; parks++; }
static void on_wake(void *arg) { (void)arg; wakes++; }

/* Everything the stream has now, as text (parks when it runs dry). */
static char *drain(events_stream *s) {
  static char text[1 << 20];
  size_t n = 0;
  for (;;) {
    char buf[64]; /* small reads: events are cut across calls */
    ssize_t k = events_stream_read(s, buf, sizeof buf, on_park, NULL);
    if (k <= 0) break;
    if (n + (size_t)k >= sizeof text) break;
    memcpy(text + n, buf, (size_t)k);
    n += (size_t)k;
  }
  text[n] = '\0';
  return text;
}

static int count(const char *text, const char *what) {
  int n = 0;
  for (const char *p = text; (p = strstr(p, what)); p += strlen(what)) n++;
  return n;
}

/* The id of the last "id: " line of text, into out. */
static void last_id(const char *text, char out[32]) {
  const char *p = text, *q, *last = NULL;
  while ((q = strstr(p, "id: "))) { last = q + 4; p = q + 4; }
  out[0] = '\0';
  if (last) sscanf(last, "%31[^\n]", out);
}

static void publish_job(int id, int64_t owner, int shared) {
  char data[64];
  snprintf(data, sizeof data, "{\"id\":%d}", id);
  events_publish("job", data, owner, shared);
}

int main(void) {
  events_config cfg = {0.2, 5, 2, still_allowed, 0};
  CHECK_INT(events_start(&cfg), 0);
  user_info alice = {.id = 1, .name = "alice"}, bob = {.id = 2, .name = "bob"},
            root = {.id = 3, .name = "root", .admin = 1};

  /* A new stream greets, then parks; an event wakes it; events come in
  ** publication order, cut at any read size. */
  events_stream *a, *b, *r;
  CHECK_INT(events_stream_open(&alice, NULL, &a), EVENTS_OK);
  events_stream_set_wake(a, on_wake, NULL);
  char *t = drain(a);
  CHECK(strncmp(t, ": creepd events\n", 16) == 0);
  CHECK(strstr(t, "retry: 3000\n") != NULL);
  CHECK_INT(parks, 1);
  for (int i = 1; i <= 5; i++) publish_job(i, alice.id, 0);
  CHECK_INT(wakes, 1); /* parked once, woken once */
  t = drain(a);
  CHECK_INT(count(t, "event: job\n"), 5);
  const char *p1 = strstr(t, "{\"id\":1}"), *p5 = strstr(t, "{\"id\":5}");
  CHECK(p1 && p5 && p1 < p5);
  for (int i = 2; i <= 4; i++) {
    char want[16];
    snprintf(want, sizeof want, "{\"id\":%d}", i);
    CHECK(strstr(t, want) > p1 && strstr(t, want) < p5);
  }
  char id3[32];
  events_last_id(id3);
  CHECK(strstr(t, id3) != NULL);

  /* Bob sees neither alice's unshared jobs nor she his; a shared job and
  ** every job to an admin. */
  CHECK_INT(events_stream_open(&bob, NULL, &b), EVENTS_OK);
  CHECK_INT(events_stream_open(&root, NULL, &r), EVENTS_OK);
  drain(a); drain(b); drain(r);
  publish_job(6, alice.id, 0);
  publish_job(7, bob.id, 0);
  publish_job(8, alice.id, 1);
  t = drain(a);
  CHECK(strstr(t, "{\"id\":6}") && !strstr(t, "{\"id\":7}") && strstr(t, "{\"id\":8}"));
  t = drain(b);
  CHECK(!strstr(t, "{\"id\":6}") && strstr(t, "{\"id\":7}") && strstr(t, "{\"id\":8}"));
  t = drain(r);
  CHECK_INT(count(t, "event: job\n"), 3);

  /* Limits: two streams per user, five in all. */
  events_stream *a2, *c1, *x;
  CHECK_INT(events_stream_open(&alice, NULL, &a2), EVENTS_OK);
  CHECK_INT(events_stream_open(&alice, NULL, &x), EVENTS_TOO_MANY_FOR_USER);
  CHECK(x == NULL);
  user_info carol = {.id = 4, .name = "carol"};
  CHECK_INT(events_stream_open(&carol, NULL, &c1), EVENTS_OK);
  CHECK_INT(events_stream_open(&carol, NULL, &x), EVENTS_TOO_MANY);
  CHECK_INT(events_stream_count(), 5);
  events_stream_close(a2);
  events_stream_close(c1);
  CHECK_INT(events_stream_count(), 3);

  /* Resume: after event 5, the stream replays 6 and 8 (alice's), then parks. */
  char id5[32];
  snprintf(id5, sizeof id5, "%s", id3);
  events_stream_close(a);
  CHECK_INT(events_stream_open(&alice, id5, &a), EVENTS_OK);
  t = drain(a);
  CHECK(!strstr(t, "event: reset"));
  CHECK(strstr(t, "{\"id\":6}") && strstr(t, "{\"id\":8}") && !strstr(t, "{\"id\":5}"));
  char newest[32], seen[32];
  events_last_id(newest);
  last_id(t, seen);
  CHECK_STR(seen, newest);
  events_stream_close(a);

  /* An id of another daemon run, a malformed one or one not yet given:
  ** a reset event whose id is the newest, then live events. */
  const char *unknown[] = {"1-1", "garbage", "99999999999999999999-1"};
  for (size_t i = 0; i < sizeof unknown / sizeof unknown[0]; i++) {
    CHECK_INT(events_stream_open(&alice, unknown[i], &a), EVENTS_OK);
    t = drain(a);
    CHECK_INT(count(t, "event: reset\n"), 1);
    CHECK_INT(count(t, "event: job\n"), 0);
    last_id(t, seen);
    CHECK_STR(seen, newest);
    events_stream_close(a);
  }

  /* An empty Last-Event-ID is none: live events only, no reset. */
  CHECK_INT(events_stream_open(&alice, "", &a), EVENTS_OK);
  t = drain(a);
  CHECK_INT(count(t, "event: reset\n"), 0);
  events_stream_close(a);

  /* A stream that falls more than the ring behind gets a reset, never a
  ** blocked publisher. */
  CHECK_INT(events_stream_open(&alice, NULL, &a), EVENTS_OK);
  drain(a);
  for (int i = 0; i < EVENTS_RING_SIZE + 10; i++) publish_job(100 + i, alice.id, 0);
  t = drain(a);
  CHECK_INT(count(t, "event: reset\n"), 1);
  CHECK_INT(count(t, "event: job\n"), 0);
  publish_job(9999, alice.id, 0);
  t = drain(a);
  CHECK(strstr(t, "{\"id\":9999}") != NULL);
  events_stream_close(b);

  /* Keep-alive: a parked stream is woken by the ticker and writes one
  ** comment (not a buffer of them). */
  drain(a);
  int w0 = wakes;
  events_stream_set_wake(a, on_wake, NULL);
  for (int i = 0; i < 200 && wakes == w0; i++) {
    struct timespec ts = {0, 10 * 1000 * 1000};
    nanosleep(&ts, NULL);
  }
  CHECK(wakes > w0);
  t = drain(a);
  CHECK_INT(count(t, ": keep-alive\n\n"), 1);

  /* A revoked token ends its user's streams at the next check; others go on. */
  CHECK_INT(events_stream_set_credential(a, "Bearer alice's"), 0);
  CHECK_INT(events_stream_set_credential(r, "Bearer root's"), 0);
  drain(a);
  drain(r);
  revoked_user = alice.id;
  ssize_t got = 0;
  char rb[64];
  for (int i = 0; i < 300; i++) {
    got = events_stream_read(a, rb, sizeof rb, on_park, NULL);
    if (got < 0) break;
    struct timespec ts = {0, 10 * 1000 * 1000};
    nanosleep(&ts, NULL);
  }
  CHECK_INT((int)got, -1);
  publish_job(10000, root.id, 0);
  t = drain(r);
  CHECK(strstr(t, "{\"id\":10000}") != NULL);

  /* The stop ends every stream: the next read is -1, after what is due. */
  events_stop(0.05);
  char buf[64];
  CHECK_INT((int)events_stream_read(a, buf, sizeof buf, on_park, NULL), -1);
  CHECK_INT(events_stream_open(&alice, NULL, &x), EVENTS_STOPPING);
  events_stream_close(a);
  events_stream_close(r);
  CHECK_INT(events_stream_count(), 0);

  /* A lifetime: a parked stream past it is woken, finishes the event it
  ** was sending, says why it ends, and ends; a new one goes on. */
  events_config brief = {10.0, 5, 2, NULL, 0.3};
  CHECK_INT(events_start(&brief), 0);
  CHECK_INT(events_stream_open(&alice, NULL, &a), EVENTS_OK);
  events_stream_set_wake(a, on_wake, NULL);
  drain(a);
  publish_job(20000, alice.id, 0);
  CHECK_INT((int)events_stream_read(a, buf, 8, on_park, NULL), 8); /* part of the event */
  w0 = wakes;
  struct timespec over = {0, 350 * 1000 * 1000};
  nanosleep(&over, NULL);
  t = drain(a);
  CHECK(strstr(t, "{\"id\":20000}\n\n") != NULL);
  CHECK_INT(count(t, ": this stream has lived event_stream_lifetime_s"), 1);
  CHECK_INT((int)events_stream_read(a, buf, sizeof buf, on_park, NULL), -1);
  events_stream_close(a);
  CHECK_INT(events_stream_open(&alice, NULL, &a), EVENTS_OK);
  events_stream_set_wake(a, on_wake, NULL);
  drain(a);
  w0 = wakes;
  for (int i = 0; i < 200 && wakes == w0; i++) {
    struct timespec ts = {0, 10 * 1000 * 1000};
    nanosleep(&ts, NULL);
  }
  CHECK(wakes > w0); /* the ticker woke it at the end of its life */
  t = drain(a);
  CHECK_INT(count(t, ": this stream has lived event_stream_lifetime_s"), 1);
  CHECK_INT((int)events_stream_read(a, buf, sizeof buf, on_park, NULL), -1);
  events_stream_close(a);
  events_stop(0.05);
  return check_report("test_events");
}
