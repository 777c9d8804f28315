/*
** lammps_cat: prints a LAMMPS data file or text dump as the project's own
** readers see it (dem_lammps_data_read, cr_lammps_dump_read_file), one
** line per grain in id order: "id type x y z ix iy iz vx vy vz radius"
** with %.17g, so that a test compares them with other readers exactly.
**
** Usage: lammps_cat data|dump FILE
*/
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dem.h"
#include "lammps_dump.h"

static void line(long long id, int type, double x, double y, double z, int ix, int iy, int iz,
                 double vx, double vy, double vz, double radius) {
  printf("%lld %d %.17g %.17g %.17g %d %d %d %.17g %.17g %.17g %.17g\n", id, type, x, y, z, ix,
         iy, iz, vx, vy, vz, radius);
}

static int cat_data(const char *path) {
  dem_state s;
  cr_error err;
  cr_error_clear(&err);
  if (dem_lammps_data_read(path, &s, &err) != 0) {
    fprintf(stderr, "lammps_cat: %s\n", err.message);
    return 1;
  }
  for (size_t i = 0; i < s.n; i++)
    line(s.id[i], s.type[i], s.x[i], s.y[i], s.z[i], s.ix[i], s.iy[i], s.iz[i], s.vx[i], s.vy[i],
         s.vz[i], s.radius[i]);
  dem_state_free(&s);
  return 0;
}

static int cat_dump(const char *path) {
  cr_lammps_dump_frame fr;
  memset(&fr, 0, sizeof fr);
  cr_error err;
  cr_error_clear(&err);
  if (cr_lammps_dump_read_file(path, &fr, &err) != 1 || !fr.ix || !fr.vx) {
    fprintf(stderr, "lammps_cat: %s: %s\n", path, err.message[0] ? err.message : "no image or velocity columns");
    cr_lammps_dump_frame_free(&fr);
    return 1;
  }
  printf("# step %lld\n", fr.step);
  for (size_t i = 0; i < fr.n; i++)
    line(fr.id[i], fr.type[i], fr.x[i], fr.y[i], fr.z[i], fr.ix[i], fr.iy[i], fr.iz[i], fr.vx[i],
         fr.vy[i], fr.vz[i], fr.radius[i]);
  cr_lammps_dump_frame_free(&fr);
  return 0;
}

int main(int argc, char **argv) {
  if (argc != 3 || (strcmp(argv[1], "data") && strcmp(argv[1], "dump"))) {
    fprintf(stderr, "usage: lammps_cat data|dump FILE\n");
    return 2;
  }
  return strcmp(argv[1], "data") == 0 ? cat_data(argv[2]) : cat_dump(argv[2]);
}
