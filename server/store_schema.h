/*
** store_schema: the versioned migrations of creepd.db.  PRAGMA user_version
** holds the last of the store's own migrations applied; each runs once, in
** its own transaction, in order.  Never edit a released migration: append
** one.  The kinds' tables have migrations of their own (cr_kind.tables),
** applied after the store's by store_kinds_migrate (store_kinds.c).
*/
#ifndef CREEPD_STORE_SCHEMA_H
#define CREEPD_STORE_SCHEMA_H

#include <sqlite3.h>
#include <stddef.h>

typedef struct store_migration {
  int version;
  const char *description;
  const char *sql;
} store_migration;

extern const store_migration store_migrations[];
extern const int store_migrations_count;

/* Applies every registered kind's pending migrations (kinds_init() first);
** nothing while the store's own are not all applied.  0, or -1 with err. */
int store_kinds_migrate(sqlite3 *db, char *err, size_t errlen);

#endif
