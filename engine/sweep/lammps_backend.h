/*
** lammps_backend: runs one angle of a sweep with LAMMPS (engine "lammps").
**
** The angle runs as a chain of segments, each one `mpirun -np N lmp` (or a
** bare `lmp` for one rank) child process on a generated deck
** (lammps_deck.h) in DIR/lammps/.  Each segment ends with a restart file;
** between segments the backend commits DIR/checkpoint.h5 (the step reached
** and the averaging window's accumulator), so an angle killed at any moment
** resumes from its last segment.  Segments are sized from the measured step
** rate to last about one checkpoint interval.  While a segment runs, the
** thermo log gives progress, and the per-grain dump frames (unwrapped
** positions, velocities, per-atom virial stress) are read back as soon as
** they are complete and fed to the same averaging window (cr_dem_window) as
** the native engine, then deleted.  Cancel kills the process group.  A
** LAMMPS failure (missing binary, bad deck, crash, lost atoms) fails the
** angle with LAMMPS's first ERROR line and last log lines in the message.
** The last segment also writes the grains (write_data), read back into
** DIR/end_state.h5: the angle's final state, as the native engine keeps it.
**
** Unlike the native engine, a resumed LAMMPS angle is not bit-identical to
** an uninterrupted one: each segment starts with LAMMPS's setup (forces from
** full-step velocities, no history increment), as any LAMMPS restart does.
*/
#ifndef CR_LAMMPS_BACKEND_H
#define CR_LAMMPS_BACKEND_H

#include "sweep_angle.h"

/* Runs (or resumes) job's angle to the end of its window (a
** cr_sweep_backend).  Returns 0 with *window and *rec filled, or a cr_code
** with err set (CR_ECANCELLED when cancelled). */
int cr_lammps_angle_run(const cr_sweep_angle_job *job,
                        cr_sweep_angle_record *rec, cr_dem_window **window,
                        cr_error *err);

/* Whether a run of `ranks` ranks goes through mpirun (else lmp alone). */
int cr_lammps_via_mpirun(const cr_sweep_limits *lim, long long ranks);

/* The command line of one segment (for tests and docs): writes argv (NULL
** terminated, words in buf) and the extra environment (env, NULL
** terminated, at most 3 strings in env_buf).  mpi_session_dir, if not
** NULL, is the private Open MPI session directory of this run. */
int cr_lammps_command(const cr_sweep_limits *lim, long long ranks,
                      const char *deck, const char *log,
                      const char *mpi_session_dir, char *buf, size_t buf_size,
                      char **argv, int max_argv, char **env, char *env_buf,
                      size_t env_buf_size);

#endif
