/*
** fuzz_file: the packing harnesses' temporary file and check (fuzz_file.h).
*/
#include "fuzz_file.h"

#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

static char path_g[64];

static void remove_file(void) {
  if (path_g[0]) unlink(path_g);
}

const char *fuzz_file_write(const uint8_t *data, size_t size) {
  if (!path_g[0]) {
    snprintf(path_g, sizeof path_g, "/tmp/creepd-fuzz-%ld.in", (long)getpid());
    atexit(remove_file);
  }
  FILE *f = fopen(path_g, "wb");
  if (!f) return NULL;
  size_t put = size ? fwrite(data, 1, size, f) : 0;
  if (fclose(f) != 0 || put != size) return NULL;
  return path_g;
}

void fuzz_check_packing(int rc, dem_state *s, const cr_error *err) {
  if (rc != 0) {
    if (err->code == CR_OK) abort(); /* refused without saying why */
    return;
  }
  dem_packing_rules rules;
  dem_packing_rules_default(&rules);
  cr_error mine;
  cr_error_clear(&mine);
  (void)dem_packing_check(s, &rules, "body", &mine);
  dem_state_free(s);
}
