/*
** test_h5_atomic: the atomic HDF5 writer (engine/io/h5_atomic.h) and the
** plain-file form under it (cr_atomic, atomic_file.h).  A committed file is
** whole at its final name; an aborted or failed one leaves no temporary and
** does not touch an existing file there; every failure releases the HDF5
** lock (the next begin would deadlock otherwise).  Runs as any user, root
** included: the "unwritable" directories are paths that cannot be
** directories (a regular file on the way, a missing parent).
*/
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "atomic_file.h"
#include "check.h"
#include "h5_atomic.h"
#include "h5util.h"

static char root[256];

/* Number of entries of dir whose name contains ".tmp.". */
static int count_tmp(const char *dir) {
  DIR *d = opendir(dir);
  if (!d) return -1;
  int n = 0;
  struct dirent *e;
  while ((e = readdir(d)))
    if (strstr(e->d_name, ".tmp.")) n++;
  closedir(d);
  return n;
}

static long long read_step(const char *path) {
  cr_h5_lock();
  hid_t f = cr_h5_open_read(path);
  long long step = -1;
  if (f >= 0) {
    if (cr_h5_read_attr_int(f, "step", &step) < 0) step = -2;
    H5Fclose(f);
  }
  cr_h5_unlock();
  return step;
}

static int write_step(const char *path, long long step, cr_error *err) {
  cr_h5_atomic a;
  if (cr_h5_atomic_begin(&a, path, err)) return err->code;
  if (cr_h5_attr_int(a.fid, "step", step) < 0) {
    cr_h5_atomic_abort(&a);
    return cr_error_set(err, CR_EIO, "", "attr");
  }
  return cr_h5_atomic_commit(&a, err);
}

static void test_commit(void) {
  char path[512];
  snprintf(path, sizeof path, "%s/a.h5", root);
  cr_error err = {0};
  CHECK_INT(write_step(path, 7, &err), 0);
  CHECK_INT(read_step(path), 7);
  CHECK_INT(count_tmp(root), 0);
  /* A second commit replaces the file whole. */
  CHECK_INT(write_step(path, 8, &err), 0);
  CHECK_INT(read_step(path), 8);
  CHECK_INT(count_tmp(root), 0);
}

static void test_abort_keeps_old(void) {
  char path[512];
  snprintf(path, sizeof path, "%s/a.h5", root);
  cr_error err = {0};
  cr_h5_atomic a;
  CHECK_INT(cr_h5_atomic_begin(&a, path, &err), 0);
  CHECK(a.fid >= 0);
  CHECK_INT(cr_h5_attr_int(a.fid, "step", 99), 0);
  CHECK_INT(count_tmp(root), 1); /* the temporary exists while writing */
  cr_h5_atomic_abort(&a);
  CHECK_INT(count_tmp(root), 0);
  CHECK_INT(read_step(path), 8); /* the old file, untouched */
}

static void test_unwritable_dir(void) {
  char file[512], path[600];
  snprintf(file, sizeof file, "%s/plain", root);
  FILE *f = fopen(file, "w");
  CHECK(f != NULL);
  if (f) fclose(f);
  cr_error err = {0};
  /* A regular file where a directory should be: ENOTDIR for root too. */
  snprintf(path, sizeof path, "%s/x.h5", file);
  CHECK_INT(write_step(path, 1, &err), CR_EIO);
  CHECK_HAS(err.message, "cannot create");
  /* A missing directory. */
  cr_error err2 = {0};
  snprintf(path, sizeof path, "%s/missing/x.h5", root);
  CHECK_INT(write_step(path, 1, &err2), CR_EIO);
  CHECK_HAS(err2.message, "cannot create");
  CHECK_INT(count_tmp(root), 0);
  CHECK(access(path, F_OK) != 0);
}

static void test_path_too_long(void) {
  char *path = malloc(5000);
  CHECK(path != NULL);
  if (!path) return;
  memset(path, 'a', 4999);
  path[0] = '/';
  path[4999] = '\0';
  cr_error err = {0};
  CHECK_INT(write_step(path, 1, &err), CR_EIO);
  CHECK_HAS(err.message, "path too long");
  free(path);
}

/* The rename fails (the final name is a non-empty directory): the commit
** reports it, the temporary is gone, the directory is still there. */
static void test_commit_fails(void) {
  char path[512], inner[600];
  snprintf(path, sizeof path, "%s/busy.h5", root);
  CHECK_INT(mkdir(path, 0750), 0);
  snprintf(inner, sizeof inner, "%s/keep", path);
  FILE *f = fopen(inner, "w");
  CHECK(f != NULL);
  if (f) fclose(f);
  cr_error err = {0};
  CHECK_INT(write_step(path, 3, &err), CR_EIO);
  CHECK_HAS(err.message, "cannot commit");
  CHECK_INT(count_tmp(root), 0);
  struct stat st;
  CHECK(stat(inner, &st) == 0);
  /* The plain-file form: same rules. */
  cr_atomic a;
  CHECK_INT(cr_atomic_begin(&a, path), 0);
  f = fopen(a.tmp, "w");
  CHECK(f != NULL);
  if (f) {
    fputs("x\n", f);
    fclose(f);
  }
  CHECK_INT(cr_atomic_commit(&a), -1);
  CHECK_INT(count_tmp(root), 0);
  CHECK(stat(inner, &st) == 0);
}

static void test_plain_commit_and_abort(void) {
  char path[512];
  snprintf(path, sizeof path, "%s/p.txt", root);
  cr_atomic a;
  CHECK_INT(cr_atomic_begin(&a, path), 0);
  FILE *f = fopen(a.tmp, "w");
  CHECK(f != NULL);
  if (f) {
    fputs("one\n", f);
    fclose(f);
  }
  CHECK(access(path, F_OK) != 0); /* nothing at the final name yet */
  CHECK_INT(cr_atomic_commit(&a), 0);
  CHECK(access(path, F_OK) == 0);
  CHECK_INT(cr_atomic_begin(&a, path), 0);
  f = fopen(a.tmp, "w");
  if (f) fclose(f);
  cr_atomic_abort(&a);
  CHECK_INT(count_tmp(root), 0);
  char buf[16] = {0};
  f = fopen(path, "r");
  CHECK(f && fgets(buf, sizeof buf, f));
  if (f) fclose(f);
  CHECK_STR(buf, "one\n");
}

static int remove_all(const char *dir) {
  char cmd[400];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  return system(cmd);
}

int main(void) {
  cr_h5_quiet();
  snprintf(root, sizeof root, "/tmp/test_h5_atomic.XXXXXX");
  if (!mkdtemp(root)) {
    perror("mkdtemp");
    return 1;
  }
  test_commit();
  test_abort_keeps_old();
  test_unwritable_dir();
  test_path_too_long();
  test_commit_fails();
  test_plain_commit_and_abort();
  /* Every failure above released the lock: taking it here would hang. */
  cr_h5_lock();
  cr_h5_unlock();
  remove_all(root);
  return check_report("test_h5_atomic");
}
