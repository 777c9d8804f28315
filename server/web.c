/*
** web: the page's allowlist and its directory (see web.h).
*/
#include "web.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "http_errors.h"
#include "log.h"

#ifndef CREEPD_WEB_SOURCE_DIR
#define CREEPD_WEB_SOURCE_DIR ""
#endif
#ifndef CREEPD_CHARTJS_PATH
#define CREEPD_CHARTJS_PATH "/usr/share/javascript/chart.js/chart.min.js"
#endif

static const web_file files[] = {
    {"/", "index.html", "text/html; charset=utf-8"},
    {"/web/style.css", "style.css", "text/css; charset=utf-8"},
    {"/web/api.js", "api.js", "text/javascript; charset=utf-8"},
    {"/web/events.js", "events.js", "text/javascript; charset=utf-8"},
    {"/web/jobs.js", "jobs.js", "text/javascript; charset=utf-8"},
    {"/web/job.js", "job.js", "text/javascript; charset=utf-8"},
    {"/web/plots.js", "plots.js", "text/javascript; charset=utf-8"},
    {"/web/ui.js", "ui.js", "text/javascript; charset=utf-8"},
    {"/web/app.js", "app.js", "text/javascript; charset=utf-8"},
    {"/web/chart.js", CREEPD_CHARTJS_PATH, "text/javascript; charset=utf-8"},
};

static char web_dir[PATH_MAX];

static int has_index(const char *dir) {
  char p[PATH_MAX + 16];
  snprintf(p, sizeof p, "%s/index.html", dir);
  return access(p, R_OK) == 0;
}

void web_init(void) {
  char exe[PATH_MAX];
  ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  web_dir[0] = '\0';
  if (n > 0) {
    exe[n] = '\0';
    char *slash = strrchr(exe, '/');
    if (slash) *slash = '\0';
    char dir[PATH_MAX];
    if (snprintf(dir, sizeof dir, "%s/../share/creepd/web", exe) < (int)sizeof dir &&
        has_index(dir) && realpath(dir, web_dir)) {
      log_info(0, "web: serving the page from %s", web_dir);
      return;
    }
  }
  if (CREEPD_WEB_SOURCE_DIR[0] && has_index(CREEPD_WEB_SOURCE_DIR)) {
    snprintf(web_dir, sizeof web_dir, "%s", CREEPD_WEB_SOURCE_DIR);
    log_info(0, "web: serving the page from the source tree %s", web_dir);
    return;
  }
  log_warn(0, "web: the page's files are not installed (share/creepd/web beside bin/); "
              "GET / answers 404");
}

const web_file *web_file_find(const char *url) {
  for (size_t i = 0; i < sizeof files / sizeof files[0]; i++)
    if (strcmp(files[i].url, url) == 0) return &files[i];
  return NULL;
}

void api_web_file(const api_request *rq, api_response *rs) {
  const web_file *f = web_file_find(rq->path);
  char path[PATH_MAX + 64];
  if (!f) {
    api_error(rs, 404, "not_found", NULL, "no such resource: %.200s", rq->path);
    return;
  }
  if (f->name[0] == '/') snprintf(path, sizeof path, "%s", f->name);
  else if (web_dir[0]) snprintf(path, sizeof path, "%s/%s", web_dir, f->name);
  else {
    api_error(rs, 404, "not_found", NULL, "the web page is not installed with this creepd");
    return;
  }
  int fd = open(path, O_RDONLY | O_CLOEXEC);
  struct stat st;
  if (fd < 0 || fstat(fd, &st) < 0 || !S_ISREG(st.st_mode)) {
    int e = errno;
    if (fd >= 0) close(fd);
    log_warn(0, "web: cannot open %s: %s", path, strerror(e));
    api_error(rs, 404, "not_found", NULL, "%s is not installed (%s)", rq->path,
              f->name[0] == '/' ? "Debian package libjs-chart.js" : "the web page's files");
    return;
  }
  rs->status = 200;
  rs->fd = fd;
  rs->fd_size = (uint64_t)st.st_size;
  rs->content_type = f->content_type;
}
