/*
** store_rows: the rows of a kind's own tables, inserted inside the
** transaction that commits the job's success: its summary row (a
** store_summary) and its per-item rows (a store_rowset: per-angle and
** per-bin rows of a sweep, one prepared statement for all rows).
*/
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "store_internal.h"

/* "INSERT OR REPLACE INTO t (job_id, a, b) VALUES (?, ?, ?)" */
static int build_sql(const char *table, const char *const *cols, size_t n_cols, char *sql,
                     size_t n) {
  size_t used = (size_t)snprintf(sql, n, "INSERT OR REPLACE INTO %s (job_id", table);
  for (size_t i = 0; i < n_cols && used < n; i++)
    used += (size_t)snprintf(sql + used, n - used, ", %s", cols[i]);
  if (used < n) used += (size_t)snprintf(sql + used, n - used, ") VALUES (?");
  for (size_t i = 0; i < n_cols && used < n; i++)
    used += (size_t)snprintf(sql + used, n - used, ", ?");
  if (used < n) used += (size_t)snprintf(sql + used, n - used, ")");
  return used < n ? 0 : -1;
}

/* The SQLite code of the bind (SQLITE_OK is 0). */
static int bind_value(sqlite3_stmt *s, int k, const store_value *v) {
  switch (v->type) {
  case SV_INT: return sqlite3_bind_int64(s, k, v->i);
  case SV_REAL:
    return isfinite(v->d) ? sqlite3_bind_double(s, k, v->d) : sqlite3_bind_null(s, k);
  case SV_TEXT:
    return v->s ? sqlite3_bind_text(s, k, v->s, -1, SQLITE_STATIC) : sqlite3_bind_null(s, k);
  default: return sqlite3_bind_null(s, k);
  }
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

int store_summary_insert_tx(store_conn *c, int64_t id, const store_summary *sm) {
  if (!sm || !sm->table || sm->n == 0) return 0;
  char sql[4096];
  if (build_sql(sm->table, sm->cols, sm->n, sql, sizeof sql) < 0) return -1;
  sqlite3_stmt *s;
  if (sqlite3_prepare_v2(c->db, sql, -1, &s, NULL) != SQLITE_OK) {
    store_log_db_error(c->db, sql);
    return -1;
  }
  int rc = sqlite3_bind_int64(s, 1, id);
  for (size_t i = 0; rc == SQLITE_OK && i < sm->n; i++)
    rc = bind_json(s, (int)i + 2, sm->vals[i]);
  if (rc != SQLITE_OK) {
    store_bind_failed(c, s);
    sqlite3_finalize(s);
    return -1;
  }
  rc = sqlite3_step(s);
  sqlite3_finalize(s);
  if (rc != SQLITE_DONE) {
    store_log_db_error(c->db, "insert summary");
    return -1;
  }
  return 0;
}

int store_rowset_insert_tx(store_conn *c, int64_t job_id, const store_rowset *rs) {
  if (!rs || !rs->table || rs->n_cols == 0 || rs->n_rows == 0) return 0;
  sqlite3 *db = c->db;
  char sql[8192];
  if (build_sql(rs->table, rs->cols, rs->n_cols, sql, sizeof sql) < 0) return -1;
  sqlite3_stmt *s;
  if (sqlite3_prepare_v2(db, sql, -1, &s, NULL) != SQLITE_OK) {
    store_log_db_error(db, sql);
    return -1;
  }
  int rc = 0;
  for (size_t r = 0; rc == 0 && r < rs->n_rows; r++) {
    sqlite3_reset(s);
    sqlite3_clear_bindings(s);
    int bound = sqlite3_bind_int64(s, 1, job_id);
    for (size_t col = 0; bound == SQLITE_OK && col < rs->n_cols; col++) {
      store_value v = {SV_NULL, 0, 0, NULL};
      rs->value(rs->src, r, col, &v);
      bound = bind_value(s, (int)col + 2, &v);
    }
    if (bound != SQLITE_OK || sqlite3_step(s) != SQLITE_DONE) {
      store_log_db_error(db, rs->table);
      rc = -1;
    }
  }
  sqlite3_finalize(s);
  return rc;
}
