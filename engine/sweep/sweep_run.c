/*
** sweep_run: the orchestration of a sweep: work directory, packing, angle
** workers, progress, cancel, results (see sweep_run.h).
*/
#include "sweep_run.h"

#include <dirent.h>
#include <errno.h>
#include <libgen.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "atomic_file.h"
#include "lammps_backend.h"
#include "sweep_angle.h"
#include "sweep_collapse.h"
#include "sweep_native.h"
#include "sweep_packing.h"
#include "sweep_progress.h"
#include "sweep_result.h"
#include "mono_clock.h"
#include "file_tree.h"

#define REPORT_EVERY_S 0.2
#define DEFAULT_CHECKPOINT_S 300.0

static pthread_mutex_t hooks_mutex = PTHREAD_MUTEX_INITIALIZER;
static cr_sweep_test_hooks hooks;

void cr_sweep_set_test_hooks(const cr_sweep_test_hooks *h) {
  pthread_mutex_lock(&hooks_mutex);
  if (h) hooks = *h;
  else memset(&hooks, 0, sizeof hooks);
  pthread_mutex_unlock(&hooks_mutex);
}

static cr_sweep_test_hooks get_hooks(void) {
  pthread_mutex_lock(&hooks_mutex);
  cr_sweep_test_hooks h = hooks;
  pthread_mutex_unlock(&hooks_mutex);
  return h;
}

typedef struct slot {
  cr_sweep_angle_job job;
  cr_sweep_angle_status status;
  cr_dem_angle_result result;
  int done;
  char error[1024];
} slot;

typedef struct sweep_run {
  cr_sweep_spec *spec;
  const json_t *params;
  const cr_run_ctx *ctx;
  cr_sweep_limits limits;
  cr_sweep_test_hooks hooks;
  char work[CR_SWEEP_PATH_MAX];
  int work_is_ours;
  char packing_h5[CR_SWEEP_PATH_MAX + 32], packing_data[CR_SWEEP_PATH_MAX + 32];
  dem_state packing;
  cr_dem_prepare_report prep;
  int prepared_now;
  size_t n;
  slot *slots;
  atomic_size_t next;
  atomic_int local_cancel;
  const atomic_int *cancel;
  int workers;
  atomic_int workers_left;
  double t0, last_report;
  cr_sweep_angle_progress *progress;
} sweep_run;

static int cancelled(const sweep_run *r) { return atomic_load(r->cancel) != 0; }

/* ------------------------------------------------------------- files */

/* Removes what this kind keeps in the work directory. */
static void clear_work(const sweep_run *r) {
  DIR *d = opendir(r->work);
  if (!d) return;
  struct dirent *e;
  while ((e = readdir(d))) {
    int mine = strncmp(e->d_name, "angle-", 6) == 0 ||
               strncmp(e->d_name, "packing.", 8) == 0 ||
               strncmp(e->d_name, "sweep.json", 10) == 0;
    if (!mine) continue;
    char path[CR_SWEEP_PATH_MAX + 300];
    snprintf(path, sizeof path, "%s/%s", r->work, e->d_name);
    cr_remove_tree(path);
  }
  closedir(d);
}

static int setup_work(sweep_run *r, const char *h5_path, cr_error *err) {
  const char *dir = r->ctx ? r->ctx->checkpoint_dir : NULL;
  int w = dir && dir[0] ? snprintf(r->work, sizeof r->work, "%s", dir)
                        : snprintf(r->work, sizeof r->work, "%s.work", h5_path);
  r->work_is_ours = !(dir && dir[0]);
  if (w < 0 || (size_t)w >= sizeof r->work - 64)
    return cr_error_set(err, CR_EIO, "", "work directory path too long");
  if (cr_mkdir_p(r->work) < 0)
    return cr_error_set(err, CR_EIO, "", "cannot create %s: %s", r->work, strerror(errno));
  char manifest[CR_SWEEP_PATH_MAX + 32];
  snprintf(manifest, sizeof manifest, "%s/sweep.json", r->work);
  json_t *old = json_load_file(manifest, 0, NULL);
  int same = old && json_equal(old, r->params);
  json_decref(old);
  if (same) return 0;
  /* Another sweep's (or no) state: start clean. */
  clear_work(r);
  char *text = json_dumps(r->params, JSON_COMPACT | JSON_SORT_KEYS);
  int rc = text ? cr_file_write_atomic(manifest, text, strlen(text)) : -1;
  free(text);
  if (rc < 0) return cr_error_set(err, CR_EIO, "", "cannot write %s", manifest);
  return 0;
}

/* ------------------------------------------------------------- progress */

static const char *state_name(int s) {
  switch (s) {
  case CR_ANGLE_RUNNING: return "running";
  case CR_ANGLE_DONE: return "done";
  case CR_ANGLE_FAILED: return "failed";
  case CR_ANGLE_CANCELLED: return "cancelled";
  default: return "pending";
  }
}

static void report(sweep_run *r, const char *phase, double prep_fraction, int force) {
  double t = cr_mono_s();
  if (!force && t - r->last_report < REPORT_EVERY_S) return;
  r->last_report = t;
  const cr_sweep_spec *s = r->spec;
  double prep_steps = (double)s->d.settle_steps * (s->packing == CR_SWEEP_PACKING_PREPARE);
  double total = prep_steps, done = prep_steps * prep_fraction, rate_sum = 0;
  size_t rated = 0, unfinished = 0;
  for (size_t k = 0; k < r->n; k++) {
    const slot *sl = &r->slots[k];
    cr_sweep_angle_progress *a = &r->progress[k];
    int st = atomic_load(&sl->status.state);
    cr_sweep_spec_run_pair(s, k, &a->theta_deg, &a->perturbation_m);
    a->state = state_name(st);
    a->steps = s->d.run_steps;
    a->step = st == CR_ANGLE_DONE ? a->steps : atomic_load(&sl->status.step);
    a->fraction = a->steps ? (double)a->step / (double)a->steps : 0;
    a->steps_per_s = atomic_load(&sl->status.steps_per_s);
    a->wall_s = atomic_load(&sl->status.wall_s);
    total += (double)a->steps;
    done += (double)a->step;
    if (a->steps_per_s > 0) rate_sum += a->steps_per_s, rated++;
    if (st != CR_ANGLE_DONE && st != CR_ANGLE_FAILED) unfinished++;
  }
  cr_sweep_progress p = {.phase = phase, .fraction = total > 0 ? done / total : 0,
                         .eta_s = -1, .workers = r->workers,
                         .several_amplitudes = s->n_perturbation > 1, .n = r->n,
                         .angles = r->progress};
  if (rated && unfinished) {
    double parallel = (double)(unfinished < (size_t)r->workers ? unfinished : (size_t)r->workers);
    p.eta_s = (total - done) / (rate_sum / (double)rated * parallel);
  } else if (!unfinished && strcmp(phase, "preparing")) {
    p.eta_s = 0;
  }
  char msg[2048];
  cr_sweep_progress_message(&p, msg, sizeof msg);
  cr_run_progress(r->ctx, p.fraction, msg);
  if (r->ctx && r->ctx->progress_detail) {
    char detail_msg[CR_SWEEP_DETAIL_MESSAGE_MAX];
    cr_sweep_progress_message(&p, detail_msg, sizeof detail_msg);
    json_t *detail = cr_sweep_progress_detail(&p); /* NULL: the host clears it */
    cr_run_progress_detail(r->ctx, p.fraction, detail_msg, p.eta_s, detail);
    json_decref(detail);
  }
}

static void prep_progress(void *user, double fraction, const char *message) {
  (void)message;
  report(user, "preparing", fraction, 0);
}

/* ------------------------------------------------------------- packing */

static int write_packing_data(sweep_run *r, cr_error *err) {
  if (r->spec->engine != CR_SWEEP_ENGINE_LAMMPS || access(r->packing_data, F_OK) == 0)
    return 0;
  return dem_lammps_data_write(r->packing_data, &r->packing,
                               "creepd dem_sweep packing", err) ? err->code : 0;
}

/* Wall-clock seconds between checkpoints: the spec's, else the daemon's. */
static double checkpoint_interval(const sweep_run *r) {
  double interval = r->spec->checkpoint_interval_s;
  if (interval > 0) return interval;
  return r->ctx && r->ctx->checkpoint_interval_s > 0 ? r->ctx->checkpoint_interval_s
                                                     : DEFAULT_CHECKPOINT_S;
}

static int stage_packing(sweep_run *r, cr_error *err) {
  snprintf(r->packing_h5, sizeof r->packing_h5, "%s/packing.h5", r->work);
  snprintf(r->packing_data, sizeof r->packing_data, "%s/packing.data", r->work);
  if (access(r->packing_h5, F_OK) == 0 &&
      dem_packing_read_h5(r->packing_h5, &r->packing, err) == 0)
    return write_packing_data(r, err);
  cr_error_clear(err);
  int rc;
  if (r->spec->packing == CR_SWEEP_PACKING_PREPARE) {
    cr_run_ctx pctx = {.progress = prep_progress, .progress_user = r,
                       .cancel = r->cancel, .threads = (int)r->spec->threads_per_angle,
                       .checkpoint_dir = r->work,
                       .checkpoint_interval_s = checkpoint_interval(r)};
    rc = cr_sweep_packing_prepare(r->spec, &pctx, &r->packing, &r->prep, err);
    r->prepared_now = rc == 0;
  } else {
    rc = cr_sweep_packing_path(r->spec, r->ctx ? r->ctx->host : NULL, err);
    if (rc == 0)
      rc = cr_sweep_packing_load(r->spec->packing_path, "params.packing", &r->packing, err);
    if (rc) rc = err->code;
  }
  if (rc) return rc;
  if (dem_packing_write_h5_walls(r->packing_h5, &r->packing, r->spec->side_walls.type,
                                 err) != 0)
    return err->code;
  char ckpt[CR_SWEEP_PATH_MAX + 64];
  snprintf(ckpt, sizeof ckpt, "%s/" CR_DEM_PREPARE_CHECKPOINT, r->work);
  unlink(ckpt); /* the packing is stored: the preparation is over */
  return write_packing_data(r, err);
}

/* ------------------------------------------------------------- angles */

/* tilt.chain: run k starts from the previous run's final state, and keeps
** its own when a run follows it. */
static void chain_links(sweep_run *r, size_t k) {
  cr_sweep_angle_job *j = &r->slots[k].job;
  size_t prev = cr_sweep_spec_prev_run(r->spec, k);
  j->start_h5[0] = 0;
  if (prev != (size_t)-1)
    snprintf(j->start_h5, sizeof j->start_h5, "%s/" CR_SWEEP_FINAL_STATE,
             r->slots[prev].job.dir);
  j->save_final = r->spec->tilt.chain != CR_SWEEP_CHAIN_NONE &&
                  k + r->spec->n_perturbation < r->n;
}

static void setup_slots(sweep_run *r) {
  double interval = checkpoint_interval(r);
  for (size_t k = 0; k < r->n; k++) {
    slot *sl = &r->slots[k];
    cr_sweep_angle_job *j = &sl->job;
    j->spec = r->spec;
    cr_sweep_angle_spec_of(r->spec, k, &j->angle);
    j->limits = &r->limits;
    j->index = k;
    snprintf(j->dir, sizeof j->dir, "%s/angle-%03zu", r->work, k);
    j->packing_h5 = r->packing_h5;
    j->packing_data = r->packing_data;
    j->checkpoint_interval_s = interval;
    j->cancel = r->cancel;
    j->status = &sl->status;
    if (r->hooks.interrupt_at_step > 0 &&
        (r->hooks.interrupt_run == (size_t)-1 || r->hooks.interrupt_run == k)) {
      j->interrupt.at_step = r->hooks.interrupt_at_step;
      j->interrupt.lose_steps = r->hooks.interrupt_lose_steps;
    }
    atomic_store(&sl->status.total_steps, r->spec->d.run_steps);
    chain_links(r, k);
  }
}

/* A finished angle from an earlier attempt. */
static void load_finished(sweep_run *r, slot *sl) {
  cr_sweep_angle_record rec;
  cr_dem_window *w;
  cr_error e;
  cr_error_clear(&e);
  if (cr_sweep_angle_load(sl->job.dir, &rec, &w, &e) != 0) return;
  if (cr_sweep_angle_result(&sl->job.angle, &rec, w, &sl->result, &e) == 0) {
    sl->done = 1;
    atomic_store(&sl->status.state, CR_ANGLE_DONE);
    atomic_store(&sl->status.step, rec.steps);
    atomic_store(&sl->status.wall_s, rec.wall_s);
  }
  cr_dem_window_destroy(w);
  (void)r;
}

static void note_failure(slot *sl, const cr_error *e) {
  snprintf(sl->error, sizeof sl->error, "%s", e->message[0] ? e->message : "failed");
  char path[CR_SWEEP_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/error.txt", sl->job.dir);
  cr_file_write_atomic(path, sl->error, strlen(sl->error));
}

static void run_slot(sweep_run *r, slot *sl) {
  cr_sweep_backend backend = r->spec->engine == CR_SWEEP_ENGINE_LAMMPS
                                 ? cr_lammps_angle_run
                                 : cr_native_angle_run;
  cr_error e;
  cr_error_clear(&e);
  atomic_store(&sl->status.state, CR_ANGLE_RUNNING);
  int rc = cr_mkdir_p(sl->job.dir) < 0
               ? cr_error_set(&e, CR_EIO, "", "cannot create %s", sl->job.dir)
               : 0;
  cr_sweep_angle_record rec;
  cr_dem_window *w = NULL;
  if (rc == 0) rc = backend(&sl->job, &rec, &w, &e);
  if (rc == 0) {
    /* Commit the finished angle before dropping its checkpoint. */
    rc = cr_sweep_angle_save(sl->job.dir, &rec, w, &e);
    char ckpt[CR_SWEEP_PATH_MAX + 32];
    snprintf(ckpt, sizeof ckpt, "%s/checkpoint.h5", sl->job.dir);
    if (rc == 0) unlink(ckpt);
  }
  if (rc == 0) rc = cr_sweep_angle_result(&sl->job.angle, &rec, w, &sl->result, &e);
  cr_dem_window_destroy(w);
  if (rc == 0) {
    sl->done = 1;
    atomic_store(&sl->status.step, rec.steps);
    atomic_store(&sl->status.wall_s, rec.wall_s);
    atomic_store(&sl->status.state, CR_ANGLE_DONE);
  } else if (rc == CR_ECANCELLED) {
    atomic_store(&sl->status.state, CR_ANGLE_CANCELLED);
  } else {
    note_failure(sl, &e);
    atomic_store(&sl->status.state, CR_ANGLE_FAILED);
  }
  (void)r;
}

/* Work items: every run on its own, or with tilt.chain one chain per
** amplitude (its runs one after another, in the order of theta_deg). */
static size_t items(const sweep_run *r) {
  return r->spec->tilt.chain != CR_SWEEP_CHAIN_NONE ? r->spec->n_perturbation : r->n;
}

/* The runs of chain a after a failed one cannot start: they fail too. */
static void chain_broken(sweep_run *r, size_t from, const slot *failed) {
  for (size_t k = from; k < r->n; k += r->spec->n_perturbation) {
    slot *sl = &r->slots[k];
    snprintf(sl->error, sizeof sl->error,
             "not run: the previous angle of its chain (theta %.6g deg) failed",
             failed->job.angle.sim.theta_deg);
    atomic_store(&sl->status.state, CR_ANGLE_FAILED);
  }
}

static void run_chain(sweep_run *r, size_t a) {
  for (size_t k = a; k < r->n && !cancelled(r); k += r->spec->n_perturbation) {
    slot *sl = &r->slots[k];
    if (sl->done) continue;
    run_slot(r, sl);
    if (sl->done) continue;
    if (atomic_load(&sl->status.state) == CR_ANGLE_FAILED)
      chain_broken(r, k + r->spec->n_perturbation, sl);
    return;
  }
}

static int item_done(const sweep_run *r, size_t i) {
  if (r->spec->tilt.chain == CR_SWEEP_CHAIN_NONE) return r->slots[i].done;
  for (size_t k = i; k < r->n; k += r->spec->n_perturbation)
    if (!r->slots[k].done) return 0;
  return 1;
}

static void *worker(void *arg) {
  sweep_run *r = arg;
  int chained = r->spec->tilt.chain != CR_SWEEP_CHAIN_NONE;
  while (!cancelled(r)) {
    size_t i = atomic_fetch_add(&r->next, 1);
    if (i >= items(r)) break;
    if (item_done(r, i)) continue;
    if (chained) run_chain(r, i);
    else run_slot(r, &r->slots[i]);
  }
  atomic_fetch_sub(&r->workers_left, 1);
  return NULL;
}

static int run_angles(sweep_run *r, cr_error *err) {
  size_t todo = 0;
  for (size_t i = 0; i < items(r); i++) todo += !item_done(r, i);
  int want = r->ctx && r->ctx->threads > 0 ? r->ctx->threads : 1;
  r->workers = todo < (size_t)want ? (int)todo : want;
  if (r->workers < 1) return 0;
  pthread_t *th = calloc((size_t)r->workers, sizeof *th);
  if (!th) return cr_error_set(err, CR_ENOMEM, "", "out of memory");
  int started = 0;
  atomic_store(&r->workers_left, r->workers);
  for (int i = 0; i < r->workers; i++)
    if (pthread_create(&th[i], NULL, worker, r) == 0) started++;
    else atomic_fetch_sub(&r->workers_left, 1);
  while (atomic_load(&r->workers_left) > 0) {
    struct timespec nap = {0, 50 * 1000 * 1000};
    nanosleep(&nap, NULL);
    report(r, "running", 1, 0);
  }
  for (int i = 0; i < started; i++) pthread_join(th[i], NULL);
  free(th);
  if (!started) return cr_error_set(err, CR_EINTERNAL, "", "cannot start angle workers");
  return 0;
}

/* ------------------------------------------------------------- results */

static int write_results(sweep_run *r, const char *h5_path, int partial,
                         json_t **result, cr_error *err) {
  const cr_sweep_spec *s = r->spec;
  cr_sweep_run_outcome *runs = calloc(r->n ? r->n : 1, sizeof *runs);
  const cr_dem_angle_result **res = calloc(r->n ? r->n : 1, sizeof *res);
  cr_sweep_collapse *col = calloc(s->n_perturbation, sizeof *col);
  int rc = runs && res && col ? 0 : cr_error_set(err, CR_ENOMEM, "", "out of memory");
  for (size_t k = 0; rc == 0 && k < r->n; k++) {
    slot *sl = &r->slots[k];
    runs[k] = (cr_sweep_run_outcome){
        .done = sl->done, .state = state_name(atomic_load(&sl->status.state)),
        .error = sl->error[0] ? sl->error : NULL, .res = &sl->result,
        .angle = &sl->job.angle,
        .engine = s->engine == CR_SWEEP_ENGINE_LAMMPS ? "lammps" : "native",
        .wall_s = atomic_load(&sl->status.wall_s), .dir = sl->job.dir};
    res[k] = sl->done ? &sl->result : NULL;
  }
  size_t n_col = 0;
  for (size_t i = 0; rc == 0 && i < s->n_perturbation; i++, n_col++)
    rc = cr_sweep_collapse_compute(s, s->perturbation_m[i], res, &col[i], err);
  if (rc == 0) {
    cr_sweep_outcome o = {.spec = s, .params = r->params, .n = r->n, .runs = runs,
                          .n_collapses = n_col, .collapses = col,
                          .packing = &r->packing,
                          .prep = r->prepared_now ? &r->prep : NULL,
                          .wall_s = cr_mono_s() - r->t0, .partial = partial};
    rc = cr_sweep_result_write_h5(h5_path, &o, err);
    if (rc == 0) {
      *result = cr_sweep_result_json(&o);
      if (!*result) rc = cr_error_set(err, CR_ENOMEM, "", "out of memory");
    }
  }
  for (size_t i = 0; col && i < n_col; i++) cr_sweep_collapse_free(&col[i]);
  free(col);
  free(res);
  free(runs);
  return rc;
}

/* The packing next to the result, for download and reuse by id. */
static void keep_packing(const sweep_run *r, const char *h5_path) {
  char *copy = strdup(h5_path);
  if (!copy) return;
  char path[CR_SWEEP_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/packing.h5", dirname(copy));
  free(copy);
  cr_error e;
  cr_error_clear(&e);
  dem_packing_write_h5_walls(path, &r->packing, r->spec->side_walls.type, &e);
}

/* Success when at least one angle finished; else the first angle's error. */
static int outcome_code(const sweep_run *r, cr_error *err) {
  int stopped = cancelled(r);
  for (size_t k = 0; k < r->n; k++)
    stopped |= atomic_load(&r->slots[k].status.state) == CR_ANGLE_CANCELLED;
  if (stopped) return cr_error_set(err, CR_ECANCELLED, "", "cancelled");
  size_t done = 0;
  const slot *first_failed = NULL;
  for (size_t k = 0; k < r->n; k++) {
    done += r->slots[k].done;
    if (!r->slots[k].done && !first_failed) first_failed = &r->slots[k];
  }
  if (done > 0 || !first_failed) return 0;
  return cr_error_set(err, CR_EIO, "", "every angle failed; theta %.6g deg: %s",
                      first_failed->job.angle.sim.theta_deg, first_failed->error);
}

static void free_run(sweep_run *r) {
  for (size_t k = 0; r->slots && k < r->n; k++)
    if (r->slots[k].done) cr_dem_angle_result_free(&r->slots[k].result);
  free(r->slots);
  free(r->progress);
  dem_state_free(&r->packing);
}

int cr_sweep_run(cr_sweep_spec *spec, const json_t *params,
                 const cr_run_ctx *ctx, const char *h5_path, json_t **result,
                 cr_error *err) {
  *result = NULL;
  sweep_run r;
  memset(&r, 0, sizeof r);
  r.spec = spec;
  r.params = params;
  r.ctx = ctx;
  r.t0 = cr_mono_s();
  r.cancel = ctx && ctx->cancel ? ctx->cancel : &r.local_cancel;
  r.hooks = get_hooks();
  cr_sweep_limits_get(ctx ? ctx->config : NULL, &r.limits);
  r.n = cr_sweep_spec_runs(spec);
  r.slots = calloc(r.n, sizeof *r.slots);
  r.progress = calloc(r.n, sizeof *r.progress);
  if (!r.slots || !r.progress) {
    free_run(&r);
    return cr_error_set(err, CR_ENOMEM, "", "out of memory");
  }
  int rc = setup_work(&r, h5_path, err);
  if (rc == 0) rc = stage_packing(&r, err);
  if (rc == 0) {
    setup_slots(&r);
    for (size_t k = 0; k < r.n; k++) load_finished(&r, &r.slots[k]);
    rc = run_angles(&r, err);
  }
  int code = rc ? rc : outcome_code(&r, err);
  size_t done = 0;
  for (size_t k = 0; k < r.n; k++) done += r.slots[k].done;
  if (code == 0 || (code == CR_ECANCELLED && done > 0)) {
    report(&r, "writing", 1, 1);
    cr_error werr;
    cr_error_clear(&werr);
    int wrc = write_results(&r, h5_path, code != 0, result, &werr);
    if (wrc && code == 0) {
      *err = werr;
      code = wrc;
    }
  }
  if (code == 0) {
    keep_packing(&r, h5_path);
    report(&r, "done", 1, 1);
    if (!r.hooks.keep_work) {
      clear_work(&r);
      if (r.work_is_ours) rmdir(r.work);
    }
  }
  free_run(&r);
  return code;
}
