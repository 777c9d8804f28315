/*
** store_export: one job's rows of a kind's table as CSV (RFC 4180), for
** GET /v1/jobs/{id}/result.csv.  The header is the table's columns in
** their SQL order; NULL is an empty field, reals are written in the
** shortest form that reads back to the same double (canon.h), text is quoted
** when it holds a comma, a quote or a line break.
*/
#ifndef CREEPD_STORE_EXPORT_H
#define CREEPD_STORE_EXPORT_H

#include <stddef.h>
#include <stdint.h>

/* table is a kind's declared table (cr_kind_tables), never a caller's
** text.  On success 0 with *csv (malloc'd, *len bytes) and *rows; -1 on a
** store or memory error (logged). */
int store_export_csv(const char *table, int64_t job_id, char **csv, size_t *len,
                     size_t *rows);

#endif
