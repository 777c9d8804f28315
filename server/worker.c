/*
** worker: computing thread pool (see worker.h).
*/
#include "worker.h"

#include <errno.h>
#include <jansson.h>
#include <pthread.h>
#include <sched.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include "atomic_file.h"
#include "disk_health.h"
#include "h5util.h"
#include "kinds.h"
#include "log.h"
#include "outcomes.h"
#include "packings.h"
#include "job_runner.h"
#include "run_ctx.h"
#include "store.h"
#include "summaries.h"
#include "timeutil.h"
#include "file_tree.h"

typedef struct slot {
  pthread_t thread;
  int started;
  int64_t job_id;        /* 0 when idle; guarded by pool.mutex */
  int granted;           /* slots its job holds; guarded by pool.mutex */
  atomic_int detailed;   /* the kind reports detailed progress */
  atomic_int cancel;     /* the running job's cancel flag */
  atomic_int shutdown;   /* the cancel comes from SIGTERM: re-queue */
  atomic_int exited;
  /* progress throttling; a kind may report from its own threads */
  pthread_mutex_t progress_mutex;
  double t_start_s, t_last_write_s;
} slot;

static struct {
  pthread_mutex_t mutex;
  pthread_cond_t cond;
  int stopping;
  int n;
  slot *slots;
  worker_opts opts;
  char data_dir[1024];
  int slots_used;        /* guarded by mutex */
  atomic_int busy;       /* = slots_used, for lock-free readers */
} pool = {.mutex = PTHREAD_MUTEX_INITIALIZER, .cond = PTHREAD_COND_INITIALIZER};

void worker_result_rel_dir(int64_t job_id, char *out, size_t n) {
  snprintf(out, n, "results/%lld", (long long)job_id);
}

/* Is a write due (at most every progress_interval_ms, always at the end)?
** Sets *eta from the elapsed time when the kind gives none. */
static int progress_due(slot *s, double *fraction, int *has_eta, double *eta) {
  if (!(*fraction >= 0)) *fraction = 0; /* NaN too */
  if (*fraction > 1) *fraction = 1;
  pthread_mutex_lock(&s->progress_mutex);
  double now = time_mono_s();
  int due = *fraction >= 1 ||
            now - s->t_last_write_s >= pool.opts.progress_interval_ms * 1e-3;
  if (due) s->t_last_write_s = now;
  double elapsed = now - s->t_start_s;
  pthread_mutex_unlock(&s->progress_mutex);
  if (*has_eta) return due;
  *has_eta = *fraction >= 1e-3 && elapsed > 0.2;
  *eta = *has_eta ? elapsed * (1 - *fraction) / *fraction : 0;
  return due;
}

static void on_progress(void *user, double fraction, const char *message) {
  slot *s = user;
  if (atomic_load(&s->detailed)) return; /* on_progress_detail writes */
  int has_eta = 0;
  double eta = 0;
  if (progress_due(s, &fraction, &has_eta, &eta))
    store_progress(s->job_id, fraction, message, has_eta, eta);
}

/* A kind's detailed progress (cr_run_ctx.progress_detail): stored with the
** job (throttled as progress is), replacing the plain progress of that job
** from then on. */
static void on_progress_detail(void *user, double fraction, const char *message,
                               double eta_s, const json_t *detail) {
  slot *s = user;
  atomic_store(&s->detailed, 1);
  int has_eta = eta_s >= 0 && eta_s < 1e12;
  double eta = has_eta ? eta_s : 0;
  if (!progress_due(s, &fraction, &has_eta, &eta)) return;
  char *text = detail ? json_dumps(detail, JSON_COMPACT | JSON_REAL_PRECISION(10)) : NULL;
  store_progress_detail(s->job_id, fraction, message, has_eta, eta, text);
  free(text);
}

/* A packing the job prepared (a file of its result directory) becomes a
** packing of the store, committed with the job's success. */
static int prepared_packing(int64_t id, const char *rel, const char *file_name,
                            store_packing *pk) {
  char relpath[192], abs[1400];
  if (strchr(file_name, '/') ||
      snprintf(relpath, sizeof relpath, "%s/%s", rel, file_name) >= (int)sizeof relpath)
    return 0;
  snprintf(abs, sizeof abs, "%s/%s", pool.data_dir, relpath);
  if (access(abs, F_OK) != 0) return 0;
  cr_error err;
  cr_error_clear(&err);
  if (packings_describe(relpath, pk, &err) < 0) {
    log_warn(id, "prepared packing not registered: %s", err.message);
    return 0;
  }
  pk->job_id = id;
  return 1;
}

/* What a kind's after_success keeps (cr_kind_keep); one packing a job. */
typedef struct kept {
  int64_t id;
  const char *rel;
  int has_packing;
  store_packing packing;
} kept;

static int keep_packing(void *user, const char *file_name) {
  kept *k = user;
  if (k->has_packing) return -1;
  k->has_packing = prepared_packing(k->id, k->rel, file_name, &k->packing);
  return k->has_packing ? 0 : -1;
}

/* Commits a whole (or, cancelled, partial) result with its SQL rows. */
static int commit_result(const job_claim *cl, int partial, const json_t *params,
                         const json_t *result, const char *sha256) {
  char rel[64];
  store_summary sum;
  summary_rows rows;
  const cr_kind *kind = kinds_find(cl->kind, NULL);
  worker_result_rel_dir(cl->id, rel, sizeof rel);
  if (summaries_build(kind, params, result, &sum) < 0)
    log_warn(cl->id, "summary row skipped: out of memory");
  if (summaries_build_rows(kind, result, &rows) < 0)
    log_warn(cl->id, "per-item rows skipped: out of memory");
  kept k = {.id = cl->id, .rel = rel};
  cr_kind_keep keep = {keep_packing, &k};
  if (!partial && kind && kind->after_success) kind->after_success(result, &keep);
  /* Measured here, before the commit, so that the row's size is the
  ** directory's (stored-bytes quotas; docs/daemon.md). */
  char abs[1200];
  snprintf(abs, sizeof abs, "%s/%s", pool.data_dir, rel);
  long long bytes = cr_tree_bytes(abs);
  if (bytes < 0) log_warn(cl->id, "cannot measure %s: %s", abs, strerror(errno));
  store_success x = {&sum, rows.sets, rows.n, k.has_packing ? &k.packing : NULL,
                     bytes > 0 ? bytes : 0};
  int stored = partial ? store_finish_cancelled_partial(cl->id, rel, sha256, &x)
                       : store_finish_succeeded_ex(cl->id, rel, sha256, &x);
  if (stored == 0 && x.packing) {
    char idtext[PACKING_ID_MAX];
    store_packing_id_text(k.packing.id, idtext);
    log_info(cl->id, "prepared packing registered as %s (%lld grains)", idtext,
             k.packing.grains);
  }
  summaries_rows_clear(&rows);
  store_summary_clear(&sum);
  return stored;
}

/* How a run ended, for what becomes of its work directory. */
typedef enum { ENDED_SUCCEEDED, ENDED_CANCELLED, ENDED_REQUEUED, ENDED_FAILED } ended;

/* The store refused the outcome (disk full, read-only, gone): the run has
** ended all the same, so the job must not stay running.  Its outcome is
** kept and retried (outcomes.h): cancelled stays cancelled, anything else
** becomes failed (a success whose rows could not be committed included);
** only a shutdown's re-queue is left to the next start's recovery. */
static ended keep_outcome(int64_t id, ended how, int rc, const cr_error *err) {
  if (how == ENDED_REQUEUED) {
    log_error(id, "could not re-queue the job; the next start does");
    return how;
  }
  if (how == ENDED_CANCELLED) {
    outcomes_keep(id, NULL);
    return how;
  }
  cr_error e;
  cr_error_clear(&e);
  if (rc == CR_OK)
    cr_error_set(&e, CR_EIO, NULL, "the result was computed but could not be recorded "
                 "(the data directory refused the write); submit the job again");
  outcomes_keep(id, rc == CR_OK ? &e : err);
  return ENDED_FAILED;
}

static ended finish(slot *s, const job_claim *cl, int rc, const cr_error *err,
                    const json_t *params, const json_t *result,
                    const char *sha256, double seconds) {
  int64_t id = cl->id;
  int stored;
  ended how = ENDED_FAILED;
  if (rc == CR_OK) {
    stored = commit_result(cl, 0, params, result, sha256);
    how = ENDED_SUCCEEDED;
    log_info(id, "succeeded in %.3f s sha256=%s", seconds, sha256);
  } else if (rc == CR_ECANCELLED && atomic_load(&s->cancel)) {
    how = ENDED_CANCELLED;
    if (atomic_load(&s->shutdown)) {
      stored = store_requeue_interrupted(id);
      how = ENDED_REQUEUED;
      log_info(id, "stopped by shutdown after %.3f s; re-queued", seconds);
    } else if (result) {
      stored = commit_result(cl, 1, params, result, sha256);
      log_info(id, "cancelled after %.3f s; partial result kept sha256=%s", seconds, sha256);
    } else {
      stored = store_finish_cancelled(id);
      log_info(id, "cancelled after %.3f s", seconds);
    }
  } else {
    stored = store_finish_failed(id, err);
    log_warn(id, "failed after %.3f s: %s: %s", seconds, cr_code_name(err->code),
             err->message);
  }
  if (stored < 0) how = keep_outcome(id, how, rc, err);
  return how;
}

static void run_job(slot *s, const job_claim *cl, json_t *params,
                    const json_error_t *jerr) {
  cr_error err;
  cr_error_clear(&err);
  json_t *result = NULL;
  char sha256[65] = "";
  char rel[64], dir[1200], ckpt[1300];
  worker_result_rel_dir(cl->id, rel, sizeof rel);
  snprintf(dir, sizeof dir, "%s/%s", pool.data_dir, rel);
  snprintf(ckpt, sizeof ckpt, "%s/checkpoint", dir);
  s->t_start_s = s->t_last_write_s = time_mono_s();
  atomic_store(&s->detailed, 0);
  log_set_request(cl->request_id); /* the job's lines name the request that made it */
  int units = kinds_units(cl->kind, params);
  if (units > 1)
    log_info(cl->id, "started kind=%s attempt=%d slots=%d of %d parts", cl->kind,
             cl->attempts, s->granted, units);
  else
    log_info(cl->id, "started kind=%s attempt=%d", cl->kind, cl->attempts);

  const cr_kind *kind = kinds_find(cl->kind, NULL);
  int rc;
  if (!kind)
    rc = cr_error_set(&err, CR_EINTERNAL, "kind", "kind \"%s\" is not built into this creepd",
                      cl->kind);
  else if (!params)
    rc = cr_error_set(&err, CR_EINTERNAL, "params", "stored params are not JSON: %s", jerr->text);
  else {
    /* Files of an attempt a crash interrupted are replaced, never mixed in;
    ** checkpoints (whole files only: temporaries are removed) are kept for
    ** kinds that resume from them. */
    result_remove_stale_tmp(dir);
    if (cr_mkdir_p(ckpt) < 0) log_warn(cl->id, "cannot create %s: %s", ckpt, strerror(errno));
    /* A kind with parallel parts gets its granted slots as threads (a
    ** sweep runs that many angles at once); others threads_per_job. */
    cr_run_ctx ctx = {.progress = on_progress,
                      .progress_user = s,
                      .cancel = &s->cancel,
                      .threads = units > 1 ? s->granted : pool.opts.threads_per_job,
                      .checkpoint_dir = ckpt,
                      .checkpoint_interval_s = pool.opts.checkpoint_interval_s,
                      .progress_detail = on_progress_detail,
                      .config = kinds_config(kind),
                      .host = kinds_host()};
    rc = result_run_into_partial(kind, params, &ctx, dir, cl->id, &s->shutdown, &result, sha256,
                                 &err);
  }
  ended how = finish(s, cl, rc, &err, params, result, sha256, time_mono_s() - s->t_start_s);
  /* The work directory (checkpoints) outlives a run only while the job may
  ** run again (re-queued) or failed (its files say why); a succeeded or
  ** cancelled job never runs again, and what it finished is in its result. */
  if (how == ENDED_SUCCEEDED || how == ENDED_CANCELLED) {
    if (cr_remove_tree(ckpt) < 0)
      log_warn(cl->id, "cannot remove %s: %s", ckpt, strerror(errno));
  } else {
    rmdir(ckpt); /* only if the kind left it empty */
  }
  rmdir(dir); /* a job that left nothing (failed early, cancelled) leaves no directory */
  json_decref(result);
}

/* Slots for a claimed job: one is already held; a kind with parallel parts
** takes every other free one it can use, within what the per-user cap
** leaves its owner (who held owner_slots before).  The store learns the
** grant: fair share counts slots, not jobs.  Called with pool.mutex held. */
static void grant_slots(slot *s, int64_t job_id, int units, int owner_slots) {
  int free_slots = pool.n - pool.slots_used;
  int cap = pool.opts.user_max_running_slots;
  if (cap > 0 && cap - owner_slots - 1 < free_slots) free_slots = cap - owner_slots - 1;
  int extra = units - 1 < free_slots ? units - 1 : free_slots;
  if (extra < 0) extra = 0;
  s->granted = 1 + extra;
  pool.slots_used += extra;
  atomic_store(&pool.busy, pool.slots_used);
  if (s->granted > 1 && store_job_slots(job_id, s->granted) < 0)
    log_warn(job_id, "cannot record the job's %d slots; fair share counts one", s->granted);
}

/* Workers yield to the HTTP threads: SCHED_BATCH tells the scheduler they
** are CPU-bound (no wake-up preemption of others), and on Linux PRIO_PROCESS
** with a thread id sets that one thread's niceness.  Both cost nothing when
** the machine is otherwise idle: the workers still get every free core. */
static void lower_priority(void) {
  if (pool.opts.nice <= 0) return;
  struct sched_param sp = {0};
  if (sched_setscheduler(0, SCHED_BATCH, &sp) < 0)
    log_warn(0, "worker: SCHED_BATCH: %s", strerror(errno));
  if (setpriority(PRIO_PROCESS, (id_t)gettid(), getpriority(PRIO_PROCESS, (id_t)gettid()) + pool.opts.nice) < 0)
    log_warn(0, "worker: setpriority: %s", strerror(errno));
}

/* No job starts while the data directory is unfit (disk_health.h): it
** would fail for want of space, or its result would vanish; queued jobs
** wait for the fault to be fixed instead. */
static int disk_fit(void) {
  store_thread_refresh();
  disk_status st;
  disk_health_check(&st);
  return st.problem == DISK_OK;
}

static void *worker_main(void *arg) {
  slot *s = arg;
  lower_priority();
  /* HDF5 keeps error-printing settings per thread in thread-safe builds. */
  cr_h5_lock();
  cr_h5_quiet();
  cr_h5_unlock();
  pthread_mutex_lock(&pool.mutex);
  while (!pool.stopping) {
    job_claim cl;
    /* Every slot may be held by a sweep: this thread then waits. */
    int got = pool.slots_used < pool.n && disk_fit()
                  ? store_claim_next(pool.opts.user_max_running_slots, &cl) : 0;
    if (got <= 0) {
      struct timespec until;
      clock_gettime(CLOCK_REALTIME, &until);
      until.tv_sec += got < 0 ? 2 : 1; /* also a safety net for lost wake-ups */
      pthread_cond_timedwait(&pool.cond, &pool.mutex, &until);
      continue;
    }
    s->job_id = cl.id;
    atomic_store(&s->cancel, 0);
    atomic_store(&s->shutdown, 0);
    json_error_t jerr;
    json_t *params = json_loads(cl.params, 0, &jerr);
    pool.slots_used++;
    grant_slots(s, cl.id, params ? kinds_units(cl.kind, params) : 1, cl.owner_slots);
    pthread_mutex_unlock(&pool.mutex);

    run_job(s, &cl, params, &jerr);
    log_set_request(NULL);
    json_decref(params);
    free(cl.params);

    pthread_mutex_lock(&pool.mutex);
    s->job_id = 0;
    pool.slots_used -= s->granted;
    s->granted = 0;
    atomic_store(&pool.busy, pool.slots_used);
    pthread_cond_broadcast(&pool.cond); /* freed slots: idle threads may claim */
  }
  pthread_mutex_unlock(&pool.mutex);
  store_thread_done();
  atomic_store(&s->exited, 1);
  return NULL;
}

int workers_start(const worker_opts *o) {
  pool.opts = *o;
  snprintf(pool.data_dir, sizeof pool.data_dir, "%s", o->data_dir);
  pool.opts.data_dir = pool.data_dir;
  pool.n = o->workers;
  pool.slots = calloc((size_t)pool.n, sizeof *pool.slots);
  if (!pool.slots) return -1;
  for (int i = 0; i < pool.n; i++) pthread_mutex_init(&pool.slots[i].progress_mutex, NULL);
  for (int i = 0; i < pool.n; i++) {
    if (pthread_create(&pool.slots[i].thread, NULL, worker_main, &pool.slots[i]) != 0) {
      log_error(0, "worker: cannot start thread %d", i);
      return -1;
    }
    pool.slots[i].started = 1;
  }
  return 0;
}

void workers_notify(void) {
  pthread_mutex_lock(&pool.mutex);
  pthread_cond_signal(&pool.cond);
  pthread_mutex_unlock(&pool.mutex);
}

int workers_cancel(int64_t job_id) {
  int found = 0;
  pthread_mutex_lock(&pool.mutex);
  for (int i = 0; i < pool.n; i++)
    if (pool.slots[i].job_id == job_id) {
      atomic_store(&pool.slots[i].cancel, 1);
      found = 1;
    }
  pthread_mutex_unlock(&pool.mutex);
  return found;
}

int workers_total(void) { return pool.n; }
int workers_busy(void) { return atomic_load(&pool.busy); }

int workers_stop(double grace_s) {
  pthread_mutex_lock(&pool.mutex);
  pool.stopping = 1;
  for (int i = 0; i < pool.n; i++)
    if (pool.slots[i].job_id) {
      atomic_store(&pool.slots[i].shutdown, 1);
      atomic_store(&pool.slots[i].cancel, 1);
    }
  pthread_cond_broadcast(&pool.cond);
  pthread_mutex_unlock(&pool.mutex);

  double deadline = time_mono_s() + grace_s;
  int stuck = 0;
  for (int i = 0; i < pool.n; i++) {
    slot *s = &pool.slots[i];
    if (!s->started) continue;
    while (!atomic_load(&s->exited) && time_mono_s() < deadline) {
      struct timespec ts = {0, 10 * 1000 * 1000};
      nanosleep(&ts, NULL);
    }
    if (atomic_load(&s->exited)) pthread_join(s->thread, NULL);
    else stuck++;
  }
  if (stuck == 0) {
    for (int i = 0; i < pool.n; i++) pthread_mutex_destroy(&pool.slots[i].progress_mutex);
    free(pool.slots);
    pool.slots = NULL;
    pool.n = 0;
  }
  return stuck;
}
