/*
** test_api: the HTTP API as functions (no sockets): the job object, the
** validation envelope and every bad-input answer (status, code, field, and
** no row written), listing and paging, cancel, results, reuse, health,
** version and metrics.  The same table is replayed over real HTTP by
** test_http_bad_input.py.
*/
#include <sqlite3.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "api.h"
#include "api_files.h"
#include "check.h"
#include "kinds.h"
#include "job_runner.h"
#include "selftest_kind.h"
#include "store.h"
#include "users.h"
#include "worker.h"

static char dir[256], db_path[300];
/* Every call is the admin's (users and tokens: test_auth.py over HTTP). */
static user_info admin;

static api_response call(const char *method, const char *path, const char *ct,
                         const char *body, const api_query_arg *args, size_t nargs) {
  api_request rq = {method, path, ct, body, body ? strlen(body) : 0, 0, args, nargs, NULL, 0,
                    AUTH_OK, &admin, NULL, NULL, NULL};
  api_response rs;
  api_response_init(&rs);
  api_handle(&rq, &rs);
  return rs;
}

static api_response post(const char *body) {
  return call("POST", "/v1/jobs", "application/json", body, NULL, 0);
}

static const char *err_code(const api_response *rs) {
  return json_string_value(json_object_get(json_object_get(rs->json, "error"), "code"));
}
static const char *err_field(const api_response *rs) {
  return json_string_value(json_object_get(json_object_get(rs->json, "error"), "field"));
}
static const char *err_message(const api_response *rs) {
  return json_string_value(json_object_get(json_object_get(rs->json, "error"), "message"));
}

static long long rows(void) {
  sqlite3 *db;
  sqlite3_stmt *s;
  long long n = -1;
  sqlite3_open(db_path, &db);
  if (sqlite3_prepare_v2(db, "SELECT count(*) FROM jobs", -1, &s, NULL) == SQLITE_OK) {
    if (sqlite3_step(s) == SQLITE_ROW) n = sqlite3_column_int64(s, 0);
    sqlite3_finalize(s);
  }
  sqlite3_close(db);
  return n;
}

static int64_t job_id(const api_response *rs) {
  return json_integer_value(json_object_get(rs->json, "id"));
}

static void submit_and_read(void) {
  api_response rs = post("{\"kind\": \"selftest\", \"params\": {\"n\": 4}}");
  CHECK_INT(rs.status, 201);
  json_t *j = rs.json;
  int64_t id = job_id(&rs);
  CHECK(id >= 1);
  char loc[64];
  snprintf(loc, sizeof loc, "/v1/jobs/%lld", (long long)id);
  CHECK_STR(rs.location, loc);
  CHECK_STR(json_string_value(json_object_get(j, "kind")), "selftest");
  CHECK(json_is_null(json_object_get(j, "name")));
  CHECK_INT(json_integer_value(json_object_get(j, "priority")), 0);
  CHECK_STR(json_string_value(json_object_get(j, "state")), "queued");
  json_t *p = json_object_get(j, "progress");
  CHECK(json_real_value(json_object_get(p, "fraction")) == 0.0);
  CHECK(json_is_null(json_object_get(p, "eta_s")));
  const char *created = json_string_value(json_object_get(j, "created_at"));
  CHECK(created && strlen(created) == 24 && created[23] == 'Z' && created[10] == 'T');
  CHECK(json_is_null(json_object_get(j, "started_at")));
  CHECK(json_is_null(json_object_get(j, "finished_at")));
  CHECK(json_is_null(json_object_get(j, "error")));
  CHECK(json_is_null(json_object_get(j, "reused_from")));
  CHECK_INT(json_integer_value(json_object_get(json_object_get(json_object_get(j, "spec"), "params"), "n")), 4);
  json_t *params = json_object_get(j, "params");
  CHECK_INT(json_integer_value(json_object_get(params, "n")), 4);
  CHECK_STR(json_string_value(json_object_get(params, "mode")), "sleep");
  CHECK(json_real_value(json_object_get(params, "duration_s")) == 0.05);
  CHECK_INT(strlen(json_string_value(json_object_get(j, "spec_hash"))), 64);
  CHECK_STR(json_string_value(json_object_get(json_object_get(j, "links"), "result_h5")),
            strcat(loc, "/result.h5"));
  api_response_free(&rs);

  char path[64];
  snprintf(path, sizeof path, "/v1/jobs/%lld", (long long)id);
  rs = call("GET", path, NULL, NULL, NULL, 0);
  CHECK_INT(rs.status, 200);
  CHECK_INT(job_id(&rs), id);
  api_response_free(&rs);
  rs = call("GET", "/v1/jobs/987654321", NULL, NULL, NULL, 0);
  CHECK_INT(rs.status, 404);
  CHECK_STR(err_code(&rs), "not_found");
  api_response_free(&rs);

  /* Same meaning, different spelling and order: the same hash. */
  api_response a = post("{\"kind\":\"selftest\",\"params\":{\"n\":8}}");
  api_response b = post("{\"params\":{\"mode\":\"sleep\",\"n\":8.0,\"fail\":false},"
                        "\"priority\":3,\"kind\":\"selftest\",\"name\":\"x\"}");
  CHECK_INT(a.status, 201);
  CHECK_INT(b.status, 201);
  CHECK_STR(json_string_value(json_object_get(a.json, "spec_hash")),
            json_string_value(json_object_get(b.json, "spec_hash")));
  CHECK_INT(json_integer_value(json_object_get(b.json, "priority")), 3);
  CHECK_STR(json_string_value(json_object_get(b.json, "name")), "x");
  api_response_free(&a);
  api_response_free(&b);
}

typedef struct bad_case {
  const char *content_type, *body;
  int status;
  const char *code, *field; /* field NULL: must be absent */
} bad_case;

static void bad_inputs(void) {
  char long_name[400], long_body[600];
  memset(long_name, 'x', 201);
  long_name[201] = '\0';
  snprintf(long_body, sizeof long_body, "{\"kind\":\"selftest\",\"name\":\"%s\"}", long_name);
  const bad_case cases[] = {
      {NULL, "{\"kind\":\"selftest\"}", 415, "unsupported_media_type", NULL},
      {"text/plain", "{\"kind\":\"selftest\"}", 415, "unsupported_media_type", NULL},
      {"application/jsonx", "{\"kind\":\"selftest\"}", 415, "unsupported_media_type", NULL},
      {"application/x-www-form-urlencoded", "kind=selftest", 415, "unsupported_media_type", NULL},
      {"application/json", "", 400, "malformed_json", NULL},
      {"application/json", "{", 400, "malformed_json", NULL},
      {"application/json", "{\"kind\": \"selftest\",}", 400, "malformed_json", NULL},
      {"application/json", "{\"kind\": NaN}", 400, "malformed_json", NULL},
      {"application/json", "{\"kind\":\"selftest\",\"params\":{\"n\":Infinity}}", 400, "malformed_json", NULL},
      {"application/json", "{\"kind\":\"selftest\",\"params\":{\"duration_s\":1e999}}", 400, "malformed_json", NULL},
      {"application/json", "{\"kind\":\"selftest\",\"params\":{\"n\":99999999999999999999}}", 400, "malformed_json", NULL},
      {"application/json", "{\"kind\":\"selftest\",\"kind\":\"selftest\"}", 400, "malformed_json", NULL},
      {"application/json", "{\"kind\":\"self\\u0000test\"}", 400, "malformed_json", NULL},
      {"application/json", "{\"kind\":\"\xff\"}", 400, "malformed_json", NULL},
      {"application/json", "[1]", 422, "validation_failed", "[0]"},
      {"application/json", "[]", 422, "validation_failed", NULL},
      {"application/json", "[{\"kind\":\"selftest\"},{\"kind\":\"selftest\",\"params\":{\"n\":0}}]", 422, "validation_failed", "[1].params.n"},
      {"application/json", "{\"kind\":\"selftest\",\"after\":5}", 422, "validation_failed", "after"},
      {"application/json", "{\"kind\":\"selftest\",\"after\":[0]}", 422, "validation_failed", "after[0]"},
      {"application/json", "{\"kind\":\"selftest\",\"after\":[999999]}", 422, "validation_failed", "after[0]"},
      {"application/json", "{\"kind\":\"selftest\",\"after\":[{\"array_index\":0}]}", 422, "validation_failed", "after[0].array_index"},
      {"application/json", "{\"kind\":\"selftest\",\"reuse\":true,\"after\":[1]}", 422, "validation_failed", "after"},
      {"application/json", "[{\"kind\":\"selftest\",\"after\":[{\"array_index\":0}]}]", 422, "validation_failed", "[0].after[0].array_index"},
      {"application/json", "[{\"kind\":\"selftest\",\"after\":[{\"array_index\":2}]},{\"kind\":\"selftest\"}]", 422, "validation_failed", "[0].after[0].array_index"},
      {"application/json", "[{\"kind\":\"selftest\",\"after\":[{\"array_index\":1}]},{\"kind\":\"selftest\",\"after\":[{\"array_index\":0}]}]", 422, "validation_failed", "[0].after"},
      {"application/json", "[{\"kind\":\"selftest\"},{\"kind\":\"selftest\",\"after\":[{\"array_index\":0},{\"array_index\":0}]}]", 422, "validation_failed", "[1].after[1]"},
      {"application/json", "{}", 422, "validation_failed", "kind"},
      {"application/json", "{\"kind\":5}", 422, "validation_failed", "kind"},
      {"application/json", "{\"kind\":null}", 422, "validation_failed", "kind"},
      {"application/json", "{\"kind\":\"no_such_kind\"}", 422, "validation_failed", "kind"},
      {"application/json", "{\"kind\":\"selftest_cli\",\"params\":{\"input\":\"/etc/passwd\"}}", 422, "validation_failed", "kind"},
      {"application/json", "{\"kind\":\"selftest\",\"bogus\":1}", 422, "validation_failed", "bogus"},
      {"application/json", "{\"kind\":\"selftest\",\"priority\":101}", 422, "validation_failed", "priority"},
      {"application/json", "{\"kind\":\"selftest\",\"priority\":-101}", 422, "validation_failed", "priority"},
      {"application/json", "{\"kind\":\"selftest\",\"priority\":\"high\"}", 422, "validation_failed", "priority"},
      {"application/json", "{\"kind\":\"selftest\",\"priority\":1.5}", 422, "validation_failed", "priority"},
      {"application/json", "{\"kind\":\"selftest\",\"priority\":true}", 422, "validation_failed", "priority"},
      {"application/json", long_body, 422, "validation_failed", "name"},
      {"application/json", "{\"kind\":\"selftest\",\"name\":7}", 422, "validation_failed", "name"},
      {"application/json", "{\"kind\":\"selftest\",\"reuse\":\"yes\"}", 422, "validation_failed", "reuse"},
      {"application/json", "{\"kind\":\"selftest\",\"preset\":5}", 422, "validation_failed", "preset"},
      {"application/json", "{\"kind\":\"selftest\",\"preset\":\"nope\"}", 422, "validation_failed", "preset"},
      {"application/json", "{\"kind\":\"selftest\",\"params\":[]}", 422, "validation_failed", "params"},
      {"application/json", "{\"kind\":\"selftest\",\"params\":\"n=3\"}", 422, "validation_failed", "params"},
      {"application/json", "{\"kind\":\"selftest\",\"params\":{\"n\":0}}", 422, "validation_failed", "params.n"},
      {"application/json", "{\"kind\":\"selftest\",\"params\":{\"n\":\"8\"}}", 422, "validation_failed", "params.n"},
      {"application/json", "{\"kind\":\"selftest\",\"params\":{\"n\":2.5}}", 422, "validation_failed", "params.n"},
      {"application/json", "{\"kind\":\"selftest\",\"params\":{\"mode\":\"fast\"}}", 422, "validation_failed", "params.mode"},
      {"application/json", "{\"kind\":\"selftest\",\"params\":{\"duration_s\":-1}}", 422, "validation_failed", "params.duration_s"},
      {"application/json", "{\"kind\":\"selftest\",\"params\":{\"extra\":1}}", 422, "validation_failed", "params.extra"},
  };
  long long before = rows();
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    const bad_case *c = &cases[i];
    api_response rs = call("POST", "/v1/jobs", c->content_type, c->body, NULL, 0);
    int ok = rs.status == c->status && err_code(&rs) && strcmp(err_code(&rs), c->code) == 0 &&
             (c->field ? (err_field(&rs) && strcmp(err_field(&rs), c->field) == 0)
                       : err_field(&rs) == NULL) &&
             err_message(&rs) && strlen(err_message(&rs)) > 5;
    if (!ok)
      fprintf(stderr, "  bad case %zu (%s): got %d %s field=%s: %s\n", i, c->body, rs.status,
              err_code(&rs) ? err_code(&rs) : "-", err_field(&rs) ? err_field(&rs) : "-",
              err_message(&rs) ? err_message(&rs) : "-");
    CHECK(ok);
    api_response_free(&rs);
  }
  /* A validation message names the field and the rule. */
  api_response rs = post("{\"kind\":\"selftest\",\"params\":{\"n\":0}}");
  CHECK_STR(err_message(&rs), "params.n: must be in [1, 100000], got 0");
  api_response_free(&rs);
  /* An oversized body (flagged by http.c) is 413. */
  api_request big = {"POST", "/v1/jobs", "application/json", "{}", 2, 1, NULL, 0, NULL, 0,
                     AUTH_OK, &admin, NULL, NULL, NULL};
  api_response_init(&rs);
  api_handle(&big, &rs);
  CHECK_INT(rs.status, 413);
  CHECK_STR(err_code(&rs), "payload_too_large");
  api_response_free(&rs);
  CHECK_INT(rows(), before);

  /* Names count characters, not bytes: 200 two-byte characters are fine. */
  char name[420] = "";
  for (int i = 0; i < 200; i++) strcat(name, "\xc3\xa9");
  char body[600];
  snprintf(body, sizeof body, "{\"kind\":\"selftest\",\"name\":\"%s\"}", name);
  rs = post(body);
  CHECK_INT(rs.status, 201);
  api_response_free(&rs);
  CHECK_INT(rows(), before + 1);
}

static void methods_and_paths(void) {
  long long before = rows();
  api_response rs = call("PUT", "/v1/jobs", "application/json", "{}", NULL, 0);
  CHECK_INT(rs.status, 405);
  CHECK_STR(rs.allow, "GET, POST");
  CHECK_STR(err_code(&rs), "method_not_allowed");
  api_response_free(&rs);
  rs = call("POST", "/v1/jobs/1", "application/json", "{}", NULL, 0);
  CHECK_INT(rs.status, 405);
  CHECK_STR(rs.allow, "GET, DELETE");
  api_response_free(&rs);
  const char *tricks[] = {"/v1/jobs/../x", "/v1/jobs/..", "/v1/jobs/1;drop", "/v1/jobs/0",
                          "/v1/jobs/-1", "/v1/jobs/1%00", "/v1/jobs/1/../../etc/passwd"};
  for (size_t i = 0; i < sizeof tricks / sizeof tricks[0]; i++) {
    rs = call("DELETE", tricks[i], NULL, NULL, NULL, 0);
    CHECK_INT(rs.status, 404);
    CHECK_STR(err_code(&rs), "not_found");
    api_response_free(&rs);
  }
  CHECK_INT(rows(), before);
}

static void list_and_page(void) {
  api_query_arg bad[][1] = {{{"state", "bogus"}}, {{"limit", "0"}}, {{"limit", "501"}},
                            {{"limit", "abc"}}, {{"limit", "-1"}}, {{"limit", ""}},
                            {{"cursor", "zzz"}}, {{"cursor", "c0"}}, {{"foo", "1"}},
                            {{"kind", "nope"}}};
  const char *fields[] = {"state", "limit", "limit", "limit", "limit", "limit",
                          "cursor", "cursor", "foo", "kind"};
  for (size_t i = 0; i < sizeof fields / sizeof fields[0]; i++) {
    api_response rs = call("GET", "/v1/jobs", NULL, NULL, bad[i], 1);
    CHECK_INT(rs.status, 422);
    CHECK_STR(err_field(&rs), fields[i]);
    api_response_free(&rs);
  }
  /* Walk all pages of 2 and check order, completeness and lightness. */
  api_response all = call("GET", "/v1/jobs", NULL, NULL, (api_query_arg[]){{"limit", "500"}}, 1);
  size_t total = json_array_size(json_object_get(all.json, "jobs"));
  CHECK(total >= 4);
  char cursor[32] = "";
  size_t seen = 0;
  int64_t prev = INT64_MAX;
  for (int page = 0; page < 100; page++) {
    api_query_arg args[2] = {{"limit", "2"}, {"cursor", cursor}};
    api_response rs = call("GET", "/v1/jobs", NULL, NULL, args, cursor[0] ? 2 : 1);
    CHECK_INT(rs.status, 200);
    if (rs.status != 200) fprintf(stderr, "  page %d: %s\n", page, err_message(&rs));
    json_t *jobs = json_object_get(rs.json, "jobs");
    for (size_t i = 0; i < json_array_size(jobs); i++) {
      json_t *j = json_array_get(jobs, i);
      int64_t id = json_integer_value(json_object_get(j, "id"));
      CHECK(id < prev);
      prev = id;
      CHECK(json_object_get(j, "spec") == NULL);
      CHECK(json_object_get(j, "params") == NULL);
      CHECK(json_object_get(j, "spec_hash") != NULL);
      seen++;
    }
    json_t *next = json_object_get(rs.json, "next_cursor");
    int last = json_is_null(next);
    if (!last) snprintf(cursor, sizeof cursor, "%s", json_string_value(next));
    api_response_free(&rs);
    if (last) break;
  }
  CHECK_INT(seen, total);
  api_response_free(&all);
  api_query_arg st[2] = {{"state", "cancelled"}, {"kind", "selftest"}};
  api_response rs = call("GET", "/v1/jobs", NULL, NULL, st, 2);
  CHECK_INT(rs.status, 200);
  CHECK_INT(json_array_size(json_object_get(rs.json, "jobs")), 0);
  api_response_free(&rs);
}

static int64_t run_one_job(void) {
  /* What a worker does, done here by hand: claim, run, commit. */
  job_claim cl;
  CHECK_INT(store_claim_next(0, &cl), 1);
  json_t *params = json_loads(cl.params, 0, NULL);
  /* Stored params keep their JSON types: duration_s is still a real. */
  CHECK(json_is_real(json_object_get(params, "duration_s")));
  char rel[64], jobdir[400], sha[65];
  worker_result_rel_dir(cl.id, rel, sizeof rel);
  snprintf(jobdir, sizeof jobdir, "%s/%s", dir, rel);
  cr_error err;
  cr_error_clear(&err);
  json_t *result = NULL;
  CHECK_INT(result_run_into(&selftest_kind, params, NULL, jobdir, 7, &result, sha, &err), CR_OK);
  CHECK(store_finish_succeeded(cl.id, rel, sha, NULL) == 0);
  json_decref(params);
  json_decref(result);
  free(cl.params);
  return cl.id;
}

/* A streamed JSON body (the stored file's first fd_size bytes, then the
** suffix), read and parsed as http.c sends it; NULL if it is not JSON. */
static json_t *streamed_json(const api_response *rs) {
  if (rs->fd < 0) return NULL;
  size_t n = (size_t)rs->fd_size;
  char *text = malloc(n + rs->suffix_len + 1);
  if (!text || pread(rs->fd, text, n, 0) != (ssize_t)n) {
    free(text);
    return NULL;
  }
  memcpy(text + n, rs->suffix, rs->suffix_len);
  text[n + rs->suffix_len] = '\0';
  json_t *v = json_loads(text, 0, NULL);
  free(text);
  return v;
}

/* GET PATH answers the streamed result of job id: job_id spliced in. */
static void check_result(const char *path, int64_t id) {
  api_response rs = call("GET", path, NULL, NULL, NULL, 0);
  CHECK_INT(rs.status, 200);
  CHECK_STR(rs.content_type, "application/json");
  json_t *got = streamed_json(&rs);
  CHECK(json_is_object(got));
  CHECK_INT(json_integer_value(json_object_get(got, "job_id")), id);
  CHECK_INT(json_integer_value(json_object_get(got, "sum_squares")), 55); /* 0+1+4+9+16+25 */
  json_decref(got);
  api_response_free(&rs);
}

static void cancel_results_reuse(void) {
  /* Drain the queue by cancelling, leaving one fresh job to run. */
  api_response rs = post("{\"kind\":\"selftest\",\"priority\":100,\"params\":{\"n\":6,\"duration_s\":0}}");
  CHECK_INT(rs.status, 201);
  int64_t id = job_id(&rs);
  api_response_free(&rs);
  char path[80];
  snprintf(path, sizeof path, "/v1/jobs/%lld/result", (long long)id);
  rs = call("GET", path, NULL, NULL, NULL, 0);
  CHECK_INT(rs.status, 409);
  CHECK_STR(err_code(&rs), "conflict");
  api_response_free(&rs);

  CHECK_INT(run_one_job(), id);
  check_result(path, id);
  snprintf(path, sizeof path, "/v1/jobs/%lld/result.h5", (long long)id);
  rs = call("GET", path, NULL, NULL, NULL, 0);
  CHECK_INT(rs.status, 200);
  CHECK(rs.fd >= 0 && rs.fd_size > 0);
  CHECK_STR(rs.content_type, "application/x-hdf5");
  CHECK_INT(strlen(rs.sha256), 64);
  api_response_free(&rs);

  /* DELETE of a finished job: 409. */
  snprintf(path, sizeof path, "/v1/jobs/%lld", (long long)id);
  rs = call("DELETE", path, NULL, NULL, NULL, 0);
  CHECK_INT(rs.status, 409);
  CHECK(strstr(err_message(&rs), "succeeded") != NULL);
  api_response_free(&rs);

  /* Reuse answers from the succeeded job; without reuse a new job queues. */
  rs = post("{\"kind\":\"selftest\",\"reuse\":true,\"params\":{\"duration_s\":0,\"n\":6}}");
  CHECK_INT(rs.status, 201);
  CHECK_STR(json_string_value(json_object_get(rs.json, "state")), "succeeded");
  CHECK_INT(json_integer_value(json_object_get(rs.json, "reused_from")), id);
  int64_t reused = job_id(&rs);
  api_response_free(&rs);
  snprintf(path, sizeof path, "/v1/jobs/%lld/result", (long long)reused);
  check_result(path, reused);
  rs = post("{\"kind\":\"selftest\",\"reuse\":true,\"params\":{\"duration_s\":0,\"n\":7}}");
  CHECK_STR(json_string_value(json_object_get(rs.json, "state")), "queued");
  int64_t fresh = job_id(&rs);
  api_response_free(&rs);

  /* Cancel queued: at once. */
  snprintf(path, sizeof path, "/v1/jobs/%lld", (long long)fresh);
  rs = call("DELETE", path, NULL, NULL, NULL, 0);
  CHECK_INT(rs.status, 200);
  CHECK_STR(json_string_value(json_object_get(rs.json, "state")), "cancelled");
  api_response_free(&rs);
  rs = call("DELETE", path, NULL, NULL, NULL, 0);
  CHECK_INT(rs.status, 409);
  api_response_free(&rs);
  rs = call("DELETE", "/v1/jobs/99999", NULL, NULL, NULL, 0);
  CHECK_INT(rs.status, 404);
  api_response_free(&rs);
}

static void system_routes(void) {
  api_response rs = call("GET", "/v1/health", NULL, NULL, NULL, 0);
  CHECK_INT(rs.status, 200);
  CHECK_STR(json_string_value(json_object_get(rs.json, "status")), "ok");
  CHECK(json_integer_value(json_object_get(rs.json, "queue_depth")) >= 1);
  api_response_free(&rs);
  rs = call("GET", "/v1/version", NULL, NULL, NULL, 0);
  CHECK_STR(json_string_value(json_object_get(rs.json, "api")), "v1");
  json_t *kinds = json_object_get(rs.json, "kinds");
  int has_selftest = 0, has_cli = 0;
  for (size_t i = 0; i < json_array_size(kinds); i++) {
    const char *k = json_string_value(json_array_get(kinds, i));
    has_selftest |= strcmp(k, "selftest") == 0;
    has_cli |= strcmp(k, "selftest_cli") == 0;
  }
  CHECK(has_selftest && !has_cli);
  api_response_free(&rs);
  rs = call("GET", "/metrics", NULL, NULL, NULL, 0);
  CHECK_INT(rs.status, 200);
  CHECK(rs.text && strstr(rs.text, "creepd_jobs{state=\"queued\"}") != NULL);
  CHECK(strstr(rs.text, "creepd_queue_depth ") != NULL);
  CHECK(strncmp(rs.content_type, "text/plain; version=0.0.4", 25) == 0);
  api_response_free(&rs);

  api_set_stopping(1);
  long long before = rows();
  rs = post("{\"kind\":\"selftest\"}");
  CHECK_INT(rs.status, 503);
  api_response_free(&rs);
  CHECK_INT(rows(), before);
  api_set_stopping(0);
}

/* result_remove_stale_tmp removes "*.tmp.*" files at any depth and nothing else. */
static void sweep(void) {
  char root[300], cmd[1200];
  snprintf(root, sizeof root, "%s/sweep", dir);
  snprintf(cmd, sizeof cmd,
           "mkdir -p %s/a/checkpoint && touch %s/result.h5 %s/result.h5.tmp.1.0 "
           "%s/a/result.json.tmp.22.3 %s/a/keep.json %s/a/checkpoint/dem.ckpt.h5 "
           "%s/a/checkpoint/dem.ckpt.h5.tmp.9.9",
           root, root, root, root, root, root, root);
  CHECK(system(cmd) == 0);
  CHECK_INT(result_remove_stale_tmp(root), 3);
  snprintf(cmd, sizeof cmd,
           "test -f %s/result.h5 && test -f %s/a/keep.json && test -f %s/a/checkpoint/dem.ckpt.h5 "
           "&& test -z \"$(find %s -name '*.tmp.*')\"",
           root, root, root, root);
  CHECK(system(cmd) == 0);
  CHECK_INT(result_remove_stale_tmp(root), 0);
  snprintf(cmd, sizeof cmd, "%s/missing", root);
  CHECK_INT(result_remove_stale_tmp(cmd), 0);
}

/* The Range header of the file routes (api_files.h), against a 100-byte
** file: served ranges, the whole file, and what is answered 416. */
static void byte_ranges(void) {
  uint64_t a = 0, b = 0;
  CHECK_INT(api_range_parse(NULL, 100, &a, &b), 0);
  CHECK_INT(api_range_parse("bytes=0-0", 100, &a, &b), 1);
  CHECK(a == 0 && b == 0);
  CHECK_INT(api_range_parse("bytes=10-", 100, &a, &b), 1);
  CHECK(a == 10 && b == 99);
  CHECK_INT(api_range_parse("bytes=90-500", 100, &a, &b), 1);
  CHECK(a == 90 && b == 99);
  CHECK_INT(api_range_parse("bytes=-1", 100, &a, &b), 1);
  CHECK(a == 99 && b == 99);
  CHECK_INT(api_range_parse("bytes=-1000", 100, &a, &b), 1);
  CHECK(a == 0 && b == 99);
  const char *const refused[] = {"bytes=100-", "bytes=5-4", "bytes=-0", "bytes=-", "bytes=",
                                 "bytes=1-2,4-5", "bytes=a-", "bytes=1-b", "items=0-1",
                                 "bytes= 1-2", "bytes=99999999999999999999-"};
  for (size_t i = 0; i < sizeof refused / sizeof refused[0]; i++)
    CHECK_INT(api_range_parse(refused[i], 100, &a, &b), -1);
  CHECK_INT(api_range_parse("bytes=0-", 0, &a, &b), -1);
}

int main(void) {
  json_object_seed(0);
  byte_ranges();
  selftest_register_kinds();
  kinds_init();
  snprintf(dir, sizeof dir, "/tmp/test_api_%ld", (long)getpid());
  snprintf(db_path, sizeof db_path, "%s/creepd.db", dir);
  char cmd[600], err[512];
  snprintf(cmd, sizeof cmd, "mkdir -p %s/results", dir);
  CHECK(system(cmd) == 0);
  CHECK(store_open(db_path, 0, 0, err, sizeof err) == 0);
  char token[TOKEN_LEN + 1];
  CHECK(users_add("admin", 1, token) == 0);
  CHECK(users_find_by_token(token, TOKEN_LEN, &admin) == 1);
  api_config cfg = {dir, 4u << 20, 64u << 20, {{0, 0, 0}, 0}, 30};
  api_init(&cfg);
  submit_and_read();
  bad_inputs();
  methods_and_paths();
  list_and_page();
  cancel_results_reuse();
  system_routes();
  sweep();
  store_close();
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  CHECK(system(cmd) == 0);
  return check_report("test_api");
}
