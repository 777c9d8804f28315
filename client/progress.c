/*
** progress: bars, in-place redraw and plain progress lines (see progress.h).
*/
#include "progress.h"

#include <math.h>
#include <string.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include "format.h"

#define BAR_MIN 10
#define BAR_MAX 40

/* Copies s, replacing control bytes (a server message may hold newlines or
** escapes that would break the redraw) and stopping at n-1 bytes. */
static void copy_printable(char *dst, size_t n, const char *s) {
  size_t i = 0;
  for (; s && *s && i + 1 < n; s++, i++)
    dst[i] = ((unsigned char)*s < 0x20 || *s == 0x7f) ? ' ' : *s;
  dst[i] = '\0';
}

static double clamp01(double f) {
  if (!(f >= 0)) return 0;
  return f > 1 ? 1 : f;
}

void ctl_progress_line(char *buf, size_t n, int width, const ctl_bar *bar) {
  char head[64], tail[64], eta[24];
  int limit = width - 1;
  double f = clamp01(bar->fraction);
  ctl_format_duration(eta, sizeof eta, bar->eta_s);
  snprintf(head, sizeof head, "%s%s", bar->label, bar->label[0] ? " " : "");
  snprintf(tail, sizeof tail, "  %5.1f%%  eta %s", 100.0 * f, eta);
  int msg_len = (int)strlen(bar->message);
  int msg_space = msg_len ? msg_len + 2 : 0;
  int avail = limit - (int)strlen(head) - (int)strlen(tail);
  int bar_w = avail - 2 - msg_space;
  bar_w = bar_w > BAR_MAX ? BAR_MAX : bar_w < BAR_MIN ? BAR_MIN : bar_w;
  char cells[BAR_MAX + 3] = "";
  if (avail >= BAR_MIN + 2) {
    int filled = (int)floor(f * bar_w + 1e-9);
    cells[0] = '[';
    for (int i = 0; i < bar_w; i++) cells[1 + i] = i < filled ? '#' : '-';
    cells[1 + bar_w] = ']';
    cells[2 + bar_w] = '\0';
  } else {
    /* too narrow for a bar: keep the numbers */
    memmove(tail, tail + 2, strlen(tail + 2) + 1);
  }
  char line[512];
  int w = snprintf(line, sizeof line, "%s%s%s%s%s", head, cells, tail, msg_len ? "  " : "", bar->message);
  if (limit < 0) limit = 0;
  if (w > limit) line[limit < (int)sizeof line ? limit : (int)sizeof line - 1] = '\0';
  snprintf(buf, n, "%s", line);
}

static double number_or(const json_t *v, double dflt) {
  return json_is_number(v) ? json_number_value(v) : dflt;
}

void ctl_progress_job_bar(const json_t *job, double eta_fallback_s, ctl_bar *bar) {
  const json_t *p = json_object_get(job, "progress");
  memset(bar, 0, sizeof *bar);
  snprintf(bar->label, sizeof bar->label, "job %lld",
           (long long)json_integer_value(json_object_get(job, "id")));
  bar->fraction = clamp01(number_or(json_object_get(p, "fraction"), 0));
  bar->eta_s = number_or(json_object_get(p, "eta_s"), eta_fallback_s);
  copy_printable(bar->message, sizeof bar->message, json_string_value(json_object_get(p, "message")));
}

static void angle_label(char *buf, size_t n, const json_t *a) {
  const json_t *pert = json_object_get(a, "perturbation_m");
  if (json_is_number(pert) && json_number_value(pert) != 0)
    snprintf(buf, n, "  theta %5.2f pert %.2g", number_or(json_object_get(a, "theta_deg"), NAN),
             json_number_value(pert));
  else
    snprintf(buf, n, "  theta %5.2f", number_or(json_object_get(a, "theta_deg"), NAN));
}

size_t ctl_progress_sub_bars(const json_t *job, ctl_bar *bars, size_t max) {
  const json_t *angles = json_object_get(json_object_get(job, "progress"), "angles");
  size_t i, n = 0;
  const json_t *a;
  json_array_foreach(angles, i, a) {
    if (n >= max) break;
    ctl_bar *b = &bars[n++];
    memset(b, 0, sizeof *b);
    angle_label(b->label, sizeof b->label, a);
    b->fraction = clamp01(number_or(json_object_get(a, "fraction"), 0));
    b->eta_s = number_or(json_object_get(a, "eta_s"), -1);
    const char *msg = json_string_value(json_object_get(a, "message"));
    copy_printable(b->message, sizeof b->message, msg ? msg : json_string_value(json_object_get(a, "state")));
  }
  return n;
}

double ctl_eta_update(ctl_eta *e, double now_s, double fraction) {
  if (!e->have || fraction < e->f0) {
    e->have = 1;
    e->t0_s = now_s;
    e->f0 = fraction;
    return -1;
  }
  double df = fraction - e->f0, dt = now_s - e->t0_s;
  if (df <= 1e-6 || dt <= 0) return -1;
  return (1.0 - fraction) * dt / df;
}

/* The block never shrinks (a frame with fewer bars blanks the rest), and the
** cursor rests on its last line between frames. */
void ctl_live_draw(ctl_live *live, const ctl_bar *bars, size_t n) {
  char line[512];
  int height = (int)n > live->lines ? (int)n : live->lines;
  if (live->lines > 1) fprintf(live->out, "\033[%dA", live->lines - 1);
  for (int i = 0; i < height; i++) {
    if (i < (int)n) ctl_progress_line(line, sizeof line, live->width, &bars[i]);
    else line[0] = '\0';
    fprintf(live->out, "\r%s\033[K%s", line, i + 1 < height ? "\n" : "");
  }
  live->lines = height;
  fflush(live->out);
}

void ctl_live_end(ctl_live *live) {
  if (live->lines > 0) fputc('\n', live->out);
  live->lines = 0;
  fflush(live->out);
}

static int whole_percent(double fraction) {
  return (int)floor(100.0 * clamp01(fraction) + 1e-9);
}

/* Appends to buf (of n bytes, holding len) what fits of s. */
static size_t append(char *buf, size_t n, size_t len, const char *s) {
  int w = snprintf(buf + len, n - len, "%s", s);
  return w < 0 ? len : len + (size_t)w < n ? len + (size_t)w : n - 1;
}

size_t ctl_progress_angle_segments(const json_t *angles, char *text, size_t n, char *states,
                                   size_t m) {
  size_t i, len = 0, slen = 0, shown = 0, done = 0;
  const json_t *a;
  text[0] = states[0] = '\0';
  json_array_foreach(angles, i, a) {
    const char *state = json_string_value(json_object_get(a, "state"));
    if (!state) state = "running"; /* as its bar: a fraction and no state */
    done += !strcmp(state, "done");
    slen = append(states, m, slen, state);
    slen = append(states, m, slen, ",");
    if (shown == CTL_PLAIN_ANGLES) continue;
    char label[48], seg[96];
    angle_label(label, sizeof label, a);
    const char *l = label;
    while (*l == ' ') l++;
    if (!strcmp(state, "running"))
      snprintf(seg, sizeof seg, "%s%s %d%%", shown ? ", " : "", l,
               whole_percent(number_or(json_object_get(a, "fraction"), 0)));
    else
      snprintf(seg, sizeof seg, "%s%s %s", shown ? ", " : "", l, state);
    len = append(text, n, len, seg);
    shown++;
  }
  size_t count = json_array_size(angles);
  if (count > shown) {
    char more[64];
    snprintf(more, sizeof more, ", %zu more (%zu done in all)", count - shown, done);
    append(text, n, len, more);
  }
  return count;
}

void ctl_plain_update(ctl_plain *p, long long id, const char *state, const ctl_bar *bar,
                      const json_t *angles) {
  int percent = whole_percent(bar->fraction);
  char segments[640], states[sizeof p->last_angles];
  ctl_progress_angle_segments(angles, segments, sizeof segments, states, sizeof states);
  if (!strcmp(state, p->last_state) && percent == p->last_percent &&
      !strcmp(states, p->last_angles))
    return;
  snprintf(p->last_state, sizeof p->last_state, "%s", state);
  snprintf(p->last_angles, sizeof p->last_angles, "%s", states);
  p->last_percent = percent;
  char eta[24];
  ctl_format_duration(eta, sizeof eta, bar->eta_s);
  if (!strcmp(state, "running"))
    fprintf(p->out, "job %lld: running %d%% eta %s%s%s%s%s\n", id, percent, eta,
            bar->message[0] ? " " : "", bar->message, segments[0] ? " | " : "", segments);
  else
    fprintf(p->out, "job %lld: %s\n", id, state);
  fflush(p->out);
}

int ctl_terminal_width(FILE *f) {
  struct winsize ws;
  if (ioctl(fileno(f), TIOCGWINSZ, &ws) == 0 && ws.ws_col >= 20) return ws.ws_col;
  return 80;
}
