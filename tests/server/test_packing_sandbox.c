/*
** test_packing_sandbox: the parent and child sides of reading an HDF5
** upload in a child (server/packing_sandbox.c) with the real creepd binary
** (argv[1]) as the child: a sound packing's grains come back over the
** pipe, what the readers refuse is answered in their words, a child that
** cannot start or is refused its arguments is an I/O error (500, not the
** body's fault).  Then a subverted child (a script standing in for
** creepd) answering with a stream that breaks the wire's rules: cut short,
** too long, an HDF5 file instead, a count beyond the limits, a NaN, and a
** refusal with an odd field: each refused, nothing left behind.  The
** hostile files and the limits, through the whole daemon, are
** test_packings_sandbox.py's.
*/
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "dem.h"
#include "packing_sandbox.h"
#include "packing_wire.h"
#include "packings.h"

static char dir[64];

static void path_in(char *out, size_t n, const char *name) {
  snprintf(out, n, "%s/%s", dir, name);
}

static void three_grains(dem_state *s) {
  cr_error err;
  cr_error_clear(&err);
  dem_state_alloc(s, 3, &err);
  s->lo[0] = s->lo[1] = s->lo[2] = 0;
  s->hi[0] = s->hi[1] = s->hi[2] = 0.01;
  for (size_t i = 0; i < 3; i++) {
    s->radius[i] = 0.001;
    s->mass[i] = 1e-5;
    s->x[i] = s->y[i] = 0.002 + 0.003 * (double)i;
    s->z[i] = 0.002;
    s->vx[i] = 0.01 * (double)i;
  }
}

/* A packing of three grains written by creepd's own writer. */
static int write_sound(const char *path) {
  dem_state s;
  cr_error err;
  cr_error_clear(&err);
  three_grains(&s);
  int rc = dem_packing_write_h5_walls(path, &s, DEM_WALLS_FLAT, &err);
  dem_state_free(&s);
  return rc;
}

static int read_upload(const char *in, dem_state *s, cr_error *err) {
  dem_walls_kind walls;
  dem_packing_rules rules;
  cr_error_clear(err);
  return packing_sandbox_read(in, s, &walls, &rules, err);
}

static void convert_cases(void) {
  char sound[128], text[128], none[128];
  path_in(sound, sizeof sound, "sound.h5");
  path_in(text, sizeof text, "text.h5");
  path_in(none, sizeof none, "none.h5");
  CHECK_INT(write_sound(sound), 0);
  cr_error err;
  cr_error_clear(&err);
  dem_state s;
  dem_walls_kind walls = DEM_WALLS_NONE;
  dem_packing_rules rules;
  CHECK_MSG(packing_sandbox_read(sound, &s, &walls, &rules, &err) == 0, "%s", err.message);
  CHECK_INT(s.n, 3);
  CHECK_INT(walls, DEM_WALLS_FLAT);
  CHECK(rules.r_min_m == 0.001 && rules.r_max_m == 0.001); /* its summary's range */
  if (s.n == 3) {
    CHECK(s.vx[2] == 0.02 && s.x[1] == 0.005 && s.id[2] == 3);
    store_packing p;
    char out[128];
    path_in(out, sizeof out, "out.h5");
    CHECK_INT(packings_write_canonical(&s, walls, &rules, out, &p, &err), 0);
    CHECK_INT(p.grains, 3);
    CHECK(access(out, R_OK) == 0);
    unlink(out);
  }
  dem_state_free(&s);
  FILE *f = fopen(text, "w");
  CHECK(f != NULL);
  if (f) {
    fputs("LAMMPS data file, not HDF5\n", f);
    fclose(f);
  }
  CHECK(read_upload(text, &s, &err) < 0);
  CHECK_INT(err.code, CR_EINVAL);
  CHECK_STR(err.field, "body");
  CHECK_HAS(err.message, "body: Content-Type says HDF5 but the body is not an HDF5 file");
  CHECK(strstr(err.message, "body: body:") == NULL);
  CHECK(read_upload(none, &s, &err) < 0); /* the upload vanished */
  CHECK_INT(err.code, CR_EIO);
}

/* ---- a subverted child ---------------------------------------------- */

typedef struct bytes {
  char *data;
  size_t len;
} bytes;

static bytes sound_stream(void) {
  bytes b = {0};
  dem_state s;
  three_grains(&s);
  FILE *f = open_memstream(&b.data, &b.len);
  CHECK_INT(dem_wire_write_packing(f, &s, DEM_WALLS_NONE, NULL), 0);
  fclose(f);
  dem_state_free(&s);
  return b;
}

static void put64(char *p, uint64_t v) {
  for (int k = 0; k < 8; k++) p[k] = (char)(v >> (8 * k));
}

/* The fake child answers with the bytes of `answer`, then exits 0. */
static void answer_with(const char *answer, const void *data, size_t len) {
  FILE *f = fopen(answer, "wb");
  CHECK(f != NULL);
  if (!f) return;
  CHECK_INT(fwrite(data, 1, len, f), len);
  fclose(f);
}

static void refused_answer(const char *answer, const void *data, size_t len,
                           const char *why) {
  answer_with(answer, data, len);
  char sound[128];
  path_in(sound, sizeof sound, "sound.h5");
  dem_state s;
  cr_error err;
  CHECK_MSG(read_upload(sound, &s, &err) < 0, "accepted: %s", why);
  CHECK_INT(err.code, CR_EINVAL);
  CHECK_STR(err.field, "body");
  CHECK_MSG(strstr(err.message, why) != NULL, "[%s] lacks [%s]", err.message, why);
  CHECK(s.id == NULL);
}

static void subverted_child(void) {
  char script[128], answer[128];
  path_in(script, sizeof script, "fake-creepd");
  path_in(answer, sizeof answer, "answer");
  FILE *f = fopen(script, "w");
  CHECK(f != NULL);
  if (!f) return;
  fprintf(f, "#!/bin/sh\nexec cat '%s'\n", answer);
  fclose(f);
  CHECK_INT(chmod(script, 0700), 0);
  packing_sandbox_limits lim = {64u << 20, 20, 1000};
  CHECK_INT(packing_sandbox_enable(script, &lim), 0);

  bytes b = sound_stream();
  char sound[128];
  path_in(sound, sizeof sound, "sound.h5");
  dem_state s;
  cr_error err;
  answer_with(answer, b.data, b.len); /* the fake child can answer well */
  CHECK_MSG(read_upload(sound, &s, &err) == 0, "%s", err.message);
  CHECK_INT(s.n, 3);
  dem_state_free(&s);

  refused_answer(answer, b.data, b.len - 3, "gave no usable answer (the stream ends after");
  char *more = malloc(b.len + 100);
  memcpy(more, b.data, b.len);
  memset(more + b.len, 0, 100);
  refused_answer(answer, more, b.len + 100, "the stream goes on past its 480 bytes");
  /* the HDF5 file itself, as a child that wrote the old canonical file */
  FILE *h = fopen(sound, "rb");
  static char h5[1 << 16];
  size_t n = h ? fread(h5, 1, sizeof h5, h) : 0;
  if (h) fclose(h);
  refused_answer(answer, h5, n, "not a creepd packing stream (no magic)");
  memcpy(more, b.data, b.len);
  put64(more + 24, 1000000); /* within no limit: refused from the head */
  /* the upload (sound.h5, some KB) can declare no more than its bytes / 16 */
  struct stat st;
  CHECK_INT(stat(sound, &st), 0);
  long long most = (long long)st.st_size / DEM_PACKING_H5_MIN_GRAIN_BYTES;
  CHECK(most > 3 && most < 1000);
  char want[96];
  snprintf(want, sizeof want, "1000000 grains declared; at most %lld", most);
  refused_answer(answer, more, b.len, want);
  put64(more + 24, (uint64_t)most); /* within the limits, then cut */
  snprintf(want, sizeof want, "short of %zu", dem_wire_packing_bytes(most));
  refused_answer(answer, more, b.len, want);
  memcpy(more, b.data, b.len);
  put64(more + 96 + 8 * 3 * 4 + 8, UINT64_C(0x7ff8000000000000)); /* x of grain 1: NaN */
  refused_answer(answer, more, b.len, "grain 1: x is not finite");
  free(more);
  free(b.data);

  /* a refusal keeps its field and message */
  cr_error said;
  cr_error_clear(&said);
  cr_error_set(&said, CR_EINVAL, "body", "grain 9: type 7 is unknown");
  bytes r = {0};
  FILE *m = open_memstream(&r.data, &r.len);
  CHECK_INT(dem_wire_write_refusal(m, &said, 0), 0);
  fclose(m);
  answer_with(answer, r.data, r.len);
  CHECK(read_upload(sound, &s, &err) < 0);
  CHECK_STR(err.field, "body");
  CHECK_STR(err.message, "body: grain 9: type 7 is unknown");
  free(r.data);
  unlink(script);
  unlink(answer);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: test_packing_sandbox CREEPD_BINARY\n");
    return 2;
  }
  snprintf(dir, sizeof dir, "/tmp/test_packing_sandbox_%ld", (long)getpid());
  CHECK_INT(mkdir(dir, 0700), 0);
  CHECK_INT(packing_sandbox_enabled(), 0); /* in process until enabled */
  packing_sandbox_limits lim = {256u << 20, 20, 1000};
  CHECK_INT(packing_sandbox_enable(argv[1], &lim), 0);
  CHECK_INT(packing_sandbox_enabled(), 1);
  convert_cases();

  /* The child refuses arguments not the daemon's, and a parent not its own. */
  char *bad_args[] = {"packing-convert", "in", "out"};
  CHECK_INT(packing_sandbox_child_main(3, bad_args), 2);
  char parent[32];
  snprintf(parent, sizeof parent, "%ld", (long)getpid());
  char *not_mine[] = {"packing-convert", "--max-bytes", "268435456", "--timeout-s", "5",
                      "--max-grains", "10", "--parent", parent, "in"};
  CHECK_INT(packing_sandbox_child_main(10, not_mine), 2);

  char sound[128];
  path_in(sound, sizeof sound, "sound.h5");
  cr_error err;
  dem_state s;
  packing_sandbox_limits missing = lim;
  CHECK_INT(packing_sandbox_enable("/nonexistent/creepd", &missing), 0);
  CHECK(read_upload(sound, &s, &err) < 0);
  CHECK_INT(err.code, CR_EIO);
  CHECK_HAS(err.message, "cannot start /nonexistent/creepd packing-convert");

  subverted_child();

  unlink(sound);
  char text[128];
  path_in(text, sizeof text, "text.h5");
  unlink(text);
  CHECK_INT(rmdir(dir), 0);
  return check_report("test_packing_sandbox");
}
