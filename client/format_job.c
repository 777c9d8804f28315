/*
** format_job: how creepctl prints jobs, job tables and server errors (see
** format.h).
*/
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "format.h"
#include "result_format.h"

void ctl_format_duration(char *buf, size_t n, double s) {
  if (!(s >= 0) || s > 1e9) { snprintf(buf, n, "--"); return; }
  long long t = (long long)llround(s);
  if (t < 60) snprintf(buf, n, "%llds", t);
  else if (t < 3600) snprintf(buf, n, "%lldm%02llds", t / 60, t % 60);
  else if (t < 86400) snprintf(buf, n, "%lldh%02lldm", t / 3600, (t % 3600) / 60);
  else snprintf(buf, n, "%lldd%02lldh", t / 86400, (t % 86400) / 3600);
}

void ctl_format_time(char *buf, size_t n, const json_t *v) {
  if (json_is_string(v)) { snprintf(buf, n, "%s", json_string_value(v)); return; }
  if (!json_is_number(v)) { snprintf(buf, n, "-"); return; }
  time_t t = (time_t)json_number_value(v);
  struct tm tm;
  if (!gmtime_r(&t, &tm) || strftime(buf, n, "%Y-%m-%dT%H:%M:%SZ", &tm) == 0)
    snprintf(buf, n, "%.0f", json_number_value(v));
}

/* The kinds' summaries print numbers the same way (result_format.h). */
void ctl_format_number(char *buf, size_t n, const json_t *v) { cr_format_number(buf, n, v); }

static const char *str_or(const json_t *obj, const char *key, const char *dflt) {
  const char *s = json_string_value(json_object_get(obj, key));
  return s ? s : dflt;
}

/* "42.0% (eta 3m20s) message" for a running job, what a queued one waits
** for; "" otherwise. */
static void progress_text(char *buf, size_t n, const json_t *job) {
  const json_t *p = json_object_get(job, "progress");
  const char *state = str_or(job, "state", "");
  buf[0] = '\0';
  const char *msg = str_or(p, "message", "");
  /* A queued job's message says what it waits for ("waiting for job 6"). */
  if (!strcmp(state, "queued") && *msg && strcmp(msg, "queued") != 0) {
    snprintf(buf, n, "%s", msg);
    return;
  }
  if (strcmp(state, "running") != 0 || !json_is_object(p)) return;
  const json_t *f = json_object_get(p, "fraction");
  const json_t *eta = json_object_get(p, "eta_s");
  char eta_txt[32] = "";
  if (json_is_number(eta)) {
    char d[24];
    ctl_format_duration(d, sizeof d, json_number_value(eta));
    snprintf(eta_txt, sizeof eta_txt, " (eta %s)", d);
  }
  snprintf(buf, n, "%.1f%%%s%s%s", json_is_number(f) ? 100.0 * json_number_value(f) : 0.0,
           eta_txt, *msg ? " " : "", msg);
}

void ctl_format_job_line(FILE *out, const json_t *job) {
  char prog[512];
  progress_text(prog, sizeof prog, job);
  fprintf(out, "job %lld %s: %s%s%s\n", (long long)json_integer_value(json_object_get(job, "id")),
          str_or(job, "kind", "?"), str_or(job, "state", "?"), *prog ? " " : "", prog);
}

void ctl_format_job_error(FILE *out, const json_t *error) {
  if (!json_is_object(error)) return;
  fprintf(out, "%s: %s\n", str_or(error, "code", "error"), str_or(error, "message", "(no message)"));
  const char *field = str_or(error, "field", NULL);
  if (field && *field) fprintf(out, "field: %s\n", field);
}

static void row(FILE *out, const char *label, const char *value) {
  fprintf(out, "  %-12s %s\n", label, value);
}

static void row_time(FILE *out, const char *label, const json_t *job, const char *key) {
  char t[64];
  ctl_format_time(t, sizeof t, json_object_get(job, key));
  row(out, label, t);
}

/* "job 3, job 5" from the job's after[], when it names any. */
static void after_row(FILE *out, const json_t *job) {
  const json_t *after = json_object_get(job, "after");
  char buf[512];
  size_t used = 0, i;
  const json_t *id;
  buf[0] = '\0';
  json_array_foreach(after, i, id) {
    int w = snprintf(buf + used, sizeof buf - used, "%sjob %lld", i ? ", " : "",
                     (long long)json_integer_value(id));
    if (w < 0 || (size_t)w >= sizeof buf - used) break;
    used += (size_t)w;
  }
  if (used) row(out, "after", buf);
}

void ctl_format_job(FILE *out, const json_t *job) {
  char buf[512];
  const char *name = str_or(job, "name", NULL);
  fprintf(out, "job %lld: %s%s%s%s\n", (long long)json_integer_value(json_object_get(job, "id")),
          str_or(job, "kind", "?"), name && *name ? " \"" : "", name && *name ? name : "",
          name && *name ? "\"" : "");
  progress_text(buf, sizeof buf, job);
  char state[600];
  snprintf(state, sizeof state, "%s%s%s", str_or(job, "state", "?"), *buf ? ", " : "", buf);
  row(out, "state", state);
  const json_t *pos = json_object_get(job, "queue_position");
  if (json_is_integer(pos)) {
    long long ahead = (long long)json_integer_value(pos) - 1;
    snprintf(buf, sizeof buf, "position %lld (%lld job%s ahead)", ahead + 1, ahead, ahead == 1 ? "" : "s");
    row(out, "queue", buf);
  }
  after_row(out, job);
  ctl_format_number(buf, sizeof buf, json_object_get(job, "priority"));
  row(out, "priority", buf);
  row_time(out, "created", job, "created_at");
  row_time(out, "started", job, "started_at");
  row_time(out, "finished", job, "finished_at");
  row(out, "spec hash", str_or(job, "spec_hash", "-"));
  const json_t *reused = json_object_get(job, "reused_from");
  if (json_is_integer(reused)) {
    snprintf(buf, sizeof buf, "job %lld (identical spec)", (long long)json_integer_value(reused));
    row(out, "reused from", buf);
  }
  const json_t *error = json_object_get(job, "error");
  if (json_is_object(error)) {
    snprintf(buf, sizeof buf, "%s: %s", str_or(error, "code", "error"), str_or(error, "message", ""));
    row(out, "error", buf);
    const char *field = str_or(error, "field", NULL);
    if (field && *field) row(out, "field", field);
  }
  const json_t *links = json_object_get(job, "links");
  if (!strcmp(str_or(job, "state", ""), "succeeded") && json_is_object(links)) {
    row(out, "result", str_or(links, "result", "-"));
    row(out, "result.h5", str_or(links, "result_h5", "-"));
  }
}

static void table_row(FILE *out, const json_t *job) {
  char created[64], pct[16] = "";
  ctl_format_time(created, sizeof created, json_object_get(job, "created_at"));
  const char *state = str_or(job, "state", "?");
  const json_t *f = json_object_get(json_object_get(job, "progress"), "fraction");
  if (!strcmp(state, "running") && json_is_number(f))
    snprintf(pct, sizeof pct, "%.1f%%", 100.0 * json_number_value(f));
  else if (!strcmp(state, "succeeded"))
    snprintf(pct, sizeof pct, "100%%");
  fprintf(out, "%8lld  %-10s %-12s %8s  %-24s  %s\n",
          (long long)json_integer_value(json_object_get(job, "id")), state,
          str_or(job, "kind", "?"), pct, created, str_or(job, "name", ""));
}

/* The page's per-user counts ("users": the caller's, or everyone's for an
** admin), one line each after the table. */
static void user_counts(FILE *out, const json_t *page) {
  const json_t *users = json_object_get(page, "users");
  size_t i;
  const json_t *u;
  json_array_foreach(users, i, u)
    fprintf(out, "user %s: %lld running, %lld queued\n", str_or(u, "user", "?"),
            (long long)json_integer_value(json_object_get(u, "running")),
            (long long)json_integer_value(json_object_get(u, "queued")));
}

void ctl_format_job_table(FILE *out, const json_t *page) {
  const json_t *jobs = json_object_get(page, "jobs");
  size_t i;
  const json_t *job;
  if (!json_is_array(jobs) || json_array_size(jobs) == 0) {
    fprintf(out, "no jobs\n");
  } else {
    fprintf(out, "%8s  %-10s %-12s %8s  %-24s  %s\n", "ID", "STATE", "KIND", "PROGRESS", "CREATED", "NAME");
    json_array_foreach(jobs, i, job) table_row(out, job);
  }
  user_counts(out, page);
}

void ctl_format_http_error(FILE *out, long status, const char *body, size_t len) {
  json_error_t jerr;
  json_t *doc = body && len ? json_loadb(body, len, 0, &jerr) : NULL;
  const json_t *e = json_object_get(doc, "error");
  if (json_is_object(e)) {
    fprintf(out, "creepctl: server answered %ld %s: %s\n", status, str_or(e, "code", "error"),
            str_or(e, "message", "(no message)"));
    const char *field = str_or(e, "field", NULL);
    if (field && *field) fprintf(out, "creepctl: field: %s\n", field);
  } else {
    int shown = len > 200 ? 200 : (int)len;
    fprintf(out, "creepctl: server answered %ld%s%.*s\n", status, shown ? ": " : "", shown, body ? body : "");
  }
  json_decref(doc);
}

void ctl_format_json(FILE *out, const json_t *value) {
  char *s = json_dumps(value, JSON_INDENT(2) | JSON_REAL_PRECISION(15) | JSON_ENCODE_ANY);
  if (s) fprintf(out, "%s\n", s);
  free(s);
}
