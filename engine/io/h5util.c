/*
** h5util: HDF5 writing and reading helpers (see h5util.h).
*/
#include "h5util.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static pthread_mutex_t h5_mutex = PTHREAD_MUTEX_INITIALIZER;

void cr_h5_lock(void) { pthread_mutex_lock(&h5_mutex); }
void cr_h5_unlock(void) { pthread_mutex_unlock(&h5_mutex); }

void cr_h5_quiet(void) { H5Eset_auto2(H5E_DEFAULT, NULL, NULL); }

hid_t cr_h5_create(const char *path) {
  return H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
}

hid_t cr_h5_open_read(const char *path) {
  return H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
}

hid_t cr_h5_group(hid_t loc, const char *name) {
  return H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
}

/* Variable-length UTF-8, what h5py reads as str (a fixed-length string
** comes back as bytes) and what netCDF-4 writes for text attributes. */
int cr_h5_attr_string(hid_t loc, const char *name, const char *value) {
  hid_t type = H5Tcopy(H5T_C_S1);
  if (type < 0) return -1;
  int rc = -1;
  hid_t space = -1, attr = -1;
  if (H5Tset_size(type, H5T_VARIABLE) >= 0 && H5Tset_cset(type, H5T_CSET_UTF8) >= 0 &&
      (space = H5Screate(H5S_SCALAR)) >= 0 &&
      (attr = H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT)) >= 0)
    rc = H5Awrite(attr, type, &value) >= 0 ? 0 : -1;
  if (attr >= 0) H5Aclose(attr);
  if (space >= 0) H5Sclose(space);
  H5Tclose(type);
  return rc;
}

int cr_h5_attr_double_why(hid_t loc, const char *name, double value, const char *reason) {
  if (cr_h5_attr_double(loc, name, value) < 0) return -1;
  if (!isnan(value) || !reason) return 0;
  char why[128];
  int w = snprintf(why, sizeof why, "%s_reason", name);
  if (w < 0 || (size_t)w >= sizeof why) return -1;
  return cr_h5_attr_string(loc, why, reason);
}

static int attr_scalar(hid_t loc, const char *name, hid_t type,
                       const void *value) {
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t attr = H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  int rc = (attr >= 0 && H5Awrite(attr, type, value) >= 0) ? 0 : -1;
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(space);
  return rc;
}

int cr_h5_attr_double(hid_t loc, const char *name, double value) {
  return attr_scalar(loc, name, H5T_NATIVE_DOUBLE, &value);
}

int cr_h5_attr_int(hid_t loc, const char *name, long long value) {
  return attr_scalar(loc, name, H5T_NATIVE_LLONG, &value);
}

/* Creates loc/name of file type ftype and writes v (memory type mtype). */
static int write_typed(hid_t loc, const char *name, hid_t ftype, hid_t mtype, int rank,
                       const hsize_t *dims, const void *v, const char *units,
                       const char *description) {
  hid_t space = H5Screate_simple(rank, dims, NULL);
  if (space < 0) return -1;
  hid_t ds = H5Dcreate2(loc, name, ftype, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  int rc = -1;
  if (ds >= 0) {
    int empty = 0;
    for (int i = 0; i < rank; i++) empty = empty || dims[i] == 0;
    rc = 0;
    if (!empty && H5Dwrite(ds, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0)
      rc = -1;
    if (rc == 0 && units) rc = cr_h5_attr_string(ds, "units", units);
    /* long_name is the CF name of the same text: xarray and ncview show it */
    if (rc == 0 && description)
      rc = cr_h5_attr_string(ds, "description", description) |
           cr_h5_attr_string(ds, "long_name", description);
    if (H5Dclose(ds) < 0) rc = -1;
  }
  H5Sclose(space);
  return rc;
}

static int write_dataset(hid_t loc, const char *name, hid_t type, int rank,
                         const hsize_t *dims, const void *v, const char *units,
                         const char *description) {
  return write_typed(loc, name, type == H5T_NATIVE_DOUBLE ? H5T_IEEE_F64LE : H5T_STD_I64LE,
                     type, rank, dims, v, units, description);
}

int cr_h5_write_strings(hid_t loc, const char *name, const char *const *v, size_t n,
                        const char *units, const char *description) {
  hid_t type = H5Tcopy(H5T_C_S1);
  if (type < 0) return -1;
  hsize_t dims[1] = {n};
  int rc = H5Tset_size(type, H5T_VARIABLE) < 0 || H5Tset_cset(type, H5T_CSET_UTF8) < 0
               ? -1
               : write_typed(loc, name, type, type, 1, dims, v, units, description);
  H5Tclose(type);
  return rc;
}

int cr_h5_write_doubles(hid_t loc, const char *name, const double *v, size_t n,
                        const char *units, const char *description) {
  hsize_t dims[1] = {n};
  return write_dataset(loc, name, H5T_NATIVE_DOUBLE, 1, dims, v, units,
                       description);
}

int cr_h5_write_doubles_2d(hid_t loc, const char *name, const double *v,
                           size_t n0, size_t n1, const char *units,
                           const char *description) {
  hsize_t dims[2] = {n0, n1};
  return write_dataset(loc, name, H5T_NATIVE_DOUBLE, 2, dims, v, units,
                       description);
}

int cr_h5_write_ints(hid_t loc, const char *name, const long long *v, size_t n,
                     const char *units, const char *description) {
  hsize_t dims[1] = {n};
  return write_dataset(loc, name, H5T_NATIVE_LLONG, 1, dims, v, units,
                       description);
}

static int read_dataset(hid_t loc, const char *name, hid_t memtype,
                        size_t elsize, void **out, size_t *n) {
  *out = NULL;
  *n = 0;
  hid_t ds = H5Dopen2(loc, name, H5P_DEFAULT);
  if (ds < 0) return -1;
  hid_t space = H5Dget_space(ds);
  hssize_t count = space >= 0 ? H5Sget_simple_extent_npoints(space) : -1;
  int rc = -1;
  if (count >= 0) {
    void *buf = malloc((count ? (size_t)count : 1) * elsize);
    if (buf && (count == 0 || H5Dread(ds, memtype, H5S_ALL, H5S_ALL,
                                      H5P_DEFAULT, buf) >= 0)) {
      *out = buf;
      *n = (size_t)count;
      rc = 0;
    } else {
      free(buf);
    }
  }
  if (space >= 0) H5Sclose(space);
  H5Dclose(ds);
  return rc;
}

int cr_h5_read_doubles(hid_t loc, const char *name, double **out, size_t *n) {
  return read_dataset(loc, name, H5T_NATIVE_DOUBLE, sizeof(double),
                      (void **)out, n);
}

int cr_h5_dataset_check(hid_t loc, const char *name, size_t n, char *why,
                        size_t nwhy) {
  hid_t ds = H5Dopen2(loc, name, H5P_DEFAULT);
  if (ds < 0) {
    snprintf(why, nwhy, "dataset %s is missing", name);
    return -1;
  }
  hid_t space = H5Dget_space(ds);
  hssize_t count = space >= 0 ? H5Sget_simple_extent_npoints(space) : -1;
  H5D_space_status_t status = H5D_SPACE_STATUS_ERROR;
  hid_t type = H5Dget_type(ds);
  H5T_class_t cls = type >= 0 ? H5Tget_class(type) : H5T_NO_CLASS;
  size_t width = type >= 0 ? H5Tget_size(type) : 0;
  if (type >= 0) H5Tclose(type);
  int rc = 0;
  if ((cls != H5T_INTEGER && cls != H5T_FLOAT) || width == 0 || width > 8) {
    /* a conversion to a native number allocates n stored values: a type
    ** of 4 GB a value once made one read allocate that (fuzz_packing_h5) */
    snprintf(why, nwhy, "dataset %s does not hold numbers of at most 8 bytes", name);
    rc = -1;
  } else if (count < 0) {
    snprintf(why, nwhy, "dataset %s cannot be read", name);
    rc = -1;
  } else if ((size_t)count != n) {
    snprintf(why, nwhy, "dataset %s holds %lld values, not %zu", name, (long long)count, n);
    rc = -1;
  } else if (n > 0 && (H5Dget_space_status(ds, &status) < 0 ||
                       status != H5D_SPACE_STATUS_ALLOCATED)) {
    /* a fill value costs the sender nothing and the reader n values */
    snprintf(why, nwhy, "dataset %s was never written (only its fill value)", name);
    rc = -1;
  }
  if (space >= 0) H5Sclose(space);
  H5Dclose(ds);
  return rc;
}

int cr_h5_read_exact(hid_t loc, const char *name, hid_t memtype, void *dst, size_t n) {
  char why[160];
  if (cr_h5_dataset_check(loc, name, n, why, sizeof why)) return -1;
  if (n == 0) return 0;
  hid_t ds = H5Dopen2(loc, name, H5P_DEFAULT);
  if (ds < 0) return -1;
  int rc = H5Dread(ds, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, dst) < 0 ? -1 : 0;
  H5Dclose(ds);
  return rc;
}

int cr_h5_read_doubles_exact(hid_t loc, const char *name, double *dst, size_t n) {
  return cr_h5_read_exact(loc, name, H5T_NATIVE_DOUBLE, dst, n);
}

int cr_h5_read_ints(hid_t loc, const char *name, long long **out, size_t *n) {
  return read_dataset(loc, name, H5T_NATIVE_LLONG, sizeof(long long),
                      (void **)out, n);
}

static int read_attr(hid_t loc, const char *name, hid_t type, void *out) {
  hid_t attr = H5Aopen(loc, name, H5P_DEFAULT);
  if (attr < 0) return -1;
  int rc = H5Aread(attr, type, out) >= 0 ? 0 : -1;
  H5Aclose(attr);
  return rc;
}

int cr_h5_read_attr_double(hid_t loc, const char *name, double *out) {
  return read_attr(loc, name, H5T_NATIVE_DOUBLE, out);
}

int cr_h5_read_attr_int(hid_t loc, const char *name, long long *out) {
  return read_attr(loc, name, H5T_NATIVE_LLONG, out);
}

static int read_fixed_string(hid_t attr, size_t size, char *out, size_t n) {
  if (size == 0 || size >= n) return -1;
  hid_t mem = H5Tcopy(H5T_C_S1);
  if (mem < 0) return -1;
  H5Tset_size(mem, size);
  int rc = H5Aread(attr, mem, out) < 0 ? -1 : 0;
  out[size] = '\0';
  H5Tclose(mem);
  return rc;
}

static int read_vlen_string(hid_t attr, hid_t stored, char *out, size_t n) {
  hid_t mem = H5Tget_native_type(stored, H5T_DIR_ASCEND);
  if (mem < 0) return -1;
  char *s = NULL;
  int rc = H5Aread(attr, mem, &s) < 0 || !s ? -1 : 0;
  if (rc == 0) {
    size_t len = strlen(s);
    if (len < n) memcpy(out, s, len + 1);
    else rc = -1;
  }
  if (s) H5free_memory(s);
  H5Tclose(mem);
  return rc;
}

/* Reads a fixed-length string (files of earlier versions) or a
** variable-length one (cr_h5_attr_string's). */
int cr_h5_read_attr_string(hid_t loc, const char *name, char *out, size_t n) {
  hid_t attr = H5Aopen(loc, name, H5P_DEFAULT);
  if (attr < 0) return -1;
  hid_t stored = H5Aget_type(attr);
  int rc = -1;
  if (stored >= 0 && H5Tget_class(stored) == H5T_STRING) {
    if (H5Tis_variable_str(stored) > 0) rc = read_vlen_string(attr, stored, out, n);
    else rc = read_fixed_string(attr, H5Tget_size(stored), out, n);
  }
  if (stored >= 0) H5Tclose(stored);
  H5Aclose(attr);
  return rc;
}
