/*
** log: one line per event on stderr (or the log file, log_open_file):
**     2024-05-01T12:34:56.789Z INFO  job=42 started kind=landscape
** The job field is "-" for events that concern no job.  While a thread
** answers a request or runs a job that a request made, its lines also
** carry req=<X-Request-Id> after the job field.  Lines are written
** with one write(2) each so that threads never interleave within a line.
*/
#ifndef CREEPD_LOG_H
#define CREEPD_LOG_H

#include <stdint.h>

typedef enum { LOG_DEBUG = 0, LOG_INFO, LOG_WARN, LOG_ERROR } log_level;

void log_set_level(log_level level);
log_level log_get_level(void);
/* "debug", "info", "warn", "error" -> level; -1 if unknown. */
int log_parse_level(const char *name);

/* The calling thread's request id for its next lines (copied; NULL or ""
** for none). */
void log_set_request(const char *request_id);

/* Lines go to path from now on (appended; created 0640 under the umask).
** 0, or -1 with errno. */
int log_open_file(const char *path);
/* Opens the log file's path again (after a rotation moved it away): 1
** reopened, 0 no log file (stderr), -1 with errno (lines stay on the old). */
int log_reopen(void);

/* job_id 0: no job. */
void log_msg(log_level level, int64_t job_id, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

#define log_debug(job, ...) log_msg(LOG_DEBUG, job, __VA_ARGS__)
#define log_info(job, ...) log_msg(LOG_INFO, job, __VA_ARGS__)
#define log_warn(job, ...) log_msg(LOG_WARN, job, __VA_ARGS__)
#define log_error(job, ...) log_msg(LOG_ERROR, job, __VA_ARGS__)

#endif
