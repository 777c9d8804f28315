/*
** api_summary: GET /v1/jobs/{id}/summary, a succeeded job's result as
** `creepctl result` prints it (result_summary.h), as plain text, for the web
** page.  The same checks as GET /v1/jobs/{id}/result (404 for others' jobs,
** 409 before success) answer first.
**
** The job runner writes DIR/summary.txt when a job ends, and this answer
** streams it from disk: no request parses a result.  Only a job whose
** directory has no summary (finished before summaries were written) gets it
** made here, once: one at a time (a lock), so that concurrent requests never
** hold more than one parsed result, and stored for the next request.
*/
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "api.h"
#include "atomic_file.h"
#include "http_errors.h"
#include "kinds.h"
#include "log.h"
#include "result_summary.h"

/* A missing summary is made from the result, which is parsed whole; results
** over this are refused (409) rather than parsed (creepctl and the web page
** then show the downloads).  Landscape and sweep results within the
** validation limits of docs/daemon.md are far smaller. */
#define SUMMARY_MAX_RESULT_BYTES ((int64_t)64 << 20)

static pthread_mutex_t making_g = PTHREAD_MUTEX_INITIALIZER;

/* Makes the missing summary at path from the stored result and stores it;
** answers rs with the text (a failed store is logged: the next request
** makes it again). */
static void summary_make(const api_request *rq, int64_t id, const char *path,
                         api_response *rs) {
  json_t *result = api_job_result_json(rq, id, SUMMARY_MAX_RESULT_BYTES, rs);
  if (!result) return;
  const cr_kind *k = kinds_find(json_string_value(json_object_get(result, "kind")), NULL);
  size_t len = 0;
  char *text = result_summary_text(k, result, &len);
  json_decref(result);
  if (!text) {
    api_error(rs, 500, "internal_error", NULL, "out of memory");
    return;
  }
  if (cr_file_write_atomic(path, text, len) < 0)
    log_warn(id, "cannot store the summary %s: %s", path, strerror(errno));
  rs->status = 200;
  rs->text = text;
  rs->text_len = len;
  rs->content_type = "text/plain; charset=utf-8";
}

/* Answers rs with the stored summary at path: 1; 0 if there is none; -1
** (rs answered 500) if it cannot be read. */
static int summary_stream(int64_t id, const char *path, api_response *rs) {
  int fd = open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0 && errno == ENOENT) return 0;
  struct stat st;
  if (fd < 0 || fstat(fd, &st) < 0) {
    log_error(id, "summary file %s: %s", path, strerror(errno));
    if (fd >= 0) close(fd);
    api_error(rs, 500, "io_error", NULL, "the stored summary of job %lld cannot be read",
              (long long)id);
    return -1;
  }
  rs->fd = fd;
  rs->fd_offset = 0;
  rs->fd_size = (uint64_t)st.st_size;
  rs->content_type = "text/plain; charset=utf-8";
  rs->status = 200;
  return 1;
}

void api_job_summary(const api_request *rq, int64_t id, api_response *rs) {
  job_row row;
  if (api_job_with_result(rq->caller, id, &row, rs) < 0) return;
  char path[2048];
  api_job_result_path(&row, RESULT_SUMMARY_NAME, path, sizeof path);
  job_row_free(&row);
  if (summary_stream(id, path, rs) != 0) return;
  pthread_mutex_lock(&making_g);
  if (summary_stream(id, path, rs) == 0) summary_make(rq, id, path, rs);
  pthread_mutex_unlock(&making_g);
}
