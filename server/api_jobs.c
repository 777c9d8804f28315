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
#include "api_files.h"
#include "canon.h"
#include "disk_health.h"
#include "job_json.h"
#include "http_errors.h"
#include "json_build.h"
#include "kinds.h"
#include "log.h"
#include "outcomes.h"
#include "job_runner.h"
#include "spec_reader.h"
#include "spec_resolve.h"
#include "store.h"
#include "purge.h"
#include "quota.h"
#include "submission.h"
#include "suggest.h"
#include "timeutil.h"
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

/* A queued job's place in the queue, for its JSON; -1 on a store error. */
static int add_queue_position(job_row *row) {
  row->queue_position = 0;
  return row->state == JOB_QUEUED ? store_queue_position(row->id, &row->queue_position) : 0;
}

static void answer_job(const user_info *caller, api_response *rs, int status, int64_t id) {
  job_row row;
  int found = readable_job(caller, id, 1, &row);
  if (found == 1 && add_queue_position(&row) < 0) {
    job_row_free(&row);
    found = -1;
  }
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

/* ---- submission ---------------------------------------------------- */

#define SUBMIT_ARRAY_MAX 100

/* One spec of a submission: what is validated, then what is stored. */
typedef struct pending_job {
  submission sub;
  int valid;
  char *spec_text, *params_text;
  store_dep after[SUBMISSION_AFTER_MAX];
} pending_job;

/* An error of element index (-1: a single spec) as the API's 422: in an
** array the field and message start with "[index]". */
static void answer_spec_error(api_response *rs, long index, const cr_error *err) {
  if (index < 0) {
    api_error_from_cr(rs, err);
    return;
  }
  cr_error e;
  cr_error_clear(&e);
  char field[CR_PATH_MAX];
  snprintf(field, sizeof field, "[%ld]%s%s", index, err->field[0] ? "." : "", err->field);
  cr_error_set(&e, err->code, NULL, "[%ld]%s%s", index, err->field[0] ? "." : ": ", err->message);
  snprintf(e.field, sizeof e.field, "%s", field);
  api_error_from_cr(rs, &e);
}

/* Element index (of n; -1 and 1 for a single spec) validated into p; 0, or
** -1 with rs answered. */
static int validate_one(const api_request *rq, const json_t *spec, long index, size_t n,
                        pending_job *p, api_response *rs) {
  cr_spec_opts opts = {.allow_paths = 0};
  cr_error err;
  cr_error_clear(&err);
  json_t *resolved = json_is_object(spec) ? spec_resolve_refs(spec, api_cfg()->data_dir, &err)
                                          : json_incref((json_t *)spec);
  int invalid = !resolved || submission_validate(resolved, 1, &opts, &p->sub, &err) < 0;
  json_decref(resolved);
  p->valid = !invalid; /* submit() frees what was validated, refused or not */
  for (size_t k = 0; !invalid && k < p->sub.n_after; k++) {
    const submission_dep *d = &p->sub.after[k];
    char f[CR_PATH_MAX];
    snprintf(f, sizeof f, "after[%zu].array_index", k);
    if (d->id == 0 && index < 0)
      invalid = cr_error_set(&err, CR_EINVAL, f, "only in an array submission; name a job by its id");
    else if (d->id == 0 && d->index >= n)
      invalid = cr_error_set(&err, CR_EINVAL, f, "must be < %zu (the array's length), got %zu", n,
                             d->index);
    else if (d->id == 0 && d->index == (size_t)index)
      invalid = cr_error_set(&err, CR_EINVAL, f, "names this job itself: a dependency cycle");
    p->after[k] = (store_dep){d->id, d->index};
  }
  if (invalid) {
    answer_spec_error(rs, index, &err);
    return -1;
  }
  /* Priority orders a user's own jobs; above the default class only an
  ** admin may put one (fair share would be moot otherwise). */
  if (p->sub.priority > 0 && !rq->caller->admin) {
    char field[32];
    snprintf(field, sizeof field, index < 0 ? "priority" : "[%ld].priority", index);
    api_error(rs, 403, "forbidden", field, "%s: only admins submit above 0, got %d", field,
              p->sub.priority);
    return -1;
  }
  return 0;
}

/* Depth-first search for a cycle through array_index entries; 1 found,
** with the path ("[0] -> [2] -> [0]") in path. */
static int find_cycle(const pending_job *jobs, size_t n, size_t at, unsigned char *mark,
                      size_t *stack, size_t depth, char *path, size_t pathn) {
  mark[at] = 1;
  stack[depth] = at;
  for (size_t k = 0; k < jobs[at].sub.n_after; k++) {
    const submission_dep *d = &jobs[at].sub.after[k];
    if (d->id != 0) continue;
    if (mark[d->index] == 1) {
      size_t used = 0, from = 0;
      while (stack[from] != d->index) from++;
      for (size_t i = from; i <= depth && used < pathn; i++)
        used += (size_t)snprintf(path + used, pathn - used, "[%zu] -> ", stack[i]);
      if (used < pathn) snprintf(path + used, pathn - used, "[%zu]", d->index);
      return 1;
    }
    if (mark[d->index] == 0 &&
        find_cycle(jobs, n, d->index, mark, stack, depth + 1, path, pathn))
      return 1;
  }
  mark[at] = 2;
  return 0;
}

/* 0, or -1 with a 422 naming the cycle. */
static int check_cycles(const pending_job *jobs, size_t n, api_response *rs) {
  unsigned char mark[SUBMIT_ARRAY_MAX] = {0};
  size_t stack[SUBMIT_ARRAY_MAX];
  char path[512];
  for (size_t i = 0; i < n; i++)
    if (mark[i] == 0 && find_cycle(jobs, n, i, mark, stack, 0, path, sizeof path)) {
      char field[32];
      snprintf(field, sizeof field, "[%zu].after", i);
      api_error(rs, 422, "validation_failed", field,
                "%s: a dependency cycle: %s (each waits for the next)", field, path);
      return -1;
    }
  return 0;
}

/* The store's refusal of a dependency as a 422 naming the entry. */
static void answer_dep_refusal(api_response *rs, long index, const store_batch_refusal *why) {
  char field[64];
  if (index < 0) snprintf(field, sizeof field, "after[%zu]", why->dep);
  else snprintf(field, sizeof field, "[%ld].after[%zu]", index, why->dep);
  if (!why->state[0])
    api_error(rs, 422, "validation_failed", field, "%s: no job %lld (or not yours to read)",
              field, (long long)why->after_id);
  else
    api_error(rs, 422, "validation_failed", field,
              "%s: job %lld %s; a job after it would never start", field,
              (long long)why->after_id,
              strcmp(why->state, "failed") ? "was cancelled" : "failed");
}

/* The batch's store records, on the heap (see store_all). */
typedef struct batch_rows {
  store_new_job nj[SUBMIT_ARRAY_MAX];
  int64_t ids[SUBMIT_ARRAY_MAX];
  int reused[SUBMIT_ARRAY_MAX];
  job_row rows[SUBMIT_ARRAY_MAX];
} batch_rows;

/* The 201 for jobs just stored: the job, or {"jobs": [...]} for an array;
** 0, or -1 with rs answered 500.  Frees the rows. */
static int answer_stored(const api_request *rq, const store_new_job *nj, const int64_t *ids,
                         const int *reused, job_row *rows, size_t n, int array,
                         api_response *rs) {
  const user_info *caller = rq->caller;
  json_t *answers = json_array();
  int ok = answers != NULL, any_queued = 0;
  for (size_t i = 0; i < n; i++) {
    log_info(ids[i], "accepted kind=%s priority=%d user=%s%s", nj[i].kind, nj[i].priority,
             caller->name, reused[i] ? " (reused)" : "");
    any_queued |= !reused[i];
    /* The answer is the row as committed (queued), even if a worker has
    ** already picked it up; its queue position is as of now. */
    if (add_queue_position(&rows[i]) < 0) rows[i].queue_position = 0;
    if (ok) cr_json_append(answers, job_to_json(&rows[i], 1), &ok);
    job_row_free(&rows[i]);
  }
  if (any_queued) workers_notify();
  answers = cr_json_done(answers, ok);
  if (!answers) {
    api_error(rs, 500, "internal_error", NULL, "out of memory");
    return -1;
  }
  rs->json = array ? json_pack("{s:o}", "jobs", answers) : json_incref(json_array_get(answers, 0));
  if (!array) json_decref(answers);
  rs->status = rs->json ? 201 : 500;
  if (!rs->json) api_error(rs, 500, "internal_error", NULL, "out of memory");
  snprintf(rs->location, sizeof rs->location, "/v1/jobs/%lld", (long long)ids[0]);
  return 0;
}

/* Stores every pending job in one transaction; 0 with rs answered 201, or
** -1 with rs answered. */
static int store_all(const api_request *rq, pending_job *jobs, size_t n, int array,
                     api_response *rs) {
  store_quota quota;
  store_refusal refusal;
  if (quota_for(rq->caller, &quota, rs) < 0) return -1;
  /* On the heap: 100 rows are too much for an HTTP thread's stack. */
  batch_rows *b = calloc(1, sizeof *b);
  if (!b) {
    api_error(rs, 500, "internal_error", NULL, "out of memory");
    return -1;
  }
  store_new_job *nj = b->nj;
  int64_t *ids = b->ids;
  int *reused = b->reused;
  job_row *rows = b->rows;
  const user_info *caller = rq->caller;
  for (size_t i = 0; i < n; i++) {
    const submission *sub = &jobs[i].sub;
    if (!jobs[i].spec_text || !jobs[i].params_text) {
      api_error(rs, 500, "internal_error", NULL, "out of memory");
      free(b);
      return -1;
    }
    nj[i] = (store_new_job){sub->kind->name, sub->name, sub->priority, jobs[i].spec_text,
                            jobs[i].params_text, sub->spec_hash, caller->id, sub->shared,
                            caller->admin, rq->request_id, &quota, &refusal, sub->reuse,
                            jobs[i].after, sub->n_after};
  }
  store_batch_refusal why;
  int rc = store_insert_batch(nj, n, ids, reused, rows, &why);
  int answered = rc == 0 ? answer_stored(rq, nj, ids, reused, rows, n, array, rs) : -1;
  free(b);
  if (rc == 0) return answered;
  if (rc == 2) {
    log_info(0, "refused %zu job(s) of %s: over %s = %lld", n, caller->name,
             quota_name(refusal.which), (long long)refusal.limit);
    quota_refuse(rs, &refusal);
    return -1;
  }
  if (rc == 3) {
    answer_dep_refusal(rs, array ? (long)why.job : -1, &why);
    return -1;
  }
  api_error(rs, 500, "internal_error", NULL, "could not store the job");
  return -1;
}

/* Validates each spec (all of them, before anything is stored), then
** stores them together. */
static void submit(const api_request *rq, const json_t *body, api_response *rs) {
  int array = json_is_array(body);
  size_t n = array ? json_array_size(body) : 1;
  if (array && (n == 0 || n > SUBMIT_ARRAY_MAX)) {
    api_error(rs, 422, "validation_failed", NULL,
              "an array submission holds 1 to %d specs, got %zu", SUBMIT_ARRAY_MAX, n);
    return;
  }
  pending_job *jobs = calloc(n, sizeof *jobs);
  if (!jobs) {
    api_error(rs, 500, "internal_error", NULL, "out of memory");
    return;
  }
  int ok = 1;
  for (size_t i = 0; ok && i < n; i++) {
    const json_t *spec = array ? json_array_get(body, i) : body;
    ok = validate_one(rq, spec, array ? (long)i : -1, n, &jobs[i], rs) == 0;
    if (ok) {
      jobs[i].spec_text = canon_dump(spec, 0, NULL);
      /* Params are stored in jansson's own form, which keeps reals real
      ** ("1.0"), so that the worker hands run() exactly the types
      ** validate() produced; the canonical form serves only the hash. */
      jobs[i].params_text = json_dumps(jobs[i].sub.params, JSON_COMPACT | JSON_SORT_KEYS |
                                                               JSON_REAL_PRECISION(17));
    }
  }
  if (ok && array) ok = check_cycles(jobs, n, rs) == 0;
  if (ok) store_all(rq, jobs, n, array, rs);
  for (size_t i = 0; i < n; i++) {
    if (jobs[i].valid) submission_free(&jobs[i].sub);
    free(jobs[i].spec_text);
    free(jobs[i].params_text);
  }
  free(jobs);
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
  json_t *body = parse_body(rq, rs);
  if (!body) return;
  submit(rq, body, rs);
  json_decref(body);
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
    } else if (strcmp(k, "name") == 0) {
      if (!*v || strlen(v) > 4 * SUBMISSION_NAME_MAX_CHARS) {
        api_error(rs, 422, "validation_failed", "name",
                  "name: must be a non-empty prefix of at most %d characters",
                  SUBMISSION_NAME_MAX_CHARS);
        return -1;
      }
      q->name_prefix = v;
    } else if (strcmp(k, "created_after") == 0 || strcmp(k, "created_before") == 0) {
      int64_t *bound = k[8] == 'a' ? &q->created_after_ms : &q->created_before_ms;
      if (time_parse_rfc3339(v, bound) < 0) {
        api_error(rs, 422, "validation_failed", k,
                  "%s: must be a UTC time as 2026-01-31T12:00:00Z (fraction optional), got \"%.64s\"",
                  k, v);
        return -1;
      }
    } else {
      static const char *const known[] = {"state", "kind", "limit", "cursor", "owner", "name",
                                          "created_after", "created_before", NULL};
      char hint[96];
      api_error(rs, 422, "validation_failed", k,
                "%.64s: unknown query parameter%s; known: state, kind, name, created_after, "
                "created_before, limit, cursor, owner",
                k, cr_suggest_text(hint, sizeof hint, k, known));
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

int api_job_with_result(const user_info *caller, int64_t id, job_row *row,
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

void api_job_result_path(const job_row *row, const char *name, char *out, size_t n) {
  snprintf(out, n, "%s/%s/%s", api_cfg()->data_dir, row->result_dir, name);
}

/* Opens a stored result file for a file body; answers 500 if it cannot. */
static int open_result(int64_t id, const char *path, const char *what, api_response *rs,
                       struct stat *st) {
  int fd = open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0 || fstat(fd, st) < 0) {
    log_error(id, "result file %s: %s", path, strerror(errno));
    if (fd >= 0) close(fd);
    api_error(rs, 500, "io_error", NULL, "the stored %s of job %lld cannot be read", what,
              (long long)id);
    return -1;
  }
  return fd;
}

/* The members the answer adds to the stored object: ',"job_id":N' and the
** packing the job prepared, if any (a packing of the store, reusable by id),
** then the closing brace; no comma when the stored object is empty. */
static char *result_suffix(int64_t id, int64_t computed_by, int empty, size_t *len) {
  json_t *extra = json_pack("{s:I}", "job_id", (json_int_t)id);
  int ok = extra != NULL;
  store_packing pk;
  if (ok && store_packing_of_job(computed_by, &pk) == 1) {
    char idtext[PACKING_ID_MAX];
    store_packing_id_text(pk.id, idtext);
    cr_json_set(extra, "packing_id", json_string(idtext), &ok);
  }
  size_t n = 0;
  char *text = ok ? canon_dump(extra, 0, &n) : NULL; /* {"job_id":N,...} */
  json_decref(extra);
  char *out = text ? malloc(n + 2) : NULL;
  if (out) {
    size_t w = 0;
    if (!empty) out[w++] = ',';
    memcpy(out + w, text + 1, n - 1);
    w += n - 1;
    out[w++] = '\n';
    *len = w;
  }
  free(text);
  return out;
}

/* GET /v1/jobs/{id}/result: the stored result.json (one canonical object,
** "{...}\n", written by job_runner.c) streamed from disk with job_id (and
** packing_id) spliced in before its closing brace, so that no request
** builds the result in memory, however large it is. */
void api_job_result(const api_request *rq, int64_t id, api_response *rs) {
  job_row row;
  if (api_job_with_result(rq->caller, id, &row, rs) < 0) return;
  char path[2048];
  api_job_result_path(&row, RESULT_JSON_NAME, path, sizeof path);
  int64_t computed_by = row.reused_from > 0 ? row.reused_from : id;
  job_row_free(&row);
  struct stat st;
  int fd = open_result(id, path, "result", rs, &st);
  if (fd < 0) return;
  char head = 0, tail[3] = {0};
  int whole = st.st_size >= 3 && pread(fd, &head, 1, 0) == 1 &&
              pread(fd, tail, 3, st.st_size - 3) == 3 && head == '{' &&
              tail[1] == '}' && tail[2] == '\n';
  size_t suffix_len = 0;
  char *suffix = whole ? result_suffix(id, computed_by, tail[0] == '{', &suffix_len) : NULL;
  if (!suffix) {
    close(fd);
    log_error(id, "result file %s is not one JSON object and a newline", path);
    api_error(rs, 500, "io_error", NULL, "the stored result of job %lld cannot be read",
              (long long)id);
    return;
  }
  rs->fd = fd;
  rs->fd_size = (uint64_t)st.st_size - 2; /* without "}\n" */
  rs->suffix = suffix;
  rs->suffix_len = suffix_len;
  rs->content_type = "application/json";
  rs->status = 200;
}

json_t *api_job_result_json(const api_request *rq, int64_t id, int64_t max_bytes,
                            api_response *rs) {
  job_row row;
  if (api_job_with_result(rq->caller, id, &row, rs) < 0) return NULL;
  char path[2048];
  api_job_result_path(&row, RESULT_JSON_NAME, path, sizeof path);
  job_row_free(&row);
  struct stat st;
  int fd = open_result(id, path, "result", rs, &st);
  if (fd < 0) return NULL;
  if (st.st_size > max_bytes) {
    close(fd);
    api_error(rs, 409, "conflict", NULL,
              "the result of job %lld is %lld bytes, over the %lld this answer reads; "
              "download it from /v1/jobs/%lld/result",
              (long long)id, (long long)st.st_size, (long long)max_bytes, (long long)id);
    return NULL;
  }
  json_error_t jerr;
  json_t *result = json_loadfd(fd, 0, &jerr);
  close(fd);
  if (!json_is_object(result)) {
    json_decref(result);
    log_error(id, "result file %s unreadable: %s", path, jerr.text);
    api_error(rs, 500, "io_error", NULL, "the stored result of job %lld cannot be read",
              (long long)id);
    return NULL;
  }
  return result;
}

void api_job_result_h5(const api_request *rq, int64_t id, api_response *rs) {
  job_row row;
  if (api_job_with_result(rq->caller, id, &row, rs) < 0) return;
  char path[2048], sha[65], name[48], what[48];
  api_job_result_path(&row, RESULT_H5_NAME, path, sizeof path);
  snprintf(sha, sizeof sha, "%s", row.result_sha256);
  job_row_free(&row);
  snprintf(name, sizeof name, "job-%lld.h5", (long long)id);
  snprintf(what, sizeof what, "the HDF5 result of job %lld", (long long)id);
  api_file_answer(rq, path, "application/x-hdf5", name, sha, what, rs);
}
