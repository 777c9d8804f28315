/*
** audit: the audit table and its log line (see audit.h).  One insert in
** its own transaction per state-changing request: they are few (a
** submission, a cancel, an upload) next to the reads.
*/
#include "audit.h"

#include <sqlite3.h>
#include <string.h>

#include "log.h"
#include "store_internal.h"
#include "timeutil.h"

int audit_wanted(const char *method) {
  return strcmp(method, "GET") != 0 && strcmp(method, "HEAD") != 0;
}

static int bind_entry(sqlite3_stmt *s, const audit_entry *e) {
  return sqlite3_bind_int64(s, 1, time_now_ms()) ||
         (e->user ? sqlite3_bind_int64(s, 2, e->user->id) : sqlite3_bind_null(s, 2)) ||
         (e->user ? sqlite3_bind_text(s, 3, e->user->name, -1, SQLITE_STATIC)
                  : sqlite3_bind_null(s, 3)) ||
         sqlite3_bind_text(s, 4, e->client, -1, SQLITE_STATIC) ||
         sqlite3_bind_text(s, 5, e->request_id, -1, SQLITE_STATIC) ||
         sqlite3_bind_text(s, 6, e->method, -1, SQLITE_STATIC) ||
         sqlite3_bind_text(s, 7, e->path, -1, SQLITE_STATIC) ||
         sqlite3_bind_int(s, 8, e->status) ||
         sqlite3_bind_text(s, 9, e->outcome, -1, SQLITE_STATIC) ||
         (e->job_id > 0 ? sqlite3_bind_int64(s, 10, e->job_id) : sqlite3_bind_null(s, 10));
}

static int store_entry(const audit_entry *e) {
  store_conn *c = store_conn_get();
  if (!c) return -1;
  sqlite3_stmt *s = NULL;
  if (sqlite3_prepare_v2(c->db,
                         "INSERT INTO audit (at, user_id, user_name, client, request_id, "
                         "method, path, status, outcome, job_id) "
                         "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)",
                         -1, &s, NULL) != SQLITE_OK) {
    store_log_db_error(c->db, "audit insert");
    return -1;
  }
  int rc = -1;
  if (store_tx_begin(c) == 0) {
    rc = bind_entry(s, e) ? store_bind_failed(c, s) : store_step_done(c, s);
    rc = store_tx_end(c, rc);
  }
  sqlite3_finalize(s);
  return rc;
}

void audit_record(const audit_entry *e) {
  log_info(e->job_id, "audit user=%s client=%s %s %.200s -> %d %s",
           e->user ? e->user->name : "-", e->client[0] ? e->client : "-", e->method, e->path,
           e->status, e->outcome);
  if (store_entry(e) < 0) log_error(e->job_id, "audit: the entry above could not be stored");
}
