/*
** store: the SQLite store's core (see store.h; tables in docs/daemon.md):
** opening the database and migrating it, one connection per thread with
** its statement cache, write transactions and busy handling.  The tables'
** functions are store_jobs.c, store_packings.c and store_rows.c
** (store_internal.h is what they share with this file).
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

#define BUSY_TIMEOUT_MS 10000

static const char *const tx_sql[STORE_ST_JOBS_BASE] = {
    [STORE_ST_BEGIN] = "BEGIN IMMEDIATE",
    [STORE_ST_COMMIT] = "COMMIT",
    [STORE_ST_ROLLBACK] = "ROLLBACK",
};

static char db_path_g[1100];
static int sync_full_g;
static pthread_key_t conn_key;
static pthread_once_t key_once = PTHREAD_ONCE_INIT;
static int opened;

static void conn_free(void *p) {
  store_conn *c = p;
  if (!c) return;
  for (int i = 0; i < STORE_ST_MAX; i++) sqlite3_finalize(c->st[i]);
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
  /* recursive_triggers: a failed job fails the dependents of its
  ** dependents too (store_schema.c, migration 15). */
  if (exec(db, "PRAGMA foreign_keys = ON") < 0 ||
      exec(db, "PRAGMA recursive_triggers = ON") < 0 ||
      exec(db, sync_full_g ? "PRAGMA synchronous = FULL"
                           : "PRAGMA synchronous = NORMAL") < 0) {
    sqlite3_close(db);
    return NULL;
  }
  return db;
}

store_conn *store_conn_get(void) {
  if (!opened) return NULL;
  store_conn *c = pthread_getspecific(conn_key);
  if (c) return c;
  c = calloc(1, sizeof *c);
  if (!c) return NULL;
  c->db = open_db();
  if (!c->db) { free(c); return NULL; }
  pthread_setspecific(conn_key, c);
  return c;
}

sqlite3_stmt *store_stmt(store_conn *c, int id, const char *sql) {
  if (!c->st[id] &&
      sqlite3_prepare_v3(c->db, sql, -1, SQLITE_PREPARE_PERSISTENT,
                         &c->st[id], NULL) != SQLITE_OK) {
    log_db_error(c->db, sql);
    return NULL;
  }
  sqlite3_reset(c->st[id]);
  sqlite3_clear_bindings(c->st[id]);
  return c->st[id];
}

int store_step_done(store_conn *c, sqlite3_stmt *s) {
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

static int tx(store_conn *c, int id) {
  sqlite3_stmt *s = store_stmt(c, id, tx_sql[id]);
  return s ? store_step_done(c, s) : -1;
}

int store_tx_begin(store_conn *c) {
  pthread_mutex_lock(&write_mutex);
  if (tx(c, STORE_ST_BEGIN) == 0) return 0;
  pthread_mutex_unlock(&write_mutex);
  return -1;
}

int store_tx_end(store_conn *c, int ok) {
  int rc = -1;
  if (ok == 0) rc = tx(c, STORE_ST_COMMIT);
  if (rc < 0 && sqlite3_get_autocommit(c->db) == 0) tx(c, STORE_ST_ROLLBACK);
  pthread_mutex_unlock(&write_mutex);
  return rc;
}

sqlite3 *store_thread_db(void) {
  store_conn *c = store_conn_get();
  return c ? c->db : NULL;
}

void store_log_db_error(sqlite3 *db, const char *what) { log_db_error(db, what); }

int store_bind_failed(store_conn *c, sqlite3_stmt *s) {
  log_error(0, "store: bind %s: %s", sqlite3_sql(s), sqlite3_errmsg(c->db));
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
  store_conn *c = pthread_getspecific(conn_key);
  if (!c) return;
  pthread_setspecific(conn_key, NULL);
  conn_free(c);
}

void store_thread_refresh(void) {
  if (!opened) return;
  store_conn *c = pthread_getspecific(conn_key);
  if (c && sqlite3_db_readonly(c->db, "main") == 1) store_thread_done();
}

void store_close(void) {
  store_thread_done();
  opened = 0;
}

int store_schema_version(void) {
  store_conn *c = store_conn_get();
  return c ? user_version(c->db) : -1;
}
