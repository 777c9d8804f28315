/*
** api: creepd's /v1 endpoints as calls that return creepctl exit codes.
**
** Every call prints its own failure to the client's error stream (the
** daemon's error envelope: code, message, field) and returns the exit status
** a script sees: CTL_EXIT_CONNECT when no answer came, CTL_EXIT_HTTP for a
** 4xx/5xx, CTL_EXIT_LOCAL for an answer that is not the expected JSON.
*/
#ifndef CTL_API_H
#define CTL_API_H

#include <jansson.h>
#include <stdio.h>

#include "http.h"

typedef struct ctl_client {
  ctl_http *http;
  FILE *err;
} ctl_client;

/* One request.  On 2xx: *json (if json is non-NULL) is the parsed body and
** *raw (if raw is non-NULL) a malloc'd copy of its bytes; the caller frees
** both.  quiet_connect suppresses the connection-error message (the wait
** loop retries before it gives up). */
int ctl_api_call(ctl_client *c, const char *method, const char *path,
                 const char *body, size_t body_len, json_t **json, char **raw,
                 int quiet_connect);

int ctl_api_get_job(ctl_client *c, long long id, json_t **job, char **raw,
                    int quiet_connect);

/* GET /v1/jobs's filters; NULL (0 for limit) leaves one out. */
typedef struct ctl_list_filter {
  const char *state, *kind;
  const char *name_prefix;
  const char *created_after, *created_before; /* RFC 3339 UTC */
  long long limit;
  const char *cursor;
} ctl_list_filter;

/* "/v1/jobs?state=..&kind=..&name=..&created_after=..&created_before=..
** &limit=..&cursor=.." (absent ones left out), percent-encoded, into buf. */
void ctl_api_list_path(char *buf, size_t n, const ctl_list_filter *filter);

#endif
