/*
** run_spec: runs one landscape or flux_fit spec file through the cr_kind
** interface, as `creepd run` will: validate, run into OUT/result.h5.tmp,
** rename, write OUT/result.json.  Used by the tests (HDF5 layout check) and
** by hand.  Usage: run_spec SPEC.json OUTDIR
*/
#include <stdio.h>
#include <stdlib.h>

#include "atomic_file.h"
#include "spec_util.h"

int main(int argc, char **argv) {
  if (argc != 3) {
    fprintf(stderr, "usage: %s SPEC.json OUTDIR\n", argv[0]);
    return 64;
  }
  cr_error err;
  const cr_kind *kind = NULL;
  int unreadable;
  json_t *params = spec_file_validate(argv[1], &kind, &unreadable, &err);
  if (unreadable) return 2;
  if (!params) {
    fprintf(stderr, "%s: %s\n", cr_code_name(err.code), err.message);
    return 2;
  }
  char h5[4096], h5tmp[4096], js[4096];
  snprintf(h5, sizeof h5, "%s/result.h5", argv[2]);
  snprintf(h5tmp, sizeof h5tmp, "%s/result.h5.tmp", argv[2]);
  snprintf(js, sizeof js, "%s/result.json", argv[2]);
  if (cr_mkdir_p(argv[2]) < 0) {
    perror(argv[2]);
    return 2;
  }
  json_t *result = NULL;
  int rc = kind->run(params, NULL, h5tmp, &result, &err);
  json_decref(params);
  if (rc) {
    fprintf(stderr, "%s: %s\n", cr_code_name(err.code), err.message);
    return 3;
  }
  char *text = json_dumps(result, JSON_INDENT(1) | JSON_SORT_KEYS);
  json_decref(result);
  int bad = !text || cr_file_commit(h5tmp, h5) < 0 ||
            cr_file_write_atomic(js, text, strlen(text)) < 0;
  free(text);
  if (bad) {
    perror("writing results");
    return 2;
  }
  return 0;
}
