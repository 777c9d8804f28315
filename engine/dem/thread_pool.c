/*
** thread_pool: team of pthreads with a spin-then-sleep barrier
** (thread_pool.h).
*/
#include "thread_pool.h"

#include <pthread.h>
#include <stdatomic.h>
#include <sched.h>
#include <stdlib.h>

/* A barrier spins briefly (a step's phases take tens of microseconds), then
** yields (the partner may be waiting for this very core on a busy machine),
** then sleeps.  Long pure spinning made 2 threads slower than 1 whenever
** the machine had only one core free.  The yield phase is long (up to about
** a millisecond): sleeping on the condition variable costs a futex wake of
** tens of microseconds on this VM, and with only 32 yields 2 threads ran
** 10% slower at 2k grains (1.41e7 against 1.56e7 particle-steps/s); yielding
** costs nothing when the partner shares the core (measured equal with both
** threads pinned to one core, and with the other core busy). */
#define SPIN_ROUNDS 256
#define YIELD_ROUNDS 1024

typedef struct barrier {
  atomic_int count;
  atomic_int gen;
  int n;
  pthread_mutex_t mu;
  pthread_cond_t cv;
} barrier;

struct dem_pool {
  int n;
  pthread_t *threads;
  barrier start, bar;
  dem_pool_fn fn;
  void *arg;
  int quit;
};

static inline void cpu_relax(void) {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

static void barrier_init(barrier *b, int n) {
  atomic_init(&b->count, 0);
  atomic_init(&b->gen, 0);
  b->n = n;
  pthread_mutex_init(&b->mu, NULL);
  pthread_cond_init(&b->cv, NULL);
}

static void barrier_destroy(barrier *b) {
  pthread_mutex_destroy(&b->mu);
  pthread_cond_destroy(&b->cv);
}

/* spin: how long to spin before sleeping (0 for the idle start barrier). */
static void barrier_wait(barrier *b, int spin) {
  int g = atomic_load(&b->gen);
  if (atomic_fetch_add(&b->count, 1) == b->n - 1) {
    atomic_store(&b->count, 0);
    pthread_mutex_lock(&b->mu);
    atomic_fetch_add(&b->gen, 1);
    pthread_cond_broadcast(&b->cv);
    pthread_mutex_unlock(&b->mu);
    return;
  }
  for (int k = 0; k < spin; k++) {
    if (atomic_load(&b->gen) != g) return;
    cpu_relax();
  }
  for (int k = 0; spin && k < YIELD_ROUNDS; k++) {
    if (atomic_load(&b->gen) != g) return;
    sched_yield();
  }
  pthread_mutex_lock(&b->mu);
  while (atomic_load(&b->gen) == g) pthread_cond_wait(&b->cv, &b->mu);
  pthread_mutex_unlock(&b->mu);
}

typedef struct worker_arg {
  dem_pool *pool;
  int tid;
} worker_arg;

static void *worker_main(void *p) {
  worker_arg wa = *(worker_arg *)p;
  free(p);
  dem_pool *pool = wa.pool;
  for (;;) {
    barrier_wait(&pool->start, 0);
    if (pool->quit) break;
    pool->fn(pool->arg, wa.tid);
    barrier_wait(&pool->bar, SPIN_ROUNDS);
  }
  return NULL;
}

dem_pool *dem_pool_create(int nthreads) {
  if (nthreads < 1) nthreads = 1;
  dem_pool *pool = calloc(1, sizeof *pool);
  if (!pool) return NULL;
  pool->n = nthreads;
  barrier_init(&pool->start, nthreads);
  barrier_init(&pool->bar, nthreads);
  if (nthreads == 1) return pool;
  pool->threads = calloc((size_t)nthreads, sizeof *pool->threads);
  if (!pool->threads) goto fail;
  for (int t = 1; t < nthreads; t++) {
    worker_arg *wa = malloc(sizeof *wa);
    if (!wa) goto fail_started;
    wa->pool = pool;
    wa->tid = t;
    if (pthread_create(&pool->threads[t], NULL, worker_main, wa) != 0) {
      free(wa);
      goto fail_started;
    }
    continue;
  fail_started:
    /* Tell the started ones to quit: they wait on a barrier sized for the
    ** full team, so shrink it to the threads that exist. */
    pool->quit = 1;
    pool->start.n = t;
    barrier_wait(&pool->start, 0);
    for (int k = 1; k < t; k++) pthread_join(pool->threads[k], NULL);
    goto fail;
  }
  return pool;
fail:
  barrier_destroy(&pool->start);
  barrier_destroy(&pool->bar);
  free(pool->threads);
  free(pool);
  return NULL;
}

void dem_pool_destroy(dem_pool *pool) {
  if (!pool) return;
  if (pool->n > 1) {
    pool->quit = 1;
    barrier_wait(&pool->start, 0);
    for (int t = 1; t < pool->n; t++) pthread_join(pool->threads[t], NULL);
  }
  barrier_destroy(&pool->start);
  barrier_destroy(&pool->bar);
  free(pool->threads);
  free(pool);
}

int dem_pool_size(const dem_pool *pool) { return pool ? pool->n : 1; }

void dem_pool_run(dem_pool *pool, dem_pool_fn fn, void *arg) {
  if (pool->n == 1) {
    fn(arg, 0);
    return;
  }
  pool->fn = fn;
  pool->arg = arg;
  barrier_wait(&pool->start, 0);
  fn(arg, 0);
  barrier_wait(&pool->bar, SPIN_ROUNDS);
}

void dem_pool_barrier(dem_pool *pool) {
  if (pool->n > 1) barrier_wait(&pool->bar, SPIN_ROUNDS);
}
