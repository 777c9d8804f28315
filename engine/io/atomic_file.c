/*
** atomic_file: temporary-name, fsync, rename, fsync-directory (see
** atomic_file.h).
*/
#include "atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static atomic_uint tmp_counter;

int cr_tmp_path_for(const char *final_path, char *tmp, size_t n) {
  int w = snprintf(tmp, n, "%s.tmp.%ld.%u", final_path, (long)getpid(),
                   atomic_fetch_add(&tmp_counter, 1));
  return (w < 0 || (size_t)w >= n) ? -1 : 0;
}

static int fsync_path(const char *path, int flags) {
  int fd = open(path, flags | O_CLOEXEC);
  if (fd < 0) return -1;
  int rc = fsync(fd);
  close(fd);
  return rc;
}

/* fsync of the directory that holds path. */
static int fsync_dir_of(const char *path) {
  char *copy = strdup(path);
  if (!copy) return -1;
  int rc = fsync_path(dirname(copy), O_RDONLY | O_DIRECTORY);
  free(copy);
  return rc;
}

int cr_file_commit(const char *tmp_path, const char *final_path) {
  if (fsync_path(tmp_path, O_RDONLY) < 0) return -1;
  if (rename(tmp_path, final_path) < 0) return -1;
  return fsync_dir_of(final_path);
}

int cr_rename_durable(const char *from, const char *to) {
  if (rename(from, to) < 0) return -1;
  return fsync_dir_of(to) == 0 && fsync_dir_of(from) == 0 ? 0 : -1;
}

int cr_atomic_begin(cr_atomic *a, const char *path) {
  a->path = path;
  if (cr_tmp_path_for(path, a->tmp, sizeof a->tmp) < 0) {
    a->tmp[0] = '\0';
    return -1;
  }
  return 0;
}

void cr_atomic_abort(cr_atomic *a) {
  int saved = errno;
  if (a->tmp[0]) unlink(a->tmp);
  errno = saved;
}

int cr_atomic_commit(cr_atomic *a) {
  if (cr_file_commit(a->tmp, a->path) == 0) return 0;
  cr_atomic_abort(a);
  return -1;
}

int cr_file_write_atomic(const char *path, const void *data, size_t len) {
  char tmp[4096];
  if (cr_tmp_path_for(path, tmp, sizeof tmp) < 0) return -1;
  int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0640);
  if (fd < 0) return -1;
  const char *p = data;
  while (len > 0) {
    ssize_t w = write(fd, p, len);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) { close(fd); unlink(tmp); return -1; }
    p += w;
    len -= (size_t)w;
  }
  if (close(fd) < 0 || cr_file_commit(tmp, path) < 0) {
    unlink(tmp);
    return -1;
  }
  return 0;
}

int cr_mkdir_p(const char *path) {
  char buf[4096];
  if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf) return -1;
  for (char *p = buf + 1; *p; p++) {
    if (*p != '/') continue;
    *p = '\0';
    if (mkdir(buf, 0750) < 0 && errno != EEXIST) return -1;
    *p = '/';
  }
  if (mkdir(buf, 0750) < 0 && errno != EEXIST) return -1;
  return 0;
}
