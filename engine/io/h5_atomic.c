/*
** h5_atomic: create HDF5 under a temporary name, commit atomically (see
** h5_atomic.h).
*/
#include "h5_atomic.h"

#include "h5util.h"

int cr_h5_atomic_begin(cr_h5_atomic *a, const char *path, cr_error *err) {
  a->fid = -1;
  if (cr_atomic_begin(&a->file, path))
    return cr_error_set(err, CR_EIO, "", "path too long: %s", path);
  cr_h5_lock();
  a->fid = cr_h5_create(a->file.tmp);
  if (a->fid < 0) {
    cr_h5_unlock();
    cr_atomic_abort(&a->file);
    return cr_error_set(err, CR_EIO, "", "cannot create %s", a->file.tmp);
  }
  return 0;
}

int cr_h5_atomic_commit(cr_h5_atomic *a, cr_error *err) {
  herr_t closed = H5Fclose(a->fid);
  a->fid = -1;
  cr_h5_unlock();
  if (closed < 0) {
    cr_atomic_abort(&a->file);
    return cr_error_set(err, CR_EIO, "", "cannot close %s", a->file.tmp);
  }
  if (cr_atomic_commit(&a->file))
    return cr_error_set(err, CR_EIO, "", "cannot commit %s", a->file.path);
  return 0;
}

void cr_h5_atomic_abort(cr_h5_atomic *a) {
  if (a->fid >= 0) H5Fclose(a->fid);
  a->fid = -1;
  cr_h5_unlock();
  cr_atomic_abort(&a->file);
}
