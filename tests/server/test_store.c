/*
** test_store: migrations (step by step, idempotent, refusal of a newer
** schema), every job state transition, claim order (priority, then age),
** reuse, recovery after a crash, paging, failed binds, and concurrent
** writers/claimers; databases the store built before kinds owned their
** tables (migrations 2, 6 and 7) upgrade with their rows and no second
** CREATE.
*/
#include <pthread.h>
#include <sqlite3.h>
#include <stdlib.h>
#include <unistd.h>

#include "check.h"
#include "kinds.h"
#include "selftest_kind.h"
#include "store.h"
#include "users.h"
#include "store_internal.h"
#include "store_schema.h"

static char db_path[256];

static int64_t add_job(const char *kind, int priority, const char *hash) {
  store_new_job j = {kind, NULL, priority, "{\"kind\":\"x\"}", "{\"n\":1}", hash, 0, 0, 1, NULL, NULL, NULL, 0, NULL, 0};
  int64_t id = 0;
  CHECK(store_insert_job(&j, &id, NULL) == 0);
  return id;
}

static job_row get(int64_t id) {
  job_row r;
  memset(&r, 0, sizeof r);
  CHECK(store_get_job(id, 1, &r) == 1);
  return r;
}

static job_state state_of(int64_t id) {
  job_row r = get(id);
  job_state s = r.state;
  job_row_free(&r);
  return s;
}

static int64_t claim(void) {
  job_claim cl;
  int got = store_claim_next(0, &cl);
  CHECK(got >= 0);
  int64_t id = got == 1 ? cl.id : 0;
  free(cl.params);
  return id;
}

static int raw_exec(const char *sql) {
  sqlite3 *db;
  if (sqlite3_open(db_path, &db) != SQLITE_OK) return -1;
  int rc = sqlite3_exec(db, sql, NULL, NULL, NULL);
  sqlite3_close(db);
  return rc == SQLITE_OK ? 0 : -1;
}

static long long raw_count(const char *sql) {
  sqlite3 *db;
  sqlite3_stmt *s;
  long long n = -1;
  if (sqlite3_open(db_path, &db) != SQLITE_OK) return -1;
  if (sqlite3_prepare_v2(db, sql, -1, &s, NULL) == SQLITE_OK) {
    if (sqlite3_step(s) == SQLITE_ROW) n = sqlite3_column_int64(s, 0);
    sqlite3_finalize(s);
  }
  sqlite3_close(db);
  return n;
}

static void raw_text(const char *sql, char *out, size_t n) {
  sqlite3 *db;
  sqlite3_stmt *s;
  snprintf(out, n, "(error)");
  if (sqlite3_open(db_path, &db) != SQLITE_OK) return;
  if (sqlite3_prepare_v2(db, sql, -1, &s, NULL) == SQLITE_OK) {
    if (sqlite3_step(s) == SQLITE_ROW)
      snprintf(out, n, "%s", (const char *)sqlite3_column_text(s, 0));
    sqlite3_finalize(s);
  }
  sqlite3_close(db);
}

/* The newest migration (store_schema.c appends them). */
#define LATEST (store_migrations[store_migrations_count - 1].version)
#define LATEST_TEXT "16"

static void migrations(void) {
  CHECK_INT(LATEST, atoi(LATEST_TEXT));
  char text[64];
  char err[512];
  CHECK(store_open(db_path, 0, 1, err, sizeof err) == 0);
  CHECK_INT(store_schema_version(), 1);
  store_close();
  /* A row as version 1 wrote it (today's INSERT names later columns). */
  CHECK(raw_exec("INSERT INTO jobs (kind, state, spec, params, spec_hash, created_at) "
                 "VALUES ('landscape', 'queued', '{}', '{}', 'h-migrate', 1)") == 0);
  int64_t id = 1;
  CHECK_INT(raw_count("SELECT count(*) FROM sqlite_master WHERE name = 'landscape_summaries'"), 0);

  CHECK(store_open(db_path, 0, 0, err, sizeof err) == 0);
  CHECK_INT(store_schema_version(), LATEST);
  job_row r = get(id);
  /* Migration 3 back-filled the counts from the rows already there. */
  int64_t counts[JOB_STATE_COUNT];
  CHECK(store_count_by_state(counts) == 0);
  CHECK_INT(counts[JOB_QUEUED], 1);
  CHECK_INT(counts[JOB_SUCCEEDED], 0);
  CHECK_STR(r.kind, "landscape");
  CHECK_INT(r.owner_id, 0);
  job_row_free(&r);
  /* Rows from before users existed go to the first admin, once there is one. */
  char token[TOKEN_LEN + 1];
  CHECK_INT(users_adopt_orphans(), 0);
  CHECK(users_add("plain", 0, token) == 0);
  CHECK(users_add("root", 1, token) == 0);
  CHECK_INT(users_adopt_orphans(), 1);
  CHECK_INT(users_adopt_orphans(), 0);
  r = get(id);
  CHECK_STR(r.owner, "root");
  job_row_free(&r);
  store_close();
  CHECK_INT(raw_count("SELECT count(*) FROM sqlite_master WHERE name = 'landscape_summaries'"), 1);
  raw_text("PRAGMA journal_mode", text, sizeof text);
  CHECK_STR(text, "wal");

  /* Re-opening applies nothing and keeps the rows. */
  CHECK(store_open(db_path, 0, 0, err, sizeof err) == 0);
  CHECK_INT(store_schema_version(), LATEST);
  store_close();
  CHECK_INT(raw_count("SELECT count(*) FROM jobs"), 1);

  /* A database from a newer creepd is refused, untouched. */
  CHECK(raw_exec("PRAGMA user_version = 99") == 0);
  err[0] = '\0';
  CHECK(store_open(db_path, 0, 0, err, sizeof err) < 0);
  CHECK(strstr(err, "newer") != NULL);
  CHECK(raw_exec("PRAGMA user_version = " LATEST_TEXT) == 0);
  CHECK(raw_exec("DELETE FROM jobs") == 0);
}

static void insert_returns_row(void) {
  store_new_job j = {"k", "named", 7, "{\"kind\":\"k\"}", "{\"n\":2}", "h-row", 0, 0, 1, NULL, NULL, NULL, 0, NULL, 0};
  int64_t id = 0;
  job_row r;
  CHECK(store_insert_job(&j, &id, &r) == 0);
  CHECK_INT(r.id, id);
  CHECK_INT(r.state, JOB_QUEUED);
  CHECK_INT(r.priority, 7);
  CHECK_STR(r.name, "named");
  CHECK_STR(r.params, "{\"n\":2}");
  CHECK(r.created_at_ms > 0);
  job_row_free(&r);
  cancel_outcome out;
  CHECK(store_cancel(id, &out) == 0);
}

static void claim_order_and_transitions(void) {
  int64_t a = add_job("k", 0, "ha"), b = add_job("k", 5, "hb"), c = add_job("k", 0, "hc");
  int64_t d = add_job("k", -3, "hd");
  CHECK_INT(state_of(a), JOB_QUEUED);
  int64_t depth;
  CHECK(store_queue_depth(&depth) == 0);
  CHECK_INT(depth, 4);

  CHECK_INT(claim(), b); /* highest priority first */
  CHECK_INT(claim(), a); /* then oldest */
  job_row r = get(a);
  CHECK_INT(r.state, JOB_RUNNING);
  CHECK_INT(r.attempts, 1);
  CHECK(r.started_at_ms > 0);
  job_row_free(&r);

  /* Progress; while a cancel is pending the message stays "cancelling". */
  CHECK(store_progress(a, 0.25, "step 10", 1, 30.0) == 0);
  r = get(a);
  CHECK(r.progress_fraction == 0.25);
  CHECK_STR(r.progress_message, "step 10");
  CHECK(r.has_eta && r.eta_s == 30.0);
  job_row_free(&r);
  cancel_outcome out;
  CHECK(store_cancel(a, &out) == 0);
  CHECK_INT(out, CANCEL_REQUESTED);
  CHECK(store_progress(a, 0.5, "step 20", 0, 0) == 0);
  r = get(a);
  CHECK_INT(r.state, JOB_RUNNING);
  CHECK_STR(r.progress_message, "cancelling");
  CHECK(!r.has_eta);
  job_row_free(&r);
  CHECK(store_finish_cancelled(a) == 0);
  CHECK_INT(state_of(a), JOB_CANCELLED);
  CHECK(store_cancel(a, &out) == 0);
  CHECK_INT(out, CANCEL_CONFLICT);

  /* Queued -> cancelled at once; unknown ids. */
  CHECK(store_cancel(d, &out) == 0);
  CHECK_INT(out, CANCEL_DONE);
  r = get(d);
  CHECK_INT(r.state, JOB_CANCELLED);
  CHECK(r.finished_at_ms > 0);
  job_row_free(&r);
  CHECK(store_cancel(999999, &out) == 0);
  CHECK_INT(out, CANCEL_NOT_FOUND);
  job_row none;
  CHECK_INT(store_get_job(999999, 0, &none), 0);

  /* Failure keeps the error with its field. */
  cr_error e;
  cr_error_clear(&e);
  cr_error_set(&e, CR_ENOSTEADY, "params.flux_law.S_c", "cannot hold the state below S_c");
  CHECK(store_finish_failed(b, &e) == 0);
  r = get(b);
  CHECK_INT(r.state, JOB_FAILED);
  CHECK_STR(r.error_code, "no_steady_state");
  CHECK_STR(r.error_field, "params.flux_law.S_c");
  CHECK(strstr(r.error_message, "below S_c") != NULL);
  job_row_free(&r);

  /* Success with a summary row, in one transaction. */
  CHECK_INT(claim(), c);
  store_summary sum = {0};
  sum.table = "landscape_summaries";
  sum.cols[0] = "relief_m"; sum.vals[0] = json_real(12.5);
  sum.cols[1] = "steady"; sum.vals[1] = json_true();
  sum.cols[2] = "flux_law"; sum.vals[2] = json_string("glassy");
  sum.cols[3] = "x_c_m"; sum.vals[3] = json_null();
  sum.n = 4;
  CHECK(store_finish_succeeded(c, "results/3", "ab12", &sum) == 0);
  store_summary_clear(&sum);
  r = get(c);
  CHECK_INT(r.state, JOB_SUCCEEDED);
  CHECK_STR(r.result_dir, "results/3");
  CHECK(r.progress_fraction == 1.0);
  job_row_free(&r);
  CHECK_INT(raw_count("SELECT count(*) FROM landscape_summaries WHERE relief_m = 12.5 AND "
                      "steady = 1 AND flux_law = 'glassy' AND x_c_m IS NULL"), 1);
  /* A finished job cannot be finished again. */
  CHECK(store_finish_cancelled(c) == 0);
  CHECK_INT(state_of(c), JOB_SUCCEEDED);
  CHECK_INT(claim(), 0);
}

/* A batch: all or nothing; "after" blocks a job until its parents
** succeed, and a parent's failure fails its dependents, theirs too. */
static void dependencies(void) {
  store_new_job base = {"k", NULL, 0, "{}", "{\"n\":1}", "h-dep", 0, 0, 1, NULL, NULL, NULL, 0, NULL, 0};
  store_new_job js[3] = {base, base, base};
  store_dep on0 = {0, 0}, on1 = {0, 1};
  js[1].after = &on0;
  js[1].n_after = 1;
  js[2].after = &on1;
  js[2].n_after = 1;
  int64_t ids[3];
  int reused[3];
  job_row rows[3];
  store_batch_refusal why;
  CHECK_INT(store_insert_batch(js, 3, ids, reused, rows, &why), 0);
  CHECK_HAS(rows[1].progress_message, "waiting for job");
  CHECK_STR(rows[0].after, "[]");
  for (int i = 0; i < 3; i++) job_row_free(&rows[i]);
  job_row r = get(ids[2]);
  char want[32];
  snprintf(want, sizeof want, "[%lld]", (long long)ids[1]);
  CHECK_STR(r.after, want);
  job_row_free(&r);
  int64_t pos;
  CHECK(store_queue_position(ids[0], &pos) == 0);
  CHECK_INT(pos, 1);
  CHECK(store_queue_position(ids[1], &pos) == 0);
  CHECK_INT(pos, 0); /* blocked: not in the queue yet */
  CHECK_INT(claim(), ids[0]);
  CHECK_INT(claim(), 0); /* the others wait */
  CHECK(store_finish_succeeded(ids[0], "results/d0", "d0", NULL) == 0);
  r = get(ids[1]);
  CHECK_STR(r.progress_message, "queued");
  job_row_free(&r);
  CHECK_INT(claim(), ids[1]);
  cr_error e;
  cr_error_clear(&e);
  cr_error_set(&e, CR_EIO, "", "disk on fire");
  CHECK(store_finish_failed(ids[1], &e) == 0);
  r = get(ids[2]);
  CHECK_INT(r.state, JOB_FAILED);
  CHECK_STR(r.error_code, "dependency_failed");
  CHECK_STR(r.error_field, "after");
  CHECK(strstr(r.error_message, "failed") != NULL);
  job_row_free(&r);
  CHECK_INT(claim(), 0);

  /* A cascade through a queued parent that is cancelled. */
  store_new_job chain[3] = {base, base, base};
  chain[1].after = &on0;
  chain[1].n_after = 1;
  chain[2].after = &on1;
  chain[2].n_after = 1;
  CHECK_INT(store_insert_batch(chain, 3, ids, reused, NULL, &why), 0);
  cancel_outcome out;
  CHECK(store_cancel(ids[0], &out) == 0);
  CHECK_INT(state_of(ids[1]), JOB_FAILED);
  CHECK_INT(state_of(ids[2]), JOB_FAILED);
  r = get(ids[1]);
  CHECK(strstr(r.error_message, "was cancelled") != NULL);
  job_row_free(&r);

  /* A failed parent is refused, and nothing of the batch is stored. */
  long long before = raw_count("SELECT count(*) FROM jobs");
  store_dep failed = {ids[2], 0};
  store_new_job late[2] = {base, base};
  late[1].after = &failed;
  late[1].n_after = 1;
  CHECK_INT(store_insert_batch(late, 2, ids, reused, NULL, &why), 3);
  CHECK_INT(why.job, 1);
  CHECK_INT(why.dep, 0);
  CHECK_STR(why.state, "failed");
  store_dep absent = {987654, 0};
  late[1].after = &absent;
  CHECK_INT(store_insert_batch(late, 2, ids, reused, NULL, &why), 3);
  CHECK_STR(why.state, "");
  CHECK_INT(raw_count("SELECT count(*) FROM jobs"), before);
}

static void reuse(void) {
  int64_t orig = add_job("k", 0, "same-hash");
  CHECK_INT(claim(), orig);
  CHECK(store_finish_succeeded(orig, "results/x", "cafe", NULL) == 0);
  store_new_job j = {"k", "again", 0, "{}", "{\"n\":1}", "same-hash", 0, 0, 1, NULL, NULL, NULL, 0, NULL, 0};
  int64_t id = 0, id2 = 0;
  CHECK_INT(store_insert_reused(&j, &id, NULL), 1);
  job_row r = get(id);
  CHECK_INT(r.state, JOB_SUCCEEDED);
  CHECK_INT(r.reused_from, orig);
  CHECK_STR(r.result_dir, "results/x");
  CHECK_STR(r.result_sha256, "cafe");
  CHECK_STR(r.name, "again");
  job_row_free(&r);
  /* A second reuse points at the original, not at the reused copy. */
  CHECK_INT(store_insert_reused(&j, &id2, NULL), 1);
  r = get(id2);
  CHECK_INT(r.reused_from, orig);
  job_row_free(&r);
  long long before = raw_count("SELECT count(*) FROM jobs");
  store_new_job k = {"k", NULL, 0, "{}", "{}", "no-such-hash", 0, 0, 1, NULL, NULL, NULL, 0, NULL, 0};
  CHECK_INT(store_insert_reused(&k, &id, NULL), 0);
  CHECK_INT(raw_count("SELECT count(*) FROM jobs"), before);
}

static int swept_ids[16], n_swept;
static void sweep_cb(int64_t id, void *user) {
  (void)user;
  if (n_swept < 16) swept_ids[n_swept++] = (int)id;
}

static void recovery(void) {
  int64_t a = add_job("r", 90, "ra"), b = add_job("r", 80, "rb"), c = add_job("r", 70, "rc");
  CHECK_INT(claim(), a);
  CHECK_INT(claim(), b);
  CHECK_INT(claim(), c);
  cancel_outcome out;
  CHECK(store_cancel(c, &out) == 0);
  /* Graceful stop: back to the queue, the attempt not counted. */
  CHECK(store_requeue_interrupted(b) == 0);
  job_row r = get(b);
  CHECK_INT(r.state, JOB_QUEUED);
  CHECK_INT(r.attempts, 0);
  CHECK_INT(r.started_at_ms, 0);
  job_row_free(&r);
  CHECK_INT(claim(), b);

  /* Crash with a, b, c running: a and b re-queued, c (cancel pending) cancelled. */
  n_swept = 0;
  CHECK_INT(store_recover_running(2, sweep_cb, NULL), 3);
  CHECK_INT(n_swept, 3);
  CHECK_INT(state_of(a), JOB_QUEUED);
  CHECK_INT(state_of(b), JOB_QUEUED);
  CHECK_INT(state_of(c), JOB_CANCELLED);
  /* A second crash during a's second attempt: max_attempts = 2 -> failed. */
  CHECK_INT(claim(), a);
  CHECK_INT(claim(), b);
  CHECK(store_requeue_interrupted(b) == 0);
  CHECK_INT(store_recover_running(2, NULL, NULL), 1);
  r = get(a);
  CHECK_INT(r.state, JOB_FAILED);
  CHECK_STR(r.error_code, "interrupted");
  CHECK(r.error_message && strstr(r.error_message, "2 attempts") != NULL);
  job_row_free(&r);
  CHECK_INT(state_of(b), JOB_QUEUED);
  CHECK(store_cancel(b, &out) == 0);
}

static void paging(void) {
  CHECK(raw_exec("DELETE FROM landscape_summaries; DELETE FROM jobs") == 0);
  int64_t ids[7];
  for (int i = 0; i < 7; i++) ids[i] = add_job(i % 2 ? "odd" : "even", 0, "p");
  store_list_query q = {.state = -1, .kind = NULL, .before_id = 0, .limit = 3};
  job_row *rows;
  size_t n;
  int more;
  int64_t seen[7];
  size_t total = 0;
  for (;;) {
    CHECK(store_list_jobs(&q, &rows, &n, &more) == 0);
    for (size_t i = 0; i < n; i++) {
      if (total < 7) seen[total] = rows[i].id;
      total++;
      job_row_free(&rows[i]);
    }
    int64_t last = n ? seen[total - 1] : 0;
    free(rows);
    if (!more) break;
    q.before_id = last;
  }
  CHECK_INT(total, 7);
  for (int i = 0; i < 7 && total == 7; i++) CHECK_INT(seen[i], ids[6 - i]); /* newest first */

  q = (store_list_query){.state = -1, .kind = "odd", .before_id = 0, .limit = 10};
  CHECK(store_list_jobs(&q, &rows, &n, &more) == 0);
  CHECK_INT(n, 3);
  CHECK_INT(more, 0);
  for (size_t i = 0; i < n; i++) job_row_free(&rows[i]);
  free(rows);
  CHECK_INT(claim(), ids[0]);
  q = (store_list_query){.state = JOB_RUNNING, .kind = "even", .before_id = 0, .limit = 10};
  CHECK(store_list_jobs(&q, &rows, &n, &more) == 0);
  CHECK_INT(n, 1);
  if (n) CHECK_INT(rows[0].id, ids[0]);
  for (size_t i = 0; i < n; i++) job_row_free(&rows[i]);
  free(rows);
  int64_t counts[JOB_STATE_COUNT];
  CHECK(store_count_by_state(counts) == 0);
  CHECK_INT(counts[JOB_QUEUED], 6);
  CHECK_INT(counts[JOB_RUNNING], 1);
}

/* A bind that fails (here SQLITE_TOOBIG past a lowered length limit) fails
** the call: nothing is stored, not a NULL in the value's place, and the
** transaction and write mutex are released (the next call goes through). */
static void bind_failures(void) {
  sqlite3 *db = store_thread_db();
  CHECK(db != NULL);
  if (!db) return;
  CHECK(raw_exec("DELETE FROM landscape_summaries; DELETE FROM jobs") == 0);
  int64_t id = add_job("bind", 0, "b");
  CHECK_INT(claim(), id);
  CHECK(store_progress_detail(id, 0.25, "quarter", 0, 0, "{\"k\":1}") == 0);
  char big[3000];
  memset(big, 'x', sizeof big - 1);
  big[sizeof big - 1] = 0;
  int old = sqlite3_limit(db, SQLITE_LIMIT_LENGTH, 2000);

  CHECK_INT(store_progress_detail(id, 0.5, "half", 0, 0, big), -1);
  CHECK_INT(store_progress(id, 0.5, big, 1, 3.0), -1);
  job_row r = get(id);
  CHECK_NEAR(r.progress_fraction, 0.25, 0, 0);
  CHECK_STR(r.progress_message, "quarter");
  CHECK_STR(r.progress_detail, "{\"k\":1}");
  job_row_free(&r);

  store_new_job j = {"bind", NULL, 0, big, "{}", "b2", 0, 0, 1, NULL, NULL, NULL, 0, NULL, 0};
  int64_t id2 = 0;
  CHECK_INT(store_insert_job(&j, &id2, NULL), -1);
  store_new_job k = {"bind", NULL, 0, "{}", "{}", big, 0, 0, 1, NULL, NULL, NULL, 0, NULL, 0};
  CHECK_INT(store_insert_reused(&k, &id2, NULL), -1);
  CHECK_INT(raw_count("SELECT count(*) FROM jobs"), 1);

  CHECK(store_progress_detail(id, 0.75, "three quarters", 0, 0, NULL) == 0);
  sqlite3_limit(db, SQLITE_LIMIT_LENGTH, old);
  r = get(id);
  CHECK_NEAR(r.progress_fraction, 0.75, 0, 0);
  CHECK_STR(r.progress_message, "three quarters");
  CHECK(r.progress_detail == NULL);
  job_row_free(&r);
  cancel_outcome out;
  CHECK(store_cancel(id, &out) == 0);
  CHECK_INT(out, CANCEL_REQUESTED);
}

/* Concurrent submitters and claimers: every job stored once, claimed once. */
#define THREADS 4
#define PER_THREAD 150
static int64_t claimed_by[THREADS][PER_THREAD * THREADS];
static int n_claimed[THREADS];

static void *submitter(void *arg) {
  (void)arg;
  for (int i = 0; i < PER_THREAD; i++) add_job("conc", i % 7, "c");
  store_thread_done();
  return NULL;
}

static void *claimer(void *arg) {
  int t = (int)(intptr_t)arg;
  for (;;) {
    job_claim cl;
    int got = store_claim_next(0, &cl);
    if (got != 1) break;
    claimed_by[t][n_claimed[t]++] = cl.id;
    free(cl.params);
  }
  store_thread_done();
  return NULL;
}

static void concurrency(void) {
  CHECK(raw_exec("DELETE FROM jobs") == 0);
  pthread_t th[THREADS];
  for (int i = 0; i < THREADS; i++) pthread_create(&th[i], NULL, submitter, NULL);
  for (int i = 0; i < THREADS; i++) pthread_join(th[i], NULL);
  CHECK_INT(raw_count("SELECT count(*) FROM jobs WHERE state = 'queued'"), THREADS * PER_THREAD);
  CHECK_INT(raw_count("SELECT count(DISTINCT id) FROM jobs"), THREADS * PER_THREAD);
  for (int i = 0; i < THREADS; i++)
    pthread_create(&th[i], NULL, claimer, (void *)(intptr_t)i);
  for (int i = 0; i < THREADS; i++) pthread_join(th[i], NULL);
  int total = 0;
  for (int i = 0; i < THREADS; i++) total += n_claimed[i];
  CHECK_INT(total, THREADS * PER_THREAD);
  CHECK_INT(raw_count("SELECT count(*) FROM jobs WHERE state = 'running' AND attempts = 1"),
            THREADS * PER_THREAD);
}

/* ---- databases from before kinds owned their tables ----------------- */

/* What the old store made at user_version upto: its own migrations, which
** included the kinds' tables (the same SQL, now in each kind's first
** migrations, marked with the store version they were). */
static void build_old_db(int upto) {
  unlink(db_path);
  kinds_init();
  for (int v = 1; v <= upto; v++) {
    for (int i = 0; i < store_migrations_count; i++)
      if (store_migrations[i].version == v) CHECK(raw_exec(store_migrations[i].sql) == 0);
    for (size_t k = 0; k < kinds_count(); k++) {
      const cr_kind_tables *t = kinds_at(k, NULL)->tables;
      for (size_t m = 0; t && m < t->n_migrations; m++)
        if (t->migrations[m].store_version == v) CHECK(raw_exec(t->migrations[m].sql) == 0);
    }
  }
  char pragma[64];
  snprintf(pragma, sizeof pragma, "PRAGMA user_version = %d", upto);
  CHECK(raw_exec(pragma) == 0);
}

static long long kind_version(const char *kind) {
  char q[160];
  snprintf(q, sizeof q, "SELECT version FROM kind_schema WHERE kind = '%s'", kind);
  return raw_count(q);
}

static int has_column(const char *table, const char *col) {
  char q[200];
  snprintf(q, sizeof q, "SELECT count(*) FROM pragma_table_info('%s') WHERE name = '%s'", table,
           col);
  return raw_count(q) == 1;
}

static void old_database(int upto) {
  char err[512];
  int sweep = kinds_find("dem_sweep", NULL) != NULL;
  int landscape = kinds_find("landscape", NULL) != NULL;
  build_old_db(upto);
  CHECK(raw_exec("INSERT INTO jobs (kind, state, spec, params, spec_hash, created_at) "
                 "VALUES ('landscape', 'succeeded', '{}', '{}', 'h-old', 1)") == 0);
  if (landscape && upto >= 2)
    CHECK(raw_exec("INSERT INTO landscape_summaries (job_id, relief_m) VALUES (1, 4.25)") == 0);
  if (sweep && upto >= 7)
    CHECK(raw_exec("INSERT INTO dem_sweep_bins (job_id, theta_deg, perturbation_m, bin, mu_grain) "
                   "VALUES (1, 24, 0, 3, 0.5)") == 0);
  err[0] = '\0';
  CHECK_MSG(store_open(db_path, 0, 0, err, sizeof err) == 0, "upgrade from %d: %s", upto, err);
  CHECK_INT(store_schema_version(), LATEST);
  store_close();
  CHECK_INT(raw_count("SELECT count(*) FROM jobs WHERE spec_hash = 'h-old'"), 1);
  if (landscape) {
    CHECK_INT(kind_version("landscape"), 2); /* 2: the field comparison's RMSEs */
    CHECK_INT(kind_version("flux_fit"), 2); /* 2: the reasons beside NULL uncertainties */
    CHECK(has_column("flux_fit_summaries", "S_c_err_reason") &&
          has_column("flux_fit_summaries", "nonlinear_K_err_reason"));
    CHECK(has_column("landscape_summaries", "rmse_z_m") && has_column("landscape_summaries", "rmse_S"));
    CHECK_INT(raw_count("SELECT count(*) FROM landscape_summaries WHERE relief_m = 4.25"),
              upto >= 2);
  }
  if (sweep) {
    CHECK_INT(kind_version("dem_sweep"), 5); /* 3: u_x_since_tilt_m_s, 4, 5: the reasons */
    CHECK(has_column("dem_sweep_summaries", "beta_reason") &&
          has_column("dem_sweep_angles", "z_c_reason"));
    CHECK(has_column("dem_sweep_summaries", "creep_k_reason") &&
          has_column("dem_sweep_summaries", "repose_reason") &&
          has_column("dem_sweep_angles", "mu_c_reason"));
    CHECK(has_column("dem_sweep_bins", "mu_grain") && has_column("dem_sweep_bins", "mu_grain_err"));
    CHECK(has_column("dem_sweep_bins", "u_x_since_tilt_m_s") &&
          has_column("dem_sweep_bins", "u_x_since_tilt_m_s_err"));
    if (upto >= 7)
      CHECK_INT(raw_count("SELECT count(*) FROM dem_sweep_bins WHERE mu_grain = 0.5"), 1);
  }
  /* A kind the old store never knew gets its tables made. */
  CHECK_INT(kind_version("selftest"), 2);
  CHECK(has_column("selftest_summaries", "sum_squares"));
  /* Re-opening applies nothing. */
  CHECK(store_open(db_path, 0, 0, err, sizeof err) == 0);
  store_close();
  CHECK_INT(kind_version("selftest"), 2);
}

/* A database this store began and left at version 5 (before kind_schema)
** has no kind tables: none may be taken as there. */
static void interrupted_new_database(void) {
  char err[512];
  unlink(db_path);
  CHECK(store_open(db_path, 0, 5, err, sizeof err) == 0);
  store_close();
  CHECK_INT(raw_count("SELECT count(*) FROM sqlite_master WHERE name = 'selftest_summaries'"), 0);
  CHECK(store_open(db_path, 0, 0, err, sizeof err) == 0);
  store_close();
  CHECK_INT(kind_version("selftest"), 2);
  if (kinds_find("landscape", NULL)) {
    CHECK_INT(kind_version("landscape"), 2);
    CHECK_INT(raw_count("SELECT count(*) FROM sqlite_master WHERE name = 'landscape_summaries'"), 1);
  }
  /* Kind tables from a newer creepd are refused. */
  CHECK(raw_exec("UPDATE kind_schema SET version = 99 WHERE kind = 'selftest'") == 0);
  err[0] = '\0';
  CHECK(store_open(db_path, 0, 0, err, sizeof err) < 0);
  CHECK(strstr(err, "newer") != NULL);
}

int main(void) {
  selftest_register_kinds();
  snprintf(db_path, sizeof db_path, "/tmp/test_store_%ld.db", (long)getpid());
  migrations();
  char err[512];
  CHECK(store_open(db_path, 0, 0, err, sizeof err) == 0);
  insert_returns_row();
  claim_order_and_transitions();
  dependencies();
  reuse();
  recovery();
  paging();
  bind_failures();
  concurrency();
  /* The trigger-kept counts agree with the rows after every transition. */
  int64_t counts[JOB_STATE_COUNT];
  CHECK(store_count_by_state(counts) == 0);
  const char *names[] = {"queued", "running", "succeeded", "failed", "cancelled"};
  for (int s = 0; s < JOB_STATE_COUNT; s++) {
    char q[128];
    snprintf(q, sizeof q, "SELECT count(*) FROM jobs WHERE state = '%s'", names[s]);
    CHECK_INT(counts[s], raw_count(q));
  }
  store_close();
  char ok[64];
  raw_text("PRAGMA integrity_check", ok, sizeof ok);
  CHECK_STR(ok, "ok");
  for (int upto = 1; upto <= 7; upto++) old_database(upto);
  interrupted_new_database();
  char p[300];
  unlink(db_path);
  snprintf(p, sizeof p, "%s-wal", db_path); unlink(p);
  snprintf(p, sizeof p, "%s-shm", db_path); unlink(p);
  return check_report("test_store");
}
