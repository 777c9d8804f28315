/*
** disk_health: checks of the data directory (see disk_health.h).  Each
** check is a few system calls (stat, statvfs, access), cheap enough for
** every health request and submission, so that a fault is seen by the next
** request rather than by a poll some seconds later.
*/
#include "disk_health.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include "datadir.h"
#include "http_errors.h"
#include "json_build.h"
#include "outcomes.h"

static struct {
  char dir[1024], db[1200];
  dev_t dir_dev, db_dev;
  ino_t dir_ino, db_ino;
  uint64_t min_free_bytes;
  int ready;
} watched;

int disk_health_init(const char *data_dir, uint64_t min_free_bytes) {
  struct stat d, b;
  snprintf(watched.dir, sizeof watched.dir, "%s", data_dir);
  datadir_db_path(data_dir, watched.db, sizeof watched.db);
  if (stat(watched.dir, &d) < 0 || stat(watched.db, &b) < 0) return -1;
  watched.dir_dev = d.st_dev;
  watched.dir_ino = d.st_ino;
  watched.db_dev = b.st_dev;
  watched.db_ino = b.st_ino;
  watched.min_free_bytes = min_free_bytes;
  watched.ready = 1;
  return 0;
}

uint64_t disk_health_min_free_bytes(void) { return watched.min_free_bytes; }

const char *disk_problem_name(disk_problem p) {
  static const char *const names[] = {"ok", "not_writable", "low_space", "replaced",
                                      "outcomes_pending"};
  return (unsigned)p < sizeof names / sizeof names[0] ? names[p] : "unknown";
}

static int same_file(const char *path, dev_t dev, ino_t ino) {
  struct stat st;
  return stat(path, &st) == 0 && st.st_dev == dev && st.st_ino == ino;
}

static void set(disk_status *out, disk_problem p, const char *fmt, const char *arg) {
  out->problem = p;
  snprintf(out->message, sizeof out->message, fmt, arg);
}

void disk_health_check(disk_status *out) {
  out->problem = DISK_OK;
  out->free_bytes = -1;
  out->message[0] = '\0';
  if (!watched.ready) return;
  if (!same_file(watched.dir, watched.dir_dev, watched.dir_ino) ||
      !same_file(watched.db, watched.db_dev, watched.db_ino)) {
    set(out, DISK_REPLACED, "%s", "the data directory or its database is no longer the one "
        "creepd opened (deleted or replaced); restart creepd on a sound directory");
    return;
  }
  struct statvfs vfs;
  if (statvfs(watched.dir, &vfs) < 0) {
    set(out, DISK_NOT_WRITABLE, "the data directory cannot be examined: %s", strerror(errno));
    return;
  }
  out->free_bytes = (int64_t)((uint64_t)vfs.f_bavail * vfs.f_frsize);
  if ((vfs.f_flag & ST_RDONLY) || access(watched.dir, W_OK) < 0) {
    set(out, DISK_NOT_WRITABLE, "the data directory is not writable: %s",
        (vfs.f_flag & ST_RDONLY) ? "read-only file system" : strerror(errno));
    return;
  }
  if ((uint64_t)out->free_bytes < watched.min_free_bytes) {
    out->problem = DISK_LOW_SPACE;
    snprintf(out->message, sizeof out->message,
             "the data directory's file system has %lld bytes free, under min_free_bytes = %llu",
             (long long)out->free_bytes, (unsigned long long)watched.min_free_bytes);
    return;
  }
  int pending = outcomes_pending();
  if (pending > 0) {
    out->problem = DISK_OUTCOMES_PENDING;
    snprintf(out->message, sizeof out->message,
             "%d job outcome(s) could not be stored yet; retrying", pending);
  }
}

int disk_health_refuse(api_response *rs, const char *what) {
  disk_status st;
  disk_health_check(&st);
  if (st.problem == DISK_OK) return 0;
  if (st.problem == DISK_LOW_SPACE) {
    api_error(rs, 507, "insufficient_storage", NULL, "%s refused: %s", what, st.message);
    json_t *e = json_object_get(rs->json, "error");
    int ok = e != NULL;
    cr_json_set(e, "limit", json_string("min_free_bytes"), &ok);
    cr_json_set(e, "limit_value", json_integer((json_int_t)watched.min_free_bytes), &ok);
    if (!ok) api_error(rs, 500, "internal_error", NULL, "out of memory");
    return -1;
  }
  api_error(rs, 503, "unavailable", NULL, "%s refused: %s", what, st.message);
  rs->retry_after_s = api_cfg()->retry_after_s > 0 ? api_cfg()->retry_after_s : 30;
  return -1;
}
