/*
** creepd_bench: load benchmark of the daemon, printing each figure beside
** its target (issue 3) and beside a baseline measured in the same run.
**
**   1. GET /v1/jobs/{id} throughput and p50/p99 latency with idle workers
**      (baseline), then with every worker busy on a CPU-bound job;
**   2. 10,000 submissions (POST /v1/jobs) while the workers stay busy;
**   3. SIGTERM with busy workers: time to exit;
**   4. start-up time with 100,000 stored jobs, and list-page latency;
**   5. the cost of authentication: GET /v1/health (public, the same handler
**      either way) with no Authorization header against the same request
**      with the admin's bearer token, which the daemon resolves (hash and
**      user lookup) on every request that carries one; rounds alternate so
**      that the machine's drift falls on both sides.
**
** usage: creepd_bench --creepd PATH [--busy-spec JSON] [--quick-spec JSON]
**                     [--workers N] [--connections N] [--seconds S]
**                     [--submissions N] [--stored N]
** The default specs use the `selftest` kind, so PATH is normally
** build/tests/server/creepd-selftest.  Plain sockets and keep-alive
** connections: the load generator itself stays cheap.
*/
#include <arpa/inet.h>
#include <errno.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <pthread.h>
#include <signal.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

typedef struct opts {
  const char *creepd, *busy_spec, *quick_spec;
  int workers, connections, submissions, stored;
  double seconds;
} opts;

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* ---- a minimal keep-alive HTTP/1.1 client ---------------------------- */

#define CONN_BUF (1u << 22)

typedef struct conn {
  int fd;
  int port;
  char *buf; /* CONN_BUF bytes: a limit=500 page is ~250 KB */
  size_t have;
} conn;

static int conn_open(conn *c, int port) {
  c->port = port;
  c->have = 0;
  if (!c->buf && !(c->buf = malloc(CONN_BUF))) return -1;
  c->fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (c->fd < 0) return -1;
  int one = 1;
  setsockopt(c->fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  struct sockaddr_in a = {.sin_family = AF_INET, .sin_port = htons((uint16_t)port)};
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(c->fd, (struct sockaddr *)&a, sizeof a) < 0) {
    close(c->fd);
    c->fd = -1;
    return -1;
  }
  return 0;
}

static void conn_close(conn *c) {
  if (c->fd >= 0) close(c->fd);
  c->fd = -1;
}

static void conn_free(conn *c) {
  conn_close(c);
  free(c->buf);
  c->buf = NULL;
}

/* "Authorization: Bearer TOKEN\r\n" with the admin's token, once the
** daemon has written DATA_DIR/admin.token ("" before: health is public).
** Every request carries it, so the timings include authentication. */
static char auth_line[160];

static void read_admin_token(const char *dir) {
  char path[400], token[100] = "";
  snprintf(path, sizeof path, "%s/admin.token", dir);
  FILE *f = fopen(path, "r");
  if (!f || !fgets(token, sizeof token, f)) {
    fprintf(stderr, "creepd_bench: cannot read %s\n", path);
    exit(1);
  }
  fclose(f);
  token[strcspn(token, "\r\n")] = '\0';
  snprintf(auth_line, sizeof auth_line, "Authorization: Bearer %s\r\n", token);
}

/* Sends one request and reads the answer; returns the status (or -1) and
** copies up to body_cap-1 bytes of the body into body. */
static int http_once(conn *c, const char *method, const char *path, const char *json,
                     char *body, size_t body_cap) {
  if (c->fd < 0 && conn_open(c, c->port) < 0) return -1;
  char req[8192];
  size_t jl = json ? strlen(json) : 0;
  int n = json ? snprintf(req, sizeof req,
                          "%s %s HTTP/1.1\r\nHost: 127.0.0.1\r\n%sContent-Type: application/json\r\n"
                          "Content-Length: %zu\r\n\r\n%s",
                          method, path, auth_line, jl, json)
               : snprintf(req, sizeof req, "%s %s HTTP/1.1\r\nHost: 127.0.0.1\r\n%s\r\n", method, path,
                          auth_line);
  if (n <= 0 || (size_t)n >= sizeof req) return -1;
  for (int off = 0; off < n;) {
    ssize_t w = send(c->fd, req + off, (size_t)(n - off), MSG_NOSIGNAL);
    if (w <= 0) { conn_close(c); return -1; }
    off += (int)w;
  }
  c->have = 0;
  char *end = NULL;
  while (!end) {
    if (c->have == CONN_BUF - 1) { conn_close(c); return -1; }
    ssize_t r = recv(c->fd, c->buf + c->have, CONN_BUF - 1 - c->have, 0);
    if (r <= 0) { conn_close(c); return -1; }
    c->have += (size_t)r;
    c->buf[c->have] = '\0';
    end = strstr(c->buf, "\r\n\r\n");
  }
  int status = atoi(c->buf + 9);
  const char *cl = strcasestr(c->buf, "Content-Length:");
  size_t len = cl && cl < end ? strtoul(cl + 15, NULL, 10) : 0;
  size_t head = (size_t)(end + 4 - c->buf);
  while (c->have < head + len) {
    if (c->have == CONN_BUF - 1) { conn_close(c); return -1; }
    ssize_t r = recv(c->fd, c->buf + c->have, CONN_BUF - 1 - c->have, 0);
    if (r <= 0) { conn_close(c); return -1; }
    c->have += (size_t)r;
  }
  if (body && body_cap) {
    size_t k = len < body_cap - 1 ? len : body_cap - 1;
    memcpy(body, c->buf + head, k);
    body[k] = '\0';
  }
  if (strcasestr(c->buf, "Connection: close")) conn_close(c);
  return status;
}

static long json_int_field(const char *body, const char *key) {
  char pat[64];
  snprintf(pat, sizeof pat, "\"%s\":", key);
  const char *p = strstr(body, pat);
  return p ? strtol(p + strlen(pat), NULL, 10) : -1;
}

/* ---- the daemon ------------------------------------------------------ */

typedef struct daemon_proc {
  pid_t pid;
  int port;
  char dir[256];
} daemon_proc;

static int read_port(const char *dir, pid_t pid) {
  char path[300], text[256] = "";
  snprintf(path, sizeof path, "%s/creepd.lock", dir);
  FILE *f = fopen(path, "r");
  if (!f) return 0;
  size_t n = fread(text, 1, sizeof text - 1, f);
  fclose(f);
  text[n] = '\0';
  char want[32];
  snprintf(want, sizeof want, "pid=%ld\n", (long)pid);
  const char *p = strstr(text, "port=");
  return (strstr(text, want) && p) ? atoi(p + 5) : 0;
}

/* Starts the daemon and returns the seconds until /v1/health answered 200. */
static double daemon_start(daemon_proc *d, const opts *o) {
  char workers[16], log[300];
  snprintf(workers, sizeof workers, "%d", o->workers);
  snprintf(log, sizeof log, "%s.log", d->dir);
  double t0 = now_s();
  d->pid = fork();
  if (d->pid == 0) {
    FILE *lf = freopen(log, "a", stderr);
    (void)lf;
    execl(o->creepd, o->creepd, "serve", "--port", "0", "--data-dir", d->dir, "--workers",
          workers, "--log-level", "warn", (char *)NULL);
    _exit(127);
  }
  for (int i = 0; i < 30000; i++) {
    if ((d->port = read_port(d->dir, d->pid)) > 0) {
      conn c = {.fd = -1, .port = d->port};
      int st = http_once(&c, "GET", "/v1/health", NULL, NULL, 0);
      conn_free(&c);
      if (st == 200) {
        read_admin_token(d->dir);
        return now_s() - t0;
      }
    }
    int status;
    if (waitpid(d->pid, &status, WNOHANG) == d->pid) break;
    usleep(500);
  }
  fprintf(stderr, "creepd_bench: the daemon did not start (see %s)\n", log);
  exit(1);
}

static double daemon_stop(daemon_proc *d) {
  double t0 = now_s();
  kill(d->pid, SIGTERM);
  int status;
  waitpid(d->pid, &status, 0);
  double dt = now_s() - t0;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    fprintf(stderr, "creepd_bench: daemon exit status %d\n", status);
  return dt;
}

/* ---- load phases ----------------------------------------------------- */

typedef struct load {
  int port;
  const char *method, *path, *json;
  double until_s;     /* run until this time, or */
  int count;          /* this many requests (shared) */
  int expect;         /* expected status */
  /* shared counters */
  pthread_mutex_t mu;
  int issued;
  double *lat;
  size_t n, cap;
  int errors;
} load;

static void *load_thread(void *arg) {
  load *L = arg;
  conn c = {.fd = -1, .port = L->port};
  double *mine = NULL;
  size_t n = 0, cap = 0;
  int errors = 0;
  for (;;) {
    if (L->count) {
      pthread_mutex_lock(&L->mu);
      int go = L->issued < L->count;
      L->issued += go;
      pthread_mutex_unlock(&L->mu);
      if (!go) break;
    } else if (now_s() >= L->until_s) {
      break;
    }
    double t0 = now_s();
    int st = http_once(&c, L->method, L->path, L->json, NULL, 0);
    double dt = now_s() - t0;
    if (st != L->expect) errors++;
    if (n == cap) {
      cap = cap ? 2 * cap : 4096;
      double *p = realloc(mine, cap * sizeof *p);
      if (!p) break;
      mine = p;
    }
    mine[n++] = dt;
  }
  conn_free(&c);
  pthread_mutex_lock(&L->mu);
  if (L->n + n > L->cap) {
    L->cap = L->n + n;
    L->lat = realloc(L->lat, L->cap * sizeof *L->lat);
  }
  if (L->lat) memcpy(L->lat + L->n, mine, n * sizeof *mine);
  L->n += n;
  L->errors += errors;
  pthread_mutex_unlock(&L->mu);
  free(mine);
  return NULL;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

typedef struct figures {
  double wall_s, rate, p50_ms, p99_ms, max_ms;
  size_t n;
  int errors;
} figures;

static figures run_load(load *L, int connections) {
  pthread_mutex_init(&L->mu, NULL);
  pthread_t th[256];
  if (connections > 256) connections = 256;
  double t0 = now_s();
  for (int i = 0; i < connections; i++) pthread_create(&th[i], NULL, load_thread, L);
  for (int i = 0; i < connections; i++) pthread_join(th[i], NULL);
  figures f = {0};
  f.wall_s = now_s() - t0;
  f.n = L->n;
  f.errors = L->errors;
  if (L->n) {
    qsort(L->lat, L->n, sizeof *L->lat, cmp_double);
    f.p50_ms = 1e3 * L->lat[L->n / 2];
    f.p99_ms = 1e3 * L->lat[(size_t)(0.99 * (double)(L->n - 1))];
    f.max_ms = 1e3 * L->lat[L->n - 1];
  }
  f.rate = (double)L->n / f.wall_s;
  free(L->lat);
  pthread_mutex_destroy(&L->mu);
  return f;
}

static figures get_load(int port, const char *path, double seconds, int connections) {
  load L = {.port = port, .method = "GET", .path = path, .until_s = now_s() + seconds,
            .expect = 200};
  return run_load(&L, connections);
}

static void print_get(const char *what, figures f) {
  printf("  %-34s %8.0f req/s  p50 %6.3f ms  p99 %6.3f ms  max %7.3f ms  errors %d (%zu requests)\n",
         what, f.rate, f.p50_ms, f.p99_ms, f.max_ms, f.errors, f.n);
}

static long health_field(int port, const char *key) {
  conn c = {.fd = -1, .port = port};
  char body[512];
  int st = http_once(&c, "GET", "/v1/health", NULL, body, sizeof body);
  conn_free(&c);
  return st == 200 ? json_int_field(body, key) : -1;
}

static long submit(int port, const char *spec) {
  conn c = {.fd = -1, .port = port};
  char body[4096];
  int st = http_once(&c, "POST", "/v1/jobs", spec, body, sizeof body);
  conn_free(&c);
  return st == 201 ? json_int_field(body, "id") : -1;
}

/* Fills the store with n finished jobs, straight through SQLite (the daemon
** is stopped), as a long-running lab server would have. */
static int seed_store(const char *dir, int n) {
  char path[300];
  snprintf(path, sizeof path, "%s/creepd.db", dir);
  sqlite3 *db;
  if (sqlite3_open(path, &db) != SQLITE_OK) return -1;
  char sql[2048];
  snprintf(sql, sizeof sql,
           "UPDATE jobs SET state = 'cancelled', finished_at = created_at WHERE state IN "
           "('queued', 'running');"
           "WITH RECURSIVE c(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM c WHERE i < %d) "
           "INSERT INTO jobs (kind, name, priority, state, spec, params, spec_hash, "
           "progress_fraction, progress_message, created_at, started_at, finished_at, "
           "result_dir, result_sha256) "
           "SELECT CASE WHEN i %% 3 = 0 THEN 'landscape' ELSE 'selftest' END, 'seed ' || i, 0, "
           "CASE WHEN i %% 10 = 0 THEN 'failed' WHEN i %% 10 = 1 THEN 'cancelled' ELSE "
           "'succeeded' END, '{\"kind\":\"selftest\",\"params\":{\"n\":' || i || '}}', "
           "'{\"duration_s\":0.0,\"fail\":false,\"mode\":\"sleep\",\"n\":' || i || '}', "
           "printf('%%064x', i), 1, 'done', 1700000000000 + i, 1700000000000 + i, "
           "1700000000500 + i, 'results/' || i, printf('%%064x', i) FROM c;",
           n);
  char *err = NULL;
  int rc = sqlite3_exec(db, sql, NULL, NULL, &err);
  if (rc != SQLITE_OK) fprintf(stderr, "creepd_bench: seeding: %s\n", err ? err : "?");
  sqlite3_free(err);
  sqlite3_close(db);
  return rc == SQLITE_OK ? 0 : -1;
}

static figures page_latency(int port, const char *path, int repeats) {
  load L = {.port = port, .method = "GET", .path = path, .count = repeats, .expect = 200};
  return run_load(&L, 1);
}

static const char *verdict(int ok) { return ok ? "ok" : "MISSED"; }

/* Phase 5: GET /v1/health without and with the bearer token, in alternating
** rounds; the latencies of each side are pooled before the percentiles. */
#define AUTH_ROUNDS 4
static void auth_cost(int port, double seconds, int connections) {
  char saved[sizeof auth_line];
  memcpy(saved, auth_line, sizeof saved);
  double p50[2] = {0}, p99[2] = {0}, rate[2] = {0};
  int errors[2] = {0};
  printf("\n5. authentication cost, GET /v1/health without and with a valid bearer token "
         "(target: < 5%% of p99)\n");
  for (int r = 0; r < AUTH_ROUNDS; r++)
    for (int side = 0; side < 2; side++) {
      if (side) memcpy(auth_line, saved, sizeof saved);
      else auth_line[0] = '\0';
      figures f = get_load(port, "/v1/health", seconds / AUTH_ROUNDS, connections);
      p50[side] += f.p50_ms / AUTH_ROUNDS;
      p99[side] += f.p99_ms / AUTH_ROUNDS;
      rate[side] += f.rate / AUTH_ROUNDS;
      errors[side] += f.errors;
    }
  memcpy(auth_line, saved, sizeof saved);
  static const char *const what[2] = {"no token (no auth lookup):", "valid bearer token:"};
  for (int side = 0; side < 2; side++)
    printf("  %-34s %8.0f req/s  p50 %6.3f ms  p99 %6.3f ms  errors %d (mean of %d rounds)\n",
           what[side], rate[side], p50[side], p99[side], errors[side], AUTH_ROUNDS);
  double share = p99[1] > 0 ? (p99[1] - p99[0]) / p99[1] : 0;
  printf("  -> with/without: p50 x%.3f, p99 x%.3f; auth's share of p99 %.1f%% vs target 5%%: %s\n",
         p50[0] > 0 ? p50[1] / p50[0] : 0, p99[0] > 0 ? p99[1] / p99[0] : 0, 100 * share,
         verdict(share < 0.05));
}

static int parse_opts(int argc, char **argv, opts *o) {
  *o = (opts){NULL,
              "{\"kind\":\"selftest\",\"priority\":10,\"params\":{\"duration_s\":3600,\"mode\":\"spin\"}}",
              "{\"kind\":\"selftest\",\"priority\":-100,\"params\":{\"duration_s\":0,\"n\":4}}",
              (int)sysconf(_SC_NPROCESSORS_ONLN), 8, 10000, 100000, 5.0};
  for (int i = 1; i + 1 < argc; i += 2) {
    const char *k = argv[i], *v = argv[i + 1];
    if (!strcmp(k, "--creepd")) o->creepd = v;
    else if (!strcmp(k, "--busy-spec")) o->busy_spec = v;
    else if (!strcmp(k, "--quick-spec")) o->quick_spec = v;
    else if (!strcmp(k, "--workers")) o->workers = atoi(v);
    else if (!strcmp(k, "--connections")) o->connections = atoi(v);
    else if (!strcmp(k, "--seconds")) o->seconds = atof(v);
    else if (!strcmp(k, "--submissions")) o->submissions = atoi(v);
    else if (!strcmp(k, "--stored")) o->stored = atoi(v);
    else return -1;
  }
  return (o->creepd && o->workers > 0 && o->connections > 0) ? 0 : -1;
}

int main(int argc, char **argv) {
  opts o;
  if (parse_opts(argc, argv, &o) < 0) {
    fprintf(stderr, "usage: creepd_bench --creepd PATH [--busy-spec JSON] [--quick-spec JSON] "
                    "[--workers N] [--connections N] [--seconds S] [--submissions N] [--stored N]\n");
    return 2;
  }
  signal(SIGPIPE, SIG_IGN);
  daemon_proc d = {0};
  snprintf(d.dir, sizeof d.dir, "/tmp/creepd-bench-%ld", (long)getpid());
  printf("creepd_bench: %s, %d workers, %d connections, %.0f s per load phase, %ld cores\n",
         o.creepd, o.workers, o.connections, o.seconds, sysconf(_SC_NPROCESSORS_ONLN));
  daemon_start(&d, &o);

  long probe = submit(d.port, o.quick_spec);
  char path[64];
  snprintf(path, sizeof path, "/v1/jobs/%ld", probe);
  usleep(300 * 1000);
  printf("\n1. GET /v1/jobs/{id} (target: p99 < 20 ms, no errors, with every worker busy)\n");
  figures idle = get_load(d.port, path, o.seconds, o.connections);
  print_get("baseline, workers idle:", idle);
  for (int i = 0; i < 2 * o.workers; i++) submit(d.port, o.busy_spec);
  double t_wait = now_s();
  while (health_field(d.port, "workers_busy") < o.workers && now_s() - t_wait < 30) usleep(10000);
  long busy_before = health_field(d.port, "workers_busy");
  figures busy = get_load(d.port, path, o.seconds, o.connections);
  long busy_after = health_field(d.port, "workers_busy");
  char label[64];
  snprintf(label, sizeof label, "all %ld/%d workers busy:", busy_before, o.workers);
  print_get(label, busy);
  printf("  -> p99 %.3f ms vs target 20 ms: %s; errors %d: %s; workers still busy after: %ld\n",
         busy.p99_ms, verdict(busy.p99_ms < 20), busy.errors, verdict(busy.errors == 0), busy_after);

  printf("\n2. %d submissions, POST /v1/jobs, workers busy (target: < 10 s)\n", o.submissions);
  load S = {.port = d.port, .method = "POST", .path = "/v1/jobs", .json = o.quick_spec,
            .count = o.submissions, .expect = 201};
  figures sub = run_load(&S, o.connections);
  printf("  %d submissions in %.3f s (%.0f/s)  p50 %.3f ms  p99 %.3f ms  errors %d: %s\n",
         o.submissions, sub.wall_s, sub.rate, sub.p50_ms, sub.p99_ms, sub.errors,
         verdict(sub.wall_s < 10 && sub.errors == 0));
  long depth = health_field(d.port, "queue_depth");
  printf("  queue depth afterwards: %ld\n", depth);

  printf("\n3. SIGTERM with %d busy workers and %ld queued jobs (target: exit 0 within a few s)\n",
         o.workers, depth);
  printf("  stopped in %.3f s\n", daemon_stop(&d));

  printf("\n4. start-up with %d stored jobs (target: < 2 s) and list pages (target: < 10 ms)\n",
         o.stored);
  double t_seed = now_s();
  if (seed_store(d.dir, o.stored) < 0) return 1;
  printf("  seeded %d rows in %.2f s\n", o.stored, now_s() - t_seed);
  double t_empty_dir = 0;
  {
    daemon_proc e = {0};
    snprintf(e.dir, sizeof e.dir, "%s-empty", d.dir);
    t_empty_dir = daemon_start(&e, &o);
    daemon_stop(&e);
    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf %s %s.log", e.dir, e.dir);
    if (system(cmd) != 0) fprintf(stderr, "creepd_bench: cleanup failed\n");
  }
  double t_start = daemon_start(&d, &o);
  printf("  start to first /v1/health: %.3f s with %d+ stored jobs (empty store: %.3f s): %s\n",
         t_start, o.stored, t_empty_dir, verdict(t_start < 2));
  const char *pages[][2] = {{"/v1/jobs?limit=50", "newest page, limit 50"},
                            {"/v1/jobs?limit=50&cursor=c50000", "deep page (cursor mid-table)"},
                            {"/v1/jobs?limit=50&state=failed&kind=landscape", "filtered page"},
                            {"/v1/jobs?limit=500", "limit 500"}};
  for (size_t i = 0; i < sizeof pages / sizeof pages[0]; i++) {
    figures f = page_latency(d.port, pages[i][0], 200);
    int has_target = strstr(pages[i][0], "limit=50") && !strstr(pages[i][0], "limit=500");
    printf("  %-34s p50 %6.3f ms  p99 %6.3f ms  errors %d: %s\n", pages[i][1], f.p50_ms, f.p99_ms,
           f.errors, has_target ? verdict(f.p99_ms < 10 && f.errors == 0) : "(no target)");
  }
  figures mf = page_latency(d.port, "/metrics", 50);
  printf("  %-34s p50 %6.3f ms  p99 %6.3f ms  (no target)\n", "GET /metrics", mf.p50_ms,
         mf.p99_ms);
  auth_cost(d.port, o.seconds, o.connections);
  daemon_stop(&d);
  char cmd[700];
  snprintf(cmd, sizeof cmd, "rm -rf %s %s.log", d.dir, d.dir);
  if (system(cmd) != 0) fprintf(stderr, "creepd_bench: cleanup failed\n");
  return 0;
}
