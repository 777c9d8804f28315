/*
** job_runner: runs a kind into a result directory so that a crash at any
** moment leaves no result or a whole one:
**   1. kind->run writes DIR/result.h5.tmp.<pid>.<n>, and the runner adds
**      the provenance attributes (result_stamp.h; job_id 0: none);
**   2. that file is fsynced and renamed to DIR/result.h5 (directory fsynced);
**   3. DIR/result.json is written the same way (temporary name, rename),
**      then DIR/summary.txt, its text summary (result_summary.h);
**   4. only then does the caller commit the job row with path and checksum.
** A job whose row is not committed is re-run after a restart, and its files
** are simply overwritten.  Stray "*.tmp.*" files are removed at start-up.
*/
#ifndef CREEPD_RESULT_WRITER_H
#define CREEPD_RESULT_WRITER_H

#include <jansson.h>
#include <stdatomic.h>
#include <stdint.h>

#include "cr_error.h"
#include "kind.h"
#include "run_ctx.h"

#define RESULT_H5_NAME "result.h5"
#define RESULT_JSON_NAME "result.json"

/* On success returns 0, *result is a new reference and sha256 holds the hex
** digest of DIR/result.h5.  On failure returns the cr_code with *err set and
** leaves no temporary file behind. */
int result_run_into(const cr_kind *kind, const json_t *params,
                    const cr_run_ctx *ctx, const char *dir, int64_t job_id,
                    json_t **result, char sha256[65], cr_error *err);

/* As result_run_into, and a kind that is cancelled after part of its work
** (CR_ECANCELLED with a result object and its HDF5 file, e.g. a sweep's
** finished angles, "partial": true) gets that partial result committed the
** same way, unless *discard_partial is set by then (a shutdown: the job runs
** again).  Returns CR_ECANCELLED then, with *result and sha256 set. */
int result_run_into_partial(const cr_kind *kind, const json_t *params,
                            const cr_run_ctx *ctx, const char *dir, int64_t job_id,
                            const atomic_int *discard_partial, json_t **result,
                            char sha256[65], cr_error *err);

/* Removes every file whose name contains ".tmp." under dir (recursively).
** Returns the number removed, -1 if dir cannot be read (a missing dir is 0). */
int result_remove_stale_tmp(const char *dir);

#endif
