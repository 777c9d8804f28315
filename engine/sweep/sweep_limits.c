/*
** sweep_limits: the defaults, the daemon's settings and the packing-id
** resolver call (see sweep_limits.h).  No process state: the limits travel
** in the kind's config and the resolver in the host record.
*/
#include "sweep_limits.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "settings.h"

void cr_sweep_limits_default(cr_sweep_limits *l) {
  memset(l, 0, sizeof *l);
  l->max_grain_steps = 1e13;
  l->max_grains = 5000000;
  l->max_angle_runs = 256;
  l->max_threads_per_angle = 64;
  long cpus = sysconf(_SC_NPROCESSORS_ONLN);
  l->max_mpi_ranks = cpus > 0 ? (int)cpus : 1;
  snprintf(l->lammps_command, sizeof l->lammps_command, "lmp");
  snprintf(l->mpirun_command, sizeof l->mpirun_command, "mpirun");
  l->mpirun_oversubscribe = 1;
  l->mpirun_allow_root = 1;
  l->mpirun_single_rank = 0;
  l->kill_grace_s = 0.3;
}

void cr_sweep_limits_get(const void *config, cr_sweep_limits *out) {
  if (config) *out = *(const cr_sweep_limits *)config;
  else cr_sweep_limits_default(out);
}

static int int_key(const json_t *settings, const char *key, int *out, cr_error *err) {
  double x = *out;
  if (cr_settings_number(settings, key, &x, err) < 0) return -1;
  if (!(x >= 1 && x <= 1e9) || x != (double)(int)x)
    return cr_error_set(err, CR_EINVAL, key, "%s must be an integer >= 1", key), -1;
  *out = (int)x;
  return 0;
}

static int text_key(const json_t *settings, const char *key, char *out, size_t n,
                    cr_error *err) {
  const json_t *v = json_object_get(settings, key);
  if (!v) return 0;
  if (!json_is_string(v) || json_string_length(v) >= n)
    return cr_error_set(err, CR_EINVAL, key, "%s must be a string shorter than %zu bytes",
                        key, n), -1;
  snprintf(out, n, "%s", json_string_value(v));
  return 0;
}

int cr_sweep_limits_from_settings(const json_t *settings, cr_sweep_limits *l,
                                  cr_error *err) {
  cr_sweep_limits_default(l);
  if (!settings) return 0;
  int grains = (int)l->max_grains;
  int rc = cr_settings_number(settings, "sweep_max_grain_steps", &l->max_grain_steps, err);
  if (rc == 0) rc = int_key(settings, "sweep_max_grains", &grains, err);
  if (rc == 0) rc = int_key(settings, "sweep_max_angle_runs", &l->max_angle_runs, err);
  if (rc == 0)
    rc = int_key(settings, "sweep_max_threads_per_angle", &l->max_threads_per_angle, err);
  if (rc == 0) rc = int_key(settings, "sweep_max_mpi_ranks", &l->max_mpi_ranks, err);
  if (rc == 0)
    rc = text_key(settings, "lammps_command", l->lammps_command, sizeof l->lammps_command, err);
  if (rc == 0)
    rc = text_key(settings, "mpirun_command", l->mpirun_command, sizeof l->mpirun_command, err);
  if (rc == 0)
    rc = text_key(settings, "mpirun_hostfile", l->mpirun_hostfile, sizeof l->mpirun_hostfile,
                  err);
  if (rc == 0)
    rc = text_key(settings, "mpirun_extra_args", l->mpirun_extra_args,
                  sizeof l->mpirun_extra_args, err);
  l->max_grains = grains;
  return rc;
}

int cr_sweep_resolve_packing(const cr_kind_host *host, const char *packing_id,
                             char *path, size_t path_size, cr_error *err) {
  static const char field[] = "params.packing.id";
  if (!host || !host->resolve_input)
    return cr_error_set(err, CR_EINVAL, field,
                        "packing ids are resolved by the daemon, and none is "
                        "configured here"), -1;
  if (path_size) path[0] = '\0';
  cr_error mine;
  cr_error_clear(&mine);
  if (host->resolve_input(host->user, packing_id, path, path_size, &mine) == 0 && path[0])
    return 0;
  if (mine.code == CR_OK)
    return cr_error_set(err, CR_EINVAL, field, "no packing with id \"%.64s\"",
                        packing_id), -1;
  /* Keep the resolver's text but make sure the field path is there. */
  if (mine.field[0]) {
    if (err && err->code == CR_OK) *err = mine;
  } else {
    cr_error_set(err, mine.code, field, "%s", mine.message);
  }
  return -1;
}
