/*
** wait: following a job to its end (see wait.h).
*/
#include "wait.h"

#include <errno.h>
#include <math.h>
#include <string.h>
#include <time.h>

#include "exit_codes.h"
#include "format.h"
#include "progress.h"

double ctl_backoff_next(double current_s, int state_changed, double max_s) {
  if (state_changed || !(current_s >= CTL_POLL_MIN_S)) return CTL_POLL_MIN_S;
  double next = current_s * 1.5;
  return next > max_s ? max_s : next;
}

int ctl_exit_for_state(const char *state) {
  if (!state) return -1;
  if (!strcmp(state, "succeeded")) return CTL_EXIT_OK;
  if (!strcmp(state, "failed")) return CTL_EXIT_FAILED;
  if (!strcmp(state, "cancelled")) return CTL_EXIT_CANCELLED;
  return -1;
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Sleeps, returning early on SIGINT. */
static void pause_s(double s, volatile sig_atomic_t *interrupted) {
  struct timespec ts = {(time_t)s, (long)((s - floor(s)) * 1e9)};
  while (nanosleep(&ts, &ts) != 0 && errno == EINTR)
    if (interrupted && *interrupted) return;
}

typedef struct {
  const ctl_wait_opts *opts;
  ctl_live live;
  ctl_plain plain;
  ctl_eta eta;
  char last_state[16];
  int contacted; /* the daemon has answered at least once */
} watcher;

/* "queued, position 3 in the queue" from queue_position, or what a queued
** job waits for ("queued, waiting for job 6"); else the state. */
static void state_text(char *buf, size_t n, const char *state, const json_t *job) {
  const json_t *pos = json_object_get(job, "queue_position");
  const char *msg = json_string_value(json_object_get(json_object_get(job, "progress"), "message"));
  if (!strcmp(state, "queued") && json_is_integer(pos))
    snprintf(buf, n, "queued, position %lld in the queue", (long long)json_integer_value(pos));
  else if (!strcmp(state, "queued") && msg && *msg && strcmp(msg, "queued") != 0)
    snprintf(buf, n, "queued, %.70s", msg);
  else
    snprintf(buf, n, "%s", state);
}

/* Draws the job; returns whether its state changed since the last poll.  A
** final state is left to finish(), which prints it once. */
static int show(watcher *w, const json_t *job, long long id) {
  const char *state = json_string_value(json_object_get(job, "state"));
  const json_t *p = json_object_get(job, "progress");
  double f = json_number_value(json_object_get(p, "fraction"));
  ctl_bar bars[1 + CTL_MAX_SUB_BARS];
  double eta = ctl_eta_update(&w->eta, now_s(), f);
  ctl_progress_job_bar(job, eta, &bars[0]);
  int final = ctl_exit_for_state(state) >= 0;
  if (state && !strcmp(state, "succeeded")) { bars[0].fraction = 1; bars[0].eta_s = 0; }
  int changed = strcmp(state ? state : "", w->last_state) != 0;
  snprintf(w->last_state, sizeof w->last_state, "%s", state ? state : "");
  char shown[96];
  state_text(shown, sizeof shown, state ? state : "?", job);
  if (w->opts->live) {
    size_t n = ctl_progress_sub_bars(job, bars + 1, CTL_MAX_SUB_BARS);
    if (state && strcmp(state, "running") && strcmp(state, "succeeded"))
      snprintf(bars[0].message, sizeof bars[0].message, "%s", shown);
    ctl_live_draw(&w->live, bars, 1 + n);
  } else if (!final) {
    ctl_plain_update(&w->plain, id, shown, &bars[0], json_object_get(p, "angles"));
  }
  return changed;
}

static int finish(watcher *w, const json_t *job, int code) {
  if (w->opts->live) ctl_live_end(&w->live);
  ctl_format_job_line(w->opts->out, job);
  if (code == CTL_EXIT_FAILED) ctl_format_job_error(w->opts->out, json_object_get(job, "error"));
  return code;
}

/* One poll: 0 with *job set, or an exit status.  A daemon that answered
** before and then went away is retried quietly within the budget; one that
** never answered is an error at once. */
static int poll_job(ctl_client *c, long long id, watcher *w, double *down_since, json_t **job) {
  int code = ctl_api_get_job(c, id, job, NULL, w->contacted);
  if (code != CTL_EXIT_CONNECT) {
    *down_since = -1;
    w->contacted = 1;
    return code;
  }
  if (!w->contacted) return code;
  double t = now_s();
  if (*down_since < 0) {
    *down_since = t;
    if (w->opts->live) ctl_live_end(&w->live);
    fprintf(c->err, "creepctl: lost the daemon at %s; retrying for %.0f s\n",
            ctl_http_base(c->http), CTL_RECONNECT_BUDGET_S);
  }
  if (t - *down_since > CTL_RECONNECT_BUDGET_S) {
    ctl_api_get_job(c, id, job, NULL, 0); /* prints the connection error */
    json_decref(*job);
    *job = NULL;
    return CTL_EXIT_CONNECT;
  }
  return -1; /* retry */
}

int ctl_wait_job(ctl_client *c, long long id, const ctl_wait_opts *opts, json_t **final_job) {
  watcher w = {.opts = opts};
  w.live.out = opts->out;
  w.live.width = ctl_terminal_width(opts->out);
  w.plain.out = opts->out;
  w.plain.last_percent = -1;
  double interval = CTL_POLL_MIN_S, down_since = -1;
  double max_s = opts->live ? CTL_POLL_MAX_TTY_S : CTL_POLL_MAX_PLAIN_S;
  if (final_job) *final_job = NULL;
  for (;;) {
    if (opts->interrupted && *opts->interrupted) {
      if (opts->live) ctl_live_end(&w.live);
      fprintf(c->err, "creepctl: stopped waiting; job %lld goes on (creepctl cancel %lld stops it)\n", id, id);
      return CTL_EXIT_INTERRUPTED;
    }
    json_t *job = NULL;
    int code = poll_job(c, id, &w, &down_since, &job);
    if (code > 0) return code;
    if (code == 0) {
      int changed = show(&w, job, id);
      int final = ctl_exit_for_state(json_string_value(json_object_get(job, "state")));
      if (final >= 0) {
        finish(&w, job, final);
        if (final_job) *final_job = job; else json_decref(job);
        return final;
      }
      json_decref(job);
      interval = ctl_backoff_next(interval, changed, max_s);
    } else {
      interval = ctl_backoff_next(interval, 0, max_s);
    }
    pause_s(interval, opts->interrupted);
  }
}
