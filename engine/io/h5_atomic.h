/*
** h5_atomic: an HDF5 file that appears under its final name only when it
** is whole (checkpoints, packings, a sweep angle's result and checkpoint).
**
**   cr_h5_atomic a;
**   if (cr_h5_atomic_begin(&a, path, err)) return err->code;
**   ... write into a.fid (cr_h5_lock is held) ...
**   if (failed) { cr_h5_atomic_abort(&a); return ...; }
**   return cr_h5_atomic_commit(&a, err);
**
** The file is created as path's temporary name (atomic_file.h) under
** cr_h5_lock; commit closes it, releases the lock, then fsyncs it, renames
** it onto path and fsyncs the directory, so a crash at any moment leaves
** the old file, none, or the whole new one.  Every failure releases the
** lock and removes the temporary; path itself is never partly written.
*/
#ifndef CR_H5_ATOMIC_H
#define CR_H5_ATOMIC_H

#include <hdf5.h>

#include "atomic_file.h"
#include "cr_error.h"

typedef struct cr_h5_atomic {
  cr_atomic file;
  hid_t fid; /* the open temporary file, < 0 once closed */
} cr_h5_atomic;

/* 0 with a->fid open and cr_h5_lock held; else CR_EIO with err set ("path
** too long: PATH", "cannot create TMP"), the lock released, nothing left. */
int cr_h5_atomic_begin(cr_h5_atomic *a, const char *path, cr_error *err);
/* 0 with the file at its final name; else CR_EIO ("cannot close TMP",
** "cannot commit PATH") and no temporary left.  Releases the lock. */
int cr_h5_atomic_commit(cr_h5_atomic *a, cr_error *err);
/* Closes and removes the temporary and releases the lock (the writer
** failed; its err is left as it is). */
void cr_h5_atomic_abort(cr_h5_atomic *a);

#endif
