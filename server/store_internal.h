/*
** store_internal: the store's core (store.c: the calling thread's
** connection, its statement cache, write transactions under the daemon's
** write mutex, error logging) as its table files use it: store_jobs.c,
** store_packings.c, store_rows.c, store_quota.c, users.c.  Not for use outside the store.
*/
#ifndef CREEPD_STORE_INTERNAL_H
#define CREEPD_STORE_INTERNAL_H

#include <sqlite3.h>
#include <stdint.h>

#include "store.h"

/* Slots of the statement cache.  The core's own come first; a table file
** numbers its cached statements from its base: the jobs table (its
** statements run on every request and progress report) and users.c (the
** token lookup of every request). */
enum {
  STORE_ST_BEGIN,
  STORE_ST_COMMIT,
  STORE_ST_ROLLBACK,
  STORE_ST_JOBS_BASE,
  STORE_ST_USERS_BASE = 56, /* users.c: the token lookup of every request */
  STORE_ST_QUOTA_BASE = 58, /* store_quota.c: the checks of every submission */
  STORE_ST_MAX = 64
};

/* One thread's connection; each thread has its own (SQLite connections
** are not shared across threads here: SQLITE_OPEN_NOMUTEX). */
typedef struct store_conn {
  sqlite3 *db;
  sqlite3_stmt *st[STORE_ST_MAX];
} store_conn;

/* The calling thread's connection, opened on first use; NULL if the store
** is not open (or the open failed). */
store_conn *store_conn_get(void);
/* The calling thread's database handle; NULL if the store is not open. */
sqlite3 *store_thread_db(void);

/* The cached statement of slot id (prepared from sql the first time),
** reset and with its bindings cleared; NULL on error (logged). */
sqlite3_stmt *store_stmt(store_conn *c, int id, const char *sql);
/* Runs a statement with no result rows and resets it; SQLITE_DONE -> 0,
** anything else is logged and -1. */
int store_step_done(store_conn *c, sqlite3_stmt *s);
/* BEGIN IMMEDIATE under the write mutex (released on failure). */
int store_tx_begin(store_conn *c);
/* COMMIT (ok == 0) or ROLLBACK, then releases the write mutex; 0 only if
** the commit went through. */
int store_tx_end(store_conn *c, int ok);

void store_log_db_error(sqlite3 *db, const char *what);
/* Logs the failed bind of s; -1, for the caller's error path. */
int store_bind_failed(store_conn *c, sqlite3_stmt *s);

/* Inside a write transaction. */
int store_summary_insert_tx(store_conn *c, int64_t job_id, const store_summary *sm);
int store_rowset_insert_tx(store_conn *c, int64_t job_id, const store_rowset *rs);
int store_packing_insert_tx(store_conn *c, store_packing *p);
/* The submission quota of owner_id (store_quota.c): 0 within it, 1 over a
** limit (*out says which), -1 on error. */
int store_quota_check_tx(store_conn *c, int64_t owner_id, const store_quota *q,
                         store_refusal *out);

#endif
