/*
** sweep_hysteresis: the onset and stopping angles of a chained sweep
** (params.tilt.chain), the hysteresis of Pouliquen 1999 measured in one
** sweep: tilted up angle by angle, a static layer starts flowing at
** theta_start; tilted down, a flowing layer stops at theta_stop.
**
** The criterion is each angle's `flowing` flag (the repose criterion,
** sweep_collapse.h: a surface flow layer of inertial number >=
** analysis.flow_inertial_min at least analysis.flow_min_thickness_d
** deep).  In chain order, over the angles that finished from the start of
** the chain (a chain stops at a failed or unfinished angle):
**   up:   theta_start = the first angle that flows; bracket = the angle
**         before it (static), so theta_start lies in (bracket, theta];
**   down: theta_stop = the first angle that is static; bracket = the angle
**         before it (flowing), so theta_stop lies in [theta, bracket).
** theta is NaN when the chain never changes state; bracket is NaN when
** the first angle already has (the answer is then only a bound).
*/
#ifndef CR_SWEEP_HYSTERESIS_H
#define CR_SWEEP_HYSTERESIS_H

#include <hdf5.h>
#include <jansson.h>
#include <stddef.h>

#include "sweep_spec.h"

typedef struct cr_sweep_hysteresis {
  cr_sweep_chain chain;      /* CR_SWEEP_CHAIN_NONE: nothing measured */
  size_t angles_done;        /* the finished prefix of the chain */
  double theta_deg;          /* up: theta_start; down: theta_stop; NaN */
  double bracket_deg;        /* the chain's angle before it; NaN */
  double estimate_deg;       /* midpoint of the two, else theta_deg */
} cr_sweep_hysteresis;

/* theta_deg and flowing in chain order, n: the finished prefix. */
void cr_sweep_hysteresis_of(cr_sweep_chain chain, const double *theta_deg,
                            const int *flowing, size_t n,
                            cr_sweep_hysteresis *out);

/* Why theta_deg (into theta) and bracket_deg (into bracket), each of n
** bytes, are NaN: the chain never changed state, or changed at once. */
void cr_sweep_hysteresis_reasons(const cr_sweep_hysteresis *h, char *theta, char *bracket,
                                 size_t n);

/* {"chain", "theta_start_deg" | "theta_stop_deg", "static_below_deg" |
** "flowing_above_deg", "estimate_deg", "angles_done", "criterion"}; NULL on
** out of memory. */
json_t *cr_sweep_hysteresis_to_json(const cr_sweep_hysteresis *h);
/* The same as attributes hysteresis_* of an open group (caller holds
** cr_h5_lock). */
int cr_sweep_hysteresis_write_h5(hid_t g, const cr_sweep_hysteresis *h);

#endif
