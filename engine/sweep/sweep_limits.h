/*
** sweep_limits: the daemon's say over dem_sweep jobs.
**
** A sweep is refused (422) when it asks for more than the server allows, and
** the LAMMPS backend needs to know how to launch MPI on this installation.
** Neither belongs in a request: they are the kind's config (cr_kind
** configure(), from the daemon's settings), handed to validate() as
** cr_spec_opts.config and to run() as cr_run_ctx.config; NULL means the
** defaults.  Packing ids likewise: a request names an uploaded or previously
** prepared packing by id, and only the host's resolver (cr_kind_host
** resolve_input, in the same two records) turns that id into a file in its
** data directory.  Without one, ids are refused.
*/
#ifndef CR_SWEEP_LIMITS_H
#define CR_SWEEP_LIMITS_H

#include <stddef.h>

#include <jansson.h>

#include "cr_error.h"
#include "kind.h"

#define CR_SWEEP_CMD_MAX 1024

typedef struct cr_sweep_limits {
  /* Estimated cost = grains x (preparation steps + the sum over every
  ** (theta, amplitude) run of its steps).  Above this: 422 with the estimate. */
  double max_grain_steps;        /* default 1e13 (~ a week on one core) */
  long long max_grains;          /* default 5,000,000 */
  int max_angle_runs;            /* theta x amplitude pairs, default 256 */
  int max_threads_per_angle;     /* default 64 */
  int max_mpi_ranks;             /* params.mpi_ranks above this: 422; default
                                 ** the number of online CPUs */
  /* LAMMPS launch (engine "lammps").  Commands are split on blanks (no shell
  ** is involved); an absolute path or a name looked up on PATH. */
  char lammps_command[CR_SWEEP_CMD_MAX];   /* default "lmp" */
  char mpirun_command[CR_SWEEP_CMD_MAX];   /* default "mpirun" */
  char mpirun_hostfile[CR_SWEEP_CMD_MAX];  /* "" = none; else --hostfile FILE */
  /* Extra mpirun arguments, e.g. "--mca btl_tcp_if_include eth0". */
  char mpirun_extra_args[CR_SWEEP_CMD_MAX];
  int mpirun_oversubscribe;      /* 1: pass --oversubscribe (default 1) */
  /* 1: as root, pass --allow-run-as-root and set OMPI_ALLOW_RUN_AS_ROOT(_CONFIRM)
  ** for the child (default 1; Open MPI refuses root otherwise). */
  int mpirun_allow_root;
  /* 1: run even a 1-rank job through mpirun; 0 (default): exec lmp directly. */
  int mpirun_single_rank;
  /* Seconds between SIGTERM and SIGKILL of a cancelled LAMMPS process group. */
  double kill_grace_s;           /* default 0.3 */
} cr_sweep_limits;

void cr_sweep_limits_default(cr_sweep_limits *l);
/* The defaults overridden by the daemon's settings (config keys
** sweep_max_grain_steps, sweep_max_grains, sweep_max_angle_runs,
** sweep_max_threads_per_angle, sweep_max_mpi_ranks, lammps_command,
** mpirun_command, mpirun_hostfile, mpirun_extra_args; absent keys keep the
** default).  -1 with err set when a value has the wrong type or does not
** fit. */
int cr_sweep_limits_from_settings(const json_t *settings, cr_sweep_limits *l,
                                  cr_error *err);
/* A copy of the kind's config (NULL: the defaults). */
void cr_sweep_limits_get(const void *config, cr_sweep_limits *out);

/* Turns a packing id into a readable file through the host's resolver: an
** HDF5 packing (dem_packing_*_h5) or a LAMMPS data file (atom_style
** sphere); the kind tells them apart by the HDF5 signature.  Returns 0 and
** writes path, or -1 with err set (field "params.packing.id", e.g. "no
** packing with id ..."; without a host resolver: "packing ids are resolved
** by the daemon"). */
int cr_sweep_resolve_packing(const cr_kind_host *host, const char *packing_id,
                             char *path, size_t path_size, cr_error *err);

#endif
