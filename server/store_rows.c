/*
** store_rows: inserting a store_rowset (per-angle and per-bin rows of a
** sweep) inside the transaction that commits the job's success, with one
** prepared statement for all rows.
*/
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "store_internal.h"

/* "INSERT OR REPLACE INTO t (job_id, a, b) VALUES (?, ?, ?)" */
static int build_sql(const store_rowset *rs, char *sql, size_t n) {
  size_t used = (size_t)snprintf(sql, n, "INSERT OR REPLACE INTO %s (job_id", rs->table);
  for (size_t i = 0; i < rs->n_cols && used < n; i++)
    used += (size_t)snprintf(sql + used, n - used, ", %s", rs->cols[i]);
  if (used < n) used += (size_t)snprintf(sql + used, n - used, ") VALUES (?");
  for (size_t i = 0; i < rs->n_cols && used < n; i++)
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

int store_rowset_insert_tx(sqlite3 *db, int64_t job_id, const store_rowset *rs) {
  if (!rs || !rs->table || rs->n_cols == 0 || rs->n_rows == 0) return 0;
  char sql[8192];
  if (build_sql(rs, sql, sizeof sql) < 0) return -1;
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
    for (size_t c = 0; bound == SQLITE_OK && c < rs->n_cols; c++) {
      store_value v = {SV_NULL, 0, 0, NULL};
      rs->value(rs->src, r, c, &v);
      bound = bind_value(s, (int)c + 2, &v);
    }
    if (bound != SQLITE_OK || sqlite3_step(s) != SQLITE_DONE) {
      store_log_db_error(db, rs->table);
      rc = -1;
    }
  }
  sqlite3_finalize(s);
  return rc;
}
