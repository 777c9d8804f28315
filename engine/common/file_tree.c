/*
** file_tree: the depth-first removal and the size of a directory tree
** (file_tree.h).
** nftw with FTW_PHYS so that a link inside the tree removes the link, not
** what it points to; FTW_DEPTH so that each directory is empty when its
** turn comes.
*/
#include "file_tree.h"

#include <errno.h>
#include <ftw.h>
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>

static int remove_entry(const char *path, const struct stat *sb, int flag,
                        struct FTW *ftw) {
  (void)sb;
  (void)ftw;
  return flag == FTW_DP ? rmdir(path) : unlink(path);
}

int cr_remove_tree(const char *dir) {
  struct stat st;
  if (lstat(dir, &st) != 0) return errno == ENOENT ? 0 : -1;
  return nftw(dir, remove_entry, 16, FTW_DEPTH | FTW_PHYS) == 0 ? 0 : -1;
}

/* nftw has no user pointer: the sum is the calling thread's. */
static _Thread_local long long tree_sum;

static int add_entry(const char *path, const struct stat *sb, int flag, struct FTW *ftw) {
  (void)path;
  (void)ftw;
  if (flag == FTW_F && S_ISREG(sb->st_mode)) tree_sum += (long long)sb->st_size;
  return 0;
}

long long cr_tree_bytes(const char *dir) {
  struct stat st;
  if (lstat(dir, &st) != 0) return errno == ENOENT ? 0 : -1;
  tree_sum = 0;
  return nftw(dir, add_entry, 16, FTW_PHYS) == 0 ? tree_sum : -1;
}
