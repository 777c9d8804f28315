/*
** h5_scales: dimension scales on the arrays of a result file, so that
** xarray (h5netcdf, netCDF4) and ncdump name their dimensions and
** coordinates without help: a 1D coordinate array (x_m, z_m, theta_deg, ...)
** is made a scale named as the array, and attached to the arrays along it.
** Callers hold cr_h5_lock (h5util.h).  All return 0 or -1.
*/
#ifndef CR_H5_SCALES_H
#define CR_H5_SCALES_H

#include <hdf5.h>

/* Makes dataset loc/name a dimension scale named name (idempotent). */
int cr_h5_make_scale(hid_t loc, const char *name);
/* Attaches scale_loc/scale (made a scale first) to dimension dim of loc/name. */
int cr_h5_attach_scale(hid_t loc, const char *name, unsigned dim, hid_t scale_loc,
                       const char *scale);
/* Makes g/scale a scale and attaches it to every other 1D dataset of g with
** its length: the arrays of one profile along its coordinate. */
int cr_h5_scale_group(hid_t g, const char *scale);
/* Makes g/scale a scale and attaches it to dimension dim of each dataset
** of g named in names (NULL terminated) that exists: arrays of one group
** along different coordinates of the same length (a collapse's points and
** its inertial-number points). */
int cr_h5_scale_along(hid_t g, const char *scale, unsigned dim, const char *const *names);

#endif
