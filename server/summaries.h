/*
** summaries: which values of a finished job go into its kind's SQL tables:
** the one summary row of the job and the per-item rows (a sweep's angles
** and depth bins), walking what the kind declares (cr_kind.tables: each
** column's dotted JSON path in the canonical params, the result or an item
** of a result array).  Missing values become NULL.
*/
#ifndef CREEPD_SUMMARIES_H
#define CREEPD_SUMMARIES_H

#include <jansson.h>

#include "kind.h"
#include "store.h"

/* Fills *out for kind (out->table NULL if the kind has no summary table).
** Returns 0, or -1 on out-of-memory. */
int summaries_build(const cr_kind *kind, const json_t *params,
                    const json_t *result, store_summary *out);

/* Per-item rows of a result, read straight from the result JSON, which
** must outlive *out. */
#define SUMMARY_MAX_ROWSETS 8
typedef struct summary_rows {
  size_t n;
  store_rowset sets[SUMMARY_MAX_ROWSETS];
  void *owned[SUMMARY_MAX_ROWSETS]; /* each set's index (summaries_rows_clear) */
} summary_rows;
/* 0 (out->n may be 0), or -1 on out-of-memory with nothing to free. */
int summaries_build_rows(const cr_kind *kind, const json_t *result,
                         summary_rows *out);
void summaries_rows_clear(summary_rows *r);

#endif
