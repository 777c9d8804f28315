/*
** http_errors: error envelope (see http_errors.h).
*/
#include "http_errors.h"

#include <stdarg.h>
#include <stdio.h>

#include "json_build.h"
#include "path_scrub.h"

json_t *json_error_body(const char *code, const char *message, const char *field) {
  json_t *e = json_pack("{s:s, s:s}", "code", code, "message", message);
  int ok = e != NULL;
  if (field && field[0]) cr_json_set(e, "field", json_string(field), &ok);
  e = cr_json_done(e, ok);
  return e ? json_pack("{s:o}", "error", e) : NULL;
}

void api_error(api_response *rs, int status, const char *code,
               const char *field, const char *fmt, ...) {
  char raw[1024], message[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(raw, sizeof raw, fmt, ap);
  va_end(ap);
  path_scrub(raw, message, sizeof message); /* no server path leaves creepd */
  json_decref(rs->json);
  rs->status = status;
  rs->json = json_error_body(code, message, field);
}

void api_error_from_cr(api_response *rs, const cr_error *err) {
  int status = err->code == CR_EINVAL ? 422 : 500;
  api_error(rs, status, cr_code_name(err->code), err->field, "%s",
            err->message[0] ? err->message : cr_code_name(err->code));
}

void api_error_too_large(api_response *rs, int upload, size_t limit) {
  if (upload)
    api_error(rs, 413, "payload_too_large", NULL,
              "packing upload exceeds %zu bytes (max_upload_bytes)", limit);
  else
    api_error(rs, 413, "payload_too_large", NULL, "request body exceeds %zu bytes", limit);
}
