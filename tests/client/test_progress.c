/*
** test_progress: progress-bar rendering (exact lines at several widths, the
** width bound that keeps a redraw from wrapping, control bytes from a server
** message), sweep sub-bars, the in-place redraw's escape sequences, plain
** lines, the client-side ETA, and the poll backoff.
*/
#include <math.h>

#include "check.h"
#include "progress.h"
#include "wait.h"

static ctl_bar bar(const char *label, double f, double eta, const char *msg) {
  ctl_bar b;
  memset(&b, 0, sizeof b);
  snprintf(b.label, sizeof b.label, "%s", label);
  b.fraction = f;
  b.eta_s = eta;
  snprintf(b.message, sizeof b.message, "%s", msg);
  return b;
}

static void test_line(void) {
  char s[512];
  ctl_bar b = bar("job 12", 0.25, 200, "t = 5e6 yr");
  ctl_progress_line(s, sizeof s, 80, &b);
  /* 80 columns: 79 used at most; the bar gets 79 - 7 (head) - 19 (numbers)
  ** - 12 (message) - 2 (brackets) = 39 cells, floor(0.25 * 39) = 9 filled */
  CHECK_STR(s, "job 12 [#########------------------------------]   25.0%  eta 3m20s  t = 5e6 yr");
  CHECK_INT(strlen(s), 79);
  b = bar("job 12", 1.0, 0, "");
  ctl_progress_line(s, sizeof s, 80, &b);
  CHECK_STR(s, "job 12 [########################################]  100.0%  eta 0s");
  b = bar("job 7", 0.5, -1, "");
  ctl_progress_line(s, sizeof s, 40, &b);
  /* 39 - 6 - 16 - 2 = 15 cells, floor(7.5) = 7 filled */
  CHECK_STR(s, "job 7 [#######--------]   50.0%  eta --");
  CHECK(strlen(s) <= 39);
  /* too narrow for a bar: the numbers stay, nothing passes width-1 */
  b = bar("job 7", 0.5, 65, "a long message that cannot fit");
  ctl_progress_line(s, sizeof s, 30, &b);
  CHECK_STR(s, "job 7  50.0%  eta 1m05s  a lo");
  CHECK_INT(strlen(s), 29);
  /* fractions outside [0,1] and NaN are clamped */
  b = bar("", NAN, -1, "");
  ctl_progress_line(s, sizeof s, 80, &b);
  CHECK_HAS(s, "    0.0%  eta --");
  b = bar("", 1.7, -1, "");
  ctl_progress_line(s, sizeof s, 80, &b);
  CHECK_HAS(s, "100.0%");
  for (int w = 20; w <= 200; w += 7) {
    b = bar("job 123456", 0.333, 12345, "some progress message of moderate length");
    ctl_progress_line(s, sizeof s, w, &b);
    CHECK((int)strlen(s) <= w - 1);
  }
}

static void test_job_bar(void) {
  json_error_t jerr;
  json_t *job = json_loads("{\"id\": 5, \"progress\": {\"fraction\": 0.5, \"message\": \"a\\nb\\u001b[2Jc\", \"eta_s\": null}}", 0, &jerr);
  ctl_bar b;
  ctl_progress_job_bar(job, 42, &b);
  CHECK_STR(b.label, "job 5");
  CHECK(b.fraction == 0.5);
  CHECK(b.eta_s == 42); /* the server gave none: the fallback */
  CHECK_STR(b.message, "a b [2Jc"); /* no newline, no escape byte */
  json_decref(job);
}

static void test_sub_bars(const char *data_dir) {
  char path[1024];
  json_error_t jerr;
  snprintf(path, sizeof path, "%s/job_sweep_running.json", data_dir);
  json_t *job = json_load_file(path, 0, &jerr);
  CHECK(job != NULL);
  ctl_bar bars[4];
  size_t n = ctl_progress_sub_bars(job, bars, 4);
  CHECK_INT(n, 2);
  CHECK_STR(bars[0].label, "  theta 20.00");
  CHECK(bars[0].fraction == 1.0);
  CHECK_STR(bars[0].message, "succeeded");
  CHECK_STR(bars[1].label, "  theta 26.00 pert 1e-05");
  CHECK(bars[1].eta_s == 90);
  CHECK_STR(bars[1].message, "t = 1.25 s of 5");
  CHECK_INT(ctl_progress_sub_bars(job, bars, 1), 1);
  json_decref(job);
  json_t *plain = json_pack("{s:{s:f}}", "progress", "fraction", 0.5);
  CHECK_INT(ctl_progress_sub_bars(plain, bars, 4), 0);
  json_decref(plain);
}

static void test_live(void) {
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  ctl_live live = {.out = f, .width = 40};
  ctl_bar b[3] = {bar("job 1", 0, -1, ""), bar("a", 0.5, -1, ""), bar("b", 1, 0, "")};
  ctl_live_draw(&live, b, 1);
  fflush(f);
  CHECK_STR(buf, "\rjob 1 [---------------]    0.0%  eta --\033[K");
  size_t mark = len;
  ctl_live_draw(&live, b, 3); /* grows: no cursor-up yet, two new lines */
  fflush(f);
  CHECK_STR(buf + mark, "\rjob 1 [---------------]    0.0%  eta --\033[K\n"
                        "\ra [#########----------]   50.0%  eta --\033[K\n"
                        "\rb [###################]  100.0%  eta 0s\033[K");
  mark = len;
  ctl_live_draw(&live, b, 1); /* shrinks: back up 2 lines, blank the rest */
  fflush(f);
  CHECK_STR(buf + mark, "\033[2A\rjob 1 [---------------]    0.0%  eta --\033[K\n\r\033[K\n\r\033[K");
  CHECK_INT(live.lines, 3);
  mark = len;
  ctl_live_end(&live);
  fflush(f);
  CHECK_STR(buf + mark, "\n");
  fclose(f);
  free(buf);
}

static void test_plain(void) {
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  ctl_plain p = {.out = f, .last_percent = -1};
  ctl_bar b = bar("job 3", 0, -1, "");
  ctl_plain_update(&p, 3, "queued", &b, NULL);
  ctl_plain_update(&p, 3, "queued", &b, NULL); /* no change: nothing */
  b = bar("job 3", 0.421, 200, "t = 1e6 yr");
  ctl_plain_update(&p, 3, "running", &b, NULL);
  b.fraction = 0.425; /* same whole percent: nothing */
  ctl_plain_update(&p, 3, "running", &b, NULL);
  b.fraction = 0.43;
  ctl_plain_update(&p, 3, "running", &b, NULL);
  ctl_plain_update(&p, 3, "succeeded", &b, NULL);
  fflush(f);
  CHECK_STR(buf, "job 3: queued\n"
                 "job 3: running 42% eta 3m20s t = 1e6 yr\n"
                 "job 3: running 43% eta 3m20s t = 1e6 yr\n"
                 "job 3: succeeded\n");
  fclose(f);
  free(buf);
}

/* A running sweep's plain line lists its angles as the bars do; a new
** line comes when an angle's state changes, not for its percent alone. */
static void test_plain_sweep(const char *data_dir) {
  char path[1024], *buf = NULL;
  size_t len = 0;
  json_error_t jerr;
  snprintf(path, sizeof path, "%s/job_sweep_running.json", data_dir);
  json_t *job = json_load_file(path, 0, &jerr);
  CHECK(job != NULL);
  if (!job) return;
  json_t *angles = json_object_get(json_object_get(job, "progress"), "angles");
  FILE *f = open_memstream(&buf, &len);
  ctl_plain p = {.out = f, .last_percent = -1};
  ctl_bar b;
  ctl_progress_job_bar(job, -1, &b);
  ctl_plain_update(&p, 21, "running", &b, angles);
  json_object_set_new(json_array_get(angles, 1), "fraction", json_real(0.5));
  ctl_plain_update(&p, 21, "running", &b, angles); /* the angle's percent alone: nothing */
  json_object_set_new(json_array_get(angles, 1), "state", json_string("done"));
  ctl_plain_update(&p, 21, "running", &b, angles);
  fflush(f);
  CHECK_STR(buf, "job 21: running 50% eta 2h01m 2 of 4 angles | theta 20.00 succeeded, "
                 "theta 26.00 pert 1e-05 25%\n"
                 "job 21: running 50% eta 2h01m 2 of 4 angles | theta 20.00 succeeded, "
                 "theta 26.00 pert 1e-05 done\n");
  fclose(f);
  free(buf);
  /* many angles: the first CTL_PLAIN_ANGLES, then a count */
  json_t *many = json_array();
  for (int i = 0; i < CTL_PLAIN_ANGLES + 3; i++)
    json_array_append_new(many, json_pack("{s:f, s:s}", "theta_deg", 10.0 + i, "state",
                                          i < 14 ? "done" : "queued"));
  char text[1024], states[512];
  CHECK_INT(ctl_progress_angle_segments(many, text, sizeof text, states, sizeof states),
            CTL_PLAIN_ANGLES + 3);
  CHECK_HAS(text, "theta 21.00 done, 3 more (14 done in all)");
  CHECK(strncmp(text, "theta 10.00 done, theta 11.00 done", 34) == 0);
  json_decref(many);
  CHECK_INT(ctl_progress_angle_segments(NULL, text, sizeof text, states, sizeof states), 0);
  CHECK_STR(text, "");
  json_decref(job);
}

static void test_eta_and_backoff(void) {
  ctl_eta e = {0};
  CHECK(ctl_eta_update(&e, 100.0, 0.1) < 0); /* first sample: unknown */
  CHECK(ctl_eta_update(&e, 100.0, 0.1) < 0); /* no time passed */
  /* 0.2 of the work in 10 s: 0.7 left takes 35 s */
  CHECK(fabs(ctl_eta_update(&e, 110.0, 0.3) - 35.0) < 1e-9);
  CHECK(ctl_eta_update(&e, 111.0, 0.05) < 0); /* went backwards: restart */
  CHECK(fabs(ctl_eta_update(&e, 121.0, 0.55) - 9.0) < 1e-9);

  double t = CTL_POLL_MIN_S;
  t = ctl_backoff_next(t, 0, 1.0);
  CHECK(fabs(t - 0.3) < 1e-12);
  for (int i = 0; i < 20; i++) t = ctl_backoff_next(t, 0, 1.0);
  CHECK(t == 1.0);
  CHECK(ctl_backoff_next(t, 1, 1.0) == CTL_POLL_MIN_S);
  CHECK(ctl_backoff_next(0, 0, 5.0) == CTL_POLL_MIN_S);
  CHECK_INT(ctl_exit_for_state("succeeded"), 0);
  CHECK_INT(ctl_exit_for_state("failed"), 1);
  CHECK_INT(ctl_exit_for_state("cancelled"), 3);
  CHECK_INT(ctl_exit_for_state("running"), -1);
  CHECK_INT(ctl_exit_for_state("queued"), -1);
}

int main(int argc, char **argv) {
  test_line();
  test_job_bar();
  test_sub_bars(argc > 1 ? argv[1] : "data");
  test_live();
  test_plain();
  test_plain_sweep(argc > 1 ? argv[1] : "data");
  test_eta_and_backoff();
  return check_report("test_progress");
}
