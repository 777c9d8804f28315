/*
** http: MHD daemon and request plumbing (see http.h).
*/
#include "http.h"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <microhttpd.h>
#include <netinet/in.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "api.h"
#include "audit.h"
#include "auth.h"
#include "disk_health.h"
#include "peer_auth.h"
#include "tls.h"
#include "canon.h"
#include "events.h"
#include "http_errors.h"
#include "http_gate.h"
#include "http_events.h"
#include "job_events.h"
#include "web.h"
#include "log.h"
#include "metrics.h"
#include "packings.h"
#include "request_id.h"
#include "timeutil.h"

/* A declared body this many times over the limit is answered before it is
** read (a backstop: the gate answers every declared oversized body itself). */
#define DISCARD_FACTOR 4
/* What one read of a streamed file body asks for. */
#define STREAM_BLOCK_BYTES (64u << 10)

typedef struct req {
  double t0_s;
  double body_deadline_s;   /* the body must be in by then (body_timeout_s) */
  int headers_seen;
  int counted_upload;       /* holds one of max_concurrent_uploads */
  char *body;
  size_t len, cap, received;
  size_t limit;         /* max_body_bytes, or max_upload_bytes for uploads */
  int too_large;
  int discard;          /* read the body and drop it (wrong upload type) */
  int status;
  route_id route;
  /* POST /v1/packings streams its body to a file, never into memory, and
  ** is read and checked on a thread of its own (seconds for a big file)
  ** while its connection is suspended, so that the MHD thread goes on
  ** serving its other connections. */
  int is_upload;
  int busy;             /* max_concurrent_uploads reached: read, drop, 503 */
  int upload_fd;
  char upload_path[1400];
  char content_type[256];
  int deferred_started;
  atomic_int deferred_ready;
  api_response deferred;
  struct MHD_Connection *conn;
  /* The caller, resolved once when the headers are in (before an upload's
  ** body is written anywhere). */
  auth_result auth;
  user_info caller;
  /* For the X-Request-Id answer header, the log lines and the audit. */
  char request_id[REQUEST_ID_MAX + 1];
  char client[INET6_ADDRSTRLEN];
  char method[16];
  char path[256];
} req;

static struct MHD_Daemon *daemon_g;
/* --socket: a second daemon on a Unix socket; its requests carry
** &socket_mark as their cls (callers are their peers, peer_auth.h). */
static struct MHD_Daemon *socket_g;
static char socket_path_g[256];
static tls_files tls_g; /* kept while the daemon runs */
static int socket_mark;
static size_t max_body_g, max_upload_g;
static int body_timeout_g, max_uploads_g;
static char allowed_origins_g[1024];
static atomic_int uploads_in_flight;
/* Packing uploads being received or checked (max_concurrent_uploads). */
static atomic_int uploads_open;

static req *req_new(void) {
  req *r = calloc(1, sizeof *r);
  if (r) {
    r->t0_s = time_mono_s();
    r->route = ROUTE_NONE;
    r->limit = max_body_g;
    r->upload_fd = -1;
  }
  return r;
}

/* Closes (and unless keep, removes) the upload file.  Every answer to an
** upload removes it before the answer is queued: a client that has its
** answer must find no upload file left (on_completed, which also removes
** it, runs only after the answer is sent). */
static void upload_close(req *r, int keep) {
  if (r->upload_fd >= 0) close(r->upload_fd);
  r->upload_fd = -1;
  if (!keep && r->upload_path[0]) {
    unlink(r->upload_path);
    r->upload_path[0] = '\0';
  }
}

/* MHD calls this first for every request: the earliest moment to start the
** latency clock. */
static void *on_uri(void *cls, const char *uri, struct MHD_Connection *c) {
  (void)cls; (void)uri; (void)c;
  return req_new();
}

static void on_completed(void *cls, struct MHD_Connection *c, void **con_cls,
                         enum MHD_RequestTerminationCode toe) {
  (void)cls; (void)c;
  req *r = *con_cls;
  if (!r) return;
  double dt = time_mono_s() - r->t0_s;
  if (r->status) metrics_observe(r->route, r->status, dt);
  if (toe != MHD_REQUEST_TERMINATED_COMPLETED_OK && r->status)
    log_debug(0, "http: response %d not fully sent (termination %d)", r->status, (int)toe);
  upload_close(r, 0);
  if (r->counted_upload) atomic_fetch_sub(&uploads_open, 1);
  if (atomic_load(&r->deferred_ready)) api_response_free(&r->deferred);
  free(r->body);
  free(r);
  *con_cls = NULL;
}

/* Percent-decoding like MHD's default, except that %00 stays as it is: a NUL
** in a path would otherwise cut "/v1/jobs/1%00x" down to "/v1/jobs/1". */
static int hexval(char ch) {
  if (ch >= '0' && ch <= '9') return ch - '0';
  if (ch >= 'a' && ch <= 'f') return ch - 'a' + 10;
  if (ch >= 'A' && ch <= 'F') return ch - 'A' + 10;
  return -1;
}

static size_t unescape(void *cls, struct MHD_Connection *c, char *s) {
  (void)cls; (void)c;
  char *w = s;
  for (const char *p = s; *p; p++) {
    int hi, lo;
    if (p[0] == '%' && (hi = hexval(p[1])) >= 0 && (lo = hexval(p[2])) >= 0 &&
        (hi | lo) != 0) {
      *w++ = (char)(hi * 16 + lo);
      p += 2;
    } else {
      *w++ = *p;
    }
  }
  *w = '\0';
  return (size_t)(w - s);
}

typedef struct args_buf {
  api_query_arg *args;
  size_t n, cap;
} args_buf;

static enum MHD_Result collect_arg(void *cls, enum MHD_ValueKind kind,
                                   const char *key, const char *value) {
  (void)kind;
  args_buf *b = cls;
  if (b->n < b->cap) b->args[b->n++] = (api_query_arg){key, value};
  return MHD_YES;
}

static void add_header(struct MHD_Response *resp, const char *name, const char *value) {
  if (value && value[0]) MHD_add_response_header(resp, name, value);
}

/* A file body read from disk as it is sent, never held in memory: bytes
** [offset, offset + length) of fd, then the suffix (result.json's spliced
** members).  MHD's own fd response (sendfile where it can) when there is no
** suffix.  The response owns fd and suffix from here on, also on failure. */
typedef struct stream_body {
  int fd;
  uint64_t offset, length;
  char *suffix;
  size_t suffix_len;
} stream_body;

static ssize_t stream_read(void *cls, uint64_t pos, char *buf, size_t max) {
  stream_body *b = cls;
  if (pos < b->length) {
    size_t n = b->length - pos < max ? (size_t)(b->length - pos) : max;
    ssize_t got;
    do got = pread(b->fd, buf, n, (off_t)(b->offset + pos));
    while (got < 0 && errno == EINTR);
    return got > 0 ? got : MHD_CONTENT_READER_END_WITH_ERROR; /* shrunk under us */
  }
  size_t at = (size_t)(pos - b->length);
  if (at >= b->suffix_len) return MHD_CONTENT_READER_END_OF_STREAM;
  size_t n = b->suffix_len - at < max ? b->suffix_len - at : max;
  memcpy(buf, b->suffix + at, n);
  return (ssize_t)n;
}

static void stream_free(void *cls) {
  stream_body *b = cls;
  close(b->fd);
  free(b->suffix);
  free(b);
}

static struct MHD_Response *stream_response(int fd, uint64_t offset, uint64_t length,
                                            char *suffix, size_t suffix_len) {
  if (!suffix) {
    struct MHD_Response *r = MHD_create_response_from_fd_at_offset64(length, fd, offset);
    if (!r) close(fd);
    return r;
  }
  stream_body *b = malloc(sizeof *b);
  struct MHD_Response *r = b ? MHD_create_response_from_callback(
                                   length + suffix_len, STREAM_BLOCK_BYTES, stream_read, b,
                                   stream_free)
                             : NULL;
  if (b && !r) free(b);
  if (!r) {
    close(fd);
    free(suffix);
    return NULL;
  }
  *b = (stream_body){fd, offset, length, suffix, suffix_len};
  return r;
}

/* Builds the MHD response from rs; NULL on failure. */
static struct MHD_Response *make_response(struct MHD_Connection *c, api_response *rs) {
  struct MHD_Response *resp = NULL;
  if (rs->stream) {
    resp = http_events_response(c, rs);
  } else if (rs->fd >= 0) {
    resp = stream_response(rs->fd, rs->fd_offset, rs->fd_size, rs->suffix, rs->suffix_len);
    rs->fd = -1; /* stream_response owns them now */
    rs->suffix = NULL;
  } else {
    size_t len = 0;
    char *text = NULL;
    if (rs->json) {
      text = canon_dump(rs->json, 0, &len);
      char *nl = text ? realloc(text, len + 2) : NULL;
      if (nl) {
        text = nl;
        text[len++] = '\n';
        text[len] = '\0';
      }
      rs->content_type = "application/json";
    } else {
      text = rs->text;
      len = rs->text_len;
      rs->text = NULL;
    }
    if (!text) return NULL;
    resp = MHD_create_response_from_buffer(len, text, MHD_RESPMEM_MUST_FREE);
    if (!resp) free(text);
  }
  if (!resp) return NULL;
  add_header(resp, MHD_HTTP_HEADER_CONTENT_TYPE, rs->content_type);
  add_header(resp, MHD_HTTP_HEADER_LOCATION, rs->location);
  add_header(resp, MHD_HTTP_HEADER_ALLOW, rs->allow);
  add_header(resp, "Content-Disposition", rs->disposition);
  add_header(resp, "X-Content-SHA256", rs->sha256);
  add_header(resp, MHD_HTTP_HEADER_CONTENT_RANGE, rs->content_range);
  if (rs->accept_ranges) add_header(resp, MHD_HTTP_HEADER_ACCEPT_RANGES, "bytes");
  add_header(resp, MHD_HTTP_HEADER_CACHE_CONTROL, "no-store");
  /* One request per connection: each passes the gate's checks (http_gate.h). */
  add_header(resp, MHD_HTTP_HEADER_CONNECTION, "close");
  if (rs->retry_after_s > 0) {
    char secs[16];
    snprintf(secs, sizeof secs, "%d", rs->retry_after_s);
    add_header(resp, MHD_HTTP_HEADER_RETRY_AFTER, secs);
  }
  if (rs->www_authenticate)
    add_header(resp, MHD_HTTP_HEADER_WWW_AUTHENTICATE, "Bearer realm=\"creepd\"");
  return resp;
}

/* The job a request made (Location) or named (its path); 0: none. */
static int64_t audit_job(const req *r, const api_response *rs) {
  int64_t id = 0;
  if (strncmp(rs->location, "/v1/jobs/", 9) == 0 &&
      router_parse_id(rs->location + 9, strlen(rs->location + 9), &id))
    return id;
  route_match m;
  router_match(r->method, r->path, &m);
  return m.route == ROUTE_JOB ? m.job_id : 0;
}

static void audit_answer(const req *r, const api_response *rs) {
  const char *code = json_string_value(json_object_get(json_object_get(rs->json, "error"), "code"));
  audit_entry e = {r->auth == AUTH_OK ? &r->caller : NULL, r->client, r->request_id,
                   r->method, r->path, rs->status,
                   rs->status < 400 ? "ok" : code ? code : "error", audit_job(r, rs)};
  log_set_request(r->request_id);
  audit_record(&e);
  log_set_request(NULL);
}

static enum MHD_Result send_response(struct MHD_Connection *c, req *r,
                                     api_response *rs) {
  if (audit_wanted(r->method)) audit_answer(r, rs);
  struct MHD_Response *resp = make_response(c, rs);
  if (!resp) {
    api_response_free(rs);
    return MHD_NO;
  }
  r->status = rs->status;
  r->route = rs->route;
  add_header(resp, "X-Request-Id", r->request_id);
  enum MHD_Result ok = MHD_queue_response(c, (unsigned)rs->status, resp);
  MHD_destroy_response(resp);
  api_response_free(rs);
  return ok;
}

static void set_caller(api_request *rq, const req *r) {
  rq->auth = r->auth;
  rq->caller = r->auth == AUTH_OK ? &r->caller : NULL;
  rq->request_id = r->request_id;
}

/* The upload's answer, computed off the MHD thread; the connection is
** resumed when it is ready, and on_request sends it. */
static void *upload_main(void *arg) {
  req *r = arg;
  struct MHD_Connection *c = r->conn;
  api_request rq = {0};
  rq.method = "POST";
  rq.path = "/v1/packings";
  rq.content_type = r->content_type[0] ? r->content_type : NULL;
  rq.body_too_large = r->too_large;
  upload_close(r, 1);
  rq.upload_path = r->upload_path[0] ? r->upload_path : NULL;
  rq.upload_len = r->len;
  set_caller(&rq, r);
  log_set_request(r->request_id);
  api_response_init(&r->deferred);
  api_handle(&rq, &r->deferred);
  upload_close(r, 0);
  log_debug(0, "http: POST /v1/packings -> %d", r->deferred.status);
  log_set_request(NULL);
  atomic_store(&r->deferred_ready, 1);
  MHD_resume_connection(c); /* r may be freed from here on */
  atomic_fetch_sub(&uploads_in_flight, 1);
  return NULL;
}

/* 1 if the upload's answer is being computed on its own thread. */
static int defer_upload(struct MHD_Connection *c, req *r) {
  pthread_attr_t attr;
  pthread_t th;
  if (pthread_attr_init(&attr) != 0) return 0;
  pthread_attr_setdetachstate(&attr, PTHREAD_CREATE_DETACHED);
  r->conn = c;
  r->deferred_started = 1;
  atomic_fetch_add(&uploads_in_flight, 1);
  MHD_suspend_connection(c);
  int ok = pthread_create(&th, &attr, upload_main, r) == 0;
  pthread_attr_destroy(&attr);
  if (!ok) {
    MHD_resume_connection(c);
    atomic_fetch_sub(&uploads_in_flight, 1);
    r->deferred_started = 0;
  }
  return ok;
}

static enum MHD_Result answer(struct MHD_Connection *c, req *r, const char *url,
                              const char *method) {
  api_request rq = {0};
  rq.method = method;
  rq.path = url;
  rq.content_type = MHD_lookup_connection_value(c, MHD_HEADER_KIND,
                                                MHD_HTTP_HEADER_CONTENT_TYPE);
  rq.body = r->body;
  rq.body_len = r->len;
  rq.body_too_large = r->too_large;
  rq.range = MHD_lookup_connection_value(c, MHD_HEADER_KIND, MHD_HTTP_HEADER_RANGE);
  set_caller(&rq, r);
  rq.last_event_id = MHD_lookup_connection_value(c, MHD_HEADER_KIND, "Last-Event-ID");
  if (r->is_upload) {
    upload_close(r, 1);
    rq.upload_path = r->upload_path[0] ? r->upload_path : NULL;
    rq.upload_len = r->len;
    rq.body = NULL;
  }
  int nargs = MHD_get_connection_values(c, MHD_GET_ARGUMENT_KIND, NULL, NULL);
  args_buf b = {NULL, 0, nargs > 0 ? (size_t)nargs : 0};
  if (b.cap && !(b.args = calloc(b.cap, sizeof *b.args))) return MHD_NO;
  if (b.cap) MHD_get_connection_values(c, MHD_GET_ARGUMENT_KIND, collect_arg, &b);
  rq.args = b.args;
  rq.nargs = b.n;
  api_response rs;
  api_response_init(&rs);
  log_set_request(r->request_id);
  api_handle(&rq, &rs);
  free(b.args);
  if (r->is_upload) upload_close(r, 0);
  log_debug(0, "http: %s %s -> %d", method, url, rs.status);
  log_set_request(NULL);
  return send_response(c, r, &rs);
}

static enum MHD_Result too_large_now(struct MHD_Connection *c, req *r) {
  api_response rs;
  api_response_init(&rs);
  api_error_too_large(&rs, r->is_upload, r->limit);
  rs.route = r->is_upload ? ROUTE_PACKINGS : ROUTE_NONE;
  return send_response(c, r, &rs);
}

/* The body's deadline passed: 413 for a body already over its limit (it was
** being dropped), else 408.  MHD 0.9.75 queues no answer in the middle of a
** body, so the gate writes it on a duplicate of the socket (plaintext
** always: a TLS connection's is the gate's relay, which encrypts it). */
static enum MHD_Result body_late_now(struct MHD_Connection *c, req *r) {
  api_response rs;
  api_response_init(&rs);
  if (r->too_large)
    api_error_too_large(&rs, r->is_upload, r->limit);
  else
    api_error(&rs, 408, "request_timeout", NULL,
              "the request body did not arrive within %d s of its head (body_timeout_s)",
              body_timeout_g);
  upload_close(r, 0);
  r->status = rs.status;
  if (audit_wanted(r->method)) audit_answer(r, &rs);
  const union MHD_ConnectionInfo *ci =
      MHD_get_connection_info(c, MHD_CONNECTION_INFO_CONNECTION_FD);
  int fd = ci ? fcntl(ci->connect_fd, F_DUPFD_CLOEXEC, 0) : -1;
  if (fd >= 0) gate_refuse_fd(fd, &rs);
  else api_response_free(&rs);
  return MHD_NO;
}

/* 1 if s is in the comma-separated list (spaces around items ignored). */
static int in_list(const char *list, const char *s) {
  size_t n = strlen(s);
  for (const char *p = list; *p;) {
    while (*p == ' ' || *p == ',') p++;
    const char *e = p;
    while (*e && *e != ',') e++;
    const char *t = e;
    while (t > p && t[-1] == ' ') t--;
    if ((size_t)(t - p) == n && n > 0 && strncmp(p, s, n) == 0) return 1;
    p = e;
  }
  return 0;
}

/* 1 if host (a Host header: name or address, then an optional :port) names
** this machine by an address or as localhost.  Only such a page can be the
** daemon's own: a name could be an attacker's that resolves to this
** machine (DNS rebinding), with Origin and Host then agreeing. */
static int host_is_address(const char *host) {
  size_t n = strcspn(host, ":");
  if (host[0] == '[') return strchr(host, ']') != NULL; /* an IPv6 literal */
  if (n == 9 && strncasecmp(host, "localhost", 9) == 0) return 1;
  if (n == 0 || n > 15) return 0;
  for (size_t i = 0; i < n; i++)
    if (!(host[i] == '.' || (host[i] >= '0' && host[i] <= '9'))) return 0;
  return 1;
}

/* 1 if origin is the page creepd itself served (its web page at /): the
** scheme of this listener and the request's own Host, an address. */
static int own_origin(struct MHD_Connection *c, const char *origin) {
  const char *host = MHD_lookup_connection_value(c, MHD_HEADER_KIND, "Host");
  const char *scheme = tls_g.cert ? "https://" : "http://";
  size_t k = strlen(scheme);
  return host && host_is_address(host) && strncmp(origin, scheme, k) == 0 &&
         strcasecmp(origin + k, host) == 0;
}

/* A state-changing request that a web page sent (browsers add Origin to
** every cross-origin one, simple "text/plain" POSTs included) is refused
** unless its origin is allowed: any page a user visits could otherwise
** submit to a daemon on their machine.  The daemon's own page, loaded from
** an address (own_origin), is allowed.  Requests without Origin (creepctl,
** curl, scripts) are not affected. */
static int foreign_origin(struct MHD_Connection *c, const char *method, api_response *rs) {
  if (strcmp(method, "GET") == 0 || strcmp(method, "HEAD") == 0 ||
      strcmp(method, "OPTIONS") == 0)
    return 0;
  const char *origin = MHD_lookup_connection_value(c, MHD_HEADER_KIND, "Origin");
  if (!origin || in_list(allowed_origins_g, origin) || own_origin(c, origin)) return 0;
  api_error(rs, 403, "forbidden_origin", NULL,
            "%s requests from the web origin \"%.200s\" are refused (allowed_origins)",
            method, origin);
  return 1;
}

/* 1 if another packing upload may start (max_concurrent_uploads). */
static int take_upload_slot(req *r) {
  if (atomic_fetch_add(&uploads_open, 1) >= max_uploads_g) {
    atomic_fetch_sub(&uploads_open, 1);
    return 0;
  }
  r->counted_upload = 1;
  return 1;
}

static enum MHD_Result upload_busy_now(struct MHD_Connection *c, req *r) {
  api_response rs;
  api_response_init(&rs);
  api_error(&rs, 503, "unavailable", NULL,
            "%d packing uploads are being received or checked (max_concurrent_uploads); "
            "upload again shortly", max_uploads_g);
  rs.retry_after_s = 5;
  rs.route = ROUTE_PACKINGS;
  return send_response(c, r, &rs);
}

/* Writes an upload chunk to its file; on a write error the rest of the
** body is dropped and the handler answers 500. */
static void write_upload(req *r, const char *data, size_t n) {
  while (n > 0 && r->upload_fd >= 0) {
    ssize_t w = write(r->upload_fd, data, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      log_error(0, "http: writing the upload %s: %s", r->upload_path, strerror(errno));
      upload_close(r, 0);
      r->discard = 1;
      return;
    }
    data += w;
    n -= (size_t)w;
  }
}

/* Appends a body chunk; beyond the limit the rest is counted, not kept. */
static int take_chunk(req *r, const char *data, size_t n) {
  r->received += n;
  if (r->too_large || r->discard || r->len + n > r->limit) {
    if (!r->discard) r->too_large = 1;
    free(r->body);
    r->body = NULL;
    r->len = r->cap = 0;
    upload_close(r, 0);
    return 0; /* dropped until the body ends or its deadline (then 413) */
  }
  if (r->is_upload) {
    write_upload(r, data, n);
    r->len += n;
    return 0;
  }
  if (r->len + n + 1 > r->cap) {
    size_t cap = r->cap ? r->cap : 4096;
    while (cap < r->len + n + 1) cap *= 2;
    char *p = realloc(r->body, cap);
    if (!p) return -1;
    r->body = p;
    r->cap = cap;
  }
  memcpy(r->body + r->len, data, n);
  r->len += n;
  r->body[r->len] = '\0';
  return 0;
}

/* POST /v1/packings: the body goes to a temporary file under the data
** directory, up to max_upload_bytes.  A body of the wrong type, or from a
** caller without a valid token, is read and dropped (nothing reaches the
** disk); the handler answers 415 or 401. */
static void start_upload(struct MHD_Connection *c, req *r) {
  r->is_upload = 1;
  r->limit = max_upload_g;
  const char *ct = MHD_lookup_connection_value(c, MHD_HEADER_KIND, MHD_HTTP_HEADER_CONTENT_TYPE);
  snprintf(r->content_type, sizeof r->content_type, "%s", ct ? ct : "");
  if (r->auth != AUTH_OK || packings_content_format(ct) == PACKING_FORMAT_NONE) {
    r->discard = 1;
    return;
  }
  /* An unfit data directory (disk_health.h) takes nothing: the handler
  ** answers 503 or 507, and a full disk is not filled further. */
  disk_status disk;
  disk_health_check(&disk);
  if (disk.problem != DISK_OK) {
    r->discard = 1;
    return;
  }
  if (!take_upload_slot(r)) {
    r->discard = 1;
    r->busy = 1;
    return;
  }
  r->upload_fd = packings_upload_open(r->upload_path, sizeof r->upload_path);
  if (r->upload_fd < 0) {
    log_error(0, "http: cannot create an upload file: %s", strerror(errno));
    r->upload_path[0] = '\0';
    r->discard = 1;
  }
}

/* The request's id, peer address, method and path, for what follows. */
static void note_request(struct MHD_Connection *c, req *r, const char *url,
                         const char *method) {
  request_id_pick(MHD_lookup_connection_value(c, MHD_HEADER_KIND, "X-Request-Id"),
                  r->request_id);
  snprintf(r->method, sizeof r->method, "%s", method);
  snprintf(r->path, sizeof r->path, "%s", url);
  const union MHD_ConnectionInfo *ci =
      MHD_get_connection_info(c, MHD_CONNECTION_INFO_CLIENT_ADDRESS);
  const struct sockaddr *sa = ci ? ci->client_addr : NULL;
  r->client[0] = '\0';
  if (sa && sa->sa_family == AF_UNIX)
    snprintf(r->client, sizeof r->client, "unix");
  else if (sa && sa->sa_family == AF_INET)
    inet_ntop(AF_INET, &((const struct sockaddr_in *)sa)->sin_addr, r->client, sizeof r->client);
  else if (sa && sa->sa_family == AF_INET6)
    inet_ntop(AF_INET6, &((const struct sockaddr_in6 *)sa)->sin6_addr, r->client,
              sizeof r->client);
}

/* The caller on the local socket: its peer's Unix user. */
static auth_result peer_auth(struct MHD_Connection *c, user_info *out) {
  const union MHD_ConnectionInfo *ci =
      MHD_get_connection_info(c, MHD_CONNECTION_INFO_CONNECTION_FD);
  return ci ? peer_auth_resolve(ci->connect_fd, out) : AUTH_ERROR;
}

static enum MHD_Result on_request(void *cls, struct MHD_Connection *c,
                                  const char *url, const char *method,
                                  const char *version, const char *upload_data,
                                  size_t *upload_size, void **con_cls) {
  (void)version;
  req *r = *con_cls;
  if (!r && !(r = *con_cls = req_new())) return MHD_NO;
  if (!r->headers_seen) {
    r->headers_seen = 1;
    note_request(c, r, url, method);
    r->auth = cls == &socket_mark ? peer_auth(c, &r->caller)
                                  : auth_resolve(MHD_lookup_connection_value(
                                                     c, MHD_HEADER_KIND,
                                                     MHD_HTTP_HEADER_AUTHORIZATION),
                                                 &r->caller);
    r->body_deadline_s = time_mono_s() + body_timeout_g;
    api_response refused;
    api_response_init(&refused);
    if (foreign_origin(c, method, &refused)) return send_response(c, r, &refused);
    if (strcmp(method, "POST") == 0 && strcmp(url, "/v1/packings") == 0) start_upload(c, r);
    const char *cl = MHD_lookup_connection_value(c, MHD_HEADER_KIND,
                                                 MHD_HTTP_HEADER_CONTENT_LENGTH);
    unsigned long long declared = cl ? strtoull(cl, NULL, 10) : 0;
    if (declared > r->limit) {
      r->too_large = 1;
      /* A client that waits for "100 Continue" (curl does, for big bodies)
      ** is told at once and never sends the body.  Others are already
      ** sending: their body is read and dropped, because closing on unread
      ** data makes the kernel reset the connection, and the client would
      ** never see the 413.  Only absurd sizes get the early answer anyway. */
      const char *expect = MHD_lookup_connection_value(c, MHD_HEADER_KIND,
                                                       MHD_HTTP_HEADER_EXPECT);
      upload_close(r, 0);
      if ((expect && strcasecmp(expect, "100-continue") == 0) ||
          declared > DISCARD_FACTOR * (unsigned long long)r->limit)
        return too_large_now(c, r);
    }
    return MHD_YES;
  }
  if (*upload_size > 0) {
    int rc = r->status ? 0 : take_chunk(r, upload_data, *upload_size);
    *upload_size = 0;
    if (rc == 0 && !r->status && time_mono_s() > r->body_deadline_s)
      return body_late_now(c, r);
    return rc < 0 ? MHD_NO : MHD_YES;
  }
  if (r->status) return MHD_YES; /* answered early */
  if (r->is_upload && atomic_load(&r->deferred_ready)) {
    atomic_store(&r->deferred_ready, 0); /* send_response frees it */
    return send_response(c, r, &r->deferred);
  }
  if (r->is_upload && r->deferred_started) return MHD_YES; /* still checking */
  if (r->busy) return upload_busy_now(c, r);
  if (r->is_upload && !r->discard && !r->too_large && defer_upload(c, r)) return MHD_YES;
  return answer(c, r, url, method);
}

/* MHD's lines that a relayed chunked request (http_relay.h) makes, on the
** socketpair that MHD takes for the client's TCP socket, and that a client
** leaving in the middle of its request makes (the gate closes the pair so
** when it refuses a body): a flood of them would otherwise write a warning
** per connection.  Logged at debug. */
static int mhd_routine(const char *text) {
  static const char *const routine[] = {
      "Setting TCP_NODELAY option to ON state failed: Operation not supported",
      "Setting TCP_NODELAY option to OFF state failed: Operation not supported",
      "Setting TCP_CORK option to ON state failed: Operation not supported",
      "Setting TCP_CORK option to OFF state failed: Operation not supported",
      "Failed to push the data from buffers to the network.",
      "Connection socket is closed when reading request due to the error"};
  for (size_t i = 0; i < sizeof routine / sizeof *routine; i++)
    if (strncmp(text, routine[i], strlen(routine[i])) == 0) return 1;
  return 0;
}

static void mhd_log(void *cls, const char *fmt, va_list ap) {
  (void)cls;
  char text[512];
  vsnprintf(text, sizeof text, fmt, ap);
  if (mhd_routine(text)) log_debug(0, "http: %s", text);
  else log_warn(0, "http: %s", text);
}

static void mhd_panic(void *cls, const char *file, unsigned line, const char *reason) {
  (void)cls;
  log_error(0, "http: libmicrohttpd panic at %s:%u: %s", file, line, reason ? reason : "?");
  abort();
}

/* The listening socket the gate accepts on (MHD gets connections from it). */
static int tcp_listen(const struct sockaddr *addr, socklen_t len) {
  int fd = socket(addr->sa_family, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  int one = 1;
  if (fd < 0 || setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) < 0 ||
      (addr->sa_family == AF_INET6 &&
       setsockopt(fd, IPPROTO_IPV6, IPV6_V6ONLY, &one, sizeof one) < 0) ||
      bind(fd, addr, len) < 0 || listen(fd, 1024) < 0) {
    log_error(0, "http: cannot listen: %s", strerror(errno));
    if (fd >= 0) close(fd);
    return -1;
  }
  return fd;
}

static int bound_port_of(int fd) {
  struct sockaddr_storage sa;
  socklen_t len = sizeof sa;
  if (getsockname(fd, (struct sockaddr *)&sa, &len) < 0) return -1;
  return ntohs(sa.ss_family == AF_INET6 ? ((struct sockaddr_in6 *)&sa)->sin6_port
                                        : ((struct sockaddr_in *)&sa)->sin_port);
}

/* The daemon on the Unix socket: the same handlers, behind the same gate. */
static int socket_start(const creepd_config *cfg, struct MHD_OptionItem *common,
                        gate_listener *gl) {
  peer_auth_init(cfg->socket_auto_users);
  int fd = peer_listen(cfg->socket_path);
  if (fd < 0) return -1;
  socket_g = MHD_start_daemon(
      MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_EPOLL | MHD_USE_ERROR_LOG |
          MHD_ALLOW_SUSPEND_RESUME | MHD_USE_NO_LISTEN_SOCKET,
      0, NULL, NULL, on_request, &socket_mark, MHD_OPTION_ARRAY, common,
      MHD_OPTION_THREAD_POOL_SIZE, 2u, MHD_OPTION_END);
  if (!socket_g || fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK) < 0) {
    log_error(0, "http: cannot serve the socket %s", cfg->socket_path);
    close(fd);
    unlink(cfg->socket_path);
    return -1;
  }
  *gl = (gate_listener){fd, socket_g, 0};
  snprintf(socket_path_g, sizeof socket_path_g, "%s", cfg->socket_path);
  log_info(0, "http: also serving the API on the Unix socket %s (mode 0666; callers are "
              "their Unix users)", cfg->socket_path);
  return 0;
}

/* The address to listen on, from cfg->listen. */
static socklen_t listen_addr(const creepd_config *cfg, struct sockaddr_storage *ss) {
  memset(ss, 0, sizeof *ss);
  struct sockaddr_in *v4 = (struct sockaddr_in *)ss;
  struct sockaddr_in6 *v6 = (struct sockaddr_in6 *)ss;
  if (inet_pton(AF_INET, cfg->listen, &v4->sin_addr) == 1) {
    v4->sin_family = AF_INET;
    v4->sin_port = htons((uint16_t)cfg->port);
    return sizeof *v4;
  }
  if (inet_pton(AF_INET6, cfg->listen, &v6->sin6_addr) == 1) {
    v6->sin6_family = AF_INET6;
    v6->sin6_port = htons((uint16_t)cfg->port);
    return sizeof *v6;
  }
  log_error(0, "http: listen address \"%s\" is not an IPv4 or IPv6 address", cfg->listen);
  return 0;
}

static void copy_limits(const creepd_config *cfg) {
  max_body_g = cfg->max_body_bytes;
  max_upload_g = cfg->max_upload_bytes;
  body_timeout_g = cfg->body_timeout_s;
  max_uploads_g = cfg->max_concurrent_uploads;
  snprintf(allowed_origins_g, sizeof allowed_origins_g, "%s", cfg->allowed_origins);
}

int http_start(const creepd_config *cfg, int *bound_port) {
  struct sockaddr_storage ss;
  socklen_t sslen = listen_addr(cfg, &ss);
  if (!sslen) return -1;
  if (cfg->max_header_bytes * 2 > cfg->connection_memory_limit_bytes) {
    /* else MHD's own (HTML) 431 could answer before the gate's limit */
    log_error(0, "http: max_header_bytes (%zu) must be at most half of "
                 "connection_memory_limit_bytes (%zu)",
              cfg->max_header_bytes, cfg->connection_memory_limit_bytes);
    return -1;
  }
  copy_limits(cfg);
  if (tls_prepare(cfg, &tls_g) < 0) return -1;
  unsigned flags = MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_EPOLL | MHD_USE_ERROR_LOG |
                   MHD_ALLOW_SUSPEND_RESUME | MHD_USE_NO_LISTEN_SOCKET;
  MHD_set_panic_func(mhd_panic, NULL);
  web_init();
  events_config ec = {cfg->event_keepalive_s, cfg->max_event_streams,
                      cfg->max_event_streams_per_user, http_events_still_allowed,
                      cfg->event_stream_lifetime_s};
  if (events_start(&ec) < 0) {
    tls_free(&tls_g);
    return -1;
  }
  job_events_start();
  /* The gate keeps the connection limits; MHD's own are a backstop a little
  ** above them (a shed connection is still MHD's until it closes). */
  struct MHD_OptionItem common[] = {
      {MHD_OPTION_EXTERNAL_LOGGER, (intptr_t)mhd_log, NULL},
      {MHD_OPTION_CONNECTION_TIMEOUT, (unsigned)cfg->connection_timeout_s, NULL},
      {MHD_OPTION_CONNECTION_LIMIT, (unsigned)cfg->connection_limit + 64u, NULL},
      {MHD_OPTION_CONNECTION_MEMORY_LIMIT, (intptr_t)cfg->connection_memory_limit_bytes, NULL},
      {MHD_OPTION_URI_LOG_CALLBACK, (intptr_t)on_uri, NULL},
      {MHD_OPTION_NOTIFY_COMPLETED, (intptr_t)on_completed, NULL},
      {MHD_OPTION_NOTIFY_CONNECTION, (intptr_t)gate_notify_connection, NULL},
      {MHD_OPTION_UNESCAPE_CALLBACK, (intptr_t)unescape, NULL},
      {MHD_OPTION_END, 0, NULL}};
  int lfd = tcp_listen((struct sockaddr *)&ss, sslen);
  daemon_g = lfd < 0 ? NULL : MHD_start_daemon(
      flags, 0, NULL, NULL, on_request, NULL,
      MHD_OPTION_ARRAY, common,
      MHD_OPTION_THREAD_POOL_SIZE, (unsigned)cfg->http_threads, MHD_OPTION_END);
  if (!daemon_g) {
    log_error(0, "http: cannot listen on %s port %d (in use, not a local address?)",
              cfg->listen, cfg->port);
    if (lfd >= 0) close(lfd);
    tls_free(&tls_g);
    job_events_stop();
    events_stop(0);
    return -1;
  }
  *bound_port = bound_port_of(lfd);
  gate_listener gl[2] = {{lfd, daemon_g, tls_g.cert != NULL}, {-1, NULL, 0}};
  int n = 1;
  if (cfg->socket_path[0] && socket_start(cfg, common, &gl[n++]) < 0) {
    close(lfd);
    http_stop();
    return -1;
  }
  gate_limits lim = {cfg->headers_timeout_s, cfg->connection_limit,
                     cfg->per_ip_connection_limit, cfg->max_header_bytes,
                     cfg->max_body_bytes, cfg->max_upload_bytes,
                     cfg->body_timeout_s, cfg->connection_timeout_s};
  if (gate_start(&lim, gl, n) < 0) { /* closes the listeners */
    http_stop();
    return -1;
  }
  return 0;
}

void http_stop(void) {
  if (!daemon_g) return;
  gate_stop(); /* no new connections; those still sending their heads closed */
  /* MHD must not stop with a suspended connection: let uploads that are
  ** being checked finish (they answer 503 or their result). */
  for (int i = 0; i < 6000 && atomic_load(&uploads_in_flight) > 0; i++) {
    struct timespec ts = {0, 10 * 1000 * 1000};
    nanosleep(&ts, NULL);
  }
  if (atomic_load(&uploads_in_flight) > 0)
    log_warn(0, "http: %d upload(s) still being checked; stopping anyway",
             atomic_load(&uploads_in_flight));
  /* Nor with a parked event stream: each is ended and resumed, and sends
  ** its last chunk. */
  events_stop(2.0);
  MHD_stop_daemon(daemon_g);
  daemon_g = NULL;
  job_events_stop();
  tls_free(&tls_g);
  if (socket_g) {
    MHD_stop_daemon(socket_g);
    socket_g = NULL;
    unlink(socket_path_g);
  }
}
