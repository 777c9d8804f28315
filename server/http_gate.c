/*
** http_gate: accept, hold until the head is in, check, hand to MHD (see
** http_gate.h).  One thread and one epoll set; the connections it holds
** are its own (no lock), the count of MHD's is shared with MHD's threads.
** Plain heads are read with MSG_PEEK, never consumed, so that MHD reads
** the whole request itself; edge-triggered epoll wakes the gate once per
** arrival.  TLS connections are the gate's to decrypt (http_tls.h): their
** handshake and head are read here into a buffer of the head's limit, and
** the request is then relayed in plaintext (http_relay.h).
*/
#include "http_gate.h"

#include <errno.h>
#include <netinet/in.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include "api.h"
#include "canon.h"
#include "http_errors.h"
#include "http_head.h"
#include "http_relay.h"
#include "http_tls.h"
#include "log.h"
#include "request_id.h"
#include "timeutil.h"

/* After a refusal the client's remaining bytes are read and dropped this
** long (bounded, and for at most LINGER_MAX connections at once). */
#define LINGER_S 5.0
#define LINGER_MAX 64
#define TICK_MS 200
/* Descriptors kept for the daemon itself (store, log, epoll sets, upload
** files) beyond two per connection (its socket, a result file it streams). */
#define FD_RESERVE 128

typedef struct addr_key {
  int family;                /* AF_UNIX: no per-address limit */
  unsigned char bytes[16];
} addr_key;

typedef struct held {
  int tag;                   /* 0: not a relay_end (RELAY_TAG) */
  int fd, listener;
  tls_conn *tls;             /* a TLS listener's connection; NULL once answered */
  int handshaken;
  char *head;                /* TLS: the decrypted bytes so far (max_header_bytes + 1) */
  size_t head_len;
  struct sockaddr_storage sa;
  socklen_t salen;
  addr_key key;
  double accepted_s, deadline_s;
  int lingering;
  int forgotten;             /* out of g.held; freed after the epoll batch */
  size_t index;              /* in g.held */
  struct held *next_forgotten;
} held;

typedef struct mhd_conn {    /* one connection MHD holds */
  addr_key key;
  ino_t ino;                 /* its socket's */
  int done;                  /* a relay's, whose client is gone: not counted */
  struct mhd_conn *prev, *next;
} mhd_conn;

static struct {
  gate_limits lim;
  gate_listener ls[2];
  int nls, ep, wake, started;
  double paused_until_s[2];  /* a listener out of the epoll set until then */
  pthread_t thread;
  atomic_int stop;
  held **held;
  size_t n, cap, lingering;
  relay **relays;            /* chunked requests relayed (http_relay.h) */
  size_t nrelays, relay_cap;
  int relays_closed;         /* some are to be freed after this batch */
  held *forgotten;           /* likewise: connections forgotten this batch */
  char *peek;                /* max_header_bytes + 1 */
  pthread_mutex_t mu;        /* guards the four below */
  mhd_conn *mhd_list;
  size_t mhd_n;
  int given[LINGER_MAX];     /* gate_refuse_fd's, to adopt */
  size_t ngiven;
} g = {.mu = PTHREAD_MUTEX_INITIALIZER, .ep = -1, .wake = -1};

static addr_key key_of(const struct sockaddr *sa) {
  addr_key k = {sa ? sa->sa_family : AF_UNIX, {0}};
  if (k.family == AF_INET)
    memcpy(k.bytes, &((const struct sockaddr_in *)sa)->sin_addr, 4);
  else if (k.family == AF_INET6)
    memcpy(k.bytes, &((const struct sockaddr_in6 *)sa)->sin6_addr, 16);
  else
    k.family = AF_UNIX;
  return k;
}

static int same_key(const addr_key *a, const addr_key *b) {
  return a->family == b->family && memcmp(a->bytes, b->bytes, sizeof a->bytes) == 0;
}

/* -- MHD's connections ------------------------------------------------ */

void gate_notify_connection(void *cls, struct MHD_Connection *c, void **socket_context,
                            enum MHD_ConnectionNotificationCode code) {
  (void)cls;
  pthread_mutex_lock(&g.mu);
  if (code == MHD_CONNECTION_NOTIFY_STARTED) {
    mhd_conn *m = calloc(1, sizeof *m);
    const union MHD_ConnectionInfo *ci =
        MHD_get_connection_info(c, MHD_CONNECTION_INFO_CLIENT_ADDRESS);
    const union MHD_ConnectionInfo *fi =
        MHD_get_connection_info(c, MHD_CONNECTION_INFO_CONNECTION_FD);
    struct stat st;
    if (m) {
      m->key = key_of(ci ? ci->client_addr : NULL);
      m->ino = fi && fstat(fi->connect_fd, &st) == 0 ? st.st_ino : 0;
      m->next = g.mhd_list;
      if (g.mhd_list) g.mhd_list->prev = m;
      g.mhd_list = m;
      g.mhd_n++;
    }
    *socket_context = m;
  } else if (*socket_context) {
    mhd_conn *m = *socket_context;
    if (m->prev) m->prev->next = m->next;
    else g.mhd_list = m->next;
    if (m->next) m->next->prev = m->prev;
    g.mhd_n--;
    free(m);
    *socket_context = NULL;
  }
  pthread_mutex_unlock(&g.mu);
}

/* A relay the gate ended (refused, or its client gone) leaves MHD's end
** of its socketpair to MHD, which notices the close a moment later: its
** client, already answered or gone, must not count toward the limits
** meanwhile (a client's next connection would be refused 503). */
static void mhd_conn_done(ino_t ino) {
  pthread_mutex_lock(&g.mu);
  for (mhd_conn *m = g.mhd_list; m; m = m->next)
    if (m->ino == ino) m->done = 1;
  pthread_mutex_unlock(&g.mu);
}

/* -- the connections held here ---------------------------------------- */

static size_t count_address(const addr_key *k, size_t *total) {
  size_t n = 0;
  for (size_t i = 0; i < g.n; i++)
    if (!g.held[i]->lingering && same_key(&g.held[i]->key, k)) n++;
  pthread_mutex_lock(&g.mu);
  size_t done = 0;
  for (const mhd_conn *m = g.mhd_list; m; m = m->next) {
    done += m->done;
    if (same_key(&m->key, k) && !m->done) n++;
  }
  *total = g.n - g.lingering + g.mhd_n - done;
  pthread_mutex_unlock(&g.mu);
  return n;
}

/* The newest connection still sending its head, of address k (NULL: of
** the address holding the most such connections). */
static held *newest_idle(const addr_key *k) {
  held *best = NULL;
  size_t best_count = 0;
  for (size_t i = 0; i < g.n; i++) {
    held *h = g.held[i];
    if (h->lingering || (k && !same_key(&h->key, k))) continue;
    size_t count = 1;
    if (!k)
      for (size_t j = 0; j < g.n; j++)
        if (j != i && !g.held[j]->lingering && same_key(&g.held[j]->key, &h->key)) count++;
    if (!best || count > best_count ||
        (count == best_count && h->accepted_s > best->accepted_s)) {
      best = h;
      best_count = count;
    }
  }
  return best;
}

/* A connection is freed only after the epoll batch that forgot it: one
** event can forget another connection (an accept sheds the newest idle
** one, and drops it when the linger set is full or descriptors run out)
** whose own event may come later in the same batch. */
static void forget(held *h) {
  epoll_ctl(g.ep, EPOLL_CTL_DEL, h->fd, NULL);
  if (h->lingering) g.lingering--;
  g.held[h->index] = g.held[--g.n];
  g.held[h->index]->index = h->index;
  h->forgotten = 1;
  h->next_forgotten = g.forgotten;
  g.forgotten = h;
}

static void free_forgotten(void) {
  while (g.forgotten) {
    held *next = g.forgotten->next_forgotten;
    free(g.forgotten->head);
    free(g.forgotten);
    g.forgotten = next;
  }
}

static void drop(held *h) {
  tls_conn_end(h->tls);
  h->tls = NULL;
  close(h->fd);
  forget(h);
}

/* The pieces of an answer in one TLS record (the answer fits in one);
** 0, or -1 with errno. */
static int send_answer_tls(tls_conn *tls, const struct iovec *iov, size_t n) {
  char buf[4096];
  size_t len = 0;
  for (size_t i = 0; i < n; i++) {
    size_t k = iov[i].iov_len < sizeof buf - len ? iov[i].iov_len : sizeof buf - len;
    memcpy(buf + len, iov[i].iov_base, k);
    len += k;
  }
  for (size_t at = 0; at < len;) {
    ssize_t sent = tls_conn_send(tls, buf + at, len - at);
    if (sent < 0 && errno == EINTR) continue;
    if (sent < 0) return -1;
    at += (size_t)sent;
  }
  return 0;
}

static const char *reason(int status) {
  switch (status) {
  case 400: return "Bad Request";
  case 408: return "Request Timeout";
  case 413: return "Content Too Large";
  case 431: return "Request Header Fields Too Large";
  case 503: return "Service Unavailable";
  case 505: return "HTTP Version Not Supported";
  default: return "Error";
  }
}

/* Writes rs (an error) as a whole HTTP answer, over TLS if tls; best
** effort: the socket's buffer is empty, and the answer is small. */
static void send_answer(int fd, tls_conn *tls, const api_response *rs) {
  size_t len = 0;
  char *body = canon_dump(rs->json, 0, &len);
  char id[REQUEST_ID_MAX + 1];
  request_id_pick(NULL, id);
  char head[512];
  int hn = snprintf(head, sizeof head,
                    "HTTP/1.1 %d %s\r\nContent-Type: application/json\r\n"
                    "Content-Length: %zu\r\nCache-Control: no-store\r\nConnection: close\r\n"
                    "X-Request-Id: %s\r\n%s\r\n",
                    rs->status, reason(rs->status), len + 1, id,
                    rs->status == 503 ? "Retry-After: 1\r\n" : "");
  struct iovec iov[3] = {{head, (size_t)hn}, {body, len}, {"\n", 1}};
  struct msghdr msg = {.msg_iov = iov, .msg_iovlen = body ? 3 : 1};
  int failed = tls ? send_answer_tls(tls, iov, msg.msg_iovlen)
                   : sendmsg(fd, &msg, MSG_NOSIGNAL | MSG_DONTWAIT) < 0;
  if (failed) log_debug(0, "http: answering a refused connection: %s", strerror(errno));
  free(body);
}

/* Answers, then reads and drops what the client still sends (unless too
** many do already), so that it sees the answer rather than a reset. */
static void refuse(held *h, api_response *rs) {
  /* debug: a flood would otherwise write a line per connection */
  log_debug(0, "http: refused a connection with %d: %s", rs->status,
           json_string_value(json_object_get(json_object_get(rs->json, "error"), "message")));
  /* a TLS connection still in its handshake cannot be answered */
  if (!h->tls || h->handshaken) send_answer(h->fd, h->tls, rs);
  api_response_free(rs);
  tls_conn_end(h->tls);
  h->tls = NULL;
  shutdown(h->fd, SHUT_WR);
  if (g.lingering >= LINGER_MAX) {
    drop(h);
    return;
  }
  h->lingering = 1;
  g.lingering++;
  h->deadline_s = time_mono_s() + LINGER_S;
}

static void refuse_with(held *h, int status, const char *code, const char *message) {
  api_response rs;
  api_response_init(&rs);
  api_error(&rs, status, code, NULL, "%s", message);
  refuse(h, &rs);
}

static void shed(held *h, const char *limit, int value) {
  char why[256];
  snprintf(why, sizeof why,
           "connection closed to admit another: %s = %d reached, and this one had not sent "
           "its request yet", limit, value);
  refuse_with(h, 503, "unavailable", why);
}

/* Connections that the open-files limit leaves room for, read at each
** accept (an administrator may lower it with prlimit). */
static int fd_cap(void) {
  struct rlimit rl;
  if (getrlimit(RLIMIT_NOFILE, &rl) < 0 || rl.rlim_cur == RLIM_INFINITY) return INT32_MAX;
  rlim_t spare = rl.rlim_cur > LINGER_MAX + FD_RESERVE ? rl.rlim_cur - LINGER_MAX - FD_RESERVE : 0;
  return spare / 2 > INT32_MAX ? INT32_MAX : spare / 2 > 0 ? (int)(spare / 2) : 1;
}

/* Makes room for a new connection from k; 0 if none can be made. */
static int make_room(const addr_key *k) {
  size_t total;
  size_t mine = count_address(k, &total);
  if (k->family != AF_UNIX && mine >= (size_t)g.lim.per_ip_connection_limit) {
    held *v = newest_idle(k);
    if (!v) return 0;
    shed(v, "per_ip_connection_limit", g.lim.per_ip_connection_limit);
    total--;
  }
  /* A relay holds two descriptors more than a connection: it counts twice
  ** against the open-files limit. */
  int cap = fd_cap();
  int by_limit = total >= (size_t)g.lim.connection_limit;
  int by_files = !by_limit && total + g.nrelays >= (size_t)cap;
  if (by_limit || by_files) {
    held *v = newest_idle(NULL);
    if (!v) return 0;
    shed(v, by_files ? "connection_limit (lowered to fit the open-files limit)" : "connection_limit",
         by_files ? cap : g.lim.connection_limit);
  }
  return 1;
}

static void hand_over(int fd, int listener, const struct sockaddr *sa, socklen_t salen) {
  if (MHD_add_connection(g.ls[listener].mhd, fd, sa, salen) != MHD_YES)
    log_warn(0, "http: MHD did not take a connection: %s", strerror(errno)); /* closed it */
}

static int hold(int fd, int listener, const struct sockaddr_storage *sa, socklen_t salen,
                const addr_key *k);

/* Answers rs on fd and closes it: a connection the gate holds no more. */
static void answer_and_close(int fd, tls_conn *tls, api_response *rs) {
  send_answer(fd, tls, rs);
  api_response_free(rs);
  tls_conn_end(tls);
  close(fd);
}

/* A chunked or TLS request: MHD gets a socketpair, the gate relays
** (http_relay.h). */
static void start_relay(const relay_client *c, int listener, const struct sockaddr_storage *sa,
                        socklen_t salen, const http_head *head, int upload, size_t limit) {
  relay_limits rl = {head->chunked, head->has_length ? head->content_length : 0, limit, upload,
                     g.lim.body_timeout_s, g.lim.idle_timeout_s, g.lim.max_header_bytes,
                     sa->ss_family == AF_UNIX};
  size_t head_len = head->len;
  int mhd_fd = -1;
  relay *r = NULL;
  if (g.nrelays == g.relay_cap) {
    size_t cap = g.relay_cap ? 2 * g.relay_cap : 16;
    relay **p = realloc(g.relays, cap * sizeof *p);
    if (p) {
      g.relays = p;
      g.relay_cap = cap;
    }
  }
  if (g.nrelays < g.relay_cap) r = relay_open(g.ep, c, head_len, &rl, &mhd_fd);
  if (!r) {
    log_warn(0, "http: cannot relay a request: %s", strerror(errno));
    api_response rs;
    api_response_init(&rs);
    api_error(&rs, 503, "unavailable", NULL, "the request could not be taken; try again");
    answer_and_close(c->fd, c->tls, &rs);
    return;
  }
  g.relays[g.nrelays++] = r;
  hand_over(mhd_fd, listener, (const struct sockaddr *)sa, salen);
}

/* Puts fd, answered (or whose answer is all sent), into the lingering set:
** its client's remaining bytes are read and dropped for LINGER_S. */
static void linger_fd(int fd) {
  struct sockaddr_storage none = {.ss_family = AF_UNIX};
  addr_key k = {AF_UNIX, {0}};
  shutdown(fd, SHUT_WR);
  if (g.lingering >= LINGER_MAX || hold(fd, -1, &none, sizeof none.ss_family, &k) < 0) {
    close(fd);
    return;
  }
  held *h = g.held[g.n - 1];
  h->lingering = 1;
  g.lingering++;
  h->deadline_s = time_mono_s() + LINGER_S;
}

/* Acts on what a relay has come to. */
static void settle(relay *r, relay_state st, api_response *rs) {
  if (st == RELAY_GOING) {
    api_response_free(rs);
    return;
  }
  tls_conn *tls = relay_tls(r);
  if (st != RELAY_FINISHED) mhd_conn_done(relay_mhd_ino(r));
  int fd = relay_close(r);
  g.relays_closed = 1;
  if (st == RELAY_REFUSED) {
    log_debug(0, "http: refused a relayed request with %d: %s", rs->status,
              json_string_value(json_object_get(json_object_get(rs->json, "error"), "message")));
    send_answer(fd, tls, rs);
  }
  api_response_free(rs);
  tls_conn_end(tls);
  if (st == RELAY_GONE) close(fd);
  else linger_fd(fd);
}

static void on_relay_event(relay_end *e, uint32_t events) {
  api_response rs;
  api_response_init(&rs);
  settle(e->relay, relay_on_event(e, events, &rs), &rs);
}

/* Frees the relays closed in the last batch of events. */
static void free_closed_relays(void) {
  if (!g.relays_closed) return;
  g.relays_closed = 0;
  for (size_t i = g.nrelays; i-- > 0;)
    if (relay_closed(g.relays[i])) {
      relay_free(g.relays[i]);
      g.relays[i] = g.relays[--g.nrelays];
    }
}

/* Checks the head in data (n bytes so far, of at most cap) once it is
** complete, and hands the request over or refuses it. */
static void check_head(held *h, const char *data, size_t n, size_t cap) {
  size_t end = http_head_end(data, n);
  char message[512];
  if (!end) {
    if (n < cap) return;
    snprintf(message, sizeof message, "the request head exceeds %zu bytes (max_header_bytes)",
             g.lim.max_header_bytes);
    refuse_with(h, 431, "headers_too_large", message);
    return;
  }
  http_head head;
  int status = http_head_check(data, end, &head, message, sizeof message);
  if (status) {
    refuse_with(h, status, status == 505 ? "http_version_not_supported" : "malformed_request",
                message);
    return;
  }
  int upload = strcmp(head.method, "POST") == 0 && strcmp(head.path, "/v1/packings") == 0;
  size_t limit = upload ? g.lim.max_upload_bytes : g.lim.max_body_bytes;
  if (head.has_length && head.content_length > limit) {
    api_response rs;
    api_response_init(&rs);
    api_error_too_large(&rs, upload, limit);
    refuse(h, &rs);
    return;
  }
  relay_client c = {h->fd, h->tls, h->head, h->head_len};
  int listener = h->listener;
  struct sockaddr_storage sa = h->sa;
  socklen_t salen = h->salen;
  h->tls = NULL; /* the relay's now; h->head stays until h is freed */
  forget(h);
  if (head.chunked || c.tls) start_relay(&c, listener, &sa, salen, &head, upload, limit);
  else hand_over(c.fd, listener, (struct sockaddr *)&sa, salen);
}

/* A plain connection's head so far, peeked at. */
static void on_plain_head_data(held *h) {
  size_t cap = g.lim.max_header_bytes + 1;
  ssize_t n = recv(h->fd, g.peek, cap, MSG_PEEK);
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return;
  if (n <= 0) {
    drop(h); /* gone before its request */
    return;
  }
  check_head(h, g.peek, (size_t)n, cap);
}

/* A TLS connection: its handshake, then its head, decrypted until the
** socket has no more (edge-triggered epoll) or the head's limit is read. */
static void on_tls_head_data(held *h) {
  if (!h->handshaken) {
    int rc = tls_conn_handshake(h->tls);
    if (rc < 0) drop(h); /* not TLS, or a failed handshake: nothing to answer */
    if (rc <= 0) return;
    h->handshaken = 1;
  }
  size_t cap = g.lim.max_header_bytes + 1;
  if (!h->head && !(h->head = malloc(cap))) {
    drop(h);
    return;
  }
  while (h->head_len < cap) {
    ssize_t n = tls_conn_recv(h->tls, h->head + h->head_len, cap - h->head_len);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) break;
    if (n <= 0) {
      drop(h);
      return;
    }
    h->head_len += (size_t)n;
  }
  check_head(h, h->head, h->head_len, cap);
}

static void on_head_data(held *h) {
  if (h->tls) on_tls_head_data(h);
  else on_plain_head_data(h);
}

static void on_linger_data(held *h) {
  for (;;) {
    ssize_t n = recv(h->fd, g.peek, g.lim.max_header_bytes + 1, 0);
    if (n > 0) continue;
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) return;
    drop(h);
    return;
  }
}

static int hold(int fd, int listener, const struct sockaddr_storage *sa, socklen_t salen,
                const addr_key *k) {
  if (g.n == g.cap) {
    size_t cap = g.cap ? 2 * g.cap : 64;
    held **p = realloc(g.held, cap * sizeof *p);
    if (!p) return -1;
    g.held = p;
    g.cap = cap;
  }
  held *h = calloc(1, sizeof *h);
  if (!h) return -1;
  *h = (held){.fd = fd, .listener = listener, .sa = *sa, .salen = salen, .key = *k,
              .accepted_s = time_mono_s(), .index = g.n};
  h->deadline_s = h->accepted_s + g.lim.headers_timeout_s; /* a handshake included */
  /* a handshake may wait for the socket to take bytes, too */
  int tls = listener >= 0 && g.ls[listener].tls;
  struct epoll_event ev = {.events = EPOLLIN | EPOLLRDHUP | EPOLLET | (tls ? EPOLLOUT : 0),
                           .data.ptr = h};
  if ((tls && !(h->tls = tls_conn_new(fd))) || epoll_ctl(g.ep, EPOLL_CTL_ADD, fd, &ev) < 0) {
    tls_conn_end(h->tls);
    free(h);
    return -1;
  }
  g.held[g.n++] = h;
  if (listener >= 0) on_head_data(h); /* bytes may have come with the connection */
  return 0;
}

/* A connection refused at accept (nothing can be shed): told so, closed. */
static void refuse_at_accept(int fd, int listener) {
  api_response rs;
  api_response_init(&rs);
  api_error(&rs, 503, "unavailable", NULL,
            "too many connections (connection_limit %d, per_ip_connection_limit %d), all "
            "busy; try again", g.lim.connection_limit, g.lim.per_ip_connection_limit);
  if (g.ls[listener].tls) log_debug(0, "http: %s", json_string_value(json_object_get(
                                      json_object_get(rs.json, "error"), "message")));
  else send_answer(fd, NULL, &rs); /* TLS would need a handshake first */
  api_response_free(&rs);
  close(fd);
}

/* Out of descriptors (EMFILE) with nothing to shed, or another accept
** failure: the listener
** (level-triggered) would wake the gate at once, again and again; it rests
** until the next tick instead, and the client waits in the backlog. */
static void pause_listener(int listener) {
  log_warn(0, "http: accept: %s; accepting again in %d ms", strerror(errno), TICK_MS);
  epoll_ctl(g.ep, EPOLL_CTL_DEL, g.ls[listener].fd, NULL);
  g.paused_until_s[listener] = time_mono_s() + TICK_MS / 1000.0;
}

static void resume_listeners(double now) {
  for (int i = 0; i < g.nls; i++) {
    if (g.paused_until_s[i] == 0 || g.paused_until_s[i] > now) continue;
    struct epoll_event ev = {.events = EPOLLIN, .data.ptr = &g.ls[i]};
    if (epoll_ctl(g.ep, EPOLL_CTL_ADD, g.ls[i].fd, &ev) == 0) g.paused_until_s[i] = 0;
  }
}

static void on_accept(int listener) {
  for (;;) {
    struct sockaddr_storage sa;
    socklen_t salen = sizeof sa;
    int fd = accept4(g.ls[listener].fd, (struct sockaddr *)&sa, &salen,
                     SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) {
      if (errno == EINTR || errno == ECONNABORTED) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) return;
      held *v = errno == EMFILE || errno == ENFILE ? newest_idle(NULL) : NULL;
      if (!v) {
        pause_listener(listener);
        return;
      }
      drop(v); /* its descriptor admits the next connection */
      continue;
    }
    addr_key k = key_of((struct sockaddr *)&sa);
    if (!make_room(&k)) refuse_at_accept(fd, listener);
    else if (hold(fd, listener, &sa, salen, &k) < 0) close(fd);
  }
}

void gate_refuse_fd(int fd, api_response *rs) {
  send_answer(fd, NULL, rs);
  api_response_free(rs);
  shutdown(fd, SHUT_WR);
  uint64_t one = 1;
  pthread_mutex_lock(&g.mu); /* gate_stop closes g.wake under it */
  int kept = g.started && g.ngiven < LINGER_MAX;
  if (kept) g.given[g.ngiven++] = fd;
  if (kept && write(g.wake, &one, sizeof one) < 0)
    log_debug(0, "http: waking the gate: %s", strerror(errno));
  pthread_mutex_unlock(&g.mu);
  if (!kept) close(fd);
}

/* Takes gate_refuse_fd's sockets into the lingering set. */
static void adopt_given(void) {
  uint64_t count;
  if (read(g.wake, &count, sizeof count) < 0 && errno != EAGAIN)
    log_debug(0, "http: the gate's wake-up: %s", strerror(errno));
  pthread_mutex_lock(&g.mu);
  int fds[LINGER_MAX];
  size_t n = g.ngiven;
  memcpy(fds, g.given, n * sizeof *fds);
  g.ngiven = 0;
  pthread_mutex_unlock(&g.mu);
  for (size_t i = 0; i < n; i++) linger_fd(fds[i]); /* shut down already: again is harmless */
}

static void on_tick(void) {
  double now = time_mono_s();
  resume_listeners(now);
  char message[160];
  snprintf(message, sizeof message,
           "the request head did not arrive within %d s (headers_timeout_s)",
           g.lim.headers_timeout_s);
  for (size_t i = g.n; i-- > 0;) {
    if (i >= g.n || g.held[i]->deadline_s > now) continue;
    /* no answer can go to a TLS connection before its handshake */
    if (g.held[i]->lingering || (g.held[i]->tls && !g.held[i]->handshaken)) drop(g.held[i]);
    else refuse_with(g.held[i], 408, "request_timeout", message);
  }
  for (size_t i = 0; i < g.nrelays; i++) {
    api_response rs;
    api_response_init(&rs);
    settle(g.relays[i], relay_on_tick(g.relays[i], now, &rs), &rs);
  }
  free_closed_relays();
}

static void *gate_main(void *arg) {
  (void)arg;
  struct epoll_event evs[64];
  double next_tick = 0;
  while (!atomic_load(&g.stop)) {
    int n = epoll_wait(g.ep, evs, 64, TICK_MS);
    for (int i = 0; i < n; i++) {
      void *p = evs[i].data.ptr;
      if (p == &g.wake) {
        adopt_given();
        continue;
      }
      if (p == &g.ls[0] || p == &g.ls[1]) on_accept(p == &g.ls[0] ? 0 : 1);
      else if (*(int *)p == RELAY_TAG) on_relay_event(p, evs[i].events);
      else if (((held *)p)->forgotten) continue;
      else if (((held *)p)->lingering) on_linger_data(p);
      else on_head_data(p);
    }
    free_closed_relays();
    free_forgotten();
    double now = time_mono_s();
    if (now >= next_tick) {
      on_tick();
      next_tick = now + TICK_MS / 1000.0;
    }
    free_forgotten();
  }
  return NULL;
}

/* Room for every connection the limits allow, and the daemon's own files. */
static void raise_fd_limit(int connections) {
  struct rlimit rl;
  rlim_t want = 2 * (rlim_t)connections + LINGER_MAX + FD_RESERVE;
  if (getrlimit(RLIMIT_NOFILE, &rl) < 0 || rl.rlim_cur >= want) return;
  rl.rlim_cur = rl.rlim_max < want ? rl.rlim_max : want;
  if (setrlimit(RLIMIT_NOFILE, &rl) < 0 || rl.rlim_cur < want)
    log_warn(0, "http: open files limited to %llu, too few for connection_limit %d: "
                "connections are limited to %d",
             (unsigned long long)rl.rlim_cur, connections, fd_cap());
}

int gate_start(const gate_limits *lim, const gate_listener *ls, int n) {
  g.lim = *lim;
  g.nls = n;
  memcpy(g.ls, ls, (size_t)n * sizeof *ls);
  raise_fd_limit(lim->connection_limit);
  g.peek = malloc(lim->max_header_bytes + 1);
  g.ep = epoll_create1(EPOLL_CLOEXEC);
  g.wake = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  int ok = g.peek && g.ep >= 0 && g.wake >= 0;
  struct epoll_event ev = {.events = EPOLLIN, .data.ptr = &g.wake};
  ok = ok && epoll_ctl(g.ep, EPOLL_CTL_ADD, g.wake, &ev) == 0;
  for (int i = 0; ok && i < n; i++) {
    ev = (struct epoll_event){.events = EPOLLIN, .data.ptr = &g.ls[i]};
    ok = epoll_ctl(g.ep, EPOLL_CTL_ADD, ls[i].fd, &ev) == 0;
  }
  atomic_store(&g.stop, 0);
  pthread_mutex_lock(&g.mu);
  ok = ok && pthread_create(&g.thread, NULL, gate_main, NULL) == 0;
  g.started = ok;
  pthread_mutex_unlock(&g.mu);
  if (!ok) {
    log_error(0, "http: cannot start the connection gate: %s", strerror(errno));
    gate_stop();
    return -1;
  }
  return 0;
}

void gate_stop(void) {
  atomic_store(&g.stop, 1);
  if (g.started) {
    uint64_t one = 1;
    if (write(g.wake, &one, sizeof one) < 0) log_debug(0, "http: waking the gate: %s", strerror(errno));
    pthread_join(g.thread, NULL);
    pthread_mutex_lock(&g.mu);
    g.started = 0;
    for (size_t i = 0; i < g.ngiven; i++) close(g.given[i]);
    g.ngiven = 0;
    pthread_mutex_unlock(&g.mu);
  }
  while (g.n > 0) drop(g.held[g.n - 1]);
  free_forgotten();
  for (size_t i = 0; i < g.nrelays; i++) {
    if (!relay_closed(g.relays[i])) {
      tls_conn *tls = relay_tls(g.relays[i]);
      int fd = relay_close(g.relays[i]);
      tls_conn_end(tls);
      close(fd);
    }
    relay_free(g.relays[i]);
  }
  free(g.relays);
  g.relays = NULL;
  g.nrelays = g.relay_cap = 0;
  for (int i = 0; i < g.nls; i++) close(g.ls[i].fd);
  g.nls = 0;
  if (g.ep >= 0) close(g.ep);
  pthread_mutex_lock(&g.mu);
  if (g.wake >= 0) close(g.wake);
  g.ep = g.wake = -1;
  pthread_mutex_unlock(&g.mu);
  free(g.held);
  free(g.peek);
  g.held = NULL;
  g.peek = NULL;
  g.cap = 0;
}
