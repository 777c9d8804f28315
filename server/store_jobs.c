/*
** store_jobs: the jobs table (see store.h; columns in docs/daemon.md):
** submissions and the reuse of an identical job's result, reads and
** paging, and every state transition (claim, progress, finish, cancel,
** requeue, recovery after a restart).  Its statements are cached on the
** thread's connection (store_internal.h): they run on every request.
*/
#include "store.h"

#include <sqlite3.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "log.h"
#include "store_internal.h"
#include "timeutil.h"
#include "free_all.h"

/* The observer of committed job changes (store_set_job_observer). */
static _Atomic(store_job_observer) observer;

void store_set_job_observer(store_job_observer fn) { atomic_store(&observer, fn); }

/* rc, after telling the observer that job id changed if rc says so. */
static int changed(int rc, int64_t id) {
  store_job_observer fn = atomic_load(&observer);
  if (rc >= 0 && id > 0 && fn) fn(id);
  return rc;
}

/* changed(), for a job that has just ended, and then for the jobs waiting on
** it, which the job_deps triggers changed in the same transaction (failed
** with it, or one dependency fewer): the observer hears of those too. */
static int ended(int rc, int64_t id);

/* Columns every job read returns, in read_row's order; FULL adds the rest. */
#define JOB_COLS                                                             \
  "id, kind, name, priority, state, progress_fraction, progress_message, "  \
  "eta_s, cancel_requested, attempts, created_at, started_at, finished_at, " \
  "spec_hash, error_code, error_message, error_field, reused_from, "        \
  "result_dir, result_sha256, progress_detail, owner_id, shared, "          \
  "(SELECT name FROM users WHERE users.id = jobs.owner_id), purge_pending, purged_at"
#define JOB_COLS_FULL JOB_COLS ", spec, params, " \
  "(SELECT json_group_array(after_id) FROM job_deps WHERE job_id = jobs.id)"

typedef enum {
  ST_INSERT = STORE_ST_JOBS_BASE, ST_FIND_REUSABLE, ST_INSERT_REUSED,
  ST_GET, ST_GET_FULL,
  /* ST_LIST + LIST_KIND | LIST_STATE | LIST_OWNER: one statement per
  ** combination of filters, so that each uses its index. */
  ST_LIST, ST_LIST_LAST = ST_LIST + 7,
  ST_CANCEL_READ, ST_CANCEL_QUEUED, ST_CANCEL_RUNNING,
  ST_CLAIM_PICK, ST_CLAIM, ST_SLOTS, ST_PROGRESS, ST_PROGRESS_DETAIL,
  ST_SUCCEEDED, ST_FAILED, ST_CANCELLED, ST_CANCELLED_PARTIAL, ST_REQUEUE,
  ST_RUNNING_IDS, ST_RECOVER,
  ST_COUNTS, ST_QUEUE_DEPTH, ST_QUEUE_POSITION,
  ST_DEP_READ, ST_DEP_INSERT, ST_BLOCK, ST_DEPENDENTS,
  ST_COUNT
} stmt_id;

enum { LIST_KIND = 1, LIST_STATE = 2, LIST_OWNER = 4 };

static const char *const stmt_sql[ST_COUNT] = {
    [ST_INSERT] =
        "INSERT INTO jobs (kind, name, priority, state, spec, params, "
        "spec_hash, progress_message, created_at, owner_id, shared, request_id) "
        "VALUES (?1, ?2, ?3, 'queued', ?4, ?5, ?6, 'queued', ?7, ?8, ?9, ?10)",
    /* Only jobs the submitter can read are reused (?2 = 0: any). */
    [ST_FIND_REUSABLE] =
        "SELECT id, result_dir, result_sha256 FROM jobs "
        "WHERE spec_hash = ?1 AND state = 'succeeded' AND reused_from IS NULL "
        "AND purge_pending = 0 AND purged_at IS NULL "
        "AND (?2 = 0 OR owner_id = ?2 OR shared = 1) ORDER BY id LIMIT 1",
    [ST_INSERT_REUSED] =
        "INSERT INTO jobs (kind, name, priority, state, spec, params, "
        "spec_hash, progress_fraction, progress_message, eta_s, created_at, "
        "started_at, finished_at, result_dir, result_sha256, reused_from, "
        "owner_id, shared, request_id) "
        "VALUES (?1, ?2, ?3, 'succeeded', ?4, ?5, ?6, 1, ?7, 0, ?8, ?8, ?8, "
        "?9, ?10, ?11, ?12, ?13, ?14)",
    /* A job whose purge has begun reads as absent. */
    [ST_GET] = "SELECT " JOB_COLS " FROM jobs WHERE id = ?1 AND purge_pending = 0",
    [ST_GET_FULL] = "SELECT " JOB_COLS_FULL " FROM jobs WHERE id = ?1 AND purge_pending = 0",
/* The name and time filters ride along each statement: they narrow the rows
** the index walk finds and never choose the index. */
#define LIST_SQL(where) \
    "SELECT " JOB_COLS " FROM jobs WHERE " where "purge_pending = 0 AND id < ?1 " \
    "AND (?6 IS NULL OR substr(name, 1, length(?6)) = ?6) " \
    "AND created_at >= ?7 AND created_at < ?8 " \
    "ORDER BY id DESC LIMIT ?2"
    [ST_LIST] = LIST_SQL(""),
    [ST_LIST + LIST_KIND] = LIST_SQL("kind = ?4 AND "),
    [ST_LIST + LIST_STATE] = LIST_SQL("state = ?3 AND "),
    [ST_LIST + LIST_KIND + LIST_STATE] = LIST_SQL("kind = ?4 AND state = ?3 AND "),
    [ST_LIST + LIST_OWNER] = LIST_SQL("owner_id = ?5 AND "),
    [ST_LIST + LIST_OWNER + LIST_KIND] = LIST_SQL("owner_id = ?5 AND kind = ?4 AND "),
    [ST_LIST + LIST_OWNER + LIST_STATE] = LIST_SQL("owner_id = ?5 AND state = ?3 AND "),
    [ST_LIST + LIST_OWNER + LIST_KIND + LIST_STATE] =
        LIST_SQL("owner_id = ?5 AND kind = ?4 AND state = ?3 AND "),
#undef LIST_SQL
    [ST_CANCEL_READ] = "SELECT state FROM jobs WHERE id = ?1",
    [ST_CANCEL_QUEUED] =
        "UPDATE jobs SET state = 'cancelled', finished_at = ?2, "
        "cancel_requested = 1, progress_message = 'cancelled', eta_s = NULL "
        "WHERE id = ?1 AND state = 'queued'",
    [ST_CANCEL_RUNNING] =
        "UPDATE jobs SET cancel_requested = 1, progress_message = "
        "'cancelling' WHERE id = ?1 AND state = 'running'",
    /* Per owner (every user, and NULL for rows no admin adopted): the
    ** head of its queue and the slots its running jobs hold, both index
    ** lookups, so the pick costs O(users log n), not a scan of the queue. */
    [ST_CLAIM_PICK] =
        "SELECT q.next, q.n FROM ("
        " SELECT (SELECT id FROM jobs WHERE state = 'queued' AND blocked = 0"
        "         AND owner_id IS o.id ORDER BY priority DESC, id LIMIT 1) AS next,"
        "        (SELECT coalesce(sum(slots), 0) FROM jobs"
        "         WHERE state = 'running' AND owner_id IS o.id) AS n"
        " FROM (SELECT id FROM users UNION ALL SELECT NULL) AS o) AS q "
        "JOIN jobs AS j ON j.id = q.next "
        "WHERE ?1 = 0 OR q.n < ?1 ORDER BY q.n, j.priority DESC, j.id LIMIT 1",
    [ST_CLAIM] =
        "UPDATE jobs SET state = 'running', started_at = ?1, finished_at = "
        "NULL, attempts = attempts + 1, progress_fraction = 0, "
        "progress_message = 'starting', eta_s = NULL, progress_detail = NULL, "
        "slots = 1 WHERE id = ?2 AND state = 'queued' "
        "RETURNING id, kind, params, attempts, request_id",
    [ST_SLOTS] = "UPDATE jobs SET slots = ?2 WHERE id = ?1 AND state = 'running'",
    [ST_PROGRESS] =
        "UPDATE jobs SET progress_fraction = ?2, progress_message = CASE WHEN "
        "cancel_requested THEN 'cancelling' ELSE ?3 END, eta_s = ?4 "
        "WHERE id = ?1 AND state = 'running'",
    [ST_PROGRESS_DETAIL] =
        "UPDATE jobs SET progress_fraction = ?2, progress_message = CASE WHEN "
        "cancel_requested THEN 'cancelling' ELSE ?3 END, eta_s = ?4, "
        "progress_detail = ?5 WHERE id = ?1 AND state = 'running'",
    [ST_SUCCEEDED] =
        "UPDATE jobs SET state = 'succeeded', finished_at = ?2, "
        "progress_fraction = 1, progress_message = 'done', eta_s = 0, "
        "result_dir = ?3, result_sha256 = ?4, result_bytes = ?5 WHERE id = ?1 "
        "AND state = 'running'",
    [ST_FAILED] =
        "UPDATE jobs SET state = 'failed', finished_at = ?2, "
        "progress_message = 'failed', eta_s = NULL, error_code = ?3, "
        "error_message = ?4, error_field = ?5 WHERE id = ?1 AND state = "
        "'running'",
    [ST_CANCELLED] =
        "UPDATE jobs SET state = 'cancelled', finished_at = ?2, "
        "progress_message = 'cancelled', eta_s = NULL WHERE id = ?1 AND "
        "state = 'running'",
    [ST_CANCELLED_PARTIAL] =
        "UPDATE jobs SET state = 'cancelled', finished_at = ?2, "
        "progress_message = 'cancelled; partial result kept', eta_s = NULL, "
        "result_dir = ?3, result_sha256 = ?4, result_bytes = ?5 WHERE id = ?1 "
        "AND state = 'running'",
    [ST_REQUEUE] =
        "UPDATE jobs SET state = CASE WHEN cancel_requested THEN 'cancelled' "
        "ELSE 'queued' END, finished_at = CASE WHEN cancel_requested THEN ?2 "
        "ELSE NULL END, started_at = CASE WHEN cancel_requested THEN "
        "started_at ELSE NULL END, attempts = MAX(attempts - 1, 0), "
        "progress_fraction = CASE WHEN cancel_requested THEN "
        "progress_fraction ELSE 0 END, progress_message = CASE WHEN "
        "cancel_requested THEN 'cancelled' ELSE 're-queued: daemon stopped' "
        "END, eta_s = NULL, progress_detail = CASE WHEN cancel_requested "
        "THEN progress_detail ELSE NULL END WHERE id = ?1 AND state = 'running'",
    [ST_RUNNING_IDS] = "SELECT id FROM jobs WHERE state = 'running' ORDER BY id",
    [ST_RECOVER] =
        "UPDATE jobs SET state = CASE WHEN cancel_requested THEN 'cancelled' "
        "WHEN attempts >= ?3 THEN 'failed' ELSE 'queued' END, "
        "finished_at = CASE WHEN cancel_requested OR attempts >= ?3 THEN ?2 "
        "ELSE NULL END, "
        "started_at = CASE WHEN cancel_requested OR attempts >= ?3 THEN "
        "started_at ELSE NULL END, "
        "progress_fraction = CASE WHEN cancel_requested OR attempts >= ?3 "
        "THEN progress_fraction ELSE 0 END, "
        "progress_message = CASE WHEN cancel_requested THEN 'cancelled' WHEN "
        "attempts >= ?3 THEN 'failed' ELSE 're-queued after restart' END, "
        "eta_s = NULL, "
        "progress_detail = CASE WHEN cancel_requested OR attempts >= ?3 THEN "
        "progress_detail ELSE NULL END, "
        "error_code = CASE WHEN attempts >= ?3 AND NOT cancel_requested THEN "
        "'interrupted' ELSE error_code END, "
        "error_message = CASE WHEN attempts >= ?3 AND NOT cancel_requested "
        "THEN 'the daemon stopped during each of this job''s ' || attempts || "
        "' attempts (max_attempts)' ELSE error_message END "
        "WHERE id = ?1 AND state = 'running'",
    [ST_COUNTS] = "SELECT state, n FROM job_counts",
    [ST_QUEUE_DEPTH] = "SELECT n FROM job_counts WHERE state = 'queued'",
    [ST_QUEUE_POSITION] =
        "SELECT (SELECT count(*) FROM jobs AS a WHERE a.state = 'queued' AND a.blocked = 0 "
        "AND (a.priority > j.priority OR (a.priority = j.priority AND a.id < j.id))) + 1 "
        "FROM jobs AS j WHERE j.id = ?1 AND j.state = 'queued' AND j.blocked = 0",
    /* A job the submitter may read (?3: an admin, who reads all). */
    [ST_DEP_READ] =
        "SELECT state FROM jobs WHERE id = ?1 AND purge_pending = 0 "
        "AND (?3 <> 0 OR owner_id IS ?2 OR shared = 1)",
    [ST_DEP_INSERT] = "INSERT OR IGNORE INTO job_deps (job_id, after_id) VALUES (?1, ?2)",
    /* Every job that waits on ?1, directly or through others: the rows the
    ** job_deps triggers change when ?1 ends. */
    [ST_DEPENDENTS] =
        "WITH RECURSIVE d(id) AS (SELECT job_id FROM job_deps WHERE after_id = ?1 "
        "UNION SELECT j.job_id FROM job_deps AS j JOIN d ON j.after_id = d.id) "
        "SELECT id FROM d",
    [ST_BLOCK] =
        "UPDATE jobs SET blocked = ?2, progress_message = ?3 WHERE id = ?1 AND state = 'queued'",
};

_Static_assert((int)ST_COUNT <= (int)STORE_ST_USERS_BASE, "the jobs' statements fit the cache");

/* The cached, reset statement; NULL on error. */
static sqlite3_stmt *stmt(store_conn *c, stmt_id id) {
  return store_stmt(c, (int)id, stmt_sql[id]);
}

static int ended(int rc, int64_t id) {
  changed(rc, id);
  store_job_observer fn = atomic_load(&observer);
  store_conn *c = rc >= 0 && id > 0 && fn ? store_conn_get() : NULL;
  sqlite3_stmt *s = c ? stmt(c, ST_DEPENDENTS) : NULL;
  if (!s || sqlite3_bind_int64(s, 1, id)) return rc;
  /* Collected first: the observer reads each row back on this connection. */
  int64_t *ids = NULL;
  size_t n = 0, cap = 0;
  while (sqlite3_step(s) == SQLITE_ROW) {
    if (n == cap) {
      int64_t *more = realloc(ids, (cap = cap ? 2 * cap : 16) * sizeof *ids);
      if (!more) break; /* the page's next reload shows the rest */
      ids = more;
    }
    ids[n++] = sqlite3_column_int64(s, 0);
  }
  sqlite3_reset(s);
  for (size_t i = 0; i < n; i++) fn(ids[i]);
  free(ids);
  return rc;
}


/* Binds return an SQLite code (SQLITE_OK is 0), so a statement's binds
** chain with ||, which stops at the first failure: SQLITE_RANGE,
** SQLITE_TOOBIG past the connection's length limit, or SQLITE_NOMEM of a
** SQLITE_TRANSIENT copy.  A statement whose binds failed is never stepped:
** a NULL left in a column would be stored as if it were the value. */
static int bind_text_or_null(sqlite3_stmt *s, int i, const char *v) {
  return v ? sqlite3_bind_text(s, i, v, -1, SQLITE_TRANSIENT) : sqlite3_bind_null(s, i);
}

static int bind_eta(sqlite3_stmt *s, int i, int has_eta, double eta_s) {
  return has_eta ? sqlite3_bind_double(s, i, eta_s) : sqlite3_bind_null(s, i);
}

const char *job_state_name(job_state s) {
  static const char *const names[] = {"queued", "running", "succeeded",
                                      "failed", "cancelled"};
  return (s >= 0 && s < JOB_STATE_COUNT) ? names[s] : "failed";
}

int job_state_parse(const char *name) {
  for (int i = 0; i < JOB_STATE_COUNT; i++)
    if (strcmp(name, job_state_name((job_state)i)) == 0) return i;
  return -1;
}

/* ---- reading rows -------------------------------------------------- */

static char *col_dup(sqlite3_stmt *s, int i) {
  const unsigned char *t = sqlite3_column_text(s, i);
  return t ? strdup((const char *)t) : NULL;
}

static void col_copy(sqlite3_stmt *s, int i, char *out, size_t n) {
  const unsigned char *t = sqlite3_column_text(s, i);
  snprintf(out, n, "%s", t ? (const char *)t : "");
}

static int read_row(sqlite3_stmt *s, int full, job_row *r) {
  memset(r, 0, sizeof *r);
  r->id = sqlite3_column_int64(s, 0);
  col_copy(s, 1, r->kind, sizeof r->kind);
  r->name = col_dup(s, 2);
  r->priority = sqlite3_column_int(s, 3);
  int st = job_state_parse((const char *)sqlite3_column_text(s, 4));
  r->state = st < 0 ? JOB_FAILED : (job_state)st;
  r->progress_fraction = sqlite3_column_double(s, 5);
  col_copy(s, 6, r->progress_message, sizeof r->progress_message);
  r->has_eta = sqlite3_column_type(s, 7) != SQLITE_NULL;
  r->eta_s = sqlite3_column_double(s, 7);
  r->cancel_requested = sqlite3_column_int(s, 8);
  r->attempts = sqlite3_column_int(s, 9);
  r->created_at_ms = sqlite3_column_int64(s, 10);
  r->started_at_ms = sqlite3_column_int64(s, 11);
  r->finished_at_ms = sqlite3_column_int64(s, 12);
  col_copy(s, 13, r->spec_hash, sizeof r->spec_hash);
  col_copy(s, 14, r->error_code, sizeof r->error_code);
  r->error_message = col_dup(s, 15);
  col_copy(s, 16, r->error_field, sizeof r->error_field);
  r->reused_from = sqlite3_column_int64(s, 17);
  r->result_dir = col_dup(s, 18);
  col_copy(s, 19, r->result_sha256, sizeof r->result_sha256);
  r->progress_detail = col_dup(s, 20);
  r->owner_id = sqlite3_column_int64(s, 21);
  r->shared = sqlite3_column_int(s, 22);
  col_copy(s, 23, r->owner, sizeof r->owner);
  r->purge_pending = sqlite3_column_int(s, 24);
  r->purged_at_ms = sqlite3_column_int64(s, 25);
  if (full) {
    r->spec = col_dup(s, 26);
    r->params = col_dup(s, 27);
    r->after = col_dup(s, 28);
    if (!r->spec || !r->params || !r->after) return -1;
  }
  return 0;
}

void job_row_free(job_row *r) {
  if (!r) return;
  CR_FREE_ALL(r->name, r->error_message, r->result_dir, r->progress_detail,
              r->spec, r->params, r->after);
  memset(r, 0, sizeof *r);
}

/* ---- submissions --------------------------------------------------- */

static int bind_int_or_null(sqlite3_stmt *s, int i, int64_t v) {
  return v > 0 ? sqlite3_bind_int64(s, i, v) : sqlite3_bind_null(s, i);
}

/* ?1..?6, and the owner, shared flag and request id from owner_at on. */
static int bind_new_job(sqlite3_stmt *s, const store_new_job *j, int owner_at) {
  return bind_int_or_null(s, owner_at, j->owner_id) ||
         sqlite3_bind_int(s, owner_at + 1, j->shared ? 1 : 0) ||
         bind_text_or_null(s, owner_at + 2, j->request_id) ||
         sqlite3_bind_text(s, 1, j->kind, -1, SQLITE_STATIC) ||
         bind_text_or_null(s, 2, j->name) ||
         sqlite3_bind_int(s, 3, j->priority) ||
         sqlite3_bind_text(s, 4, j->spec, -1, SQLITE_STATIC) ||
         sqlite3_bind_text(s, 5, j->params, -1, SQLITE_STATIC) ||
         sqlite3_bind_text(s, 6, j->spec_hash, -1, SQLITE_STATIC);
}

/* Reads row id inside the current transaction (for the 201 answer). */
static int read_back(store_conn *c, int64_t id, job_row *row) {
  if (!row) return 0;
  sqlite3_stmt *s = stmt(c, ST_GET_FULL);
  if (!s) return -1;
  if (sqlite3_bind_int64(s, 1, id)) return store_bind_failed(c, s);
  int rc = sqlite3_step(s) == SQLITE_ROW ? read_row(s, 1, row) : -1;
  sqlite3_reset(s);
  if (rc < 0) job_row_free(row);
  return rc;
}

/* Inside the insert's transaction: 0 within the job's quota (or none), 1
** over it (*j->refusal set), -1 error. */
static int quota_check(store_conn *c, const store_new_job *j) {
  if (!j->quota || !j->refusal) return 0;
  return store_quota_check_tx(c, j->owner_id, j->quota, j->refusal);
}

/* Inside a transaction: inserts j queued; *id set. */
static int insert_queued_tx(store_conn *c, const store_new_job *j, int64_t *id) {
  sqlite3_stmt *s = stmt(c, ST_INSERT);
  if (!s) return -1;
  int rc = bind_new_job(s, j, 8) || sqlite3_bind_int64(s, 7, time_now_ms())
               ? store_bind_failed(c, s) : store_step_done(c, s);
  if (rc == 0) *id = sqlite3_last_insert_rowid(c->db);
  return rc;
}

/* Inside a transaction: 1 inserted j as a reuse of an identical succeeded
** job (*id set), 0 none to reuse (nothing written), -1 error. */
static int insert_reused_tx(store_conn *c, const store_new_job *j, int64_t *id) {
  sqlite3_stmt *find = stmt(c, ST_FIND_REUSABLE);
  sqlite3_stmt *ins = stmt(c, ST_INSERT_REUSED);
  if (!find || !ins) return -1;
  if (sqlite3_bind_text(find, 1, j->spec_hash, -1, SQLITE_STATIC) ||
      sqlite3_bind_int64(find, 2, j->reuse_any ? 0 : j->owner_id))
    return store_bind_failed(c, find);
  int rc = sqlite3_step(find);
  if (rc != SQLITE_ROW) {
    if (rc != SQLITE_DONE) store_log_db_error(c->db, "find reusable");
    sqlite3_reset(find);
    return rc == SQLITE_DONE ? 0 : -1;
  }
  int64_t from = sqlite3_column_int64(find, 0);
  char message[64];
  snprintf(message, sizeof message, "reused the result of job %lld", (long long)from);
  int bad = bind_new_job(ins, j, 12) ||
            sqlite3_bind_text(ins, 7, message, -1, SQLITE_TRANSIENT) ||
            sqlite3_bind_int64(ins, 8, time_now_ms()) ||
            sqlite3_bind_value(ins, 9, sqlite3_column_value(find, 1)) ||
            sqlite3_bind_value(ins, 10, sqlite3_column_value(find, 2)) ||
            sqlite3_bind_int64(ins, 11, from);
  sqlite3_reset(find);
  rc = bad ? store_bind_failed(c, ins) : store_step_done(c, ins);
  if (rc == 0) *id = sqlite3_last_insert_rowid(c->db);
  return rc == 0 ? 1 : -1;
}

/* One job in its own transaction: with reuse 1 reused, 0 nothing to reuse
** (nothing written); else 0 queued; 2 over a quota. */
static int insert_single(const store_new_job *j, int reuse, int64_t *id, job_row *row) {
  store_conn *c = store_conn_get();
  if (!c || store_tx_begin(c) < 0) return -1;
  int over = quota_check(c, j);
  if (over != 0) {
    store_tx_end(c, -1); /* nothing written: the rollback is the answer */
    return over < 0 ? -1 : 2;
  }
  int got = reuse ? insert_reused_tx(c, j, id) : insert_queued_tx(c, j, id);
  int inserted = reuse ? got == 1 : got == 0;
  int rc = got < 0 ? -1 : inserted ? read_back(c, *id, row) : 0;
  if (store_tx_end(c, rc) < 0) {
    if (inserted && row) job_row_free(row);
    return -1;
  }
  return changed(got, inserted ? *id : 0);
}

int store_insert_job(const store_new_job *j, int64_t *id, job_row *row) {
  return insert_single(j, 0, id, row);
}

int store_insert_reused(const store_new_job *j, int64_t *id, job_row *row) {
  return insert_single(j, 1, id, row);
}

/* Inside the batch's transaction: job id waits for dep (an existing job or
** an element of the batch, already inserted).  *waits = 1 when that job has
** not yet succeeded; 3 with *why set when it cannot be waited for. */
static int add_dep_tx(store_conn *c, const store_new_job *j, int64_t id, const int64_t *ids,
                      const store_dep *dep, int *waits, store_batch_refusal *why) {
  int64_t after = dep->id > 0 ? dep->id : ids[dep->index];
  sqlite3_stmt *rd = stmt(c, ST_DEP_READ), *ins = stmt(c, ST_DEP_INSERT);
  if (!rd || !ins) return -1;
  if (sqlite3_bind_int64(rd, 1, after) || sqlite3_bind_int64(rd, 2, j->owner_id) ||
      sqlite3_bind_int(rd, 3, j->reuse_any))
    return store_bind_failed(c, rd);
  int rc = sqlite3_step(rd);
  why->after_id = after;
  why->state[0] = '\0';
  if (rc == SQLITE_ROW) col_copy(rd, 0, why->state, sizeof why->state);
  sqlite3_reset(rd);
  if (rc != SQLITE_ROW && rc != SQLITE_DONE) {
    store_log_db_error(c->db, "read a dependency");
    return -1;
  }
  int st = rc == SQLITE_ROW ? job_state_parse(why->state) : -1;
  if (st < 0 || st == JOB_FAILED || st == JOB_CANCELLED) return 3;
  *waits = st != JOB_SUCCEEDED;
  if (sqlite3_bind_int64(ins, 1, id) || sqlite3_bind_int64(ins, 2, after))
    return store_bind_failed(c, ins);
  return store_step_done(c, ins);
}

/* Inside the batch's transaction: job i's after[] rows and blocked count. */
static int add_deps_tx(store_conn *c, const store_new_job *js, size_t i, const int64_t *ids,
                       store_batch_refusal *why) {
  int blocked = 0;
  int64_t first_waited = 0;
  for (size_t k = 0; k < js[i].n_after; k++) {
    int waits = 0;
    int rc = add_dep_tx(c, &js[i], ids[i], ids, &js[i].after[k], &waits, why);
    if (rc != 0) {
      why->job = i;
      why->dep = k;
      return rc;
    }
    if (waits && !blocked++) first_waited = why->after_id;
  }
  if (!blocked) return 0;
  sqlite3_stmt *s = stmt(c, ST_BLOCK);
  if (!s) return -1;
  char message[80];
  snprintf(message, sizeof message, "waiting for job %lld%s", (long long)first_waited,
           blocked > 1 ? " and others" : "");
  if (sqlite3_bind_int64(s, 1, ids[i]) || sqlite3_bind_int(s, 2, blocked) ||
      sqlite3_bind_text(s, 3, message, -1, SQLITE_TRANSIENT))
    return store_bind_failed(c, s);
  return store_step_done(c, s);
}

int store_insert_batch(const store_new_job *js, size_t n, int64_t *ids, int *reused,
                       job_row *rows, store_batch_refusal *why) {
  store_conn *c = store_conn_get();
  if (!c || store_tx_begin(c) < 0) return -1;
  memset(why, 0, sizeof *why);
  int rc = 0;
  for (size_t i = 0; rc == 0 && i < n; i++) {
    int over = quota_check(c, &js[i]);
    if (over != 0) {
      why->job = i;
      rc = over < 0 ? -1 : 2;
      break;
    }
    reused[i] = js[i].reuse ? insert_reused_tx(c, &js[i], &ids[i]) : 0;
    if (reused[i] < 0) rc = -1;
    else if (reused[i] == 0) rc = insert_queued_tx(c, &js[i], &ids[i]);
  }
  for (size_t i = 0; rc == 0 && i < n; i++) rc = add_deps_tx(c, js, i, ids, why);
  size_t read = 0;
  for (; rc == 0 && rows && read < n; read++) rc = read_back(c, ids[read], &rows[read]);
  int committed = store_tx_end(c, rc == 0 ? 0 : -1) == 0;
  if (rows && (rc != 0 || !committed))
    for (size_t i = 0; i < read; i++) job_row_free(&rows[i]);
  if (rc != 0) return rc;
  for (size_t i = 0; committed && i < n; i++) changed(0, ids[i]);
  return committed ? 0 : -1;
}

/* ---- reading jobs -------------------------------------------------- */

int store_get_job(int64_t id, int full, job_row *out) {
  store_conn *c = store_conn_get();
  if (!c) return -1;
  sqlite3_stmt *s = stmt(c, full ? ST_GET_FULL : ST_GET);
  if (!s) return -1;
  if (sqlite3_bind_int64(s, 1, id)) return store_bind_failed(c, s);
  int rc = sqlite3_step(s), found = 0;
  if (rc == SQLITE_ROW) {
    found = read_row(s, full, out) == 0 ? 1 : -1;
    if (found < 0) job_row_free(out);
  } else if (rc != SQLITE_DONE) {
    store_log_db_error(c->db, "get job");
    found = -1;
  }
  sqlite3_reset(s);
  return found;
}

int store_list_jobs(const store_list_query *q, job_row **rows, size_t *n,
                    int *more) {
  *rows = NULL;
  *n = 0;
  *more = 0;
  store_conn *c = store_conn_get();
  if (!c) return -1;
  int which = ST_LIST + (q->kind ? LIST_KIND : 0) + (q->state >= 0 ? LIST_STATE : 0) +
              (q->owner_id > 0 ? LIST_OWNER : 0);
  sqlite3_stmt *s = stmt(c, (stmt_id)which);
  if (!s) return -1;
  if (sqlite3_bind_int64(s, 1, q->before_id > 0 ? q->before_id : INT64_MAX) ||
      sqlite3_bind_int(s, 2, q->limit + 1) ||
      (q->state >= 0 && sqlite3_bind_text(s, 3, job_state_name((job_state)q->state),
                                          -1, SQLITE_STATIC)) ||
      (q->kind && sqlite3_bind_text(s, 4, q->kind, -1, SQLITE_STATIC)) ||
      (q->owner_id > 0 && sqlite3_bind_int64(s, 5, q->owner_id)) ||
      bind_text_or_null(s, 6, q->name_prefix) ||
      sqlite3_bind_int64(s, 7, q->created_after_ms) ||
      sqlite3_bind_int64(s, 8, q->created_before_ms > 0 ? q->created_before_ms : INT64_MAX))
    return store_bind_failed(c, s);
  job_row *out = calloc((size_t)q->limit + 1, sizeof *out);
  if (!out) return -1;
  size_t k = 0;
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    if (k == (size_t)q->limit) { *more = 1; break; }
    if (read_row(s, 0, &out[k]) < 0) { rc = SQLITE_NOMEM; break; }
    k++;
  }
  sqlite3_reset(s);
  if (rc != SQLITE_ROW && rc != SQLITE_DONE) {
    store_log_db_error(c->db, "list jobs");
    for (size_t i = 0; i < k; i++) job_row_free(&out[i]);
    free(out);
    return -1;
  }
  *rows = out;
  *n = k;
  return 0;
}

/* ---- state transitions --------------------------------------------- */

int store_cancel(int64_t id, cancel_outcome *outcome) {
  store_conn *c = store_conn_get();
  if (!c) return -1;
  sqlite3_stmt *rd = stmt(c, ST_CANCEL_READ);
  sqlite3_stmt *q = stmt(c, ST_CANCEL_QUEUED);
  sqlite3_stmt *r = stmt(c, ST_CANCEL_RUNNING);
  *outcome = CANCEL_NOT_FOUND;
  if (!rd || !q || !r || store_tx_begin(c) < 0) return -1;
  if (sqlite3_bind_int64(rd, 1, id)) return store_tx_end(c, store_bind_failed(c, rd));
  int rc = sqlite3_step(rd), ok = 0;
  if (rc == SQLITE_ROW) {
    int st = job_state_parse((const char *)sqlite3_column_text(rd, 0));
    if (st == JOB_QUEUED) {
      ok = sqlite3_bind_int64(q, 1, id) || sqlite3_bind_int64(q, 2, time_now_ms())
               ? store_bind_failed(c, q) : store_step_done(c, q);
      *outcome = CANCEL_DONE;
    } else if (st == JOB_RUNNING) {
      ok = sqlite3_bind_int64(r, 1, id) ? store_bind_failed(c, r) : store_step_done(c, r);
      *outcome = CANCEL_REQUESTED;
    } else {
      *outcome = CANCEL_CONFLICT;
    }
  } else if (rc != SQLITE_DONE) {
    store_log_db_error(c->db, "cancel");
    ok = -1;
  }
  sqlite3_reset(rd);
  ok = store_tx_end(c, ok);
  if (*outcome == CANCEL_DONE) return ended(ok, id);
  return changed(ok, *outcome == CANCEL_REQUESTED ? id : 0);
}

/* The job fair share starts next (*id 0: none) and its owner's slots. */
static int claim_pick(store_conn *c, int cap, int64_t *id, int *owner_slots) {
  sqlite3_stmt *s = stmt(c, ST_CLAIM_PICK);
  if (!s) return -1;
  if (sqlite3_bind_int(s, 1, cap > 0 ? cap : 0)) return store_bind_failed(c, s);
  int rc = sqlite3_step(s);
  *id = rc == SQLITE_ROW ? sqlite3_column_int64(s, 0) : 0;
  *owner_slots = rc == SQLITE_ROW ? sqlite3_column_int(s, 1) : 0;
  sqlite3_reset(s);
  if (rc == SQLITE_ROW || rc == SQLITE_DONE) return 0;
  store_log_db_error(c->db, "claim: pick");
  return -1;
}

/* Marks job id running; 1 with *out filled, 0 if it was not queued. */
static int claim_take(store_conn *c, int64_t id, job_claim *out) {
  sqlite3_stmt *s = stmt(c, ST_CLAIM);
  if (!s) return -1;
  if (sqlite3_bind_int64(s, 1, time_now_ms()) || sqlite3_bind_int64(s, 2, id))
    return store_bind_failed(c, s);
  int rc = sqlite3_step(s), claimed = 0;
  if (rc == SQLITE_ROW) {
    out->id = sqlite3_column_int64(s, 0);
    col_copy(s, 1, out->kind, sizeof out->kind);
    out->params = col_dup(s, 2);
    out->attempts = sqlite3_column_int(s, 3);
    col_copy(s, 4, out->request_id, sizeof out->request_id);
    claimed = out->params ? 1 : -1;
    rc = sqlite3_step(s); /* runs the statement to completion */
  }
  sqlite3_reset(s);
  if (rc != SQLITE_DONE) {
    store_log_db_error(c->db, "claim");
    claimed = -1;
  }
  return claimed;
}

int store_claim_next(int user_slot_cap, job_claim *out) {
  memset(out, 0, sizeof *out);
  store_conn *c = store_conn_get();
  if (!c || store_tx_begin(c) < 0) return -1;
  int64_t id = 0;
  int claimed = claim_pick(c, user_slot_cap, &id, &out->owner_slots);
  if (claimed == 0 && id > 0) claimed = claim_take(c, id, out);
  if (store_tx_end(c, claimed < 0 ? -1 : 0) < 0 || claimed < 0) {
    free(out->params);
    out->params = NULL;
    return -1;
  }
  return changed(claimed, claimed == 1 ? out->id : 0);
}

int store_job_slots(int64_t id, int slots) {
  store_conn *c = store_conn_get();
  if (!c) return -1;
  sqlite3_stmt *s = stmt(c, ST_SLOTS);
  if (!s || store_tx_begin(c) < 0) return -1;
  int bad = sqlite3_bind_int64(s, 1, id) || sqlite3_bind_int(s, 2, slots);
  return store_tx_end(c, bad ? store_bind_failed(c, s) : store_step_done(c, s));
}

/* ST_PROGRESS, or ST_PROGRESS_DETAIL which also sets progress_detail. */
static int progress_update(stmt_id which, int64_t id, double fraction, const char *message,
                           int has_eta, double eta_s, const char *detail) {
  store_conn *c = store_conn_get();
  if (!c) return -1;
  sqlite3_stmt *s = stmt(c, which);
  if (!s || store_tx_begin(c) < 0) return -1;
  int bad = sqlite3_bind_int64(s, 1, id) || sqlite3_bind_double(s, 2, fraction) ||
            sqlite3_bind_text(s, 3, message ? message : "", -1, SQLITE_TRANSIENT) ||
            bind_eta(s, 4, has_eta, eta_s) ||
            (which == ST_PROGRESS_DETAIL && bind_text_or_null(s, 5, detail));
  int rc = store_tx_end(c, bad ? store_bind_failed(c, s) : store_step_done(c, s));
  return changed(rc, id);
}

int store_progress(int64_t id, double fraction, const char *message,
                   int has_eta, double eta_s) {
  return progress_update(ST_PROGRESS, id, fraction, message, has_eta, eta_s, NULL);
}

int store_progress_detail(int64_t id, double fraction, const char *message,
                          int has_eta, double eta_s, const char *detail) {
  return progress_update(ST_PROGRESS_DETAIL, id, fraction, message, has_eta, eta_s, detail);
}

/* The rows that go with a result, inside the transaction of its state. */
static int insert_extras(store_conn *c, int64_t id, const store_success *x) {
  if (!x) return 0;
  int rc = store_summary_insert_tx(c, id, x->summary);
  for (size_t i = 0; rc == 0 && i < x->n_rowsets; i++)
    rc = store_rowset_insert_tx(c, id, &x->rowsets[i]);
  if (rc == 0 && x->packing) rc = store_packing_insert_tx(c, x->packing);
  return rc;
}

/* ST_SUCCEEDED or ST_CANCELLED_PARTIAL with the result and its rows. */
static int finish_with_result(stmt_id which, int64_t id, const char *result_dir,
                              const char *sha256, const store_success *x) {
  store_conn *c = store_conn_get();
  if (!c) return -1;
  sqlite3_stmt *s = stmt(c, which);
  if (!s || store_tx_begin(c) < 0) return -1;
  int bad = sqlite3_bind_int64(s, 1, id) || sqlite3_bind_int64(s, 2, time_now_ms()) ||
            sqlite3_bind_text(s, 3, result_dir, -1, SQLITE_STATIC) ||
            sqlite3_bind_text(s, 4, sha256, -1, SQLITE_STATIC) ||
            sqlite3_bind_int64(s, 5, x ? x->result_bytes : 0);
  int rc = bad ? store_bind_failed(c, s) : store_step_done(c, s);
  if (rc == 0 && sqlite3_changes(c->db) == 1) rc = insert_extras(c, id, x);
  return ended(store_tx_end(c, rc), id);
}

int store_finish_succeeded(int64_t id, const char *result_dir,
                           const char *sha256, const store_summary *summary) {
  store_success x = {summary, NULL, 0, NULL, 0};
  return finish_with_result(ST_SUCCEEDED, id, result_dir, sha256, &x);
}

int store_finish_succeeded_ex(int64_t id, const char *result_dir,
                              const char *sha256, const store_success *x) {
  return finish_with_result(ST_SUCCEEDED, id, result_dir, sha256, x);
}

int store_finish_cancelled_partial(int64_t id, const char *result_dir,
                                   const char *sha256, const store_success *x) {
  return finish_with_result(ST_CANCELLED_PARTIAL, id, result_dir, sha256, x);
}

int store_finish_failed(int64_t id, const cr_error *err) {
  store_conn *c = store_conn_get();
  if (!c) return -1;
  sqlite3_stmt *s = stmt(c, ST_FAILED);
  if (!s || store_tx_begin(c) < 0) return -1;
  int bad = sqlite3_bind_int64(s, 1, id) || sqlite3_bind_int64(s, 2, time_now_ms()) ||
            sqlite3_bind_text(s, 3, cr_code_name(err->code), -1, SQLITE_STATIC) ||
            sqlite3_bind_text(s, 4, err->message[0] ? err->message : cr_code_name(err->code),
                              -1, SQLITE_STATIC) ||
            bind_text_or_null(s, 5, err->field[0] ? err->field : NULL);
  return ended(store_tx_end(c, bad ? store_bind_failed(c, s) : store_step_done(c, s)), id);
}

static int simple_update(stmt_id which, int64_t id) {
  store_conn *c = store_conn_get();
  if (!c) return -1;
  sqlite3_stmt *s = stmt(c, which);
  if (!s || store_tx_begin(c) < 0) return -1;
  int bad = sqlite3_bind_int64(s, 1, id) || sqlite3_bind_int64(s, 2, time_now_ms());
  return ended(store_tx_end(c, bad ? store_bind_failed(c, s) : store_step_done(c, s)), id);
}

int store_finish_cancelled(int64_t id) { return simple_update(ST_CANCELLED, id); }
int store_requeue_interrupted(int64_t id) { return simple_update(ST_REQUEUE, id); }

int store_recover_running(int max_attempts, store_clean_fn clean, void *user) {
  store_conn *c = store_conn_get();
  if (!c) return -1;
  sqlite3_stmt *ids = stmt(c, ST_RUNNING_IDS);
  if (!ids) return -1;
  int64_t *list = NULL;
  size_t n = 0, cap = 0;
  int rc;
  while ((rc = sqlite3_step(ids)) == SQLITE_ROW) {
    if (n == cap) {
      cap = cap ? 2 * cap : 16;
      int64_t *p = realloc(list, cap * sizeof *p);
      if (!p) { rc = SQLITE_NOMEM; break; }
      list = p;
    }
    list[n++] = sqlite3_column_int64(ids, 0);
  }
  sqlite3_reset(ids);
  if (rc != SQLITE_DONE) {
    store_log_db_error(c->db, "recover: list running jobs");
    free(list);
    return -1;
  }
  int recovered = 0;
  for (size_t i = 0; i < n; i++) {
    if (clean) clean(list[i], user);
    sqlite3_stmt *s = stmt(c, ST_RECOVER);
    if (!s || store_tx_begin(c) < 0) { recovered = -1; break; }
    int bad = sqlite3_bind_int64(s, 1, list[i]) ||
              sqlite3_bind_int64(s, 2, time_now_ms()) ||
              sqlite3_bind_int(s, 3, max_attempts);
    if (ended(store_tx_end(c, bad ? store_bind_failed(c, s) : store_step_done(c, s)), list[i]) < 0) { recovered = -1; break; }
    recovered++;
  }
  free(list);
  return recovered;
}

int store_count_by_state(int64_t counts[JOB_STATE_COUNT]) {
  memset(counts, 0, sizeof(int64_t) * JOB_STATE_COUNT);
  store_conn *c = store_conn_get();
  if (!c) return -1;
  sqlite3_stmt *s = stmt(c, ST_COUNTS);
  if (!s) return -1;
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    int st = job_state_parse((const char *)sqlite3_column_text(s, 0));
    if (st >= 0) counts[st] = sqlite3_column_int64(s, 1);
  }
  sqlite3_reset(s);
  if (rc != SQLITE_DONE) { store_log_db_error(c->db, "count"); return -1; }
  return 0;
}

int store_queue_depth(int64_t *depth) {
  store_conn *c = store_conn_get();
  if (!c) return -1;
  sqlite3_stmt *s = stmt(c, ST_QUEUE_DEPTH);
  if (!s) return -1;
  int rc = sqlite3_step(s);
  *depth = rc == SQLITE_ROW ? sqlite3_column_int64(s, 0) : 0;
  sqlite3_reset(s);
  if (rc != SQLITE_ROW) { store_log_db_error(c->db, "queue depth"); return -1; }
  return 0;
}

int store_queue_position(int64_t id, int64_t *position) {
  store_conn *c = store_conn_get();
  if (!c) return -1;
  sqlite3_stmt *s = stmt(c, ST_QUEUE_POSITION);
  if (!s) return -1;
  if (sqlite3_bind_int64(s, 1, id)) return store_bind_failed(c, s);
  int rc = sqlite3_step(s);
  *position = rc == SQLITE_ROW ? sqlite3_column_int64(s, 0) : 0;
  sqlite3_reset(s);
  if (rc != SQLITE_ROW && rc != SQLITE_DONE) {
    store_log_db_error(c->db, "queue position");
    return -1;
  }
  return 0;
}
