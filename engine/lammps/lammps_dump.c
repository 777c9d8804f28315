/*
** lammps_dump: LAMMPS text dump reader (see lammps_dump.h).
*/
#include "lammps_dump.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "free_all.h"

#define LINE_MAX_LEN 8192
#define MAX_COLS 64

enum { C_ID, C_TYPE, C_X, C_Y, C_Z, C_IX, C_IY, C_IZ, C_VX, C_VY, C_VZ,
       C_RADIUS, C_DIAMETER, C_MASS, C_S1, C_S2, C_S3, C_S4, C_S5, C_S6,
       C_COUNT };

void cr_lammps_dump_frame_free(cr_lammps_dump_frame *fr) {
  CR_FREE_ALL(fr->id, fr->type, fr->x, fr->y, fr->z, fr->ix, fr->iy, fr->iz,
              fr->vx, fr->vy, fr->vz, fr->radius, fr->mass, fr->stress);
  memset(fr, 0, sizeof *fr);
}

static int read_line(FILE *f, char *buf) {
  if (!fgets(buf, LINE_MAX_LEN, f)) return -1;
  size_t n = strlen(buf);
  if (n == 0 || buf[n - 1] != '\n') return -1; /* truncated */
  buf[n - 1] = '\0';
  return 0;
}

static int expect_item(FILE *f, char *buf, const char *item, const char *name,
                       cr_error *err) {
  if (read_line(f, buf) < 0 || strncmp(buf, item, strlen(item)) != 0)
    return cr_error_set(err, CR_EIO, "", "%s: expected \"%s\" (truncated or "
                        "not a LAMMPS dump)", name, item), -1;
  return 0;
}

/* Column index of each known quantity from the ATOMS header (-1 absent);
** xu/yu/zu count as x/y/z and set *unwrapped. */
static int map_columns(char *header, int col[C_COUNT], int *ncols,
                       int *unwrapped) {
  static const char *const plain[] = {"id", "type", "x", "y", "z", "ix", "iy",
                                      "iz", "vx", "vy", "vz", "radius",
                                      "diameter", "mass"};
  for (int k = 0; k < C_COUNT; k++) col[k] = -1;
  *unwrapped = 0;
  int n = 0;
  char stress_name[128] = "";
  char *save = NULL;
  for (char *w = strtok_r(header, " \t", &save); w; w = strtok_r(NULL, " \t", &save), n++) {
    if (n >= MAX_COLS) return -1;
    for (int k = 0; k <= C_MASS; k++)
      if (strcmp(w, plain[k]) == 0) col[k] = n;
    if (!strcmp(w, "xu")) col[C_X] = n, *unwrapped = 1;
    if (!strcmp(w, "yu")) col[C_Y] = n;
    if (!strcmp(w, "zu")) col[C_Z] = n;
    const char *br = strchr(w, '[');
    if (strncmp(w, "c_", 2) == 0 && br && br[1] >= '1' && br[1] <= '6' &&
        br[2] == ']' && br[3] == '\0') {
      /* All six components must come from one compute. */
      if (!stress_name[0]) snprintf(stress_name, sizeof stress_name, "%.*s",
                                    (int)(br - w), w);
      if (strncmp(w, stress_name, strlen(stress_name)) == 0 &&
          (size_t)(br - w) == strlen(stress_name))
        col[C_S1 + (br[1] - '1')] = n;
    }
  }
  *ncols = n;
  return 0;
}

static int alloc_arrays(cr_lammps_dump_frame *fr, const int col[C_COUNT]) {
  size_t n = fr->n ? fr->n : 1;
#define ALLOC(field, present) \
  if (present) { fr->field = malloc(n * sizeof *fr->field); if (!fr->field) return -1; }
  ALLOC(id, 1)
  ALLOC(type, 1)
  ALLOC(x, 1)
  ALLOC(y, 1)
  ALLOC(z, 1)
  ALLOC(radius, 1)
  ALLOC(ix, col[C_IX] >= 0 && !fr->unwrapped)
  ALLOC(iy, col[C_IY] >= 0 && !fr->unwrapped)
  ALLOC(iz, col[C_IZ] >= 0 && !fr->unwrapped)
  ALLOC(vx, col[C_VX] >= 0)
  ALLOC(vy, col[C_VY] >= 0)
  ALLOC(vz, col[C_VZ] >= 0)
  ALLOC(mass, col[C_MASS] >= 0)
#undef ALLOC
  int stress = 1;
  for (int k = C_S1; k <= C_S6; k++) stress = stress && col[k] >= 0;
  if (stress) {
    fr->stress = malloc(6 * n * sizeof *fr->stress);
    if (!fr->stress) return -1;
  }
  return 0;
}

/* A column that holds an integer (id, type, image flag): whole and within
** [lo, hi], since converting a double out of range is undefined. */
static int whole_in(double v, double lo, double hi) {
  return v >= lo && v <= hi && v == floor(v);
}

/* The integer columns of a row, checked before they are converted. */
static int integers_fit(const double *v, const int col[C_COUNT],
                        const cr_lammps_dump_frame *fr) {
  const double big = 9007199254740992.0; /* 2^53: every id a double holds exactly */
  const int *const image[3] = {fr->ix, fr->iy, fr->iz};
  if (!whole_in(v[col[C_ID]], -big, big) || !whole_in(v[col[C_TYPE]], INT_MIN, INT_MAX))
    return 0;
  for (int k = 0; k < 3; k++)
    if (image[k] && !whole_in(v[col[C_IX + k]], INT_MIN, INT_MAX)) return 0;
  return 1;
}

static int parse_row(char *line, cr_lammps_dump_frame *fr, size_t i,
                     const int col[C_COUNT], int ncols) {
  double v[MAX_COLS];
  char *p = line, *end;
  for (int c = 0; c < ncols; c++) {
    v[c] = strtod(p, &end);
    if (end == p) return -1;
    p = end;
  }
  if (!integers_fit(v, col, fr)) return -1;
  fr->id[i] = (long long)v[col[C_ID]];
  fr->type[i] = (int)v[col[C_TYPE]];
  fr->x[i] = v[col[C_X]];
  fr->y[i] = v[col[C_Y]];
  fr->z[i] = v[col[C_Z]];
  fr->radius[i] = col[C_RADIUS] >= 0 ? v[col[C_RADIUS]] : 0.5 * v[col[C_DIAMETER]];
  if (fr->ix) fr->ix[i] = (int)v[col[C_IX]];
  if (fr->iy) fr->iy[i] = (int)v[col[C_IY]];
  if (fr->iz) fr->iz[i] = (int)v[col[C_IZ]];
  if (fr->vx) fr->vx[i] = v[col[C_VX]];
  if (fr->vy) fr->vy[i] = v[col[C_VY]];
  if (fr->vz) fr->vz[i] = v[col[C_VZ]];
  if (fr->mass) fr->mass[i] = v[col[C_MASS]];
  if (fr->stress)
    for (int k = 0; k < 6; k++) fr->stress[6 * i + (size_t)k] = v[col[C_S1 + k]];
  return 0;
}

static int read_header(FILE *f, const char *name, char *buf,
                       cr_lammps_dump_frame *fr, cr_error *err) {
  if (expect_item(f, buf, "ITEM: NUMBER OF ATOMS", name, err) < 0) return -1;
  long long n;
  if (read_line(f, buf) < 0 || sscanf(buf, "%lld", &n) != 1 || n < 0)
    return cr_error_set(err, CR_EIO, "", "%s: bad atom count", name), -1;
  fr->n = (size_t)n;
  if (expect_item(f, buf, "ITEM: BOX BOUNDS", name, err) < 0) return -1;
  for (int d = 0; d < 3; d++)
    if (read_line(f, buf) < 0 || sscanf(buf, "%lf %lf", &fr->lo[d], &fr->hi[d]) != 2)
      return cr_error_set(err, CR_EIO, "", "%s: bad box bounds", name), -1;
  return 0;
}

int cr_lammps_dump_read(FILE *f, const char *name, cr_lammps_dump_frame *fr,
                        cr_error *err) {
  char *buf = malloc(LINE_MAX_LEN);
  if (!buf) return cr_error_set(err, CR_ENOMEM, "", "out of memory"), -1;
  cr_lammps_dump_frame_free(fr);
  int rc = -1, col[C_COUNT], ncols;
  if (!fgets(buf, LINE_MAX_LEN, f)) {
    free(buf);
    return 0; /* clean end of file */
  }
  if (strncmp(buf, "ITEM: TIMESTEP", 14) != 0) {
    cr_error_set(err, CR_EIO, "", "%s: expected \"ITEM: TIMESTEP\"", name);
    goto out;
  }
  if (read_line(f, buf) < 0 || sscanf(buf, "%lld", &fr->step) != 1) {
    cr_error_set(err, CR_EIO, "", "%s: bad timestep", name);
    goto out;
  }
  if (read_header(f, name, buf, fr, err) < 0 ||
      expect_item(f, buf, "ITEM: ATOMS", name, err) < 0)
    goto out;
  if (map_columns(buf + strlen("ITEM: ATOMS"), col, &ncols, &fr->unwrapped) < 0 ||
      col[C_ID] < 0 || col[C_TYPE] < 0 || col[C_X] < 0 || col[C_Y] < 0 ||
      col[C_Z] < 0 || (col[C_RADIUS] < 0 && col[C_DIAMETER] < 0)) {
    cr_error_set(err, CR_EIO, "", "%s: the dump needs columns id type x|xu "
                 "y|yu z|zu radius|diameter", name);
    goto out;
  }
  if (alloc_arrays(fr, col) < 0) {
    cr_error_set(err, CR_ENOMEM, "", "out of memory");
    goto out;
  }
  for (size_t i = 0; i < fr->n; i++)
    if (read_line(f, buf) < 0 || parse_row(buf, fr, i, col, ncols) < 0) {
      cr_error_set(err, CR_EIO, "", "%s: frame of step %lld: bad or missing "
                   "row %zu of %zu", name, fr->step, i + 1, fr->n);
      goto out;
    }
  rc = 1;
out:
  free(buf);
  if (rc < 0) cr_lammps_dump_frame_free(fr);
  return rc;
}

int cr_lammps_dump_read_file(const char *path, cr_lammps_dump_frame *fr,
                             cr_error *err) {
  FILE *f = fopen(path, "r");
  if (!f) return cr_error_set(err, CR_EIO, "", "cannot open %s", path), -1;
  int rc = cr_lammps_dump_read(f, path, fr, err);
  fclose(f);
  if (rc == 0) return cr_error_set(err, CR_EIO, "", "%s: empty dump", path), -1;
  return rc;
}
