/*
** sweep_progress: where a running sweep stands, per angle, for people and
** for the daemon.
**
** The sweep reports through the kind interface's cr_run_progress (overall
** fraction and a one-line message such as
**     "theta=24: 1.00, theta=26: 0.52, theta=28: 0.31 | ETA 12m04s"
** with "A=..." added when the sweep has several perturbation amplitudes, or
** "preparing the packing: 0.40" first), and, when the caller gives one,
** through cr_run_ctx.progress_detail with the same moment as JSON
** (cr_sweep_progress_detail; the daemon stores it with the job: GET
** /v1/jobs/{id} "progress.angles", creepctl's progress bars) and the message
** cut to CR_SWEEP_DETAIL_MESSAGE_MAX bytes (whole entries):
**     {"phase": "running", "workers": 2,
**      "angles": [{"theta_deg": 24, "perturbation_m": 0, "fraction": 1.0,
**                  "state": "done", "step": 20000, "steps": 20000,
**                  "steps_per_s": 812.5, "wall_s": 24.6, "eta_s": 0}, ...]}
** (fraction clamped to [0, 1]; eta_s only for done and measured running
** angles).
** ETA: the steps left in all angles divided by the measured step rate of
** one angle (mean over angles that ran) times the number of angles that can
** run at once (min(workers, angles not finished)); null until measured.
** Both callbacks are called from the thread that called run(), never from
** the angle workers, at most every ~0.2 s and once at the end.
*/
#ifndef CR_SWEEP_PROGRESS_H
#define CR_SWEEP_PROGRESS_H

#include <jansson.h>
#include <stddef.h>

typedef struct cr_sweep_angle_progress {
  double theta_deg, perturbation_m;
  const char *state;       /* "pending" "running" "done" "failed" "cancelled" */
  long long step, steps;
  double fraction;
  double steps_per_s;      /* 0 until measured */
  double wall_s;
} cr_sweep_angle_progress;

typedef struct cr_sweep_progress {
  const char *phase;       /* "preparing", "running", "writing", "done" */
  double fraction;         /* overall, by simulated steps */
  double eta_s;            /* < 0: not known yet */
  int workers;             /* angle workers granted */
  int several_amplitudes;  /* the message names A when 1 */
  size_t n;
  cr_sweep_angle_progress *angles;
} cr_sweep_progress;

/* The detailed message's size (the daemon has always stored this much). */
#define CR_SWEEP_DETAIL_MESSAGE_MAX 256

/* The detail JSON above (a new reference), NULL when out of memory. */
json_t *cr_sweep_progress_detail(const cr_sweep_progress *p);
/* The one-line message, per angle (truncated to n bytes); the ETA is not
** in it but in progress.eta_s. */
void cr_sweep_progress_message(const cr_sweep_progress *p, char *out, size_t n);

#endif
