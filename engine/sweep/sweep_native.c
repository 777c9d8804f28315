/*
** sweep_native: one angle on the native engine, with checkpoints (see
** sweep_native.h).
*/
#include "sweep_native.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "dem.h"
#include "dem_angle_measure.h"
#include "dem_frame.h"
#include "h5util.h"
#include "mono_clock.h"

#define CHUNK_WALL_S 0.25

typedef struct native_run {
  const cr_sweep_angle_job *job;
  dem_sim *sim;
  cr_dem_window *window;
  cr_dem_since_tilt *tilt;       /* since_tilt before the window opens */
  cr_sweep_angle_record rec;     /* grains and means once the window opens */
  char ckpt[CR_SWEEP_PATH_MAX + 32];
  double t_start, wall_before;   /* wall clock of this process, and before */
  double last_ckpt;
  long long chunk;
  cr_error *err;
} native_run;

static double wall_total(const native_run *r) {
  return r->wall_before + cr_mono_s() - r->t_start;
}

/* ------------------------------------------------------------- checkpoint */

static int hook_write(void *user, hid_t g, cr_error *err) {
  native_run *r = user;
  int rc = cr_h5_attr_int(g, "window_open", r->window != NULL) |
           cr_h5_attr_double(g, "wall_s", wall_total(r)) |
           cr_h5_attr_int(g, "grains", r->rec.n_grains) |
           cr_h5_attr_int(g, "mobile_grains", r->rec.n_mobile) |
           cr_h5_attr_double(g, "d_mean_m", r->rec.d_mean_m) |
           cr_h5_attr_double(g, "rho_kg_m3", r->rec.rho_kg_m3);
  if (rc) return cr_error_set(err, CR_EIO, "", "checkpoint: attribute write failed");
  if (!r->window) return cr_dem_since_tilt_put(g, r->tilt, err);
  hid_t w = cr_h5_group(g, "window");
  if (w < 0) return cr_error_set(err, CR_EIO, "", "checkpoint: group failed");
  rc = cr_dem_window_write_h5(r->window, w, err);
  H5Gclose(w);
  return rc ? err->code : 0;
}

static int hook_read(void *user, hid_t g, cr_error *err) {
  native_run *r = user;
  long long open = 0;
  int rc = cr_h5_read_attr_int(g, "window_open", &open) |
           cr_h5_read_attr_double(g, "wall_s", &r->wall_before) |
           cr_h5_read_attr_int(g, "grains", &r->rec.n_grains) |
           cr_h5_read_attr_int(g, "mobile_grains", &r->rec.n_mobile) |
           cr_h5_read_attr_double(g, "d_mean_m", &r->rec.d_mean_m) |
           cr_h5_read_attr_double(g, "rho_kg_m3", &r->rec.rho_kg_m3);
  if (rc) return cr_error_set(err, CR_EIO, "", "checkpoint: no sweep record");
  if (!open) return cr_dem_since_tilt_get(g, &r->tilt, err);
  hid_t w = H5Gopen2(g, "window", H5P_DEFAULT);
  if (w < 0) return cr_error_set(err, CR_EIO, "", "checkpoint: no window group");
  r->window = cr_dem_window_read_h5(w, err);
  H5Gclose(w);
  return r->window ? 0 : err->code;
}

static int write_checkpoint(native_run *r) {
  dem_checkpoint_hook hook = {hook_write, hook_read, r};
  r->last_ckpt = cr_mono_s();
  return dem_checkpoint_write(r->sim, r->ckpt, &hook, r->err) ? r->err->code : 0;
}

/* ------------------------------------------------------------- stepping */

static int observe(void *user, dem_sim *sim, cr_error *err) {
  native_run *r = user;
  cr_dem_frame f = cr_dem_frame_of_state(dem_sim_state(sim), dem_sim_time_s(sim), 1);
  return cr_dem_window_sample(r->window, &f, err) ? err->code : 0;
}

/* Before the window opens: the since-tilt samples only (no virial). */
static int observe_tilt(void *user, dem_sim *sim, cr_error *err) {
  native_run *r = user;
  cr_dem_frame f = cr_dem_frame_of_state(dem_sim_state(sim), dem_sim_time_s(sim), 0);
  return cr_dem_since_tilt_sample(r->tilt, &f, err) ? err->code : 0;
}

static void report(native_run *r, double chunk_wall, long long chunk_steps) {
  cr_sweep_angle_status *st = r->job->status;
  atomic_store(&st->step, dem_sim_step(r->sim));
  atomic_store(&st->wall_s, wall_total(r));
  if (chunk_wall > 1e-3 && chunk_steps > 0)
    atomic_store(&st->steps_per_s, (double)chunk_steps / chunk_wall);
}

/* Steps until the step counter reaches `until`, in chunks of about
** CHUNK_WALL_S, with checkpoints between chunks.  A cancel writes a last
** checkpoint before returning CR_ECANCELLED. */
static int run_until(native_run *r, long long until, const dem_observer *obs) {
  cr_run_ctx ctx = {.cancel = r->job->cancel};
  while (dem_sim_step(r->sim) < until) {
    long long n = until - dem_sim_step(r->sim);
    if (n > r->chunk) n = r->chunk;
    double t0 = cr_mono_s();
    int rc = dem_sim_run(r->sim, (long)n, obs, &ctx, r->err);
    double dt = cr_mono_s() - t0;
    report(r, dt, n);
    if (rc == CR_ECANCELLED) {
      cr_error keep = *r->err;
      cr_error_clear(r->err);
      if (write_checkpoint(r) != 0) cr_error_clear(r->err);
      *r->err = keep;
    }
    if (rc) return rc;
    if (dt < 0.5 * CHUNK_WALL_S && r->chunk < (1LL << 40)) r->chunk *= 2;
    else if (dt > 2 * CHUNK_WALL_S && r->chunk > 1) r->chunk /= 2;
    if (r->job->checkpoint_interval_s > 0 &&
        cr_mono_s() - r->last_ckpt >= r->job->checkpoint_interval_s &&
        (rc = write_checkpoint(r)) != 0)
      return rc;
  }
  return 0;
}

static int open_window(native_run *r) {
  const dem_state *s = dem_sim_state(r->sim);
  cr_dem_frame f = cr_dem_frame_of_state(s, dem_sim_time_s(r->sim), 0);
  if (cr_dem_frame_grain_means(&f, &r->rec.d_mean_m, &r->rec.rho_kg_m3) != 0)
    return cr_error_set(r->err, CR_EINVAL, "params.packing",
                        "the packing has no mobile (type 1) grains");
  r->rec.n_grains = (long long)s->n;
  r->rec.n_mobile = 0;
  for (size_t i = 0; i < s->n; i++) r->rec.n_mobile += s->type[i] != DEM_TYPE_FROZEN;
  r->window = cr_dem_angle_open_window(&r->job->angle, &f,
                                       dem_sim_params(r->sim)->floor_z_m, r->err);
  if (!r->window) return r->err->code;
  if (r->tilt) cr_dem_window_adopt_since_tilt(r->window, r->tilt);
  r->tilt = NULL;
  return 0;
}

static int start_sim(native_run *r) {
  const cr_sweep_angle_job *job = r->job;
  if (access(r->ckpt, F_OK) == 0) {
    dem_checkpoint_hook hook = {hook_write, hook_read, r};
    r->sim = dem_checkpoint_read(r->ckpt, (int)job->angle.sim.threads, &hook, r->err);
    if (r->sim &&
        cr_dem_angle_check_resumed(&job->angle, r->window, r->tilt, r->err) == 0) {
      r->rec.resumed = 1;
      return 0;
    }
    /* An unreadable checkpoint (e.g. from another build): start over. */
    dem_sim_destroy(r->sim);
    r->sim = NULL;
    cr_dem_window_destroy(r->window);
    r->window = NULL;
    cr_dem_since_tilt_destroy(r->tilt);
    r->tilt = NULL;
    r->wall_before = 0;
    cr_error_clear(r->err);
  }
  r->sim = cr_native_angle_start(job, r->err);
  if (!r->sim) return r->err->code;
  cr_dem_frame f = cr_dem_frame_of_state(dem_sim_state(r->sim),
                                         dem_sim_time_s(r->sim), 0);
  return cr_dem_angle_open_since_tilt(&job->angle, &f, &r->tilt, r->err);
}

dem_sim *cr_native_angle_start(const cr_sweep_angle_job *job, cr_error *err) {
  if (job->start_h5[0]) {
    /* a new run on the previous angle's state, as LAMMPS's next `run`
    ** after changing fix gravity: its first evaluation is a setup */
    dem_sim *sim = dem_checkpoint_read(job->start_h5, (int)job->angle.sim.threads,
                                       NULL, err);
    if (!sim) return NULL;
    dem_sim_restart_clock(sim);
    if (dem_sim_set_params(sim, &job->angle.sim, err) != 0) {
      dem_sim_destroy(sim);
      return NULL;
    }
    return sim;
  }
  dem_state s;
  if (dem_packing_read_h5(job->packing_h5, &s, err) != 0) return NULL;
  dem_sim *sim = dem_sim_create(&job->angle.sim, &s, err);
  if (!sim) dem_state_free(&s);
  return sim;
}

/* The chain's next angle starts from this (atomic: a kill leaves the old
** file or none, and result.h5 is written only after it). */
static int save_final(native_run *r) {
  if (!r->job->save_final) return 0;
  char path[CR_SWEEP_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/" CR_SWEEP_FINAL_STATE, r->job->dir);
  return dem_checkpoint_write(r->sim, path, NULL, r->err) ? r->err->code : 0;
}

/* The test hook: checkpoint at exactly at_step, lose lose_steps, stop. */
static int interrupt_here(native_run *r, const dem_observer *obs) {
  const cr_sweep_interrupt *in = &r->job->interrupt;
  int rc = write_checkpoint(r);
  if (rc) return rc;
  cr_run_ctx ctx = {.cancel = r->job->cancel};
  long long lose = in->lose_steps;
  long long left = r->job->angle.steps - dem_sim_step(r->sim);
  if (lose > left) lose = left;
  if (lose > 0 && (rc = dem_sim_run(r->sim, (long)lose, obs, &ctx, r->err)) != 0)
    return rc;
  return cr_error_set(r->err, CR_ECANCELLED, "", "interrupted by the test hook at "
                      "step %lld", in->at_step);
}

static int run_all(native_run *r) {
  const cr_dem_angle_spec *a = &r->job->angle;
  int rc = start_sim(r);
  if (rc) return rc;
  r->last_ckpt = cr_mono_s();
  atomic_store(&r->job->status->total_steps, a->steps);
  long long w0 = a->steps - a->measure.average_last_steps;
  long long stop = r->job->interrupt.at_step;
  int interrupt = stop > dem_sim_step(r->sim) && stop < a->steps;
  dem_observer obs = {.every = (long)a->measure.sample_every, .need_virial = 1,
                      .fn = observe, .user = r};
  dem_observer tilt = {.every = (long)a->measure.sample_every, .need_virial = 0,
                       .fn = observe_tilt, .user = r};
  const dem_observer *before = r->tilt ? &tilt : NULL;
  if (!r->window) {
    long long to = interrupt && stop < w0 ? stop : w0;
    if ((rc = run_until(r, to, before)) != 0) return rc;
    if (interrupt && stop < w0) return interrupt_here(r, before);
    if ((rc = open_window(r)) != 0) return rc;
  }
  if (interrupt && stop > dem_sim_step(r->sim)) {
    if ((rc = run_until(r, stop, &obs)) != 0) return rc;
    return interrupt_here(r, &obs);
  }
  if ((rc = run_until(r, a->steps, &obs)) != 0) return rc;
  return save_final(r);
}

int cr_native_angle_run(const cr_sweep_angle_job *job,
                        cr_sweep_angle_record *rec, cr_dem_window **window,
                        cr_error *err) {
  *window = NULL;
  native_run r;
  memset(&r, 0, sizeof r);
  r.job = job;
  r.err = err;
  r.chunk = 64;
  r.t_start = cr_mono_s();
  snprintf(r.ckpt, sizeof r.ckpt, "%s/checkpoint.h5", job->dir);
  int rc = run_all(&r);
  /* the angle's last state, exported as LAMMPS data and dump files by the
  ** daemon (sweep_result.c copies it into the result) */
  if (rc == 0) {
    char path[CR_SWEEP_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/" CR_SWEEP_END_STATE, job->dir);
    rc = dem_packing_write_h5(path, dem_sim_state(r.sim), err) ? err->code : 0;
  }
  if (rc == 0) {
    snprintf(r.rec.engine, sizeof r.rec.engine, "native");
    r.rec.steps = dem_sim_step(r.sim);
    r.rec.timestep_s = dem_sim_timestep(r.sim);
    r.rec.sim_time_s = dem_sim_time_s(r.sim);
    r.rec.wall_s = wall_total(&r);
    r.rec.floor_z_m = dem_sim_params(r.sim)->floor_z_m;
    *rec = r.rec;
    *window = r.window;
    r.window = NULL;
  }
  dem_sim_destroy(r.sim);
  cr_dem_window_destroy(r.window);
  cr_dem_since_tilt_destroy(r.tilt);
  return rc;
}
