/*
** store_export: a job's rows as CSV (see store_export.h).
*/
#include "store_export.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "canon.h"
#include "store_internal.h"
#include "text_buf.h"

typedef text_buf buf;

static void put(buf *b, const char *s, size_t n) { text_buf_put(b, s, n); }

static void put_text(buf *b, const char *s) {
  if (!strpbrk(s, ",\"\r\n")) {
    put(b, s, strlen(s));
    return;
  }
  put(b, "\"", 1);
  for (const char *q; (q = strchr(s, '"')); s = q + 1) {
    put(b, s, (size_t)(q - s));
    put(b, "\"\"", 2);
  }
  put(b, s, strlen(s));
  put(b, "\"", 1);
}

static void put_value(buf *b, sqlite3_stmt *s, int k) {
  char num[40];
  switch (sqlite3_column_type(s, k)) {
  case SQLITE_NULL: break;
  case SQLITE_INTEGER:
    snprintf(num, sizeof num, "%lld", (long long)sqlite3_column_int64(s, k));
    put(b, num, strlen(num));
    break;
  case SQLITE_FLOAT: /* shortest text that reads back to the same double */
    if (canon_format_double(sqlite3_column_double(s, k), num) == 0) put(b, num, strlen(num));
    break;
  default: {
    const char *t = (const char *)sqlite3_column_text(s, k);
    if (t) put_text(b, t);
  }
  }
}

/* A declared table name: letters, digits and '_' only (it is put in SQL). */
static int identifier(const char *t) {
  if (!t[0]) return 0;
  for (; *t; t++)
    if (!((*t >= 'a' && *t <= 'z') || (*t >= '0' && *t <= '9') || *t == '_')) return 0;
  return 1;
}

/* "ORDER BY" the primary key (the kinds' item tables are WITHOUT ROWID,
** keyed by job, angle and bin), else rowid: the rows in insertion order. */
static int order_by(sqlite3 *db, const char *table, char *out, size_t n) {
  char sql[128];
  snprintf(sql, sizeof sql, "SELECT name FROM pragma_table_info('%s') WHERE pk > 0 ORDER BY pk",
           table);
  sqlite3_stmt *s = NULL;
  if (sqlite3_prepare_v2(db, sql, -1, &s, NULL) != SQLITE_OK) {
    store_log_db_error(db, table);
    return -1;
  }
  size_t w = (size_t)snprintf(out, n, " ORDER BY ");
  int cols = 0, rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW && w < n)
    w += (size_t)snprintf(out + w, n - w, "%s%s", cols++ ? ", " : "",
                          (const char *)sqlite3_column_text(s, 0));
  sqlite3_finalize(s);
  if (rc != SQLITE_DONE || w >= n) return -1;
  if (!cols) snprintf(out, n, " ORDER BY rowid");
  return 0;
}

int store_export_csv(const char *table, int64_t job_id, char **csv, size_t *len,
                     size_t *rows) {
  *csv = NULL;
  *len = *rows = 0;
  sqlite3 *db = store_thread_db();
  char sql[512], order[256];
  if (!db || !identifier(table) || order_by(db, table, order, sizeof order) < 0 ||
      snprintf(sql, sizeof sql, "SELECT * FROM %s WHERE job_id = ?1%s", table, order) >=
          (int)sizeof sql)
    return -1;
  sqlite3_stmt *s = NULL;
  if (sqlite3_prepare_v2(db, sql, -1, &s, NULL) != SQLITE_OK ||
      sqlite3_bind_int64(s, 1, job_id) != SQLITE_OK) {
    store_log_db_error(db, table);
    sqlite3_finalize(s);
    return -1;
  }
  buf b = {0};
  int n = sqlite3_column_count(s);
  for (int k = 0; k < n; k++) {
    if (k) put(&b, ",", 1);
    put_text(&b, sqlite3_column_name(s, k));
  }
  put(&b, "\r\n", 2);
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    for (int k = 0; k < n; k++) {
      if (k) put(&b, ",", 1);
      put_value(&b, s, k);
    }
    put(&b, "\r\n", 2);
    (*rows)++;
  }
  if (rc != SQLITE_DONE) store_log_db_error(db, table);
  sqlite3_finalize(s);
  if (rc != SQLITE_DONE || b.failed) {
    free(b.p);
    return -1;
  }
  *csv = b.p;
  *len = b.len;
  return 0;
}
