/*
** summaries: a kind's summary row and per-item rows from its declared
** columns (see summaries.h; cr_kind_tables in engine/common/kind.h).  The
** per-item rows are store_rowsets whose values are read from the JSON when
** the store inserts them, so that a table of 10^5 rows needs no copy.
*/
#include "summaries.h"

#include <stdlib.h>
#include <string.h>

/* Follows "a.b.c" through nested objects; NULL if any step is missing. */
static const json_t *at_path(const json_t *root, const char *path) {
  const json_t *v = root;
  const char *p = path;
  while (v && p && *p) {
    const char *dot = strchr(p, '.');
    size_t n = dot ? (size_t)(dot - p) : strlen(p);
    v = json_is_object(v) ? json_object_getn(v, p, n) : NULL;
    p += n + (dot ? 1 : 0);
  }
  return v;
}

int summaries_build(const cr_kind *kind, const json_t *params,
                    const json_t *result, store_summary *out) {
  memset(out, 0, sizeof *out);
  const cr_kind_tables *t = kind ? kind->tables : NULL;
  if (!t || !t->summary_table) return 0;
  out->table = t->summary_table;
  for (size_t k = 0; k < t->n_summary_cols && k < SUMMARY_MAX_COLS; k++) {
    const cr_kind_column *c = &t->summary_cols[k];
    const json_t *v = at_path(c->source == CR_COL_PARAMS ? params : result, c->path);
    int scalar = v && (json_is_number(v) || json_is_string(v) || json_is_boolean(v));
    json_t *copy = scalar ? json_copy((json_t *)v) : json_null();
    if (!copy) {
      store_summary_clear(out);
      return -1;
    }
    out->cols[out->n] = c->name;
    out->vals[out->n++] = copy;
  }
  return 0;
}

/* ---- per-item rows -------------------------------------------------- */

typedef struct item_ref {
  const json_t *item;
  size_t index; /* in the item's series; 0 without one */
} item_ref;

/* Every row of one rowset, in one block with its header so that one free()
** releases it; the column names follow the refs. */
typedef struct rows_index {
  const cr_kind_rowset *decl;
  size_t n;
  item_ref *rows;
  const char **cols;
} rows_index;

static void from_json(const json_t *v, store_value *out) {
  if (json_is_integer(v)) *out = (store_value){SV_INT, json_integer_value(v), 0, NULL};
  else if (json_is_real(v)) *out = (store_value){SV_REAL, 0, json_real_value(v), NULL};
  else if (json_is_boolean(v)) *out = (store_value){SV_INT, json_is_true(v), 0, NULL};
  else if (json_is_string(v)) *out = (store_value){SV_TEXT, 0, 0, json_string_value(v)};
  else *out = (store_value){SV_NULL, 0, 0, NULL};
}

static void row_value(const void *src, size_t row, size_t col, store_value *out) {
  const rows_index *x = src;
  const item_ref *r = &x->rows[row];
  const cr_kind_column *c = &x->decl->cols[col];
  switch (c->source) {
  case CR_COL_INDEX: *out = (store_value){SV_INT, (long long)r->index, 0, NULL}; break;
  case CR_COL_SERIES: from_json(json_array_get(at_path(r->item, c->path), r->index), out); break;
  case CR_COL_ITEM: from_json(at_path(r->item, c->path), out); break;
  default: *out = (store_value){SV_NULL, 0, 0, NULL};
  }
}

static size_t rows_of(const cr_kind_rowset *d, const json_t *item) {
  return d->series ? json_array_size(at_path(item, d->series)) : 1;
}

static rows_index *index_new(const cr_kind_rowset *d, const json_t *items) {
  size_t i, total = 0;
  const json_t *a;
  json_array_foreach(items, i, a) total += rows_of(d, a);
  rows_index *x = calloc(1, sizeof *x + total * sizeof(item_ref) + d->n_cols * sizeof(char *));
  if (!x) return NULL;
  x->decl = d;
  x->rows = (item_ref *)(x + 1);
  x->cols = (const char **)(x->rows + total);
  for (size_t c = 0; c < d->n_cols; c++) x->cols[c] = d->cols[c].name;
  json_array_foreach(items, i, a) {
    size_t n = rows_of(d, a);
    for (size_t k = 0; k < n && x->n < total; k++) x->rows[x->n++] = (item_ref){a, k};
  }
  return x;
}

int summaries_build_rows(const cr_kind *kind, const json_t *result,
                         summary_rows *out) {
  memset(out, 0, sizeof *out);
  const cr_kind_tables *t = kind ? kind->tables : NULL;
  if (!t) return 0;
  for (size_t i = 0; i < t->n_rowsets && out->n < SUMMARY_MAX_ROWSETS; i++) {
    const cr_kind_rowset *d = &t->rowsets[i];
    const json_t *items = at_path(result, d->items);
    if (!json_is_array(items) || json_array_size(items) == 0) continue;
    rows_index *x = index_new(d, items);
    if (!x) {
      summaries_rows_clear(out);
      return -1;
    }
    out->owned[out->n] = x;
    out->sets[out->n++] = (store_rowset){d->table, d->n_cols, x->cols, x->n, row_value, x};
  }
  return 0;
}

void summaries_rows_clear(summary_rows *r) {
  for (size_t i = 0; i < r->n; i++) free(r->owned[i]);
  memset(r, 0, sizeof *r);
}
