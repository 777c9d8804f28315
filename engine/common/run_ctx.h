/*
** cr_run_ctx: what a running engine may know about the world outside it.
**
** Engines stay pure computation; the caller (a daemon worker, `creepd run`, a
** test) hands them this small record: a progress callback (and a detailed
** one for kinds with structured progress), a cancel flag that the engine
** polls at safe points (at least every ~100 ms of work so that a cancel
** lands within a second), a thread count, an optional directory for
** checkpoints, the kind's own settings and the host's services.  All fields
** may be zero/NULL.
*/
#ifndef CR_RUN_CTX_H
#define CR_RUN_CTX_H

#include <jansson.h>
#include <stdatomic.h>

struct cr_kind_host;

typedef void (*cr_progress_fn)(void *user, double fraction, const char *message);
/* Structured progress (a sweep's angles), stored and served with the job in
** place of the plain progress from then on.  eta_s < 0: unknown.  detail is
** borrowed (NULL: none); the callee copies what it keeps. */
typedef void (*cr_progress_detail_fn)(void *user, double fraction, const char *message,
                                      double eta_s, const json_t *detail);

typedef struct cr_run_ctx {
  cr_progress_fn progress;       /* may be NULL */
  void *progress_user;
  const atomic_int *cancel;      /* non-zero: stop at the next safe point */
  int threads;                   /* 0 or 1: serial */
  const char *checkpoint_dir;    /* NULL: no checkpoints */
  double checkpoint_interval_s;  /* wall-clock seconds between checkpoints */
  cr_progress_detail_fn progress_detail; /* may be NULL; gets progress_user */
  const void *config;            /* the kind's configure() result; NULL: defaults */
  const struct cr_kind_host *host; /* NULL: no host services */
} cr_run_ctx;

static inline int cr_run_cancelled(const cr_run_ctx *ctx) {
  return ctx && ctx->cancel && atomic_load(ctx->cancel) != 0;
}

static inline void cr_run_progress(const cr_run_ctx *ctx, double fraction,
                                   const char *message) {
  if (ctx && ctx->progress) ctx->progress(ctx->progress_user, fraction, message);
}

static inline void cr_run_progress_detail(const cr_run_ctx *ctx, double fraction,
                                          const char *message, double eta_s,
                                          const json_t *detail) {
  if (ctx && ctx->progress_detail)
    ctx->progress_detail(ctx->progress_user, fraction, message, eta_s, detail);
}

#endif
