/*
** test_dem_io: file formats of the DEM engine.
**   - LAMMPS data file: write, read back, every field bit for bit (the
**     density written reads back to the same mass), velocities and spins
**     included; a data file in LAMMPS's own layout (no image flags, comment
**     after the section name, extra header counts) reads correctly;
**   - HDF5 packing: write, read back, bit for bit; its stored summary equals
**     the summary of the grains (hand-checked counts and extremes), and a
**     packing group without one (as a checkpoint writes it) reads as none;
**   - dump: frames have the LAMMPS header and column line OVITO expects;
**   - errors name the file and line.
*/
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dem_test.h"
#include "h5util.h"

static void fill(dem_state *s) {
  srand(3);
  for (size_t i = 0; i < s->n; i++) {
    s->id[i] = 1000 - 7 * (long long)i; /* not in order, not dense */
    s->type[i] = i % 3 ? DEM_TYPE_MOBILE : DEM_TYPE_FROZEN;
    s->radius[i] = 0.0013 + 0.0008 * rand() / RAND_MAX;
    s->mass[i] = dem_sphere_mass(s->radius[i], 2500 + 10.0 * rand() / RAND_MAX);
    double *f[] = {s->x, s->y, s->z, s->vx, s->vy, s->vz, s->wx, s->wy, s->wz};
    for (int k = 0; k < 9; k++) f[k][i] = (rand() - RAND_MAX / 2) / 1e9 / 3.0;
    s->ix[i] = (int)i - 5, s->iy[i] = 2, s->iz[i] = 0;
  }
  s->lo[0] = -0.01, s->hi[0] = 0.05;
  s->lo[1] = 0, s->hi[1] = 1.0 / 3.0;
  s->lo[2] = 0, s->hi[2] = 0.2;
}

static void compare(const dem_state *a, const dem_state *b, const char *what) {
  CHECK_MSG(a->n == b->n, "%s: n %zu vs %zu", what, a->n, b->n);
  if (a->n != b->n) return;
  CHECK_MSG(memcmp(a->lo, b->lo, sizeof a->lo) == 0 &&
            memcmp(a->hi, b->hi, sizeof a->hi) == 0, "%s: box", what);
  for (size_t i = 0; i < a->n; i++) {
    size_t k = 0;
    while (k < b->n && b->id[k] != a->id[i]) k++;
    CHECK_MSG(k < b->n, "%s: id %lld lost", what, a->id[i]);
    if (k == b->n) continue;
    double va[] = {a->radius[i], a->mass[i], a->x[i], a->y[i], a->z[i],
                   a->vx[i], a->vy[i], a->vz[i], a->wx[i], a->wy[i], a->wz[i]};
    double vb[] = {b->radius[k], b->mass[k], b->x[k], b->y[k], b->z[k],
                   b->vx[k], b->vy[k], b->vz[k], b->wx[k], b->wy[k], b->wz[k]};
    CHECK_MSG(memcmp(va, vb, sizeof va) == 0, "%s: id %lld values differ", what,
          a->id[i]);
    CHECK_MSG(a->type[i] == b->type[k] && a->ix[i] == b->ix[k] &&
              a->iy[i] == b->iy[k] && a->iz[i] == b->iz[k],
          "%s: id %lld type/image differ", what, a->id[i]);
  }
}

static int write_text(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  if (!f) return -1;
  fputs(text, f);
  return fclose(f);
}

/* Integers that do not fit (once sscanf %d, undefined behaviour) and
** fields that are not numbers: refused naming the line and the field. */
static void overflowing_fields(const char *path) {
  static const char head[] = "title\n\n1 atoms\n\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\n"
                             "Atoms # sphere\n\n";
  static const struct {
    const char *atoms, *velocities, *says;
  } cases[] = {
      {"1 1 0.003 2500 0.5 0.5 0.5 99999999999 0 0", NULL,
       "line 11: ix 99999999999 is outside [-2147483648, 2147483647]"},
      {"1 1 0.003 2500 0.5 0.5 0.5 0 0 -2147483649", NULL,
       "line 11: iz -2147483649 is outside [-2147483648, 2147483647]"},
      {"1 4294967297 0.003 2500 0.5 0.5 0.5", NULL,
       "line 11: type 4294967297 is outside [-2147483648, 2147483647]"},
      {"99999999999999999999 1 0.003 2500 0.5 0.5 0.5", NULL,
       "line 11: atom id 99999999999999999999 is outside [1, 9223372036854775807]"},
      {"0 1 0.003 2500 0.5 0.5 0.5", NULL, "line 11: atom id 0 is outside [1, "},
      {"1 1.5 0.003 2500 0.5 0.5 0.5", NULL, "line 11: type is not an integer"},
      {"1 1 0.003 2500 0.5 0.5 0.5 0 0", NULL, "line 11: iz is missing"},
      {"1 1 0.003 2500 0.5 0.5 0.5 0 0 0 7", NULL, "line 11: expected: id type"},
      {"1 1 0.003 2500 0.5 0.5 0.5x", NULL, "line 11: z is not a number"},
      {"1 1 0.003 2500 0.5 0.5 0.5", "18446744073709551616 0 0 0 0 0 0",
       "line 15: atom id 18446744073709551616 is outside"},
      {"1 1 0.003 2500 0.5 0.5 0.5", "1 0 0 0 0 0", "line 15: wz is missing"},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    char text[512];
    snprintf(text, sizeof text, "%s%s\n%s%s\n", head, cases[k].atoms,
             cases[k].velocities ? "\nVelocities\n\n" : "",
             cases[k].velocities ? cases[k].velocities : "");
    write_text(path, text);
    dem_state b;
    cr_error err;
    cr_error_clear(&err);
    CHECK_MSG(dem_lammps_data_read(path, &b, &err) == CR_EINVAL &&
                  strstr(err.message, cases[k].says) != NULL,
              "case %zu: [%s] lacks [%s]", k, err.message, cases[k].says);
  }
  write_text(path, "title\n\n99999999999999999999 atoms\n\n0 1 xlo xhi\n");
  dem_state b;
  cr_error err;
  cr_error_clear(&err);
  CHECK_MSG(dem_lammps_data_read(path, &b, &err) == CR_EINVAL &&
                strstr(err.message, "line 3: the count 99999999999999999999 is outside") != NULL,
            "an atom count beyond 64 bits: %s", err.message);
}

int main(void) {
  cr_h5_quiet();
  cr_error err = {0};
  char dir[] = "/tmp/dem_io_XXXXXX", path[600];
  if (!mkdtemp(dir)) return 1;
  dem_state a, b;
  REQUIRE_OK(dem_state_alloc(&a, 57, &err), err);
  fill(&a);

  snprintf(path, sizeof path, "%s/a.data", dir);
  REQUIRE_OK(dem_lammps_data_write(path, &a, NULL, &err), err);
  REQUIRE_OK(dem_lammps_data_read(path, &b, &err), err);
  compare(&a, &b, "data file");
  dem_state_free(&b);

  snprintf(path, sizeof path, "%s/a.h5", dir);
  REQUIRE_OK(dem_packing_write_h5(path, &a, &err), err);
  REQUIRE_OK(dem_packing_read_h5(path, &b, &err), err);
  compare(&a, &b, "hdf5 packing");
  dem_state_free(&b);
  {
    dem_packing_summary want, got;
    REQUIRE_OK(dem_packing_summarize(&a, &want, &err), err);
    REQUIRE_OK(dem_packing_read_summary_h5(path, &got, &err), err);
    CHECK_MSG(memcmp(&want, &got, sizeof want) == 0, "stored summary differs");
    double r_min = 1, r_max = 0;
    long long mobile = 0;
    for (size_t i = 0; i < a.n; i++) {
      r_min = a.radius[i] < r_min ? a.radius[i] : r_min;
      r_max = a.radius[i] > r_max ? a.radius[i] : r_max;
      mobile += a.type[i] != DEM_TYPE_FROZEN;
    }
    CHECK_MSG(got.n == 57 && got.n_mobile == mobile && got.r_min_m == r_min &&
              got.r_max_m == r_max && got.hi[1] == 1.0 / 3.0 && got.lo[0] == -0.01,
          "summary values");
    /* a group written by the _loc writer alone (checkpoints) has no summary */
    snprintf(path, sizeof path, "%s/loc.h5", dir);
    cr_h5_lock();
    hid_t f5 = cr_h5_create(path), g5 = cr_h5_group(f5, "packing");
    int wrote = dem_packing_write_h5_loc(g5, &a, &err);
    H5Gclose(g5);
    H5Fclose(f5);
    cr_h5_unlock();
    REQUIRE_OK(wrote, err);
    CHECK_MSG(dem_packing_read_summary_h5(path, &got, &err) != 0, "no summary there");
    cr_error_clear(&err);
    a.radius[3] = 0;
    CHECK_MSG(dem_packing_summarize(&a, &got, &err) == CR_EINVAL &&
              strcmp(err.field, "params.packing") == 0,
          "a grain of radius 0 is refused");
    cr_error_clear(&err);
    fill(&a);
  }

  /* LAMMPS's own layout: no image flags, extra header lines, comments */
  snprintf(path, sizeof path, "%s/lmp.data", dir);
  write_text(path,
             "LAMMPS data file via write_data, version 29 Sep 2021\n\n"
             "2 atoms\n2 atom types\n\n"
             "0 0.05 xlo xhi\n0.0 0.02 ylo yhi\n-1e-3 0.1 zlo zhi\n\n"
             "Atoms # sphere\n\n"
             "7 2 0.0033 2500 0.01 0.005 0.0016\n"
             "3 1 0.004 2600 0.02 0.015 0.006\n\n"
             "Velocities\n\n3 0.1 0.2 0.3 1 2 3\n7 0 0 0 0 0 0\n");
  REQUIRE_OK(dem_lammps_data_read(path, &b, &err), err);
  CHECK_MSG(b.n == 2 && b.id[0] == 7 && b.type[0] == 2 && b.radius[1] == 0.002,
        "LAMMPS layout read wrong");
  CHECK_MSG(b.mass[1] == 2600 * (4.0 * M_PI / 3.0 * 0.002 * 0.002 * 0.002),
        "mass as LAMMPS computes it");
  CHECK_MSG(b.vx[1] == 0.1 && b.wz[1] == 3 && b.vx[0] == 0, "velocities by id");
  CHECK_MSG(b.lo[2] == -1e-3 && b.hi[0] == 0.05, "box");
  dem_state_free(&b);

  write_text(path, "title\n\n1 atoms\n\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\n"
                   "Atoms # sphere\n\n1 1 0.003 2500 0.5\n");
  cr_error_clear(&err);
  CHECK_MSG(dem_lammps_data_read(path, &b, &err) != 0 &&
            strstr(err.message, "line 11") != NULL,
        "bad line reported: %s", err.message);

  /* Sparse ids read without a table sized by the largest id, and a header
  ** that claims more atoms than the file can hold is refused before any
  ** allocation (both matter for uploads to the daemon). */
  write_text(path, "title\n\n2 atoms\n\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\n"
                   "Atoms # sphere\n\n1000000000 1 0.003 2500 0.5 0.5 0.5\n"
                   "5 1 0.003 2500 0.2 0.2 0.2\n\n"
                   "Velocities\n\n1000000000 1 0 0 0 0 0\n5 0 2 0 0 0 0\n");
  cr_error_clear(&err);
  REQUIRE_OK(dem_lammps_data_read(path, &b, &err), err);
  CHECK_MSG(b.n == 2 && b.id[0] == 1000000000LL && b.vx[0] == 1 && b.vy[1] == 2,
        "sparse ids and their velocities");
  dem_state_free(&b);
  write_text(path, "title\n\n999999999999 atoms\n\n0 1 xlo xhi\n0 1 ylo yhi\n"
                   "0 1 zlo zhi\n\nAtoms # sphere\n\n1 1 0.003 2500 0.5 0.5 0.5\n");
  cr_error_clear(&err);
  CHECK_MSG(dem_lammps_data_read(path, &b, &err) != 0 &&
            strstr(err.message, "does not fit") != NULL,
        "inflated atom count refused: %s", err.message);
  overflowing_fields(path);

  snprintf(path, sizeof path, "%s/a.dump", dir);
  REQUIRE_OK(dem_lammps_dump_append(path, &a, 0, 1, &err), err);
  REQUIRE_OK(dem_lammps_dump_append(path, &a, 100, 0, &err), err);
  FILE *f = fopen(path, "r");
  char line[1024];
  int frames = 0, atoms_lines = 0, cols_ok = 0;
  while (f && fgets(line, sizeof line, f)) {
    if (strncmp(line, "ITEM: TIMESTEP", 14) == 0) frames++;
    if (strncmp(line, "ITEM: ATOMS id type x y z ix iy iz vx vy vz diameter",
                52) == 0)
      cols_ok++;
    if (line[0] != 'I') atoms_lines++;
  }
  if (f) fclose(f);
  CHECK_MSG(frames == 2 && cols_ok == 2, "dump frames %d, column lines %d", frames,
        cols_ok);
  CHECK_MSG(atoms_lines == 2 * (57 + 1 + 1 + 3), "dump has %d value lines",
        atoms_lines);

  dem_state_free(&a);
  char cmd[700];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (system(cmd) != 0) return 1;
  return check_report("test_dem_io");
}
