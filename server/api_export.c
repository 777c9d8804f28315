/*
** api_export: GET /v1/jobs/{id}/result.csv?table=NAME, a job's rows of one
** of its kind's SQL tables as CSV (store_export.h).  The names are the
** same for every kind, each mapped to the kind's declared tables
** (cr_kind_tables, engine/common/kind.h):
**   summaries  the summary row (landscape_summaries, flux_fit_summaries,
**              dem_sweep_summaries)
**   angles     the per-item rows (dem_sweep_angles)
**   profiles   the per-item series rows (dem_sweep_bins: one per depth bin)
** An unknown name is 404 naming it; a name the job's kind has no table for
** is 409 saying so.  A reused job's rows are those of the job it reused.
*/
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api.h"
#include "http_errors.h"
#include "kinds.h"
#include "store_export.h"

static const char *const EXPORT_NAMES[] = {"summaries", "angles", "profiles"};
#define N_EXPORT (sizeof EXPORT_NAMES / sizeof EXPORT_NAMES[0])

/* The kind's SQL table for export name, or NULL when it has none. */
static const char *kind_table(const cr_kind *k, const char *name) {
  const cr_kind_tables *t = k ? k->tables : NULL;
  if (!t) return NULL;
  if (strcmp(name, "summaries") == 0) return t->summary_table;
  int series = strcmp(name, "profiles") == 0;
  for (size_t i = 0; i < t->n_rowsets; i++)
    if ((t->rowsets[i].series != NULL) == series) return t->rowsets[i].table;
  return NULL;
}

/* The table= parameter: 0 with *name, or -1 with rs answered. */
static int table_arg(const api_request *rq, const char **name, api_response *rs) {
  *name = NULL;
  for (size_t i = 0; i < rq->nargs; i++) {
    if (strcmp(rq->args[i].key, "table") != 0) {
      api_error(rs, 422, "validation_failed", rq->args[i].key,
                "%.64s: unknown query parameter; known: table", rq->args[i].key);
      return -1;
    }
    *name = rq->args[i].value;
  }
  if (!*name || !(*name)[0]) {
    api_error(rs, 422, "validation_failed", "table",
              "table: required, one of summaries, angles, profiles");
    return -1;
  }
  for (size_t i = 0; i < N_EXPORT; i++)
    if (strcmp(*name, EXPORT_NAMES[i]) == 0) return 0;
  api_error(rs, 404, "not_found", "table",
            "no table \"%.64s\": the tables are summaries, angles, profiles", *name);
  return -1;
}

void api_job_result_csv(const api_request *rq, int64_t id, api_response *rs) {
  const char *name;
  if (table_arg(rq, &name, rs) < 0) return;
  job_row row;
  if (api_job_with_result(rq->caller, id, &row, rs) < 0) return;
  const cr_kind *kind = kinds_find(row.kind, NULL);
  const char *table = kind_table(kind, name);
  int64_t computed_by = row.reused_from > 0 ? row.reused_from : id;
  char kind_name[64];
  snprintf(kind_name, sizeof kind_name, "%s", row.kind);
  job_row_free(&row);
  if (!table) {
    api_error(rs, 409, "conflict", "table",
              "a %s job has no %s table: only dem_sweep jobs have angles and profiles",
              kind_name, name);
    return;
  }
  size_t rows;
  if (store_export_csv(table, computed_by, &rs->text, &rs->text_len, &rows) < 0) {
    api_error(rs, 500, "internal_error", NULL, "the rows of job %lld cannot be read",
              (long long)id);
    return;
  }
  rs->content_type = "text/csv; charset=utf-8; header=present";
  snprintf(rs->disposition, sizeof rs->disposition, "attachment; filename=\"job-%lld-%s.csv\"",
           (long long)id, name);
  rs->status = 200;
}
