/*
** fuzz_packing_h5: libFuzzer harness of the HDF5 packing reader
** (dem_packing_read_h5_loc, engine/dem/packing_h5.c) and the checker an
** upload runs after it.  The input is opened as an HDF5 file image in
** memory (the core driver), so no file is written; the HDF5 library's own
** parsing of the image is fuzzed with it.
*/
#include <hdf5.h>
#include <stdint.h>
#include <stdlib.h>

#include "fuzz_file.h"
#include "h5util.h"

static void check_group(hid_t f) {
  hid_t g = H5Gopen2(f, "packing", H5P_DEFAULT);
  if (g < 0) return;
  dem_state s;
  cr_error err;
  cr_error_clear(&err);
  fuzz_check_packing(dem_packing_read_h5_loc(g, &s, &err), &s, &err);
  H5Gclose(g);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static int quiet;
  if (!quiet) {
    cr_h5_quiet();
    quiet = 1;
  }
  if (size < 8) return 0;
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  if (fapl < 0) return 0;
  if (H5Pset_fapl_core(fapl, 65536, 0) >= 0 &&
      H5Pset_file_image(fapl, (void *)data, size) >= 0) {
    hid_t f = H5Fopen("fuzz-packing.h5", H5F_ACC_RDONLY, fapl);
    if (f >= 0) {
      check_group(f);
      H5Fclose(f);
    }
  }
  H5Pclose(fapl);
  return 0;
}
