/*
** atomic_file: make a finished file appear under its final name all at once.
**
** Results and checkpoints are written to "NAME.tmp.<pid>.<n>", fsynced,
** renamed onto NAME, and the directory is fsynced, so that a crash at any
** moment leaves either the old file, or none, or the whole new one.
*/
#ifndef CR_ATOMIC_FILE_H
#define CR_ATOMIC_FILE_H

#include <stddef.h>

/* Writes a unique temporary name next to final_path into tmp (size n). */
int cr_tmp_path_for(const char *final_path, char *tmp, size_t n);
/* fsync(tmp), rename(tmp, final), fsync(dir of final).  0 on success. */
int cr_file_commit(const char *tmp_path, const char *final_path);
/* rename(from, to), then fsync of the directories of both: the move
** survives a power loss.  0 on success (from missing: -1, errno ENOENT). */
int cr_rename_durable(const char *from, const char *to);
/* Writes a whole buffer atomically to path. */
int cr_file_write_atomic(const char *path, const void *data, size_t len);
/* One file being written under a temporary name, for writers that open the
** file themselves (stdio, HDF5: see h5_atomic.h):
**   cr_atomic a;
**   if (cr_atomic_begin(&a, path)) ...path too long...
**   write a.tmp; then cr_atomic_commit(&a) or cr_atomic_abort(&a).
** path must stay valid until commit or abort.  Both leave no temporary
** file behind and keep errno as the failing call set it. */
typedef struct cr_atomic {
  const char *path; /* the final name */
  char tmp[4096];   /* the temporary name next to it */
} cr_atomic;
int cr_atomic_begin(cr_atomic *a, const char *path);
/* cr_file_commit(a->tmp, a->path); on failure removes a->tmp.  0 on success. */
int cr_atomic_commit(cr_atomic *a);
/* Removes a->tmp (the writer has closed it). */
void cr_atomic_abort(cr_atomic *a);
/* mkdir -p (mode 0750). */
int cr_mkdir_p(const char *path);

#endif
