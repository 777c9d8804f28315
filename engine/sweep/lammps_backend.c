/*
** lammps_backend: one angle as a chain of LAMMPS segments (see
** lammps_backend.h).
*/
#include "lammps_backend.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "atomic_file.h"
#include "dem.h"
#include "dem_angle_measure.h"
#include "h5_atomic.h"
#include "h5util.h"
#include "lammps_deck.h"
#include "lammps_dump.h"
#include "lammps_log.h"
#include "lammps_proc.h"
#include "mono_clock.h"
#include "file_tree.h"

#define POLL_S 0.05
#define MIN_SEGMENT_STEPS 200
/* Step-rate guess before the first segment has been timed: LAMMPS
** `pair_style granular` does ~5e6 particle-steps/s per core (issue 4). */
#define GUESS_GRAIN_STEPS_PER_S 2e6
/* The last segment's write_data, in the LAMMPS directory. */
#define FINAL_DATA "final.data"

typedef struct angle_run {
  const cr_sweep_angle_job *job;
  const cr_dem_angle_spec *a;
  char lmp_dir[CR_SWEEP_PATH_MAX + 16];
  long long step;             /* reached and checkpointed */
  long long segments;
  double wall_s;              /* before this process's segments */
  double steps_per_s;         /* measured, 0 until known */
  cr_dem_window *window;      /* NULL until the window opens */
  long long last_frame;       /* last consumed frame step, -1 none */
  long long n_grains, n_mobile;
  double d_mean_m, rho_kg_m3; /* of the mobile grains, at the window start */
  int resumed;
  double box_lo_y_m, box_hi_y_m; /* the packing's, where side walls stand */
} angle_run;

static void sleep_s(double s) {
  struct timespec ts = {(time_t)s, (long)((s - floor(s)) * 1e9)};
  nanosleep(&ts, NULL);
}

/* ------------------------------------------------------------- command */

int cr_lammps_via_mpirun(const cr_sweep_limits *lim, long long ranks) {
  return ranks > 1 || lim->mpirun_single_rank;
}

/* Appends NAME=VALUE to env (NULL terminated, at most 3 entries). */
static int add_env(char **env, int *n_env, char *env_buf, size_t env_buf_size,
                   size_t *env_used, const char *name, const char *value) {
  size_t left = env_buf_size - *env_used;
  int w = snprintf(env_buf + *env_used, left, "%s=%s", name, value);
  if (w < 0 || (size_t)w >= left || *n_env >= 3) return -1;
  env[(*n_env)++] = env_buf + *env_used;
  *env_used += (size_t)w + 1;
  return 0;
}

int cr_lammps_command(const cr_sweep_limits *lim, long long ranks,
                      const char *deck, const char *log, const char *mpi_session_dir,
                      char *buf, size_t buf_size, char **argv, int max_argv,
                      char **env, char *env_buf, size_t env_buf_size) {
  int argc = 0;
  size_t used = 0, env_used = 0;
  int n_env = 0;
  env[0] = NULL;
  if (cr_lammps_via_mpirun(lim, ranks)) {
    if (cr_proc_split(lim->mpirun_command, buf, buf_size, argv, &argc, max_argv) < 0)
      return -1;
    used = strlen(lim->mpirun_command) + 1;
    if (geteuid() == 0 && lim->mpirun_allow_root) {
      argv[argc++] = "--allow-run-as-root";
      if (add_env(env, &n_env, env_buf, env_buf_size, &env_used,
                  "OMPI_ALLOW_RUN_AS_ROOT", "1") < 0 ||
          add_env(env, &n_env, env_buf, env_buf_size, &env_used,
                  "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1") < 0)
        return -1;
    }
    /* Open MPI 4 keeps every job's session files under one shared
    ** /tmp/ompi.HOST.UID and removes it when its last job ends; a second
    ** angle (or another user's run) starting in that instant fails in
    ** orte_session_dir.  A private base per segment takes it out of reach. */
    if (mpi_session_dir &&
        add_env(env, &n_env, env_buf, env_buf_size, &env_used,
                "OMPI_MCA_orte_tmpdir_base", mpi_session_dir) < 0)
      return -1;
    if (lim->mpirun_oversubscribe) argv[argc++] = "--oversubscribe";
    if (lim->mpirun_hostfile[0]) {
      argv[argc++] = "--hostfile";
      argv[argc++] = (char *)lim->mpirun_hostfile;
    }
    /* Keep OpenMP-built libraries to one thread per rank. */
    argv[argc++] = "-x";
    argv[argc++] = "OMP_NUM_THREADS=1";
    if (cr_proc_split(lim->mpirun_extra_args, buf + used, buf_size - used, argv,
                      &argc, max_argv) < 0)
      return -1;
    used += strlen(lim->mpirun_extra_args) + 1;
    int w = snprintf(buf + used, buf_size - used, "%lld", ranks);
    if (w < 0 || (size_t)w >= buf_size - used || argc + 2 >= max_argv) return -1;
    argv[argc++] = "-np";
    argv[argc++] = buf + used;
    used += (size_t)w + 1;
  }
  if (used >= buf_size ||
      cr_proc_split(lim->lammps_command, buf + used, buf_size - used, argv,
                    &argc, max_argv) < 0 ||
      argc + 8 >= max_argv)
    return -1;
  argv[argc++] = "-in";
  argv[argc++] = (char *)deck;
  argv[argc++] = "-log";
  argv[argc++] = (char *)log;
  argv[argc++] = "-screen";
  argv[argc++] = "none";
  argv[argc++] = "-nocite";
  argv[argc] = NULL;
  env[n_env] = NULL;
  return 0;
}

/* ------------------------------------------------------------- files */

static void path_in(char *out, size_t n, const char *dir, const char *fmt,
                    long long v) {
  char name[128];
  snprintf(name, sizeof name, fmt, v);
  snprintf(out, n, "%s/%s", dir, name);
}

/* Deletes frame.*.txt and restart.*.bin except restart.<keep>.bin. */
static void clean_lammps_dir(const char *dir, long long keep) {
  DIR *d = opendir(dir);
  if (!d) return;
  struct dirent *e;
  char keep_name[64];
  snprintf(keep_name, sizeof keep_name, "restart.%lld.bin", keep);
  while ((e = readdir(d))) {
    int frame = strncmp(e->d_name, "frame.", 6) == 0;
    int restart = strncmp(e->d_name, "restart.", 8) == 0 &&
                  strcmp(e->d_name, keep_name) != 0;
    if (!frame && !restart) continue;
    char path[CR_SWEEP_PATH_MAX + 300];
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    unlink(path);
  }
  closedir(d);
}

/* ------------------------------------------------------------- checkpoint */

static int checkpoint_write(const angle_run *ar, double wall_s, cr_error *err) {
  char path[CR_SWEEP_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/checkpoint.h5", ar->job->dir);
  cr_h5_atomic a;
  if (cr_h5_atomic_begin(&a, path, err)) return -1;
  hid_t f = a.fid;
  int rc = cr_h5_attr_string(f, "engine", "lammps");
  rc |= cr_h5_attr_int(f, "step", ar->step);
  rc |= cr_h5_attr_int(f, "segments", ar->segments);
  rc |= cr_h5_attr_double(f, "wall_s", wall_s);
  rc |= cr_h5_attr_int(f, "last_frame", ar->last_frame);
  rc |= cr_h5_attr_int(f, "window_open", ar->window != NULL);
  rc |= cr_h5_attr_int(f, "grains", ar->n_grains);
  rc |= cr_h5_attr_int(f, "mobile_grains", ar->n_mobile);
  rc |= cr_h5_attr_double(f, "d_mean_m", ar->d_mean_m);
  rc |= cr_h5_attr_double(f, "rho_kg_m3", ar->rho_kg_m3);
  if (rc == 0 && ar->window) {
    hid_t g = cr_h5_group(f, "window");
    rc = g < 0 ? -1 : cr_dem_window_write_h5(ar->window, g, err);
    if (g >= 0) H5Gclose(g);
  }
  if (rc) {
    cr_h5_atomic_abort(&a);
    return cr_error_set(err, CR_EIO, "", "cannot write the checkpoint %s", path), -1;
  }
  return cr_h5_atomic_commit(&a, err) ? -1 : 0;
}

/* Returns 1 when a usable checkpoint was read, 0 when there is none. */
static int checkpoint_read(angle_run *ar, cr_error *err) {
  char path[CR_SWEEP_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/checkpoint.h5", ar->job->dir);
  if (access(path, F_OK) != 0) return 0;
  cr_h5_lock();
  hid_t f = cr_h5_open_read(path);
  long long step = 0, segments = 0, open = 0, last = -1;
  double wall = 0;
  int rc = f < 0 ? -1 : 0;
  if (rc == 0) {
    rc |= cr_h5_read_attr_int(f, "step", &step);
    rc |= cr_h5_read_attr_int(f, "segments", &segments);
    rc |= cr_h5_read_attr_double(f, "wall_s", &wall);
    rc |= cr_h5_read_attr_int(f, "last_frame", &last);
    rc |= cr_h5_read_attr_int(f, "window_open", &open);
    rc |= cr_h5_read_attr_int(f, "grains", &ar->n_grains);
    rc |= cr_h5_read_attr_int(f, "mobile_grains", &ar->n_mobile);
    rc |= cr_h5_read_attr_double(f, "d_mean_m", &ar->d_mean_m);
    rc |= cr_h5_read_attr_double(f, "rho_kg_m3", &ar->rho_kg_m3);
    if (rc == 0 && open) {
      hid_t g = H5Gopen2(f, "window", H5P_DEFAULT);
      ar->window = g < 0 ? NULL : cr_dem_window_read_h5(g, err);
      if (g >= 0) H5Gclose(g);
      if (!ar->window) rc = -1;
    }
    H5Fclose(f);
  }
  cr_h5_unlock();
  if (rc < 0)
    return cr_error_set(err, CR_EIO, "", "unreadable checkpoint %s", path), -1;
  char restart[CR_SWEEP_PATH_MAX + 64];
  path_in(restart, sizeof restart, ar->lmp_dir, "restart.%lld.bin", step);
  if (step > 0 && access(restart, R_OK) != 0)
    return cr_error_set(err, CR_EIO, "", "checkpoint %s names a missing "
                        "restart file %s", path, restart), -1;
  ar->step = step;
  ar->segments = segments;
  ar->wall_s = wall;
  ar->last_frame = last;
  return 1;
}

/* ------------------------------------------------------------- frames */

/* The step of the next frame the window wants, or -1 when none is left. */
static long long next_frame_step(const angle_run *ar) {
  long long w0 = ar->a->steps - ar->a->measure.average_last_steps;
  long long k = ar->a->measure.sample_every, n = ar->a->steps;
  if (!ar->window) return w0;
  long long s = (ar->last_frame / k + 1) * k;
  return s <= n ? s : -1;
}

static void frame_view(const cr_lammps_dump_frame *fr, double dt,
                       cr_dem_frame *f) {
  memset(f, 0, sizeof *f);
  f->n = fr->n;
  f->t_s = (double)fr->step * dt;
  f->L_x_m = fr->hi[0] - fr->lo[0];
  f->L_y_m = fr->hi[1] - fr->lo[1];
  f->id = fr->id;
  f->type = fr->type;
  f->radius = fr->radius;
  f->mass = fr->mass;
  f->x = fr->x; /* xu: unwrapped, so no image counts */
  f->y = fr->y;
  f->z = fr->z;
  f->vx = fr->vx;
  f->vy = fr->vy;
  f->vz = fr->vz;
  f->virial = fr->stress;
}

static int consume_frame(angle_run *ar, long long step, cr_error *err) {
  char path[CR_SWEEP_PATH_MAX + 64];
  path_in(path, sizeof path, ar->lmp_dir, "frame.%lld.txt", step);
  cr_lammps_dump_frame fr = {0};
  if (cr_lammps_dump_read_file(path, &fr, err) < 0) return -1;
  int rc = 0;
  if (fr.step != step || !fr.unwrapped || !fr.mass || !fr.vx || !fr.stress) {
    rc = cr_error_set(err, CR_EIO, "", "%s: not the frame the deck asks for", path);
  } else {
    cr_dem_frame f;
    frame_view(&fr, ar->a->sim.timestep_s, &f);
    if (!ar->window) {
      ar->window = cr_dem_angle_open_window(ar->a, &f, ar->a->sim.floor_z_m, err);
      if (!ar->window || cr_dem_frame_grain_means(&f, &ar->d_mean_m, &ar->rho_kg_m3))
        rc = -1;
      ar->n_grains = (long long)f.n;
      ar->n_mobile = 0;
      for (size_t i = 0; i < f.n; i++) ar->n_mobile += cr_dem_frame_mobile(&f, i);
    } else {
      rc = cr_dem_window_sample(ar->window, &f, err);
    }
  }
  cr_lammps_dump_frame_free(&fr);
  if (rc == 0) ar->last_frame = step;
  return rc ? -1 : 0;
}

/* Consumes every frame that is complete: all of them once the process has
** exited, else those the log has gone past. */
static int consume_frames(angle_run *ar, long long log_step, int exited,
                          long long seg_end, cr_error *err) {
  for (;;) {
    long long s = next_frame_step(ar);
    if (s < 0 || s > seg_end) return 0;
    /* The window's first frame comes from the segment that goes past it. */
    if (!ar->window && s == seg_end) return 0;
    if (!exited && !(log_step > s)) return 0;
    char path[CR_SWEEP_PATH_MAX + 64];
    path_in(path, sizeof path, ar->lmp_dir, "frame.%lld.txt", s);
    if (access(path, R_OK) != 0) {
      if (!exited) return 0; /* not written yet */
      return cr_error_set(err, CR_EIO, "", "LAMMPS wrote no dump frame for "
                          "step %lld", s), -1;
    }
    if (consume_frame(ar, s, err) < 0) return -1;
    unlink(path);
  }
}

/* ------------------------------------------------------------- segments */

/* Steps between kicks: perturbation_every, or the interval in steps at the
** resolved dt (cr_sweep_spec_derive, the rule the native engine applies). */
static long long kick_every(const cr_sweep_spec *s) {
  return s->perturbation_interval_steps > 0 ? s->perturbation_interval_steps
                                            : s->perturbation_every;
}

static long long plan_segment_end(const angle_run *ar) {
  const cr_dem_angle_spec *a = ar->a;
  const cr_sweep_spec *s = ar->job->spec;
  long long n = s->d.geo.n_grains;
  double rate = ar->steps_per_s > 0
                    ? ar->steps_per_s
                    : GUESS_GRAIN_STEPS_PER_S * (double)s->mpi_ranks /
                          (double)(n > 0 ? n : 1);
  double len = ar->job->checkpoint_interval_s * rate;
  if (len < MIN_SEGMENT_STEPS) len = MIN_SEGMENT_STEPS;
  if (len > 1e15) len = 1e15;
  long long end = ar->step + (long long)len;
  /* Keep the perturbation schedule (chunks of k steps counted from 0 before
  ** the window, from the window start inside it) across segments. */
  long long w0 = a->steps - a->measure.average_last_steps;
  long long k = kick_every(s);
  if (a->sim.perturbation_m > 0 && k > 1) {
    long long origin = end <= w0 ? 0 : w0;
    end = origin + (end - origin + k - 1) / k * k;
    if (ar->step < w0 && end > w0 && end - w0 < k) end = w0;
  }
  return end < a->steps ? end : a->steps;
}

static void fill_deck(const angle_run *ar, long long end, cr_lammps_deck *dk,
                      char *restart_in, size_t n) {
  const dem_params *p = &ar->a->sim;
  memset(dk, 0, sizeof *dk);
  dk->data_file = ar->job->packing_data;
  if (ar->step > 0) {
    snprintf(restart_in, n, "restart.%lld.bin", ar->step);
    dk->restart_in = restart_in;
  }
  dk->restart_out = "restart.new.bin";
  dk->dump_prefix = "frame";
  dk->final_data = end == ar->a->steps ? FINAL_DATA : NULL;
  dk->E_Pa = p->contact.E_Pa;
  dk->poisson = p->contact.poisson;
  dk->friction = p->contact.friction;
  dk->restitution = p->contact.restitution;
  dk->tangential_damping = p->contact.tangential_damping;
  dk->limit_damping = p->contact.limit_damping;
  dk->floor_wall = p->floor_wall;
  /* the planes at the packing's y bounds, as the native engine puts them */
  dk->side_walls = p->side_walls.type != DEM_SIDE_WALLS_NONE;
  dk->side_wall_friction = dem_side_walls_friction(p);
  dk->side_wall_lo_m = ar->box_lo_y_m;
  dk->side_wall_hi_m = ar->box_hi_y_m;
  dk->gravity_m_s2 = p->gravity_m_s2;
  dk->theta_deg = p->theta_deg;
  dk->timestep_s = p->timestep_s;
  dk->skin_m = p->skin_m;
  dk->start_step = ar->step;
  dk->end_step = end;
  dk->window_start_step = ar->a->steps - ar->a->measure.average_last_steps;
  dk->sample_every_steps = ar->a->measure.sample_every;
  dk->perturbation_m = p->perturbation_m;
  dk->perturbation_every_steps = kick_every(ar->job->spec);
  dk->seed = (long long)(p->seed % 899999999ULL);
  long long thermo = (end - ar->step) / 50;
  dk->thermo_every_steps = thermo > 0 ? thermo : 1;
}

static void fail_message(const angle_run *ar, const cr_proc *p,
                         const cr_lammps_log *lg, long long end,
                         const char *why, cr_error *err) {
  char log_tail[2048], out_tail[1024] = "";
  cr_lammps_log_tail(lg, 6, log_tail, sizeof log_tail);
  char out_path[CR_SWEEP_PATH_MAX + 32];
  snprintf(out_path, sizeof out_path, "%s/output.txt", ar->lmp_dir);
  cr_lammps_log out;
  cr_lammps_log_init(&out);
  cr_lammps_log_update(&out, out_path);
  cr_lammps_log_finish(&out);
  cr_lammps_log_tail(&out, 4, out_tail, sizeof out_tail);
  cr_error_set(err, CR_EIO, "",
               "LAMMPS failed at theta %.6g deg (segment %lld, steps %lld..%lld, "
               "exit %d%s): %s%s%s; last log lines: %s%s%s",
               ar->a->sim.theta_deg, ar->segments + 1, ar->step, end, p->exit_code,
               p->signaled ? ", killed by a signal" : "", why,
               lg->error[0] ? "; " : "", lg->error, log_tail[0] ? log_tail : "(none)",
               out_tail[0] ? "; output: " : "", out_tail);
}

/* Runs the segment's process with its session directory (NULL: none) and
** follows it to the end; 0, or a cr_code. */
static int spawn_and_follow(angle_run *ar, long long end, const char *session,
                            const char *log_path, const char *out_path,
                            cr_error *err) {
  char buf[4 * CR_SWEEP_CMD_MAX + 64], env_buf[256], *argv[96], *env[4];
  if (cr_lammps_command(ar->job->limits, ar->job->spec->mpi_ranks, "in.segment",
                        "log.lammps", session, buf, sizeof buf, argv, 96, env,
                        env_buf, sizeof env_buf) < 0)
    return cr_error_set(err, CR_EINVAL, "", "the configured LAMMPS/mpirun "
                        "command lines are too long");
  cr_proc p;
  cr_error spawn_err;
  cr_error_clear(&spawn_err);
  double t0 = cr_mono_s();
  if (cr_proc_spawn(&p, argv, ar->lmp_dir, out_path, env, &spawn_err) < 0)
    return cr_error_set(err, CR_EIO, "", "LAMMPS could not start for theta %.6g "
                        "deg: %s", ar->a->sim.theta_deg, spawn_err.message);
  cr_lammps_log lg;
  cr_lammps_log_init(&lg);
  cr_sweep_angle_status *st = ar->job->status;
  int rc = 0;
  for (;;) {
    int exited = cr_proc_poll(&p);
    cr_lammps_log_update(&lg, log_path);
    if (exited) cr_lammps_log_finish(&lg);
    long long at = lg.have_step && lg.step > ar->step ? lg.step : ar->step;
    atomic_store(&st->step, at);
    atomic_store(&st->wall_s, ar->wall_s + cr_mono_s() - t0);
    if (cr_run_cancelled(&(cr_run_ctx){.cancel = ar->job->cancel})) {
      cr_proc_kill(&p, ar->job->limits->kill_grace_s);
      return cr_error_set(err, CR_ECANCELLED, "", "cancelled");
    }
    /* A failed process is reported by its own words, not by missing frames. */
    if (exited && (p.exit_code != 0 || !lg.have_final)) break;
    if (consume_frames(ar, at, exited, end, err) < 0) {
      cr_proc_kill(&p, ar->job->limits->kill_grace_s);
      rc = err->code;
      break;
    }
    if (exited) break;
    sleep_s(POLL_S);
  }
  double wall = cr_mono_s() - t0;
  if (rc) return rc;
  if (p.exit_code != 0 || !lg.have_final || lg.final_step != end) {
    fail_message(ar, &p, &lg, end,
                 p.exit_code != 0 ? "LAMMPS stopped with an error"
                                  : "the segment did not reach its last step",
                 err);
    return CR_EIO;
  }
  char from[CR_SWEEP_PATH_MAX + 64], to[CR_SWEEP_PATH_MAX + 64];
  snprintf(from, sizeof from, "%s/restart.new.bin", ar->lmp_dir);
  path_in(to, sizeof to, ar->lmp_dir, "restart.%lld.bin", end);
  if (cr_file_commit(from, to) < 0)
    return cr_error_set(err, CR_EIO, "", "cannot keep the restart file %s", to);
  ar->steps_per_s = (double)(end - ar->step) / (wall > 1e-3 ? wall : 1e-3);
  atomic_store(&st->steps_per_s, ar->steps_per_s);
  ar->wall_s += wall;
  return 0;
}

/* Runs one segment to `end`; 0, or a cr_code. */
static int run_segment(angle_run *ar, long long end, cr_error *err) {
  char deck_path[CR_SWEEP_PATH_MAX + 32], log_path[CR_SWEEP_PATH_MAX + 32];
  char out_path[CR_SWEEP_PATH_MAX + 32], restart_in[64];
  snprintf(deck_path, sizeof deck_path, "%s/in.segment", ar->lmp_dir);
  snprintf(log_path, sizeof log_path, "%s/log.lammps", ar->lmp_dir);
  snprintf(out_path, sizeof out_path, "%s/output.txt", ar->lmp_dir);
  cr_lammps_deck dk;
  fill_deck(ar, end, &dk, restart_in, sizeof restart_in);
  if (cr_lammps_deck_write(deck_path, &dk, err) < 0) return err->code;
  unlink(log_path);
  unlink(out_path);
  char session[] = "/tmp/creepd-ompi.XXXXXX";
  int own_session = cr_lammps_via_mpirun(ar->job->limits, ar->job->spec->mpi_ranks);
  if (own_session && !mkdtemp(session))
    return cr_error_set(err, CR_EIO, "", "cannot make an Open MPI session "
                        "directory under /tmp: %s", strerror(errno));
  int rc = spawn_and_follow(ar, end, own_session ? session : NULL, log_path,
                            out_path, err);
  if (own_session) cr_remove_tree(session);
  return rc;
}

/* ------------------------------------------------------------- the angle */

/* The last segment's grains (its write_data, read by creepd's own reader)
** as the angle's CR_SWEEP_END_STATE, where the native engine leaves its
** own: the sweep's result keeps it as <angle>/final_state for both
** engines.  Written before the checkpoint that records the last step, so
** an angle whose checkpoint says it is done always has it. */
static int keep_end_state(const angle_run *ar, cr_error *err) {
  char data[CR_SWEEP_PATH_MAX + 32], h5[CR_SWEEP_PATH_MAX + 32];
  snprintf(data, sizeof data, "%s/" FINAL_DATA, ar->lmp_dir);
  snprintf(h5, sizeof h5, "%s/" CR_SWEEP_END_STATE, ar->job->dir);
  dem_state s;
  cr_error mine;
  cr_error_clear(&mine);
  if (dem_lammps_data_read(data, &s, &mine) != 0)
    return cr_error_set(err, CR_EIO, "", "LAMMPS's final state of theta %.6g deg "
                        "cannot be read: %s", ar->a->sim.theta_deg, mine.message);
  int rc = dem_packing_write_h5(h5, &s, err);
  dem_state_free(&s);
  if (rc != 0) return err->code ? err->code : CR_EIO;
  unlink(data);
  return 0;
}

static void fill_record(const angle_run *ar, cr_sweep_angle_record *rec) {
  memset(rec, 0, sizeof *rec);
  snprintf(rec->engine, sizeof rec->engine, "lammps");
  rec->steps = ar->a->steps;
  rec->n_grains = ar->n_grains;
  rec->n_mobile = ar->n_mobile;
  rec->timestep_s = ar->a->sim.timestep_s;
  rec->sim_time_s = (double)ar->a->steps * ar->a->sim.timestep_s;
  rec->wall_s = ar->wall_s;
  rec->d_mean_m = ar->d_mean_m;
  rec->rho_kg_m3 = ar->rho_kg_m3;
  rec->floor_z_m = ar->a->sim.floor_z_m;
  rec->resumed = ar->resumed;
}

int cr_lammps_angle_run(const cr_sweep_angle_job *job,
                        cr_sweep_angle_record *rec, cr_dem_window **window,
                        cr_error *err) {
  *window = NULL;
  angle_run ar;
  memset(&ar, 0, sizeof ar);
  ar.job = job;
  ar.a = &job->angle;
  ar.last_frame = -1;
  snprintf(ar.lmp_dir, sizeof ar.lmp_dir, "%s/lammps", job->dir);
  if (cr_mkdir_p(ar.lmp_dir) < 0)
    return cr_error_set(err, CR_EIO, "", "cannot create %s", ar.lmp_dir);
  cr_error ck_err;
  cr_error_clear(&ck_err);
  int found = checkpoint_read(&ar, &ck_err);
  ar.resumed = found > 0;
  if (found < 0) {
    /* An unusable checkpoint is not worth failing the angle: start over. */
    cr_dem_window_destroy(ar.window);
    ar.window = NULL;
    ar.step = ar.segments = 0;
    ar.wall_s = 0;
    ar.last_frame = -1;
    ar.resumed = 0;
  }
  clean_lammps_dir(ar.lmp_dir, ar.step);
  if (ar.a->sim.side_walls.type != DEM_SIDE_WALLS_NONE) {
    /* the staged packing (sweep_run.c) always has its summary */
    dem_packing_summary sum;
    if (dem_packing_read_summary_h5(job->packing_h5, &sum, err) != 0) {
      cr_dem_window_destroy(ar.window);
      return err->code;
    }
    ar.box_lo_y_m = sum.lo[1];
    ar.box_hi_y_m = sum.hi[1];
  }
  atomic_store(&job->status->total_steps, ar.a->steps);
  atomic_store(&job->status->step, ar.step);
  int rc = 0;
  while (rc == 0 && ar.step < ar.a->steps) {
    long long end = plan_segment_end(&ar);
    rc = run_segment(&ar, end, err);
    if (rc) break;
    ar.step = end;
    ar.segments++;
    if (end == ar.a->steps && (rc = keep_end_state(&ar, err)) != 0) break;
    if (checkpoint_write(&ar, ar.wall_s, err) < 0) {
      rc = err->code;
      break;
    }
    /* Frames are all consumed; keep only the restart just committed. */
    clean_lammps_dir(ar.lmp_dir, ar.step);
  }
  if (rc == 0 && !ar.window)
    rc = cr_error_set(err, CR_EINTERNAL, "", "the averaging window never opened");
  if (rc == 0) {
    fill_record(&ar, rec);
    *window = ar.window;
  } else {
    cr_dem_window_destroy(ar.window);
  }
  return rc;
}
