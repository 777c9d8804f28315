/*
** users: the users table (see users.h).  The token lookup runs on every
** request and is a cached statement; the rest is administration, run by
** `creepd user` (possibly while the daemon runs: WAL and the busy timeout
** let both write) and at start.
*/
#include "users.h"

#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "log.h"
#include "store_internal.h"
#include "timeutil.h"

#define USER_COLS "id, name, is_admin, token_sha256 IS NOT NULL, created_at, revoked_at"

enum { ST_BY_TOKEN = STORE_ST_USERS_BASE, ST_USERS_END };
_Static_assert((int)ST_USERS_END <= (int)STORE_ST_MAX, "the users' statements fit the cache");

int users_name_valid(const char *name) {
  size_t n = strlen(name);
  if (n < 1 || n > USER_NAME_MAX) return 0;
  if (!((name[0] >= 'a' && name[0] <= 'z') || name[0] == '_')) return 0;
  for (size_t i = 1; i < n; i++) {
    char ch = name[i];
    if (!((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_' || ch == '-'))
      return 0;
  }
  return 1;
}

static void read_user(sqlite3_stmt *s, user_info *u) {
  memset(u, 0, sizeof *u);
  u->id = sqlite3_column_int64(s, 0);
  const unsigned char *name = sqlite3_column_text(s, 1);
  snprintf(u->name, sizeof u->name, "%s", name ? (const char *)name : "");
  u->admin = sqlite3_column_int(s, 2);
  u->has_token = sqlite3_column_int(s, 3);
  u->created_at_ms = sqlite3_column_int64(s, 4);
  u->revoked_at_ms = sqlite3_column_int64(s, 5);
}

/* A one-off statement (administration is rare: no cache). */
static sqlite3_stmt *prepare(store_conn *c, const char *sql) {
  sqlite3_stmt *s = NULL;
  if (sqlite3_prepare_v2(c->db, sql, -1, &s, NULL) != SQLITE_OK) {
    store_log_db_error(c->db, sql);
    return NULL;
  }
  return s;
}

/* Runs a one-off write in its own transaction, binding ?1 and ?2 (text;
** t2 may be NULL) and ?3, ?4 (integers) as far as sql has parameters; the
** number of rows changed, or -1. */
static int write_one(const char *sql, const char *t1, const char *t2, int64_t i3, int64_t i4) {
  store_conn *c = store_conn_get();
  if (!c) return -1;
  sqlite3_stmt *s = prepare(c, sql);
  if (!s) return -1;
  int changed = -1;
  if (store_tx_begin(c) == 0) {
    int np = sqlite3_bind_parameter_count(s);
    int bad = sqlite3_bind_text(s, 1, t1, -1, SQLITE_STATIC) ||
              (np >= 2 && (t2 ? sqlite3_bind_text(s, 2, t2, -1, SQLITE_STATIC)
                              : sqlite3_bind_null(s, 2))) ||
              (np >= 3 && sqlite3_bind_int64(s, 3, i3)) ||
              (np >= 4 && sqlite3_bind_int64(s, 4, i4));
    int rc = bad ? store_bind_failed(c, s) : store_step_done(c, s);
    if (rc == 0) changed = sqlite3_changes(c->db);
    if (store_tx_end(c, rc) < 0) changed = -1;
  }
  sqlite3_finalize(s);
  return changed;
}

/* A new token in token and its hash in hex; -1 if the kernel gave none. */
static int fresh_token(char token[TOKEN_LEN + 1], char hex[65]) {
  if (token_new(token) < 0) {
    log_error(0, "users: getrandom failed; no token made");
    return -1;
  }
  token_hash_hex(token, TOKEN_LEN, hex);
  return 0;
}

int users_add(const char *name, int admin, char token[TOKEN_LEN + 1]) {
  user_info u;
  int found = users_find_by_name(name, &u);
  if (found != 0) return found < 0 ? -1 : 1;
  char hex[65];
  if (fresh_token(token, hex) < 0) return -1;
  int n = write_one("INSERT INTO users (name, token_sha256, is_admin, created_at) "
                    "VALUES (?1, ?2, ?3, ?4)",
                    name, hex, admin ? 1 : 0, time_now_ms());
  return n == 1 ? 0 : -1;
}

int users_new_token(const char *name, char token[TOKEN_LEN + 1]) {
  char hex[65];
  if (fresh_token(token, hex) < 0) return -1;
  int n = write_one("UPDATE users SET token_sha256 = ?2, revoked_at = NULL WHERE name = ?1",
                    name, hex, 0, 0);
  return n < 0 ? -1 : n == 0 ? 1 : 0;
}

int users_revoke(const char *name) {
  int n = write_one("UPDATE users SET token_sha256 = NULL, revoked_at = ?3 WHERE name = ?1",
                    name, NULL, time_now_ms(), 0);
  return n < 0 ? -1 : n == 0 ? 1 : 0;
}

int users_list(user_info **out, size_t *n) {
  *out = NULL;
  *n = 0;
  store_conn *c = store_conn_get();
  if (!c) return -1;
  sqlite3_stmt *s = prepare(c, "SELECT " USER_COLS " FROM users ORDER BY id");
  if (!s) return -1;
  size_t cap = 0;
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    if (*n == cap) {
      cap = cap ? 2 * cap : 16;
      user_info *p = realloc(*out, cap * sizeof *p);
      if (!p) { rc = SQLITE_NOMEM; break; }
      *out = p;
    }
    read_user(s, &(*out)[(*n)++]);
  }
  if (rc != SQLITE_DONE) store_log_db_error(c->db, "list users");
  sqlite3_finalize(s);
  if (rc == SQLITE_DONE) return 0;
  free(*out);
  *out = NULL;
  *n = 0;
  return -1;
}

int users_count(int64_t *n) {
  store_conn *c = store_conn_get();
  if (!c) return -1;
  sqlite3_stmt *s = prepare(c, "SELECT count(*) FROM users");
  if (!s) return -1;
  int rc = sqlite3_step(s);
  *n = rc == SQLITE_ROW ? sqlite3_column_int64(s, 0) : 0;
  if (rc != SQLITE_ROW) store_log_db_error(c->db, "count users");
  sqlite3_finalize(s);
  return rc == SQLITE_ROW ? 0 : -1;
}

/* Steps s once: 1 and *out on a row, 0 on none. */
static int one_user(store_conn *c, sqlite3_stmt *s, user_info *out, const char *what) {
  int rc = sqlite3_step(s), found = 0;
  if (rc == SQLITE_ROW) {
    read_user(s, out);
    found = 1;
  } else if (rc != SQLITE_DONE) {
    store_log_db_error(c->db, what);
    found = -1;
  }
  return found;
}

int users_find_by_token(const char *token, size_t n, user_info *out) {
  if (!token_well_formed(token, n)) return 0;
  store_conn *c = store_conn_get();
  if (!c) return -1;
  sqlite3_stmt *s = store_stmt(c, ST_BY_TOKEN,
                               "SELECT " USER_COLS ", token_sha256 FROM users "
                               "WHERE token_sha256 = ?1");
  if (!s) return -1;
  char hex[65];
  token_hash_hex(token, n, hex);
  if (sqlite3_bind_text(s, 1, hex, 64, SQLITE_STATIC)) return store_bind_failed(c, s);
  int found = one_user(c, s, out, "find user by token");
  /* The index found the row by its digest; the digests are compared again
  ** here in constant time, so that no comparison of secret-dependent bytes
  ** can end early anywhere in creepd's own code. */
  if (found == 1) {
    const unsigned char *stored = sqlite3_column_text(s, 6);
    found = stored && strlen((const char *)stored) == 64 &&
            token_digest_equal((const char *)stored, hex);
  }
  sqlite3_reset(s);
  return found;
}

int users_find_by_name(const char *name, user_info *out) {
  store_conn *c = store_conn_get();
  if (!c) return -1;
  sqlite3_stmt *s = prepare(c, "SELECT " USER_COLS " FROM users WHERE name = ?1");
  if (!s) return -1;
  int found = sqlite3_bind_text(s, 1, name, -1, SQLITE_STATIC)
                  ? store_bind_failed(c, s)
                  : one_user(c, s, out, "find user by name");
  sqlite3_finalize(s);
  return found;
}

int users_adopt_orphans(void) {
  static const char sql[] =
      "UPDATE %s SET owner_id = (SELECT min(id) FROM users WHERE is_admin = 1) "
      "WHERE owner_id IS NULL AND EXISTS (SELECT 1 FROM users WHERE is_admin = 1)";
  static const char *const tables[] = {"jobs", "packings"};
  store_conn *c = store_conn_get();
  if (!c || store_tx_begin(c) < 0) return -1;
  int total = 0, rc = 0;
  for (size_t i = 0; rc == 0 && i < 2; i++) {
    char text[256];
    snprintf(text, sizeof text, sql, tables[i]);
    sqlite3_stmt *s = prepare(c, text);
    rc = s ? store_step_done(c, s) : -1;
    if (rc == 0) total += sqlite3_changes(c->db);
    sqlite3_finalize(s);
  }
  return store_tx_end(c, rc) < 0 ? -1 : total;
}
