/*
** bench_sweep: one small dem_sweep, timed on the native engine and on the
** LAMMPS backend in the same run, from the same packing (prepared once,
** untimed, then named by id), through the kind interface as the daemon
** calls it.
**
**   bench_sweep [--grains N] [--steps S] [--angles "24,28"] [--ranks R]
**               [--E PA] [--keep DIR]
**
** Prints, per engine configuration, the wall time of every angle (from the
** result: the backend's own clock), the run's total wall time, and the
** overhead outside the angles (staging the packing, the result file, the
** collapse; with one angle worker: total - sum of angles), then the ratio
** LAMMPS / native per angle and end to end.  Figures go to docs/sweep.md.
*/
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "h5util.h"
#include "sweep_kind.h"
#include "sweep_limits.h"
#include "mono_clock.h"

static char packing_path[1024];

static int resolve(void *user, const char *id, char *path, size_t n, cr_error *err) {
  (void)user;
  (void)id;
  (void)err;
  snprintf(path, n, "%s", packing_path);
  return 0;
}

static cr_sweep_limits limits;
static const cr_kind_host host = {resolve, NULL};

typedef struct config {
  const char *label;
  const char *engine;
  int threads, ranks;
} config;

static int run(const char *dir, const char *params_text, json_t **result,
               double *wall) {
  json_error_t je;
  json_t *params = json_loads(params_text, 0, &je);
  if (!params) {
    fprintf(stderr, "bad params: %s\n%s\n", je.text, params_text);
    return -1;
  }
  cr_error err;
  cr_error_clear(&err);
  cr_spec_opts opts = {.allow_paths = 0, .config = &limits, .host = &host};
  json_t *canon = cr_kind_dem_sweep.validate(params, NULL, &opts, &err);
  json_decref(params);
  if (!canon) {
    fprintf(stderr, "validate: %s\n", err.message);
    return -1;
  }
  char h5[1200], ckpt[1200];
  mkdir(dir, 0750);
  snprintf(h5, sizeof h5, "%s/result.h5", dir);
  snprintf(ckpt, sizeof ckpt, "%s/checkpoint", dir);
  mkdir(ckpt, 0750);
  cr_run_ctx ctx = {.threads = 1, .checkpoint_dir = ckpt, .checkpoint_interval_s = 300,
                    .config = &limits, .host = &host};
  double t0 = cr_mono_s();
  int rc = cr_kind_dem_sweep.run(canon, &ctx, h5, result, &err);
  *wall = cr_mono_s() - t0;
  json_decref(canon);
  if (rc) fprintf(stderr, "run: %s\n", err.message);
  return rc ? -1 : 0;
}

int main(int argc, char **argv) {
  long grains = 1000, steps = 20000, ranks = 2;
  double E = 5e6;
  const char *angles = "24,28";
  const char *keep = NULL;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!strcmp(argv[i], "--grains")) grains = atol(argv[i + 1]);
    else if (!strcmp(argv[i], "--steps")) steps = atol(argv[i + 1]);
    else if (!strcmp(argv[i], "--angles")) angles = argv[i + 1];
    else if (!strcmp(argv[i], "--ranks")) ranks = atol(argv[i + 1]);
    else if (!strcmp(argv[i], "--E")) E = atof(argv[i + 1]);
    else if (!strcmp(argv[i], "--keep")) keep = argv[i + 1];
    else {
      fprintf(stderr, "usage: bench_sweep [--grains N] [--steps S] [--angles A,B] "
                      "[--ranks R] [--E PA] [--keep DIR]\n");
      return 2;
    }
  }
  cr_h5_quiet();
  char tmpl[] = "/tmp/bench_sweep.XXXXXX";
  const char *dir = keep ? keep : mkdtemp(tmpl);
  if (!dir) return 1;
  mkdir(dir, 0750);
  cr_sweep_limits_default(&limits);
  limits.max_mpi_ranks = (int)ranks;
  /* dt and skin explicit: identical for every configuration. */
  double dt = 0.04 * M_PI * 0.0013 * sqrt(2500 / (E / 2.9)) / (0.1631 * 0.45 + 0.8766);
  char law[512], common[1024];
  snprintf(law, sizeof law,
           "\"contact\": {\"E_Pa\": %.6g, \"damping\": \"tsuji\"}, \"timestep_s\": %.6g,"
           " \"skin_m\": 0.001", E, dt);
  snprintf(common, sizeof common,
           "%s, \"theta_deg\": [%s], \"run_steps\": %ld, \"average_last_steps\": %ld,"
           " \"samples\": 50, \"bins\": 20", law, angles, steps, steps / 2);
  /* The packing, once: a layer about 10 d deep on a 5:1 box (L_y >= 4 d). */
  double side = sqrt((double)grains * 2.17e-8 / (0.6 * 10 * 0.0034)) / 0.0034;
  double L_y = fmax(4.0, side / sqrt(5.0));
  char text[4096], sub[1200];
  snprintf(text, sizeof text,
           "{\"grains\": {\"count\": %ld, \"diameter_m\": [0.0026, 0.0042]},"
           " \"box\": {\"L_x_d\": %.3f, \"L_y_d\": %.3f}, \"prepare\": {\"settle_s\": 0.3},"
           " %s, \"theta_deg\": [0], \"run_steps\": 2, \"average_last_steps\": 2,"
           " \"samples\": 2, \"blocks\": 2}",
           grains, 5 * L_y, L_y, law);
  json_t *r;
  double wall;
  snprintf(sub, sizeof sub, "%s/prepare", dir);
  printf("bench_sweep: %ld grains, %ld steps per angle, angles [%s], E %.3g Pa, dt %.4g s\n",
         grains, steps, angles, E, dt);
  if (run(sub, text, &r, &wall) < 0) return 1;
  json_decref(r);
  snprintf(packing_path, sizeof packing_path, "%s/prepare/packing.h5", dir);
  printf("packing prepared in %.2f s (untimed below)\n\n", wall);

  config configs[] = {{"native, 1 thread", "native", 1, 1},
                      {"native, 2 threads", "native", 2, 1},
                      {"lammps, mpirun -np R", "lammps", 1, (int)ranks}};
  double total[3] = {0}, angle_sum[3] = {0};
  json_t *results[3] = {0};
  for (int c = 0; c < 3; c++) {
    snprintf(text, sizeof text,
             "{\"packing\": {\"id\": \"bench\"}, %s, \"engine\": \"%s\","
             " \"threads_per_angle\": %d, \"mpi_ranks\": %d}",
             common, configs[c].engine, configs[c].threads, configs[c].ranks);
    snprintf(sub, sizeof sub, "%s/run-%d", dir, c);
    if (run(sub, text, &results[c], &total[c]) < 0) return 1;
    json_t *a;
    size_t i;
    printf("%-22s", configs[c].label);
    json_array_foreach(json_object_get(results[c], "angles"), i, a) {
      double w = json_number_value(json_object_get(a, "wall_s"));
      angle_sum[c] += w;
      printf("  theta %g: %7.2f s", json_number_value(json_object_get(a, "theta_deg")), w);
    }
    double over = total[c] - angle_sum[c];
    printf("  | total %7.2f s, outside the angles %.3f s (%.2f%%)\n", total[c], over,
           100 * over / total[c]);
  }
  printf("\nparticle-steps/s per angle: native 1 thread %.3g, native 2 threads %.3g, "
         "lammps %ld ranks %.3g\n",
         (double)grains * steps * json_array_size(json_object_get(results[0], "angles")) / angle_sum[0],
         (double)grains * steps * json_array_size(json_object_get(results[1], "angles")) / angle_sum[1],
         ranks,
         (double)grains * steps * json_array_size(json_object_get(results[2], "angles")) / angle_sum[2]);
  printf("ratio lammps / native (end to end): %.2f (1 thread), %.2f (2 threads)\n",
         total[2] / total[0], total[2] / total[1]);
  printf("ratio lammps / native (sum of angles): %.2f (1 thread), %.2f (2 threads)\n",
         angle_sum[2] / angle_sum[0], angle_sum[2] / angle_sum[1]);
  for (int c = 0; c < 3; c++) json_decref(results[c]);
  if (!keep) {
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", dir);
  }
  return 0;
}
