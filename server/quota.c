/*
** quota: a caller's limits and the answers to refusals (see quota.h).
*/
#include "quota.h"

#include "http_errors.h"
#include "json_build.h"

int quota_for(const user_info *caller, store_quota *out, api_response *rs) {
  *out = api_cfg()->quota;
  int have[QUOTA_COUNT];
  int64_t value[QUOTA_COUNT];
  if (store_user_limits(caller->id, have, value) < 0) {
    api_error(rs, 500, "internal_error", NULL, "cannot read the limits of %s", caller->name);
    return -1;
  }
  for (int k = 0; k < QUOTA_COUNT; k++)
    if (have[k]) out->limit[k] = value[k];
  return 0;
}

/* Retry-After for a full queue: nothing says when a place frees, so the
** configured retry_after_s. */
static int queue_retry_s(void) {
  return api_cfg()->retry_after_s > 0 ? api_cfg()->retry_after_s : 30;
}

void quota_refuse(api_response *rs, const store_refusal *r) {
  const char *name = quota_name(r->which);
  long long limit = (long long)r->limit, used = (long long)r->used;
  switch (r->which) {
  case QUOTA_STORED_BYTES:
    api_error(rs, 507, "insufficient_storage", NULL,
              "your results and uploads hold %lld bytes, at or over your limit of "
              "%s = %lld; purge some (DELETE /v1/jobs/{id}?purge=true)", used, name, limit);
    break;
  case QUOTA_SUBMISSIONS_PER_MINUTE:
    api_error(rs, 429, "too_many_requests", NULL,
              "over your limit of %s = %lld; retry in %d s", name, limit, r->retry_after_s);
    rs->retry_after_s = r->retry_after_s > 0 ? r->retry_after_s : 1;
    break;
  case QUOTA_QUEUED_JOBS:
    api_error(rs, 429, "too_many_requests", NULL,
              "you have %lld jobs queued, your limit of %s = %lld; submit again when "
              "some have started", used, name, limit);
    rs->retry_after_s = queue_retry_s();
    break;
  default:
    api_error(rs, 503, "unavailable", NULL,
              "the queue is full: %lld jobs queued, the server's limit of %s = %lld; "
              "submit again later", used, name, limit);
    rs->retry_after_s = queue_retry_s();
  }
  json_t *e = json_object_get(rs->json, "error");
  int ok = e != NULL;
  cr_json_set(e, "limit", json_string(name), &ok);
  cr_json_set(e, "limit_value", json_integer((json_int_t)r->limit), &ok);
  if (!ok) api_error(rs, 500, "internal_error", NULL, "out of memory");
}

int quota_check_upload(const user_info *caller, uint64_t bytes, api_response *rs) {
  store_quota q;
  if (quota_for(caller, &q, rs) < 0) return -1;
  int64_t limit = q.limit[QUOTA_STORED_BYTES], used = 0;
  if (limit <= 0) return 0;
  if (store_user_stored_bytes(caller->id, &used) < 0) {
    api_error(rs, 500, "internal_error", NULL, "cannot read the stored bytes of %s", caller->name);
    return -1;
  }
  if ((uint64_t)used + bytes <= (uint64_t)limit) return 0;
  store_refusal r = {QUOTA_STORED_BYTES, limit, used, 0};
  quota_refuse(rs, &r);
  return -1;
}
