/*
** packing_wire: the flat binary answer of the HDF5 upload reader's child
** (packing_wire.h): its writer and its bounded, incremental reader.
*/
#include "packing_wire.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const unsigned char magic[8] = {'c', 'r', 'e', 'e', 'p', 'd', 'P', 'W'};

#define COMMON_HEAD_BYTES 16
#define REFUSAL_HEAD_BYTES 32
#define COLUMNS 16

/* ---- little-endian words -------------------------------------------- */

static void put_u64(unsigned char *p, uint64_t v) {
  for (int k = 0; k < 8; k++) p[k] = (unsigned char)(v >> (8 * k));
}

static void put_u32(unsigned char *p, uint32_t v) {
  for (int k = 0; k < 4; k++) p[k] = (unsigned char)(v >> (8 * k));
}

static uint64_t get_u64(const unsigned char *p) {
  uint64_t v = 0;
  for (int k = 7; k >= 0; k--) v = v << 8 | p[k];
  return v;
}

static uint32_t get_u32(const unsigned char *p) {
  uint32_t v = 0;
  for (int k = 3; k >= 0; k--) v = v << 8 | p[k];
  return v;
}

static uint64_t bits_of(double d) {
  uint64_t v;
  memcpy(&v, &d, sizeof v);
  return v;
}

static double double_of(uint64_t v) {
  double d;
  memcpy(&d, &v, sizeof d);
  return d;
}

size_t dem_wire_packing_bytes(long long n) {
  if (n < 0 || (unsigned long long)n > (SIZE_MAX - DEM_WIRE_PACKING_HEAD_BYTES) /
                                           DEM_WIRE_GRAIN_BYTES)
    return SIZE_MAX;
  return DEM_WIRE_PACKING_HEAD_BYTES + (size_t)n * DEM_WIRE_GRAIN_BYTES;
}

/* ---- the columns ----------------------------------------------------- */

/* Column k of a packing: an i64 column's int array (type, images) or long
** long array (id), else its double array. */
typedef struct column_ref {
  long long *ll;
  int *i;
  double *d;
} column_ref;

static column_ref column_of(const dem_state *s, size_t k) {
  column_ref c = {0};
  double *d[] = {NULL,  NULL, s->radius, s->mass, s->x,  s->y,  s->z,  NULL,
                 NULL,  NULL, s->vx,     s->vy,   s->vz, s->wx, s->wy, s->wz};
  int *i[] = {NULL, s->type, NULL, NULL, NULL, NULL, NULL, s->ix,
              s->iy, s->iz,  NULL, NULL, NULL, NULL, NULL, NULL};
  if (k == 0) c.ll = s->id;
  c.i = i[k];
  c.d = d[k];
  return c;
}

static const char *const column_names[COLUMNS] = {
    "id", "type", "radius", "mass", "x",  "y",  "z",  "ix",
    "iy", "iz",   "vx",     "vy",   "vz", "wx", "wy", "wz"};

/* The reader's next column, by the type of its array. */
static void point_at_column(dem_wire_reader *r) {
  column_ref c = r->column < COLUMNS ? column_of(&r->ans.state, r->column)
                                     : (column_ref){0};
  r->col_ll = c.ll;
  r->col_i = c.i;
  r->col_d = c.d;
}

/* ---- writers ---------------------------------------------------------- */

static void common_head(unsigned char *h, dem_wire_kind kind) {
  memcpy(h, magic, sizeof magic);
  put_u32(h + 8, DEM_WIRE_VERSION);
  put_u32(h + 12, (uint32_t)kind);
}

int dem_wire_write_packing(FILE *f, const dem_state *s, dem_walls_kind walls,
                           const dem_packing_rules *declared) {
  unsigned char h[DEM_WIRE_PACKING_HEAD_BYTES];
  common_head(h, DEM_WIRE_PACKING);
  put_u32(h + 16, (uint32_t)walls);
  put_u32(h + 20, 0);
  put_u64(h + 24, (uint64_t)s->n);
  for (int k = 0; k < 3; k++) {
    put_u64(h + 32 + 8 * k, bits_of(s->lo[k]));
    put_u64(h + 56 + 8 * k, bits_of(s->hi[k]));
  }
  put_u64(h + 80, bits_of(declared ? declared->r_min_m : 0));
  put_u64(h + 88, bits_of(declared ? declared->r_max_m : 0));
  if (fwrite(h, 1, sizeof h, f) != sizeof h) return -1;
  unsigned char buf[8 * 512];
  for (size_t k = 0; k < COLUMNS; k++) {
    column_ref c = column_of(s, k);
    size_t used = 0;
    for (size_t g = 0; g < s->n; g++) {
      uint64_t v = c.d ? bits_of(c.d[g]) : c.i ? (uint64_t)(int64_t)c.i[g]
                                               : (uint64_t)c.ll[g];
      put_u64(buf + used, v);
      used += 8;
      if (used == sizeof buf || g + 1 == s->n) {
        if (fwrite(buf, 1, used, f) != used) return -1;
        used = 0;
      }
    }
  }
  return fflush(f) == 0 ? 0 : -1;
}

int dem_wire_write_refusal(FILE *f, const cr_error *e, int out_of_memory) {
  unsigned char h[REFUSAL_HEAD_BYTES];
  size_t nf = strnlen(e->field, sizeof e->field - 1);
  size_t nm = strnlen(e->message, sizeof e->message - 1);
  common_head(h, DEM_WIRE_REFUSAL);
  put_u32(h + 16, (uint32_t)e->code);
  put_u32(h + 20, out_of_memory ? 1 : 0);
  put_u32(h + 24, (uint32_t)nf);
  put_u32(h + 28, (uint32_t)nm);
  if (fwrite(h, 1, sizeof h, f) != sizeof h || fwrite(e->field, 1, nf, f) != nf ||
      fwrite(e->message, 1, nm, f) != nm)
    return -1;
  return fflush(f) == 0 ? 0 : -1;
}

/* ---- the reader ------------------------------------------------------- */

static int bad(dem_wire_reader *r, cr_error *err, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static int bad(dem_wire_reader *r, cr_error *err, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  cr_error_vset(err, CR_EINVAL, "", fmt, ap);
  va_end(ap);
  r->failed = 1;
  return -1;
}

void dem_wire_reader_init(dem_wire_reader *r, size_t max_bytes, long long max_grains) {
  memset(r, 0, sizeof *r);
  r->max_bytes = max_bytes;
  r->max_grains = max_grains;
  r->head_need = COMMON_HEAD_BYTES;
}

/* Text a JSON error may carry: UTF-8 without NUL or other control bytes. */
static int is_text(const char *s, size_t n) {
  for (size_t k = 0; k < n;) {
    unsigned char c = (unsigned char)s[k];
    size_t len = c < 0x80 ? 1 : (c & 0xe0) == 0xc0 ? 2 : (c & 0xf0) == 0xe0 ? 3
                               : (c & 0xf8) == 0xf0 ? 4 : 0;
    if (len == 0 || k + len > n || (len == 1 && (c < 0x20 || c == 0x7f))) return 0;
    if (len == 2 && c < 0xc2) return 0; /* overlong */
    for (size_t j = 1; j < len; j++)
      if (((unsigned char)s[k + j] & 0xc0) != 0x80) return 0;
    k += len;
  }
  return 1;
}

/* The common head is in: its kind decides the rest of the head. */
static int common_head_read(dem_wire_reader *r, cr_error *err) {
  if (memcmp(r->head, magic, sizeof magic) != 0)
    return bad(r, err, "not a creepd packing stream (no magic)");
  uint32_t version = get_u32(r->head + 8), kind = get_u32(r->head + 12);
  if (version != DEM_WIRE_VERSION)
    return bad(r, err, "stream format version %u (this daemon reads %d)", version,
               DEM_WIRE_VERSION);
  if (kind == DEM_WIRE_PACKING) r->head_need = DEM_WIRE_PACKING_HEAD_BYTES;
  else if (kind == DEM_WIRE_REFUSAL) r->head_need = REFUSAL_HEAD_BYTES;
  else return bad(r, err, "unknown answer %u", kind);
  r->ans.kind = (dem_wire_kind)kind;
  return 0;
}

static int packing_head_read(dem_wire_reader *r, cr_error *err) {
  const unsigned char *h = r->head;
  uint32_t walls = get_u32(h + 16);
  if (walls > DEM_WALLS_ROUGH || get_u32(h + 20) != 0)
    return bad(r, err, "side walls %u unknown", walls);
  uint64_t n = get_u64(h + 24);
  if (n > (uint64_t)r->max_grains)
    return bad(r, err, "%llu grains declared; at most %lld", (unsigned long long)n,
               r->max_grains);
  size_t bytes = dem_wire_packing_bytes((long long)n);
  if (bytes > r->max_bytes)
    return bad(r, err, "%llu grains make %zu bytes; at most %zu", (unsigned long long)n,
               bytes, r->max_bytes);
  double v[8];
  for (int k = 0; k < 8; k++) {
    v[k] = double_of(get_u64(h + 32 + 8 * k));
    if (!isfinite(v[k])) return bad(r, err, "a box or radius figure is not finite");
  }
  if (v[6] < 0 || v[7] < v[6]) return bad(r, err, "the declared radius range is empty");
  dem_wire_answer *a = &r->ans;
  if (dem_state_alloc(&a->state, (size_t)n, err)) {
    r->failed = 1;
    return -1;
  }
  a->walls = (dem_walls_kind)walls;
  memcpy(a->state.lo, v, sizeof a->state.lo);
  memcpy(a->state.hi, v + 3, sizeof a->state.hi);
  dem_packing_rules_default(&a->rules);
  a->rules.r_min_m = v[6];
  a->rules.r_max_m = v[7];
  r->expected = bytes;
  if (n == 0) r->column = COLUMNS;
  point_at_column(r);
  return 0;
}

static int refusal_head_read(dem_wire_reader *r, cr_error *err) {
  const unsigned char *h = r->head;
  int32_t code = (int32_t)get_u32(h + 16);
  uint32_t oom = get_u32(h + 20), nf = get_u32(h + 24), nm = get_u32(h + 28);
  if (code <= CR_OK || code > CR_EINTERNAL || oom > 1)
    return bad(r, err, "a refusal with code %d and memory flag %u", (int)code, oom);
  if (nf >= sizeof r->ans.refusal.field || nm == 0 || nm >= sizeof r->ans.refusal.message)
    return bad(r, err, "a refusal's field (%u bytes) or message (%u bytes) is too long "
               "or empty", nf, nm);
  r->ans.refusal.code = (cr_code)code;
  r->ans.out_of_memory = (int)oom;
  r->field_len = nf;
  r->expected = REFUSAL_HEAD_BYTES + nf + nm;
  return 0;
}

/* One value of column r->column, grain r->index. */
static int store_value(dem_wire_reader *r, uint64_t v, cr_error *err) {
  size_t g = r->index;
  if (r->col_d) {
    r->col_d[g] = double_of(v);
    if (!isfinite(r->col_d[g]))
      return bad(r, err, "grain %zu: %s is not finite", g, column_names[r->column]);
  } else if (r->col_i) {
    int64_t x = (int64_t)v;
    if (x < INT_MIN || x > INT_MAX)
      return bad(r, err, "grain %zu: %s %lld is beyond an int", g, column_names[r->column],
                 (long long)x);
    r->col_i[g] = (int)x;
  } else {
    r->col_ll[g] = (long long)(int64_t)v;
  }
  if (++r->index == r->ans.state.n) {
    r->index = 0;
    r->column++;
    point_at_column(r);
  }
  return 0;
}

static int feed_head(dem_wire_reader *r, const unsigned char **p, size_t *n,
                     cr_error *err) {
  while (*n > 0 && r->head_len < r->head_need) {
    size_t take = r->head_need - r->head_len < *n ? r->head_need - r->head_len : *n;
    memcpy(r->head + r->head_len, *p, take);
    r->head_len += take;
    *p += take;
    *n -= take;
    if (r->head_len < r->head_need) return 0;
    int rc = 0;
    if (r->head_need == COMMON_HEAD_BYTES) rc = common_head_read(r, err);
    else if (r->ans.kind == DEM_WIRE_PACKING) rc = packing_head_read(r, err);
    else rc = refusal_head_read(r, err);
    if (rc) return -1;
  }
  return 0;
}

static int feed_body(dem_wire_reader *r, const unsigned char *p, size_t n,
                     cr_error *err) {
  if (r->ans.kind == DEM_WIRE_REFUSAL) {
    memcpy(r->text + r->text_len, p, n); /* n fits: got <= expected */
    r->text_len += n;
    return 0;
  }
  size_t k = 0;
  for (; r->word_len == 0 && n - k >= 8; k += 8) /* whole words in place */
    if (store_value(r, get_u64(p + k), err)) return -1;
  for (; k < n; k++) {
    r->word[r->word_len++] = p[k];
    if (r->word_len == 8) {
      r->word_len = 0;
      if (store_value(r, get_u64(r->word), err)) return -1;
    }
  }
  return 0;
}

int dem_wire_reader_feed(dem_wire_reader *r, const void *data, size_t n, cr_error *err) {
  if (r->failed) return -1;
  const unsigned char *p = data;
  if (feed_head(r, &p, &n, err)) return -1;
  r->got += (size_t)(p - (const unsigned char *)data);
  if (n == 0) return 0;
  if (n > r->expected - r->got)
    return bad(r, err, "the stream goes on past its %zu bytes", r->expected);
  r->got += n;
  return feed_body(r, p, n, err);
}

int dem_wire_reader_finish(dem_wire_reader *r, dem_wire_answer *out, cr_error *err) {
  memset(out, 0, sizeof *out);
  if (r->failed) return -1;
  if (r->head_len < r->head_need || r->got < r->expected)
    return bad(r, err, "the stream ends after %zu bytes, short of %zu", r->got,
               r->expected > r->head_need ? r->expected : r->head_need);
  if (r->ans.kind == DEM_WIRE_REFUSAL) {
    cr_error *e = &r->ans.refusal;
    size_t nm = r->text_len - r->field_len;
    if (!is_text(r->text, r->text_len))
      return bad(r, err, "a refusal's field or message is not text");
    memcpy(e->field, r->text, r->field_len);
    e->field[r->field_len] = '\0';
    memcpy(e->message, r->text + r->field_len, nm);
    e->message[nm] = '\0';
  }
  *out = r->ans;
  memset(&r->ans, 0, sizeof r->ans);
  return 0;
}

void dem_wire_reader_free(dem_wire_reader *r) {
  dem_wire_answer_free(&r->ans);
}

void dem_wire_answer_free(dem_wire_answer *a) {
  if (a->kind == DEM_WIRE_PACKING) dem_state_free(&a->state);
  memset(a, 0, sizeof *a);
}
