/*
** landscape_kind: the job kind of the landscape engine.
**
**   cr_kind_landscape  "landscape": 1D hillslope evolution (docs/landscape.md)
**
** It follows engine/common/kind.h: validate() returns canonical params with
** every field explicit (presets applied), run() writes the HDF5 file and
** returns the result JSON.  On failure run() removes its partial file.  It
** has a summary table (landscape_summaries) and a creepctl summary, and
** runs on one worker slot.  (The flux_fit kind, which uses this engine's
** flux laws and spec readers, is engine/flux_fit/flux_fit_kind.h.)
*/
#ifndef CR_LANDSCAPE_KIND_H
#define CR_LANDSCAPE_KIND_H

#include "kind.h"

extern const cr_kind cr_kind_landscape;

/* Its SQL table (landscape_tables.c) and creepctl summary
** (landscape_format.c). */
extern const cr_kind_tables cr_landscape_tables;
void cr_landscape_format_result(const json_t *result, FILE *out);

#endif
