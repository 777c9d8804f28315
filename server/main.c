/*
** creepd: the job daemon (`creepd serve`) and the one-shot runner
** (`creepd run SPEC.json --out DIR`).  See docs/daemon.md.
**
** serve: data directory and lock -> store (migrations, recovery of jobs a
** crash left running) -> workers -> HTTP; then wait for SIGTERM/SIGINT, stop
** accepting, let workers stop at a safe point (their jobs are re-queued) and
** exit 0.
*/
#include <errno.h>
#include <jansson.h>
#include <libgen.h>
#include <limits.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "api.h"
#include "config.h"
#include "cr_error.h"
#include "datadir.h"
#include "disk_health.h"
#include "h5util.h"
#include "http.h"
#include "kinds.h"
#include "log.h"
#include "gc.h"
#include "packing_sandbox.h"
#include "packings.h"
#include "path_scrub.h"
#include "outcomes.h"
#include "purge.h"
#include "retention.h"
#include "job_runner.h"
#include "signals.h"
#include "store.h"
#include "submission.h"
#include "suggest.h"
#include "timeutil.h"
#include "user_admin.h"
#include "worker.h"

#ifdef CREEPD_EXTRA_KINDS
/* Test builds link extra kinds (tests/server) and name their registration
** function here, so that production creepd carries no test kinds. */
void CREEPD_EXTRA_KINDS(void);
#endif

/* ---- serve --------------------------------------------------------- */

/* Packing ids name files of the data directory (packings.h). */
static int resolve_packing(void *user, const char *id, char *path, size_t path_size,
                           cr_error *err) {
  (void)user;
  return packings_resolve(id, path, path_size, err);
}

static const cr_kind_host daemon_host = {resolve_packing, NULL};

static void log_kind_note(const char *kind, const char *text) {
  log_info(0, "%s: %s", kind, text);
}

/* Each kind's settings from the config, and the daemon's services. */
static int configure_kinds(const creepd_config *cfg) {
  json_t *settings = config_settings_json(cfg);
  cr_error err;
  cr_error_clear(&err);
  int rc = settings ? kinds_configure(settings, &daemon_host, log_kind_note, &err)
                    : cr_error_set(&err, CR_ENOMEM, "", "out of memory");
  json_decref(settings);
  if (rc != 0) log_error(0, "kinds: %s", err.message);
  return rc ? -1 : 0;
}

/* SIGHUP: what logrotate sends after moving the log away. */
static void reopen_log(const creepd_config *cfg) {
  int rc = log_reopen();
  if (rc > 0) log_info(0, "received SIGHUP; reopened the log file %s", cfg->log_file);
  else if (rc == 0) log_info(0, "received SIGHUP; logging to stderr, no log file to reopen");
  else log_error(0, "received SIGHUP; cannot reopen %s: %s", cfg->log_file, strerror(errno));
}

static int serve_loop(const creepd_config *cfg, int lock_fd) {
  char db[1200], err[1024];
  datadir_db_path(cfg->data_dir, db, sizeof db);
  if (store_open(db, cfg->db_sync_full, 0, err, sizeof err) < 0) {
    log_error(0, "store: %s", err);
    return 1;
  }
  /* Outcomes a previous run could not store are recorded before recovery,
  ** which would otherwise re-queue their jobs. */
  int journaled = outcomes_open(cfg->data_dir);
  if (journaled > 0) log_info(0, "recorded %d job outcome(s) left in outcomes.journal", journaled);
  if (journaled < 0)
    log_warn(0, "outcomes.journal: %s; outcomes the store refuses are kept in memory only",
             strerror(errno));
  if (disk_health_init(cfg->data_dir, cfg->min_free_bytes) < 0)
    log_warn(0, "cannot examine the data directory: %s", strerror(errno));
  int recovered = store_recover_running(cfg->max_attempts, datadir_clean_job,
                                        (void *)cfg->data_dir);
  if (recovered > 0) log_info(0, "recovered %d job(s) left running by the last stop", recovered);
  if (recovered < 0) log_error(0, "recovery of running jobs failed; continuing");
  if (purge_recover(cfg->data_dir) < 0) log_error(0, "recovery of purges failed; continuing");
  if (user_admin_bootstrap(cfg->data_dir) < 0) {
    store_close();
    return 1;
  }

  if (packings_init(cfg->data_dir, cfg->sweep_max_grains) < 0)
    log_warn(0, "cannot prepare %s/packings: %s", cfg->data_dir, strerror(errno));
  /* This binary reads HDF5 uploads in children of itself, never here. */
  packing_sandbox_limits plim = {cfg->packing_read_max_bytes, cfg->packing_read_timeout_s,
                                 cfg->sweep_max_grains};
  if (packing_sandbox_enable("/proc/self/exe", &plim) < 0) {
    log_error(0, "packings: out of memory");
    store_close();
    return 1;
  }
  if (configure_kinds(cfg) < 0) {
    store_close();
    return 1;
  }
  api_config acfg = {cfg->data_dir, cfg->max_body_bytes, cfg->max_upload_bytes,
                     {{cfg->user_max_queued_jobs, (int64_t)cfg->user_max_stored_bytes,
                       cfg->user_max_submissions_per_minute},
                      cfg->max_queued_jobs},
                     cfg->retry_after_s};
  api_init(&acfg);
  path_scrub_set_data_dir(cfg->data_dir);
  worker_opts wo = {cfg->workers, cfg->threads_per_job, cfg->worker_nice,
                    cfg->progress_interval_ms, cfg->checkpoint_interval_s,
                    cfg->data_dir, cfg->user_max_running_slots};
  int port = 0;
  if (outcomes_start() < 0 || workers_start(&wo) < 0 || http_start(cfg, &port) < 0 ||
      retention_start(cfg->data_dir, cfg->retain_days, cfg->retain_check_interval_s) < 0) {
    api_set_stopping(1);
    http_stop();
    workers_stop(cfg->shutdown_grace_s);
    outcomes_stop();
    store_close();
    kinds_unconfigure();
    return 1;
  }
  if (datadir_write_lock_info(lock_fd, cfg->listen, port) < 0)
    log_warn(0, "cannot write the lock file: %s", strerror(errno));
  log_info(0, "listening on %s://%s%s%s:%d/ workers=%d http_threads=%d data_dir=%s",
           cfg->tls_cert[0] ? "https" : "http", strchr(cfg->listen, ':') ? "[" : "", cfg->listen,
           strchr(cfg->listen, ':') ? "]" : "", port, cfg->workers,
           cfg->http_threads, cfg->data_dir);

  int sig;
  while ((sig = signals_wait()) == SIGHUP) reopen_log(cfg);
  double t0 = time_mono_s();
  log_info(0, "received %s; stopping", strsignal(sig));
  api_set_stopping(1);
  http_stop();
  retention_stop();
  int stuck = workers_stop(cfg->shutdown_grace_s);
  if (stuck > 0) {
    /* Their jobs stay `running` in the store and are re-queued at the next
    ** start; exiting now is what keeps the promise of a prompt stop. */
    log_warn(0, "%d worker(s) did not stop within %.1f s; exiting anyway", stuck,
             cfg->shutdown_grace_s);
    _exit(0);
  }
  outcomes_stop();
  store_close();
  kinds_unconfigure();
  log_info(0, "stopped in %.3f s", time_mono_s() - t0);
  return 0;
}

static int cmd_serve(int argc, char **argv) {
  creepd_config cfg;
  char err[1024];
  config_defaults(&cfg);
  int rc = config_from_args(&cfg, argc, argv, err, sizeof err);
  if (rc == 1) return 0;
  if (rc < 0) {
    fprintf(stderr, "creepd serve: %s\n", err);
    config_usage();
    return 2;
  }
  log_set_level((log_level)cfg.log_level);
  /* Before the first file is made: the database, results, checkpoints and
  ** the log are then 0640 at most (config_set keeps 027 masked). */
  umask((mode_t)cfg.umask);
  if (cfg.log_file[0] && log_open_file(cfg.log_file) < 0) {
    fprintf(stderr, "creepd serve: cannot open the log file %s: %s\n", cfg.log_file,
            strerror(errno));
    return 1;
  }
  if (signals_block() < 0) {
    log_error(0, "cannot block signals");
    return 1;
  }
  int lock_fd = datadir_open(cfg.data_dir, err, sizeof err);
  if (lock_fd < 0) {
    log_error(0, "%s", err);
    return 1;
  }
  char real[PATH_MAX];
  if (realpath(cfg.data_dir, real)) snprintf(cfg.data_dir, sizeof cfg.data_dir, "%s", real);
  cr_h5_lock();
  cr_h5_quiet();
  cr_h5_unlock();
  rc = serve_loop(&cfg, lock_fd);
  datadir_close(lock_fd);
  return rc;
}

/* ---- run ----------------------------------------------------------- */

static atomic_int run_cancel;

static void on_sigint(int sig) {
  (void)sig;
  atomic_store(&run_cancel, 1);
}

typedef struct run_progress {
  int tty;
  double t0_s, last_s, last_fraction;
} run_progress;

static void run_on_progress(void *user, double fraction, const char *message) {
  run_progress *p = user;
  double now = time_mono_s();
  if (fraction < 1 && now - p->last_s < (p->tty ? 0.1 : 2.0)) return;
  p->last_s = now;
  p->last_fraction = fraction;
  double elapsed = now - p->t0_s;
  char eta[32] = "";
  if (fraction > 1e-3 && fraction < 1)
    snprintf(eta, sizeof eta, " ETA %.0f s", elapsed * (1 - fraction) / fraction);
  fprintf(stderr, "%s[%5.1f%%] %.60s%s%s", p->tty ? "\r\033[K" : "", 100 * fraction,
          message ? message : "", eta, p->tty ? "" : "\n");
}

static int run_usage(void) {
  fprintf(stderr, "usage: creepd run SPEC.json --out DIR [--threads N]\n");
  return 2;
}

/* A flag's value as "--flag VALUE" or "--flag=VALUE"; NULL if argv[*i] is
** not that flag; *missing when it is but no value follows. */
static const char *run_flag(const char *flag, int argc, char **argv, int *i, int *missing) {
  size_t n = strlen(flag);
  if (strncmp(argv[*i], flag, n) != 0) return NULL;
  if (argv[*i][n] == '=') return argv[*i] + n + 1;
  if (argv[*i][n] != '\0') return NULL;
  if (*i + 1 >= argc) { *missing = 1; return NULL; }
  return argv[++*i];
}

/* 1 .. 1024, decimal digits only. */
static int parse_threads(const char *s, int *threads) {
  if (!*s || strlen(s) > 4 || strspn(s, "0123456789") != strlen(s)) return -1;
  *threads = atoi(s);
  return *threads >= 1 && *threads <= 1024 ? 0 : -1;
}

/* The command line of `creepd run`; a refusal names the flag and the rule
** (and the nearest known flag for a misspelt one). */
static int run_args(int argc, char **argv, const char **spec, const char **out,
                    int *threads, char *err, size_t errn) {
  static const char *const flags[] = {"--out", "--threads", NULL};
  *spec = *out = NULL;
  *threads = 1;
  for (int i = 1; i < argc; i++) {
    const char *v;
    int missing = 0;
    if ((v = run_flag("--out", argc, argv, &i, &missing))) {
      if (!*v) return snprintf(err, errn, "--out needs a directory"), -1;
      *out = v;
    } else if ((v = run_flag("--threads", argc, argv, &i, &missing))) {
      if (parse_threads(v, threads) < 0)
        return snprintf(err, errn, "--threads must be an integer from 1 to 1024, got '%s'", v), -1;
    } else if (missing) {
      return snprintf(err, errn, "%s needs a value", argv[i]), -1;
    } else if (argv[i][0] == '-') {
      char name[64], hint[96];
      snprintf(name, sizeof name, "%.*s", (int)strcspn(argv[i], "="), argv[i]);
      return snprintf(err, errn, "unknown option '%s'%s", argv[i],
                      cr_suggest_text(hint, sizeof hint, name, flags)), -1;
    } else if (*spec) {
      return snprintf(err, errn, "one SPEC.json only; '%s' is a second", argv[i]), -1;
    } else {
      *spec = argv[i];
    }
  }
  if (!*spec) return snprintf(err, errn, "no SPEC.json given"), -1;
  if (!*out) return snprintf(err, errn, "--out DIR is required (where result.h5 and result.json go)"), -1;
  return 0;
}

/* dir made absolute (against the working directory; dir need not exist)
** into out; 0, or -1 with errno. */
static int absolute_dir(const char *dir, char *out, size_t n) {
  char cwd[PATH_MAX];
  int w;
  if (dir[0] == '/') w = snprintf(out, n, "%s", dir);
  else if (!getcwd(cwd, sizeof cwd)) return -1;
  else w = snprintf(out, n, "%s/%s", cwd, dir);
  if (w < 0 || (size_t)w >= n) return errno = ENAMETOOLONG, -1;
  return 0;
}

static int cmd_run(int argc, char **argv) {
  const char *spec_path, *out;
  int threads;
  char err_text[256];
  if (run_args(argc, argv, &spec_path, &out, &threads, err_text, sizeof err_text) < 0) {
    fprintf(stderr, "creepd run: %s\n", err_text);
    return run_usage();
  }
  /* Absolute, because engines that run another program in a directory of
  ** their own (the LAMMPS backend, in each angle's) hand it paths under out. */
  char out_abs[PATH_MAX];
  if (absolute_dir(out, out_abs, sizeof out_abs) < 0) {
    fprintf(stderr, "creepd run: --out %s: %s\n", out, strerror(errno));
    return 1;
  }
  out = out_abs;
  json_error_t jerr;
  json_t *spec = json_load_file(spec_path, JSON_REJECT_DUPLICATES, &jerr);
  if (!spec) {
    fprintf(stderr, "creepd run: %s is not valid JSON: %s (line %d, column %d)\n", spec_path,
            jerr.text, jerr.line, jerr.column);
    return 2;
  }
  char real[PATH_MAX], base[PATH_MAX];
  snprintf(base, sizeof base, "%s", realpath(spec_path, real) ? real : spec_path);
  cr_spec_opts opts = {.allow_paths = 1, .base_dir = dirname(base)};
  submission sub;
  cr_error err;
  cr_error_clear(&err);
  if (submission_validate(spec, 0, &opts, &sub, &err) < 0) {
    fprintf(stderr, "creepd run: invalid spec %s: %s\n", spec_path, err.message);
    json_decref(spec);
    return err.code == CR_EINVAL ? 2 : 1;
  }
  json_decref(spec);

  struct sigaction sa = {0};
  sa.sa_handler = on_sigint;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  cr_h5_lock();
  cr_h5_quiet();
  cr_h5_unlock();
  run_progress prog = {isatty(STDERR_FILENO), time_mono_s(), 0, 0};
  cr_run_ctx ctx = {.progress = run_on_progress, .progress_user = &prog,
                    .cancel = &run_cancel, .threads = threads,
                    .checkpoint_dir = NULL, .checkpoint_interval_s = 0};
  json_t *result = NULL;
  char sha256[65];
  fprintf(stderr, "creepd run: %s (kind %s, spec_hash %.12s)\n", spec_path, sub.kind->name,
          sub.spec_hash);
  int rc = result_run_into(sub.kind, sub.params, &ctx, out, 0, &result, sha256, &err);
  if (prog.tty) fputc('\n', stderr);
  submission_free(&sub);
  json_decref(result);
  if (rc != CR_OK) {
    fprintf(stderr, "creepd run: %s: %s\n", cr_code_name(err.code), err.message);
    return 1;
  }
  fprintf(stderr, "creepd run: wrote %s/%s (sha256 %s) and %s/%s in %.3f s\n", out,
          RESULT_H5_NAME, sha256, out, RESULT_JSON_NAME, time_mono_s() - prog.t0_s);
  return 0;
}

int main(int argc, char **argv) {
  json_object_seed(0); /* before any thread exists (jansson's rule) */
  /* HDF5 1.10's H5Fclose, when the file's final flush fails (a full or
  ** read-only disk), frees the file but leaves its id registered; the
  ** library's atexit handler then closes that id again and crashes
  ** (SIGSEGV in H5F__close_cb, inside H5_term_library).  Every file creepd
  ** opens is closed on every path before exit, so the handler has nothing
  ** to do but that: it is not installed.  Must precede any HDF5 call. */
  H5dont_atexit();
#ifdef CREEPD_EXTRA_KINDS
  CREEPD_EXTRA_KINDS();
#endif
  kinds_init();
  if (argc < 2) {
    config_usage();
    return 2;
  }
  if (strcmp(argv[1], "--version") == 0 || strcmp(argv[1], "version") == 0) {
    printf("creepd %s\n", CREEPD_VERSION);
    return 0;
  }
  if (strcmp(argv[1], "serve") == 0) return cmd_serve(argc - 1, argv + 1);
  if (strcmp(argv[1], "run") == 0) return cmd_run(argc - 1, argv + 1);
  if (strcmp(argv[1], "user") == 0) return user_admin_main(argc - 1, argv + 1);
  if (strcmp(argv[1], "gc") == 0) return gc_main(argc - 1, argv + 1);
  /* Hidden: the daemon's reader of HDF5 uploads (packing_sandbox.h). */
  if (strcmp(argv[1], "packing-convert") == 0)
    return packing_sandbox_child_main(argc - 1, argv + 1);
  if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "help") == 0) {
    config_usage();
    return 0;
  }
  fprintf(stderr, "creepd: unknown command \"%s\"\n", argv[1]);
  config_usage();
  return 2;
}
