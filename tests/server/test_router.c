/*
** test_router: method + path -> route, ids, 404 for path tricks, 405 with
** the right Allow list.
*/
#include "check.h"
#include "router.h"

static void expect(const char *method, const char *path, int status, route_id route,
                   long long id) {
  route_match m;
  int got = router_match(method, path, &m);
  if (got != status || m.route != route || (status == 0 && m.job_id != id))
    fprintf(stderr, "  case: %s %s -> status %d route %d id %lld\n", method, path, got,
            (int)m.route, (long long)m.job_id);
  CHECK_INT(got, status);
  CHECK_INT(m.route, route);
  if (status == 0) CHECK_INT(m.job_id, id);
}

int main(void) {
  expect("POST", "/v1/jobs", 0, ROUTE_JOBS, 0);
  expect("GET", "/v1/jobs", 0, ROUTE_JOBS, 0);
  expect("GET", "/v1/jobs/1", 0, ROUTE_JOB, 1);
  expect("DELETE", "/v1/jobs/42", 0, ROUTE_JOB, 42);
  expect("GET", "/v1/jobs/999999999999999999", 0, ROUTE_JOB, 999999999999999999LL);
  expect("GET", "/v1/jobs/7/result", 0, ROUTE_JOB_RESULT, 7);
  expect("GET", "/v1/jobs/7/result.h5", 0, ROUTE_JOB_RESULT_H5, 7);
  expect("GET", "/v1/health", 0, ROUTE_HEALTH, 0);
  expect("GET", "/v1/version", 0, ROUTE_VERSION, 0);
  expect("GET", "/metrics", 0, ROUTE_METRICS, 0);

  /* Ids and path tricks. */
  const char *bad[] = {"/v1/jobs/0", "/v1/jobs/01", "/v1/jobs/-1", "/v1/jobs/1.0",
                       "/v1/jobs/1e3", "/v1/jobs/abc", "/v1/jobs/..", "/v1/jobs/../x",
                       "/v1/jobs/%2e%2e", "/v1/jobs/1;drop", "/v1/jobs/1 ", "/v1/jobs/ 1",
                       "/v1/jobs/1/", "/v1/jobs/", "/v1/jobs//1",
                       "/v1/jobs/1000000000000000000", "/v1/jobs/1/result/", "/v1/jobs/1/result.h5x",
                       "/v1/jobs/1/../2", "/v1/jobs/1%00", "/v1/jobsx", "/v1/job", "/v1",
                       "", "/V1/jobs", "/v1/health/", "/metrics/x", "/v2/jobs",
                       "//v1/jobs", "/v1/jobs/1/result/../../2"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    expect("GET", bad[i], 404, ROUTE_NONE, 0);
    expect("DELETE", bad[i], 404, ROUTE_NONE, 0);
  }

  /* Methods. */
  route_match m;
  CHECK_INT(router_match("PUT", "/v1/jobs", &m), 405);
  CHECK_STR(m.allow, "GET, POST");
  CHECK_INT(router_match("DELETE", "/v1/jobs", &m), 405);
  CHECK_INT(router_match("POST", "/v1/jobs/3", &m), 405);
  CHECK_STR(m.allow, "GET, DELETE");
  CHECK_INT(m.route, ROUTE_JOB);
  CHECK_INT(router_match("PATCH", "/v1/jobs/3", &m), 405);
  CHECK_INT(router_match("DELETE", "/v1/jobs/3/result", &m), 405);
  CHECK_STR(m.allow, "GET");
  CHECK_INT(router_match("POST", "/v1/health", &m), 405);
  CHECK_INT(router_match("HEAD", "/metrics", &m), 405);
  CHECK_INT(router_match("get", "/v1/health", &m), 405); /* methods are case-sensitive */

  /* The event stream, and the web page's allowlisted files (no other path
  ** under /web/ exists, and none names a file). */
  expect("GET", "/v1/events", 0, ROUTE_EVENTS, 0);
  expect("GET", "/v1/jobs/12/summary", 0, ROUTE_JOB_SUMMARY, 12);
  CHECK_INT(router_match("POST", "/v1/events", &m), 405);
  CHECK_STR(m.allow, "GET");
  expect("GET", "/", 0, ROUTE_WEB, 0);
  expect("GET", "/web/app.js", 0, ROUTE_WEB, 0);
  expect("GET", "/web/chart.js", 0, ROUTE_WEB, 0);
  const char *not_web[] = {"/web/", "/web", "/web/../server/http.c", "/web/app.js/",
                           "/web/App.js", "/web//app.js", "/index.html", "/web/index.html",
                           "/web/%2e%2e/x", "/web/app.js%00"};
  for (size_t i = 0; i < sizeof not_web / sizeof not_web[0]; i++)
    expect("GET", not_web[i], 404, ROUTE_NONE, 0);
  CHECK_INT(router_match("DELETE", "/", &m), 405);
  CHECK_STR(m.allow, "GET");
  CHECK_INT(m.route, ROUTE_WEB);

  CHECK_STR(route_label(ROUTE_JOB), "/v1/jobs/{id}");
  CHECK_STR(route_label(ROUTE_EVENTS), "/v1/events");
  CHECK_STR(route_label(ROUTE_NONE), "other");
  return check_report("test_router");
}
