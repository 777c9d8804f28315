/*
** retention: with retain_days > 0, a thread that purges the results of
** jobs finished more than retain_days ago, keeping each job's row as a
** tombstone (purged_at set, no result); docs/daemon.md, "Retention".
*/
#ifndef CREEPD_RETENTION_H
#define CREEPD_RETENTION_H

/* Starts the thread (nothing when retain_days <= 0); a pass at once, then
** every interval_s.  0, or -1 if the thread cannot start. */
int retention_start(const char *data_dir, double retain_days, double interval_s);
/* Stops it (waits for a pass under way). */
void retention_stop(void);
/* One pass: the number of results purged, or -1. */
int retention_pass(const char *data_dir, double retain_days);

#endif
