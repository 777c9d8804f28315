/*
** packing_sandbox: an uploaded HDF5 packing is read in a child process with
** bounded memory and time (docs/daemon.md, "Limits on hostile input").
**
** HDF5 1.10.8 itself allocates without end, or for minutes, on some corrupt
** files (tests/server/hdf5-hostile); inside the daemon such an upload would
** hold its thread, the process-wide HDF5 lock and the daemon's memory.  So
** the daemon spawns its own binary (/proc/self/exe, posix_spawn: the daemon
** is threaded) as `creepd packing-convert`, which sets its own rlimits,
** reads the upload with the usual readers and checks (packings_convert) and
** writes a canonical creepd packing, or writes the refusal to its stdout.
** The parent waits with a deadline and a watch on the child's resident
** memory, kills and reaps it past either, and then reads only the file
** creepd's writer made.  Uploads are checked at most max_concurrent_uploads
** at a time (http.c), so that many children at most.
**
** Only the daemon's main enables this (packing_sandbox_enable); without it
** (unit tests and fuzz harnesses that link creepd_core and have no daemon
** binary) packings_ingest reads in process.
*/
#ifndef CREEPD_PACKING_SANDBOX_H
#define CREEPD_PACKING_SANDBOX_H

#include <stddef.h>

#include "cr_error.h"

typedef struct packing_sandbox_limits {
  size_t max_bytes;      /* packing_read_max_bytes: the child's memory */
  double timeout_s;      /* packing_read_timeout_s: its CPU and wall time */
  long long max_grains;  /* sweep_max_grains, as packings_init has it */
} packing_sandbox_limits;

/* From now on HDF5 uploads are read by children running exe.  Call before
** threads start (it copies the environment).  0, or -1 (out of memory). */
int packing_sandbox_enable(const char *exe, const packing_sandbox_limits *lim);
int packing_sandbox_enabled(void);

/* The upload at in converted by a child to a canonical packing at out.
** 0; or -1 with *err: CR_EINVAL on "body" for what the readers refuse and
** for a child stopped at its limits ("could not be read within ..."),
** CR_EIO when no child could run. */
int packing_sandbox_convert(const char *in, const char *out, cr_error *err);

/* `creepd packing-convert --max-bytes B --timeout-s S --max-grains N
** --parent PID IN OUT`, the child's side; its exit status. */
int packing_sandbox_child_main(int argc, char **argv);

#endif
