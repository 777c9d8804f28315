/*
** quota: the API's side of quotas and back-pressure (docs/daemon.md,
** "Quotas and back-pressure"): a caller's limits (the configured ones with
** the caller's own overrides from `creepd user set`) and the answer to a
** refusal, which names the limit and its value:
**     429 + Retry-After  queued_jobs, submissions_per_minute
**     507                stored_bytes
**     503 + Retry-After  max_queued_jobs (every user's queue)
** The store checks them inside the submission's transaction (store.h).
*/
#ifndef CREEPD_QUOTA_H
#define CREEPD_QUOTA_H

#include <stdint.h>

#include "api.h"
#include "store.h"
#include "users.h"

/* The caller's limits; 0, or -1 with rs answered (500). */
int quota_for(const user_info *caller, store_quota *out, api_response *rs);
/* Sets rs to the refusal's answer. */
void quota_refuse(api_response *rs, const store_refusal *r);
/* Whether bytes more fit the caller's stored_bytes limit: 0 yes, -1 with
** rs answered (507, or 500). */
int quota_check_upload(const user_info *caller, uint64_t bytes, api_response *rs);

#endif
