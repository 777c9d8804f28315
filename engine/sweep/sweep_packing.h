/*
** sweep_packing: the one packing every angle of a sweep starts from.
**
** Either prepared by the sweep (the paper's protocol, engine/dem/prepare/
** prepare.h, with the sweep's contact law and time step and gravity along
** -z), or loaded from a file that the daemon's resolver (packing ids) or
** `creepd run` (params.packing.file) names: an HDF5 packing
** (dem_packing_write_h5) or a LAMMPS data file (atom_style sphere, type 2 =
** frozen base), told apart by the HDF5 signature.
*/
#ifndef CR_SWEEP_PACKING_H
#define CR_SWEEP_PACKING_H

#include "cr_error.h"
#include "dem.h"
#include "prepare.h"
#include "run_ctx.h"
#include "sweep_spec.h"

/* Loads path (HDF5 or LAMMPS data) into *s; field names the spec field. */
int cr_sweep_packing_load(const char *path, const char *field, dem_state *s,
                          cr_error *err);
/* What the packing fixes: counts, diameters (d_mean of the mobile grains),
** the density of the smallest grain, the periodic box. */
int cr_sweep_packing_geometry(const dem_state *s, cr_sweep_geometry *g,
                              cr_error *err);
/* The geometry of the packing file at path.  With trust_summary, an HDF5
** packing's stored summary (dem_packing_read_summary_h5) is used when it has
** one, so sizing a job costs a few attribute reads instead of reading every
** grain: only for files this program wrote (the daemon's stored packings),
** never for a user's file, whose attributes could disagree with its grains.
** Otherwise (or without a summary) the file is loaded. */
int cr_sweep_packing_geometry_of_file(const char *path, const char *field,
                                      int trust_summary, cr_sweep_geometry *g,
                                      cr_error *err);
/* Prepares the sweep's packing (spec->d must be derived). */
int cr_sweep_packing_prepare(const cr_sweep_spec *spec, const cr_run_ctx *ctx,
                             dem_state *out, cr_dem_prepare_report *rep,
                             cr_error *err);
/* The path of an id or file packing (the host's resolver for ids). */
int cr_sweep_packing_path(cr_sweep_spec *spec, const cr_kind_host *host, cr_error *err);

#endif
