/*
** gc: orphaned files (see gc.h).  A result directory results/<id> is kept
** while job <id> exists and is neither being purged nor a tombstone (a
** failed job's directory too: its files say why it failed); anything else
** there is an orphan (no such job, a crash between a purge's steps).
*/
#include "gc.h"

#include <dirent.h>
#include <errno.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "config.h"
#include "datadir.h"
#include "file_tree.h"
#include "log.h"
#include "purge.h"
#include "store_internal.h"

typedef struct gc_run {
  const char *data_dir;
  int dry_run;
  long long files, bytes;
  int failed;
} gc_run;

/* 1 if what the query finds for key keeps the entry, 0 not, -1 error. */
static int kept_by(const char *sql, const char *key) {
  sqlite3 *db = store_thread_db();
  sqlite3_stmt *s = NULL;
  if (!db || sqlite3_prepare_v2(db, sql, -1, &s, NULL) != SQLITE_OK) {
    if (db) store_log_db_error(db, sql);
    return -1;
  }
  int rc = sqlite3_bind_text(s, 1, key, -1, SQLITE_STATIC);
  if (rc == SQLITE_OK) rc = sqlite3_step(s);
  int kept = rc == SQLITE_ROW ? 1 : rc == SQLITE_DONE ? 0 : -1;
  if (kept < 0) store_log_db_error(db, "gc");
  sqlite3_finalize(s);
  return kept;
}

static int result_kept(const char *name) {
  for (const char *p = name; *p; p++)
    if (*p < '0' || *p > '9') return 0;
  return kept_by("SELECT 1 FROM jobs WHERE id = CAST(?1 AS INTEGER) AND purge_pending = 0 "
                 "AND purged_at IS NULL", name);
}

static int packing_kept(const char *name) {
  return kept_by("SELECT 1 FROM packings WHERE path = 'packings/' || ?1 AND purge_pending = 0",
                 name);
}

static int trash_kept(const char *name) {
  (void)name;
  return 0;
}

static void reclaim(gc_run *g, const char *rel, const char *path) {
  long long bytes = cr_tree_bytes(path);
  printf("%s %s/%s (%lld bytes)\n", g->dry_run ? "orphan" : "removed", g->data_dir, rel,
         bytes > 0 ? bytes : 0);
  g->files++;
  g->bytes += bytes > 0 ? bytes : 0;
  if (!g->dry_run && cr_remove_tree(path) < 0) {
    fprintf(stderr, "creepd gc: cannot remove %s: %s\n", path, strerror(errno));
    g->failed = 1;
  }
}

/* Every entry of DATA/sub that kept() does not keep. */
static void sweep_dir(gc_run *g, const char *sub, int (*kept)(const char *)) {
  char dir[1200];
  snprintf(dir, sizeof dir, "%s/%s", g->data_dir, sub);
  DIR *d = opendir(dir);
  if (!d) {
    if (errno != ENOENT) {
      fprintf(stderr, "creepd gc: %s: %s\n", dir, strerror(errno));
      g->failed = 1;
    }
    return;
  }
  struct dirent *e;
  while ((e = readdir(d)) != NULL) {
    const char *name = e->d_name;
    if (strcmp(name, ".") == 0 || strcmp(name, "..") == 0 || strstr(name, ".tmp.")) continue;
    int k = kept(name);
    if (k < 0) g->failed = 1;
    if (k != 0) continue;
    char rel[600], path[1900];
    snprintf(rel, sizeof rel, "%s/%s", sub, name);
    snprintf(path, sizeof path, "%s/%s", dir, name);
    reclaim(g, rel, path);
  }
  closedir(d);
}

static int usage(void) {
  fprintf(stderr, "usage: creepd gc [--data-dir DIR] [--config FILE] [--dry-run]\n"
                  "  reports (and, without --dry-run, removes) the files of the data\n"
                  "  directory that no job or packing owns\n");
  return 2;
}

int gc_main(int argc, char **argv) {
  creepd_config cfg;
  config_defaults(&cfg);
  int dry_run = 0;
  char err[1024];
  for (int i = 1; i < argc; i++) {
    int rc = 0;
    if (strcmp(argv[i], "--dry-run") == 0) dry_run = 1;
    else if (strcmp(argv[i], "--data-dir") == 0 && i + 1 < argc)
      rc = config_set(&cfg, "data_dir", argv[++i], err, sizeof err);
    else if (strcmp(argv[i], "--config") == 0 && i + 1 < argc)
      rc = config_load_file(&cfg, argv[++i], err, sizeof err);
    else return usage();
    if (rc < 0) {
      fprintf(stderr, "creepd gc: %s\n", err);
      return 2;
    }
  }
  log_set_level(LOG_WARN);
  if (datadir_open_store(cfg.data_dir, cfg.db_sync_full, 0, "creepd gc") < 0) return 1;
  gc_run g = {cfg.data_dir, dry_run, 0, 0, 0};
  sweep_dir(&g, "results", result_kept);
  sweep_dir(&g, "packings", packing_kept);
  sweep_dir(&g, TRASH_DIR, trash_kept);
  store_close();
  printf("%s %lld orphan(s), %lld bytes\n", dry_run ? "found" : "reclaimed", g.files, g.bytes);
  return g.failed ? 1 : 0;
}
