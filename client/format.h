/*
** format: everything creepctl prints about jobs and results, as pure
** functions of the server's JSON writing to a FILE (unit tested on canned
** JSON through open_memstream).
**
** format_job.c: one job (status), the job table (list), the error envelope,
** durations and timestamps.  format_result.c: a readable result summary,
** the one the job's kind writes (cr_kind.format_result).
*/
#ifndef CTL_FORMAT_H
#define CTL_FORMAT_H

#include <jansson.h>
#include <stdio.h>

/* "45s", "3m20s", "2h05m", "3d04h"; "--" for a negative, NaN or unknown ETA. */
void ctl_format_duration(char *buf, size_t n, double seconds);

/* A timestamp field: a string is printed as sent, a number as seconds since
** the epoch in ISO 8601 UTC, null or absent as "-". */
void ctl_format_time(char *buf, size_t n, const json_t *value);

/* A number as %.6g (integers exactly), "-" when absent or null. */
void ctl_format_number(char *buf, size_t n, const json_t *value);

/* One job, several lines (creepctl status). */
void ctl_format_job(FILE *out, const json_t *job);

/* One short line: "job 12 landscape: running 42.0% (eta 3m20s) MESSAGE". */
void ctl_format_job_line(FILE *out, const json_t *job);

/* The job table (creepctl list); page is {"jobs": [...], "next_cursor",
** "users": [{"user", "running", "queued"}]}, the users' counts after it. */
void ctl_format_job_table(FILE *out, const json_t *page);

/* An HTTP error answer: the envelope's code, message and field when the body
** is one, else the status and the start of the body. */
void ctl_format_http_error(FILE *out, long status, const char *body, size_t len);

/* The job's error record ({"code","message","field"?}) as "code: message"
** lines; nothing for null. */
void ctl_format_job_error(FILE *out, const json_t *error);

/* A result summary; kind is the job's kind (or NULL: the result's "kind").
** Kinds without a summary are printed as indented JSON. */
void ctl_format_result(FILE *out, const char *kind, const json_t *result);

/* Indented JSON plus a newline. */
void ctl_format_json(FILE *out, const json_t *value);

#endif
