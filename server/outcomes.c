/*
** outcomes: kept job outcomes, their retries and their journal (see
** outcomes.h).  The journal is JOURNAL_SLOTS fixed slots of SLOT_BYTES,
** written in full at start so that its blocks exist: overwriting a slot
** then needs no new space on a full disk.  A slot is a text line
** "ID CANCELLED CODE FIELD\nMESSAGE" padded with NULs; an empty slot
** starts with NUL.
*/
#include "outcomes.h"

#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "log.h"
#include "store.h"

#define JOURNAL_SLOTS 64
#define SLOT_BYTES 1024

typedef struct kept_outcome {
  int64_t id;
  int cancelled;
  int slot;        /* journal slot, -1 when it could not be written */
  cr_error err;
} kept_outcome;

static struct {
  pthread_mutex_t mutex;
  pthread_cond_t cond;
  kept_outcome *v;
  size_t n, cap;
  atomic_int count;
  int journal_fd;
  unsigned char slot_used[JOURNAL_SLOTS];
  pthread_t thread;
  int running, stopping;
} g = {.mutex = PTHREAD_MUTEX_INITIALIZER, .cond = PTHREAD_COND_INITIALIZER,
       .journal_fd = -1};

static int journal_write(int slot, const char *text) {
  char buf[SLOT_BYTES];
  memset(buf, 0, sizeof buf);
  snprintf(buf, sizeof buf, "%s", text);
  if (g.journal_fd < 0 || slot < 0) return -1;
  if (pwrite(g.journal_fd, buf, sizeof buf, (off_t)slot * SLOT_BYTES) != SLOT_BYTES) return -1;
  return fdatasync(g.journal_fd);
}

static int parse_slot(const char *buf, kept_outcome *k) {
  long long id;
  int cancelled, code;
  char field[256];
  const char *nl = memchr(buf, '\n', SLOT_BYTES);
  if (!nl || sscanf(buf, "%lld %d %d %255s", &id, &cancelled, &code, field) != 4 || id <= 0 ||
      code < CR_OK || code > CR_EINTERNAL)
    return -1;
  memset(k, 0, sizeof *k);
  k->id = id;
  k->cancelled = cancelled != 0;
  k->err.code = (cr_code)code;
  snprintf(k->err.field, sizeof k->err.field, "%s", strcmp(field, "-") ? field : "");
  snprintf(k->err.message, sizeof k->err.message, "%.*s",
           (int)(SLOT_BYTES - 1 - (size_t)(nl + 1 - buf)), nl + 1);
  return 0;
}

static int store_outcome(const kept_outcome *k) {
  return k->cancelled ? store_finish_cancelled(k->id) : store_finish_failed(k->id, &k->err);
}

static int free_slot(void) {
  for (int i = 0; i < JOURNAL_SLOTS; i++)
    if (!g.slot_used[i]) return i;
  return -1;
}

/* Adds k to the kept list; g.mutex held. */
static int append(const kept_outcome *k) {
  if (g.n == g.cap) {
    size_t cap = g.cap ? 2 * g.cap : 8;
    kept_outcome *v = realloc(g.v, cap * sizeof *v);
    if (!v) return -1;
    g.v = v;
    g.cap = cap;
  }
  g.v[g.n++] = *k;
  atomic_store(&g.count, (int)g.n);
  return 0;
}

void outcomes_keep(int64_t id, const cr_error *err) {
  kept_outcome k = {.id = id, .cancelled = err == NULL, .slot = -1};
  if (err) k.err = *err;
  else cr_error_set(&k.err, CR_ECANCELLED, NULL, "cancelled");
  pthread_mutex_lock(&g.mutex);
  char text[SLOT_BYTES];
  k.slot = free_slot();
  snprintf(text, sizeof text, "%lld %d %d %s\n%s", (long long)id, k.cancelled, (int)k.err.code,
           k.err.field[0] ? k.err.field : "-", k.err.message);
  if (journal_write(k.slot, text) == 0) g.slot_used[k.slot] = 1;
  else k.slot = -1;
  if (append(&k) < 0) {
    pthread_mutex_unlock(&g.mutex);
    log_error(id, "out of memory: the job's outcome is kept only in outcomes.journal, if there");
    return;
  }
  pthread_mutex_unlock(&g.mutex);
  log_error(id, "the job's outcome cannot be stored now; it is retried every second%s",
            k.slot >= 0 ? " (and noted in outcomes.journal for the next start)" : "");
}

/* Stores kept outcome i; removes it when stored.  g.mutex held. */
static int settle_at(size_t i) {
  kept_outcome k = g.v[i];
  if (store_outcome(&k) < 0) return -1;
  if (k.slot >= 0 && journal_write(k.slot, "") == 0) g.slot_used[k.slot] = 0;
  g.v[i] = g.v[--g.n];
  atomic_store(&g.count, (int)g.n);
  log_info(k.id, "stored the outcome kept since the job ended: %s",
           k.cancelled ? "cancelled" : "failed");
  return 1;
}

int outcomes_settle(int64_t id) {
  pthread_mutex_lock(&g.mutex);
  int rc = 0;
  for (size_t i = 0; i < g.n; i++)
    if (g.v[i].id == id) {
      rc = settle_at(i);
      break;
    }
  pthread_mutex_unlock(&g.mutex);
  return rc;
}

int outcomes_pending(void) { return atomic_load(&g.count); }

static void settle_all(void) {
  for (size_t i = 0; i < g.n;)
    if (settle_at(i) < 0) i++;
}

/* Takes the journal's records as kept outcomes and stores what the store
** takes now; the rest stay kept (and journaled) and are retried. */
static int replay(void) {
  char buf[SLOT_BYTES];
  pthread_mutex_lock(&g.mutex);
  for (int slot = 0; slot < JOURNAL_SLOTS; slot++) {
    kept_outcome k;
    if (pread(g.journal_fd, buf, sizeof buf, (off_t)slot * SLOT_BYTES) != SLOT_BYTES) break;
    if (buf[0] == '\0') continue;
    int ok = parse_slot(buf, &k) == 0;
    k.slot = slot;
    if (!ok || append(&k) < 0) {
      journal_write(slot, ""); /* unreadable, or no memory: re-queued, as without a journal */
      continue;
    }
    g.slot_used[slot] = 1;
  }
  size_t before = g.n;
  settle_all();
  int recorded = (int)(before - g.n);
  pthread_mutex_unlock(&g.mutex);
  return recorded;
}

int outcomes_open(const char *data_dir) {
  char path[1200];
  snprintf(path, sizeof path, "%s/outcomes.journal", data_dir);
  g.journal_fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0640);
  if (g.journal_fd < 0) return -1;
  off_t size = lseek(g.journal_fd, 0, SEEK_END);
  if (size < (off_t)JOURNAL_SLOTS * SLOT_BYTES) {
    /* Written, not only truncated: a sparse file would need blocks later. */
    char zero[SLOT_BYTES] = {0};
    for (off_t off = size - size % SLOT_BYTES; off < (off_t)JOURNAL_SLOTS * SLOT_BYTES;
         off += SLOT_BYTES)
      if (pwrite(g.journal_fd, zero, sizeof zero, off) != SLOT_BYTES) return -1;
  }
  return replay();
}

static void *retry_main(void *arg) {
  (void)arg;
  pthread_mutex_lock(&g.mutex);
  while (!g.stopping) {
    struct timespec until;
    clock_gettime(CLOCK_REALTIME, &until);
    until.tv_sec += 1;
    pthread_cond_timedwait(&g.cond, &g.mutex, &until);
    store_thread_refresh();
    settle_all();
  }
  pthread_mutex_unlock(&g.mutex);
  store_thread_done();
  return NULL;
}

int outcomes_start(void) {
  if (pthread_create(&g.thread, NULL, retry_main, NULL) != 0) return -1;
  g.running = 1;
  return 0;
}

void outcomes_stop(void) {
  if (g.running) {
    pthread_mutex_lock(&g.mutex);
    g.stopping = 1;
    pthread_cond_signal(&g.cond);
    pthread_mutex_unlock(&g.mutex);
    pthread_join(g.thread, NULL);
    g.running = 0;
  }
  pthread_mutex_lock(&g.mutex);
  settle_all();
  for (size_t i = 0; i < g.n; i++)
    log_error(g.v[i].id, "stopping with the job's outcome still not stored; %s",
              g.v[i].slot >= 0 ? "the next start records it from outcomes.journal"
                               : "the next start re-queues the job");
  free(g.v);
  g.v = NULL;
  g.n = g.cap = 0;
  atomic_store(&g.count, 0);
  pthread_mutex_unlock(&g.mutex);
  if (g.journal_fd >= 0) close(g.journal_fd);
  g.journal_fd = -1;
}
