/*
** flux_fit_kind: the job kind of the flux-law fits.
**
**   cr_kind_flux_fit   "flux_fit":  flux-law fits to field (S, q) pairs
**
** It follows engine/common/kind.h: validate() returns canonical params with
** every field explicit, run() writes the HDF5 file and returns the result
** JSON.  On failure run() removes its partial file.  It has a summary table
** (flux_fit_summaries) and a creepctl summary, and runs on one worker slot.
*/
#ifndef CR_FLUX_FIT_KIND_H
#define CR_FLUX_FIT_KIND_H

#include "kind.h"

extern const cr_kind cr_kind_flux_fit;

/* Its SQL table (flux_fit_tables.c) and creepctl summary
** (flux_fit_format.c). */
extern const cr_kind_tables cr_flux_fit_tables;
void cr_flux_fit_format_result(const json_t *result, FILE *out);

#endif
