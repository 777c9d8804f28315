/*
** h5_scales: HDF5 dimension scales (H5DS) on result arrays (see h5_scales.h).
**
** netCDF-4 readers (xarray's h5netcdf and netcdf4 engines, ncdump) name an
** array's dimensions only through the scales attached to it; an array with
** none is refused by h5netcdf unless the caller asks for made-up names.
*/
#include "h5_scales.h"

#include <hdf5_hl.h>
#include <string.h>

int cr_h5_make_scale(hid_t loc, const char *name) {
  hid_t ds = H5Dopen2(loc, name, H5P_DEFAULT);
  if (ds < 0) return -1;
  int rc = H5DSis_scale(ds) > 0 ? 0 : (H5DSset_scale(ds, name) < 0 ? -1 : 0);
  H5Dclose(ds);
  return rc;
}

int cr_h5_attach_scale(hid_t loc, const char *name, unsigned dim, hid_t scale_loc,
                       const char *scale) {
  hid_t ds = H5Dopen2(loc, name, H5P_DEFAULT);
  hid_t sc = ds < 0 ? -1 : H5Dopen2(scale_loc, scale, H5P_DEFAULT);
  int rc = sc < 0 ? -1 : (H5DSattach_scale(ds, sc, dim) < 0 ? -1 : 0);
  if (sc >= 0) H5Dclose(sc);
  if (ds >= 0) H5Dclose(ds);
  return rc;
}

int cr_h5_scale_along(hid_t g, const char *scale, unsigned dim, const char *const *names) {
  if (cr_h5_make_scale(g, scale) < 0) return -1;
  for (; *names; names++) {
    htri_t here = H5Lexists(g, *names, H5P_DEFAULT);
    if (here < 0 || (here > 0 && cr_h5_attach_scale(g, *names, dim, g, scale) < 0))
      return -1;
  }
  return 0;
}

typedef struct along {
  hid_t scale;
  hsize_t len;
  int rc;
} along;

/* 1D arrays of the scale's length, but never a scale itself. */
static herr_t attach_one(hid_t g, const char *name, const H5L_info_t *info, void *op) {
  (void)info;
  along *a = op;
  hid_t ds = H5Oopen(g, name, H5P_DEFAULT);
  if (ds < 0) {
    a->rc = -1;
    return -1;
  }
  if (H5Iget_type(ds) != H5I_DATASET) {
    H5Oclose(ds);
    return 0;
  }
  hid_t space = H5Dget_space(ds);
  hsize_t dims[2] = {0, 0};
  int rank = space >= 0 ? H5Sget_simple_extent_ndims(space) : -1;
  if (rank == 1) H5Sget_simple_extent_dims(space, dims, NULL);
  if (space >= 0) H5Sclose(space);
  if (rank == 1 && dims[0] == a->len && H5DSis_scale(ds) <= 0 &&
      H5DSattach_scale(ds, a->scale, 0) < 0)
    a->rc = -1;
  H5Oclose(ds);
  return a->rc < 0 ? -1 : 0;
}

int cr_h5_scale_group(hid_t g, const char *scale) {
  if (cr_h5_make_scale(g, scale) < 0) return -1;
  along a = {H5Dopen2(g, scale, H5P_DEFAULT), 0, 0};
  if (a.scale < 0) return -1;
  hid_t space = H5Dget_space(a.scale);
  if (space < 0 || H5Sget_simple_extent_ndims(space) != 1 ||
      H5Sget_simple_extent_dims(space, &a.len, NULL) < 0)
    a.rc = -1;
  if (space >= 0) H5Sclose(space);
  if (a.rc == 0 && H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, NULL, attach_one, &a) < 0)
    a.rc = -1;
  H5Dclose(a.scale);
  return a.rc;
}
