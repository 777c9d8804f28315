/*
** api_files: stored files with HEAD and single-range GET (see api_files.h).
*/
#include "api_files.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "http_errors.h"
#include "log.h"

/* Digits only, no sign, no overflow; *end past them.  0 on success. */
static int read_u64(const char *s, const char **end, uint64_t *out) {
  if (*s < '0' || *s > '9') return -1;
  uint64_t v = 0;
  for (; *s >= '0' && *s <= '9'; s++) {
    if (v > (UINT64_MAX - (uint64_t)(*s - '0')) / 10) return -1;
    v = v * 10 + (uint64_t)(*s - '0');
  }
  *end = s;
  *out = v;
  return 0;
}

int api_range_parse(const char *header, uint64_t size, uint64_t *first, uint64_t *last) {
  if (!header) return 0;
  if (strncmp(header, "bytes=", 6) != 0) return -1;
  const char *s = header + 6, *e = s;
  uint64_t a = 0, b = 0;
  if (*s == '-') { /* the last b bytes */
    if (read_u64(s + 1, &e, &b) < 0 || *e || b == 0 || size == 0) return -1;
    *first = b >= size ? 0 : size - b;
    *last = size - 1;
    return 1;
  }
  if (read_u64(s, &e, &a) < 0 || *e != '-') return -1;
  s = e + 1;
  if (*s == '\0') b = size ? size - 1 : 0;
  else if (read_u64(s, &e, &b) < 0 || *e || b < a) return -1;
  if (a >= size) return -1;
  *first = a;
  *last = b >= size ? size - 1 : b;
  return 1;
}

static void unsatisfiable(const api_request *rq, uint64_t size, api_response *rs) {
  api_error(rs, 416, "range_not_satisfiable", "Range",
            "Range \"%.64s\": one range bytes=FIRST-LAST, FIRST- or -SUFFIX within the "
            "file's %llu bytes is served", rq->range, (unsigned long long)size);
  snprintf(rs->content_range, sizeof rs->content_range, "bytes */%llu",
           (unsigned long long)size);
}

void api_file_answer(const api_request *rq, const char *path, const char *content_type,
                     const char *filename, const char *sha256, const char *what,
                     api_response *rs) {
  int fd = open(path, O_RDONLY | O_CLOEXEC);
  struct stat st;
  if (fd < 0 || fstat(fd, &st) < 0) {
    log_error(0, "%s: %s: %s", what, path, strerror(errno));
    if (fd >= 0) close(fd);
    api_error(rs, 500, "io_error", NULL, "the file of %s cannot be read", what);
    return;
  }
  uint64_t size = (uint64_t)st.st_size, first = 0, last = 0;
  rs->accept_ranges = 1;
  snprintf(rs->sha256, sizeof rs->sha256, "%s", sha256 ? sha256 : "");
  int ranged = api_range_parse(rq->range, size, &first, &last);
  if (ranged < 0) {
    close(fd);
    unsatisfiable(rq, size, rs);
    return;
  }
  rs->fd = fd;
  rs->fd_offset = ranged ? first : 0;
  rs->fd_size = ranged ? last - first + 1 : size;
  rs->content_type = content_type;
  snprintf(rs->disposition, sizeof rs->disposition, "attachment; filename=\"%s\"", filename);
  if (ranged)
    snprintf(rs->content_range, sizeof rs->content_range, "bytes %llu-%llu/%llu",
             (unsigned long long)first, (unsigned long long)last, (unsigned long long)size);
  rs->status = ranged ? 206 : 200;
}
