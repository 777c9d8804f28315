/*
** store_packings: the packings table (see store.h; columns in
** docs/daemon.md).  Packings are rare and small rows, so statements are
** prepared per call rather than cached.
*/
#include <stdio.h>
#include <string.h>

#include "store_internal.h"
#include "timeutil.h"

#define PACKING_COLS                                                        \
  "id, source, job_id, format, path, grains, mobile_grains, box_lo_x_m, "   \
  "box_lo_y_m, box_lo_z_m, box_hi_x_m, box_hi_y_m, box_hi_z_m, d_min_m, "   \
  "d_max_m, d_mean_m, bytes, sha256, created_at, owner_id, side_walls"

void store_packing_id_text(int64_t id, char out[PACKING_ID_MAX]) {
  snprintf(out, PACKING_ID_MAX, "pk-%04lld", (long long)id);
}

int store_packing_id_parse(const char *s, size_t n, int64_t *id) {
  if (n < 7 || n > 21 || strncmp(s, "pk-", 3) != 0) return 0;
  int64_t v = 0;
  for (size_t i = 3; i < n; i++) {
    if (s[i] < '0' || s[i] > '9') return 0;
    v = v * 10 + (s[i] - '0');
  }
  char canon[PACKING_ID_MAX];
  store_packing_id_text(v, canon);
  /* One spelling per packing: no "pk-00001" beside "pk-0001". */
  if (v < 1 || strlen(canon) != n || memcmp(canon, s, n) != 0) return 0;
  *id = v;
  return 1;
}

int store_packing_insert_tx(store_conn *c, store_packing *p) {
  sqlite3 *db = c->db;
  static const char sql[] =
      "INSERT INTO packings (source, job_id, format, path, grains, "
      "mobile_grains, box_lo_x_m, box_lo_y_m, box_lo_z_m, box_hi_x_m, "
      "box_hi_y_m, box_hi_z_m, d_min_m, d_max_m, d_mean_m, bytes, sha256, "
      "created_at, owner_id, side_walls) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, "
      "?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, "
      /* a sweep's packing belongs to the sweep's owner */
      "COALESCE(?19, (SELECT owner_id FROM jobs WHERE id = ?2)), ?20)";
  sqlite3_stmt *s;
  if (sqlite3_prepare_v2(db, sql, -1, &s, NULL) != SQLITE_OK) {
    store_log_db_error(db, "insert packing");
    return -1;
  }
  p->created_at_ms = time_now_ms();
  /* SQLite codes chain with || (SQLITE_OK is 0): the first failed bind
  ** stops the chain, and the row is not inserted. */
  int bad = sqlite3_bind_text(s, 1, p->source, -1, SQLITE_STATIC) ||
            (p->job_id > 0 ? sqlite3_bind_int64(s, 2, p->job_id) : sqlite3_bind_null(s, 2)) ||
            sqlite3_bind_text(s, 3, p->format, -1, SQLITE_STATIC) ||
            sqlite3_bind_text(s, 4, p->path, -1, SQLITE_STATIC) ||
            sqlite3_bind_int64(s, 5, p->grains) ||
            sqlite3_bind_int64(s, 6, p->mobile_grains);
  for (int k = 0; !bad && k < 3; k++)
    bad = sqlite3_bind_double(s, 7 + k, p->box_lo_m[k]) ||
          sqlite3_bind_double(s, 10 + k, p->box_hi_m[k]);
  bad = bad || sqlite3_bind_double(s, 13, p->d_min_m) ||
        sqlite3_bind_double(s, 14, p->d_max_m) ||
        sqlite3_bind_double(s, 15, p->d_mean_m) ||
        sqlite3_bind_int64(s, 16, p->bytes) ||
        sqlite3_bind_text(s, 17, p->sha256, -1, SQLITE_STATIC) ||
        sqlite3_bind_int64(s, 18, p->created_at_ms) ||
        (p->owner_id > 0 ? sqlite3_bind_int64(s, 19, p->owner_id) : sqlite3_bind_null(s, 19)) ||
        (p->side_walls[0] ? sqlite3_bind_text(s, 20, p->side_walls, -1, SQLITE_STATIC)
                          : sqlite3_bind_null(s, 20));
  int rc = !bad && sqlite3_step(s) == SQLITE_DONE ? 0 : -1;
  if (rc < 0) store_log_db_error(db, "insert packing");
  else p->id = sqlite3_last_insert_rowid(db);
  sqlite3_finalize(s);
  return rc;
}

static int update_path(sqlite3 *db, const store_packing *p) {
  sqlite3_stmt *s;
  if (sqlite3_prepare_v2(db, "UPDATE packings SET path = ?2 WHERE id = ?1", -1, &s,
                         NULL) != SQLITE_OK) {
    store_log_db_error(db, "packing path");
    return -1;
  }
  int rc = !sqlite3_bind_int64(s, 1, p->id) &&
                   !sqlite3_bind_text(s, 2, p->path, -1, SQLITE_STATIC) &&
                   sqlite3_step(s) == SQLITE_DONE
               ? 0 : -1;
  if (rc < 0) store_log_db_error(db, "packing path");
  sqlite3_finalize(s);
  return rc;
}

int store_packing_insert(store_packing *p, store_place_fn place, void *user) {
  store_conn *c = store_conn_get();
  if (!c || store_tx_begin(c) < 0) return -1;
  int rc = store_packing_insert_tx(c, p);
  /* The file takes its final name while the row is uncommitted: a crash
  ** now leaves a file no row names, which the next packing of that number
  ** (AUTOINCREMENT reuses a rolled-back number) simply replaces. */
  if (rc == 0 && place) rc = place(user, p->id, p) == 0 ? update_path(c->db, p) : -1;
  return store_tx_end(c, rc);
}

static void read_packing(sqlite3_stmt *s, store_packing *p) {
  memset(p, 0, sizeof *p);
  p->id = sqlite3_column_int64(s, 0);
  snprintf(p->source, sizeof p->source, "%s", (const char *)sqlite3_column_text(s, 1));
  p->job_id = sqlite3_column_int64(s, 2);
  snprintf(p->format, sizeof p->format, "%s", (const char *)sqlite3_column_text(s, 3));
  snprintf(p->path, sizeof p->path, "%s", (const char *)sqlite3_column_text(s, 4));
  p->grains = sqlite3_column_int64(s, 5);
  p->mobile_grains = sqlite3_column_int64(s, 6);
  for (int k = 0; k < 3; k++) {
    p->box_lo_m[k] = sqlite3_column_double(s, 7 + k);
    p->box_hi_m[k] = sqlite3_column_double(s, 10 + k);
  }
  p->d_min_m = sqlite3_column_double(s, 13);
  p->d_max_m = sqlite3_column_double(s, 14);
  p->d_mean_m = sqlite3_column_double(s, 15);
  p->bytes = sqlite3_column_int64(s, 16);
  snprintf(p->sha256, sizeof p->sha256, "%s", (const char *)sqlite3_column_text(s, 17));
  p->created_at_ms = sqlite3_column_int64(s, 18);
  p->owner_id = sqlite3_column_int64(s, 19);
  const unsigned char *walls = sqlite3_column_text(s, 20);
  snprintf(p->side_walls, sizeof p->side_walls, "%s", walls ? (const char *)walls : "");
}

static int get_one(const char *where, int64_t key, store_packing *out) {
  sqlite3 *db = store_thread_db();
  if (!db) return -1;
  char sql[512];
  snprintf(sql, sizeof sql, "SELECT " PACKING_COLS " FROM packings WHERE %s ORDER BY id LIMIT 1",
           where);
  sqlite3_stmt *s;
  if (sqlite3_prepare_v2(db, sql, -1, &s, NULL) != SQLITE_OK) {
    store_log_db_error(db, "get packing");
    return -1;
  }
  int rc = sqlite3_bind_int64(s, 1, key), found = 0;
  if (rc == SQLITE_OK) rc = sqlite3_step(s);
  if (rc == SQLITE_ROW) {
    read_packing(s, out);
    found = 1;
  } else if (rc != SQLITE_DONE) {
    store_log_db_error(db, "get packing");
    found = -1;
  }
  sqlite3_finalize(s);
  return found;
}

/* A packing whose purge has begun reads as absent. */
int store_packing_get(int64_t id, store_packing *out) {
  return get_one("id = ?1 AND purge_pending = 0", id, out);
}

int store_packing_of_job(int64_t job_id, store_packing *out) {
  return get_one("job_id = ?1", job_id, out);
}

/* The rows stored before side_walls was recorded (migration 16). */
int store_packings_without_walls(store_packing_fn each, void *user) {
  sqlite3 *db = store_thread_db();
  if (!db) return -1;
  sqlite3_stmt *s;
  if (sqlite3_prepare_v2(db, "SELECT " PACKING_COLS " FROM packings WHERE side_walls IS NULL "
                         "ORDER BY id", -1, &s, NULL) != SQLITE_OK) {
    store_log_db_error(db, "packings without side_walls");
    return -1;
  }
  int rc, n = 0;
  store_packing p;
  while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
    read_packing(s, &p);
    each(user, &p);
    n++;
  }
  if (rc != SQLITE_DONE) store_log_db_error(db, "packings without side_walls");
  sqlite3_finalize(s);
  return rc == SQLITE_DONE ? n : -1;
}

int store_packing_set_walls(int64_t id, const char *walls) {
  sqlite3 *db = store_thread_db();
  if (!db) return -1;
  sqlite3_stmt *s;
  if (sqlite3_prepare_v2(db, "UPDATE packings SET side_walls = ?2 WHERE id = ?1", -1, &s,
                         NULL) != SQLITE_OK) {
    store_log_db_error(db, "packing side_walls");
    return -1;
  }
  int rc = !sqlite3_bind_int64(s, 1, id) && !sqlite3_bind_text(s, 2, walls, -1, SQLITE_STATIC) &&
                   sqlite3_step(s) == SQLITE_DONE
               ? 0 : -1;
  if (rc < 0) store_log_db_error(db, "packing side_walls");
  sqlite3_finalize(s);
  return rc;
}
