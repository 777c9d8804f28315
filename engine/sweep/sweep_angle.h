/*
** sweep_angle: one run of a sweep (one theta, one perturbation amplitude),
** as the orchestrator hands it to a backend and as its outcome is kept.
**
** A backend (native: sweep_native.h, LAMMPS: lammps_backend.h) runs the
** angle from the sweep's packing to the end of its averaging window,
** checkpointing into job->dir and resuming from a checkpoint found there,
** reporting steps through job->status, and stopping within a second of
** *job->cancel.  It hands back the closed averaging window and a small
** record (steps, time step, grain means, wall time).  Both are written to
** DIR/result.h5 (atomically), which is what makes an angle finished: a re-run
** reads them back instead of recomputing.  The analysis (profiles, kink,
** jackknife errors, surface flow) is recomputed from the window whenever it
** is needed (dem_angle_measure.h, the dem kind's own), so it is the same
** code and the same numbers for both engines, for fresh and reloaded angles
** and for a `dem` job on the same input.
*/
#ifndef CR_SWEEP_ANGLE_H
#define CR_SWEEP_ANGLE_H

#include <stdatomic.h>
#include <stdint.h>

#include "cr_error.h"
#include "dem_angle.h"
#include "dem_spec.h"
#include "sweep_limits.h"
#include "sweep_spec.h"
#include "window.h"

typedef enum {
  CR_ANGLE_PENDING = 0,
  CR_ANGLE_RUNNING,
  CR_ANGLE_DONE,
  CR_ANGLE_FAILED,
  CR_ANGLE_CANCELLED
} cr_sweep_angle_state;

/* Written by the angle's worker, read by the progress reporter. */
typedef struct cr_sweep_angle_status {
  atomic_int state;               /* cr_sweep_angle_state */
  atomic_llong step;              /* steps done */
  atomic_llong total_steps;
  _Atomic double steps_per_s;     /* measured, 0 until known */
  _Atomic double wall_s;          /* wall time spent on this angle */
} cr_sweep_angle_status;

/* Test hook (native engine): at exactly this step (> 0) the angle writes its
** checkpoint, runs lose_steps more steps and stops as if killed: it returns
** CR_ECANCELLED without writing again, so a resume redoes those steps. */
typedef struct cr_sweep_interrupt {
  long long at_step;
  long long lose_steps;
} cr_sweep_interrupt;

typedef struct cr_sweep_angle_job {
  const cr_sweep_spec *spec;
  cr_dem_angle_spec angle;        /* this run's engine and measurement spec */
  const cr_sweep_limits *limits;
  size_t index;                   /* run k of the sweep */
  char dir[CR_SWEEP_PATH_MAX];    /* the angle's work directory */
  const char *packing_h5;         /* the sweep's packing (HDF5) */
  const char *packing_data;       /* ... as a LAMMPS data file (lammps) */
  double checkpoint_interval_s;   /* wall clock */
  const atomic_int *cancel;
  cr_sweep_angle_status *status;
  cr_sweep_interrupt interrupt;   /* tests only; zero otherwise */
  /* tilt history (params.tilt.chain): the previous angle's final state
  ** (its DIR/final.h5; "": start from the packing), and whether this
  ** angle writes its own for the next one */
  char start_h5[CR_SWEEP_PATH_MAX + 32];
  int save_final;
} cr_sweep_angle_job;

/* A chained angle's final state, in its directory: a dem checkpoint
** (positions, velocities, angular velocities, forces, contact and wall
** histories), written atomically before the angle's result.h5. */
#define CR_SWEEP_FINAL_STATE "final.h5"
/* Every angle's state at its end, as an HDF5 packing (group /packing,
** dem_packing_write_h5), written before its result.h5 (the native engine
** from its state, the LAMMPS backend from its last segment's write_data):
** the sweep's result file keeps it as <angle>/final_state. */
#define CR_SWEEP_END_STATE "end_state.h5"

/* What a finished angle keeps besides its closed window. */
typedef struct cr_sweep_angle_record {
  char engine[16];
  long long steps, n_grains, n_mobile;
  double timestep_s, sim_time_s, wall_s;
  double d_mean_m, rho_kg_m3;     /* of the mobile grains */
  double floor_z_m;
  int resumed;                    /* continued a checkpoint */
} cr_sweep_angle_record;

/* A backend: runs job to the end; on success *window is the (not yet
** closed) window, owned by the caller. */
typedef int (*cr_sweep_backend)(const cr_sweep_angle_job *job,
                                cr_sweep_angle_record *rec,
                                cr_dem_window **window, cr_error *err);

/* The perturbation seed of a run: a hash of the sweep's seed, theta and
** amplitude, so that adding or reordering angles leaves the others as
** they were. */
uint64_t cr_sweep_run_seed(const cr_sweep_spec *s, double theta_deg,
                           double perturbation_m);
/* The one-angle spec of run k (engine params, steps, window, analysis). */
void cr_sweep_angle_spec_of(const cr_sweep_spec *s, size_t k,
                            cr_dem_angle_spec *out);

/* DIR/result.h5 (atomic) and back; load returns 1 when it is absent. */
int cr_sweep_angle_save(const char *dir, const cr_sweep_angle_record *rec,
                        const cr_dem_window *w, cr_error *err);
int cr_sweep_angle_load(const char *dir, cr_sweep_angle_record *rec,
                        cr_dem_window **w, cr_error *err);

/* The full result of a finished angle: analysis of w plus the record. */
int cr_sweep_angle_result(const cr_dem_angle_spec *spec,
                          const cr_sweep_angle_record *rec, cr_dem_window *w,
                          cr_dem_angle_result *res, cr_error *err);

#endif
