/*
** summaries_sweep: the rows of dem_sweep_angles (one per angle run) and
** dem_sweep_bins (one per angle run and depth bin) from a sweep's result
** JSON (result.angles[], engine/sweep/sweep_result.h), as store_rowsets
** whose values are read from the JSON when the store inserts them.
** Columns and their sources: docs/daemon.md, "dem_sweep tables".
*/
#include <stdlib.h>
#include <string.h>

#include "summaries.h"

/* dem_sweep_angles: column -> dotted path in an angle object. */
static const char *const angle_cols[] = {
    "theta_deg", "perturbation_m", "state", "engine", "z_c_m", "z_c_err_m",
    "u_x_c_m_s", "u_x_c_err_m_s", "mu_c", "mu_c_err", "surface_u_x_m_s",
    "surface_flow_thickness_m", "flowing", "kink_found", "flow_model", "steps",
    "timestep_s", "simulated_s", "window_s", "layer_top_m", "bins", "d_mean_m",
    "resumed", "wall_s", "error"};
#define N_ANGLE_COLS (sizeof angle_cols / sizeof angle_cols[0])
static const char *const angle_paths[N_ANGLE_COLS] = {
    "theta_deg", "perturbation_m", "state", "engine", "z_c_m", "z_c_err_m",
    "u_x_c_m_s", "u_x_c_err_m_s", "mu_c", "mu_c_err", "surface_u_x_m_s",
    "surface_flow_thickness_m", "flowing", "transition.found",
    "transition.flow_model", "run.steps", "run.timestep_s", "run.simulated_s",
    "run.window_s", "run.layer_top_m", "run.bins", "run.d_mean_m", "run.resumed",
    "wall_s", "error"};

/* dem_sweep_bins: the first four come from the angle and the bin index,
** the rest are profile arrays of the same name. */
static const char *const bin_cols[] = {
    "theta_deg", "perturbation_m", "bin", "z_m",
    "n_grains", "n_grains_err", "u_x_m_s", "u_x_m_s_err", "u_x_inst_m_s",
    "u_x_inst_m_s_err", "sigma_xx_Pa", "sigma_xx_Pa_err", "sigma_yy_Pa",
    "sigma_yy_Pa_err", "sigma_zz_Pa", "sigma_zz_Pa_err", "sigma_xy_Pa",
    "sigma_xy_Pa_err", "sigma_xz_Pa", "sigma_xz_Pa_err", "sigma_yz_Pa",
    "sigma_yz_Pa_err", "sigma_n_Pa", "sigma_n_Pa_err", "mu", "mu_err",
    "packing_fraction", "packing_fraction_err", "shear_rate_1_s",
    "shear_rate_1_s_err", "inertial_number", "inertial_number_err",
    "mu_grain", "mu_grain_err"};
#define N_BIN_COLS (sizeof bin_cols / sizeof bin_cols[0])
#define BIN_FIRST_PROFILE_COL 3 /* z_m onwards: profile arrays */

typedef struct bin_ref {
  const json_t *angle, *profile;
  size_t bin;
} bin_ref;

typedef struct sweep_index {
  const json_t *angles;       /* result.angles */
  size_t n_bins;
  bin_ref *bins;
} sweep_index;

static const json_t *at_path(const json_t *v, const char *path) {
  const char *p = path;
  while (v && *p) {
    const char *dot = strchr(p, '.');
    size_t n = dot ? (size_t)(dot - p) : strlen(p);
    v = json_is_object(v) ? json_object_getn(v, p, n) : NULL;
    p += n + (dot ? 1 : 0);
  }
  return v;
}

static void from_json(const json_t *v, store_value *out) {
  if (json_is_integer(v)) *out = (store_value){SV_INT, json_integer_value(v), 0, NULL};
  else if (json_is_real(v)) *out = (store_value){SV_REAL, 0, json_real_value(v), NULL};
  else if (json_is_boolean(v)) *out = (store_value){SV_INT, json_is_true(v), 0, NULL};
  else if (json_is_string(v)) *out = (store_value){SV_TEXT, 0, 0, json_string_value(v)};
  else *out = (store_value){SV_NULL, 0, 0, NULL};
}

static void angle_value(const void *src, size_t row, size_t col, store_value *out) {
  const sweep_index *x = src;
  from_json(at_path(json_array_get(x->angles, row), angle_paths[col]), out);
}

static void bin_value(const void *src, size_t row, size_t col, store_value *out) {
  const sweep_index *x = src;
  const bin_ref *b = &x->bins[row];
  if (col == 2) *out = (store_value){SV_INT, (long long)b->bin, 0, NULL};
  else if (col < BIN_FIRST_PROFILE_COL) from_json(json_object_get(b->angle, bin_cols[col]), out);
  else from_json(json_array_get(json_object_get(b->profile, bin_cols[col]), b->bin), out);
}

/* Every (angle, bin) of the angles that have a profile, in one block with
** the index so that summaries_rows_clear frees it with one free(). */
static sweep_index *index_new(const json_t *angles) {
  size_t i, total = 0;
  const json_t *a;
  json_array_foreach(angles, i, a)
    total += json_array_size(at_path(a, "profile.z_m"));
  sweep_index *x = calloc(1, sizeof *x + total * sizeof(bin_ref));
  if (!x) return NULL;
  x->angles = angles;
  x->bins = (bin_ref *)(x + 1);
  json_array_foreach(angles, i, a) {
    const json_t *prof = json_object_get(a, "profile");
    size_t n = json_array_size(json_object_get(prof, "z_m"));
    for (size_t k = 0; k < n && x->n_bins < total; k++)
      x->bins[x->n_bins++] = (bin_ref){a, prof, k};
  }
  return x;
}

int summaries_sweep_rows(const json_t *result, summary_rows *out) {
  memset(out, 0, sizeof *out);
  const json_t *angles = json_object_get(result, "angles");
  if (!json_is_array(angles) || json_array_size(angles) == 0) return 0;
  sweep_index *x = index_new(angles);
  if (!x) return -1;
  out->index = x;
  out->sets[out->n++] = (store_rowset){"dem_sweep_angles", N_ANGLE_COLS, angle_cols,
                                       json_array_size(angles), angle_value, x};
  out->sets[out->n++] = (store_rowset){"dem_sweep_bins", N_BIN_COLS, bin_cols,
                                       x->n_bins, bin_value, x};
  return 0;
}
