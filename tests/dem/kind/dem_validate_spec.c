/*
** dem_validate_spec: validates `dem` job specs with the daemon's own code,
** paths relative to --base-dir, one verdict line per file
** (tests/common/spec_verdict.h).  test_dem_schema.py compares these
** verdicts with schemas/dem.schema.json.
*/
#include <string.h>

#include "h5util.h"
#include "kinds.h"
#include "spec_verdict.h"

int main(int argc, char **argv) {
  const char *base = ".";
  cr_h5_quiet();
  kinds_init();
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--base-dir") == 0 && i + 1 < argc) {
      base = argv[++i];
      continue;
    }
    spec_verdict(argv[i], base);
  }
  return 0;
}
