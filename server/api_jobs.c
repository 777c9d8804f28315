/*
** api_jobs: the /v1/jobs handlers.  Submission is validate -> store (row
** committed) -> wake a worker -> 201; no handler ever computes.
*/
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "api.h"
#include "canon.h"
#include "disk_health.h"
#include "job_json.h"
#include "http_errors.h"
#include "json_build.h"
#include "kinds.h"
#include "log.h"
#include "outcomes.h"
#include "job_runner.h"
#include "spec_resolve.h"
#include "store.h"
#include "purge.h"
#include "quota.h"
#include "submission.h"
#include "users.h"
#include "worker.h"

#define LIST_LIMIT_DEFAULT 50
#define LIST_LIMIT_MAX 500

/* "application/json" optionally followed by parameters ("; charset=utf-8"). */
static int is_json_type(const char *ct) {
  if (!ct) return 0;
  while (*ct == ' ') ct++;
  size_t n = strlen("application/json");
  if (strncasecmp(ct, "application/json", n) != 0) return 0;
  ct += n;
  while (*ct == ' ' || *ct == '\t') ct++;
  return *ct == '\0' || *ct == ';';
}

/* Reads job id if the caller may read it (1); 0 (as if absent) or -1. */
static int readable_job(const user_info *caller, int64_t id, int full, job_row *row) {
  int found = store_get_job(id, full, row);
  if (found == 1 && !auth_can_read(caller, row->owner_id, row->shared)) {
    job_row_free(row);
    found = 0;
  }
  return found;
}

static void answer_job(const user_info *caller, api_response *rs, int status, int64_t id) {
  job_row row;
  int found = readable_job(caller, id, 1, &row);
  if (found <= 0) {
    if (found == 0) api_error(rs, 404, "not_found", NULL, "no job %lld", (long long)id);
    else api_error(rs, 500, "internal_error", NULL, "cannot read job %lld", (long long)id);
    return;
  }
  rs->json = job_to_json(&row, 1);
  job_row_free(&row);
  if (!rs->json) {
    api_error(rs, 500, "internal_error", NULL, "out of memory");
    return;
  }
  rs->status = status;
}

/* Parses the body; answers 400 on failure. */
static json_t *parse_body(const api_request *rq, api_response *rs) {
  json_error_t jerr;
  json_t *spec = json_loadb(rq->body ? rq->body : "", rq->body_len,
                            JSON_REJECT_DUPLICATES, &jerr);
  if (!spec)
    api_error(rs, 400, "malformed_json", NULL,
              "request body is not valid JSON: %s (line %d, column %d)", jerr.text,
              jerr.line, jerr.column);
  return spec;
}

/* 0 stored (*reused says how), 2 refused by a quota (*refusal), -1 error. */
static int store_submission(const api_request *rq, const json_t *spec,
                            const submission *sub, const store_quota *quota,
                            store_refusal *refusal, int64_t *id, int *reused,
                            job_row *row) {
  const user_info *caller = rq->caller;
  char *spec_text = canon_dump(spec, 0, NULL);
  /* Params are stored in jansson's own form, which keeps reals real ("1.0"),
  ** so that the worker hands run() exactly the types validate() produced;
  ** the canonical form serves only the hash. */
  char *params_text = json_dumps(sub->params, JSON_COMPACT | JSON_SORT_KEYS |
                                                  JSON_REAL_PRECISION(17));
  int rc = -1;
  *reused = 0;
  if (spec_text && params_text) {
    store_new_job nj = {sub->kind->name, sub->name, sub->priority, spec_text,
                        params_text, sub->spec_hash, caller->id, sub->shared,
                        caller->admin, rq->request_id, quota, refusal};
    rc = sub->reuse ? store_insert_reused(&nj, id, row) : 0;
    if (rc == 1) *reused = 1;
    else if (rc == 0) rc = store_insert_job(&nj, id, row);
  }
  free(spec_text);
  free(params_text);
  return rc < 0 ? -1 : rc == 2 ? 2 : 0;
}

void api_jobs_create(const api_request *rq, api_response *rs) {
  if (!is_json_type(rq->content_type)) {
    api_error(rs, 415, "unsupported_media_type", NULL,
              "Content-Type must be application/json, got \"%.100s\"",
              rq->content_type ? rq->content_type : "(none)");
    return;
  }
  if (rq->body_too_large) {
    api_error(rs, 413, "payload_too_large", NULL, "request body exceeds %zu bytes",
              api_cfg()->max_body_bytes);
    return;
  }
  if (api_stopping()) {
    api_error(rs, 503, "unavailable", NULL, "creepd is shutting down; submit again later");
    return;
  }
  if (disk_health_refuse(rs, "submission") < 0) return;
  json_t *spec = parse_body(rq, rs);
  if (!spec) return;
  cr_spec_opts opts = {.allow_paths = 0};
  submission sub;
  cr_error err;
  cr_error_clear(&err);
  json_t *resolved = json_is_object(spec) ? spec_resolve_refs(spec, api_cfg()->data_dir, &err)
                                          : json_incref(spec);
  int invalid = !resolved || submission_validate(resolved, 1, &opts, &sub, &err) < 0;
  json_decref(resolved);
  if (invalid) {
    api_error_from_cr(rs, &err);
    json_decref(spec);
    return;
  }
  /* Priority orders a user's own jobs; above the default class only an
  ** admin may put one (fair share would be moot otherwise). */
  if (sub.priority > 0 && !rq->caller->admin) {
    api_error(rs, 403, "forbidden", "priority",
              "priority: only admins submit above 0, got %d", sub.priority);
    submission_free(&sub);
    json_decref(spec);
    return;
  }
  int64_t id = 0;
  int reused = 0, stored = -1;
  job_row row;
  memset(&row, 0, sizeof row);
  store_quota quota;
  store_refusal refusal;
  if (quota_for(rq->caller, &quota, rs) == 0)
    stored = store_submission(rq, spec, &sub, &quota, &refusal, &id, &reused, &row);
  if (stored == 2) {
    log_info(0, "refused a %s job of %s: over %s = %lld", sub.kind->name, rq->caller->name,
             quota_name(refusal.which), (long long)refusal.limit);
    quota_refuse(rs, &refusal);
  } else if (stored < 0) {
    if (rs->status == 0) api_error(rs, 500, "internal_error", NULL, "could not store the job");
  } else {
    log_info(id, "accepted kind=%s priority=%d user=%s%s", sub.kind->name, sub.priority,
             rq->caller->name, reused ? " (reused)" : "");
    if (!reused) workers_notify();
    /* The answer is the row as committed (queued), even if a worker has
    ** already picked it up. */
    rs->json = job_to_json(&row, 1);
    rs->status = rs->json ? 201 : 500;
    if (!rs->json) api_error(rs, 500, "internal_error", NULL, "out of memory");
    snprintf(rs->location, sizeof rs->location, "/v1/jobs/%lld", (long long)id);
    job_row_free(&row);
  }
  submission_free(&sub);
  json_decref(spec);
}

/* ---- list ---------------------------------------------------------- */

static int parse_limit(const char *v, int *out) {
  if (!v || !*v || strlen(v) > 3) return -1;
  int n = 0;
  for (const char *p = v; *p; p++) {
    if (*p < '0' || *p > '9') return -1;
    n = n * 10 + (*p - '0');
  }
  if (n < 1 || n > LIST_LIMIT_MAX) return -1;
  *out = n;
  return 0;
}

/* Cursors are "c<id of the last job on the page>"; documented as opaque. */
static int parse_cursor(const char *v, int64_t *before) {
  return (v && v[0] == 'c' && router_parse_id(v + 1, strlen(v + 1), before)) ? 0 : -1;
}

/* ?owner=NAME, for admins; anyone else lists their own jobs only. */
static int read_owner(const api_request *rq, const char *v, store_list_query *q,
                      api_response *rs) {
  if (!rq->caller->admin) {
    api_error(rs, 403, "forbidden", "owner", "owner: only admins list other users' jobs");
    return -1;
  }
  user_info u;
  int found = users_name_valid(v) ? users_find_by_name(v, &u) : 0;
  if (found < 0) {
    api_error(rs, 500, "internal_error", NULL, "cannot read the users");
    return -1;
  }
  if (found == 0) {
    api_error(rs, 422, "validation_failed", "owner", "owner: no user \"%.64s\"", v);
    return -1;
  }
  q->owner_id = u.id;
  return 0;
}

static int read_list_query(const api_request *rq, store_list_query *q,
                           api_response *rs) {
  *q = (store_list_query){.state = -1, .kind = NULL, .before_id = 0,
                          .limit = LIST_LIMIT_DEFAULT,
                          .owner_id = rq->caller->admin ? 0 : rq->caller->id};
  for (size_t i = 0; i < rq->nargs; i++) {
    const char *k = rq->args[i].key, *v = rq->args[i].value ? rq->args[i].value : "";
    if (strcmp(k, "state") == 0) {
      if ((q->state = job_state_parse(v)) < 0) {
        api_error(rs, 422, "validation_failed", "state",
                  "state: must be one of queued, running, succeeded, failed, cancelled, got \"%.64s\"", v);
        return -1;
      }
    } else if (strcmp(k, "kind") == 0) {
      if (!kinds_find(v, NULL)) {
        char known[512];
        kinds_list_text(1, known, sizeof known);
        api_error(rs, 422, "validation_failed", "kind",
                  "kind: unknown kind \"%.64s\"; known kinds: %s", v, known);
        return -1;
      }
      q->kind = v;
    } else if (strcmp(k, "limit") == 0) {
      if (parse_limit(v, &q->limit) < 0) {
        api_error(rs, 422, "validation_failed", "limit",
                  "limit: must be an integer in [1, %d], got \"%.32s\"", LIST_LIMIT_MAX, v);
        return -1;
      }
    } else if (strcmp(k, "cursor") == 0) {
      if (parse_cursor(v, &q->before_id) < 0) {
        api_error(rs, 422, "validation_failed", "cursor",
                  "cursor: not a cursor from a previous page (pass next_cursor back unchanged)");
        return -1;
      }
    } else if (strcmp(k, "owner") == 0) {
      if (read_owner(rq, v, q, rs) < 0) return -1;
    } else {
      api_error(rs, 422, "validation_failed", k,
                "%.64s: unknown query parameter; known: state, kind, limit, cursor, owner", k);
      return -1;
    }
  }
  return 0;
}

/* The queued and running jobs of the listed owner (everyone's for an
** admin without ?owner=): [{"user", "queued", "running"}]; NULL on error. */
static json_t *user_counts_json(int64_t owner_id) {
  store_user_count *u;
  size_t n;
  if (store_user_counts(owner_id, &u, &n) < 0) return NULL;
  json_t *a = json_array();
  int ok = a != NULL;
  for (size_t i = 0; ok && i < n; i++)
    cr_json_append(a, json_pack("{s:s, s:I, s:I}", "user", u[i].name, "queued",
                                (json_int_t)u[i].queued, "running", (json_int_t)u[i].running),
                   &ok);
  free(u);
  return cr_json_done(a, ok);
}

void api_jobs_list(const api_request *rq, api_response *rs) {
  store_list_query q;
  if (read_list_query(rq, &q, rs) < 0) return;
  job_row *rows;
  size_t n;
  int more;
  if (store_list_jobs(&q, &rows, &n, &more) < 0) {
    api_error(rs, 500, "internal_error", NULL, "cannot list jobs");
    return;
  }
  json_t *jobs = json_array();
  int ok = jobs != NULL;
  int64_t last_id = n > 0 ? rows[n - 1].id : 0;
  for (size_t i = 0; i < n; i++) {
    if (ok) cr_json_append(jobs, job_to_json(&rows[i], 0), &ok);
    job_row_free(&rows[i]);
  }
  jobs = cr_json_done(jobs, ok); /* NULL: the json_pack below fails, 500 */
  json_t *cursor = json_null();
  if (more && n > 0) {
    char c[32];
    snprintf(c, sizeof c, "c%lld", (long long)last_id);
    cursor = json_string(c);
  }
  free(rows);
  rs->json = json_pack("{s:o, s:o, s:o}", "jobs", jobs, "next_cursor", cursor, "users",
                       user_counts_json(q.owner_id));
  rs->status = rs->json ? 200 : 500;
}

/* ---- one job ------------------------------------------------------- */

void api_job_get(const api_request *rq, int64_t id, api_response *rs) {
  answer_job(rq->caller, rs, 200, id);
}

/* 0 if the caller may cancel or purge (verb) job id: 404 if they cannot
** even read it, 403 for a job shared with them that is not theirs. */
static int may_change(const user_info *caller, int64_t id, const char *verb, api_response *rs) {
  job_row row;
  int found = readable_job(caller, id, 0, &row);
  if (found < 0) api_error(rs, 500, "internal_error", NULL, "cannot read job %lld", (long long)id);
  if (found == 0) api_error(rs, 404, "not_found", NULL, "no job %lld", (long long)id);
  if (found != 1) return -1;
  int ok = auth_can_change(caller, row.owner_id);
  job_row_free(&row);
  if (!ok)
    api_error(rs, 403, "forbidden", NULL, "job %lld is shared with you, not yours to %s",
              (long long)id, verb);
  return ok ? 0 : -1;
}

static void job_cancel(const api_request *rq, int64_t id, api_response *rs) {
  if (may_change(rq->caller, id, "cancel", rs) < 0) return;
  /* A run that ended with its outcome unstored (outcomes.h) is recorded
  ** first: the cancel then meets the job as it really is. */
  cancel_outcome outcome;
  if (outcomes_settle(id) < 0 || store_cancel(id, &outcome) < 0) {
    if (disk_health_refuse(rs, "cancel") == 0)
      api_error(rs, 500, "internal_error", NULL, "cannot cancel job %lld", (long long)id);
    return;
  }
  /* Running in the store but on no worker: nothing would ever see the
  ** flag, so the cancel takes effect here. */
  if (outcome == CANCEL_REQUESTED && !workers_cancel(id)) {
    if (store_finish_cancelled(id) < 0) {
      if (disk_health_refuse(rs, "cancel") == 0)
        api_error(rs, 500, "internal_error", NULL, "cannot cancel job %lld", (long long)id);
      return;
    }
    outcome = CANCEL_DONE;
  }
  if (outcome == CANCEL_NOT_FOUND) {
    api_error(rs, 404, "not_found", NULL, "no job %lld", (long long)id);
    return;
  }
  if (outcome == CANCEL_CONFLICT) {
    job_row row;
    int have = store_get_job(id, 0, &row) == 1;
    api_error(rs, 409, "conflict", NULL,
              "job %lld is %s; only queued or running jobs can be cancelled",
              (long long)id, have ? job_state_name(row.state) : "finished");
    if (have) job_row_free(&row);
    return;
  }
  log_info(id, "%s by %s", outcome == CANCEL_DONE ? "cancelled while queued" : "cancel requested",
           rq->caller->name);
  answer_job(rq->caller, rs, 200, id);
}

static void job_purge(const api_request *rq, int64_t id, api_response *rs) {
  if (may_change(rq->caller, id, "purge", rs) < 0) return;
  purge_outcome out;
  int64_t reused_by;
  if (purge_job(api_cfg()->data_dir, id, PURGE_DELETE, &out, &reused_by) < 0) {
    api_error(rs, 500, "internal_error", NULL, "cannot purge job %lld", (long long)id);
    return;
  }
  if (out == PURGE_NOT_FOUND) {
    api_error(rs, 404, "not_found", NULL, "no job %lld", (long long)id);
  } else if (out == PURGE_NOT_FINISHED) {
    api_error(rs, 409, "conflict", NULL,
              "job %lld has not finished; cancel it first (DELETE without purge), then purge it",
              (long long)id);
  } else if (out == PURGE_REUSED) {
    api_error(rs, 409, "conflict", NULL,
              "the result of job %lld is also a later job's (reuse); it is kept until "
              "the jobs that reuse it are purged", (long long)id);
  } else {
    log_info(id, "purged by %s", rq->caller->name);
    rs->json = json_pack("{s:I, s:b}", "id", (json_int_t)id, "purged", 1);
    rs->status = rs->json ? 200 : 500;
    if (!rs->json) api_error(rs, 500, "internal_error", NULL, "out of memory");
  }
}

/* DELETE /v1/jobs/{id}: cancels; with purge=true purges a finished job. */
void api_job_delete(const api_request *rq, int64_t id, api_response *rs) {
  int purge = 0;
  for (size_t i = 0; i < rq->nargs; i++) {
    const char *k = rq->args[i].key, *v = rq->args[i].value ? rq->args[i].value : "";
    if (strcmp(k, "purge") == 0 && (strcmp(v, "true") == 0 || strcmp(v, "false") == 0)) {
      purge = v[0] == 't';
    } else {
      api_error(rs, 422, "validation_failed", k,
                strcmp(k, "purge") == 0 ? "purge: must be true or false, got \"%.32s\""
                                        : "%.64s: unknown query parameter; known: purge",
                strcmp(k, "purge") == 0 ? v : k);
      return;
    }
  }
  if (purge) job_purge(rq, id, rs);
  else job_cancel(rq, id, rs);
}

/* Reads the row of a job with a result: succeeded, or cancelled with the
** partial result its kind kept (a sweep's finished angles); answers 404/409
** otherwise. */
static int succeeded_job(const user_info *caller, int64_t id, job_row *row,
                         api_response *rs) {
  int found = readable_job(caller, id, 0, row);
  if (found < 0) {
    api_error(rs, 500, "internal_error", NULL, "cannot read job %lld", (long long)id);
    return -1;
  }
  if (found == 0) {
    api_error(rs, 404, "not_found", NULL, "no job %lld", (long long)id);
    return -1;
  }
  if (row->purged_at_ms > 0) {
    api_error(rs, 410, "gone", NULL,
              "the result of job %lld was purged (retain_days); the job's row is kept",
              (long long)id);
    job_row_free(row);
    return -1;
  }
  int has_result = row->result_dir &&
                   (row->state == JOB_SUCCEEDED || row->state == JOB_CANCELLED);
  if (!has_result) {
    api_error(rs, 409, "conflict", NULL,
              "job %lld is %s; results exist only for succeeded jobs (and cancelled "
              "sweeps that kept finished angles)",
              (long long)id, job_state_name(row->state));
    job_row_free(row);
    return -1;
  }
  return 0;
}

static void result_path(const job_row *row, const char *name, char *out, size_t n) {
  snprintf(out, n, "%s/%s/%s", api_cfg()->data_dir, row->result_dir, name);
}

void api_job_result(const api_request *rq, int64_t id, api_response *rs) {
  job_row row;
  if (succeeded_job(rq->caller, id, &row, rs) < 0) return;
  char path[2048];
  result_path(&row, RESULT_JSON_NAME, path, sizeof path);
  int64_t computed_by = row.reused_from > 0 ? row.reused_from : id;
  job_row_free(&row);
  json_error_t jerr;
  json_t *result = json_load_file(path, 0, &jerr);
  if (!json_is_object(result)) {
    json_decref(result);
    log_error(id, "result file %s unreadable: %s", path, jerr.text);
    api_error(rs, 500, "io_error", NULL, "the stored result of job %lld cannot be read",
              (long long)id);
    return;
  }
  int ok = 1;
  cr_json_set(result, "job_id", json_integer(id), &ok);
  /* A packing the job prepared is a packing of the store (reusable by id). */
  store_packing pk;
  if (store_packing_of_job(computed_by, &pk) == 1) {
    char idtext[PACKING_ID_MAX];
    store_packing_id_text(pk.id, idtext);
    cr_json_set(result, "packing_id", json_string(idtext), &ok);
  }
  if (!ok) {
    json_decref(result);
    api_error(rs, 500, "internal_error", NULL, "out of memory");
    return;
  }
  rs->json = result;
  rs->status = 200;
}

void api_job_result_h5(const api_request *rq, int64_t id, api_response *rs) {
  job_row row;
  if (succeeded_job(rq->caller, id, &row, rs) < 0) return;
  char path[2048];
  result_path(&row, RESULT_H5_NAME, path, sizeof path);
  snprintf(rs->sha256, sizeof rs->sha256, "%s", row.result_sha256);
  job_row_free(&row);
  int fd = open(path, O_RDONLY | O_CLOEXEC);
  struct stat st;
  if (fd < 0 || fstat(fd, &st) < 0) {
    log_error(id, "result file %s: %s", path, strerror(errno));
    if (fd >= 0) close(fd);
    rs->sha256[0] = '\0';
    api_error(rs, 500, "io_error", NULL, "the stored HDF5 file of job %lld cannot be read",
              (long long)id);
    return;
  }
  rs->fd = fd;
  rs->fd_size = (uint64_t)st.st_size;
  rs->content_type = "application/x-hdf5";
  snprintf(rs->disposition, sizeof rs->disposition, "attachment; filename=\"job-%lld.h5\"",
           (long long)id);
  rs->status = 200;
}
