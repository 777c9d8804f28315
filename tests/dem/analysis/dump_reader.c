/*
** dump_reader: LAMMPS text dump frames (see dump_reader.h).
*/
#include "dump_reader.h"

#include <stdlib.h>
#include <string.h>
#include "free_all.h"

enum { C_ID, C_TYPE, C_X, C_Y, C_Z, C_IX, C_IY, C_VX, C_VY, C_VZ, C_RADIUS,
       C_DIAMETER, C_MASS, C_V1, C_V2, C_V3, C_V4, C_V5, C_V6, C_COUNT };
static const char *const names[C_COUNT] = {
    "id", "type", "x", "y", "z", "ix", "iy", "vx", "vy", "vz", "radius",
    "diameter", "mass", "[1]", "[2]", "[3]", "[4]", "[5]", "[6]"};

int dump_open(dump_reader *d, const char *path, cr_error *err) {
  memset(d, 0, sizeof *d);
  d->f = fopen(path, "r");
  if (!d->f) return cr_error_set(err, CR_EIO, "", "cannot open %s", path), -1;
  return 0;
}

void dump_close(dump_reader *d) {
  if (d->f) fclose(d->f);
  CR_FREE_ALL(d->id, d->type, d->ix, d->iy, d->radius, d->mass, d->x, d->y,
              d->z, d->vx, d->vy, d->vz, d->virial);
  memset(d, 0, sizeof *d);
}

static int grow(dump_reader *d, size_t n) {
  if (n <= d->cap) return 0;
#define G(p, t, k) do { void *q = realloc(d->p, sizeof(t) * (k) * n); if (!q) return -1; d->p = q; } while (0)
  G(id, long long, 1); G(type, int, 1); G(ix, int, 1); G(iy, int, 1);
  G(radius, double, 1); G(mass, double, 1); G(x, double, 1); G(y, double, 1);
  G(z, double, 1); G(vx, double, 1); G(vy, double, 1); G(vz, double, 1);
  G(virial, double, 6);
#undef G
  d->cap = n;
  return 0;
}

/* Column index of each known quantity in the ATOMS header (-1: absent). */
static void map_columns(char *header, int col[C_COUNT]) {
  for (int c = 0; c < C_COUNT; c++) col[c] = -1;
  int k = 0;
  for (char *tok = strtok(header, " \t\n"); tok; tok = strtok(NULL, " \t\n"), k++) {
    for (int c = 0; c < C_V1; c++)
      if (strcmp(tok, names[c]) == 0) col[c] = k;
    if (strncmp(tok, "c_", 2) == 0)
      for (int c = C_V1; c <= C_V6; c++) {
        size_t lt = strlen(tok), ln = strlen(names[c]);
        if (lt > ln && strcmp(tok + lt - ln, names[c]) == 0) col[c] = k;
      }
  }
}

static int read_atoms(dump_reader *d, const int col[C_COUNT], cr_error *err) {
  char line[8192];
  double v[64];
  for (size_t i = 0; i < d->n; i++) {
    if (!fgets(line, sizeof line, d->f))
      return cr_error_set(err, CR_EIO, "", "dump: truncated frame"), -1;
    int k = 0;
    for (char *tok = strtok(line, " \t\n"); tok && k < 64; tok = strtok(NULL, " \t\n"))
      v[k++] = strtod(tok, NULL);
#define V(c) (col[c] >= 0 && col[c] < k ? v[col[c]] : 0.0)
    d->id[i] = (long long)V(C_ID);
    d->type[i] = (int)V(C_TYPE);
    d->x[i] = V(C_X);
    d->y[i] = V(C_Y);
    d->z[i] = V(C_Z);
    d->ix[i] = (int)V(C_IX);
    d->iy[i] = (int)V(C_IY);
    d->vx[i] = V(C_VX);
    d->vy[i] = V(C_VY);
    d->vz[i] = V(C_VZ);
    d->radius[i] = col[C_RADIUS] >= 0 ? V(C_RADIUS) : 0.5 * V(C_DIAMETER);
    d->mass[i] = V(C_MASS);
    for (int c = 0; c < 6; c++) d->virial[6 * i + c] = V(C_V1 + c);
#undef V
  }
  return 0;
}

int dump_next(dump_reader *d, cr_error *err) {
  char line[8192];
  int col[C_COUNT];
  if (!fgets(line, sizeof line, d->f)) return 0;
  if (strncmp(line, "ITEM: TIMESTEP", 14) != 0 || !fgets(line, sizeof line, d->f))
    return cr_error_set(err, CR_EIO, "", "dump: expected ITEM: TIMESTEP"), -1;
  d->step = atoll(line);
  if (!fgets(line, sizeof line, d->f) || !fgets(line, sizeof line, d->f))
    return cr_error_set(err, CR_EIO, "", "dump: no atom count"), -1;
  d->n = (size_t)atoll(line);
  if (!fgets(line, sizeof line, d->f)) return -1;
  for (int a = 0; a < 3; a++) {
    if (!fgets(line, sizeof line, d->f) ||
        sscanf(line, "%lf %lf", &d->lo[a], &d->hi[a]) != 2)
      return cr_error_set(err, CR_EIO, "", "dump: bad box bounds"), -1;
  }
  if (!fgets(line, sizeof line, d->f) || strncmp(line, "ITEM: ATOMS", 11) != 0)
    return cr_error_set(err, CR_EIO, "", "dump: expected ITEM: ATOMS"), -1;
  map_columns(line + 11, col);
  if (col[C_ID] < 0 || col[C_TYPE] < 0 || col[C_X] < 0 || col[C_Z] < 0 ||
      col[C_VX] < 0 || col[C_MASS] < 0 || (col[C_RADIUS] < 0 && col[C_DIAMETER] < 0))
    return cr_error_set(err, CR_EIO, "", "dump: missing required columns"), -1;
  d->have_images = col[C_IX] >= 0;
  d->have_virial = col[C_V1] >= 0 && col[C_V6] >= 0;
  if (grow(d, d->n)) return cr_error_set(err, CR_ENOMEM, "", "out of memory"), -1;
  return read_atoms(d, col, err) ? -1 : 1;
}

cr_dem_frame dump_frame(const dump_reader *d, double dt_s) {
  cr_dem_frame f = {.n = d->n, .t_s = (double)d->step * dt_s,
                    .L_x_m = d->hi[0] - d->lo[0], .L_y_m = d->hi[1] - d->lo[1],
                    .id = d->id, .type = d->type, .radius = d->radius,
                    .mass = d->mass, .x = d->x, .y = d->y, .z = d->z,
                    .ix = d->have_images ? d->ix : NULL,
                    .iy = d->have_images ? d->iy : NULL, .vx = d->vx,
                    .vy = d->vy, .vz = d->vz,
                    .virial = d->have_virial ? d->virial : NULL};
  return f;
}
