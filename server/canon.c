/*
** canon: canonical JSON writer and spec hash (see canon.h).
*/
#include "canon.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sha256.h"
#include "text_buf.h"

typedef text_buf buf;

static void put(buf *b, const char *s, size_t n) { text_buf_put(b, s, n); }

static void puts_(buf *b, const char *s) { put(b, s, strlen(s)); }

/* Splits the shortest round-trip decimal form of |v| (v != 0) into its
** significant digits and the exponent n such that |v| = 0.DIGITS x 10^n. */
static void shortest_digits(double v, char digits[20], int *n) {
  char tmp[40];
  for (int prec = 1; prec <= 17; prec++) {
    snprintf(tmp, sizeof tmp, "%.*e", prec - 1, fabs(v));
    if (strtod(tmp, NULL) == fabs(v)) break;
  }
  /* tmp is "D.DDDDe[+-]XX" or "De[+-]XX". */
  int k = 0;
  const char *p = tmp;
  for (; *p && *p != 'e'; p++)
    if (*p >= '0' && *p <= '9') digits[k++] = *p;
  while (k > 1 && digits[k - 1] == '0') k--;
  digits[k] = '\0';
  *n = atoi(p + 1) + 1;
}

int canon_format_double(double v, char out[32]) {
  if (!isfinite(v)) return -1;
  if (v == 0) { strcpy(out, "0"); return 0; }
  char d[20];
  int n;
  shortest_digits(v, d, &n);
  int k = (int)strlen(d);
  char *o = out;
  if (v < 0) *o++ = '-';
  if (k <= n && n <= 21) {          /* integer: digits then zeros */
    memcpy(o, d, (size_t)k);
    o += k;
    for (int i = k; i < n; i++) *o++ = '0';
  } else if (0 < n && n <= 21) {    /* point inside the digits */
    memcpy(o, d, (size_t)n);
    o += n;
    *o++ = '.';
    memcpy(o, d + n, (size_t)(k - n));
    o += k - n;
  } else if (-6 < n && n <= 0) {    /* 0.000ddd */
    *o++ = '0';
    *o++ = '.';
    for (int i = 0; i < -n; i++) *o++ = '0';
    memcpy(o, d, (size_t)k);
    o += k;
  } else {                          /* d.ddde+XX */
    *o++ = d[0];
    if (k > 1) {
      *o++ = '.';
      memcpy(o, d + 1, (size_t)(k - 1));
      o += k - 1;
    }
    o += sprintf(o, "e%c%d", n - 1 >= 0 ? '+' : '-', abs(n - 1));
  }
  *o = '\0';
  return 0;
}

static void put_string(buf *b, const char *s, size_t n) {
  put(b, "\"", 1);
  size_t run = 0; /* bytes copied through unescaped */
  for (size_t i = 0; i < n; i++) {
    unsigned char c = (unsigned char)s[i];
    const char *esc = NULL;
    char u[8];
    switch (c) {
    case '"': esc = "\\\""; break;
    case '\\': esc = "\\\\"; break;
    case '\b': esc = "\\b"; break;
    case '\f': esc = "\\f"; break;
    case '\n': esc = "\\n"; break;
    case '\r': esc = "\\r"; break;
    case '\t': esc = "\\t"; break;
    default:
      if (c < 0x20) {
        snprintf(u, sizeof u, "\\u%04x", c);
        esc = u;
      }
    }
    if (!esc) continue;
    put(b, s + run, i - run);
    puts_(b, esc);
    run = i + 1;
  }
  put(b, s + run, n - run);
  put(b, "\"", 1);
}

typedef struct key_ref {
  const char *key;
  size_t len;
  json_t *value;
} key_ref;

static int key_cmp(const void *a, const void *b) {
  const key_ref *x = a, *y = b;
  size_t n = x->len < y->len ? x->len : y->len;
  int c = memcmp(x->key, y->key, n);
  if (c) return c;
  return (x->len > y->len) - (x->len < y->len);
}

static void put_value(buf *b, const json_t *v, int flags, int depth);

static void put_object(buf *b, const json_t *v, int flags, int depth) {
  size_t n = json_object_size(v);
  key_ref *keys = malloc((n ? n : 1) * sizeof *keys);
  if (!keys) { b->failed = 1; return; }
  size_t i = 0;
  const char *key;
  size_t key_len;
  json_t *value;
  json_object_keylen_foreach((json_t *)v, key, key_len, value) {
    keys[i++] = (key_ref){key, key_len, value};
  }
  if (flags & CANON_SORT_KEYS) qsort(keys, n, sizeof *keys, key_cmp);
  put(b, "{", 1);
  for (i = 0; i < n; i++) {
    if (i) put(b, ",", 1);
    put_string(b, keys[i].key, keys[i].len);
    put(b, ":", 1);
    put_value(b, keys[i].value, flags, depth + 1);
  }
  put(b, "}", 1);
  free(keys);
}

static void put_value(buf *b, const json_t *v, int flags, int depth) {
  char num[32];
  if (depth > 2048) { b->failed = 1; return; } /* jansson's own parse limit */
  switch (json_typeof(v)) {
  case JSON_OBJECT: put_object(b, v, flags, depth); break;
  case JSON_ARRAY:
    put(b, "[", 1);
    for (size_t i = 0; i < json_array_size(v); i++) {
      if (i) put(b, ",", 1);
      put_value(b, json_array_get(v, i), flags, depth + 1);
    }
    put(b, "]", 1);
    break;
  case JSON_STRING: put_string(b, json_string_value(v), json_string_length(v)); break;
  case JSON_INTEGER:
    snprintf(num, sizeof num, "%" JSON_INTEGER_FORMAT, json_integer_value(v));
    puts_(b, num);
    break;
  case JSON_REAL:
    if (canon_format_double(json_real_value(v), num) < 0) b->failed = 1;
    else puts_(b, num);
    break;
  case JSON_TRUE: puts_(b, "true"); break;
  case JSON_FALSE: puts_(b, "false"); break;
  case JSON_NULL: puts_(b, "null"); break;
  }
}

char *canon_dump(const json_t *v, int flags, size_t *len) {
  buf b = {0};
  if (!v) return NULL;
  put_value(&b, v, flags, 0);
  if (b.failed) { free(b.p); return NULL; }
  if (len) *len = b.len;
  return b.p;
}

int canon_spec_hash(const char *kind, const json_t *params, char hex[65]) {
  json_t *wrap = json_pack("{s:s, s:O}", "kind", kind, "params",
                           params ? params : json_null());
  if (!wrap) return -1;
  size_t n;
  char *text = canon_dump(wrap, CANON_SORT_KEYS, &n);
  json_decref(wrap);
  if (!text) return -1;
  sha256_hex(text, n, hex);
  free(text);
  return 0;
}
