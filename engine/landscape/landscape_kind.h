/*
** landscape_kind: the two job kinds of the landscape engine.
**
**   cr_kind_landscape  "landscape": 1D hillslope evolution (docs/landscape.md)
**   cr_kind_flux_fit   "flux_fit":  flux-law fits to field (S, q) pairs
**
** Both follow engine/common/kind.h: validate() returns canonical params with
** every field explicit (presets applied), run() writes the HDF5 file and
** returns the result JSON.  On failure run() removes its partial file.
** Each has a summary table (landscape_summaries, flux_fit_summaries) and a
** creepctl summary; both run on one worker slot.
*/
#ifndef CR_LANDSCAPE_KIND_H
#define CR_LANDSCAPE_KIND_H

#include "kind.h"

extern const cr_kind cr_kind_landscape;
extern const cr_kind cr_kind_flux_fit;

/* Their SQL tables (landscape_tables.c) and creepctl summaries
** (landscape_format.c). */
extern const cr_kind_tables cr_landscape_tables;
extern const cr_kind_tables cr_flux_fit_tables;
void cr_landscape_format_result(const json_t *result, FILE *out);
void cr_flux_fit_format_result(const json_t *result, FILE *out);

#endif
