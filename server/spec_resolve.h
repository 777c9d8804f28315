/*
** spec_resolve: references from a submitted spec to other jobs, replaced by
** the data they name before the kind validates the spec.  Only the daemon
** can do this (it has the store); engines never see a job id.  Which
** member may be a reference, and what replaces it, the kind declares
** (cr_kind.job_ref, engine/common/kind.h).  Today only landscape does:
**
**   landscape  params.initial = {"type": "job", "job_id": N}
**              -> {"type": "profile", "z_m": [final profile of job N]}
**              (job N: a succeeded landscape job; z_m read at full
**              resolution from its result.h5, /final/z_m)
**
** The job keeps the spec as submitted (with the reference); its canonical
** params, and so its hash, carry the resolved profile.
*/
#ifndef CREEPD_SPEC_RESOLVE_H
#define CREEPD_SPEC_RESOLVE_H

#include <jansson.h>

#include "cr_error.h"

/* Returns a new reference: spec itself (incref'd) when nothing needs
** resolving, else a resolved copy; NULL with *err (422, field set). */
json_t *spec_resolve_refs(const json_t *spec, const char *data_dir,
                          cr_error *err);

#endif
