/*
** router: method + path -> route, with the job id parsed from the path.
**
** Paths are matched exactly (no trailing slash, no normalisation); a job id
** segment must match ^[1-9][0-9]{0,17}$, so "../x", "%2e%2e" (decoded to
** ".."), "1;drop" or "01" are 404 before any handler runs.  A known path with
** an unsupported method is 405 with the Allow list.  A packing id segment
** must be exactly the form store_packing_id_text writes ("pk-0001"), a user
** name segment a user name (users_name_valid).
*/
#ifndef CREEPD_ROUTER_H
#define CREEPD_ROUTER_H

#include <stddef.h>
#include <stdint.h>

typedef enum {
  ROUTE_JOBS = 0,        /* /v1/jobs */
  ROUTE_JOB,             /* /v1/jobs/{id} */
  ROUTE_JOB_RESULT,      /* /v1/jobs/{id}/result */
  ROUTE_JOB_RESULT_H5,   /* /v1/jobs/{id}/result.h5 */
  ROUTE_HEALTH,          /* /v1/health */
  ROUTE_VERSION,         /* /v1/version */
  ROUTE_METRICS,         /* /metrics */
  ROUTE_PACKINGS,        /* /v1/packings */
  ROUTE_PACKING,         /* /v1/packings/{id} */
  ROUTE_PACKING_H5,      /* /v1/packings/{id}.h5 */
  ROUTE_USERS,           /* /v1/users (admins) */
  ROUTE_USER,            /* /v1/users/{name} */
  ROUTE_USER_TOKEN,      /* /v1/users/{name}/token */
  ROUTE_OPENAPI,         /* /v1/openapi.yaml */
  ROUTE_JOB_RESULT_CSV,  /* /v1/jobs/{id}/result.csv?table=... */
  ROUTE_JOB_FINAL_DATA,  /* /v1/jobs/{id}/final.data?theta_deg=... */
  ROUTE_JOB_FINAL_DUMP,  /* /v1/jobs/{id}/final.dump?theta_deg=... */
  ROUTE_EVENTS,          /* /v1/events (server-sent events) */
  ROUTE_JOB_SUMMARY,     /* /v1/jobs/{id}/summary */
  ROUTE_WEB,             /* the web page's files (web.h) */
  ROUTE_NONE,            /* no match (metrics label "other") */
  ROUTE_COUNT
} route_id;

/* HEAD is allowed on the routes that serve files (api_files.h) and answered
** by their GET handler; libmicrohttpd sends the headers only. */
typedef enum {
  METHOD_GET = 1, METHOD_POST = 2, METHOD_DELETE = 4, METHOD_OTHER = 8, METHOD_HEAD = 16
} http_method;

typedef struct route_match {
  route_id route;
  http_method method;
  int64_t job_id;     /* for job routes with {id} */
  int64_t packing_id; /* for packing routes: the number of "pk-0001" */
  char user[40];      /* for user routes: a valid user name (users.h) */
  int status;         /* 0: matched; 404; 405 */
  char allow[32];     /* for 405: "GET, POST", "GET, HEAD" */
} route_match;

http_method router_method(const char *method);
/* Fills *m; returns m->status. */
int router_match(const char *method, const char *path, route_match *m);
/* The route's pattern, used as the metrics label ("/v1/jobs/{id}"). */
const char *route_label(route_id r);
/* 1 if s is a valid job id (^[1-9][0-9]{0,17}$), with the value in *id. */
int router_parse_id(const char *s, size_t n, int64_t *id);

#endif
