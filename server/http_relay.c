/*
** http_relay: the chunked-body relay between a client and libmicrohttpd
** (see http_relay.h).  Level-triggered epoll: each socket is watched for
** what its buffer can take next (read when the buffer is empty, write
** while it holds bytes), so a slow reader on either side stops the other
** side's reads instead of growing a buffer.
*/
#include "http_relay.h"

#include <errno.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/epoll.h>
#include <sys/stat.h>
#include <unistd.h>

#include "http_chunked.h"
#include "http_errors.h"
#include "timeutil.h"

#define IN_BYTES 8192     /* the client's bytes, before they are parsed */
#define UP_BYTES 8192     /* re-framed chunks for MHD (after the head) */
#define DOWN_BYTES 16384  /* MHD's answer for the client */
#define FRAME_BYTES 24    /* "%zx\r\n" and "\r\n" around one piece of data */
/* How long a refusal waits for MHD to let its half-read request go. */
#define REFUSAL_WAIT_S 1.0

/* What MHD 0.9.75 writes before it reads a body the client holds back. */
static const char continue_line[] = "HTTP/1.1 100 Continue\r\n\r\n";
#define CONTINUE_LEN (sizeof continue_line - 1)

struct relay {
  relay_end client_end, mhd_end;
  int ep, client_fd, mhd_fd;
  uint32_t client_events, mhd_events;  /* watched now */
  relay_limits lim;
  tls_conn *tls;                       /* the client's, if TLS */
  http_chunked body;
  uint64_t received;                   /* body bytes, de-chunked */
  int request_done;                    /* nothing more goes up */
  int closed;                          /* relay_close'd, to be freed */
  int mhd_gone;                        /* MHD closed its end, all read */
  int mhd_hup, mhd_unwatched;          /* it closed: out of the epoll set */
  int answer_started;                  /* MHD's final answer began */
  size_t continue_seen;                /* bytes of its "100 Continue" */
  int refusing;                        /* the gate's refusal waits in pending */
  double refusing_since_s;             /* monotonic */
  api_response pending;
  double last_s;                       /* when a byte last moved */
  double body_deadline_s;              /* monotonic */
  char *in;                            /* IN_BYTES, or what the gate read more */
  size_t in_cap, in_at, in_len;
  char *up;                            /* the head, then chunks */
  size_t up_cap, up_at, up_len;
  char down[DOWN_BYTES];
  size_t down_at, down_len;
  /* The Unix-socket client's credentials (relay_client_cred). */
  int has_cred;
  struct ucred cred;
  ino_t mhd_ino;                       /* of the socket MHD has (all relays) */
  relay *next_cred;
};

static pthread_mutex_t cred_mu = PTHREAD_MUTEX_INITIALIZER;
static relay *cred_list;

int relay_client_cred(int fd, struct ucred *out) {
  struct stat st;
  if (fstat(fd, &st) < 0) return -1;
  int found = -1;
  pthread_mutex_lock(&cred_mu);
  for (relay *r = cred_list; r; r = r->next_cred)
    if (r->mhd_ino == st.st_ino) {
      *out = r->cred;
      found = 0;
      break;
    }
  pthread_mutex_unlock(&cred_mu);
  return found;
}

static void cred_forget(relay *r) {
  pthread_mutex_lock(&cred_mu);
  for (relay **p = &cred_list; *p; p = &(*p)->next_cred)
    if (*p == r) {
      *p = r->next_cred;
      break;
    }
  pthread_mutex_unlock(&cred_mu);
}

/* Reads the client's credentials and lists them under the inode of the
** socket MHD gets (r->mhd_ino); 0, or -1 with errno. */
static int cred_keep(relay *r) {
  socklen_t len = sizeof r->cred;
  if (getsockopt(r->client_fd, SOL_SOCKET, SO_PEERCRED, &r->cred, &len) < 0) return -1;
  r->has_cred = 1;
  pthread_mutex_lock(&cred_mu);
  r->next_cred = cred_list;
  cred_list = r;
  pthread_mutex_unlock(&cred_mu);
  return 0;
}

/* Takes the head into the up buffer: consumed from a plain socket, where
** the gate has only peeked at it; over TLS from what the gate read, the
** rest of which is the body's beginning. */
static int take_head(relay *r, const relay_client *c, size_t head_len) {
  if (c->tls) {
    memcpy(r->up, c->read, head_len);
    r->up_len = head_len;
    r->in_len = c->read_len - head_len;
    memcpy(r->in, c->read + head_len, r->in_len);
    return 0;
  }
  while (r->up_len < head_len) {
    ssize_t n = recv(r->client_fd, r->up + r->up_len, head_len - r->up_len, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return -1;
    r->up_len += (size_t)n;
  }
  return 0;
}

relay *relay_open(int ep, const relay_client *c, size_t head_len, const relay_limits *lim,
                  int *mhd_fd) {
  relay *r = calloc(1, sizeof *r);
  int pair[2] = {-1, -1};
  size_t extra = c->tls ? c->read_len - head_len : 0;
  size_t in_cap = extra > IN_BYTES ? extra : IN_BYTES;
  if (!r || !(r->up = malloc(head_len + UP_BYTES)) || !(r->in = malloc(in_cap)) ||
      socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0, pair) < 0)
    goto fail;
  r->client_end = (relay_end){RELAY_TAG, r};
  r->mhd_end = (relay_end){RELAY_TAG, r};
  r->ep = ep;
  r->client_fd = c->fd;
  r->tls = c->tls;
  r->in_cap = in_cap;
  r->mhd_fd = pair[0];
  r->up_cap = head_len + UP_BYTES;
  r->lim = *lim;
  api_response_init(&r->pending);
  r->last_s = time_mono_s();
  r->body_deadline_s = r->last_s + lim->body_timeout_s;
  http_chunked_init(&r->body, lim->max_trailer_bytes);
  r->request_done = !lim->chunked && lim->content_length == 0;
  struct stat st;
  if (fstat(pair[1], &st) < 0) goto fail;
  r->mhd_ino = st.st_ino;
  if (take_head(r, c, head_len) < 0 || (lim->unix_peer && cred_keep(r) < 0)) goto fail;
  /* Both watched for writing first: the head goes up at once. */
  r->client_events = EPOLLIN;
  r->mhd_events = EPOLLIN | EPOLLOUT;
  struct epoll_event ce = {.events = r->client_events, .data.ptr = &r->client_end};
  struct epoll_event me = {.events = r->mhd_events, .data.ptr = &r->mhd_end};
  if (epoll_ctl(ep, EPOLL_CTL_ADD, c->fd, &ce) < 0) goto fail;
  if (epoll_ctl(ep, EPOLL_CTL_ADD, r->mhd_fd, &me) < 0) {
    epoll_ctl(ep, EPOLL_CTL_DEL, c->fd, NULL);
    goto fail;
  }
  *mhd_fd = pair[1];
  return r;
fail: {
    int saved = errno;
    if (r && r->has_cred) cred_forget(r);
    if (pair[0] >= 0) close(pair[0]);
    if (pair[1] >= 0) close(pair[1]);
    if (r) free(r->up);
    if (r) free(r->in);
    free(r);
    errno = saved;
    return NULL;
  }
}

int relay_close(relay *r) {
  if (r->has_cred) cred_forget(r);
  r->has_cred = 0;
  r->closed = 1;
  epoll_ctl(r->ep, EPOLL_CTL_DEL, r->client_fd, NULL);
  if (!r->mhd_unwatched) epoll_ctl(r->ep, EPOLL_CTL_DEL, r->mhd_fd, NULL);
  close(r->mhd_fd);
  free(r->up);
  free(r->in);
  r->up = r->in = NULL;
  return r->client_fd;
}

int relay_closed(const relay *r) { return r->closed; }

tls_conn *relay_tls(const relay *r) { return r->tls; }

ino_t relay_mhd_ino(const relay *r) { return r->mhd_ino; }

void relay_free(relay *r) {
  api_response_free(&r->pending);
  free(r);
}

/* The client's socket, plain or TLS: as recv and send. */
static ssize_t client_recv(relay *r, void *buf, size_t len) {
  return r->tls ? tls_conn_recv(r->tls, buf, len) : recv(r->client_fd, buf, len, 0);
}

static ssize_t client_send(relay *r, const void *buf, size_t len) {
  return r->tls ? tls_conn_send(r->tls, buf, len)
                : send(r->client_fd, buf, len, MSG_NOSIGNAL | MSG_DONTWAIT);
}

/* The gate may still answer itself: the client has seen nothing of MHD's
** but perhaps its whole "100 Continue". */
static int gate_may_answer(const relay *r) {
  return !r->answer_started && (r->continue_seen == 0 || r->continue_seen == CONTINUE_LEN) &&
         r->down_at == r->down_len;
}

/* A refusal of the request: the gate's answer when it may still give one;
** else MHD's answer stands, and the body stops going up.  The answer waits
** until MHD has let its half-read request go (its end shut down for
** writing, MHD sees the body end early, ends the request, removes an
** upload's file and closes), so that a client holding the answer finds
** nothing of the request left; REFUSAL_WAIT_S at most (pump hands it to
** the gate then). */
static void refuse(relay *r, int status, const char *code, const char *fmt, const char *what) {
  r->request_done = 1;
  if (!gate_may_answer(r)) return;
  if (status == 413) api_error_too_large(&r->pending, r->lim.upload, r->lim.max_body_bytes);
  else api_error(&r->pending, status, code, NULL, fmt, what);
  r->refusing = 1;
  r->refusing_since_s = time_mono_s();
  r->up_at = r->up_len = 0;
  shutdown(r->mhd_fd, SHUT_WR);
}

/* Hands the waiting refusal to the gate. */
static relay_state give_refusal(relay *r, api_response *rs) {
  *rs = r->pending;
  api_response_init(&r->pending);
  return RELAY_REFUSED;
}

/* While a refusal waits: MHD's bytes are dropped (the gate answers) until
** its end closes. */
static relay_state finish_refusal(relay *r, api_response *rs) {
  for (;;) {
    ssize_t n = recv(r->mhd_fd, r->down, sizeof r->down, 0);
    if (n > 0 || (n < 0 && errno == EINTR)) continue;
    if (n < 0 && errno == EAGAIN) return RELAY_GOING;
    return give_refusal(r, rs); /* MHD let the request go */
  }
}

static void refuse_syntax(relay *r) {
  refuse(r, 400, "malformed_request", "malformed chunked body: %s", http_chunked_error(&r->body));
}

/* A body of a declared length (over TLS): up as it came, up to its length;
** what follows it is not another request (one per connection) and is
** dropped. */
static void pass_up(relay *r) {
  uint64_t left = r->lim.content_length - r->received;
  size_t n = r->in_len - r->in_at;
  if (n > r->up_cap - r->up_len) n = r->up_cap - r->up_len;
  if (n > left) n = (size_t)left;
  memcpy(r->up + r->up_len, r->in + r->in_at, n);
  r->up_len += n;
  r->in_at += n;
  r->received += n;
  if (r->received == r->lim.content_length) {
    r->request_done = 1;
    r->in_at = r->in_len;
  }
}

/* Parses what the client sent into chunks for MHD while the up buffer has
** room; a broken or oversized body is refused (refuse). */
static void parse_up(relay *r) {
  if (!r->lim.chunked) {
    if (!r->request_done) pass_up(r);
    if (r->in_at == r->in_len) r->in_at = r->in_len = 0;
    return;
  }
  while (!r->request_done && r->in_at < r->in_len && r->up_cap - r->up_len > FRAME_BYTES) {
    const char *data;
    size_t len;
    size_t room = r->up_cap - r->up_len - FRAME_BYTES;
    r->in_at += http_chunked_next(&r->body, r->in + r->in_at, r->in_len - r->in_at, room,
                                  &data, &len);
    if (http_chunked_error(&r->body)) {
      refuse_syntax(r);
      return;
    }
    if (r->received + len + http_chunked_announced(&r->body) > r->lim.max_body_bytes) {
      refuse(r, 413, NULL, NULL, NULL);
      return;
    }
    if (len) {
      r->up_len += (size_t)snprintf(r->up + r->up_len, FRAME_BYTES, "%zx\r\n", len);
      memcpy(r->up + r->up_len, data, len);
      memcpy(r->up + r->up_len + len, "\r\n", 2);
      r->up_len += len + 2;
      r->received += len;
    }
    if (http_chunked_done(&r->body)) {
      memcpy(r->up + r->up_len, "0\r\n\r\n", 5);
      r->up_len += 5;
      r->request_done = 1;
    }
  }
  if (r->in_at == r->in_len) r->in_at = r->in_len = 0;
}

/* Moves bytes client -> MHD until a socket would block. */
static relay_state pump_up(relay *r) {
  for (;;) {
    if (r->up_at < r->up_len && !r->mhd_gone) {
      ssize_t n = send(r->mhd_fd, r->up + r->up_at, r->up_len - r->up_at,
                       MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && errno == EAGAIN) return RELAY_GOING;
      if (n < 0) { /* MHD closed its end: its answer, if any, comes down */
        r->request_done = 1;
        r->up_at = r->up_len = 0;
        return RELAY_GOING;
      }
      r->up_at += (size_t)n;
      r->last_s = time_mono_s();
      if (r->up_at == r->up_len) r->up_at = r->up_len = 0;
      continue;
    }
    if (r->request_done || r->mhd_gone) return RELAY_GOING;
    if (r->in_at < r->in_len) { /* the up buffer is empty: parse_up makes progress */
      parse_up(r);
      continue;
    }
    ssize_t n = client_recv(r, r->in, r->in_cap);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) return RELAY_GOING;
    if (n <= 0) return RELAY_GONE; /* the client left in the middle of its request */
    r->in_len = (size_t)n;
    r->last_s = time_mono_s();
  }
}

/* Notes MHD's bytes: a "100 Continue" may come before its answer. */
static void watch_answer(relay *r, const char *p, size_t n) {
  for (size_t i = 0; i < n && !r->answer_started; i++) {
    if (r->continue_seen < CONTINUE_LEN && p[i] == continue_line[r->continue_seen])
      r->continue_seen++;
    else
      r->answer_started = 1;
  }
}

/* Moves bytes MHD -> client until a socket would block. */
static relay_state pump_down(relay *r) {
  for (;;) {
    if (r->down_at < r->down_len) {
      /* over TLS a send that must wait is repeated with the same bytes */
      ssize_t n = client_send(r, r->down + r->down_at, r->down_len - r->down_at);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && errno == EAGAIN) return RELAY_GOING;
      if (n < 0) return RELAY_GONE;
      r->down_at += (size_t)n;
      r->last_s = time_mono_s();
      if (r->down_at == r->down_len) r->down_at = r->down_len = 0;
      continue;
    }
    if (r->mhd_gone) return RELAY_FINISHED;
    ssize_t n = recv(r->mhd_fd, r->down, sizeof r->down, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) return RELAY_GOING;
    if (n <= 0) {
      r->mhd_gone = 1;
      r->request_done = 1;
      continue;
    }
    watch_answer(r, r->down, (size_t)n);
    r->down_len = (size_t)n;
    r->last_s = time_mono_s();
  }
}

/* A hung-up socket is reported by epoll whatever it is watched for: MHD's
** end leaves the set, and what it still holds is read once the down buffer
** is free (pump_down reads right after a flush). */
static void watch(relay *r, int fd, uint32_t *now, uint32_t want, relay_end *e) {
  if (*now == want) return;
  struct epoll_event ev = {.events = want, .data.ptr = e};
  if (epoll_ctl(r->ep, EPOLL_CTL_MOD, fd, &ev) == 0) *now = want;
}

/* Watches each socket for what its buffer can take next. */
static void rewatch(relay *r) {
  int up_pending = r->up_at < r->up_len && !r->mhd_gone;
  int reading_client = !r->request_done && !up_pending;
  uint32_t client = (reading_client ? EPOLLIN : 0) | (r->down_at < r->down_len ? EPOLLOUT : 0);
  uint32_t mhd = (r->down_at == r->down_len && !r->mhd_gone ? EPOLLIN : 0) |
                 (up_pending ? EPOLLOUT : 0);
  watch(r, r->client_fd, &r->client_events, client, &r->client_end);
  if (r->mhd_hup && !r->mhd_unwatched)
    r->mhd_unwatched = epoll_ctl(r->ep, EPOLL_CTL_DEL, r->mhd_fd, NULL) == 0;
  if (!r->mhd_hup) watch(r, r->mhd_fd, &r->mhd_events, mhd, &r->mhd_end);
}

/* Moves what can move; a refusal (refuse) waits for MHD, then goes to the
** gate in rs. */
static relay_state pump(relay *r, api_response *rs) {
  relay_state st = r->refusing ? RELAY_GOING : pump_up(r);
  if (st == RELAY_GOING) st = r->refusing ? finish_refusal(r, rs) : pump_down(r);
  if (st == RELAY_GOING) rewatch(r);
  return st;
}

relay_state relay_on_event(relay_end *e, uint32_t events, api_response *refusal) {
  relay *r = e->relay;
  if (r->closed) return RELAY_GOING;
  if (events & (EPOLLHUP | EPOLLERR)) {
    if (e == &r->client_end) return RELAY_GONE; /* reset, or gone both ways */
    r->mhd_hup = 1;
  }
  return pump(r, refusal);
}

/* Is the relay waiting for its client (for the request, or to take the
** answer)?  While it waits only for MHD (a handler at work, an event
** stream between events: TLS requests are all relayed), MHD's own
** timeouts govern, as for a plain connection. */
static int waits_for_client(const relay *r) {
  return (!r->request_done && r->up_at == r->up_len) || r->down_at < r->down_len;
}

relay_state relay_on_tick(relay *r, double now_s, api_response *refusal) {
  if (r->closed) return RELAY_GOING;
  if (r->refusing)
    return now_s - r->refusing_since_s > REFUSAL_WAIT_S ? give_refusal(r, refusal) : RELAY_GOING;
  if (waits_for_client(r) && now_s - r->last_s > r->lim.idle_timeout_s) return RELAY_GONE;
  if (r->request_done || now_s <= r->body_deadline_s) return RELAY_GOING;
  char secs[16];
  snprintf(secs, sizeof secs, "%d", r->lim.body_timeout_s);
  refuse(r, 408, "request_timeout",
         "the request body did not arrive within %s s of its head (body_timeout_s)", secs);
  return pump(r, refusal);
}
