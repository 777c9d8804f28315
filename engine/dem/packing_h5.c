/*
** packing_h5: a packing (dem_state) as HDF5 datasets (dem.h).
**
** Layout of a packing group (every dataset has units and description):
**   id (n), type (n), radius (n), mass (n), position (n x 3),
**   image (n x 3), velocity (n x 3), omega (n x 3); attributes box_lo[3]
**   and box_hi[3] as box_lo_x ... box_hi_z, n_grains.  id is the grains'
**   dimension scale and axis (the strings "x", "y", "z") the vectors'
**   second one (engine/io/h5_scales.h).
** The checkpoint writes the same group plus forces and torques.  A packing
** file's group also carries the summary (dem.h) as attributes summary_n,
** summary_n_mobile, summary_r_min_m, summary_r_max_m,
** summary_mobile_d_mean_m, summary_density_r_min_kg_m3, the fastest
** grains (summary_speed_max_m_s and _id, summary_spin_speed_max_m_s and
** _id: the surface speed of a spin), the grain of the shortest Rayleigh
** time (summary_rayleigh_r_m, summary_rayleigh_density_kg_m3), and what it
** was built for in y: side_walls ("none", "flat", "rough") and lammps_boundary
** ("p p fm" or "p f fm"), the boundary text saying the same in words.
*/
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dem.h"
#include "dem_h5.h"
#include "h5_atomic.h"
#include "h5_scales.h"
#include "h5util.h"

int dem_h5_write_ll_2d(hid_t loc, const char *name, const long long *v,
                       size_t n0, size_t n1, const char *units,
                       const char *description) {
  hsize_t dims[2] = {n0, n1};
  hid_t space = H5Screate_simple(2, dims, NULL);
  if (space < 0) return -1;
  hid_t ds = H5Dcreate2(loc, name, H5T_STD_I64LE, space, H5P_DEFAULT,
                        H5P_DEFAULT, H5P_DEFAULT);
  int rc = -1;
  if (ds >= 0) {
    rc = 0;
    if (n0 * n1 != 0 &&
        H5Dwrite(ds, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0)
      rc = -1;
    if (!rc && units) rc = cr_h5_attr_string(ds, "units", units);
    if (!rc && description) rc = cr_h5_attr_string(ds, "description", description);
    H5Dclose(ds);
  }
  H5Sclose(space);
  return rc;
}

/* Interleaves three arrays into n x 3. */
static double *pack3(const double *a, const double *b, const double *c,
                     size_t n) {
  double *o = malloc((3 * n + 1) * sizeof *o);
  if (!o) return NULL;
  for (size_t i = 0; i < n; i++) {
    o[3 * i] = a[i];
    o[3 * i + 1] = b[i];
    o[3 * i + 2] = c[i];
  }
  return o;
}

int dem_h5_write_vec3(hid_t loc, const char *name, const double *a,
                      const double *b, const double *c, size_t n,
                      const char *units, const char *description) {
  double *o = pack3(a, b, c, n);
  if (!o) return -1;
  int rc = cr_h5_write_doubles_2d(loc, name, o, n, 3, units, description);
  free(o);
  return rc;
}

int dem_h5_read_vec3(hid_t loc, const char *name, double *a, double *b,
                     double *c, size_t n) {
  double *v = malloc((3 * n + 1) * sizeof *v);
  if (!v) return -1;
  int rc = cr_h5_read_exact(loc, name, H5T_NATIVE_DOUBLE, v, 3 * n);
  for (size_t i = 0; i < n && !rc; i++) {
    a[i] = v[3 * i];
    b[i] = v[3 * i + 1];
    c[i] = v[3 * i + 2];
  }
  free(v);
  return rc;
}

static const char *const axis[3] = {"x", "y", "z"};

/* The box attributes box_lo_x ... box_hi_z; non-zero when one is missing. */
static int read_box(hid_t loc, double lo[3], double hi[3]) {
  int rc = 0;
  for (int d = 0; d < 3 && !rc; d++) {
    char name[32];
    snprintf(name, sizeof name, "box_lo_%s", axis[d]);
    rc = cr_h5_read_attr_double(loc, name, &lo[d]);
    snprintf(name, sizeof name, "box_hi_%s", axis[d]);
    if (!rc) rc = cr_h5_read_attr_double(loc, name, &hi[d]);
  }
  return rc;
}

/* Dimension scales: grains along id (their LAMMPS ids), vectors along
** axis ("x", "y", "z"), so xarray names the dims of a packing group. */
static int scale_packing(hid_t loc) {
  static const char *const per_grain[] = {"type", "radius", "mass", "position", "image",
                                          "velocity", "omega", NULL};
  static const char *const vectors[] = {"position", "image", "velocity", "omega", NULL};
  return cr_h5_write_strings(loc, "axis", axis, 3, "1", "vector component") ||
         cr_h5_scale_along(loc, "id", 0, per_grain) ||
         cr_h5_scale_along(loc, "axis", 1, vectors)
             ? -1
             : 0;
}

int dem_packing_write_h5_loc(hid_t loc, const dem_state *s, cr_error *err) {
  size_t n = s->n;
  long long *buf = malloc((3 * n + 1) * sizeof *buf);
  if (!buf) return cr_error_set(err, CR_ENOMEM, "", "out of memory");
  int rc = cr_h5_attr_int(loc, "n_grains", (long long)n);
  for (int d = 0; d < 3 && !rc; d++) {
    char name[32];
    snprintf(name, sizeof name, "box_lo_%s", axis[d]);
    rc = cr_h5_attr_double(loc, name, s->lo[d]);
    snprintf(name, sizeof name, "box_hi_%s", axis[d]);
    if (!rc) rc = cr_h5_attr_double(loc, name, s->hi[d]);
  }
  if (!rc)
    rc = cr_h5_attr_string(loc, "boundary",
                           "x, y periodic; z open above a floor at box_lo_z");
  if (!rc) rc = cr_h5_write_ints(loc, "id", s->id, n, "1", "LAMMPS atom id");
  for (size_t i = 0; i < n; i++) buf[i] = s->type[i];
  if (!rc)
    rc = cr_h5_write_ints(loc, "type", buf, n, "1",
                          "LAMMPS atom type: 1 mobile, 2 frozen base");
  if (!rc) rc = cr_h5_write_doubles(loc, "radius", s->radius, n, "m", "radius");
  if (!rc) rc = cr_h5_write_doubles(loc, "mass", s->mass, n, "kg", "mass");
  if (!rc)
    rc = dem_h5_write_vec3(loc, "position", s->x, s->y, s->z, n, "m",
                           "centre (x, y wrapped into the box)");
  for (size_t i = 0; i < n; i++) {
    buf[3 * i] = s->ix[i];
    buf[3 * i + 1] = s->iy[i];
    buf[3 * i + 2] = s->iz[i];
  }
  if (!rc)
    rc = dem_h5_write_ll_2d(loc, "image", buf, n, 3, "1",
                            "periodic image counts: unwrapped x = x + ix L_x");
  if (!rc)
    rc = dem_h5_write_vec3(loc, "velocity", s->vx, s->vy, s->vz, n, "m/s",
                           "translational velocity");
  if (!rc)
    rc = dem_h5_write_vec3(loc, "omega", s->wx, s->wy, s->wz, n, "rad/s",
                           "angular velocity");
  if (!rc) rc = scale_packing(loc);
  free(buf);
  if (rc) return cr_error_set(err, CR_EIO, "", "HDF5: cannot write packing");
  return 0;
}

/* The datasets of a packing and their values per grain. */
static const struct {
  const char *name;
  size_t per_grain;
} packing_sets[] = {{"id", 1},       {"type", 1},     {"radius", 1},   {"mass", 1},
                    {"position", 3}, {"image", 3},    {"velocity", 3}, {"omega", 3}};

/* Every dataset holds n_grains (times its width) written values: checked
** before anything is allocated, since n_grains and the extents are the
** sender's word (a 10 KB file once declared a 633 TB dataset). */
static int check_sets(hid_t loc, size_t n, cr_error *err) {
  for (size_t k = 0; k < sizeof packing_sets / sizeof packing_sets[0]; k++) {
    char why[160];
    if (cr_h5_dataset_check(loc, packing_sets[k].name, n * packing_sets[k].per_grain, why,
                            sizeof why))
      return cr_error_set(err, CR_EIO, "params.packing.hdf5",
                          "%s (the packing declares %zu grains x %zu)", why, n,
                          packing_sets[k].per_grain);
  }
  return 0;
}

/* An integer column into an int array through a long long buffer. */
static int read_int_column(hid_t loc, const char *name, int *dst, size_t count) {
  long long *v = malloc((count + 1) * sizeof *v);
  if (!v) return -1;
  int rc = cr_h5_read_exact(loc, name, H5T_NATIVE_LLONG, v, count);
  for (size_t i = 0; i < count && !rc; i++) {
    if (v[i] < INT_MIN || v[i] > INT_MAX) rc = -1;
    else dst[i] = (int)v[i];
  }
  free(v);
  return rc;
}

static int read_images(hid_t loc, dem_state *s) {
  size_t n = s->n;
  int *v = malloc((3 * n + 1) * sizeof *v);
  if (!v) return -1;
  int rc = read_int_column(loc, "image", v, 3 * n);
  for (size_t i = 0; i < n && !rc; i++) {
    s->ix[i] = v[3 * i];
    s->iy[i] = v[3 * i + 1];
    s->iz[i] = v[3 * i + 2];
  }
  free(v);
  return rc;
}

int dem_packing_read_h5_loc(hid_t loc, dem_state *s, cr_error *err) {
  long long n;
  memset(s, 0, sizeof *s);
  if (cr_h5_read_attr_int(loc, "n_grains", &n) || n < 0)
    return cr_error_set(err, CR_EIO, "params.packing.hdf5",
                        "not a creepd packing (no n_grains)");
  hid_t file = H5Iget_file_id(loc);
  hsize_t bytes = 0;
  int sized = file >= 0 && H5Fget_filesize(file, &bytes) >= 0;
  if (file >= 0) H5Fclose(file);
  if (!sized || (unsigned long long)n > bytes / DEM_PACKING_H5_MIN_GRAIN_BYTES)
    return cr_error_set(err, CR_EIO, "params.packing.hdf5",
                        "the packing declares %lld grains in a file of %llu bytes "
                        "(at most one per %d bytes)", n, (unsigned long long)bytes,
                        DEM_PACKING_H5_MIN_GRAIN_BYTES);
  if (check_sets(loc, (size_t)n, err)) return err->code;
  if (dem_state_alloc(s, (size_t)n, err)) return err->code;
  size_t un = (size_t)n;
  int rc = read_box(loc, s->lo, s->hi);
  if (!rc) rc = cr_h5_read_exact(loc, "id", H5T_NATIVE_LLONG, s->id, un);
  if (!rc) rc = read_int_column(loc, "type", s->type, un);
  if (!rc) rc = cr_h5_read_exact(loc, "radius", H5T_NATIVE_DOUBLE, s->radius, un);
  if (!rc) rc = cr_h5_read_exact(loc, "mass", H5T_NATIVE_DOUBLE, s->mass, un);
  if (!rc) rc = dem_h5_read_vec3(loc, "position", s->x, s->y, s->z, un);
  if (!rc) rc = read_images(loc, s);
  if (!rc) rc = dem_h5_read_vec3(loc, "velocity", s->vx, s->vy, s->vz, un);
  if (!rc) rc = dem_h5_read_vec3(loc, "omega", s->wx, s->wy, s->wz, un);
  if (rc) {
    dem_state_free(s);
    return cr_error_set(err, CR_EIO, "params.packing.hdf5",
                        "HDF5 packing is incomplete or inconsistent");
  }
  return 0;
}

int dem_packing_summarize(const dem_state *s, dem_packing_summary *out,
                          cr_error *err) {
  memset(out, 0, sizeof *out);
  out->n = (long long)s->n;
  double sum_d = 0, r_min = INFINITY, r_max = 0;
  for (size_t i = 0; i < s->n; i++) {
    double r = s->radius[i];
    if (!(r > 0) || !(s->mass[i] > 0))
      return cr_error_set(err, CR_EINVAL, "params.packing",
                          "grain %lld has radius %g m and mass %g kg", s->id[i], r,
                          s->mass[i]);
    if (r < r_min) {
      r_min = r;
      out->density_r_min_kg_m3 = s->mass[i] / (4.0 / 3.0 * M_PI * r * r * r);
    }
    if (r > r_max) r_max = r;
    if (s->type[i] != DEM_TYPE_FROZEN) {
      out->n_mobile++;
      sum_d += 2 * r;
    }
  }
  out->r_min_m = s->n ? r_min : 0;
  out->r_max_m = r_max;
  out->mobile_d_mean_m = out->n_mobile ? sum_d / (double)out->n_mobile : 0;
  dem_packing_step_figures_of(s, &out->step);
  out->has_step_figures = 1;
  memcpy(out->lo, s->lo, sizeof out->lo);
  memcpy(out->hi, s->hi, sizeof out->hi);
  return 0;
}

static int write_summary(hid_t g, const dem_packing_summary *m) {
  const dem_packing_step_figures *v = &m->step;
  return cr_h5_attr_double(g, "summary_speed_max_m_s", v->speed_max_m_s) |
         cr_h5_attr_int(g, "summary_speed_max_id", v->speed_max_id) |
         cr_h5_attr_double(g, "summary_spin_speed_max_m_s", v->spin_speed_max_m_s) |
         cr_h5_attr_int(g, "summary_spin_speed_max_id", v->spin_speed_max_id) |
         cr_h5_attr_double(g, "summary_rayleigh_r_m", v->rayleigh_r_m) |
         cr_h5_attr_double(g, "summary_rayleigh_density_kg_m3", v->rayleigh_density_kg_m3) |
         cr_h5_attr_int(g, "summary_n", m->n) |
         cr_h5_attr_int(g, "summary_n_mobile", m->n_mobile) |
         cr_h5_attr_double(g, "summary_r_min_m", m->r_min_m) |
         cr_h5_attr_double(g, "summary_r_max_m", m->r_max_m) |
         cr_h5_attr_double(g, "summary_mobile_d_mean_m", m->mobile_d_mean_m) |
         cr_h5_attr_double(g, "summary_density_r_min_kg_m3", m->density_r_min_kg_m3);
}

/* The fastest grains, kept since issue 15; a file without them has
** has_step_figures 0 (its reader looks at the grains). */
static int read_step_figures(hid_t g, dem_packing_summary *m) {
  htri_t has = H5Aexists(g, "summary_speed_max_m_s");
  if (has <= 0) return has < 0 ? -1 : 0;
  dem_packing_step_figures *v = &m->step;
  int rc = cr_h5_read_attr_double(g, "summary_speed_max_m_s", &v->speed_max_m_s) |
           cr_h5_read_attr_int(g, "summary_speed_max_id", &v->speed_max_id) |
           cr_h5_read_attr_double(g, "summary_spin_speed_max_m_s", &v->spin_speed_max_m_s) |
           cr_h5_read_attr_int(g, "summary_spin_speed_max_id", &v->spin_speed_max_id) |
           cr_h5_read_attr_double(g, "summary_rayleigh_r_m", &v->rayleigh_r_m) |
           cr_h5_read_attr_double(g, "summary_rayleigh_density_kg_m3",
                                  &v->rayleigh_density_kg_m3);
  if (rc) return -1;
  v->r_min_m = m->r_min_m;
  m->has_step_figures = 1;
  return 0;
}

static int read_summary(hid_t g, dem_packing_summary *m) {
  int rc = cr_h5_read_attr_int(g, "summary_n", &m->n) |
           cr_h5_read_attr_int(g, "summary_n_mobile", &m->n_mobile) |
           cr_h5_read_attr_double(g, "summary_r_min_m", &m->r_min_m) |
           cr_h5_read_attr_double(g, "summary_r_max_m", &m->r_max_m) |
           cr_h5_read_attr_double(g, "summary_mobile_d_mean_m", &m->mobile_d_mean_m) |
           cr_h5_read_attr_double(g, "summary_density_r_min_kg_m3",
                                  &m->density_r_min_kg_m3);
  if (!rc) rc = read_box(g, m->lo, m->hi);
  if (rc) return -1;
  return read_step_figures(g, m);
}

static const char *const walls_names[] = {"none", "flat", "rough"};

const char *dem_walls_kind_name(dem_walls_kind k) {
  return k >= DEM_WALLS_NONE && k <= DEM_WALLS_ROUGH ? walls_names[k] : "none";
}

/* The side_walls and lammps_boundary attributes; with walls the boundary
** text of dem_packing_write_h5_loc is replaced (it describes y periodic). */
int dem_packing_write_walls_loc(hid_t g, dem_walls_kind walls) {
  int rc = cr_h5_attr_string(g, "side_walls", dem_walls_kind_name(walls));
  rc = rc || cr_h5_attr_string(g, "lammps_boundary",
                               walls == DEM_WALLS_NONE ? "p p fm" : "p f fm");
  if (rc || walls == DEM_WALLS_NONE) return rc;
  if (H5Adelete(g, "boundary") < 0) return -1;
  return cr_h5_attr_string(
      g, "boundary",
      walls == DEM_WALLS_ROUGH
          ? "x periodic; y between rough walls (frozen type-2 grains on planes "
            "at box_lo_y and box_hi_y); z open above a floor at box_lo_z"
          : "x periodic; y between flat walls at box_lo_y and box_hi_y; z open "
            "above a floor at box_lo_z");
}

/* side_walls of an open /packing group; none when absent. */
int dem_packing_read_walls_loc(hid_t g, dem_walls_kind *out) {
  *out = DEM_WALLS_NONE;
  htri_t has = H5Aexists(g, "side_walls");
  if (has < 0) return -1;
  if (!has) return 0;
  char name[16];
  if (cr_h5_read_attr_string(g, "side_walls", name, sizeof name)) return -1;
  for (int k = DEM_WALLS_NONE; k <= DEM_WALLS_ROUGH; k++)
    if (strcmp(name, walls_names[k]) == 0) {
      *out = (dem_walls_kind)k;
      return 0;
    }
  return -1;
}

int dem_packing_write_h5(const char *path, const dem_state *s, cr_error *err) {
  return dem_packing_write_h5_walls(path, s, DEM_WALLS_NONE, err);
}

int dem_packing_write_h5_walls(const char *path, const dem_state *s,
                               dem_walls_kind walls, cr_error *err) {
  dem_packing_summary sum;
  cr_error ignored = {0};
  int have_summary = dem_packing_summarize(s, &sum, &ignored) == 0;
  cr_h5_atomic a;
  if (cr_h5_atomic_begin(&a, path, err)) return err->code;
  hid_t g = cr_h5_group(a.fid, "packing");
  int rc = g < 0 ? cr_error_set(err, CR_EIO, "", "HDF5: cannot create group")
                 : dem_packing_write_h5_loc(g, s, err);
  if (!rc && have_summary && write_summary(g, &sum))
    rc = cr_error_set(err, CR_EIO, "", "HDF5: cannot write the packing summary");
  if (!rc && dem_packing_write_walls_loc(g, walls))
    rc = cr_error_set(err, CR_EIO, "", "HDF5: cannot write the side_walls attribute");
  if (g >= 0) H5Gclose(g);
  if (rc) {
    cr_h5_atomic_abort(&a);
    return rc;
  }
  return cr_h5_atomic_commit(&a, err);
}

int dem_packing_read_h5(const char *path, dem_state *s, cr_error *err) {
  cr_h5_lock();
  hid_t f = cr_h5_open_read(path);
  int rc = 0;
  if (f < 0) {
    rc = cr_error_set(err, CR_EIO, "params.packing.hdf5", "cannot open %s",
                      path);
  } else {
    hid_t g = H5Gopen2(f, "packing", H5P_DEFAULT);
    rc = g < 0 ? cr_error_set(err, CR_EIO, "params.packing.hdf5",
                              "%s has no /packing group", path)
               : dem_packing_read_h5_loc(g, s, err);
    if (g >= 0) H5Gclose(g);
    H5Fclose(f);
  }
  cr_h5_unlock();
  return rc;
}

/* Runs read(group, out) on the /packing group of the file at path, under
** cr_h5_lock; -1 when the file or group cannot be opened or read fails. */
static int read_packing_group(const char *path, int (*read)(hid_t, void *),
                              void *out) {
  cr_h5_lock();
  hid_t f = cr_h5_open_read(path);
  int rc = -1;
  if (f >= 0) {
    hid_t g = H5Gopen2(f, "packing", H5P_DEFAULT);
    if (g >= 0) {
      rc = read(g, out);
      H5Gclose(g);
    }
    H5Fclose(f);
  }
  cr_h5_unlock();
  return rc;
}

static int read_summary_and_walls(hid_t g, void *out) {
  dem_packing_summary *m = out;
  return read_summary(g, m) || dem_packing_read_walls_loc(g, &m->side_walls) ? -1 : 0;
}

static int read_walls_only(hid_t g, void *out) { return dem_packing_read_walls_loc(g, out); }

int dem_packing_read_summary_h5(const char *path, dem_packing_summary *out,
                                cr_error *err) {
  memset(out, 0, sizeof *out);
  int rc = read_packing_group(path, read_summary_and_walls, out);
  if (rc) cr_error_set(err, CR_EIO, "params.packing", "%s has no packing summary", path);
  return rc;
}

int dem_packing_read_walls_h5(const char *path, dem_walls_kind *out,
                              cr_error *err) {
  *out = DEM_WALLS_NONE;
  int rc = read_packing_group(path, read_walls_only, out);
  if (rc)
    cr_error_set(err, CR_EIO, "params.packing",
                 "%s: no /packing group or an unknown side_walls attribute", path);
  return rc;
}
