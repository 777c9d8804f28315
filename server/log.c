/*
** log: line-per-event logging to stderr or a log file (see log.h).
*/
#include "log.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "timeutil.h"

static atomic_int current_level = LOG_INFO;
/* Lines go to log_fd; a reopen dup2()s the new file onto it, so that a
** thread writing meanwhile writes whole lines to the old file or the new. */
static atomic_int log_fd = STDERR_FILENO;
static char log_path[1024];

static int open_log(const char *path) {
  return open(path, O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0640);
}

int log_open_file(const char *path) {
  int fd = open_log(path);
  if (fd < 0) return -1;
  snprintf(log_path, sizeof log_path, "%s", path);
  atomic_store(&log_fd, fd);
  return 0;
}

int log_reopen(void) {
  int fd = atomic_load(&log_fd);
  if (!log_path[0]) return 0;
  int fresh = open_log(log_path);
  if (fresh < 0) return -1;
  int rc = dup2(fresh, fd) < 0 ? -1 : 0;
  int saved = errno;
  close(fresh);
  errno = saved;
  return rc < 0 ? -1 : 1;
}
static _Thread_local char request_g[72];

void log_set_request(const char *request_id) {
  snprintf(request_g, sizeof request_g, "%s", request_id ? request_id : "");
}

void log_set_level(log_level level) { atomic_store(&current_level, (int)level); }
log_level log_get_level(void) { return (log_level)atomic_load(&current_level); }

int log_parse_level(const char *name) {
  static const char *const names[] = {"debug", "info", "warn", "error"};
  for (int i = 0; i < 4; i++)
    if (strcmp(name, names[i]) == 0) return i;
  return -1;
}

void log_msg(log_level level, int64_t job_id, const char *fmt, ...) {
  static const char *const tags[] = {"DEBUG", "INFO ", "WARN ", "ERROR"};
  if ((int)level < atomic_load(&current_level)) return;
  char line[2048], when[32];
  time_format_rfc3339(time_now_ms(), when);
  char job[112];
  if (job_id > 0) snprintf(job, sizeof job, "job=%lld", (long long)job_id);
  else snprintf(job, sizeof job, "job=-");
  if (request_g[0]) snprintf(job + strlen(job), sizeof job - strlen(job), " req=%s", request_g);
  int n = snprintf(line, sizeof line, "%s %s %s ", when, tags[level], job);
  va_list ap;
  va_start(ap, fmt);
  if (n > 0 && (size_t)n < sizeof line)
    n += vsnprintf(line + n, sizeof line - (size_t)n, fmt, ap);
  va_end(ap);
  if (n < 0) return;
  if ((size_t)n >= sizeof line - 1) n = (int)sizeof line - 2;
  /* Newlines inside a message would break the one-line-per-event rule. */
  for (int i = 0; i < n; i++)
    if (line[i] == '\n' || line[i] == '\r') line[i] = ' ';
  line[n++] = '\n';
  ssize_t w = write(atomic_load(&log_fd), line, (size_t)n);
  (void)w; /* nowhere left to report a failed log write */
}
