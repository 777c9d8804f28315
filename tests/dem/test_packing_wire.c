/*
** test_packing_wire: the HDF5 upload reader's answer stream
** (engine/dem/packing_wire.c): a packing and a refusal read back as
** written, whatever the chunks it arrives in; a stream cut short, one
** going on, a count beyond the limits (before anything is allocated), a
** bad magic or version, a NaN and an integer beyond its column refused.
*/
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "dem.h"
#include "packing_wire.h"

#define MAX_BYTES (1u << 20)
#define MAX_GRAINS 1000

typedef struct stream {
  char *data;
  size_t len;
} stream;

static void sample_state(dem_state *s, size_t n) {
  cr_error err;
  cr_error_clear(&err);
  dem_state_alloc(s, n, &err);
  for (int k = 0; k < 3; k++) {
    s->lo[k] = -0.01 * (k + 1);
    s->hi[k] = 0.02 * (k + 1);
  }
  for (size_t i = 0; i < n; i++) {
    double f = (double)i;
    s->id[i] = 1000 + 7 * (long long)i;
    s->type[i] = i % 3 == 0 ? DEM_TYPE_FROZEN : DEM_TYPE_MOBILE;
    s->radius[i] = 0.001 + 1e-5 * f;
    s->mass[i] = 2e-6 + 1e-9 * f;
    s->x[i] = 0.001 * f, s->y[i] = -0.002 * f, s->z[i] = 0.003 + f;
    s->ix[i] = (int)i - 2, s->iy[i] = -(int)i, s->iz[i] = 0;
    s->vx[i] = 0.1 * f, s->vy[i] = -0.2, s->vz[i] = 1e-300;
    s->wx[i] = 3, s->wy[i] = -4 * f, s->wz[i] = 5e10;
  }
}

static stream packing_stream(const dem_state *s, dem_walls_kind walls) {
  stream st = {0};
  FILE *f = open_memstream(&st.data, &st.len);
  dem_packing_rules declared;
  dem_packing_rules_default(&declared);
  declared.r_min_m = 0.001;
  declared.r_max_m = 0.002;
  CHECK_INT(dem_wire_write_packing(f, s, walls, &declared), 0);
  fclose(f);
  return st;
}

/* Feeds st in chunks of `chunk` bytes (0: all at once); finish's rc. */
static int read_stream(const void *data, size_t len, size_t chunk, dem_wire_answer *out,
                       cr_error *err) {
  dem_wire_reader r;
  dem_wire_reader_init(&r, MAX_BYTES, MAX_GRAINS);
  cr_error_clear(err);
  int rc = 0;
  const char *p = data;
  for (size_t off = 0; off < len && rc == 0;) {
    size_t n = chunk && chunk < len - off ? chunk : len - off;
    rc = dem_wire_reader_feed(&r, p + off, n, err);
    off += n;
  }
  if (rc == 0) rc = dem_wire_reader_finish(&r, out, err);
  dem_wire_reader_free(&r);
  return rc;
}

static int same_state(const dem_state *a, const dem_state *b) {
  if (a->n != b->n || memcmp(a->lo, b->lo, sizeof a->lo) || memcmp(a->hi, b->hi, sizeof a->hi))
    return 0;
  size_t d = a->n * sizeof(double), i = a->n * sizeof(int);
  return !memcmp(a->id, b->id, a->n * sizeof(long long)) && !memcmp(a->type, b->type, i) &&
         !memcmp(a->radius, b->radius, d) && !memcmp(a->mass, b->mass, d) &&
         !memcmp(a->x, b->x, d) && !memcmp(a->y, b->y, d) && !memcmp(a->z, b->z, d) &&
         !memcmp(a->ix, b->ix, i) && !memcmp(a->iy, b->iy, i) && !memcmp(a->iz, b->iz, i) &&
         !memcmp(a->vx, b->vx, d) && !memcmp(a->vy, b->vy, d) && !memcmp(a->vz, b->vz, d) &&
         !memcmp(a->wx, b->wx, d) && !memcmp(a->wy, b->wy, d) && !memcmp(a->wz, b->wz, d);
}

static void round_trips(void) {
  dem_state s;
  sample_state(&s, 37);
  stream st = packing_stream(&s, DEM_WALLS_ROUGH);
  CHECK_INT(st.len, dem_wire_packing_bytes(37));
  size_t chunks[] = {0, 1, 3, 7, 8, 9, 95, 96, 97, 4096};
  for (size_t k = 0; k < sizeof chunks / sizeof chunks[0]; k++) {
    dem_wire_answer a;
    cr_error err;
    CHECK_MSG(read_stream(st.data, st.len, chunks[k], &a, &err) == 0, "chunk %zu: %s",
              chunks[k], err.message);
    CHECK_INT(a.kind, DEM_WIRE_PACKING);
    CHECK_INT(a.walls, DEM_WALLS_ROUGH);
    CHECK(a.rules.r_min_m == 0.001 && a.rules.r_max_m == 0.002);
    CHECK(a.rules.speed_max_m_s == DEM_PACKING_SPEED_MAX_M_S);
    CHECK_MSG(a.kind == DEM_WIRE_PACKING && same_state(&a.state, &s), "chunk %zu",
              chunks[k]);
    dem_wire_answer_free(&a);
  }
  free(st.data);
  dem_state_free(&s);

  /* no grains: the head alone */
  dem_state none;
  sample_state(&none, 0);
  st = packing_stream(&none, DEM_WALLS_NONE);
  dem_wire_answer a;
  cr_error err;
  CHECK_INT(read_stream(st.data, st.len, 0, &a, &err), 0);
  CHECK_INT(a.state.n, 0);
  dem_wire_answer_free(&a);
  free(st.data);
  dem_state_free(&none);

  /* a refusal keeps its code, field, message and memory flag */
  cr_error refusal;
  cr_error_clear(&refusal);
  cr_error_set(&refusal, CR_EINVAL, "body", "grain 7: speed 2e+03 m/s is above 1e+03 m/s \xc2\xb5");
  stream rs = {0};
  FILE *f = open_memstream(&rs.data, &rs.len);
  CHECK_INT(dem_wire_write_refusal(f, &refusal, 1), 0);
  fclose(f);
  for (size_t chunk = 0; chunk < 40; chunk += 13) {
    CHECK_INT(read_stream(rs.data, rs.len, chunk, &a, &err), 0);
    CHECK_INT(a.kind, DEM_WIRE_REFUSAL);
    CHECK_INT(a.refusal.code, CR_EINVAL);
    CHECK_STR(a.refusal.field, "body");
    CHECK_STR(a.refusal.message, refusal.message);
    CHECK_INT(a.out_of_memory, 1);
    dem_wire_answer_free(&a);
  }
  free(rs.data);
}

static void refused(const void *data, size_t len, const char *why) {
  dem_wire_answer a;
  cr_error err;
  for (size_t chunk = 0; chunk < 10; chunk += 9) {
    CHECK_MSG(read_stream(data, len, chunk, &a, &err) < 0, "accepted: %s", why);
    CHECK_INT(err.code, CR_EINVAL);
    CHECK_MSG(strstr(err.message, why) != NULL, "[%s] lacks [%s]", err.message, why);
  }
}

static void put64(char *p, uint64_t v) {
  for (int k = 0; k < 8; k++) p[k] = (char)(v >> (8 * k));
}

static void put_double(char *p, double d) {
  uint64_t v;
  memcpy(&v, &d, sizeof v);
  put64(p, v);
}

static void hostile_streams(void) {
  dem_state s;
  size_t n = 5;
  sample_state(&s, n);
  stream st = packing_stream(&s, DEM_WALLS_FLAT);
  char *b = malloc(st.len + 1);

  /* cut at every length, one byte more */
  for (size_t cut = 0; cut < st.len; cut++) {
    dem_wire_answer a;
    cr_error err;
    CHECK_MSG(read_stream(st.data, cut, 0, &a, &err) < 0, "accepted %zu bytes", cut);
  }
  refused(st.data, 40, "the stream ends after 40 bytes, short of 96");
  refused(st.data, st.len - 1, "short of 736");
  memcpy(b, st.data, st.len);
  b[st.len] = 0;
  refused(b, st.len + 1, "the stream goes on past its 736 bytes");

  memcpy(b, st.data, st.len);
  b[0] = 'C';
  refused(b, st.len, "no magic");
  memcpy(b, st.data, st.len);
  b[8] = 2;
  refused(b, st.len, "stream format version 2");
  memcpy(b, st.data, st.len);
  b[12] = 9;
  refused(b, st.len, "unknown answer 9");
  memcpy(b, st.data, st.len);
  b[16] = 3;
  refused(b, st.len, "side walls 3 unknown");

  /* counts beyond the limits, refused from the head alone */
  memcpy(b, st.data, st.len);
  put64(b + 24, (uint64_t)1 << 62);
  refused(b, 96, "4611686018427387904 grains declared; at most 1000");
  put64(b + 24, UINT64_MAX);
  refused(b, 96, "grains declared; at most 1000");
  dem_wire_answer a;
  cr_error err;
  dem_wire_reader r;
  dem_wire_reader_init(&r, 96 + 128 * 4, 1000); /* 5 grains need 736 bytes */
  cr_error_clear(&err);
  CHECK(dem_wire_reader_feed(&r, st.data, st.len, &err) < 0);
  CHECK_HAS(err.message, "5 grains make 736 bytes; at most 608");
  CHECK(r.ans.state.id == NULL); /* nothing allocated */
  dem_wire_reader_free(&r);

  /* not finite: the box, the declared range, a column; an int beyond */
  memcpy(b, st.data, st.len);
  put_double(b + 32, NAN);
  refused(b, st.len, "a box or radius figure is not finite");
  memcpy(b, st.data, st.len);
  put_double(b + 88, -INFINITY);
  refused(b, st.len, "a box or radius figure is not finite");
  memcpy(b, st.data, st.len);
  put_double(b + 80, 1), put_double(b + 88, 0.5);
  refused(b, st.len, "the declared radius range is empty");
  memcpy(b, st.data, st.len);
  put_double(b + 96 + 8 * (11 * n + 3), NAN); /* vy, grain 3 */
  refused(b, st.len, "grain 3: vy is not finite");
  memcpy(b, st.data, st.len);
  put64(b + 96 + 8 * (1 * n + 2), (uint64_t)INT32_MAX + 1); /* type, grain 2 */
  refused(b, st.len, "grain 2: type 2147483648 is beyond an int");
  memcpy(b, st.data, st.len);
  put64(b + 96 + 8 * (8 * n + 4), (uint64_t)(int64_t)INT32_MIN - 1); /* iy, grain 4 */
  refused(b, st.len, "grain 4: iy -2147483649 is beyond an int");
  free(b);
  free(st.data);
  dem_state_free(&s);

  /* refusals: lengths, codes, text */
  char rb[64] = "creepdPW";
  rb[8] = 1, rb[12] = 2;
  memset(rb + 16, 0, 16);
  rb[16] = CR_EINVAL;
  rb[24] = 4, rb[28] = 5;
  memcpy(rb + 32, "bodyhello", 9);
  CHECK_INT(read_stream(rb, 41, 0, &a, &err), 0);
  CHECK_STR(a.refusal.message, "hello");
  dem_wire_answer_free(&a);
  rb[34] = '\n';
  refused(rb, 41, "a refusal's field or message is not text");
  rb[34] = (char)0xc0;
  refused(rb, 41, "a refusal's field or message is not text");
  rb[34] = 'd';
  rb[16] = 0;
  refused(rb, 41, "a refusal with code 0 and memory flag 0");
  rb[16] = CR_EINVAL;
  rb[20] = 2;
  refused(rb, 41, "a refusal with code 1 and memory flag 2");
  rb[20] = 0;
  rb[29] = 4; /* a message of 1029 bytes */
  refused(rb, 41, "is too long or empty");
  rb[29] = 0, rb[28] = 0;
  refused(rb, 41, "is too long or empty");
}

int main(void) {
  round_trips();
  hostile_streams();
  return check_report("test_packing_wire");
}
