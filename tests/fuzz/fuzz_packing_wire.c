/*
** fuzz_packing_wire: libFuzzer harness of the reader of the HDF5 upload
** child's answer (engine/dem/packing_wire.c), the one parser the daemon
** runs on bytes a possibly subverted child wrote, and the checker the
** daemon runs after it.  The first byte picks where the stream is split
** in two, so that the incremental reader sees chunks end anywhere.
*/
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_file.h"
#include "packing_wire.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size < 1) return 0;
  size_t split = data[0];
  data++, size--;
  if (split > size) split = size;
  dem_wire_reader r;
  dem_wire_reader_init(&r, 1u << 24, 100000);
  cr_error err;
  cr_error_clear(&err);
  dem_wire_answer a;
  int rc = dem_wire_reader_feed(&r, data, split, &err);
  if (rc == 0) rc = dem_wire_reader_feed(&r, data + split, size - split, &err);
  if (rc == 0) rc = dem_wire_reader_finish(&r, &a, &err);
  dem_wire_reader_free(&r);
  if (rc != 0) {
    if (err.code == CR_OK) abort(); /* refused without saying why */
    return 0;
  }
  if (a.kind == DEM_WIRE_REFUSAL) {
    /* text the daemon may put in a JSON error */
    if (a.refusal.code == CR_OK || !a.refusal.message[0] ||
        strlen(a.refusal.message) >= sizeof a.refusal.message)
      abort();
    dem_wire_answer_free(&a);
    return 0;
  }
  fuzz_check_packing(0, &a.state, &err); /* and frees it */
  return 0;
}
