/*
** api: the HTTP API as plain functions of a request record, independent of
** libmicrohttpd, so that routing, validation and handlers are unit-tested
** without sockets.  http.c turns MHD callbacks into an api_request and an
** api_response back into an MHD response.
*/
#ifndef CREEPD_API_H
#define CREEPD_API_H

#include <jansson.h>
#include <stddef.h>
#include <stdint.h>

#include "auth.h"
#include "router.h"
#include "store.h"

typedef struct api_query_arg {
  const char *key;
  const char *value; /* may be NULL ("?flag") */
} api_query_arg;

typedef struct api_request {
  const char *method;
  const char *path;
  const char *content_type; /* NULL if absent */
  const char *body;
  size_t body_len;
  int body_too_large;
  const api_query_arg *args;
  size_t nargs;
  /* POST /v1/packings: the body is streamed to this file instead (http.c
  ** removes it after the answer); NULL when it could not be kept. */
  const char *upload_path;
  uint64_t upload_len;
  /* Who is calling (http.c resolves the Authorization header): caller is
  ** set only when auth is AUTH_OK.  api_handle refuses the request unless
  ** its route is public (auth.h). */
  auth_result auth;
  const user_info *caller;
  const char *request_id;   /* X-Request-Id (request_id.h); may be NULL */
  const char *range;        /* the Range header of a file route (api_files.h); NULL */
  const char *last_event_id; /* the Last-Event-ID header; NULL if absent */
} api_request;

typedef struct api_response {
  int status;
  route_id route;
  json_t *json;              /* JSON body, or */
  char *text;                /* a text body (malloc'd) with content_type, or */
  size_t text_len;
  const char *content_type;
  int fd;                    /* a file body (fd >= 0): fd_size bytes from */
  uint64_t fd_size;          /* fd_offset, then the suffix (if any) */
  uint64_t fd_offset;        /* from this byte of the file (a 206) */
  char content_range[80];    /* a 206 or 416: Content-Range */
  int accept_ranges;         /* a file route: Accept-Ranges: bytes */
  char *suffix;              /* malloc'd; sent after the file's bytes */
  size_t suffix_len;
  char location[64];
  char allow[32];
  char disposition[96];
  char sha256[65];
  int www_authenticate;      /* a 401: send WWW-Authenticate: Bearer */
  int retry_after_s;         /* > 0: send Retry-After (429, 503) */
  struct events_stream *stream; /* GET /v1/events: the open stream (events.h) */
} api_response;

typedef struct api_config {
  const char *data_dir;
  size_t max_body_bytes;
  size_t max_upload_bytes;
  store_quota quota;         /* the configured limits (quota.c); zero: none */
  int retry_after_s;         /* Retry-After of a full queue; 0: 30 */
} api_config;

void api_init(const api_config *cfg);
/* While stopping, submissions are answered 503. */
void api_set_stopping(int stopping);
int api_stopping(void);

void api_response_init(api_response *rs);
void api_response_free(api_response *rs);

/* Routes and answers one request; always fills rs (status > 0). */
void api_handle(const api_request *rq, api_response *rs);

/* Handlers (api_jobs.c, api_system.c).  rq->caller is set for every route
** but the public ones; a job or packing the caller may not read is
** answered 404, as if absent (auth.h). */
void api_jobs_create(const api_request *rq, api_response *rs);
void api_jobs_list(const api_request *rq, api_response *rs);
void api_job_get(const api_request *rq, int64_t id, api_response *rs);
/* DELETE /v1/jobs/{id}: a cancel, or with ?purge=true a purge. */
void api_job_delete(const api_request *rq, int64_t id, api_response *rs);
void api_job_result(const api_request *rq, int64_t id, api_response *rs);
void api_job_result_h5(const api_request *rq, int64_t id, api_response *rs);
void api_health(api_response *rs);
void api_version(api_response *rs);
void api_metrics(api_response *rs);
void api_packings_create(const api_request *rq, api_response *rs);
void api_packing_get(const api_request *rq, int64_t id, api_response *rs);
void api_packing_h5(const api_request *rq, int64_t id, api_response *rs);
/* DELETE /v1/packings/{id}: purges an uploaded packing. */
void api_packing_delete(const api_request *rq, int64_t id, api_response *rs);

/* GET /v1/openapi.yaml: the API document creepd was built with. */
void api_openapi(api_response *rs);
/* GET /v1/jobs/{id}/result.csv?table=summaries|angles|profiles (api_export.c). */
void api_job_result_csv(const api_request *rq, int64_t id, api_response *rs);

/* GET /v1/jobs/{id}/final.data and final.dump?theta_deg=T&perturbation_m=A:
** a dem_sweep angle's last state for LAMMPS and OVITO (api_final_state.c). */
void api_job_final_data(const api_request *rq, int64_t id, api_response *rs);
void api_job_final_dump(const api_request *rq, int64_t id, api_response *rs);
/* The stored result object of a job the caller may read, loaded whole (for
** answers that need it parsed: the summary); NULL with rs set (404, 409 before
** success or when the file is over max_bytes, 500). */
json_t *api_job_result_json(const api_request *rq, int64_t id, int64_t max_bytes,
                            api_response *rs);
/* GET /v1/jobs/{id}/summary (api_summary.c): creepctl's result text. */
void api_job_summary(const api_request *rq, int64_t id, api_response *rs);
/* GET /v1/events (api_events.c): the caller's server-sent event stream. */
void api_events(const api_request *rq, api_response *rs);

/* /v1/users (api_users.c), for admins. */
void api_users_list(api_response *rs);
void api_users_create(const api_request *rq, api_response *rs);
void api_user_get(const char *name, api_response *rs);
void api_user_revoke(const api_request *rq, const char *name, api_response *rs);
void api_user_new_token(const api_request *rq, const char *name, api_response *rs);

/* Shared by the handlers. */
const api_config *api_cfg(void);
/* Reads the row of a job with a result: succeeded, or cancelled with the
** partial result its kind kept (a sweep's finished angles); 0, or -1 with
** rs answered 404/409/410 (api_jobs.c). */
int api_job_with_result(const user_info *caller, int64_t id, job_row *row,
                        api_response *rs);
/* The path of file name in row's result directory (row->result_dir under
** the data directory). */
void api_job_result_path(const job_row *row, const char *name, char *out, size_t n);

#endif
