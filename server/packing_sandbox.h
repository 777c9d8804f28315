/*
** packing_sandbox: an uploaded HDF5 packing is read in a child process with
** bounded memory and time (docs/daemon.md, "Limits on hostile input").
**
** HDF5 1.10.8 itself allocates without end, or for minutes, on some corrupt
** files (tests/server/hdf5-hostile); inside the daemon such an upload would
** hold its thread, the process-wide HDF5 lock and the daemon's memory.  So
** the daemon spawns its own binary (/proc/self/exe, posix_spawn: the daemon
** is threaded) as `creepd packing-convert`, which sets its own rlimits,
** reads the upload with the usual readers and checks (packings_read_upload)
** and writes the grains, or its refusal, to its stdout as a flat binary
** stream (engine/dem/packing_wire.h).  The parent reads that stream with a
** deadline and a watch on the child's resident memory, kills and reaps the
** child past either or when the stream breaks its rules (its sizes against
** the limits, its length exact), and the caller checks the grains again
** (packings_write_canonical) and writes the canonical file itself: the
** HDF5 library in the daemon never reads a byte that a client or the
** child wrote.  Uploads are checked at most max_concurrent_uploads at a
** time (http.c), so that many children at most.
**
** Only the daemon's main enables this (packing_sandbox_enable); without it
** (unit tests and fuzz harnesses that link creepd_core and have no daemon
** binary) packings_ingest reads in process.
*/
#ifndef CREEPD_PACKING_SANDBOX_H
#define CREEPD_PACKING_SANDBOX_H

#include <stddef.h>

#include "cr_error.h"
#include "dem.h"

typedef struct packing_sandbox_limits {
  size_t max_bytes;      /* packing_read_max_bytes: the child's memory */
  double timeout_s;      /* packing_read_timeout_s: its CPU and wall time */
  long long max_grains;  /* sweep_max_grains, as packings_init has it */
} packing_sandbox_limits;

/* From now on HDF5 uploads are read by children running exe.  Call before
** threads start (it copies the environment).  0, or -1 (out of memory). */
int packing_sandbox_enable(const char *exe, const packing_sandbox_limits *lim);
int packing_sandbox_enabled(void);

/* The upload at in read and checked by a child: 0 with its grains in *s
** (the caller frees them), *walls and the *rules they passed; or -1 with
** *err: the child's refusal in its words and on its field (CR_EINVAL on
** "body" for what the readers refuse), CR_EINVAL on "body" for a child
** stopped at its limits ("could not be read within ...") or whose answer
** broke the stream's rules, CR_EIO when no child could run. */
int packing_sandbox_read(const char *in, dem_state *s, dem_walls_kind *walls,
                         dem_packing_rules *rules, cr_error *err);

/* `creepd packing-convert --max-bytes B --timeout-s S --max-grains N
** --parent PID IN`, the child's side; its exit status. */
int packing_sandbox_child_main(int argc, char **argv);

#endif
