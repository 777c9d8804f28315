/*
** commands: creepctl's subcommands (see commands.h).
*/
#include "commands.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "exit_codes.h"
#include "format.h"
#include "wait.h"

#define MAX_SPEC_BYTES (64u << 20)

static const char *str_or(const json_t *obj, const char *key, const char *dflt) {
  const char *s = json_string_value(json_object_get(obj, key));
  return s ? s : dflt;
}

/* Reads all of f; NULL on error or beyond MAX_SPEC_BYTES. */
static char *slurp(FILE *f, size_t *len) {
  size_t cap = 8192, n = 0;
  char *buf = malloc(cap);
  while (buf) {
    if (n + 4096 + 1 > cap) {
      if (cap >= MAX_SPEC_BYTES) { free(buf); return NULL; }
      char *p = realloc(buf, cap * 2);
      if (!p) { free(buf); return NULL; }
      buf = p;
      cap *= 2;
    }
    size_t got = fread(buf + n, 1, cap - n - 1, f);
    n += got;
    if (got == 0) break;
  }
  if (!buf || ferror(f)) { free(buf); return NULL; }
  buf[n] = '\0';
  *len = n;
  return buf;
}

/* The spec file as JSON: one spec (an object) or several (an array of
** objects), checked here so that a typo is reported with its line and column
** rather than as a bare 400. */
static int read_spec(ctl_ctx *ctx, json_t **doc) {
  const char *path = ctx->args->file;
  int use_stdin = !strcmp(path, "-");
  FILE *f = use_stdin ? stdin : fopen(path, "rb");
  *doc = NULL;
  if (!f) {
    fprintf(ctx->client.err, "creepctl: cannot open %s: %s\n", path, strerror(errno));
    return CTL_EXIT_LOCAL;
  }
  size_t len = 0;
  char *body = slurp(f, &len);
  if (!use_stdin) fclose(f);
  if (!body) {
    fprintf(ctx->client.err, "creepctl: cannot read %s (or larger than %u MiB)\n", path, MAX_SPEC_BYTES >> 20);
    return CTL_EXIT_LOCAL;
  }
  json_error_t jerr;
  *doc = json_loadb(body, len, JSON_REJECT_DUPLICATES, &jerr);
  free(body);
  int ok = json_is_object(*doc) || (json_is_array(*doc) && json_array_size(*doc) > 0);
  for (size_t i = 0; ok && json_is_array(*doc) && i < json_array_size(*doc); i++)
    ok = json_is_object(json_array_get(*doc, i));
  if (!*doc)
    fprintf(ctx->client.err, "creepctl: %s:%d:%d: not valid JSON: %s\n", path, jerr.line, jerr.column, jerr.text);
  else if (!ok)
    fprintf(ctx->client.err, "creepctl: %s: a job spec must be a JSON object, or a non-empty array of them\n", path);
  if (!ok) { json_decref(*doc); *doc = NULL; return CTL_EXIT_LOCAL; }
  return CTL_EXIT_OK;
}

/* --name and --priority replace the spec's own (each spec's, in an array). */
static int apply_overrides(const ctl_args *a, json_t *spec) {
  int ok = 1;
  if (a->name) ok &= json_object_set_new(spec, "name", json_string(a->name)) == 0;
  if (a->has_priority) ok &= json_object_set_new(spec, "priority", json_integer(a->priority)) == 0;
  return ok ? 0 : -1;
}

static void print_submitted(ctl_ctx *ctx, const json_t *job, FILE *out) {
  long long id = json_integer_value(json_object_get(job, "id"));
  if (ctx->args->quiet) {
    fprintf(ctx->out, "%lld\n", id);
    fflush(ctx->out);
    return;
  }
  fprintf(out, "submitted job %lld (%s, %s)\n", id,
          str_or(job, "kind", "?"),
          str_or(job, "state", "?"));
  const json_t *reused = json_object_get(job, "reused_from");
  if (json_is_integer(reused))
    fprintf(out, "answered from job %lld (identical spec)\n", (long long)json_integer_value(reused));
  fflush(out);
}

static int wait_for(ctl_ctx *ctx, long long id, FILE *out) {
  ctl_wait_opts opts = {.out = out, .live = isatty(fileno(out)), .interrupted = ctx->interrupted};
  return ctl_wait_job(&ctx->client, id, &opts, NULL);
}

/* The jobs the server answered with: one job, or {"jobs": [...]} for an
** array; each must name its id. */
static int submitted_jobs(ctl_ctx *ctx, json_t *answer, json_t **jobs) {
  *jobs = json_is_array(json_object_get(answer, "jobs")) ? json_incref(json_object_get(answer, "jobs"))
                                                         : json_pack("[O]", answer);
  size_t i;
  json_t *job;
  json_array_foreach(*jobs, i, job)
    if (json_integer_value(json_object_get(job, "id")) <= 0) {
      fprintf(ctx->client.err, "creepctl: the server's answer names no job id\n");
      json_decref(*jobs);
      *jobs = NULL;
      return CTL_EXIT_LOCAL;
    }
  return *jobs ? CTL_EXIT_OK : CTL_EXIT_LOCAL;
}

/* Waits for each job in turn; the exit status is the first job's that did
** not succeed (or success). */
static int wait_all(ctl_ctx *ctx, const json_t *jobs, FILE *out) {
  int worst = CTL_EXIT_OK;
  size_t i;
  const json_t *job;
  json_array_foreach(jobs, i, job) {
    int code = wait_for(ctx, json_integer_value(json_object_get(job, "id")), out);
    if (code == CTL_EXIT_INTERRUPTED || code == CTL_EXIT_CONNECT) return code;
    if (worst == CTL_EXIT_OK) worst = code;
  }
  return worst;
}

int ctl_cmd_submit(ctl_ctx *ctx) {
  json_t *doc = NULL;
  int code = read_spec(ctx, &doc);
  if (code) return code;
  int ok = 1;
  if (json_is_array(doc)) {
    size_t i;
    json_t *spec;
    json_array_foreach(doc, i, spec) ok &= apply_overrides(ctx->args, spec) == 0;
  } else {
    ok = apply_overrides(ctx->args, doc) == 0;
  }
  char *body = ok ? json_dumps(doc, JSON_COMPACT | JSON_REAL_PRECISION(17)) : NULL;
  json_decref(doc);
  if (!body) {
    fprintf(ctx->client.err, "creepctl: out of memory\n");
    return CTL_EXIT_LOCAL;
  }
  json_t *answer = NULL, *jobs = NULL;
  code = ctl_api_call(&ctx->client, "POST", "/v1/jobs", body, strlen(body), &answer, NULL, 0);
  free(body);
  if (!code) code = submitted_jobs(ctx, answer, &jobs);
  json_decref(answer);
  if (code) return code;
  /* with -q, stdout carries only the ids, so progress goes to stderr */
  FILE *progress_out = ctx->args->quiet ? ctx->client.err : ctx->out;
  size_t i;
  json_t *job;
  json_array_foreach(jobs, i, job) print_submitted(ctx, job, progress_out);
  code = ctx->args->wait ? wait_all(ctx, jobs, progress_out) : CTL_EXIT_OK;
  json_decref(jobs);
  return code;
}

static void print_raw(FILE *out, const char *raw) {
  size_t n = strlen(raw);
  fputs(raw, out);
  if (n == 0 || raw[n - 1] != '\n') fputc('\n', out);
}

int ctl_cmd_list(ctl_ctx *ctx) {
  const ctl_args *a = ctx->args;
  char path[1024];
  ctl_list_filter f = {a->state, a->kind, a->name, a->created_after, a->created_before,
                       a->limit, a->cursor};
  ctl_api_list_path(path, sizeof path, &f);
  json_t *page = NULL;
  char *raw = NULL;
  int code = ctl_api_call(&ctx->client, "GET", path, NULL, 0, &page, &raw, 0);
  if (code) return code;
  if (a->json) print_raw(ctx->out, raw);
  else ctl_format_job_table(ctx->out, page);
  const char *next = json_string_value(json_object_get(page, "next_cursor"));
  if (next && !a->json) fprintf(ctx->client.err, "more jobs: creepctl list --cursor %s\n", next);
  json_decref(page);
  free(raw);
  return CTL_EXIT_OK;
}

int ctl_cmd_status(ctl_ctx *ctx) {
  json_t *job = NULL;
  char *raw = NULL;
  int code = ctl_api_get_job(&ctx->client, ctx->args->id, &job, &raw, 0);
  if (code) return code;
  if (ctx->args->json) print_raw(ctx->out, raw);
  else ctl_format_job(ctx->out, job);
  json_decref(job);
  free(raw);
  return CTL_EXIT_OK;
}

int ctl_cmd_wait(ctl_ctx *ctx) { return wait_for(ctx, ctx->args->id, ctx->out); }

/* DELETE /v1/jobs/ID with query ("" or "?purge=true"); the answer in *out. */
static int delete_job(ctl_ctx *ctx, const char *query, json_t **out) {
  char path[80];
  snprintf(path, sizeof path, "/v1/jobs/%lld%s", ctx->args->id, query);
  *out = NULL;
  return ctl_api_call(&ctx->client, "DELETE", path, NULL, 0, out, NULL, 0);
}

int ctl_cmd_cancel(ctl_ctx *ctx) {
  json_t *job = NULL;
  int code = delete_job(ctx, "", &job);
  if (code) return code;
  const char *state = json_string_value(json_object_get(job, "state"));
  if (state && !strcmp(state, "cancelled"))
    fprintf(ctx->out, "job %lld: cancelled\n", ctx->args->id);
  else
    fprintf(ctx->out, "job %lld: cancel requested (%s; it stops at its next safe point)\n",
            ctx->args->id, state ? state : "?");
  json_decref(job);
  return CTL_EXIT_OK;
}

int ctl_cmd_purge(ctl_ctx *ctx) {
  json_t *answer = NULL;
  int code = delete_job(ctx, "?purge=true", &answer);
  if (code) return code;
  fprintf(ctx->out, "job %lld: purged (its result and rows are gone)\n", ctx->args->id);
  json_decref(answer);
  return CTL_EXIT_OK;
}

/* The result's kind: its own "kind", else the job's. */
static char *result_kind(ctl_ctx *ctx, const json_t *result) {
  const char *kind = json_string_value(json_object_get(result, "kind"));
  if (kind) return strdup(kind);
  json_t *job = NULL;
  if (ctl_api_get_job(&ctx->client, ctx->args->id, &job, NULL, 0) != CTL_EXIT_OK) return NULL;
  kind = json_string_value(json_object_get(job, "kind"));
  char *copy = kind ? strdup(kind) : NULL;
  json_decref(job);
  return copy;
}

int ctl_cmd_result(ctl_ctx *ctx) {
  char path[64];
  snprintf(path, sizeof path, "/v1/jobs/%lld/result", ctx->args->id);
  json_t *result = NULL;
  char *raw = NULL;
  int code = ctl_api_call(&ctx->client, "GET", path, NULL, 0, &result, &raw, 0);
  if (code) return code;
  if (ctx->args->json) {
    print_raw(ctx->out, raw);
  } else {
    char *kind = result_kind(ctx, result);
    fprintf(ctx->out, "job %lld: ", ctx->args->id);
    ctl_format_result(ctx->out, kind, result);
    free(kind);
  }
  json_decref(result);
  free(raw);
  return CTL_EXIT_OK;
}

int ctl_cmd_health(ctl_ctx *ctx) {
  json_t *health = NULL;
  char *raw = NULL;
  int code = ctl_api_call(&ctx->client, "GET", "/v1/health", NULL, 0, &health, &raw, 0);
  if (code) return code;
  if (ctx->args->json) print_raw(ctx->out, raw);
  else fprintf(ctx->out, "creepd at %s: %s\n",
               ctl_http_socket(ctx->client.http)[0] ? ctl_http_socket(ctx->client.http)
                                                    : ctl_http_base(ctx->client.http),
               str_or(health, "status", "ok"));
  json_decref(health);
  free(raw);
  return CTL_EXIT_OK;
}

int ctl_run_command(ctl_ctx *ctx) {
  switch (ctx->args->command) {
  case CTL_CMD_SUBMIT: return ctl_cmd_submit(ctx);
  case CTL_CMD_LIST: return ctl_cmd_list(ctx);
  case CTL_CMD_STATUS: return ctl_cmd_status(ctx);
  case CTL_CMD_WAIT: return ctl_cmd_wait(ctx);
  case CTL_CMD_CANCEL: return ctl_cmd_cancel(ctx);
  case CTL_CMD_PURGE: return ctl_cmd_purge(ctx);
  case CTL_CMD_RESULT: return ctl_cmd_result(ctx);
  case CTL_CMD_FETCH: return ctl_cmd_fetch(ctx);
  case CTL_CMD_HEALTH: return ctl_cmd_health(ctx);
  case CTL_CMD_USER: return ctl_cmd_user(ctx);
  case CTL_CMD_NONE: break;
  }
  return CTL_EXIT_USAGE;
}
