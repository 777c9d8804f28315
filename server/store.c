/*
** store: SQLite job queue (see store.h; tables in docs/daemon.md).
*/
#include "store.h"

#include <pthread.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "log.h"
#include "store_internal.h"
#include "store_schema.h"
#include "timeutil.h"

#define BUSY_TIMEOUT_MS 10000

/* Columns every job read returns, in read_row's order; FULL adds the rest. */
#define JOB_COLS                                                             \
  "id, kind, name, priority, state, progress_fraction, progress_message, "  \
  "eta_s, cancel_requested, attempts, created_at, started_at, finished_at, " \
  "spec_hash, error_code, error_message, error_field, reused_from, "        \
  "result_dir, result_sha256, progress_detail"
#define JOB_COLS_FULL JOB_COLS ", spec, params"

typedef enum {
  ST_BEGIN, ST_COMMIT, ST_ROLLBACK,
  ST_INSERT, ST_FIND_REUSABLE, ST_INSERT_REUSED,
  ST_GET, ST_GET_FULL,
  ST_LIST, ST_LIST_STATE, ST_LIST_KIND, ST_LIST_KIND_STATE,
  ST_CANCEL_READ, ST_CANCEL_QUEUED, ST_CANCEL_RUNNING,
  ST_CLAIM, ST_PROGRESS, ST_PROGRESS_DETAIL,
  ST_SUCCEEDED, ST_FAILED, ST_CANCELLED, ST_CANCELLED_PARTIAL, ST_REQUEUE,
  ST_RUNNING_IDS, ST_RECOVER,
  ST_COUNTS, ST_QUEUE_DEPTH,
  ST_COUNT
} stmt_id;

static const char *const stmt_sql[ST_COUNT] = {
    [ST_BEGIN] = "BEGIN IMMEDIATE",
    [ST_COMMIT] = "COMMIT",
    [ST_ROLLBACK] = "ROLLBACK",
    [ST_INSERT] =
        "INSERT INTO jobs (kind, name, priority, state, spec, params, "
        "spec_hash, progress_message, created_at) "
        "VALUES (?1, ?2, ?3, 'queued', ?4, ?5, ?6, 'queued', ?7)",
    [ST_FIND_REUSABLE] =
        "SELECT id, result_dir, result_sha256 FROM jobs "
        "WHERE spec_hash = ?1 AND state = 'succeeded' AND reused_from IS NULL "
        "ORDER BY id LIMIT 1",
    [ST_INSERT_REUSED] =
        "INSERT INTO jobs (kind, name, priority, state, spec, params, "
        "spec_hash, progress_fraction, progress_message, eta_s, created_at, "
        "started_at, finished_at, result_dir, result_sha256, reused_from) "
        "VALUES (?1, ?2, ?3, 'succeeded', ?4, ?5, ?6, 1, ?7, 0, ?8, ?8, ?8, "
        "?9, ?10, ?11)",
    [ST_GET] = "SELECT " JOB_COLS " FROM jobs WHERE id = ?1",
    [ST_GET_FULL] = "SELECT " JOB_COLS_FULL " FROM jobs WHERE id = ?1",
    [ST_LIST] = "SELECT " JOB_COLS " FROM jobs WHERE id < ?1 "
                "ORDER BY id DESC LIMIT ?2",
    [ST_LIST_STATE] = "SELECT " JOB_COLS " FROM jobs WHERE state = ?3 AND "
                      "id < ?1 ORDER BY id DESC LIMIT ?2",
    [ST_LIST_KIND] = "SELECT " JOB_COLS " FROM jobs WHERE kind = ?4 AND "
                     "id < ?1 ORDER BY id DESC LIMIT ?2",
    [ST_LIST_KIND_STATE] = "SELECT " JOB_COLS " FROM jobs WHERE kind = ?4 "
                           "AND state = ?3 AND id < ?1 ORDER BY id DESC "
                           "LIMIT ?2",
    [ST_CANCEL_READ] = "SELECT state FROM jobs WHERE id = ?1",
    [ST_CANCEL_QUEUED] =
        "UPDATE jobs SET state = 'cancelled', finished_at = ?2, "
        "cancel_requested = 1, progress_message = 'cancelled', eta_s = NULL "
        "WHERE id = ?1 AND state = 'queued'",
    [ST_CANCEL_RUNNING] =
        "UPDATE jobs SET cancel_requested = 1, progress_message = "
        "'cancelling' WHERE id = ?1 AND state = 'running'",
    [ST_CLAIM] =
        "UPDATE jobs SET state = 'running', started_at = ?1, finished_at = "
        "NULL, attempts = attempts + 1, progress_fraction = 0, "
        "progress_message = 'starting', eta_s = NULL, progress_detail = NULL "
        "WHERE id = (SELECT id FROM jobs WHERE state = 'queued' "
        "ORDER BY priority DESC, id LIMIT 1) "
        "RETURNING id, kind, params, attempts",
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
        "result_dir = ?3, result_sha256 = ?4 WHERE id = ?1 AND state = "
        "'running'",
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
        "result_dir = ?3, result_sha256 = ?4 WHERE id = ?1 AND state = "
        "'running'",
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
};

typedef struct conn {
  sqlite3 *db;
  sqlite3_stmt *st[ST_COUNT];
} conn;

static char db_path_g[1100];
static int sync_full_g;
static pthread_key_t conn_key;
static pthread_once_t key_once = PTHREAD_ONCE_INIT;
static int opened;

static void conn_free(void *p) {
  conn *c = p;
  if (!c) return;
  for (int i = 0; i < ST_COUNT; i++) sqlite3_finalize(c->st[i]);
  sqlite3_close(c->db);
  free(c);
}

static void make_key(void) { pthread_key_create(&conn_key, conn_free); }

static void log_db_error(sqlite3 *db, const char *what) {
  log_error(0, "store: %s: %s", what, db ? sqlite3_errmsg(db) : "no database");
}

static int exec(sqlite3 *db, const char *sql) {
  char *msg = NULL;
  if (sqlite3_exec(db, sql, NULL, NULL, &msg) != SQLITE_OK) {
    log_error(0, "store: %s: %s", sql, msg ? msg : "?");
    sqlite3_free(msg);
    return -1;
  }
  return 0;
}

static sqlite3 *open_db(void) {
  sqlite3 *db = NULL;
  int rc = sqlite3_open_v2(db_path_g, &db,
                           SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE |
                               SQLITE_OPEN_NOMUTEX,
                           NULL);
  if (rc != SQLITE_OK) {
    log_db_error(db, "open");
    sqlite3_close(db);
    return NULL;
  }
  sqlite3_busy_timeout(db, BUSY_TIMEOUT_MS);
  if (exec(db, "PRAGMA foreign_keys = ON") < 0 ||
      exec(db, sync_full_g ? "PRAGMA synchronous = FULL"
                           : "PRAGMA synchronous = NORMAL") < 0) {
    sqlite3_close(db);
    return NULL;
  }
  return db;
}

static conn *get_conn(void) {
  if (!opened) return NULL;
  conn *c = pthread_getspecific(conn_key);
  if (c) return c;
  c = calloc(1, sizeof *c);
  if (!c) return NULL;
  c->db = open_db();
  if (!c->db) { free(c); return NULL; }
  pthread_setspecific(conn_key, c);
  return c;
}

/* The cached, reset statement; NULL on error. */
static sqlite3_stmt *stmt(conn *c, stmt_id id) {
  if (!c->st[id] &&
      sqlite3_prepare_v3(c->db, stmt_sql[id], -1, SQLITE_PREPARE_PERSISTENT,
                         &c->st[id], NULL) != SQLITE_OK) {
    log_db_error(c->db, stmt_sql[id]);
    return NULL;
  }
  sqlite3_reset(c->st[id]);
  sqlite3_clear_bindings(c->st[id]);
  return c->st[id];
}

/* Runs a statement with no result rows; SQLITE_DONE -> 0. */
static int step_done(conn *c, sqlite3_stmt *s) {
  int rc = sqlite3_step(s);
  sqlite3_reset(s);
  if (rc == SQLITE_DONE) return 0;
  log_db_error(c->db, sqlite3_sql(s));
  return -1;
}

/* Writers of this process queue on a mutex instead of on SQLite's write
** lock: SQLite's busy handler sleeps (1, 2, 5, ... ms) when it finds the lock
** taken, which would put milliseconds on every contended submission.  The
** busy timeout still covers writers outside the process (a sqlite3 shell). */
static pthread_mutex_t write_mutex = PTHREAD_MUTEX_INITIALIZER;

static int tx(conn *c, stmt_id id) {
  sqlite3_stmt *s = stmt(c, id);
  return s ? step_done(c, s) : -1;
}

/* BEGIN IMMEDIATE under the write mutex; on failure the mutex is released. */
static int tx_begin(conn *c) {
  pthread_mutex_lock(&write_mutex);
  if (tx(c, ST_BEGIN) == 0) return 0;
  pthread_mutex_unlock(&write_mutex);
  return -1;
}

/* COMMIT (ok == 0) or ROLLBACK, then releases the write mutex. */
static int tx_end(conn *c, int ok) {
  int rc = -1;
  if (ok == 0) rc = tx(c, ST_COMMIT);
  if (rc < 0 && sqlite3_get_autocommit(c->db) == 0) tx(c, ST_ROLLBACK);
  pthread_mutex_unlock(&write_mutex);
  return rc;
}

sqlite3 *store_thread_db(void) {
  conn *c = get_conn();
  return c ? c->db : NULL;
}

/* The connection of db is the calling thread's (store_thread_db). */
int store_write_begin(sqlite3 *db) {
  conn *c = get_conn();
  return c && c->db == db ? tx_begin(c) : -1;
}

int store_write_end(sqlite3 *db, int ok) {
  conn *c = get_conn();
  if (!c || c->db != db) return -1;
  return tx_end(c, ok);
}

void store_log_db_error(sqlite3 *db, const char *what) { log_db_error(db, what); }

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

/* Logs the failed bind of s; -1, for the caller's error path. */
static int bind_failed(conn *c, sqlite3_stmt *s) {
  log_error(0, "store: bind %s: %s", sqlite3_sql(s), sqlite3_errmsg(c->db));
  return -1;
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

/* ---- opening and migrations ---------------------------------------- */

static int user_version(sqlite3 *db) {
  sqlite3_stmt *s;
  int v = -1;
  if (sqlite3_prepare_v2(db, "PRAGMA user_version", -1, &s, NULL) != SQLITE_OK)
    return -1;
  if (sqlite3_step(s) == SQLITE_ROW) v = sqlite3_column_int(s, 0);
  sqlite3_finalize(s);
  return v;
}

static int migrate(sqlite3 *db, int max_version, char *err, size_t errlen) {
  int have = user_version(db);
  int latest = store_migrations[store_migrations_count - 1].version;
  if (have < 0) {
    snprintf(err, errlen, "cannot read the schema version: %s", sqlite3_errmsg(db));
    return -1;
  }
  if (have > latest) {
    snprintf(err, errlen,
             "the database has schema version %d, newer than this creepd "
             "knows (%d); use a newer creepd",
             have, latest);
    return -1;
  }
  for (int i = 0; i < store_migrations_count; i++) {
    const store_migration *m = &store_migrations[i];
    if (m->version <= have || (max_version > 0 && m->version > max_version))
      continue;
    char pragma[64];
    snprintf(pragma, sizeof pragma, "PRAGMA user_version = %d", m->version);
    if (exec(db, "BEGIN IMMEDIATE") < 0 || exec(db, m->sql) < 0 ||
        exec(db, pragma) < 0 || exec(db, "COMMIT") < 0) {
      exec(db, "ROLLBACK");
      snprintf(err, errlen, "migration %d (%s) failed: %s", m->version,
               m->description, sqlite3_errmsg(db));
      return -1;
    }
    log_info(0, "store: applied migration %d: %s", m->version, m->description);
  }
  return 0;
}

int store_open(const char *db_path, int sync_full, int max_version, char *err,
               size_t errlen) {
  pthread_once(&key_once, make_key);
  if (snprintf(db_path_g, sizeof db_path_g, "%s", db_path) >= (int)sizeof db_path_g) {
    snprintf(err, errlen, "database path too long");
    return -1;
  }
  sync_full_g = sync_full;
  sqlite3 *db = open_db();
  if (!db) {
    snprintf(err, errlen, "cannot open %s", db_path);
    return -1;
  }
  char *mode = NULL;
  sqlite3_stmt *s;
  if (sqlite3_prepare_v2(db, "PRAGMA journal_mode = WAL", -1, &s, NULL) == SQLITE_OK) {
    if (sqlite3_step(s) == SQLITE_ROW)
      mode = strdup((const char *)sqlite3_column_text(s, 0));
    sqlite3_finalize(s);
  }
  int wal = mode && strcmp(mode, "wal") == 0;
  free(mode);
  if (!wal) {
    snprintf(err, errlen, "cannot switch %s to WAL mode: %s", db_path, sqlite3_errmsg(db));
    sqlite3_close(db);
    return -1;
  }
  int rc = migrate(db, max_version, err, errlen);
  if (rc == 0) rc = store_kinds_migrate(db, err, errlen);
  sqlite3_close(db);
  if (rc == 0) opened = 1;
  return rc;
}

void store_thread_done(void) {
  if (!opened) return;
  conn *c = pthread_getspecific(conn_key);
  if (!c) return;
  pthread_setspecific(conn_key, NULL);
  conn_free(c);
}

void store_close(void) {
  store_thread_done();
  opened = 0;
}

int store_schema_version(void) {
  conn *c = get_conn();
  return c ? user_version(c->db) : -1;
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
  if (full) {
    r->spec = col_dup(s, 21);
    r->params = col_dup(s, 22);
    if (!r->spec || !r->params) return -1;
  }
  return 0;
}

void job_row_free(job_row *r) {
  if (!r) return;
  free(r->name);
  free(r->error_message);
  free(r->result_dir);
  free(r->progress_detail);
  free(r->spec);
  free(r->params);
  memset(r, 0, sizeof *r);
}

/* ---- submissions --------------------------------------------------- */

static int bind_new_job(sqlite3_stmt *s, const store_new_job *j) {
  return sqlite3_bind_text(s, 1, j->kind, -1, SQLITE_STATIC) ||
         bind_text_or_null(s, 2, j->name) ||
         sqlite3_bind_int(s, 3, j->priority) ||
         sqlite3_bind_text(s, 4, j->spec, -1, SQLITE_STATIC) ||
         sqlite3_bind_text(s, 5, j->params, -1, SQLITE_STATIC) ||
         sqlite3_bind_text(s, 6, j->spec_hash, -1, SQLITE_STATIC);
}

/* Reads row id inside the current transaction (for the 201 answer). */
static int read_back(conn *c, int64_t id, job_row *row) {
  if (!row) return 0;
  sqlite3_stmt *s = stmt(c, ST_GET_FULL);
  if (!s) return -1;
  if (sqlite3_bind_int64(s, 1, id)) return bind_failed(c, s);
  int rc = sqlite3_step(s) == SQLITE_ROW ? read_row(s, 1, row) : -1;
  sqlite3_reset(s);
  if (rc < 0) job_row_free(row);
  return rc;
}

int store_insert_job(const store_new_job *j, int64_t *id, job_row *row) {
  conn *c = get_conn();
  if (!c) return -1;
  sqlite3_stmt *s = stmt(c, ST_INSERT);
  if (!s || tx_begin(c) < 0) return -1;
  int rc = bind_new_job(s, j) || sqlite3_bind_int64(s, 7, time_now_ms())
               ? bind_failed(c, s) : step_done(c, s);
  if (rc == 0) *id = sqlite3_last_insert_rowid(c->db);
  if (rc == 0) rc = read_back(c, *id, row);
  rc = tx_end(c, rc);
  if (rc < 0 && row) job_row_free(row);
  return rc;
}

int store_insert_reused(const store_new_job *j, int64_t *id, job_row *row) {
  conn *c = get_conn();
  if (!c) return -1;
  sqlite3_stmt *find = stmt(c, ST_FIND_REUSABLE);
  sqlite3_stmt *ins = stmt(c, ST_INSERT_REUSED);
  if (!find || !ins || tx_begin(c) < 0) return -1;
  if (sqlite3_bind_text(find, 1, j->spec_hash, -1, SQLITE_STATIC)) {
    bind_failed(c, find);
    tx_end(c, -1);
    return -1;
  }
  int rc = sqlite3_step(find);
  if (rc != SQLITE_ROW) {
    if (rc != SQLITE_DONE) log_db_error(c->db, "find reusable");
    sqlite3_reset(find);
    tx_end(c, rc == SQLITE_DONE ? 0 : -1);
    return rc == SQLITE_DONE ? 0 : -1;
  }
  int64_t from = sqlite3_column_int64(find, 0);
  char message[64];
  snprintf(message, sizeof message, "reused the result of job %lld", (long long)from);
  int bad = bind_new_job(ins, j) ||
            sqlite3_bind_text(ins, 7, message, -1, SQLITE_TRANSIENT) ||
            sqlite3_bind_int64(ins, 8, time_now_ms()) ||
            sqlite3_bind_value(ins, 9, sqlite3_column_value(find, 1)) ||
            sqlite3_bind_value(ins, 10, sqlite3_column_value(find, 2)) ||
            sqlite3_bind_int64(ins, 11, from);
  sqlite3_reset(find);
  rc = bad ? bind_failed(c, ins) : step_done(c, ins);
  if (rc == 0) *id = sqlite3_last_insert_rowid(c->db);
  if (rc == 0) rc = read_back(c, *id, row);
  if (tx_end(c, rc) < 0) {
    if (row) job_row_free(row);
    return -1;
  }
  return 1;
}

/* ---- reading jobs -------------------------------------------------- */

int store_get_job(int64_t id, int full, job_row *out) {
  conn *c = get_conn();
  if (!c) return -1;
  sqlite3_stmt *s = stmt(c, full ? ST_GET_FULL : ST_GET);
  if (!s) return -1;
  if (sqlite3_bind_int64(s, 1, id)) return bind_failed(c, s);
  int rc = sqlite3_step(s), found = 0;
  if (rc == SQLITE_ROW) {
    found = read_row(s, full, out) == 0 ? 1 : -1;
    if (found < 0) job_row_free(out);
  } else if (rc != SQLITE_DONE) {
    log_db_error(c->db, "get job");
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
  conn *c = get_conn();
  if (!c) return -1;
  stmt_id which = q->kind ? (q->state >= 0 ? ST_LIST_KIND_STATE : ST_LIST_KIND)
                          : (q->state >= 0 ? ST_LIST_STATE : ST_LIST);
  sqlite3_stmt *s = stmt(c, which);
  if (!s) return -1;
  if (sqlite3_bind_int64(s, 1, q->before_id > 0 ? q->before_id : INT64_MAX) ||
      sqlite3_bind_int(s, 2, q->limit + 1) ||
      (q->state >= 0 && sqlite3_bind_text(s, 3, job_state_name((job_state)q->state),
                                          -1, SQLITE_STATIC)) ||
      (q->kind && sqlite3_bind_text(s, 4, q->kind, -1, SQLITE_STATIC)))
    return bind_failed(c, s);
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
    log_db_error(c->db, "list jobs");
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
  conn *c = get_conn();
  if (!c) return -1;
  sqlite3_stmt *rd = stmt(c, ST_CANCEL_READ);
  sqlite3_stmt *q = stmt(c, ST_CANCEL_QUEUED);
  sqlite3_stmt *r = stmt(c, ST_CANCEL_RUNNING);
  *outcome = CANCEL_NOT_FOUND;
  if (!rd || !q || !r || tx_begin(c) < 0) return -1;
  if (sqlite3_bind_int64(rd, 1, id)) return tx_end(c, bind_failed(c, rd));
  int rc = sqlite3_step(rd), ok = 0;
  if (rc == SQLITE_ROW) {
    int st = job_state_parse((const char *)sqlite3_column_text(rd, 0));
    if (st == JOB_QUEUED) {
      ok = sqlite3_bind_int64(q, 1, id) || sqlite3_bind_int64(q, 2, time_now_ms())
               ? bind_failed(c, q) : step_done(c, q);
      *outcome = CANCEL_DONE;
    } else if (st == JOB_RUNNING) {
      ok = sqlite3_bind_int64(r, 1, id) ? bind_failed(c, r) : step_done(c, r);
      *outcome = CANCEL_REQUESTED;
    } else {
      *outcome = CANCEL_CONFLICT;
    }
  } else if (rc != SQLITE_DONE) {
    log_db_error(c->db, "cancel");
    ok = -1;
  }
  sqlite3_reset(rd);
  return tx_end(c, ok);
}

int store_claim_next(job_claim *out) {
  memset(out, 0, sizeof *out);
  conn *c = get_conn();
  if (!c) return -1;
  sqlite3_stmt *s = stmt(c, ST_CLAIM);
  if (!s || tx_begin(c) < 0) return -1;
  if (sqlite3_bind_int64(s, 1, time_now_ms())) return tx_end(c, bind_failed(c, s));
  int rc = sqlite3_step(s), claimed = 0, ok = 0;
  if (rc == SQLITE_ROW) {
    out->id = sqlite3_column_int64(s, 0);
    col_copy(s, 1, out->kind, sizeof out->kind);
    out->params = col_dup(s, 2);
    out->attempts = sqlite3_column_int(s, 3);
    claimed = out->params ? 1 : 0;
    ok = out->params ? 0 : -1;
    rc = sqlite3_step(s); /* runs the statement to completion */
  }
  if (rc != SQLITE_DONE) {
    log_db_error(c->db, "claim");
    ok = -1;
  }
  sqlite3_reset(s);
  if (tx_end(c, ok) < 0) {
    free(out->params);
    out->params = NULL;
    return -1;
  }
  return claimed;
}

int store_progress(int64_t id, double fraction, const char *message,
                   int has_eta, double eta_s) {
  conn *c = get_conn();
  if (!c) return -1;
  sqlite3_stmt *s = stmt(c, ST_PROGRESS);
  if (!s || tx_begin(c) < 0) return -1;
  int bad = sqlite3_bind_int64(s, 1, id) || sqlite3_bind_double(s, 2, fraction) ||
            sqlite3_bind_text(s, 3, message ? message : "", -1, SQLITE_TRANSIENT) ||
            bind_eta(s, 4, has_eta, eta_s);
  return tx_end(c, bad ? bind_failed(c, s) : step_done(c, s));
}

int store_progress_detail(int64_t id, double fraction, const char *message,
                          int has_eta, double eta_s, const char *detail) {
  conn *c = get_conn();
  if (!c) return -1;
  sqlite3_stmt *s = stmt(c, ST_PROGRESS_DETAIL);
  if (!s || tx_begin(c) < 0) return -1;
  int bad = sqlite3_bind_int64(s, 1, id) || sqlite3_bind_double(s, 2, fraction) ||
            sqlite3_bind_text(s, 3, message ? message : "", -1, SQLITE_TRANSIENT) ||
            bind_eta(s, 4, has_eta, eta_s) || bind_text_or_null(s, 5, detail);
  return tx_end(c, bad ? bind_failed(c, s) : step_done(c, s));
}

void store_summary_clear(store_summary *s) {
  for (size_t i = 0; i < s->n; i++) json_decref(s->vals[i]);
  s->n = 0;
  s->table = NULL;
}

/* A summary value in its SQLite type (anything else, and JSON null: NULL). */
static int bind_json(sqlite3_stmt *s, int k, const json_t *v) {
  if (json_is_integer(v)) return sqlite3_bind_int64(s, k, json_integer_value(v));
  if (json_is_real(v)) return sqlite3_bind_double(s, k, json_real_value(v));
  if (json_is_boolean(v)) return sqlite3_bind_int(s, k, json_is_true(v));
  if (json_is_string(v)) return sqlite3_bind_text(s, k, json_string_value(v), -1, SQLITE_STATIC);
  return sqlite3_bind_null(s, k);
}

static int insert_summary(conn *c, int64_t id, const store_summary *sm) {
  if (!sm || !sm->table || sm->n == 0) return 0;
  char sql[4096];
  size_t used = (size_t)snprintf(sql, sizeof sql, "INSERT OR REPLACE INTO %s (job_id", sm->table);
  for (size_t i = 0; i < sm->n && used < sizeof sql; i++)
    used += (size_t)snprintf(sql + used, sizeof sql - used, ", %s", sm->cols[i]);
  if (used < sizeof sql) used += (size_t)snprintf(sql + used, sizeof sql - used, ") VALUES (?");
  for (size_t i = 0; i < sm->n && used < sizeof sql; i++)
    used += (size_t)snprintf(sql + used, sizeof sql - used, ", ?");
  if (used < sizeof sql) used += (size_t)snprintf(sql + used, sizeof sql - used, ")");
  if (used >= sizeof sql) return -1;
  sqlite3_stmt *s;
  if (sqlite3_prepare_v2(c->db, sql, -1, &s, NULL) != SQLITE_OK) {
    log_db_error(c->db, sql);
    return -1;
  }
  int rc = sqlite3_bind_int64(s, 1, id);
  for (size_t i = 0; rc == SQLITE_OK && i < sm->n; i++)
    rc = bind_json(s, (int)i + 2, sm->vals[i]);
  if (rc != SQLITE_OK) {
    bind_failed(c, s);
    sqlite3_finalize(s);
    return -1;
  }
  rc = sqlite3_step(s);
  sqlite3_finalize(s);
  if (rc != SQLITE_DONE) {
    log_db_error(c->db, "insert summary");
    return -1;
  }
  return 0;
}

/* The rows that go with a result, inside the transaction of its state. */
static int insert_extras(conn *c, int64_t id, const store_success *x) {
  if (!x) return 0;
  int rc = insert_summary(c, id, x->summary);
  for (size_t i = 0; rc == 0 && i < x->n_rowsets; i++)
    rc = store_rowset_insert_tx(c->db, id, &x->rowsets[i]);
  if (rc == 0 && x->packing) rc = store_packing_insert_tx(c->db, x->packing);
  return rc;
}

/* ST_SUCCEEDED or ST_CANCELLED_PARTIAL with the result and its rows. */
static int finish_with_result(stmt_id which, int64_t id, const char *result_dir,
                              const char *sha256, const store_success *x) {
  conn *c = get_conn();
  if (!c) return -1;
  sqlite3_stmt *s = stmt(c, which);
  if (!s || tx_begin(c) < 0) return -1;
  int bad = sqlite3_bind_int64(s, 1, id) || sqlite3_bind_int64(s, 2, time_now_ms()) ||
            sqlite3_bind_text(s, 3, result_dir, -1, SQLITE_STATIC) ||
            sqlite3_bind_text(s, 4, sha256, -1, SQLITE_STATIC);
  int rc = bad ? bind_failed(c, s) : step_done(c, s);
  if (rc == 0 && sqlite3_changes(c->db) == 1) rc = insert_extras(c, id, x);
  return tx_end(c, rc);
}

int store_finish_succeeded(int64_t id, const char *result_dir,
                           const char *sha256, const store_summary *summary) {
  store_success x = {summary, NULL, 0, NULL};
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
  conn *c = get_conn();
  if (!c) return -1;
  sqlite3_stmt *s = stmt(c, ST_FAILED);
  if (!s || tx_begin(c) < 0) return -1;
  int bad = sqlite3_bind_int64(s, 1, id) || sqlite3_bind_int64(s, 2, time_now_ms()) ||
            sqlite3_bind_text(s, 3, cr_code_name(err->code), -1, SQLITE_STATIC) ||
            sqlite3_bind_text(s, 4, err->message[0] ? err->message : cr_code_name(err->code),
                              -1, SQLITE_STATIC) ||
            bind_text_or_null(s, 5, err->field[0] ? err->field : NULL);
  return tx_end(c, bad ? bind_failed(c, s) : step_done(c, s));
}

static int simple_update(stmt_id which, int64_t id) {
  conn *c = get_conn();
  if (!c) return -1;
  sqlite3_stmt *s = stmt(c, which);
  if (!s || tx_begin(c) < 0) return -1;
  int bad = sqlite3_bind_int64(s, 1, id) || sqlite3_bind_int64(s, 2, time_now_ms());
  return tx_end(c, bad ? bind_failed(c, s) : step_done(c, s));
}

int store_finish_cancelled(int64_t id) { return simple_update(ST_CANCELLED, id); }
int store_requeue_interrupted(int64_t id) { return simple_update(ST_REQUEUE, id); }

int store_recover_running(int max_attempts, store_clean_fn clean, void *user) {
  conn *c = get_conn();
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
    log_db_error(c->db, "recover: list running jobs");
    free(list);
    return -1;
  }
  int recovered = 0;
  for (size_t i = 0; i < n; i++) {
    if (clean) clean(list[i], user);
    sqlite3_stmt *s = stmt(c, ST_RECOVER);
    if (!s || tx_begin(c) < 0) { recovered = -1; break; }
    int bad = sqlite3_bind_int64(s, 1, list[i]) ||
              sqlite3_bind_int64(s, 2, time_now_ms()) ||
              sqlite3_bind_int(s, 3, max_attempts);
    if (tx_end(c, bad ? bind_failed(c, s) : step_done(c, s)) < 0) { recovered = -1; break; }
    recovered++;
  }
  free(list);
  return recovered;
}

int store_count_by_state(int64_t counts[JOB_STATE_COUNT]) {
  memset(counts, 0, sizeof(int64_t) * JOB_STATE_COUNT);
  conn *c = get_conn();
  if (!c) return -1;
  sqlite3_stmt *s = stmt(c, ST_COUNTS);
  if (!s) return -1;
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    int st = job_state_parse((const char *)sqlite3_column_text(s, 0));
    if (st >= 0) counts[st] = sqlite3_column_int64(s, 1);
  }
  sqlite3_reset(s);
  if (rc != SQLITE_DONE) { log_db_error(c->db, "count"); return -1; }
  return 0;
}

int store_queue_depth(int64_t *depth) {
  conn *c = get_conn();
  if (!c) return -1;
  sqlite3_stmt *s = stmt(c, ST_QUEUE_DEPTH);
  if (!s) return -1;
  int rc = sqlite3_step(s);
  *depth = rc == SQLITE_ROW ? sqlite3_column_int64(s, 0) : 0;
  sqlite3_reset(s);
  if (rc != SQLITE_ROW) { log_db_error(c->db, "queue depth"); return -1; }
  return 0;
}
