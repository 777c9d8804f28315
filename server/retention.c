/*
** retention: the purge of old results (see retention.h).  A pass takes the
** due jobs a batch at a time (oldest first, through the jobs_retention
** index) so that it never holds a long transaction; each is one purge
** (purge.h), crash-safe by itself.
*/
#include "retention.h"

#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <time.h>

#include "log.h"
#include "purge.h"
#include "store.h"
#include "timeutil.h"

#define BATCH 100

static struct {
  pthread_t thread;
  pthread_mutex_t mu;
  pthread_cond_t cv;
  int running, stop;
  const char *data_dir;
  double days, interval_s;
} ret = {.mu = PTHREAD_MUTEX_INITIALIZER};

/* One batch: purged (>= 0), or -1; *more when the batch was full. */
static int batch(const char *data_dir, int64_t cutoff, int *more) {
  int64_t *ids;
  size_t n;
  if (store_retention_due(cutoff, BATCH, &ids, &n) < 0) return -1;
  int purged = 0;
  for (size_t i = 0; i < n; i++) {
    purge_outcome out;
    int64_t reused_by;
    if (purge_job(data_dir, ids[i], PURGE_TOMBSTONE, &out, &reused_by) == 0 && out == PURGE_BEGUN)
      purged++;
  }
  free(ids);
  *more = n == BATCH && purged > 0;
  return purged;
}

int retention_pass(const char *data_dir, double retain_days) {
  int64_t cutoff = time_now_ms() - (int64_t)(retain_days * 86400e3);
  int total = 0, more = 1;
  while (more) {
    int n = batch(data_dir, cutoff, &more);
    if (n < 0) return -1;
    total += n;
  }
  if (total > 0)
    log_info(0, "retention: purged the results of %d job(s) finished over %g day(s) ago "
                "(their rows stay as tombstones)", total, retain_days);
  return total;
}

static void *loop(void *arg) {
  (void)arg;
  pthread_mutex_lock(&ret.mu);
  while (!ret.stop) {
    pthread_mutex_unlock(&ret.mu);
    if (retention_pass(ret.data_dir, ret.days) < 0) log_warn(0, "retention: a pass failed");
    pthread_mutex_lock(&ret.mu);
    struct timespec until;
    clock_gettime(CLOCK_REALTIME, &until);
    until.tv_sec += (time_t)ret.interval_s;
    until.tv_nsec += (long)((ret.interval_s - (double)(time_t)ret.interval_s) * 1e9);
    if (until.tv_nsec >= 1000000000L) {
      until.tv_sec++;
      until.tv_nsec -= 1000000000L;
    }
    while (!ret.stop && pthread_cond_timedwait(&ret.cv, &ret.mu, &until) == 0) {
    }
  }
  pthread_mutex_unlock(&ret.mu);
  return NULL;
}

int retention_start(const char *data_dir, double retain_days, double interval_s) {
  if (retain_days <= 0) return 0;
  ret.data_dir = data_dir;
  ret.days = retain_days;
  ret.interval_s = interval_s > 0 ? interval_s : 3600;
  ret.stop = 0;
  if (pthread_cond_init(&ret.cv, NULL) != 0) return -1;
  if (pthread_create(&ret.thread, NULL, loop, NULL) != 0) {
    pthread_cond_destroy(&ret.cv);
    return -1;
  }
  ret.running = 1;
  log_info(0, "retention: results are kept %g day(s); checked every %g s", retain_days,
           ret.interval_s);
  return 0;
}

void retention_stop(void) {
  if (!ret.running) return;
  pthread_mutex_lock(&ret.mu);
  ret.stop = 1;
  pthread_cond_signal(&ret.cv);
  pthread_mutex_unlock(&ret.mu);
  pthread_join(ret.thread, NULL);
  pthread_cond_destroy(&ret.cv);
  ret.running = 0;
}
