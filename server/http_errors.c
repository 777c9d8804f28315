/*
** http_errors: error envelope (see http_errors.h).
*/
#include "http_errors.h"

#include <stdarg.h>
#include <stdio.h>

#include "json_build.h"
#include "path_scrub.h"

/* Length of the valid UTF-8 sequence at s (1 to 4), or 0. */
static size_t utf8_seq(const unsigned char *s) {
  size_t n = s[0] < 0x80 ? 1 : (s[0] & 0xe0) == 0xc0 ? 2 : (s[0] & 0xf0) == 0xe0 ? 3
           : (s[0] & 0xf8) == 0xf0 ? 4 : 0;
  if (n == 2 && s[0] < 0xc2) return 0; /* overlong */
  for (size_t k = 1; k < n; k++)
    if ((s[k] & 0xc0) != 0x80) return 0;
  if (n == 3 && ((s[0] == 0xe0 && s[1] < 0xa0) || (s[0] == 0xed && s[1] >= 0xa0))) return 0;
  if (n == 4 && ((s[0] == 0xf0 && s[1] < 0x90) || s[0] > 0xf4 || (s[0] == 0xf4 && s[1] >= 0x90)))
    return 0;
  return n;
}

/* Replaces each byte that is not part of valid UTF-8 with '?': a message
** may quote what a client sent (a method, a path), and jansson refuses
** invalid UTF-8, which left such an error answer without its JSON body
** (found by tests/fuzz/fuzz_http). */
static void utf8_repair(char *s) {
  unsigned char *p = (unsigned char *)s;
  while (*p) {
    size_t n = utf8_seq(p);
    if (n == 0) *p++ = '?';
    else p += n;
  }
}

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
  utf8_repair(message);
  char field_text[256];
  if (field) {
    snprintf(field_text, sizeof field_text, "%s", field);
    utf8_repair(field_text);
    field = field_text;
  }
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
