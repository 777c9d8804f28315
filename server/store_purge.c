/*
** store_purge: the rows' side of a purge (see store.h, "Purges"; the
** files are server/purge.c's).  The first transaction decides (it marks
** the job purge_pending and answers whether it may go); the second removes
** the job's rows from every table that has a job_id column (the kinds'
** summary and per-item tables, a sweep's packing) and then the job's own
** row, or makes it a tombstone.  Foreign keys are checked at the commit
** (defer_foreign_keys), so the order of the deletes does not matter.
** Purges are rare: statements are prepared per call.
*/
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "log.h"
#include "store_internal.h"
#include "timeutil.h"

static sqlite3_stmt *prepare(sqlite3 *db, const char *sql) {
  sqlite3_stmt *s = NULL;
  if (sqlite3_prepare_v2(db, sql, -1, &s, NULL) != SQLITE_OK) {
    store_log_db_error(db, sql);
    return NULL;
  }
  return s;
}

/* Runs sql binding ?1 = a, ?2 = b (as far as it has them); SQLITE_ROW with
** *out the first column, SQLITE_DONE, or -1. */
static int run(sqlite3 *db, const char *sql, int64_t a, int64_t b, int64_t *out) {
  sqlite3_stmt *s = prepare(db, sql);
  if (!s) return -1;
  int np = sqlite3_bind_parameter_count(s);
  int rc = (np >= 1 && sqlite3_bind_int64(s, 1, a)) || (np >= 2 && sqlite3_bind_int64(s, 2, b))
               ? -1 : sqlite3_step(s);
  if (rc == SQLITE_ROW && out) *out = sqlite3_column_int64(s, 0);
  if (rc != SQLITE_ROW && rc != SQLITE_DONE) {
    store_log_db_error(db, sql);
    rc = -1;
  }
  sqlite3_finalize(s);
  return rc;
}

/* ---- begin --------------------------------------------------------- */

/* Inside the transaction: what may happen to job id. */
static int decide(sqlite3 *db, int64_t id, purge_mode mode, purge_outcome *out,
                  int64_t *reused_by) {
  int64_t finished = 0, tomb = 0;
  int rc = run(db, "SELECT state IN ('succeeded','failed','cancelled') FROM jobs "
                   "WHERE id = ?1 AND purge_pending = 0", id, 0, &finished);
  if (rc < 0) return -1;
  if (rc == SQLITE_DONE) return *out = PURGE_NOT_FOUND, 0;
  if (!finished) return *out = PURGE_NOT_FINISHED, 0;
  if (run(db, "SELECT purged_at IS NOT NULL FROM jobs WHERE id = ?1", id, 0, &tomb) < 0)
    return -1;
  if (tomb && mode == PURGE_TOMBSTONE) return *out = PURGE_ALREADY, 0;
  /* Tombstones that reused this job's result have none of its files. */
  rc = run(db, "SELECT id FROM jobs WHERE reused_from = ?1 AND purged_at IS NULL "
               "ORDER BY id LIMIT 1", id, 0, reused_by);
  if (rc < 0) return -1;
  if (rc == SQLITE_ROW) return *out = PURGE_REUSED, 0;
  *out = PURGE_BEGUN;
  return run(db, "UPDATE jobs SET purge_pending = ?2 WHERE id = ?1", id, mode, NULL) < 0 ? -1 : 0;
}

int store_purge_begin(int64_t id, purge_mode mode, purge_outcome *out, int64_t *reused_by) {
  store_conn *c = store_conn_get();
  *reused_by = 0;
  if (!c || store_tx_begin(c) < 0) return -1;
  int rc = decide(c->db, id, mode, out, reused_by);
  /* Only a begun purge writes; every other answer rolls back. */
  int begun = rc == 0 && *out == PURGE_BEGUN;
  if (store_tx_end(c, begun ? 0 : -1) < 0 && begun) return -1;
  return rc;
}

/* ---- finish -------------------------------------------------------- */

/* Deletes job id's rows from every table with a job_id column but jobs and
** audit (the audit keeps the history of what happened to it). */
static int delete_job_rows(sqlite3 *db, int64_t id) {
  sqlite3_stmt *t = prepare(db,
      "SELECT m.name FROM sqlite_schema m, pragma_table_info(m.name) p "
      "WHERE m.type = 'table' AND p.name = 'job_id' AND m.name NOT IN ('jobs', 'audit')");
  if (!t) return -1;
  int rc;
  while ((rc = sqlite3_step(t)) == SQLITE_ROW) {
    char sql[256];
    snprintf(sql, sizeof sql, "DELETE FROM \"%s\" WHERE job_id = ?1",
             (const char *)sqlite3_column_text(t, 0));
    if (run(db, sql, id, 0, NULL) < 0) break;
  }
  if (rc != SQLITE_DONE && rc != SQLITE_ROW) store_log_db_error(db, "tables with job_id");
  sqlite3_finalize(t);
  return rc == SQLITE_DONE ? 0 : -1;
}

static int finish_tx(sqlite3 *db, int64_t id) {
  int64_t mode = 0;
  int rc = run(db, "SELECT purge_pending FROM jobs WHERE id = ?1", id, 0, &mode);
  if (rc != SQLITE_ROW) return rc == SQLITE_DONE ? 0 : -1; /* finished already */
  if (mode == 0) return 0;
  if (run(db, "PRAGMA defer_foreign_keys = ON", 0, 0, NULL) < 0 || delete_job_rows(db, id) < 0)
    return -1;
  if (mode == PURGE_TOMBSTONE)
    return run(db, "UPDATE jobs SET purge_pending = 0, purged_at = ?2, result_dir = NULL, "
                   "result_sha256 = NULL, result_bytes = NULL, progress_detail = NULL "
                   "WHERE id = ?1", id, time_now_ms(), NULL) < 0 ? -1 : 0;
  /* Only tombstones can still name it (begin refused otherwise). */
  if (run(db, "UPDATE jobs SET reused_from = NULL WHERE reused_from = ?1", id, 0, NULL) < 0)
    return -1;
  return run(db, "DELETE FROM jobs WHERE id = ?1", id, 0, NULL) < 0 ? -1 : 0;
}

int store_purge_finish(int64_t id) {
  store_conn *c = store_conn_get();
  if (!c || store_tx_begin(c) < 0) return -1;
  return store_tx_end(c, finish_tx(c->db, id));
}

/* ---- lists --------------------------------------------------------- */

/* The first column of every row of sql (?1 = a, ?2 = b); *ids malloc'd. */
static int id_list(const char *sql, int64_t a, int64_t b, int64_t **ids, size_t *n) {
  *ids = NULL;
  *n = 0;
  sqlite3 *db = store_thread_db();
  sqlite3_stmt *s = db ? prepare(db, sql) : NULL;
  if (!s) return -1;
  int np = sqlite3_bind_parameter_count(s);
  int rc = (np >= 1 && sqlite3_bind_int64(s, 1, a)) || (np >= 2 && sqlite3_bind_int64(s, 2, b))
               ? SQLITE_ERROR : SQLITE_ROW;
  size_t cap = 0;
  while (rc == SQLITE_ROW && (rc = sqlite3_step(s)) == SQLITE_ROW) {
    if (*n == cap) {
      int64_t *grown = realloc(*ids, (cap = cap ? 2 * cap : 16) * sizeof **ids);
      if (!grown) {
        rc = SQLITE_NOMEM;
        break;
      }
      *ids = grown;
    }
    (*ids)[(*n)++] = sqlite3_column_int64(s, 0);
  }
  if (rc != SQLITE_DONE) {
    store_log_db_error(db, "list ids");
    free(*ids);
    *ids = NULL;
    *n = 0;
  }
  sqlite3_finalize(s);
  return rc == SQLITE_DONE ? 0 : -1;
}

int store_purge_pending(int64_t **ids, size_t *n) {
  return id_list("SELECT id FROM jobs WHERE purge_pending <> 0 ORDER BY id", 0, 0, ids, n);
}

int store_retention_due(int64_t cutoff_ms, int limit, int64_t **ids, size_t *n) {
  return id_list(
      "SELECT id FROM jobs j WHERE purged_at IS NULL AND purge_pending = 0 "
      "AND state IN ('succeeded','failed','cancelled') AND finished_at < ?1 "
      "AND NOT EXISTS (SELECT 1 FROM jobs r WHERE r.reused_from = j.id AND r.purged_at IS NULL) "
      "ORDER BY finished_at LIMIT ?2", cutoff_ms, limit, ids, n);
}

int store_packing_purge_pending(int64_t **ids, size_t *n) {
  return id_list("SELECT id FROM packings WHERE purge_pending <> 0 ORDER BY id", 0, 0, ids, n);
}

/* ---- uploaded packings --------------------------------------------- */

int store_packing_purge_begin(int64_t id, char path[256]) {
  store_conn *c = store_conn_get();
  if (!c || store_tx_begin(c) < 0) return -1;
  sqlite3_stmt *s = prepare(c->db, "UPDATE packings SET purge_pending = 1 WHERE id = ?1 "
                                   "AND source = 'upload' AND purge_pending = 0 RETURNING path");
  int found = -1;
  if (s && sqlite3_bind_int64(s, 1, id) == SQLITE_OK) {
    int rc = sqlite3_step(s);
    if (rc == SQLITE_ROW) snprintf(path, 256, "%s", (const char *)sqlite3_column_text(s, 0));
    found = rc == SQLITE_ROW ? 1 : rc == SQLITE_DONE ? 0 : -1;
    if (found == 1) rc = sqlite3_step(s); /* RETURNING: the UPDATE completes here */
    if (found == 1 && rc != SQLITE_DONE) found = -1;
    if (found < 0) store_log_db_error(c->db, "begin packing purge");
  }
  sqlite3_finalize(s);
  if (store_tx_end(c, found < 0 ? -1 : 0) < 0) return -1;
  return found;
}

int store_packing_purge_finish(int64_t id) {
  store_conn *c = store_conn_get();
  if (!c || store_tx_begin(c) < 0) return -1;
  int rc = run(c->db, "DELETE FROM packings WHERE id = ?1 AND purge_pending <> 0", id, 0, NULL);
  return store_tx_end(c, rc < 0 ? -1 : 0);
}
