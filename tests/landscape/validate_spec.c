/*
** validate_spec: validates one spec file with the engine, as the schema
** agreement test needs.  Usage: validate_spec SPEC.json
** Valid: exit 0, the canonical params on stdout.  Invalid: exit 1 and
** "FIELD<TAB>MESSAGE" on stdout.  Unreadable file: exit 2.
*/
#include <stdio.h>
#include <stdlib.h>

#include "spec_util.h"

int main(int argc, char **argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: %s SPEC.json\n", argv[0]);
    return 2;
  }
  cr_error err;
  const cr_kind *kind = NULL;
  int unreadable;
  json_t *canonical = spec_file_validate(argv[1], &kind, &unreadable, &err);
  if (unreadable) return 2;
  if (!canonical) {
    printf("%s\t%s\n", err.field, err.message);
    return 1;
  }
  char *text = json_dumps(canonical, JSON_COMPACT | JSON_SORT_KEYS);
  json_decref(canonical);
  if (!text) return 2;
  printf("%s\n", text);
  free(text);
  return 0;
}
