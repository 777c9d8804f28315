/*
** h5util: small helpers for writing self-describing HDF5 files.
**
** Every dataset carries "units", "description" and "long_name" (the same
** text, under its CF name) so that h5dump, h5py and xarray users need no
** other document; string attributes are variable-length UTF-8.  All HDF5 calls in creepd go through
** cr_h5_lock()/cr_h5_unlock(): Debian's build is thread-safe, but others (and
** the HL API) are not, and the library serializes internally anyway.
*/
#ifndef CR_H5UTIL_H
#define CR_H5UTIL_H

#include <hdf5.h>
#include <stddef.h>

void cr_h5_lock(void);
void cr_h5_unlock(void);

/* Quiets HDF5's automatic error stack printing (call once at startup). */
void cr_h5_quiet(void);

/* Creates (truncating) a file; returns < 0 on failure. */
hid_t cr_h5_create(const char *path);
hid_t cr_h5_open_read(const char *path);
hid_t cr_h5_group(hid_t loc, const char *name);

int cr_h5_write_doubles(hid_t loc, const char *name, const double *v, size_t n,
                        const char *units, const char *description);
int cr_h5_write_doubles_2d(hid_t loc, const char *name, const double *v,
                           size_t n0, size_t n1, const char *units,
                           const char *description);
int cr_h5_write_ints(hid_t loc, const char *name, const long long *v, size_t n,
                     const char *units, const char *description);
/* n variable-length UTF-8 strings (labels: a coordinate of names). */
int cr_h5_write_strings(hid_t loc, const char *name, const char *const *v, size_t n,
                        const char *units, const char *description);
/* A scalar variable-length UTF-8 string. */
int cr_h5_attr_string(hid_t loc, const char *name, const char *value);
int cr_h5_attr_double(hid_t loc, const char *name, double value);
int cr_h5_attr_int(hid_t loc, const char *name, long long value);
/* A value the engine may leave undetermined: when value is NaN and reason is
** given, also NAME_reason saying why (e.g. "beta_reason": too few flowing
** points).  The one place a NaN of a result gets its reason. */
int cr_h5_attr_double_why(hid_t loc, const char *name, double value, const char *reason);

/* Readers: allocate *out (malloc) and set *n; 0 on success. */
int cr_h5_read_doubles(hid_t loc, const char *name, double **out, size_t *n);
int cr_h5_read_ints(hid_t loc, const char *name, long long **out, size_t *n);
/* Whether dataset name holds exactly n numbers (integer or floating point
** of at most 8 bytes each) and was written (its storage
** allocated: a dataset left at its fill value costs a sender nothing and a
** reader n values); 0, else -1 with the reason in why.  Reads no data and
** allocates nothing, so a file may declare any size. */
int cr_h5_dataset_check(hid_t loc, const char *name, size_t n, char *why,
                        size_t nwhy);
/* A dataset of exactly n values of memtype into dst (caller's), the length
** checked (cr_h5_dataset_check) before anything is read; -1 on any other
** length (a short array means a corrupt file). */
int cr_h5_read_exact(hid_t loc, const char *name, hid_t memtype, void *dst, size_t n);
int cr_h5_read_doubles_exact(hid_t loc, const char *name, double *dst, size_t n);
int cr_h5_read_attr_double(hid_t loc, const char *name, double *out);
int cr_h5_read_attr_int(hid_t loc, const char *name, long long *out);
/* A string attribute into out (n bytes, NUL-terminated); fails when the
** stored string does not fit rather than truncating it. */
int cr_h5_read_attr_string(hid_t loc, const char *name, char *out, size_t n);

#endif
