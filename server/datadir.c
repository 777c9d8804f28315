/*
** datadir: layout, lock file and start-up clean-up of temporary files (see datadir.h).
*/
#include "datadir.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/file.h>
#include <unistd.h>

#include <sys/stat.h>

#include "atomic_file.h"
#include "log.h"
#include "job_runner.h"
#include "store.h"
#include "worker.h"

void datadir_db_path(const char *dir, char *out, size_t n) {
  snprintf(out, n, "%s/creepd.db", dir);
}

int datadir_open_store(const char *data_dir, int sync_full, int create, const char *who) {
  if (create && mkdir(data_dir, 0750) < 0 && errno != EEXIST) {
    fprintf(stderr, "%s: cannot create %s: %s\n", who, data_dir, strerror(errno));
    return -1;
  }
  char db[1200], err[1024];
  datadir_db_path(data_dir, db, sizeof db);
  if (!create && access(db, F_OK) != 0) {
    fprintf(stderr, "%s: no database at %s (--data-dir DIR?)\n", who, db);
    return -1;
  }
  if (store_open(db, sync_full, 0, err, sizeof err) < 0) {
    fprintf(stderr, "%s: %s: %s\n", who, db, err);
    return -1;
  }
  return 0;
}

int datadir_open(const char *dir, char *err, size_t errlen) {
  char path[1200];
  snprintf(path, sizeof path, "%s/results", dir);
  if (cr_mkdir_p(path) < 0) {
    snprintf(err, errlen, "cannot create %s: %s", path, strerror(errno));
    return -1;
  }
  snprintf(path, sizeof path, "%s/creepd.lock", dir);
  int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0640);
  if (fd < 0) {
    snprintf(err, errlen, "cannot open %s: %s", path, strerror(errno));
    return -1;
  }
  if (flock(fd, LOCK_EX | LOCK_NB) < 0) {
    char info[128] = "";
    ssize_t r = pread(fd, info, sizeof info - 1, 0);
    info[r > 0 ? r : 0] = '\0';
    for (char *p = info; *p; p++)
      if (*p == '\n') *p = ' ';
    snprintf(err, errlen, "another creepd uses %s (%s)", dir, info[0] ? info : "lock held");
    close(fd);
    return -1;
  }
  return fd;
}

int datadir_write_lock_info(int fd, const char *listen, int port) {
  char text[256];
  int n = snprintf(text, sizeof text, "pid=%ld\nlisten=%s\nport=%d\n", (long)getpid(),
                   listen, port);
  if (ftruncate(fd, 0) < 0 || pwrite(fd, text, (size_t)n, 0) != n) return -1;
  return 0;
}

void datadir_close(int fd) {
  if (fd < 0) return;
  flock(fd, LOCK_UN);
  close(fd);
}

void datadir_clean_job(int64_t job_id, void *dir) {
  char rel[64], path[1200];
  worker_result_rel_dir(job_id, rel, sizeof rel);
  snprintf(path, sizeof path, "%s/%s", (const char *)dir, rel);
  int n = result_remove_stale_tmp(path);
  if (n > 0) log_info(job_id, "removed %d temporary file(s) of the interrupted run", n);
  else if (n < 0) log_warn(job_id, "cannot clean %s: %s", path, strerror(errno));
}
