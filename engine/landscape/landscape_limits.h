/*
** landscape_limits: the daemon's say over what a landscape job may cost,
** checked at validation as the sweeps' cost is (engine/sweep/sweep_limits.h):
** the kind's config (cr_kind.configure, from the daemon's settings), handed
** to validate() as cr_spec_opts.config; NULL means the defaults.
**
** The estimates are upper bounds, not guesses: the time integration stops
** at params.solver.max_steps (integrate.c), each step costs a few
** operations per cell, and the result holds the final profile, the exact
** steady state and one profile per snapshot (landscape_output.c).
*/
#ifndef CR_LANDSCAPE_LIMITS_H
#define CR_LANDSCAPE_LIMITS_H

#include <jansson.h>

#include "cr_error.h"
#include "landscape_params.h"

typedef struct cr_landscape_limits {
  /* cells x solver.max_steps; default 1e13 (the default 1e8 steps on
  ** 100,000 cells: days on one core at worst) */
  double max_cell_steps;
  /* result.json: numbers in its profiles (5 arrays of at most
  ** result_max_points each) and observed points, 26 bytes a number;
  ** default 64 MiB (jansson holds about 10 times that in memory) */
  double max_result_json_bytes;
  /* result.h5: 3 arrays of cells values per profile, 8 bytes a value;
  ** default 1 GiB */
  double max_result_h5_bytes;
} cr_landscape_limits;

void cr_landscape_limits_default(cr_landscape_limits *l);
/* The defaults overridden by the settings keys landscape_max_cell_steps,
** landscape_max_result_json_bytes, landscape_max_result_h5_bytes; -1 with
** err when one is not a number. */
int cr_landscape_limits_from_settings(const json_t *settings, cr_landscape_limits *l,
                                      cr_error *err);
/* 422 (CR_EINVAL) naming the field, the estimate and the limit when p
** would cost more than l allows. */
int cr_landscape_check_cost(const cr_landscape_params *p, const cr_landscape_limits *l,
                            cr_error *err);

#endif
