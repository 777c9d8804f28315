/*
** bench_landscape: speed of the landscape engine, explicit against implicit.
**
** Prints one table from one run: the ocr-fig5 preset (40 cells, 20 Myr)
** with both schemes, and the implicit scheme at 1e4 and 1e5 cells, each
** with wall time (the engine's own clock) and CPU time of the process
** (steadier on a shared machine), steps (taken / rejected), accuracy against the exact
** steady state (max relative face-gradient error, max |z - z_exact|), mass
** balance and peak RSS.  Each case runs in its own child process so that
** its peak RSS is its own.  The explicit scheme at 1e4 and 1e5 cells would
** need ~1e10 steps; its row is an estimate from a short timed run (the
** steady state's max dq/dS sets the Courant step).
**
** Usage: bench_landscape [--small]   (--small: skip the 1e5-cell row)
*/
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "flux_law.h"
#include "landscape_kind.h"

typedef struct row {
  double wall_s, cpu_s, rel_S, abs_z_m, mass, max_dq;
  long long steps, rejected;
  long rss_kb;
  int ok;
} row;

/* Runs params (over the ocr-fig5 preset) in this process; fills r. */
static void run_case(const char *params_text, row *r) {
  cr_error err;
  cr_error_clear(&err);
  json_t *params = json_loads(params_text, 0, NULL);
  cr_spec_opts opts = {.allow_paths = 0};
  json_t *canonical = cr_kind_landscape.validate(params, "ocr-fig5", &opts, &err);
  json_decref(params);
  if (!canonical) {
    fprintf(stderr, "invalid: %s\n", err.message);
    return;
  }
  char path[64];
  snprintf(path, sizeof path, "/tmp/bench_landscape.%d.h5", (int)getpid());
  json_t *res = NULL;
  int rc = cr_kind_landscape.run(canonical, NULL, path, &res, &err);
  unlink(path);
  json_decref(canonical);
  if (rc) {
    fprintf(stderr, "run failed: %s\n", err.message);
    return;
  }
  const json_t *fve = json_object_get(res, "final_vs_exact");
  r->wall_s = json_number_value(json_object_get(res, "wall_time_s"));
  r->steps = json_integer_value(json_object_get(res, "steps"));
  r->rejected = json_integer_value(json_object_get(res, "rejected_steps"));
  r->rel_S = json_number_value(json_object_get(fve, "max_rel_S_error"));
  r->abs_z_m = json_number_value(json_object_get(fve, "max_abs_z_error_m"));
  r->mass = json_number_value(json_object_get(res, "mass_balance_error"));
  /* Largest dq/dS of the final state, for the explicit estimate. */
  const json_t *S = json_object_get(json_object_get(res, "final"), "S");
  const json_t *law = json_object_get(res, "flux_law");
  cr_flux_law fl = {.type = CR_LAW_GLASSY,
                    .S_c = json_number_value(json_object_get(law, "S_c")),
                    .q_sc = json_number_value(json_object_get(law, "q_sc")),
                    .A = json_number_value(json_object_get(law, "A")),
                    .beta = json_number_value(json_object_get(law, "beta"))};
  double m = 0, q, dq;
  for (size_t j = 0; j < json_array_size(S); j++) {
    cr_flux_eval(&fl, json_number_value(json_array_get(S, j)), &q, &dq);
    if (dq > m) m = dq;
  }
  r->max_dq = m;
  r->ok = 1;
  json_decref(res);
}

/* Forks, runs the case in the child, returns its row with its peak RSS. */
static row measure(const char *params_text) {
  row r;
  memset(&r, 0, sizeof r);
  int fd[2];
  if (pipe(fd) < 0) return r;
  fflush(stdout);
  pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    run_case(params_text, &r);
    ssize_t w = write(fd[1], &r, sizeof r);
    _exit(w == (ssize_t)sizeof r ? 0 : 1);
  }
  close(fd[1]);
  ssize_t got = pid > 0 ? read(fd[0], &r, sizeof r) : -1;
  close(fd[0]);
  struct rusage ru;
  int status;
  if (pid > 0 && wait4(pid, &status, 0, &ru) == pid) {
    r.rss_kb = ru.ru_maxrss;
    r.cpu_s = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
              (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
  }
  if (got != (ssize_t)sizeof r) r.ok = 0;
  return r;
}

static void print_row(const char *name, long cells, const char *scheme, const row *r) {
  if (!r->ok) {
    printf("%-22s %8ld %-9s  (failed)\n", name, cells, scheme);
    return;
  }
  printf("%-22s %8ld %-9s %10.3f %10.3f %10lld %8lld %10.1e %10.1e %9.1e %9ld\n", name,
         cells, scheme, r->wall_s, r->cpu_s, r->steps, r->rejected, r->rel_S, r->abs_z_m,
         r->mass, r->rss_kb);
}

/* Explicit cost at `cells`: steps from the steady state's Courant step,
** seconds from the time per step of a short explicit run. */
static void explicit_estimate(long cells, double max_dq, const char *name) {
  /* About 2000 steps: long enough to time, short enough to wait for. */
  double dx = 40.0 / (double)cells, dt = 0.3 * dx * dx / max_dq;
  double steps = 2e7 / dt;
  char p[256];
  snprintf(p, sizeof p,
           "{\"cells\": %ld, \"scheme\": \"explicit\", \"snapshots_yr\": [],"
           " \"schedule\": [{\"duration_yr\": %.6g, \"uplift_m_per_yr\": 7.5e-5}]}",
           cells, 2000.0 * dt);
  row r = measure(p);
  double per_step = r.ok && r.steps > 0 ? r.wall_s / (double)r.steps : 0;
  printf("%-22s %8ld %-9s %10.3g %10s %10.3g %8s %10s %10s %9s %9ld   (estimate: %lld "
         "timed steps, %.3g s per step)\n",
         name, cells, "explicit", steps * per_step, "-", steps, "-", "-", "-", "-", r.rss_kb,
         r.steps, per_step);
}

int main(int argc, char **argv) {
  int small = argc > 1 && strcmp(argv[1], "--small") == 0;
  printf("ocr-fig5: glassy law S_c 0.5, q_sc 2e-3 m^2/yr, A 222, beta 2.5, L 40 m, "
         "U 0.075 mm/yr, rho_r/rho_s 2, 20 Myr from flat\n");
  printf("accuracy: final state against the exact steady state (max relative "
         "face-gradient error, max |z - z_exact|)\n\n");
  printf("%-22s %8s %-9s %10s %10s %10s %8s %10s %10s %9s %9s\n", "case", "cells",
         "scheme", "wall_s", "cpu_s", "steps", "rejected", "rel_S_err", "abs_z_m",
         "mass_bal", "rss_kB");
  row ex = measure("{\"scheme\": \"explicit\"}");
  print_row("ocr-fig5", 40, "explicit", &ex);
  row im = measure("{\"scheme\": \"implicit\"}");
  print_row("ocr-fig5", 40, "implicit", &im);
  row im2 = measure("{\"scheme\": \"implicit\", \"solver\": {\"error_tol_m\": 0.01}}");
  print_row("ocr-fig5, tol 1e-2 m", 40, "implicit", &im2);
  row big1 = measure("{\"cells\": 10000}");
  print_row("ocr-fig5 grid", 10000, "implicit", &big1);
  row big2 = {0};
  if (!small) {
    big2 = measure("{\"cells\": 100000}");
    print_row("ocr-fig5 grid", 100000, "implicit", &big2);
  }
  double max_dq = im.ok ? im.max_dq : 0.066;
  explicit_estimate(10000, max_dq, "ocr-fig5 grid");
  if (!small) explicit_estimate(100000, max_dq, "ocr-fig5 grid");
  printf("\n");
  if (ex.ok && im.ok)
    printf("ocr-fig5: implicit is %.0fx faster than explicit in wall time (%.3g s vs "
           "%.3g s), both within %.0e of the exact steady state\n",
           ex.wall_s / im.wall_s, im.wall_s, ex.wall_s,
           ex.rel_S > im.rel_S ? ex.rel_S : im.rel_S);
  if (big1.ok && big2.ok)
    printf("memory: %.0f bytes per cell between 1e4 and 1e5 cells (peak RSS %ld -> %ld kB)\n",
           1024.0 * (double)(big2.rss_kb - big1.rss_kb) / 90000.0, big1.rss_kb, big2.rss_kb);
  return 0;
}
