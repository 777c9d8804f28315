/*
** result_summary: a result as `creepctl result` prints it (the kind's
** format_result, or indented JSON for a kind without one), as text.
**
** The job runner writes it beside result.json when a job ends
** (DIR/summary.txt), so that GET /v1/jobs/{id}/summary streams a small file
** instead of parsing a result of up to tens of MiB on every request.
*/
#ifndef CREEPD_RESULT_SUMMARY_H
#define CREEPD_RESULT_SUMMARY_H

#include <jansson.h>
#include <stddef.h>

#include "kind.h"

#define RESULT_SUMMARY_NAME "summary.txt"

/* The summary of result (kind k, or NULL: indented JSON) as a malloc'd
** text of *len bytes; NULL when out of memory. */
char *result_summary_text(const cr_kind *k, const json_t *result, size_t *len);

/* Writes that text to path atomically (atomic_file.h); 0, or -1 with errno. */
int result_summary_write(const cr_kind *k, const json_t *result, const char *path);

#endif
