/*
** dem_validate_spec: validates `dem` job specs with the daemon's own code
** (submission_validate: the envelope, then the kind's validation, with paths
** allowed relative to --base-dir, as `creepd run` reads a spec), one line per
** file:
**     FILE<TAB>OK
**     FILE<TAB>ERR<TAB>FIELD<TAB>MESSAGE
** test_dem_schema.py compares these verdicts with schemas/dem.schema.json.
*/
#include <jansson.h>
#include <stdio.h>
#include <string.h>

#include "h5util.h"
#include "kinds.h"
#include "submission.h"

int main(int argc, char **argv) {
  const char *base = ".";
  int bad = 0;
  cr_h5_quiet();
  kinds_init();
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--base-dir") == 0 && i + 1 < argc) {
      base = argv[++i];
      continue;
    }
    json_error_t je;
    cr_error err = {0};
    json_t *spec = json_load_file(argv[i], 0, &je);
    submission sub;
    int ok = 0;
    if (!spec) cr_error_set(&err, CR_EINVAL, "", "not JSON: %s", je.text);
    else {
      cr_spec_opts opts = {.allow_paths = 1, .base_dir = base};
      ok = submission_validate(spec, 0, &opts, &sub, &err) == 0;
      if (ok) submission_free(&sub);
    }
    if (ok) printf("%s\tOK\n", argv[i]);
    else printf("%s\tERR\t%s\t%s\n", argv[i], err.field, err.message);
    bad += !ok;
    json_decref(spec);
  }
  return 0;
}
