/*
** test_packing_sandbox: the parent and child sides of reading an HDF5
** upload in a child (server/packing_sandbox.c) with the real creepd binary
** (argv[1]) as the child: a sound packing converted to a canonical file,
** what the readers refuse answered in their words, a child that cannot
** start or is refused its arguments an I/O error (500, not the body's
** fault).  The hostile files and the limits, through the whole daemon, are
** test_packings_sandbox.py's.
*/
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "dem.h"
#include "packing_sandbox.h"
#include "packings.h"

static char dir[64];

static void path_in(char *out, size_t n, const char *name) {
  snprintf(out, n, "%s/%s", dir, name);
}

/* A packing of three grains written by creepd's own writer. */
static int write_sound(const char *path) {
  dem_state s;
  cr_error err;
  cr_error_clear(&err);
  if (dem_state_alloc(&s, 3, &err) != 0) return -1;
  s.lo[0] = s.lo[1] = s.lo[2] = 0;
  s.hi[0] = s.hi[1] = s.hi[2] = 0.01;
  for (size_t i = 0; i < 3; i++) {
    s.radius[i] = 0.001;
    s.mass[i] = 1e-5;
    s.x[i] = s.y[i] = 0.002 + 0.003 * (double)i;
    s.z[i] = 0.002;
  }
  int rc = dem_packing_write_h5(path, &s, &err);
  dem_state_free(&s);
  return rc;
}

static void convert_cases(void) {
  char sound[128], out[128], text[128], none[128];
  path_in(sound, sizeof sound, "sound.h5");
  path_in(out, sizeof out, "out.h5");
  path_in(text, sizeof text, "text.h5");
  path_in(none, sizeof none, "none.h5");
  CHECK_INT(write_sound(sound), 0);
  cr_error err;
  cr_error_clear(&err);
  CHECK_INT(packing_sandbox_convert(sound, out, &err), 0);
  CHECK_MSG(access(out, R_OK) == 0, "no canonical file: %s", err.message);
  FILE *f = fopen(text, "w");
  CHECK(f != NULL);
  if (f) {
    fputs("LAMMPS data file, not HDF5\n", f);
    fclose(f);
  }
  cr_error_clear(&err);
  CHECK(packing_sandbox_convert(text, out, &err) < 0);
  CHECK_INT(err.code, CR_EINVAL);
  CHECK_STR(err.field, "body");
  CHECK_HAS(err.message, "body: Content-Type says HDF5 but the body is not an HDF5 file");
  CHECK(strstr(err.message, "body: body:") == NULL);
  cr_error_clear(&err);
  CHECK(packing_sandbox_convert(none, out, &err) < 0); /* the upload vanished */
  CHECK_INT(err.code, CR_EIO);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: test_packing_sandbox CREEPD_BINARY\n");
    return 2;
  }
  snprintf(dir, sizeof dir, "/tmp/test_packing_sandbox_%ld", (long)getpid());
  CHECK_INT(mkdir(dir, 0700), 0);
  CHECK_INT(packing_sandbox_enabled(), 0); /* in process until enabled */
  packing_sandbox_limits lim = {256u << 20, 20, 1000};
  CHECK_INT(packing_sandbox_enable(argv[1], &lim), 0);
  CHECK_INT(packing_sandbox_enabled(), 1);
  convert_cases();

  /* The child refuses arguments not the daemon's, and a parent not its own. */
  char *bad_args[] = {"packing-convert", "in", "out"};
  CHECK_INT(packing_sandbox_child_main(3, bad_args), 2);
  char parent[32];
  snprintf(parent, sizeof parent, "%ld", (long)getpid());
  char *not_mine[] = {"packing-convert", "--max-bytes", "268435456", "--timeout-s", "5",
                      "--max-grains", "10", "--parent", parent, "in", "out"};
  CHECK_INT(packing_sandbox_child_main(11, not_mine), 2);

  char sound[128], out[128];
  path_in(sound, sizeof sound, "sound.h5");
  path_in(out, sizeof out, "out.h5");
  cr_error err;
  cr_error_clear(&err);
  packing_sandbox_limits missing = lim;
  CHECK_INT(packing_sandbox_enable("/nonexistent/creepd", &missing), 0);
  CHECK(packing_sandbox_convert(sound, out, &err) < 0);
  CHECK_INT(err.code, CR_EIO);
  CHECK_HAS(err.message, "cannot start /nonexistent/creepd packing-convert");

  unlink(out);
  unlink(sound);
  char text[128];
  path_in(text, sizeof text, "text.h5");
  unlink(text);
  rmdir(dir);
  return check_report("test_packing_sandbox");
}
