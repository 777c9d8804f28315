/*
** web: the files of the web page (docs/web.md), served from a fixed
** allowlist: each URL maps to one file that the daemon chose at start, so
** no request names a path.  The page's own files live in the web directory
** installed with the daemon (PREFIX/share/creepd/web beside PREFIX/bin,
** else the source tree's web/ for a daemon run from its build tree); the
** plotting library is Debian's libjs-chart.js under /usr/share/javascript.
*/
#ifndef CREEPD_WEB_H
#define CREEPD_WEB_H

#include "api.h"

typedef struct web_file {
  const char *url;          /* "/" or "/web/app.js" */
  const char *name;         /* in the web directory, or an absolute path */
  const char *content_type;
} web_file;

/* Finds the web directory; logs where it is, or that the page is missing. */
void web_init(void);
/* The allowlisted file of url, or NULL. */
const web_file *web_file_find(const char *url);
/* Answers GET of an allowlisted file: 200 with the file, or 404 naming
** what is not installed. */
void api_web_file(const api_request *rq, api_response *rs);

#endif
