/*
** datadir: the data directory (docs/daemon.md, "Data directory"):
**     DIR/creepd.db (+ -wal, -shm)   the store
**     DIR/creepd.lock                 held (flock) by the running daemon;
**                                     holds "pid=", "listen=", "port="
**     DIR/results/<id>/result.h5      full result of job <id>
**     DIR/results/<id>/result.json    its JSON result
**     DIR/results/<id>/checkpoint/    checkpoints of kinds that write them
** Logs go to stderr (journald under systemd), not into the directory.
*/
#ifndef CREEPD_DATADIR_H
#define CREEPD_DATADIR_H

#include <stddef.h>
#include <stdint.h>

/* Creates DIR and DIR/results, takes the lock.  Returns the lock fd, or -1
** with a message (another daemon holds it, or I/O failed). */
int datadir_open(const char *dir, char *err, size_t errlen);
/* Records where the daemon listens (for scripts and tests). */
int datadir_write_lock_info(int lock_fd, const char *listen, int port);
void datadir_close(int lock_fd);
/* "DIR/creepd.db" */
void datadir_db_path(const char *dir, char *out, size_t n);
/* Opens the store of data_dir for a command (`creepd user`, `creepd gc`)
** beside a running daemon (no lock; WAL and the busy timeout); with create
** the directory and database are made if absent.  0, or -1 with the reason
** on stderr after who. */
int datadir_open_store(const char *data_dir, int sync_full, int create, const char *who);
/* Removes temporary files left in job_id's result directory. */
void datadir_clean_job(int64_t job_id, void *dir);

#endif
