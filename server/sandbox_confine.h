/*
** sandbox_confine: what the HDF5 upload reader (`creepd packing-convert`,
** packing_sandbox.c) may still do once it runs the library on a hostile
** file.  HDF5 1.10.8 has memory errors of its own on corrupt files (a heap
** over-read in H5O__msg_iterate_real: tests/server/hdf5-hostile/), so the
** child is treated as subverted: it may read the one upload and write its
** answer to stdout and its errors to stderr, and nothing else of note.
**
** Two kernel mechanisms, applied by the child to itself after its limits:
** - a seccomp filter (always; an error when the kernel refuses it): no
**   network, no new program or process, no signal or ptrace to another
**   process, no file opened for writing, created, removed, renamed or
**   changed, no mounts, modules, keys, BPF, io_uring or perf events, and
**   write(2) only to stdout and stderr;
** - Landlock, where the kernel has it (sandbox_confine_landlock_abi):
**   the upload is the only file it may open (HDF5's plugin loader and any
**   other path are refused), read-only.
** The ASan build lets the sanitizer runtime work: LeakSanitizer's tracer
** (threads, ptrace, signals) and every file readable (its /proc reads and
** the symbolizer's reads of the binaries); writes stay refused there too.
*/
#ifndef CREEPD_SANDBOX_CONFINE_H
#define CREEPD_SANDBOX_CONFINE_H

#include "cr_error.h"

typedef struct sandbox_confinement {
  int seccomp;      /* 1: the filter is in place */
  int landlock_abi; /* the Landlock ABI applied; 0 where the kernel has none */
} sandbox_confinement;

/* Confines the calling process for good (threads included, children
** too): readable is the one file it may open afterwards.  0 with *out
** filled; -1 with err when the filter could not be installed (the
** process must then not go on to read the upload). */
int sandbox_confine(const char *readable, sandbox_confinement *out, cr_error *err);

/* The kernel's Landlock ABI version, 0 without Landlock (for the daemon's
** log at start: it says once what its readers run under). */
int sandbox_confine_landlock_abi(void);

#endif
