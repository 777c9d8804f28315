/*
** router: exact path matching (see router.h).
*/
#include "router.h"

#include <stdio.h>
#include <string.h>

#include "store.h"
#include "users.h"
#include "web.h"

typedef struct route_def {
  route_id id;
  const char *prefix;   /* before the id (or the whole path) */
  int has_id;           /* 0 none, ID_JOB, ID_PACKING */
  const char *suffix;   /* after the id */
  unsigned methods;
} route_def;

enum { ID_JOB = 1, ID_PACKING = 2, ID_USER = 3 };

static const route_def routes[] = {
    {ROUTE_JOBS, "/v1/jobs", 0, "", METHOD_GET | METHOD_POST},
    {ROUTE_JOB, "/v1/jobs/", 1, "", METHOD_GET | METHOD_DELETE},
    {ROUTE_JOB_RESULT, "/v1/jobs/", 1, "/result", METHOD_GET},
    {ROUTE_JOB_RESULT_H5, "/v1/jobs/", 1, "/result.h5", METHOD_GET | METHOD_HEAD},
    {ROUTE_HEALTH, "/v1/health", 0, "", METHOD_GET},
    {ROUTE_VERSION, "/v1/version", 0, "", METHOD_GET},
    {ROUTE_METRICS, "/metrics", 0, "", METHOD_GET},
    {ROUTE_PACKINGS, "/v1/packings", 0, "", METHOD_POST},
    {ROUTE_PACKING, "/v1/packings/", ID_PACKING, "", METHOD_GET | METHOD_DELETE},
    {ROUTE_PACKING_H5, "/v1/packings/", ID_PACKING, ".h5", METHOD_GET | METHOD_HEAD},
    {ROUTE_USERS, "/v1/users", 0, "", METHOD_GET | METHOD_POST},
    {ROUTE_USER, "/v1/users/", ID_USER, "", METHOD_GET | METHOD_DELETE},
    {ROUTE_USER_TOKEN, "/v1/users/", ID_USER, "/token", METHOD_POST},
    {ROUTE_OPENAPI, "/v1/openapi.yaml", 0, "", METHOD_GET},
    {ROUTE_JOB_RESULT_CSV, "/v1/jobs/", 1, "/result.csv", METHOD_GET | METHOD_HEAD},
    {ROUTE_JOB_FINAL_DATA, "/v1/jobs/", 1, "/final.data", METHOD_GET | METHOD_HEAD},
    {ROUTE_JOB_FINAL_DUMP, "/v1/jobs/", 1, "/final.dump", METHOD_GET | METHOD_HEAD},
    {ROUTE_EVENTS, "/v1/events", 0, "", METHOD_GET},
    {ROUTE_JOB_SUMMARY, "/v1/jobs/", 1, "/summary", METHOD_GET},
};

const char *route_label(route_id r) {
  static const char *const labels[ROUTE_COUNT] = {
      "/v1/jobs",       "/v1/jobs/{id}", "/v1/jobs/{id}/result",
      "/v1/jobs/{id}/result.h5", "/v1/health", "/v1/version",
      "/metrics",       "/v1/packings",  "/v1/packings/{id}",
      "/v1/packings/{id}.h5", "/v1/users", "/v1/users/{name}",
      "/v1/users/{name}/token", "/v1/openapi.yaml", "/v1/jobs/{id}/result.csv",
      "/v1/jobs/{id}/final.data", "/v1/jobs/{id}/final.dump", "/v1/events",
      "/v1/jobs/{id}/summary", "web", "other"};
  return (r >= 0 && r < ROUTE_COUNT) ? labels[r] : "other";
}

http_method router_method(const char *m) {
  if (strcmp(m, "GET") == 0) return METHOD_GET;
  if (strcmp(m, "POST") == 0) return METHOD_POST;
  if (strcmp(m, "DELETE") == 0) return METHOD_DELETE;
  if (strcmp(m, "HEAD") == 0) return METHOD_HEAD;
  return METHOD_OTHER;
}

int router_parse_id(const char *s, size_t n, int64_t *id) {
  if (n < 1 || n > 18 || s[0] < '1' || s[0] > '9') return 0;
  int64_t v = 0;
  for (size_t i = 0; i < n; i++) {
    if (s[i] < '0' || s[i] > '9') return 0;
    v = v * 10 + (s[i] - '0');
  }
  *id = v;
  return 1;
}

/* A user name segment, copied to user (NUL-terminated) if valid. */
static int user_segment(const char *seg, size_t n, char user[40]) {
  if (n > USER_NAME_MAX) return 0;
  memcpy(user, seg, n);
  user[n] = '\0';
  return users_name_valid(user);
}

/* Does path match def?  Sets *id (or user) for routes with an id. */
static int matches(const route_def *d, const char *path, int64_t *id, char user[40]) {
  size_t lp = strlen(d->prefix), n = strlen(path);
  if (strncmp(path, d->prefix, lp) != 0) return 0;
  if (!d->has_id) return path[lp] == '\0';
  const char *seg = path + lp;
  size_t ls = strlen(d->suffix), seg_len = n - lp;
  if (seg_len < ls || strcmp(seg + seg_len - ls, d->suffix) != 0) return 0;
  seg_len -= ls;
  if (memchr(seg, '/', seg_len)) return 0;
  if (d->has_id == ID_PACKING) return store_packing_id_parse(seg, seg_len, id);
  if (d->has_id == ID_USER) return user_segment(seg, seg_len, user);
  return router_parse_id(seg, seg_len, id);
}

static void allow_text(unsigned methods, char out[32]) {
  static const struct { unsigned bit; const char *name; } order[] = {
      {METHOD_GET, "GET"}, {METHOD_HEAD, "HEAD"}, {METHOD_POST, "POST"},
      {METHOD_DELETE, "DELETE"}};
  size_t n = 0;
  out[0] = '\0';
  for (size_t i = 0; i < sizeof order / sizeof order[0]; i++)
    if (methods & order[i].bit)
      n += (size_t)snprintf(out + n, 32 - n, "%s%s", n ? ", " : "", order[i].name);
}

int router_match(const char *method, const char *path, route_match *m) {
  memset(m, 0, sizeof *m);
  m->route = ROUTE_NONE;
  m->method = router_method(method);
  m->status = 404;
  for (size_t i = 0; i < sizeof routes / sizeof routes[0]; i++) {
    int64_t id = 0;
    if (!matches(&routes[i], path, &id, m->user)) continue;
    m->route = routes[i].id;
    if (routes[i].has_id == ID_PACKING) m->packing_id = id;
    else m->job_id = id;
    if (routes[i].methods & (unsigned)m->method) {
      m->status = 0;
    } else {
      m->status = 405;
      allow_text(routes[i].methods, m->allow);
    }
    break;
  }
  if (m->route == ROUTE_NONE && web_file_find(path)) {
    m->route = ROUTE_WEB;
    m->status = m->method == METHOD_GET ? 0 : 405;
    if (m->status) snprintf(m->allow, sizeof m->allow, "GET");
  }
  return m->status;
}
