/*
** outcomes: job outcomes the store could not take when the job ended
** (the disk full, read-only or gone).  A job whose run has ended must not
** stay "running" for ever, with a cancel that can never take effect: its
** outcome is kept here and retried every second until the store takes it,
** and once more at shutdown.  Each is also written to a journal file the
** daemon preallocated at start (DATA_DIR/outcomes.journal), which a full
** disk can still overwrite, so that the next start records what a stop left
** pending instead of re-running the job.  Only "failed" and "cancelled" are
** kept: a success whose commit failed is recorded as failed (io_error).
*/
#ifndef CREEPD_OUTCOMES_H
#define CREEPD_OUTCOMES_H

#include <stdint.h>

#include "cr_error.h"

/* Opens (creating and preallocating) the journal and records in the store
** every outcome a previous run left in it; returns how many, -1 on error. */
int outcomes_open(const char *data_dir);
/* Keeps job id's outcome: failed with err, or cancelled (err NULL). */
void outcomes_keep(int64_t id, const cr_error *err);
/* Stores a kept outcome of job id now, if there is one: 1 stored, 0 none
** kept, -1 the store still refuses it. */
int outcomes_settle(int64_t id);
int outcomes_pending(void);
/* The retry thread; stop makes a last attempt and closes the journal. */
int outcomes_start(void);
void outcomes_stop(void);

#endif
