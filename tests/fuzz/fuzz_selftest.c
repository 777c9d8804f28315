/*
** fuzz_selftest: a libFuzzer harness with planted faults, for the test of
** bounded_run.py's verdicts (fuzz.bounded_run): each fault that is
** creepd's must fail a bounded run, whatever library it passes through.
** The input picks the fault by its whole text ("FAULT:over-read" and so on),
** compared through a hash, which the fuzzer's comparison tracing cannot
** solve in a bounded run: its mutations then add no fault of another kind
** to a run, and a run from another input plants none.
**
**   over-read        creepd's code reads past a buffer it allocated
**   hdf5-over-write  HDF5 writes past a buffer that creepd allocated (a
**                    dataset of 8 doubles read into room for 1): the
**                    access is in libhdf5, the memory is creepd's
**   signed-overflow  UndefinedBehaviorSanitizer's
**   leak             64 bytes lost
**   endless          a loop without end in creepd's code
**   arm              nothing, but the next input in the same process reads
**                    past a buffer: a fault that no replay of the saved
**                    input brings back
**
** The names differ in length and in most bytes, so that no one mutation
** turns one planted fault into another.
*/
#include <hdf5.h>
#include <limits.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static volatile int sink_g;

static void over_read(void) {
  char *p = malloc(8);
  if (!p) return;
  memset(p, 1, 8);
  sink_g = p[8 + sink_g];
  free(p);
}

static void hdf5_over_write(void) {
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_fapl_core(fapl, 4096, 0);
  hid_t f = H5Fcreate("selftest.h5", H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  hsize_t n = 8;
  hid_t space = H5Screate_simple(1, &n, NULL);
  hid_t d = H5Dcreate2(f, "x", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  double eight[8] = {0};
  H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, eight);
  double *one = malloc(sizeof *one);
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, one);
  free(one);
  H5Dclose(d);
  H5Sclose(space);
  H5Fclose(f);
  H5Pclose(fapl);
}

static void signed_overflow(void) {
  int x = INT_MAX - sink_g;
  sink_g = x + 1;
}

/* Kept in a volatile so that the compiler cannot elide the allocation,
** then lost. */
static void *volatile leaked_g;

static void leak(void) {
  leaked_g = malloc(64);
  leaked_g = NULL;
}

static volatile unsigned spin_g; /* unsigned: its wrap is no fault */

static void endless(void) {
  for (;;) spin_g++;
}

/* FNV-1a, 64 bits. */
static uint64_t fnv1a(const uint8_t *data, size_t size) {
  uint64_t h = 14695981039346656037ull;
  for (size_t i = 0; i < size; i++) h = (h ^ data[i]) * 1099511628211ull;
  return h;
}

static int armed_g;

static void arm(void) { armed_g = 1; }

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static const struct {
    const char *name;
    void (*plant)(void);
  } faults[] = {{"FAULT:over-read", over_read}, {"FAULT:hdf5-over-write", hdf5_over_write},
                {"FAULT:signed-overflow", signed_overflow}, {"FAULT:leak", leak},
                {"FAULT:endless", endless}, {"FAULT:arm", arm}};
  if (armed_g) {
    armed_g = 0;
    over_read();
  }
  uint64_t h = fnv1a(data, size);
  for (size_t i = 0; i < sizeof faults / sizeof faults[0]; i++) {
    const char *name = faults[i].name;
    if (h == fnv1a((const uint8_t *)name, strlen(name))) faults[i].plant();
  }
  return 0;
}
