/*
** sweep_native: runs one angle of a sweep on the native engine (engine
** "native"), a cr_sweep_backend.
**
** The angle is a dem_sim made from the sweep's packing (HDF5) with the run's
** params, stepped in chunks of about a quarter second of wall time up to the
** window start, then sampled every sample_every steps by an observer into
** the averaging window (dem_angle_measure.h).  Every checkpoint_interval_s of wall
** time, and when cancelled, it writes DIR/checkpoint.h5 atomically with the
** core's checkpoint I/O (full dynamic state: positions, velocities, angular
** velocities, forces, contact and floor history, neighbour list, step,
** RNG) plus, in the /user group, the window accumulator and the record of
** the run so far; a run that finds the file resumes from it and, with the
** same thread count, continues bit for bit.  A chained angle (tilt.chain)
** starts from the previous angle's final state instead of the packing and
** leaves its own in DIR/final.h5 for the next one.
*/
#ifndef CR_SWEEP_NATIVE_H
#define CR_SWEEP_NATIVE_H

#include "dem.h"
#include "sweep_angle.h"

/* The sim an angle starts from when it has no checkpoint of its own: the
** sweep's packing, or with job->start_h5 the previous angle's final state
** (contact history included) with this angle's params and its clock at
** step 0.  NULL with err set on failure. */
dem_sim *cr_native_angle_start(const cr_sweep_angle_job *job, cr_error *err);

int cr_native_angle_run(const cr_sweep_angle_job *job,
                        cr_sweep_angle_record *rec, cr_dem_window **window,
                        cr_error *err);

#endif
