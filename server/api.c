/*
** api: dispatch of a routed request to its handler (see api.h).
*/
#include "api.h"

#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "disk_health.h"
#include "events.h"
#include "http_errors.h"
#include "store.h"
#include "web.h"

static api_config cfg;
static atomic_int stopping;

void api_init(const api_config *c) { cfg = *c; }
const api_config *api_cfg(void) { return &cfg; }
void api_set_stopping(int s) { atomic_store(&stopping, s); }
int api_stopping(void) { return atomic_load(&stopping); }

void api_response_init(api_response *rs) {
  memset(rs, 0, sizeof *rs);
  rs->fd = -1;
  rs->route = ROUTE_NONE;
}

void api_response_free(api_response *rs) {
  json_decref(rs->json);
  free(rs->text);
  free(rs->suffix);
  if (rs->fd >= 0) close(rs->fd);
  events_stream_close(rs->stream);
  api_response_init(rs);
}

/* GET /v1/health answers anyone: it is what a supervisor or a load
** balancer polls, and it says only that creepd is up and how busy. */
static int public_route(route_id r) { return r == ROUTE_HEALTH || r == ROUTE_WEB; }
/* /metrics names routes, counts and users; /v1/users makes and revokes
** them: admins only. */
static int admin_route(route_id r) {
  return r == ROUTE_METRICS || r == ROUTE_USERS || r == ROUTE_USER || r == ROUTE_USER_TOKEN;
}

static void unauthorized(api_response *rs, const char *message) {
  api_error(rs, 401, "unauthorized", NULL, "%s", message);
  rs->www_authenticate = 1;
}

/* 0 if the caller may use route; otherwise rs holds the refusal.  Every
** missing, malformed, revoked or unknown token gets the same answer, so it
** says nothing of which users exist. */
static int authorize(const api_request *rq, route_id route, api_response *rs) {
  for (size_t i = 0; i < rq->nargs; i++) {
    if (auth_query_has_token(rq->args[i].key, rq->args[i].value)) {
      unauthorized(rs, "tokens are not accepted in the query string (it ends up in logs); "
                       "send the header Authorization: Bearer TOKEN");
      return -1;
    }
  }
  if (public_route(route)) return 0;
  if (rq->auth == AUTH_ERROR) {
    /* A submission, upload or cancel that meets a data directory gone or
    ** unfit gets the answer it gets once authorized (503/507); others 500. */
    int writes = (route == ROUTE_JOBS || route == ROUTE_PACKINGS || route == ROUTE_JOB) &&
                 strcmp(rq->method, "GET") != 0 && strcmp(rq->method, "HEAD") != 0;
    if (!writes || disk_health_refuse(rs, "request") == 0)
      api_error(rs, 500, "internal_error", NULL, "cannot read the users");
    return -1;
  }
  if (rq->auth != AUTH_OK || !rq->caller) {
    unauthorized(rs, "a valid token is required: Authorization: Bearer TOKEN");
    return -1;
  }
  if (admin_route(route) && !rq->caller->admin) {
    api_error(rs, 403, "forbidden", NULL, "%s is for admins only", route_label(route));
    return -1;
  }
  return 0;
}

void api_handle(const api_request *rq, api_response *rs) {
  store_thread_refresh();
  route_match m;
  router_match(rq->method, rq->path, &m);
  rs->route = m.route;
  if (m.status == 404) {
    if (m.route == ROUTE_NONE && strncmp(rq->path, "/v1/jobs/", 9) == 0)
      api_error(rs, 404, "not_found", NULL,
                "no such job: job ids are positive integers (1 to 18 digits)");
    else if (m.route == ROUTE_NONE && strncmp(rq->path, "/v1/packings/", 13) == 0)
      api_error(rs, 404, "not_found", NULL,
                "no such packing: packing ids look like pk-0001");
    else
      api_error(rs, 404, "not_found", NULL, "no such resource: %.200s", rq->path);
    return;
  }
  if (m.status == 405) {
    api_error(rs, 405, "method_not_allowed", NULL, "%.16s is not allowed on %s; allowed: %s",
              rq->method, route_label(m.route), m.allow);
    memcpy(rs->allow, m.allow, sizeof rs->allow);
    return;
  }
  if (authorize(rq, m.route, rs) < 0) return;
  auth_set_current(rq->caller);
  switch (m.route) {
  case ROUTE_JOBS:
    if (m.method == METHOD_POST) api_jobs_create(rq, rs);
    else api_jobs_list(rq, rs);
    break;
  case ROUTE_JOB:
    if (m.method == METHOD_DELETE) api_job_delete(rq, m.job_id, rs);
    else api_job_get(rq, m.job_id, rs);
    break;
  case ROUTE_JOB_RESULT: api_job_result(rq, m.job_id, rs); break;
  case ROUTE_JOB_RESULT_H5: api_job_result_h5(rq, m.job_id, rs); break;
  case ROUTE_HEALTH: api_health(rs); break;
  case ROUTE_VERSION: api_version(rs); break;
  case ROUTE_METRICS: api_metrics(rs); break;
  case ROUTE_PACKINGS: api_packings_create(rq, rs); break;
  case ROUTE_PACKING:
    if (m.method == METHOD_DELETE) api_packing_delete(rq, m.packing_id, rs);
    else api_packing_get(rq, m.packing_id, rs);
    break;
  case ROUTE_PACKING_H5: api_packing_h5(rq, m.packing_id, rs); break;
  case ROUTE_USERS:
    if (m.method == METHOD_POST) api_users_create(rq, rs);
    else api_users_list(rs);
    break;
  case ROUTE_USER:
    if (m.method == METHOD_DELETE) api_user_revoke(rq, m.user, rs);
    else api_user_get(m.user, rs);
    break;
  case ROUTE_USER_TOKEN: api_user_new_token(rq, m.user, rs); break;
  case ROUTE_OPENAPI: api_openapi(rs); break;
  case ROUTE_JOB_RESULT_CSV: api_job_result_csv(rq, m.job_id, rs); break;
  case ROUTE_JOB_FINAL_DATA: api_job_final_data(rq, m.job_id, rs); break;
  case ROUTE_JOB_FINAL_DUMP: api_job_final_dump(rq, m.job_id, rs); break;
  case ROUTE_EVENTS: api_events(rq, rs); break;
  case ROUTE_JOB_SUMMARY: api_job_summary(rq, m.job_id, rs); break;
  case ROUTE_WEB: api_web_file(rq, rs); break;
  default: api_error(rs, 404, "not_found", NULL, "no such resource");
  }
  auth_set_current(NULL);
  if (rs->status == 0) api_error(rs, 500, "internal_error", NULL, "handler gave no answer");
}
