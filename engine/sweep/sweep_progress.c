/*
** sweep_progress: the per-angle progress message and JSON (see
** sweep_progress.h).
*/
#include "sweep_progress.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static json_t *number_or_null(double v) { return isfinite(v) ? json_real(v) : json_null(); }

/* One entry of progress.angles: what creepctl draws a bar from. */
static json_t *angle_json(const cr_sweep_angle_progress *a) {
  json_t *o = json_pack("{s:f, s:f, s:f, s:s, s:I, s:I, s:o, s:f}", "theta_deg",
                        a->theta_deg, "perturbation_m", a->perturbation_m, "fraction",
                        a->fraction < 0 ? 0 : a->fraction > 1 ? 1 : a->fraction, "state",
                        a->state, "step", (json_int_t)a->step, "steps", (json_int_t)a->steps,
                        "steps_per_s",
                        a->steps_per_s > 0 ? number_or_null(a->steps_per_s) : json_null(),
                        "wall_s", a->wall_s);
  if (!o) return NULL;
  int done = !strcmp(a->state, "done");
  int measured = !strcmp(a->state, "running") && a->steps_per_s > 0 && a->steps >= a->step;
  /* json_object_set_new also fails on a NULL value (out of memory). */
  if ((done || measured) &&
      json_object_set_new(o, "eta_s", done ? json_real(0)
                                           : number_or_null((double)(a->steps - a->step) /
                                                            a->steps_per_s)) < 0) {
    json_decref(o);
    return NULL;
  }
  return o;
}

json_t *cr_sweep_progress_detail(const cr_sweep_progress *p) {
  json_t *angles = json_array();
  for (size_t i = 0; angles && i < p->n; i++) {
    json_t *a = angle_json(&p->angles[i]);
    if (!a || json_array_append_new(angles, a) < 0) {
      json_decref(angles);
      angles = NULL;
    }
  }
  return angles ? json_pack("{s:s, s:i, s:o}", "phase", p->phase, "workers", p->workers,
                            "angles", angles)
                : NULL;
}

void cr_sweep_progress_message(const cr_sweep_progress *p, char *out, size_t n) {
  if (n == 0) return;
  out[0] = '\0';
  size_t used = 0;
  int w;
  if (strcmp(p->phase, "preparing") == 0) {
    snprintf(out, n, "preparing the packing: %.2f", p->fraction);
    return;
  }
  for (size_t i = 0; i < p->n && used < n; i++) {
    const cr_sweep_angle_progress *a = &p->angles[i];
    const char *tag = !strcmp(a->state, "failed") ? " failed"
                      : !strcmp(a->state, "cancelled") ? " cancelled" : "";
    if (p->several_amplitudes)
      w = snprintf(out + used, n - used, "%stheta=%g A=%g: %.2f%s", i ? ", " : "",
                   a->theta_deg, a->perturbation_m, a->fraction, tag);
    else
      w = snprintf(out + used, n - used, "%stheta=%g: %.2f%s", i ? ", " : "",
                   a->theta_deg, a->fraction, tag);
    if (w < 0 || (size_t)w >= n - used) return; /* truncated */
    used += (size_t)w;
  }
  /* The ETA is progress.eta_s alone: a second one in the text disagreed
  ** with the client's (issue 18). */
}
