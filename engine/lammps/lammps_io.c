/*
** lammps_io: LAMMPS data files (atom_style sphere) and text dumps (dem.h).
**
** Reads what `write_data` of LAMMPS 29 Sep 2021 writes and what creepd
** writes: the header counts and box, "Atoms # sphere" (id type diameter
** density x y z [ix iy iz]) and "Velocities" (id vx vy vz wx wy wz).
** Numbers are written with %.17g so that a round trip is exact.
*/
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "atomic_file.h"
#include "dem.h"
#include "text_number.h"

#define LINE_MAX_LEN 4096

typedef struct reader {
  FILE *f;
  const char *path;
  long lineno;
  char line[LINE_MAX_LEN];
} reader;

/* Next line with comments stripped; 0 at EOF. */
static int next_line(reader *r, char *comment, size_t ncomment) {
  if (!fgets(r->line, sizeof r->line, r->f)) return 0;
  r->lineno++;
  char *hash = strchr(r->line, '#');
  if (comment && ncomment) comment[0] = '\0';
  if (hash) {
    if (comment && ncomment) snprintf(comment, ncomment, "%s", hash + 1);
    *hash = '\0';
  }
  size_t len = strlen(r->line);
  while (len && isspace((unsigned char)r->line[len - 1])) r->line[--len] = 0;
  return 1;
}

static int blank(const char *s) {
  while (*s && isspace((unsigned char)*s)) s++;
  return *s == '\0';
}

static char *trim(char *s) {
  while (*s && isspace((unsigned char)*s)) s++;
  size_t n = strlen(s);
  while (n && isspace((unsigned char)s[n - 1])) s[--n] = 0;
  return s;
}

static int fail(reader *r, cr_error *err, const char *what) {
  return cr_error_set(err, CR_EINVAL, "params.packing.lammps_data",
                      "%s line %ld: %s", r->path, r->lineno, what);
}

/* Field `name` of the line at *p, an integer in [lo, hi] (checked with
** strtoll: sscanf's %d is undefined behaviour on a number that does not
** fit, and an uploaded file may hold one). */
static int field_ll(reader *r, const char **p, const char *name, long long lo,
                    long long hi, long long *out, cr_error *err) {
  const char *start = *p;
  cr_text_status st = cr_text_ll(p, lo, hi, out);
  if (st == CR_TEXT_OK) return 0;
  while (*start == ' ' || *start == '\t') start++;
  int len = (int)strcspn(start, " \t");
  if (st == CR_TEXT_RANGE)
    return cr_error_set(err, CR_EINVAL, "params.packing.lammps_data",
                        "%s line %ld: %s %.*s is outside [%lld, %lld]", r->path, r->lineno,
                        name, len > 40 ? 40 : len, start, lo, hi);
  return cr_error_set(err, CR_EINVAL, "params.packing.lammps_data",
                      "%s line %ld: %s is %s", r->path, r->lineno, name,
                      st == CR_TEXT_NONE ? "missing" : "not an integer");
}

static int field_double(reader *r, const char **p, const char *name, double *out,
                        cr_error *err) {
  cr_text_status st = cr_text_double(p, out);
  if (st == CR_TEXT_OK) return 0;
  return cr_error_set(err, CR_EINVAL, "params.packing.lammps_data",
                      "%s line %ld: %s is %s", r->path, r->lineno, name,
                      st == CR_TEXT_NONE ? "missing" : "not a number");
}

/* "lo hi xlo xhi" (axis "x"): the box of one axis. */
static int box_line(const char *t, const char *words, double *lo, double *hi) {
  const char *p = t;
  if (cr_text_double(&p, lo) != CR_TEXT_OK || cr_text_double(&p, hi) != CR_TEXT_OK)
    return 0;
  while (*p == ' ' || *p == '\t') p++;
  return strncmp(p, words, strlen(words)) == 0;
}

static int parse_header(reader *r, dem_state *s, long long *natoms,
                        char *section, size_t nsection, cr_error *err) {
  int have_x = 0, have_y = 0, have_z = 0;
  *natoms = -1;
  if (!next_line(r, NULL, 0)) return fail(r, err, "empty file");
  char comment[256];
  while (next_line(r, comment, sizeof comment)) {
    if (blank(r->line)) continue;
    char *t = trim(r->line);
    double a, b;
    if (box_line(t, "xlo xhi", &a, &b)) {
      s->lo[0] = a, s->hi[0] = b, have_x = 1;
    } else if (box_line(t, "ylo yhi", &a, &b)) {
      s->lo[1] = a, s->hi[1] = b, have_y = 1;
    } else if (box_line(t, "zlo zhi", &a, &b)) {
      s->lo[2] = a, s->hi[2] = b, have_z = 1;
    } else if (strstr(t, "xy xz yz")) {
      return fail(r, err, "triclinic boxes are not supported");
    } else if (isdigit((unsigned char)t[0])) {
      /* "N atoms"; "N atom types" and other counts need nothing from us */
      const char *p = t;
      long long v;
      if (field_ll(r, &p, "the count", 0, LLONG_MAX, &v, err)) return -1;
      while (*p == ' ' || *p == '\t') p++;
      if (strcmp(p, "atoms") == 0) *natoms = v;
    } else {
      snprintf(section, nsection, "%s", t);
      if (strcmp(t, "Atoms") == 0 && comment[0]) {
        char *style = trim(comment);
        if (strcmp(style, "sphere") != 0)
          return fail(r, err, "Atoms section must be atom_style sphere");
      }
      break;
    }
  }
  if (*natoms < 0) return fail(r, err, "no 'atoms' count in the header");
  if (!have_x || !have_y || !have_z)
    return fail(r, err, "header lacks xlo xhi, ylo yhi or zlo zhi");
  return 0;
}

/* Slot of each id: (id, slot) pairs sorted by id and searched by bisection.
** A table indexed by id would let one atom numbered 10^9 in an uploaded file
** make the daemon allocate gigabytes; this costs n log n and 16 bytes a grain. */
typedef struct id_slot {
  long long id;
  long slot;
} id_slot;

typedef struct id_map {
  size_t n;
  id_slot *pairs;
} id_map;

static int cmp_id_slot(const void *a, const void *b) {
  long long x = ((const id_slot *)a)->id, y = ((const id_slot *)b)->id;
  return (x > y) - (x < y);
}

static long id_map_find(const id_map *map, long long id) {
  size_t lo = 0, hi = map->n;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (map->pairs[mid].id < id) lo = mid + 1;
    else hi = mid;
  }
  return (lo < map->n && map->pairs[lo].id == id) ? map->pairs[lo].slot : -1;
}

/* "id type diameter density x y z [ix iy iz]" into grain k. */
static int atom_line(reader *r, dem_state *s, size_t k, cr_error *err) {
  static const char *const xyz[3] = {"x", "y", "z"}, *const image[3] = {"ix", "iy", "iz"};
  const char *p = r->line;
  long long id, type, img[3] = {0, 0, 0};
  double dia, rho, pos[3];
  if (field_ll(r, &p, "atom id", 1, LLONG_MAX, &id, err) ||
      field_ll(r, &p, "type", INT_MIN, INT_MAX, &type, err) ||
      field_double(r, &p, "diameter", &dia, err) || field_double(r, &p, "density", &rho, err))
    return -1;
  for (int d = 0; d < 3; d++)
    if (field_double(r, &p, xyz[d], &pos[d], err)) return -1;
  int has_images = !cr_text_end(p); /* all three, or none */
  for (int d = 0; d < 3 && has_images; d++)
    if (field_ll(r, &p, image[d], INT_MIN, INT_MAX, &img[d], err)) return -1;
  if (!cr_text_end(p))
    return fail(r, err, "expected: id type diameter density x y z [ix iy iz]");
  if (!(dia > 0) || !(rho > 0))
    return fail(r, err, "diameter and density must be > 0");
  s->id[k] = id;
  s->type[k] = (int)type;
  s->radius[k] = 0.5 * dia;
  s->mass[k] = dem_sphere_mass(s->radius[k], rho);
  s->x[k] = pos[0], s->y[k] = pos[1], s->z[k] = pos[2];
  s->ix[k] = (int)img[0], s->iy[k] = (int)img[1], s->iz[k] = (int)img[2];
  return 0;
}

static int read_atoms(reader *r, dem_state *s, id_map *map, cr_error *err) {
  size_t n = s->n;
  for (size_t k = 0; k < n;) {
    if (!next_line(r, NULL, 0)) return fail(r, err, "Atoms section ends early");
    if (blank(r->line)) continue;
    if (atom_line(r, s, k, err)) return -1;
    k++;
  }
  map->pairs = malloc((n ? n : 1) * sizeof *map->pairs);
  if (!map->pairs) return cr_error_set(err, CR_ENOMEM, "", "out of memory");
  map->n = n;
  for (size_t k = 0; k < n; k++) map->pairs[k] = (id_slot){s->id[k], (long)k};
  qsort(map->pairs, n, sizeof *map->pairs, cmp_id_slot);
  for (size_t k = 1; k < n; k++)
    if (map->pairs[k].id == map->pairs[k - 1].id)
      return cr_error_set(err, CR_EINVAL, "params.packing.lammps_data",
                          "%s: atom id %lld appears twice", r->path,
                          map->pairs[k].id);
  return 0;
}

static int read_velocities(reader *r, dem_state *s, const id_map *map,
                           cr_error *err) {
  for (size_t k = 0; k < s->n;) {
    if (!next_line(r, NULL, 0))
      return fail(r, err, "Velocities section ends early");
    if (blank(r->line)) continue;
    static const char *const names[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};
    const char *p = r->line;
    long long id;
    double v[6];
    if (field_ll(r, &p, "atom id", 1, LLONG_MAX, &id, err)) return -1;
    for (int c = 0; c < 6; c++)
      if (field_double(r, &p, names[c], &v[c], err)) return -1;
    if (!cr_text_end(p)) return fail(r, err, "expected: id vx vy vz wx wy wz");
    long i = id_map_find(map, id);
    if (i < 0) return fail(r, err, "velocity for an unknown atom id");
    s->vx[i] = v[0], s->vy[i] = v[1], s->vz[i] = v[2];
    s->wx[i] = v[3], s->wy[i] = v[4], s->wz[i] = v[5];
    k++;
  }
  return 0;
}

int dem_lammps_data_read(const char *path, dem_state *s, cr_error *err) {
  memset(s, 0, sizeof *s);
  reader r = {.path = path};
  r.f = fopen(path, "r");
  if (!r.f)
    return cr_error_set(err, CR_EIO, "params.packing.lammps_data",
                        "cannot open %s: %s", path, strerror(errno));
  dem_state tmp;
  memset(&tmp, 0, sizeof tmp);
  id_map map = {0, NULL};
  long long natoms;
  char section[256] = "";
  int rc = parse_header(&r, &tmp, &natoms, section, sizeof section, err);
  double lo[3], hi[3];
  memcpy(lo, tmp.lo, sizeof lo);
  memcpy(hi, tmp.hi, sizeof hi);
  /* The header's count is checked against the file before anything is
  ** allocated: an Atoms line takes at least 14 bytes ("1 1 1 1 0 0 0\n"), so
  ** a larger claim is a lie that must not cost memory. */
  struct stat st;
  if (!rc && (fstat(fileno(r.f), &st) < 0 ||
              natoms > (long long)(st.st_size / 14) + 1))
    rc = fail(&r, err, "the header's atom count does not fit in the file");
  if (!rc && dem_state_alloc(&tmp, (size_t)natoms, err)) rc = -1;
  memcpy(tmp.lo, lo, sizeof lo);
  memcpy(tmp.hi, hi, sizeof hi);
  int have_atoms = 0;
  while (!rc && section[0]) {
    if (strcmp(section, "Atoms") == 0) {
      /* A second Atoms section would overwrite the first and its id map. */
      rc = have_atoms ? fail(&r, err, "a second Atoms section") : read_atoms(&r, &tmp, &map, err);
      have_atoms = 1;
    } else if (strcmp(section, "Velocities") == 0) {
      if (!have_atoms) rc = fail(&r, err, "Velocities before Atoms");
      else rc = read_velocities(&r, &tmp, &map, err);
    } else {
      rc = fail(&r, err, "unsupported section (need Atoms, Velocities)");
    }
    section[0] = '\0';
    while (!rc && next_line(&r, NULL, 0))
      if (!blank(r.line)) {
        snprintf(section, sizeof section, "%s", trim(r.line));
        break;
      }
  }
  if (!rc && !have_atoms) rc = fail(&r, err, "no Atoms section");
  fclose(r.f);
  free(map.pairs);
  if (rc) {
    dem_state_free(&tmp);
    return err && err->code ? (int)err->code : CR_EINVAL;
  }
  *s = tmp;
  return 0;
}

/* A density that reads back (dem_sphere_mass) to exactly this mass. */
static double roundtrip_density(double radius, double mass) {
  double r = radius;
  double rho = mass / (4.0 * M_PI / 3.0 * r * r * r);
  double best = rho;
  for (int k = 0; k < 8; k++) {
    double up = rho, dn = rho;
    for (int s = 0; s < k; s++) {
      up = nextafter(up, INFINITY);
      dn = nextafter(dn, 0);
    }
    if (dem_sphere_mass(radius, up) == mass) return up;
    if (dem_sphere_mass(radius, dn) == mass) return dn;
  }
  return best;
}

static int by_id(const void *a, const void *b, void *ctx) {
  const long long *id = ctx;
  long long x = id[*(const size_t *)a], y = id[*(const size_t *)b];
  return (x > y) - (x < y);
}

/* Slot order sorted by id (files are easier to diff). */
static size_t *id_order(const dem_state *s) {
  size_t *ord = malloc((s->n + 1) * sizeof *ord);
  if (!ord) return NULL;
  for (size_t i = 0; i < s->n; i++) ord[i] = i;
  qsort_r(ord, s->n, sizeof *ord, by_id, (void *)s->id);
  return ord;
}

int dem_lammps_data_write(const char *path, const dem_state *s,
                          const char *title, cr_error *err) {
  cr_atomic a;
  if (cr_atomic_begin(&a, path))
    return cr_error_set(err, CR_EIO, "", "path too long: %s", path);
  size_t *ord = id_order(s);
  if (!ord) return cr_error_set(err, CR_ENOMEM, "", "out of memory");
  FILE *f = fopen(a.tmp, "w");
  if (!f) {
    free(ord);
    return cr_error_set(err, CR_EIO, "", "cannot create %s: %s", a.tmp,
                        strerror(errno));
  }
  int maxtype = 2;
  for (size_t i = 0; i < s->n; i++)
    if (s->type[i] > maxtype) maxtype = s->type[i];
  fprintf(f, "%s\n\n%zu atoms\n%d atom types\n\n",
          title ? title : "LAMMPS data file written by creepd", s->n, maxtype);
  fprintf(f, "%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n%.17g %.17g zlo zhi\n",
          s->lo[0], s->hi[0], s->lo[1], s->hi[1], s->lo[2], s->hi[2]);
  fprintf(f, "\nAtoms # sphere\n\n");
  for (size_t k = 0; k < s->n; k++) {
    size_t i = ord[k];
    fprintf(f, "%lld %d %.17g %.17g %.17g %.17g %.17g %d %d %d\n", s->id[i],
            s->type[i], 2.0 * s->radius[i],
            roundtrip_density(s->radius[i], s->mass[i]), s->x[i], s->y[i],
            s->z[i], s->ix[i], s->iy[i], s->iz[i]);
  }
  fprintf(f, "\nVelocities\n\n");
  for (size_t k = 0; k < s->n; k++) {
    size_t i = ord[k];
    fprintf(f, "%lld %.17g %.17g %.17g %.17g %.17g %.17g\n", s->id[i],
            s->vx[i], s->vy[i], s->vz[i], s->wx[i], s->wy[i], s->wz[i]);
  }
  free(ord);
  int bad = ferror(f);
  if (fclose(f) != 0 || bad || cr_atomic_commit(&a) != 0) {
    cr_atomic_abort(&a);
    return cr_error_set(err, CR_EIO, "", "cannot write %s: %s", path,
                        strerror(errno));
  }
  return 0;
}

int dem_lammps_dump_append(const char *path, const dem_state *s,
                           long long step, int with_forces, cr_error *err) {
  return dem_lammps_dump_append_walls(path, s, step, with_forces, DEM_WALLS_NONE, err);
}

int dem_lammps_dump_append_walls(const char *path, const dem_state *s, long long step,
                                 int with_forces, dem_walls_kind walls, cr_error *err) {
  FILE *f = fopen(path, "a");
  if (!f)
    return cr_error_set(err, CR_EIO, "", "cannot open %s: %s", path,
                        strerror(errno));
  size_t *ord = id_order(s);
  if (!ord) {
    fclose(f);
    return cr_error_set(err, CR_ENOMEM, "", "out of memory");
  }
  fprintf(f, "ITEM: TIMESTEP\n%lld\nITEM: NUMBER OF ATOMS\n%zu\n", step, s->n);
  fprintf(f, "ITEM: BOX BOUNDS pp %s fm\n%.17g %.17g\n%.17g %.17g\n%.17g %.17g\n",
          walls == DEM_WALLS_NONE ? "pp" : "ff", s->lo[0], s->hi[0], s->lo[1], s->hi[1],
          s->lo[2], s->hi[2]);
  fprintf(f, "ITEM: ATOMS id type x y z ix iy iz vx vy vz diameter%s\n",
          with_forces ? " fx fy fz tqx tqy tqz" : "");
  for (size_t k = 0; k < s->n; k++) {
    size_t i = ord[k];
    fprintf(f, "%lld %d %.17g %.17g %.17g %d %d %d %.17g %.17g %.17g %.17g",
            s->id[i], s->type[i], s->x[i], s->y[i], s->z[i], s->ix[i],
            s->iy[i], s->iz[i], s->vx[i], s->vy[i], s->vz[i],
            2.0 * s->radius[i]);
    if (with_forces)
      fprintf(f, " %.17g %.17g %.17g %.17g %.17g %.17g", s->fx[i], s->fy[i],
              s->fz[i], s->tx[i], s->ty[i], s->tz[i]);
    fputc('\n', f);
  }
  free(ord);
  int bad = ferror(f);
  if (fclose(f) != 0 || bad)
    return cr_error_set(err, CR_EIO, "", "cannot write %s", path);
  return 0;
}
