/*
** http_errors: the error envelope every failing answer uses,
**     {"error": {"code": "...", "message": "...", "field": "..."?}}
** and the code names that go with each HTTP status.
*/
#ifndef CREEPD_HTTP_ERRORS_H
#define CREEPD_HTTP_ERRORS_H

#include <jansson.h>

#include "api.h"
#include "cr_error.h"

/* field may be NULL or "". */
json_t *json_error_body(const char *code, const char *message, const char *field);

/* Sets rs to an error answer. */
void api_error(api_response *rs, int status, const char *code,
               const char *field, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
/* 413 for a body over its limit: max_upload_bytes for a packing upload,
** else max_body_bytes (http.c and http_gate.c, however the body is framed). */
void api_error_too_large(api_response *rs, int upload, size_t limit);
/* 422 (validation) or 500 from a cr_error. */
void api_error_from_cr(api_response *rs, const cr_error *err);

#endif
