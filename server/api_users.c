/*
** api_users: the /v1/users handlers, for admins (api.c refuses others
** with 403): what `creepd user ...` does on the database, over the API,
** for `creepctl user ...`.  A token is in the answer that made it and
** nowhere else (the audit and the log name the user, never the token;
** every answer is Cache-Control: no-store).
*/
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api.h"
#include "http_errors.h"
#include "json_build.h"
#include "log.h"
#include "timeutil.h"
#include "users.h"

static json_t *user_json(const user_info *u) {
  char when[32];
  time_format_rfc3339(u->created_at_ms, when);
  return json_pack("{s:s, s:b, s:b, s:s}", "name", u->name, "admin", u->admin, "active",
                   u->has_token, "created_at", when);
}

/* The user named in the path (1), or 0 / -1 with rs answered. */
static int find_user(const char *name, user_info *u, api_response *rs) {
  int found = users_find_by_name(name, u);
  if (found < 0) api_error(rs, 500, "internal_error", NULL, "cannot read the users");
  if (found == 0) api_error(rs, 404, "not_found", NULL, "no user %s", name);
  return found;
}

/* {"name", "admin", "token"}: the token shown once. */
static void answer_token(api_response *rs, int status, const char *name, int admin,
                         char token[TOKEN_LEN + 1]) {
  rs->json = json_pack("{s:s, s:b, s:s}", "name", name, "admin", admin, "token", token);
  memset(token, 0, TOKEN_LEN + 1);
  rs->status = rs->json ? status : 500;
  if (!rs->json) api_error(rs, 500, "internal_error", NULL, "out of memory");
}

void api_users_list(api_response *rs) {
  user_info *u;
  size_t n;
  if (users_list(&u, &n) < 0) {
    api_error(rs, 500, "internal_error", NULL, "cannot read the users");
    return;
  }
  json_t *a = json_array();
  int ok = a != NULL;
  for (size_t i = 0; ok && i < n; i++) cr_json_append(a, user_json(&u[i]), &ok);
  free(u);
  a = cr_json_done(a, ok);
  rs->json = a ? json_pack("{s:o}", "users", a) : NULL;
  rs->status = rs->json ? 200 : 500;
  if (!rs->json) api_error(rs, 500, "internal_error", NULL, "out of memory");
}

/* The body of POST /v1/users: {"name": NAME, "admin": false}; 0 or 422. */
static int read_new_user(const api_request *rq, const char **name, int *admin,
                         json_t **doc, api_response *rs) {
  json_error_t jerr;
  *doc = json_loadb(rq->body ? rq->body : "", rq->body_len, JSON_REJECT_DUPLICATES, &jerr);
  if (!json_is_object(*doc)) {
    api_error(rs, 400, "malformed_json", NULL, "the body must be a JSON object: %s", jerr.text);
    return -1;
  }
  const char *key;
  json_t *v;
  json_object_foreach(*doc, key, v) if (strcmp(key, "name") != 0 && strcmp(key, "admin") != 0) {
    api_error(rs, 422, "validation_failed", key, "%.64s: unknown member; known: name, admin", key);
    return -1;
  }
  *name = json_string_value(json_object_get(*doc, "name"));
  if (!*name || !users_name_valid(*name)) {
    api_error(rs, 422, "validation_failed", "name",
              "name: must be a user name (a-z, 0-9, _ and -, at most %d, not starting "
              "with a digit or -)", USER_NAME_MAX);
    return -1;
  }
  v = json_object_get(*doc, "admin");
  if (v && !json_is_boolean(v)) {
    api_error(rs, 422, "validation_failed", "admin", "admin: must be true or false");
    return -1;
  }
  *admin = json_is_true(v);
  return 0;
}

void api_users_create(const api_request *rq, api_response *rs) {
  const char *name;
  int admin;
  json_t *doc = NULL;
  if (read_new_user(rq, &name, &admin, &doc, rs) < 0) {
    json_decref(doc);
    return;
  }
  char token[TOKEN_LEN + 1];
  int rc = users_add(name, admin, token);
  if (rc < 0) api_error(rs, 500, "internal_error", NULL, "cannot add the user");
  else if (rc == 1) api_error(rs, 409, "conflict", "name", "a user %s exists already", name);
  else {
    log_info(0, "users: %s added the %s %s", rq->caller->name, admin ? "admin" : "user", name);
    snprintf(rs->location, sizeof rs->location, "/v1/users/%s", name);
    answer_token(rs, 201, name, admin, token);
  }
  json_decref(doc);
}

static void answer_user(api_response *rs, const user_info *u) {
  rs->json = user_json(u);
  rs->status = rs->json ? 200 : 500;
  if (!rs->json) api_error(rs, 500, "internal_error", NULL, "out of memory");
}

void api_user_get(const char *name, api_response *rs) {
  user_info u;
  if (find_user(name, &u, rs) == 1) answer_user(rs, &u);
}

void api_user_revoke(const api_request *rq, const char *name, api_response *rs) {
  user_info u;
  if (find_user(name, &u, rs) != 1) return;
  if (users_revoke(name) < 0) {
    api_error(rs, 500, "internal_error", NULL, "cannot revoke %s", name);
    return;
  }
  log_info(0, "users: %s revoked the token of %s", rq->caller->name, name);
  u.has_token = 0;
  answer_user(rs, &u);
}

void api_user_new_token(const api_request *rq, const char *name, api_response *rs) {
  user_info u;
  if (find_user(name, &u, rs) != 1) return;
  char token[TOKEN_LEN + 1];
  if (users_new_token(name, token) != 0) {
    api_error(rs, 500, "internal_error", NULL, "cannot make a token for %s", name);
    return;
  }
  log_info(0, "users: %s made a new token for %s", rq->caller->name, name);
  answer_token(rs, 200, name, u.admin, token);
}
