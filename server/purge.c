/*
** purge: files and rows of a purge, in the crash-safe order of purge.h.
*/
#include "purge.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "atomic_file.h"
#include "file_tree.h"
#include "log.h"

/* Step 2: DATA/rel -> DATA/trash/name (nothing to move is fine).  A trash
** entry of that name is a previous crash's, removed first. */
static int to_trash(const char *data_dir, const char *rel, const char *name, char *trash,
                    size_t n) {
  char dir[1200], from[1200];
  snprintf(dir, sizeof dir, "%s/" TRASH_DIR, data_dir);
  snprintf(trash, n, "%s/%s", dir, name);
  snprintf(from, sizeof from, "%s/%s", data_dir, rel);
  if (mkdir(dir, 0750) < 0 && errno != EEXIST) return -1;
  struct stat st;
  if (lstat(from, &st) < 0) return errno == ENOENT ? 0 : -1;
  if (cr_remove_tree(trash) < 0) return -1;
  return cr_rename_durable(from, trash);
}

/* Step 4; a failure leaves the entry to the next start (logged). */
static void empty_trash_entry(int64_t id, const char *trash) {
  if (cr_remove_tree(trash) < 0)
    log_warn(id, "purge: cannot remove %s: %s (the next start will)", trash, strerror(errno));
}

/* Steps 2 to 4 of a purge whose step 1 is committed. */
static int job_files_and_rows(const char *data_dir, int64_t id) {
  char rel[64], name[64], trash[1300];
  snprintf(rel, sizeof rel, "results/%lld", (long long)id);
  snprintf(name, sizeof name, "job-%lld", (long long)id);
  if (to_trash(data_dir, rel, name, trash, sizeof trash) < 0) {
    log_error(id, "purge: cannot move %s/%s to the trash: %s; the next start finishes the purge",
              data_dir, rel, strerror(errno));
    return -1;
  }
  if (store_purge_finish(id) < 0) return -1;
  empty_trash_entry(id, trash);
  return 0;
}

int purge_job(const char *data_dir, int64_t id, purge_mode mode, purge_outcome *out,
              int64_t *reused_by) {
  if (store_purge_begin(id, mode, out, reused_by) < 0) return -1;
  if (*out == PURGE_BEGUN) job_files_and_rows(data_dir, id);
  return 0;
}

/* Steps 2 to 4 for an uploaded packing whose file is DATA/rel. */
static int packing_files_and_rows(const char *data_dir, int64_t id, const char *rel) {
  char name[64], trash[1300];
  snprintf(name, sizeof name, "pk-%lld.h5", (long long)id);
  if (rel[0] && to_trash(data_dir, rel, name, trash, sizeof trash) < 0) {
    log_error(0, "purge: cannot move %s/%s to the trash: %s; the next start finishes the purge",
              data_dir, rel, strerror(errno));
    return -1;
  }
  if (store_packing_purge_finish(id) < 0) return -1;
  if (rel[0]) empty_trash_entry(0, trash);
  return 0;
}

int purge_packing(const char *data_dir, int64_t id) {
  char rel[256];
  int found = store_packing_purge_begin(id, rel);
  if (found == 1) packing_files_and_rows(data_dir, id, rel);
  return found;
}

/* After a crash: whatever DATA/trash still holds belongs to purges whose
** rows are gone (or, by now, finished above). */
static int empty_trash(const char *data_dir) {
  char dir[1200];
  snprintf(dir, sizeof dir, "%s/" TRASH_DIR, data_dir);
  DIR *d = opendir(dir);
  if (!d) return errno == ENOENT ? 0 : -1;
  struct dirent *e;
  int rc = 0;
  while ((e = readdir(d)) != NULL) {
    if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
    char path[1500];
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    if (cr_remove_tree(path) < 0) {
      log_warn(0, "purge: cannot remove %s: %s", path, strerror(errno));
      rc = -1;
    }
  }
  closedir(d);
  return rc;
}

int purge_recover(const char *data_dir) {
  int64_t *ids;
  size_t n, done = 0;
  if (store_purge_pending(&ids, &n) < 0) return -1;
  for (size_t i = 0; i < n; i++)
    if (job_files_and_rows(data_dir, ids[i]) == 0) done++;
  free(ids);
  if (store_packing_purge_pending(&ids, &n) < 0) return -1;
  for (size_t i = 0; i < n; i++) {
    char idtext[PACKING_ID_MAX], rel[256];
    store_packing_id_text(ids[i], idtext);
    snprintf(rel, sizeof rel, "packings/%s.h5", idtext);
    if (packing_files_and_rows(data_dir, ids[i], rel) == 0) done++;
  }
  free(ids);
  if (done > 0) log_info(0, "purge: finished %zu purge(s) a stop had interrupted", done);
  empty_trash(data_dir);
  return (int)done;
}
