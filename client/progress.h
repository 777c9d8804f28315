/*
** progress: drawing a running job's progress.
**
** On a terminal a block of bars is redrawn in place (one for the job, one per
** sub-task such as a DEM sweep's angles); elsewhere (logs, pipes, CI) a plain
** line, with the angles' states after the job's, is printed each time the
** state, the whole percent or an angle's state changes.  Line
** rendering is pure and bounded by the terminal width so that a redraw never
** wraps.
*/
#ifndef CTL_PROGRESS_H
#define CTL_PROGRESS_H

#include <jansson.h>
#include <stdio.h>

#define CTL_MAX_SUB_BARS 64

typedef struct ctl_bar {
  char label[48];
  double fraction; /* 0..1, clamped */
  double eta_s;    /* < 0 or NaN: unknown */
  char message[160];
} ctl_bar;

/* One line of at most width-1 columns, no newline:
**   "LABEL [########--------]  42.0%  eta 3m20s  MESSAGE"
** The bar shrinks, then the message, then the bar goes, as width drops. */
void ctl_progress_line(char *buf, size_t n, int width, const ctl_bar *bar);

/* The job's own bar; eta_fallback_s is used when the server sends no eta. */
void ctl_progress_job_bar(const json_t *job, double eta_fallback_s, ctl_bar *bar);

/* Sub-task bars from progress.angles[] ({theta_deg, perturbation_m?,
** fraction, eta_s?, state?, message?}: a DEM sweep's angles).  Returns how
** many were filled (0 for jobs without sub-tasks). */
size_t ctl_progress_sub_bars(const json_t *job, ctl_bar *bars, size_t max);

/* A client-side ETA from the fraction's rate since the first observation,
** for servers or kinds that do not estimate one. */
typedef struct ctl_eta {
  int have;
  double t0_s, f0;
} ctl_eta;
double ctl_eta_update(ctl_eta *e, double now_s, double fraction);

/* In-place redraw on a terminal. */
typedef struct ctl_live {
  FILE *out;
  int width;
  int lines; /* lines drawn by the previous frame */
} ctl_live;
void ctl_live_draw(ctl_live *live, const ctl_bar *bars, size_t n);
/* Leaves the last frame on screen and moves below it. */
void ctl_live_end(ctl_live *live);

/* A sweep's angles (progress.angles[]) in one plain line, the same angles
** and numbers as the terminal's bars: "theta 10.00 done, theta 35.00 45%"
** (a running angle's whole percent, else its state), the first
** CTL_PLAIN_ANGLES of them and then how many more; into states (m bytes)
** the angles' states alone ("done,running,"), which change less often.
** Returns the number of angles (0: "" in both). */
#define CTL_PLAIN_ANGLES 12
size_t ctl_progress_angle_segments(const json_t *angles, char *text, size_t n, char *states,
                                   size_t m);

/* Plain lines: printed when the state, the integer percent or an angle's
** state changes; a running sweep's line ends with its angles:
**   "job 4: running 42% eta 3m20s MESSAGE | theta 10.00 done, theta 35.00 45%" */
typedef struct ctl_plain {
  FILE *out;
  char last_state[96]; /* the state as shown ("queued, position 2 in the queue") */
  char last_angles[512]; /* the angles' states at the last line */
  int last_percent;
} ctl_plain;
void ctl_plain_update(ctl_plain *p, long long id, const char *state, const ctl_bar *bar,
                      const json_t *angles);

/* The terminal's width in columns (80 if unknown). */
int ctl_terminal_width(FILE *f);

#endif
