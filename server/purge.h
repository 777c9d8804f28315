/*
** purge: removing a finished job's (or an uploaded packing's) files and
** rows so that a kill -9 at any moment leaves it whole or gone
** (docs/daemon.md, "Retention"):
**   1. one transaction marks it purge_pending: from here it reads as
**      absent, and the purge is decided;
**   2. its files move, by one rename, to DATA/trash/ (fsynced);
**   3. a second transaction deletes its rows (or makes the tombstone);
**   4. the trash entry is removed.
** purge_recover, at start before any request, finishes every purge left
** between 1 and 4: it moves what is still in place, runs 3, and empties
** DATA/trash.
*/
#ifndef CREEPD_PURGE_H
#define CREEPD_PURGE_H

#include <stdint.h>

#include "store.h"

#define TRASH_DIR "trash"

/* 0 with *out (PURGE_BEGUN: done, or left to purge_recover if a file step
** failed, which is logged), -1 on a database error. */
int purge_job(const char *data_dir, int64_t id, purge_mode mode, purge_outcome *out,
              int64_t *reused_by);
/* An uploaded packing: 1 purged, 0 no such upload, -1 error. */
int purge_packing(const char *data_dir, int64_t id);
/* Finishes the purges a crash interrupted; the number finished, or -1. */
int purge_recover(const char *data_dir);

#endif
