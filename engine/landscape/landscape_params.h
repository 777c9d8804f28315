/*
** landscape_params: the landscape kind's params, read from JSON into C and
** written back as the canonical JSON form.
**
** One reader serves validate() and run(): validate reads (preset-merged)
** params and writes the canonical object from the C struct, run reads that
** canonical object again, so what is hashed is exactly what is run.
*/
#ifndef CR_LANDSCAPE_PARAMS_H
#define CR_LANDSCAPE_PARAMS_H

#include <jansson.h>
#include <stddef.h>

#include "cr_error.h"
#include "flux_law.h"
#include "spec_reader.h"

typedef struct cr_phase {
  double duration_yr;
  double uplift_m_per_yr; /* rock uplift rate U (C_o in the paper) */
} cr_phase;

typedef enum { CR_SCHEME_IMPLICIT, CR_SCHEME_EXPLICIT } cr_scheme;
typedef enum { CR_EXACT_AUTO, CR_EXACT_REQUIRE, CR_EXACT_SKIP } cr_exact_mode;

typedef struct cr_observed {
  size_t n;
  double *x_m; /* distance from the divide */
  double *z_m; /* NULL when only gradients were given */
  double *S;   /* NULL when only elevations were given */
} cr_observed;

typedef struct cr_landscape_params {
  double length_m;      /* divide (x = 0) to base level (x = L) */
  long cells;           /* N finite-volume cells */
  double base_level_m;  /* fixed elevation at x = L */
  double density_ratio; /* rho_r / rho_s */
  cr_phase *schedule;
  size_t n_phases;
  cr_flux_law law;
  double *initial_z_m;  /* N values at cell centres; NULL: flat at base level */
  cr_scheme scheme;
  double courant;       /* explicit: dt = courant dx^2 / max dq/dS */
  double error_tol_m;   /* implicit: local error per step, metres */
  double dt_max_yr;
  long long max_steps;
  double *snapshots_yr;
  size_t n_snapshots;
  int stop_at_steady;
  double steady_tol;    /* steady when max|dz/dt| < steady_tol (rho_r/rho_s) U */
  cr_exact_mode exact;
  cr_observed observed; /* n == 0: none */
  long result_max_points;
} cr_landscape_params;

/* Reads params (path "params"), filling defaults and checking every rule.
** 0 on success; -1 with *err set.  *out must be freed with
** cr_landscape_params_free even on failure. */
/* The flux law's fields renamed to carry their unit (D_m2_per_yr,
** K_m2_per_yr, q_sc_m2_per_yr); the old short names stay accepted, and
** canonical params, results and HDF5 keep the old ones (spec hashes). */
extern const cr_spec_alias_site cr_landscape_alias_sites[];

int cr_landscape_params_read(const json_t *params, cr_landscape_params *out,
                             cr_error *err);
void cr_landscape_params_free(cr_landscape_params *p);
/* The canonical object: every field explicit. */
json_t *cr_landscape_params_to_json(const cr_landscape_params *p);
json_t *cr_flux_law_to_json(const cr_flux_law *law);

double cr_landscape_total_yr(const cr_landscape_params *p);

/* The presets' params objects (new references), or NULL if unknown. */
json_t *cr_landscape_preset(const char *name);
/* Applies a preset under params ("a flux_law or initial naming another
** type replaces the preset's one"); new reference or NULL with *err. */
json_t *cr_landscape_apply_preset(const json_t *params, const char *preset,
                                  cr_error *err);

#endif
