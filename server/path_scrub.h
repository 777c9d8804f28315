/*
** path_scrub: takes server paths out of a message before it leaves the
** daemon.  Engine and store errors name files ("cannot write
** /var/lib/creepd/results/7/result.h5.tmp.123.0"); a client needs what
** failed, not where the server keeps it.  A path under the data directory
** becomes relative to it ("results/7/result.h5.tmp.123.0"); any other
** absolute path on this machine (its first component a directory here)
** keeps its last component only ("lmp").  API routes ("/v1/...",
** "/metrics") and HDF5 paths ("/packing", "/final/z_m") stay as written.
*/
#ifndef CREEPD_PATH_SCRUB_H
#define CREEPD_PATH_SCRUB_H

#include <stddef.h>

/* The data directory whose paths become relative (copied); NULL: none. */
void path_scrub_set_data_dir(const char *data_dir);
/* Writes text, scrubbed, to out (always NUL-terminated). */
void path_scrub(const char *text, char *out, size_t out_size);

#endif
