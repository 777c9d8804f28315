/*
** sweep_kind: the `dem_sweep` job kind (issue 5): one packing, prepared once
** or named by id, inclined at every listed angle (and perturbation
** amplitude), each angle run to its averaging window on the native engine
** or LAMMPS, checkpointed and resumable, then the collapse, its fits and
** the bulk angle of repose.
**
** validate: reads params (sweep_spec.h; schemas/dem_sweep.schema.json),
**   resolves a packing id through the host's resolver (opts->host) and
**   reads that packing's geometry, derives time step and step counts,
**   applies the server's limits (opts->config, sweep_limits.h: cost, ranks,
**   grains) and returns the canonical params.
** run: sweep_run.h (work directory = ctx->checkpoint_dir; ctx->threads =
**   the number of angles run at once, each with params.threads_per_angle
**   engine threads; ctx->checkpoint_interval_s unless params set one;
**   ctx->config the limits and the LAMMPS launch; ctx->progress_detail gets
**   the per-angle progress, sweep_progress.h).
** units: one worker slot per (theta, amplitude) run.  configure: the
**   limits from the daemon's settings.  after_success: keeps a prepared
**   packing.  tables: sweep_tables.c; format_result: sweep_format.c.
*/
#ifndef CR_SWEEP_KIND_H
#define CR_SWEEP_KIND_H

#include "kind.h"

extern const cr_kind cr_kind_dem_sweep;

extern const cr_kind_tables cr_sweep_tables;
void cr_sweep_format_result(const json_t *result, FILE *out);

#endif
