/*
** api: creepd's /v1 endpoints with their errors reported (see api.h).
*/
#include "api.h"

#include <stdlib.h>
#include <string.h>

#include "exit_codes.h"
#include "format.h"

int ctl_api_call(ctl_client *c, const char *method, const char *path,
                 const char *body, size_t body_len, json_t **json, char **raw,
                 int quiet_connect) {
  ctl_response resp;
  char err[1024];
  if (json) *json = NULL;
  if (raw) *raw = NULL;
  ctl_http_rc rc = ctl_http_request(c->http, method, path, body, body_len, &resp, err, sizeof err);
  if (rc == CTL_HTTP_ECONNECT) {
    if (!quiet_connect)
      fprintf(c->err, "creepctl: %s\ncreepctl: is creepd running? (--server URL or CREEPD_URL)\n", err);
    return CTL_EXIT_CONNECT;
  }
  if (rc != CTL_HTTP_OK) {
    fprintf(c->err, "creepctl: %s\n", err);
    return CTL_EXIT_LOCAL;
  }
  if (resp.status < 200 || resp.status >= 300) {
    ctl_format_http_error(c->err, resp.status, resp.body, resp.len);
    ctl_response_free(&resp);
    return CTL_EXIT_HTTP;
  }
  int code = CTL_EXIT_OK;
  if (json) {
    json_error_t jerr;
    *json = json_loadb(resp.body, resp.len, 0, &jerr);
    if (!*json) {
      fprintf(c->err, "creepctl: %s %s: the server's answer is not JSON (%s)\n", method, path, jerr.text);
      code = CTL_EXIT_LOCAL;
    }
  }
  if (raw && code == CTL_EXIT_OK) {
    *raw = resp.body;
    resp.body = NULL;
  }
  ctl_response_free(&resp);
  return code;
}

int ctl_api_get_job(ctl_client *c, long long id, json_t **job, char **raw,
                    int quiet_connect) {
  char path[64];
  snprintf(path, sizeof path, "/v1/jobs/%lld", id);
  int code = ctl_api_call(c, "GET", path, NULL, 0, job, raw, quiet_connect);
  if (code == CTL_EXIT_OK && !json_is_object(*job)) {
    fprintf(c->err, "creepctl: GET %s: the answer is not a job object\n", path);
    json_decref(*job);
    *job = NULL;
    if (raw) { free(*raw); *raw = NULL; }
    return CTL_EXIT_LOCAL;
  }
  return code;
}

/* RFC 3986 unreserved characters pass; everything else is %XX. */
static size_t append_encoded(char *buf, size_t n, size_t at, const char *s) {
  static const char hex[] = "0123456789ABCDEF";
  for (; *s && at + 4 < n; s++) {
    unsigned char ch = (unsigned char)*s;
    if ((ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') ||
        ch == '-' || ch == '_' || ch == '.' || ch == '~') {
      buf[at++] = (char)ch;
    } else {
      buf[at++] = '%';
      buf[at++] = hex[ch >> 4];
      buf[at++] = hex[ch & 15];
    }
  }
  buf[at] = '\0';
  return at;
}

static size_t append_param(char *buf, size_t n, size_t at, const char *key, const char *value) {
  if (!value || at + strlen(key) + 3 >= n) return at;
  at += (size_t)snprintf(buf + at, n - at, "%s%s=", strchr(buf, '?') ? "&" : "?", key);
  return append_encoded(buf, n, at, value);
}

void ctl_api_list_path(char *buf, size_t n, const ctl_list_filter *f) {
  char limit_text[24];
  snprintf(limit_text, sizeof limit_text, "%lld", f->limit);
  size_t at = (size_t)snprintf(buf, n, "/v1/jobs");
  at = append_param(buf, n, at, "state", f->state);
  at = append_param(buf, n, at, "kind", f->kind);
  at = append_param(buf, n, at, "name", f->name_prefix);
  at = append_param(buf, n, at, "created_after", f->created_after);
  at = append_param(buf, n, at, "created_before", f->created_before);
  at = append_param(buf, n, at, "limit", f->limit > 0 ? limit_text : NULL);
  append_param(buf, n, at, "cursor", f->cursor);
}
