/*
** fuzz_lammps_data: libFuzzer harness of the LAMMPS data reader
** (dem_lammps_data_read, engine/lammps/lammps_io.c) and the packing checker
** an upload runs after it (dem_packing_check).  The reader takes a path,
** so each input is written to one temporary file of this process.
*/
#include <stdint.h>

#include "fuzz_file.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *path = fuzz_file_write(data, size);
  if (!path) return 0;
  dem_state s;
  cr_error err;
  cr_error_clear(&err);
  fuzz_check_packing(dem_lammps_data_read(path, &s, &err), &s, &err);
  return 0;
}
