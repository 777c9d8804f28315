/*
** worker: the fixed pool of computing threads.
**
** Each worker takes the next queued job (priority, then age) from the store,
** runs its kind through job_runner with a progress callback (throttled
** into the store) and a cancel flag of its own, and commits the outcome.
** DELETE of a running job sets that flag; SIGTERM sets every flag with
** "shutdown" as the reason, and such jobs go back to the queue.
**
** Slots: the pool has `workers` slots and as many threads.  A job takes one
** slot; a kind with parallel parts (kinds_units: a sweep's angle runs) is
** granted, when it starts, every slot then free up to its number of parts
** (at least 1), handed to it as cr_run_ctx.threads.  The threads whose
** slots it holds stay idle until it ends, and "workers busy" counts slots.
**
** The run context carries the kind's config and the host's services
** (kinds.h) and a detailed-progress callback; after a success the kind's
** after_success hook may keep a file of the result as a packing.
*/
#ifndef CREEPD_WORKER_H
#define CREEPD_WORKER_H

#include <stddef.h>
#include <stdint.h>

typedef struct worker_opts {
  int workers;
  int threads_per_job;
  int nice;                   /* niceness added to worker threads */
  int progress_interval_ms;
  double checkpoint_interval_s;
  const char *data_dir;
  int user_max_running_slots; /* fair share's cap per user; 0: none */
} worker_opts;

int workers_start(const worker_opts *o);
/* A job was queued: wake an idle worker. */
void workers_notify(void);
/* Raises the cancel flag of job_id if a worker runs it; 1 if found. */
int workers_cancel(int64_t job_id);
int workers_total(void);
int workers_busy(void);
/* Stops every worker at its next safe point (running jobs re-queued) and
** joins them, waiting at most grace_s.  Returns the number of workers that
** did not stop in time (their jobs stay `running` and are re-queued at the
** next start). */
int workers_stop(double grace_s);

/* "results/<id>" relative to the data dir. */
void worker_result_rel_dir(int64_t job_id, char *out, size_t n);

#endif
