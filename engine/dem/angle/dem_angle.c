/*
** dem_angle: run, measure and analyse one inclination (see dem_angle.h).
*/
#include "dem_angle.h"

#include <string.h>
#include <time.h>
#include <unistd.h>

#include "dem_frame.h"
#include "h5util.h"
#include "window.h"

typedef struct angle_run {
  const cr_dem_angle_spec *spec;
  const cr_run_ctx *ctx;
  cr_run_ctx quiet;          /* ctx without progress (the engine's is per run) */
  dem_sim *sim;
  cr_dem_window *win;        /* NULL until the window opens */
  cr_dem_since_tilt *tilt;   /* since_tilt before the window opens (then
                             ** the window owns it); NULL otherwise */
  const char *ckpt;
  double last_ckpt_wall;
  cr_error *err;
} angle_run;

static double wall_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- checkpoint hook: the window accumulator in /user/window */

static int hook_write(void *user, hid_t group, cr_error *err) {
  angle_run *r = user;
  if (cr_h5_attr_int(group, "window_open", r->win != NULL) != 0)
    return cr_error_set(err, CR_EIO, "", "checkpoint: attribute write failed");
  if (!r->win) return cr_dem_since_tilt_put(group, r->tilt, err);
  hid_t g = cr_h5_group(group, "window");
  if (g < 0) return cr_error_set(err, CR_EIO, "", "checkpoint: group failed");
  int rc = cr_dem_window_write_h5(r->win, g, err);
  H5Gclose(g);
  return rc ? err->code : 0;
}

static int hook_read(void *user, hid_t group, cr_error *err) {
  angle_run *r = user;
  long long open = 0;
  if (cr_h5_read_attr_int(group, "window_open", &open) != 0)
    return cr_error_set(err, CR_EIO, "", "checkpoint: no window record");
  if (!open) return cr_dem_since_tilt_get(group, &r->tilt, err);
  hid_t g = H5Gopen2(group, "window", H5P_DEFAULT);
  if (g < 0) return cr_error_set(err, CR_EIO, "", "checkpoint: no window group");
  r->win = cr_dem_window_read_h5(g, err);
  H5Gclose(g);
  return r->win ? 0 : err->code;
}

static int write_checkpoint(angle_run *r) {
  dem_checkpoint_hook hook = {hook_write, hook_read, r};
  r->last_ckpt_wall = wall_now();
  return dem_checkpoint_write(r->sim, r->ckpt, &hook, r->err);
}

/* ---- sampling */

static int observe(void *user, dem_sim *sim, cr_error *err) {
  angle_run *r = user;
  cr_dem_frame f = cr_dem_frame_of_state(dem_sim_state(sim), dem_sim_time_s(sim), 1);
  return cr_dem_window_sample(r->win, &f, err) ? err->code : 0;
}

/* Before the window opens: the since-tilt samples only (no virial). */
static int observe_tilt(void *user, dem_sim *sim, cr_error *err) {
  angle_run *r = user;
  cr_dem_frame f = cr_dem_frame_of_state(dem_sim_state(sim), dem_sim_time_s(sim), 0);
  return cr_dem_since_tilt_sample(r->tilt, &f, err) ? err->code : 0;
}

static int open_window(angle_run *r) {
  const dem_state *s = dem_sim_state(r->sim);
  cr_dem_frame f = cr_dem_frame_of_state(s, dem_sim_time_s(r->sim), 0);
  r->win = cr_dem_angle_open_window(r->spec, &f, dem_sim_params(r->sim)->floor_z_m,
                                    r->err);
  if (!r->win) return r->err->code;
  if (r->tilt) cr_dem_window_adopt_since_tilt(r->win, r->tilt);
  r->tilt = NULL;
  return 0;
}

/* Runs until the engine's step counter reaches `until`, in chunks of about
** a second of wall time, checkpointing and reporting progress between them. */
static int run_until(angle_run *r, long long until, const dem_observer *obs) {
  long long chunk = 100;
  while (dem_sim_step(r->sim) < until) {
    long long n = until - dem_sim_step(r->sim);
    if (n > chunk) n = chunk;
    double t0 = wall_now();
    int rc = dem_sim_run(r->sim, (long)n, obs, &r->quiet, r->err);
    if (rc == CR_ECANCELLED && r->ckpt) {
      cr_error keep = *r->err;
      cr_error_clear(r->err);
      if (write_checkpoint(r) != 0) cr_error_clear(r->err);
      *r->err = keep;
    }
    if (rc) return rc;
    double dt = wall_now() - t0;
    if (dt < 0.5 && chunk < (1LL << 40)) chunk *= 2;
    else if (dt > 2.0 && chunk > 1) chunk /= 2;
    cr_run_progress(r->ctx, (double)dem_sim_step(r->sim) / (double)r->spec->steps,
                    "dem: running");
    if (r->ckpt && r->ctx && r->ctx->checkpoint_interval_s > 0 &&
        wall_now() - r->last_ckpt_wall >= r->ctx->checkpoint_interval_s &&
        (rc = write_checkpoint(r)) != 0)
      return rc;
  }
  return 0;
}

static int start_sim(angle_run *r, dem_state *packing, int *resumed) {
  *resumed = 0;
  if (r->ckpt && access(r->ckpt, F_OK) == 0) {
    dem_checkpoint_hook hook = {hook_write, hook_read, r};
    r->sim = dem_checkpoint_read(r->ckpt, r->spec->sim.threads, &hook, r->err);
    dem_state_free(packing);
    *resumed = 1;
    if (!r->sim) return r->err->code;
    return cr_dem_angle_check_resumed(r->spec, r->win, r->tilt, r->err);
  }
  r->sim = dem_sim_create(&r->spec->sim, packing, r->err);
  if (!r->sim) {
    dem_state_free(packing);
    return r->err->code;
  }
  cr_dem_frame f = cr_dem_frame_of_state(dem_sim_state(r->sim),
                                         dem_sim_time_s(r->sim), 0);
  return cr_dem_angle_open_since_tilt(r->spec, &f, &r->tilt, r->err);
}

/* ---- analysis (dem_angle_measure.h) */

static int analyse(angle_run *r, cr_dem_angle_result *res) {
  const dem_state *s = dem_sim_state(r->sim);
  cr_dem_frame f = cr_dem_frame_of_state(s, dem_sim_time_s(r->sim), 0);
  return cr_dem_angle_analyse(r->win, &f, r->spec,
                              dem_sim_params(r->sim)->floor_z_m, res, r->err);
}

static void count_grains(const dem_state *s, cr_dem_angle_result *res) {
  res->n_grains = s->n;
  res->n_mobile = 0;
  for (size_t i = 0; i < s->n; i++) res->n_mobile += s->type[i] != DEM_TYPE_FROZEN;
}

static int run_all(angle_run *r, dem_state *packing, cr_dem_angle_result *res) {
  const cr_dem_angle_spec *sp = r->spec;
  int rc = start_sim(r, packing, &res->resumed);
  if (rc) return rc;
  r->last_ckpt_wall = wall_now();
  res->timestep_s = dem_sim_timestep(r->sim);
  count_grains(dem_sim_state(r->sim), res);
  long long start = sp->steps - sp->measure.average_last_steps;
  dem_observer tilt = {.every = (long)sp->measure.sample_every, .need_virial = 0,
                       .fn = observe_tilt, .user = r};
  if (!r->win && (rc = run_until(r, start, r->tilt ? &tilt : NULL)) != 0) return rc;
  if (!r->win && (rc = open_window(r)) != 0) return rc;
  dem_observer obs = {.every = (long)sp->measure.sample_every,
                      .need_virial = 1, .fn = observe, .user = r};
  if ((rc = run_until(r, sp->steps, &obs)) != 0) return rc;
  res->steps = dem_sim_step(r->sim);
  res->sim_time_s = dem_sim_time_s(r->sim);
  return analyse(r, res);
}

int cr_dem_angle_run(const cr_dem_angle_spec *spec, dem_state *packing,
                     const cr_run_ctx *ctx, const char *checkpoint_path,
                     dem_state *final_out, cr_dem_angle_result *res,
                     cr_error *err) {
  memset(res, 0, sizeof *res);
  angle_run r = {.spec = spec, .ctx = ctx, .ckpt = checkpoint_path, .err = err};
  if (ctx) r.quiet = *ctx;
  r.quiet.progress = NULL;
  int rc = run_all(&r, packing, res);
  if (rc == 0 && final_out) dem_sim_release_state(r.sim, final_out);
  else dem_sim_destroy(r.sim);
  cr_dem_window_destroy(r.win);
  cr_dem_since_tilt_destroy(r.tilt);
  if (rc == 0 && checkpoint_path) unlink(checkpoint_path);
  if (rc) cr_dem_angle_result_free(res);
  else cr_run_progress(ctx, 1.0, "dem: done");
  return rc;
}
