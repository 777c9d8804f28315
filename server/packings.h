/*
** packings: DEM packings kept by the daemon, for dem_sweep jobs to start
** from by id (docs/daemon.md, "Packings").
**
**   DATA_DIR/packings/pk-0001.h5      an uploaded packing (POST /v1/packings),
**                                     rewritten as a creepd HDF5 packing
**   DATA_DIR/results/<job>/packing.h5 the packing a sweep prepared, registered
**                                     when the job succeeds (source "sweep")
**
** An upload is streamed by http.c to a temporary file under packings/ and
** only then read here, with the DEM core's own readers (a LAMMPS data file,
** atom_style sphere, or an HDF5 packing; an HDF5 body in a child process
** under memory and time limits, packing_sandbox.h): what they cannot read
** is refused and nothing is stored.  Ids are "pk-" and a number (store.h); a request
** names a packing only by id, never by path, and only the resolver turns an
** id into a file.
*/
#ifndef CREEPD_PACKINGS_H
#define CREEPD_PACKINGS_H

#include <jansson.h>
#include <stddef.h>
#include <stdint.h>

#include "cr_error.h"
#include "dem.h"
#include "store.h"

typedef enum { PACKING_FORMAT_NONE = -1, PACKING_LAMMPS = 0, PACKING_HDF5 = 1 } packing_format;

/* Creates DATA_DIR/packings and removes temporary files an interrupted
** upload left there; max_grains bounds what an upload may declare. */
int packings_init(const char *data_dir, long long max_grains);

/* What an upload may declare (sweep_max_grains); packings_init sets it,
** and the HDF5 reading child (packing_sandbox.h) without a data directory. */
void packings_set_max_grains(long long max_grains);

/* The format a Content-Type names: text/plain or application/x-lammps-data
** -> LAMMPS data, application/x-hdf5 -> HDF5 (parameters allowed). */
packing_format packings_content_format(const char *content_type);

/* A new temporary file for an upload body: returns an fd (0640) and its
** path, or -1. */
int packings_upload_open(char *path, size_t n);

/* Reads the upload at path as fmt, checks it, stores it (file, then row)
** and fills *out; owner_id (users.id) owns it.  On failure nothing is
** stored and *err says why (CR_EINVAL: the body is not a usable packing;
** field "body"). */
int packings_ingest(const char *path, packing_format fmt, int64_t owner_id,
                    store_packing *out, cr_error *err);

/* Reads the upload at in as fmt and checks it (dem_packing_check with the
** radius range an HDF5 packing declares; at least one mobile grain): 0 with
** the grains in *s (the caller frees them), what it was built for in y in
** *walls and the rules it was checked by in *rules; or -1 with *err
** (CR_EINVAL on "body": not a usable packing).  Reads hostile input with
** the HDF5 library: the daemon runs it on an HDF5 body only in a child
** (packing_sandbox.h). */
int packings_read_upload(const char *in, packing_format fmt, dem_state *s,
                         dem_walls_kind *walls, dem_packing_rules *rules, cr_error *err);

/* Checks grains read by packings_read_upload (here or in the child) by the
** same rules and writes them as a canonical creepd packing to out, the
** figures of their row in *p (rest untouched).  0, or -1 with *err. */
int packings_write_canonical(const dem_state *s, dem_walls_kind walls,
                             const dem_packing_rules *rules, const char *out,
                             store_packing *p, cr_error *err);

/* Both in this process: the upload at in as a canonical packing at out. */
int packings_convert(const char *in, packing_format fmt, const char *out,
                     store_packing *p, cr_error *err);

/* Registers DATA_DIR/<rel_path> (a job's prepared packing) as *out: reads
** it, fills grains, box, sizes and checksum.  0, or -1 with *err. */
int packings_describe(const char *rel_path, store_packing *out, cr_error *err);

/* Packing id -> readable HDF5 file (the dem_sweep resolver). */
int packings_resolve(const char *id_text, char *path, size_t path_size,
                     cr_error *err);
/* DATA_DIR/<p->path> */
void packings_abs_path(const store_packing *p, char *out, size_t n);

/* The API object of a packing (schemas/openapi.yaml, Packing). */
json_t *packing_to_json(const store_packing *p);

#endif
