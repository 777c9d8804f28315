/*
** sweep_validate_spec: validates dem_sweep job specs with the daemon's own
** code, paths relative to --base-dir, one verdict line per file
** (tests/common/spec_verdict.h).  Packing ids resolve to --packing FILE, which --make-packing first creates
** (a small random insertion: validation only needs the geometry).  The
** server limits are the defaults with max_mpi_ranks 4, so that verdicts do
** not depend on this machine's core count.  test_sweep_schema.py compares
** the verdicts with schemas/dem_sweep.schema.json.
*/
#include <jansson.h>
#include <stdio.h>
#include <string.h>

#include "h5util.h"
#include "prepare.h"
#include "kinds.h"
#include "spec_verdict.h"
#include "sweep_limits.h"

static char packing[4096];

static int resolve(void *user, const char *id, char *path, size_t n, cr_error *err) {
  (void)user;
  (void)id;
  (void)err;
  snprintf(path, n, "%s", packing);
  return 0;
}

static int make_packing(const char *path) {
  cr_dem_prepare_spec s;
  cr_dem_prepare_spec_default(&s);
  s.grains = 300;
  s.L_x_m = 10 * 0.0034;
  s.L_y_m = 5 * 0.0034;
  dem_state st;
  cr_dem_prepare_report rep;
  cr_error err;
  cr_error_clear(&err);
  if (cr_dem_prepare_insert(&s, NULL, &st, &rep, &err) != 0 ||
      cr_dem_prepare_write(&st, path, NULL, &err) != 0) {
    fprintf(stderr, "make-packing: %s\n", err.message);
    return -1;
  }
  dem_state_free(&st);
  return 0;
}

int main(int argc, char **argv) {
  const char *base = ".";
  cr_h5_quiet();
  kinds_init();
  /* The daemon's way: settings through the registry, its resolver as host. */
  static const cr_kind_host host = {resolve, NULL};
  json_t *settings = json_pack("{s:i}", "sweep_max_mpi_ranks", 4);
  cr_error cerr;
  cr_error_clear(&cerr);
  if (!settings || kinds_configure(settings, &host, NULL, &cerr) < 0) {
    fprintf(stderr, "sweep_validate_spec: %s\n", cerr.message);
    return 2;
  }
  json_decref(settings);
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--base-dir") == 0 && i + 1 < argc) {
      base = argv[++i];
      continue;
    }
    if ((strcmp(argv[i], "--packing") == 0 || strcmp(argv[i], "--make-packing") == 0) &&
        i + 1 < argc) {
      int make = argv[i][2] == 'm';
      snprintf(packing, sizeof packing, "%s", argv[++i]);
      if (make && make_packing(packing) < 0) return 2;
      continue;
    }
    spec_verdict(argv[i], base);
  }
  kinds_unconfigure();
  return 0;
}
