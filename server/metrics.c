/*
** metrics: counters and exposition (see metrics.h).
*/
#include "metrics.h"

#include <stdarg.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "events.h"
#include "store.h"
#include "worker.h"

static const int statuses[] = {200, 201, 206, 400, 401, 403, 404, 405, 409, 410,
                               413, 415, 416, 422, 429, 500, 503, 507};
#define N_STATUS (sizeof statuses / sizeof statuses[0] + 1) /* + "other" */

static const double buckets_s[] = {0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025,
                                   0.05,   0.1,   0.25,   0.5,   1,    2.5};
#define N_BUCKET (sizeof buckets_s / sizeof buckets_s[0])

static atomic_uint_fast64_t requests[ROUTE_COUNT][N_STATUS];
static atomic_uint_fast64_t bucket_counts[ROUTE_COUNT][N_BUCKET];
static atomic_uint_fast64_t duration_count[ROUTE_COUNT];
static atomic_uint_fast64_t duration_sum_us[ROUTE_COUNT];

void metrics_observe(route_id route, int status, double seconds) {
  if (route < 0 || route >= ROUTE_COUNT) route = ROUTE_NONE;
  size_t s = N_STATUS - 1;
  for (size_t i = 0; i + 1 < N_STATUS; i++)
    if (statuses[i] == status) { s = i; break; }
  atomic_fetch_add(&requests[route][s], 1);
  for (size_t b = 0; b < N_BUCKET; b++)
    if (seconds <= buckets_s[b]) { atomic_fetch_add(&bucket_counts[route][b], 1); break; }
  atomic_fetch_add(&duration_count[route], 1);
  atomic_fetch_add(&duration_sum_us[route], (uint_fast64_t)(seconds * 1e6 + 0.5));
}

typedef struct out {
  char *p;
  size_t len, cap;
  int failed;
} out;

static void emit(out *o, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void emit(out *o, const char *fmt, ...) {
  if (o->failed) return;
  for (;;) {
    va_list ap;
    va_start(ap, fmt);
    int w = vsnprintf(o->p + o->len, o->cap - o->len, fmt, ap);
    va_end(ap);
    if (w < 0) { o->failed = 1; return; }
    if ((size_t)w < o->cap - o->len) { o->len += (size_t)w; return; }
    size_t cap = o->cap * 2 + (size_t)w;
    char *p = realloc(o->p, cap);
    if (!p) { o->failed = 1; return; }
    o->p = p;
    o->cap = cap;
  }
}

static void emit_jobs(out *o) {
  int64_t counts[JOB_STATE_COUNT];
  int ok = store_count_by_state(counts) == 0;
  emit(o, "# HELP creepd_jobs Jobs in the store by state.\n# TYPE creepd_jobs gauge\n");
  for (int s = 0; s < JOB_STATE_COUNT && ok; s++)
    emit(o, "creepd_jobs{state=\"%s\"} %lld\n", job_state_name((job_state)s),
         (long long)counts[s]);
  emit(o, "# HELP creepd_queue_depth Jobs waiting for a worker.\n# TYPE creepd_queue_depth gauge\n");
  if (ok) emit(o, "creepd_queue_depth %lld\n", (long long)counts[JOB_QUEUED]);
  emit(o, "# HELP creepd_workers Worker threads.\n# TYPE creepd_workers gauge\n"
          "creepd_workers %d\n", workers_total());
  emit(o, "# HELP creepd_workers_busy Workers running a job.\n# TYPE creepd_workers_busy gauge\n"
          "creepd_workers_busy %d\n", workers_busy());
  emit(o, "# HELP creepd_event_streams Open GET /v1/events streams.\n"
          "# TYPE creepd_event_streams gauge\ncreepd_event_streams %d\n", events_stream_count());
}

/* Per user: a user name is ^[a-z_][a-z0-9_-]*$, safe in a label. */
static void emit_users(out *o) {
  store_user_count *u;
  size_t n;
  if (store_user_counts(0, &u, &n) < 0) return;
  emit(o, "# HELP creepd_user_jobs Queued and running jobs per user.\n"
          "# TYPE creepd_user_jobs gauge\n");
  for (size_t i = 0; i < n; i++) {
    emit(o, "creepd_user_jobs{user=\"%s\",state=\"queued\"} %lld\n", u[i].name,
         (long long)u[i].queued);
    emit(o, "creepd_user_jobs{user=\"%s\",state=\"running\"} %lld\n", u[i].name,
         (long long)u[i].running);
  }
  free(u);
}

static void emit_requests(out *o) {
  emit(o, "# HELP creepd_http_requests_total HTTP requests by route and status.\n"
          "# TYPE creepd_http_requests_total counter\n");
  for (int r = 0; r < ROUTE_COUNT; r++)
    for (size_t s = 0; s < N_STATUS; s++) {
      uint_fast64_t n = atomic_load(&requests[r][s]);
      if (!n) continue;
      char code[8];
      if (s + 1 < N_STATUS) snprintf(code, sizeof code, "%d", statuses[s]);
      else snprintf(code, sizeof code, "other");
      emit(o, "creepd_http_requests_total{route=\"%s\",status=\"%s\"} %llu\n",
           route_label((route_id)r), code, (unsigned long long)n);
    }
  emit(o, "# HELP creepd_http_request_duration_seconds Time from request to response sent.\n"
          "# TYPE creepd_http_request_duration_seconds histogram\n");
  for (int r = 0; r < ROUTE_COUNT; r++) {
    uint_fast64_t total = atomic_load(&duration_count[r]);
    if (!total) continue;
    const char *label = route_label((route_id)r);
    uint_fast64_t cum = 0;
    for (size_t b = 0; b < N_BUCKET; b++) {
      cum += atomic_load(&bucket_counts[r][b]);
      emit(o, "creepd_http_request_duration_seconds_bucket{route=\"%s\",le=\"%g\"} %llu\n",
           label, buckets_s[b], (unsigned long long)cum);
    }
    emit(o, "creepd_http_request_duration_seconds_bucket{route=\"%s\",le=\"+Inf\"} %llu\n",
         label, (unsigned long long)total);
    emit(o, "creepd_http_request_duration_seconds_sum{route=\"%s\"} %.6f\n", label,
         (double)atomic_load(&duration_sum_us[r]) * 1e-6);
    emit(o, "creepd_http_request_duration_seconds_count{route=\"%s\"} %llu\n", label,
         (unsigned long long)total);
  }
}

char *metrics_render(size_t *len) {
  out o = {malloc(8192), 0, 8192, 0};
  if (!o.p) return NULL;
  o.p[0] = '\0';
  emit_jobs(&o);
  emit_users(&o);
  emit_requests(&o);
  if (o.failed) { free(o.p); return NULL; }
  *len = o.len;
  return o.p;
}
