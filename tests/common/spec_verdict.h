/*
** spec_verdict: the verdict of the daemon's own validation
** (submission_validate: the envelope, then the kind's validation, with
** paths allowed relative to base_dir, as `creepd run` reads a spec) on one
** spec file, printed as one line for the schema agreement tests:
**     FILE<TAB>OK
**     FILE<TAB>ERR<TAB>FIELD<TAB>MESSAGE
** Shared by tests/dem/kind/dem_validate_spec.c and
** tests/sweep/sweep_validate_spec.c.
*/
#ifndef CR_TEST_SPEC_VERDICT_H
#define CR_TEST_SPEC_VERDICT_H

#include <jansson.h>
#include <stdio.h>

#include "submission.h"

/* 1 if the spec in file is valid, else 0. */
static inline int spec_verdict(const char *file, const char *base_dir) {
  json_error_t je;
  cr_error err;
  cr_error_clear(&err);
  json_t *spec = json_load_file(file, 0, &je);
  submission sub;
  int ok = 0;
  if (!spec) cr_error_set(&err, CR_EINVAL, "", "not JSON: %s", je.text);
  else {
    cr_spec_opts opts = {.allow_paths = 1, .base_dir = base_dir};
    ok = submission_validate(spec, 0, &opts, &sub, &err) == 0;
    if (ok) submission_free(&sub);
  }
  if (ok) printf("%s\tOK\n", file);
  else printf("%s\tERR\t%s\t%s\n", file, err.field, err.message);
  json_decref(spec);
  return ok;
}

#endif
