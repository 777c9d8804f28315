/*
** result_stamp: the provenance every result file carries on its root, for
** all kinds alike, so that a downloaded file says what made it
** (docs/results-hdf5.md):
**   creepd_version  the daemon's version
**   job_id          the job that computed it; 0 for `creepd run` (no daemon,
**                   no job), and a reused job serves its original's file
**   spec_hash       the job's spec hash (canon_spec_hash)
**   spec            the canonical spec as JSON: {"kind": ..., "params": ...}
**   created_utc     when the file was finished, ISO 8601 UTC
** Written into the kind's temporary file before it is committed.
*/
#ifndef CREEPD_RESULT_STAMP_H
#define CREEPD_RESULT_STAMP_H

#include <jansson.h>
#include <stdint.h>

#include "cr_error.h"

int result_stamp_h5(const char *path, const char *kind, const json_t *params,
                    int64_t job_id, cr_error *err);

#endif
