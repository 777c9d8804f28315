/*
** store_kinds: the migrations of each kind's own tables (cr_kind.tables;
** see store_schema.h).  kind_schema holds, per kind, the last of its
** migrations applied; each runs once, in its own transaction with that
** update.  A kind seen for the first time may find its tables already
** there, created by the store's own migrations before kinds owned them
** (2, 6, 7): its migrations name those (store_version), and
** kind_schema_legacy holds the store version the database had when
** kind_schema came, so such migrations count as applied when the kind's
** first table exists.
*/
#include <stdio.h>
#include <string.h>

#include "kinds.h"
#include "log.h"
#include "store_schema.h"

static int exec(sqlite3 *db, const char *sql) {
  return sqlite3_exec(db, sql, NULL, NULL, NULL) == SQLITE_OK ? 0 : -1;
}

/* One integer from sql with text bound to ?1 (NULL: none).  1 found, 0
** no row, -1 error. */
static int query_int(sqlite3 *db, const char *sql, const char *text, int *out) {
  sqlite3_stmt *s;
  if (sqlite3_prepare_v2(db, sql, -1, &s, NULL) != SQLITE_OK) return -1;
  int rc = text && sqlite3_bind_text(s, 1, text, -1, SQLITE_STATIC) != SQLITE_OK ? -1 : 0;
  if (rc == 0) {
    int step = sqlite3_step(s);
    if (step == SQLITE_ROW) {
      *out = sqlite3_column_int(s, 0);
      rc = 1;
    } else if (step != SQLITE_DONE) {
      rc = -1;
    }
  }
  sqlite3_finalize(s);
  return rc;
}

static int table_exists(sqlite3 *db, const char *name) {
  int n = 0;
  int rc = query_int(db, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = ?1",
                     name, &n);
  return rc < 0 ? -1 : n > 0;
}

/* Runs sql with (kind, version) bound to ?1 and ?2. */
static int exec_kind(sqlite3 *db, const char *sql, const char *kind, int version) {
  sqlite3_stmt *s;
  if (sqlite3_prepare_v2(db, sql, -1, &s, NULL) != SQLITE_OK) return -1;
  int rc = sqlite3_bind_text(s, 1, kind, -1, SQLITE_STATIC) == SQLITE_OK &&
                   sqlite3_bind_int(s, 2, version) == SQLITE_OK &&
                   sqlite3_step(s) == SQLITE_DONE
               ? 0
               : -1;
  sqlite3_finalize(s);
  return rc;
}

/* The first table the kind declares: the probe for tables the store made. */
static const char *first_table(const cr_kind_tables *t) {
  if (t->summary_table) return t->summary_table;
  return t->n_rowsets ? t->rowsets[0].table : NULL;
}

/* The kind's migrations the store's own ones already made (a prefix). */
static int legacy_version(sqlite3 *db, const cr_kind_tables *t) {
  int base = 0;
  if (query_int(db, "SELECT store_version FROM kind_schema_legacy", NULL, &base) < 0) return -1;
  const char *probe = first_table(t);
  int exists = probe ? table_exists(db, probe) : 0;
  if (exists <= 0) return exists;
  int v = 0;
  for (size_t i = 0; i < t->n_migrations; i++) {
    const cr_kind_migration *m = &t->migrations[i];
    if (m->store_version <= 0 || m->store_version > base) break;
    v = m->version;
  }
  return v;
}

/* The version applied (a row is made for a kind seen the first time). */
static int applied_version(sqlite3 *db, const cr_kind *k) {
  int v = 0;
  int rc = query_int(db, "SELECT version FROM kind_schema WHERE kind = ?1", k->name, &v);
  if (rc != 0) return rc < 0 ? -1 : v;
  v = legacy_version(db, k->tables);
  if (v < 0 || exec(db, "BEGIN IMMEDIATE") < 0) return -1;
  if (exec_kind(db, "INSERT INTO kind_schema (kind, version) VALUES (?1, ?2)", k->name, v) < 0 ||
      exec(db, "COMMIT") < 0) {
    exec(db, "ROLLBACK");
    return -1;
  }
  if (v > 0) log_info(0, "store: %s tables found at version %d", k->name, v);
  return v;
}

static int migrate_kind(sqlite3 *db, const cr_kind *k, char *err, size_t errlen) {
  const cr_kind_tables *t = k->tables;
  int have = applied_version(db, k);
  if (have < 0) {
    snprintf(err, errlen, "cannot read the schema version of %s: %s", k->name,
             sqlite3_errmsg(db));
    return -1;
  }
  int latest = t->migrations[t->n_migrations - 1].version;
  if (have > latest) {
    snprintf(err, errlen,
             "the database has %s tables at version %d, newer than this creepd knows "
             "(%d); use a newer creepd",
             k->name, have, latest);
    return -1;
  }
  for (size_t i = 0; i < t->n_migrations; i++) {
    const cr_kind_migration *m = &t->migrations[i];
    if (m->version <= have) continue;
    if (exec(db, "BEGIN IMMEDIATE") < 0 || exec(db, m->sql) < 0 ||
        exec_kind(db, "UPDATE kind_schema SET version = ?2 WHERE kind = ?1", k->name,
                  m->version) < 0 ||
        exec(db, "COMMIT") < 0) {
      snprintf(err, errlen, "%s migration %d (%s) failed: %s", k->name, m->version,
               m->description, sqlite3_errmsg(db));
      exec(db, "ROLLBACK");
      return -1;
    }
    log_info(0, "store: applied %s migration %d: %s", k->name, m->version, m->description);
  }
  return 0;
}

int store_kinds_migrate(sqlite3 *db, char *err, size_t errlen) {
  int ready = table_exists(db, "kind_schema");
  if (ready < 0) {
    snprintf(err, errlen, "cannot read the schema: %s", sqlite3_errmsg(db));
    return -1;
  }
  if (!ready) return 0; /* opened at an older store version (tests) */
  kinds_init();
  for (size_t i = 0; i < kinds_count(); i++) {
    const cr_kind *k = kinds_at(i, NULL);
    if (!k->tables || k->tables->n_migrations == 0) continue;
    if (migrate_kind(db, k, err, errlen) < 0) return -1;
  }
  return 0;
}
