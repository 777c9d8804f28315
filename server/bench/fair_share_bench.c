/*
** fair_share_bench: the cost of choosing the next job to start (issue 14,
** "fair-share selection stays O(log n) or better with 100,000 queued
** jobs"), printed for 1,000 / 10,000 / 100,000 queued jobs spread over
** ~100 users, beside a baseline measured on the same database in the same
** run.
**
** The measured pick is the daemon's own: store_claim_next(), the function
** the workers call, in its transaction, on a store made by store_open() and
** filled through store_insert_job() (so every trigger and index the daemon
** keeps is there).  Before timing, enough jobs are started that half the
** users hold one slot and half hold the cap of two, so that the pick has to
** compare owners and skip capped ones, as on a busy server.  Each timed
** round claims a job and puts it back with store_requeue_interrupted(), so
** the queue keeps its size.
**
** The baseline is the pick a server without per-owner index lookups would
** make: one query that ranks every queued job by its owner's running slots,
** on the same rows.  It is what O(n) costs here; the daemon's pick should
** stay flat while the baseline grows with n.
**
** usage: fair_share_bench [--dir DIR] [--users N] [--rounds N]
**                         [--sizes 1000,10000,100000]
** DIR (default: a new directory under /tmp) holds one database per size and
** is removed at the end unless given.
*/
#include <errno.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "file_tree.h"
#include "store.h"
#include "users.h"

#define SLOT_CAP 2       /* the per-user running-slot cap of the timed picks */
#define MAX_SIZES 8

typedef struct opts {
  const char *dir;
  int users, rounds;
  long sizes[MAX_SIZES];
  int n_sizes;
} opts;

typedef struct timing {
  double p50_us, p99_us, mean_us;
} timing;

static double now_us(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec * 1e6 + (double)ts.tv_nsec * 1e-3;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static timing summarize(double *us, int n) {
  qsort(us, (size_t)n, sizeof *us, cmp_double);
  double sum = 0;
  for (int i = 0; i < n; i++) sum += us[i];
  timing t = {us[n / 2], us[(int)(0.99 * (n - 1))], sum / n};
  return t;
}

static int parse_sizes(const char *text, opts *o) {
  o->n_sizes = 0;
  for (const char *p = text; *p && o->n_sizes < MAX_SIZES;) {
    char *end;
    long v = strtol(p, &end, 10);
    if (end == p || v < 1 || v > 10000000) return -1;
    o->sizes[o->n_sizes++] = v;
    p = *end == ',' ? end + 1 : end;
    if (*end && *end != ',') return -1;
  }
  return o->n_sizes > 0 ? 0 : -1;
}

static int parse_args(int argc, char **argv, opts *o) {
  *o = (opts){NULL, 100, 400, {1000, 10000, 100000}, 3};
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!v) return -1;
    if (!strcmp(a, "--dir")) o->dir = v;
    else if (!strcmp(a, "--users")) o->users = atoi(v);
    else if (!strcmp(a, "--rounds")) o->rounds = atoi(v);
    else if (!strcmp(a, "--sizes")) { if (parse_sizes(v, o) < 0) return -1; }
    else return -1;
    i++;
  }
  return o->users >= 2 && o->rounds >= 10 ? 0 : -1;
}

/* users u000..: their ids, in the order made. */
static int add_users(int n, int64_t *ids) {
  for (int u = 0; u < n; u++) {
    char name[16], token[TOKEN_LEN + 1];
    snprintf(name, sizeof name, "u%03d", u);
    user_info info;
    if (users_add(name, 0, token) != 0 || users_find_by_name(name, &info) != 1) return -1;
    ids[u] = info.id;
  }
  return 0;
}

/* n queued jobs, owners round robin, priorities 0..2 so that the per-owner
** order (priority, then age) is not the insertion order. */
static int fill_queue(long n, int n_users, const int64_t *owner) {
  for (long i = 0; i < n; i++) {
    char hash[65];
    snprintf(hash, sizeof hash, "%064lx", (unsigned long)i);
    store_new_job j = {.kind = "landscape", .priority = (int)(i % 3),
                       .spec = "{}", .params = "{}", .spec_hash = hash,
                       .owner_id = owner[i % n_users]};
    int64_t id;
    if (store_insert_job(&j, &id, NULL) != 0) return -1;
  }
  return 0;
}

/* Starts jobs (and keeps them running) until half the users hold one slot
** and half hold SLOT_CAP. */
static int occupy_slots(int n_users) {
  int target = n_users / 2 * SLOT_CAP + (n_users - n_users / 2);
  for (int k = 0; k < target; k++) {
    job_claim cl;
    int rc = store_claim_next(SLOT_CAP, &cl);
    free(cl.params);
    if (rc != 1) return -1;
  }
  return 0;
}

static int time_daemon_pick(int rounds, double *us, timing *out) {
  for (int r = 0; r < rounds; r++) {
    job_claim cl;
    double t0 = now_us();
    int rc = store_claim_next(SLOT_CAP, &cl);
    us[r] = now_us() - t0;
    free(cl.params);
    if (rc != 1 || store_requeue_interrupted(cl.id) != 0) return -1;
  }
  *out = summarize(us, rounds);
  return 0;
}

/* The O(n) pick: every queued job ranked by its owner's running slots. */
static const char *const SCAN_PICK =
    "SELECT q.id FROM jobs AS q LEFT JOIN ("
    " SELECT owner_id, sum(slots) AS n FROM jobs WHERE state = 'running'"
    " GROUP BY owner_id) AS r ON r.owner_id IS q.owner_id "
    "WHERE q.state = 'queued' AND coalesce(r.n, 0) < ?1 "
    "ORDER BY coalesce(r.n, 0), q.priority DESC, +q.id LIMIT 1";

static int time_scan_pick(const char *db_path, int rounds, double *us, timing *out) {
  sqlite3 *db = NULL;
  sqlite3_stmt *s = NULL;
  int rc = sqlite3_open_v2(db_path, &db, SQLITE_OPEN_READONLY, NULL);
  if (rc == SQLITE_OK) rc = sqlite3_prepare_v2(db, SCAN_PICK, -1, &s, NULL);
  if (rc == SQLITE_OK) rc = sqlite3_bind_int(s, 1, SLOT_CAP);
  for (int r = 0; rc == SQLITE_OK && r < rounds; r++) {
    double t0 = now_us();
    int step = sqlite3_step(s);
    us[r] = now_us() - t0;
    rc = step == SQLITE_ROW ? sqlite3_reset(s) : SQLITE_ERROR;
  }
  if (rc != SQLITE_OK) fprintf(stderr, "baseline pick: %s\n", sqlite3_errmsg(db));
  sqlite3_finalize(s);
  sqlite3_close(db);
  if (rc != SQLITE_OK) return -1;
  *out = summarize(us, rounds);
  return 0;
}

/* One size: a fresh database, filled, occupied, then both picks timed. */
static int bench_size(const opts *o, const char *dir, long n, timing *daemon_t,
                      timing *scan_t, double *fill_s) {
  char db_path[4096], err[256];
  snprintf(db_path, sizeof db_path, "%s/queue-%ld.db", dir, n);
  if (store_open(db_path, 0, 0, err, sizeof err) < 0) {
    fprintf(stderr, "store_open %s: %s\n", db_path, err);
    return -1;
  }
  int64_t *owner = calloc((size_t)o->users, sizeof *owner);
  double *us = calloc((size_t)o->rounds, sizeof *us);
  double t0 = now_us();
  int rc = owner && us ? 0 : -1;
  if (rc == 0) rc = add_users(o->users, owner);
  if (rc == 0) rc = fill_queue(n, o->users, owner);
  *fill_s = (now_us() - t0) * 1e-6;
  if (rc == 0) rc = occupy_slots(o->users);
  if (rc == 0) rc = time_daemon_pick(o->rounds, us, daemon_t);
  if (rc == 0) rc = time_scan_pick(db_path, o->rounds / 4 + 1, us, scan_t);
  free(owner);
  free(us);
  store_close();
  return rc;
}

static void print_row(long n, const timing *d, const timing *s, const timing *d0,
                      double fill_s) {
  printf("%9ld  %10.1f %10.1f %8.2fx  %12.1f %10.1f %8.2fx  %8.1f\n", n, d->p50_us,
         d->p99_us, d->p50_us / d0->p50_us, s->p50_us, s->p99_us,
         s->p50_us / d->p50_us, fill_s);
}

int main(int argc, char **argv) {
  opts o;
  if (parse_args(argc, argv, &o) < 0) {
    fprintf(stderr, "usage: fair_share_bench [--dir DIR] [--users N>=2] [--rounds N>=10] "
                    "[--sizes 1000,10000,100000]\n");
    return 2;
  }
  char made[] = "/tmp/creepd-fairshare.XXXXXX";
  const char *dir = o.dir ? o.dir : mkdtemp(made);
  if (!dir || (o.dir && mkdir(dir, 0700) < 0 && errno != EEXIST)) {
    perror("fair_share_bench: work directory");
    return 1;
  }
  printf("fair-share pick: %d users, slot cap %d, %d timed picks per size "
         "(claim, then requeue)\n", o.users, SLOT_CAP, o.rounds);
  printf("daemon = store_claim_next (per-owner index lookups); baseline = one query "
         "ranking every queued job (O(n))\n\n");
  printf("%9s  %10s %10s %9s  %12s %10s %9s  %8s\n", "queued", "daemon p50", "p99",
         "vs first", "baseline p50", "p99", "/ daemon", "fill s");
  printf("%9s  %10s %10s %9s  %12s %10s %9s  %8s\n", "jobs", "us", "us", "", "us", "us",
         "", "");
  timing first = {0, 0, 0};
  int rc = 0;
  for (int i = 0; rc == 0 && i < o.n_sizes; i++) {
    timing d, s;
    double fill_s;
    rc = bench_size(&o, dir, o.sizes[i], &d, &s, &fill_s);
    if (rc == 0 && i == 0) first = d;
    if (rc == 0) print_row(o.sizes[i], &d, &s, &first, fill_s);
    fflush(stdout);
  }
  if (!o.dir) cr_remove_tree(dir);
  if (rc != 0) fprintf(stderr, "fair_share_bench: failed\n");
  return rc == 0 ? 0 : 1;
}
