/*
** store_quota: the user_limits table (per-user overrides of the configured
** quotas) and the usage each quota is measured against (see store.h and
** docs/daemon.md, "Quotas and back-pressure").  The check runs inside the
** submission's write transaction, so two submissions at once cannot both
** take the last place; its statements are cached (every submission runs
** them) and each reads an index: the owner's queue, the owner's newest
** jobs, the job_counts row.
*/
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "store_internal.h"
#include "timeutil.h"

enum {
  ST_Q_QUEUED = STORE_ST_QUOTA_BASE, ST_Q_NTH_RECENT, ST_Q_STORED, ST_Q_GLOBAL,
  ST_Q_LIMITS, ST_Q_END
};
_Static_assert((int)ST_Q_END <= (int)STORE_ST_MAX, "the quota statements fit the cache");

static const char *const stmt_sql[] = {
    [ST_Q_QUEUED - ST_Q_QUEUED] =
        "SELECT n FROM user_job_counts WHERE owner_id = ?1 AND state = 'queued'",
    /* The (limit)th newest submission: over the rate if it is younger than
    ** a minute.  Reused jobs count: each is a submission. */
    [ST_Q_NTH_RECENT - ST_Q_QUEUED] =
        "SELECT created_at FROM jobs WHERE owner_id = ?1 ORDER BY id DESC "
        "LIMIT 1 OFFSET ?2",
    [ST_Q_STORED - ST_Q_QUEUED] =
        "SELECT (SELECT coalesce(sum(result_bytes), 0) FROM jobs WHERE owner_id = ?1)"
        " + (SELECT coalesce(sum(bytes), 0) FROM packings"
        "    WHERE owner_id = ?1 AND source = 'upload')",
    [ST_Q_GLOBAL - ST_Q_QUEUED] = "SELECT n FROM job_counts WHERE state = 'queued'",
    [ST_Q_LIMITS - ST_Q_QUEUED] = "SELECT name, value FROM user_limits WHERE user_id = ?1",
};

static const char *const names[] = {"queued_jobs", "stored_bytes", "submissions_per_minute",
                                    "max_queued_jobs"};

const char *quota_name(quota_kind k) {
  return (unsigned)k <= QUOTA_GLOBAL_QUEUE ? names[k] : "?";
}

int quota_parse(const char *name) {
  for (int k = 0; k < QUOTA_COUNT; k++)
    if (strcmp(names[k], name) == 0) return k;
  return -1;
}

static sqlite3_stmt *stmt(store_conn *c, int id) {
  return store_stmt(c, id, stmt_sql[id - ST_Q_QUEUED]);
}

/* Runs statement id with ?1 = a (and ?2 = b if it has one) and reads the
** first column of its row: 1 a row, 0 none, -1 error. */
static int one_int(store_conn *c, int id, int64_t a, int64_t b, int64_t *out) {
  sqlite3_stmt *s = stmt(c, id);
  if (!s) return -1;
  int np = sqlite3_bind_parameter_count(s);
  if ((np >= 1 && sqlite3_bind_int64(s, 1, a)) || (np >= 2 && sqlite3_bind_int64(s, 2, b)))
    return store_bind_failed(c, s);
  int rc = sqlite3_step(s);
  if (rc == SQLITE_ROW) *out = sqlite3_column_int64(s, 0);
  else if (rc != SQLITE_DONE) store_log_db_error(c->db, "quota usage");
  sqlite3_reset(s);
  return rc == SQLITE_ROW ? 1 : rc == SQLITE_DONE ? 0 : -1;
}

static int refuse(store_refusal *out, quota_kind k, int64_t limit, int64_t used, int retry) {
  *out = (store_refusal){k, limit, used, retry};
  return 1;
}

/* The rate: the (limit)th newest submission is under a minute old. */
static int check_rate(store_conn *c, int64_t owner, int64_t limit, store_refusal *out) {
  int64_t at = 0;
  int found = one_int(c, ST_Q_NTH_RECENT, owner, limit - 1, &at);
  if (found <= 0) return found;
  int64_t wait_ms = at + 60000 - time_now_ms();
  if (wait_ms <= 0) return 0;
  return refuse(out, QUOTA_SUBMISSIONS_PER_MINUTE, limit, limit, (int)((wait_ms + 999) / 1000));
}

int store_quota_check_tx(store_conn *c, int64_t owner, const store_quota *q,
                         store_refusal *out) {
  int64_t used = 0;
  const int64_t *lim = q->limit;
  if (lim[QUOTA_STORED_BYTES] > 0) {
    if (one_int(c, ST_Q_STORED, owner, 0, &used) < 0) return -1;
    if (used >= lim[QUOTA_STORED_BYTES])
      return refuse(out, QUOTA_STORED_BYTES, lim[QUOTA_STORED_BYTES], used, 0);
  }
  if (lim[QUOTA_QUEUED_JOBS] > 0) {
    if (one_int(c, ST_Q_QUEUED, owner, 0, &used) < 0) return -1;
    if (used >= lim[QUOTA_QUEUED_JOBS])
      return refuse(out, QUOTA_QUEUED_JOBS, lim[QUOTA_QUEUED_JOBS], used, 0);
  }
  if (lim[QUOTA_SUBMISSIONS_PER_MINUTE] > 0) {
    int rc = check_rate(c, owner, lim[QUOTA_SUBMISSIONS_PER_MINUTE], out);
    if (rc != 0) return rc;
  }
  if (q->global_queued > 0) {
    if (one_int(c, ST_Q_GLOBAL, 0, 0, &used) < 0) return -1;
    if (used >= q->global_queued)
      return refuse(out, QUOTA_GLOBAL_QUEUE, q->global_queued, used, 0);
  }
  return 0;
}

int store_user_stored_bytes(int64_t owner_id, int64_t *bytes) {
  store_conn *c = store_conn_get();
  *bytes = 0;
  return c && one_int(c, ST_Q_STORED, owner_id, 0, bytes) >= 0 ? 0 : -1;
}

int store_user_limits(int64_t owner_id, int have[QUOTA_COUNT], int64_t value[QUOTA_COUNT]) {
  memset(have, 0, sizeof(int) * QUOTA_COUNT);
  store_conn *c = store_conn_get();
  sqlite3_stmt *s = c ? stmt(c, ST_Q_LIMITS) : NULL;
  if (!s) return -1;
  if (sqlite3_bind_int64(s, 1, owner_id)) return store_bind_failed(c, s);
  int rc;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    int k = quota_parse((const char *)sqlite3_column_text(s, 0));
    if (k < 0) continue; /* the CHECK constraint allows none such */
    have[k] = 1;
    value[k] = sqlite3_column_int64(s, 1);
  }
  if (rc != SQLITE_DONE) store_log_db_error(c->db, "read user limits");
  sqlite3_reset(s);
  return rc == SQLITE_DONE ? 0 : -1;
}

int store_user_limit_set(int64_t owner_id, quota_kind k, int64_t value) {
  store_conn *c = store_conn_get();
  if (!c || (unsigned)k >= QUOTA_COUNT) return -1;
  const char *sql = value >= 0
      ? "INSERT INTO user_limits (user_id, name, value) VALUES (?1, ?2, ?3) "
        "ON CONFLICT (user_id, name) DO UPDATE SET value = excluded.value"
      : "DELETE FROM user_limits WHERE user_id = ?1 AND name = ?2";
  sqlite3_stmt *s = NULL;
  if (sqlite3_prepare_v2(c->db, sql, -1, &s, NULL) != SQLITE_OK) {
    store_log_db_error(c->db, "set user limit");
    return -1;
  }
  if (store_tx_begin(c) < 0) {
    sqlite3_finalize(s);
    return -1;
  }
  int bad = sqlite3_bind_int64(s, 1, owner_id) ||
            sqlite3_bind_text(s, 2, names[k], -1, SQLITE_STATIC) ||
            (value >= 0 && sqlite3_bind_int64(s, 3, value));
  int rc = bad ? store_bind_failed(c, s) : sqlite3_step(s) == SQLITE_DONE ? 0 : -1;
  if (!bad && rc < 0) store_log_db_error(c->db, "set user limit");
  sqlite3_finalize(s);
  return store_tx_end(c, rc);
}

int store_user_counts(int64_t owner_id, store_user_count **out, size_t *n) {
  *out = NULL;
  *n = 0;
  sqlite3 *db = store_thread_db();
  sqlite3_stmt *s = NULL;
  static const char sql[] =
      "SELECT u.name, sum(CASE c.state WHEN 'queued' THEN c.n ELSE 0 END),"
      " sum(CASE c.state WHEN 'running' THEN c.n ELSE 0 END)"
      " FROM user_job_counts c JOIN users u ON u.id = c.owner_id"
      " WHERE ?1 = 0 OR c.owner_id = ?1 GROUP BY u.id HAVING sum(c.n) > 0 ORDER BY u.name";
  if (!db || sqlite3_prepare_v2(db, sql, -1, &s, NULL) != SQLITE_OK) {
    if (db) store_log_db_error(db, "user counts");
    return -1;
  }
  int rc = sqlite3_bind_int64(s, 1, owner_id) == SQLITE_OK ? SQLITE_ROW : SQLITE_ERROR;
  size_t cap = 0;
  while (rc == SQLITE_ROW && (rc = sqlite3_step(s)) == SQLITE_ROW) {
    if (*n == cap) {
      store_user_count *grown = realloc(*out, (cap = cap ? 2 * cap : 8) * sizeof **out);
      if (!grown) {
        rc = SQLITE_NOMEM;
        break;
      }
      *out = grown;
    }
    store_user_count *u = &(*out)[(*n)++];
    snprintf(u->name, sizeof u->name, "%s", (const char *)sqlite3_column_text(s, 0));
    u->queued = sqlite3_column_int64(s, 1);
    u->running = sqlite3_column_int64(s, 2);
  }
  if (rc != SQLITE_DONE) {
    store_log_db_error(db, "user counts");
    free(*out);
    *out = NULL;
    *n = 0;
  }
  sqlite3_finalize(s);
  return rc == SQLITE_DONE ? 0 : -1;
}
