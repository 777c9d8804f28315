/*
** sweep_tables: the SQL tables of dem_sweep and where their values come
** from (see sweep_kind.h; docs/daemon.md, "dem_sweep tables", documents
** every column): dem_sweep_summaries (one row per job), dem_sweep_angles
** (one per angle run, from result.angles[]) and dem_sweep_bins (one per
** angle run and depth bin, from each angle's profile arrays).
*/
#include "sweep_kind.h"

/* Migrations 1 and 2 were the store's migrations 6 and 7 before kinds
** owned their tables. */
static const cr_kind_migration migrations[] = {
    {1, "dem_sweep summaries, per-angle and per-bin rows",
     "CREATE TABLE dem_sweep_summaries (\n"
     "  job_id INTEGER PRIMARY KEY REFERENCES jobs(id),\n"
     "  engine TEXT,\n"
     "  partial INTEGER,\n"
     "  collapse_angles INTEGER,\n"
     "  collapse_angles_used INTEGER,\n"
     "  failed_angles INTEGER,\n"
     "  repose_angle_deg REAL,\n"
     "  repose_below_deg REAL,\n"
     "  repose_estimate_deg REAL,\n"
     "  mu_c REAL,\n"
     "  mu_c_err REAL,\n"
     "  beta REAL,\n"
     "  beta_err REAL,\n"
     "  creep_k REAL,\n"
     "  creep_k_err REAL,\n"
     "  packing_source TEXT,\n"
     "  packing_id TEXT,\n"
     "  grains INTEGER,\n"
     "  mobile_grains INTEGER,\n"
     "  d_mean_m REAL,\n"
     "  L_x_m REAL,\n"
     "  L_y_m REAL,\n"
     "  timestep_s REAL,\n"
     "  run_steps INTEGER,\n"
     "  average_steps INTEGER,\n"
     "  wall_s REAL\n"
     ");\n"
     "CREATE TABLE dem_sweep_angles (\n"
     "  job_id INTEGER NOT NULL REFERENCES jobs(id),\n"
     "  theta_deg REAL NOT NULL,\n"
     "  perturbation_m REAL NOT NULL,\n"
     "  state TEXT,\n"
     "  engine TEXT,\n"
     "  z_c_m REAL,\n"
     "  z_c_err_m REAL,\n"
     "  u_x_c_m_s REAL,\n"
     "  u_x_c_err_m_s REAL,\n"
     "  mu_c REAL,\n"
     "  mu_c_err REAL,\n"
     "  surface_u_x_m_s REAL,\n"
     "  surface_flow_thickness_m REAL,\n"
     "  flowing INTEGER,\n"
     "  kink_found INTEGER,\n"
     "  flow_model TEXT,\n"
     "  steps INTEGER,\n"
     "  timestep_s REAL,\n"
     "  simulated_s REAL,\n"
     "  window_s REAL,\n"
     "  layer_top_m REAL,\n"
     "  bins INTEGER,\n"
     "  d_mean_m REAL,\n"
     "  resumed INTEGER,\n"
     "  wall_s REAL,\n"
     "  error TEXT,\n"
     "  PRIMARY KEY (job_id, theta_deg, perturbation_m)\n"
     ") WITHOUT ROWID;\n"
     "CREATE INDEX dem_sweep_angles_theta ON dem_sweep_angles(theta_deg);\n"
     "CREATE TABLE dem_sweep_bins (\n"
     "  job_id INTEGER NOT NULL REFERENCES jobs(id),\n"
     "  theta_deg REAL NOT NULL,\n"
     "  perturbation_m REAL NOT NULL,\n"
     "  bin INTEGER NOT NULL,\n"
     "  z_m REAL,\n"
     "  n_grains REAL, n_grains_err REAL,\n"
     "  u_x_m_s REAL, u_x_m_s_err REAL,\n"
     "  u_x_inst_m_s REAL, u_x_inst_m_s_err REAL,\n"
     "  sigma_xx_Pa REAL, sigma_xx_Pa_err REAL,\n"
     "  sigma_yy_Pa REAL, sigma_yy_Pa_err REAL,\n"
     "  sigma_zz_Pa REAL, sigma_zz_Pa_err REAL,\n"
     "  sigma_xy_Pa REAL, sigma_xy_Pa_err REAL,\n"
     "  sigma_xz_Pa REAL, sigma_xz_Pa_err REAL,\n"
     "  sigma_yz_Pa REAL, sigma_yz_Pa_err REAL,\n"
     "  sigma_n_Pa REAL, sigma_n_Pa_err REAL,\n"
     "  mu REAL, mu_err REAL,\n"
     "  packing_fraction REAL, packing_fraction_err REAL,\n"
     "  shear_rate_1_s REAL, shear_rate_1_s_err REAL,\n"
     "  inertial_number REAL, inertial_number_err REAL,\n"
     "  PRIMARY KEY (job_id, theta_deg, perturbation_m, bin)\n"
     ") WITHOUT ROWID;\n",
     6},
    {2, "dem_sweep_bins: the per-grain friction profile",
     "ALTER TABLE dem_sweep_bins ADD COLUMN mu_grain REAL;\n"
     "ALTER TABLE dem_sweep_bins ADD COLUMN mu_grain_err REAL;\n",
     7},
    {3, "dem_sweep_bins: the whole-run (velocity_window since_tilt) u_x profile",
     "ALTER TABLE dem_sweep_bins ADD COLUMN u_x_since_tilt_m_s REAL;\n"
     "ALTER TABLE dem_sweep_bins ADD COLUMN u_x_since_tilt_m_s_err REAL;\n",
     0},
    /* Why a value is NULL: the result's KEY_reason beside its null. */
    {4, "dem_sweep: the reasons beside missing values; one vocabulary of grain counts",
     "ALTER TABLE dem_sweep_summaries ADD COLUMN beta_reason TEXT;\n"
     "ALTER TABLE dem_sweep_summaries ADD COLUMN mu_c_reason TEXT;\n"
     "ALTER TABLE dem_sweep_angles ADD COLUMN z_c_reason TEXT;\n"
     "ALTER TABLE dem_sweep_angles ADD COLUMN surface_u_x_reason TEXT;\n"
     /* one vocabulary of grain counts (docs/grains.md) */
     "ALTER TABLE dem_sweep_summaries ADD COLUMN requested_grains INTEGER;\n"
     "ALTER TABLE dem_sweep_summaries ADD COLUMN frozen_grains INTEGER;\n"
     "ALTER TABLE dem_sweep_summaries ADD COLUMN requested_d_mean_m REAL;\n",
     0},
    {5, "dem_sweep: the reasons beside the fits', errors' and repose angle's NULLs",
     "ALTER TABLE dem_sweep_summaries ADD COLUMN beta_err_reason TEXT;\n"
     "ALTER TABLE dem_sweep_summaries ADD COLUMN mu_c_err_reason TEXT;\n"
     "ALTER TABLE dem_sweep_summaries ADD COLUMN creep_k_reason TEXT;\n"
     "ALTER TABLE dem_sweep_summaries ADD COLUMN repose_reason TEXT;\n"
     "ALTER TABLE dem_sweep_summaries ADD COLUMN repose_below_reason TEXT;\n"
     "ALTER TABLE dem_sweep_angles ADD COLUMN z_c_err_reason TEXT;\n"
     "ALTER TABLE dem_sweep_angles ADD COLUMN mu_c_reason TEXT;\n",
     0},
};

static const cr_kind_column summary_cols[] = {
    {"engine", CR_COL_RESULT, "engine"},
    {"partial", CR_COL_RESULT, "partial"},
    {"collapse_angles", CR_COL_RESULT, "collapse.angles"},
    {"collapse_angles_used", CR_COL_RESULT, "collapse.angles_used"},
    {"failed_angles", CR_COL_RESULT, "failed_angles"},
    {"repose_angle_deg", CR_COL_RESULT, "repose_angle_deg"},
    {"repose_below_deg", CR_COL_RESULT, "collapse.repose.below_deg"},
    {"repose_estimate_deg", CR_COL_RESULT, "collapse.repose.estimate_deg"},
    {"mu_c", CR_COL_RESULT, "collapse.mu_c"},
    {"mu_c_err", CR_COL_RESULT, "collapse.mu_c_err"},
    {"beta", CR_COL_RESULT, "collapse.beta"},
    {"beta_err", CR_COL_RESULT, "collapse.beta_err"},
    {"beta_reason", CR_COL_RESULT, "collapse.beta_reason"},
    {"mu_c_reason", CR_COL_RESULT, "collapse.mu_c_reason"},
    {"beta_err_reason", CR_COL_RESULT, "collapse.beta_err_reason"},
    {"mu_c_err_reason", CR_COL_RESULT, "collapse.mu_c_err_reason"},
    {"creep_k_reason", CR_COL_RESULT, "collapse.creep_fit.k_reason"},
    {"repose_reason", CR_COL_RESULT, "repose_angle_deg_reason"},
    {"repose_below_reason", CR_COL_RESULT, "collapse.repose.below_deg_reason"},
    {"creep_k", CR_COL_RESULT, "collapse.creep_fit.k"},
    {"creep_k_err", CR_COL_RESULT, "collapse.creep_fit.k_err"},
    {"packing_source", CR_COL_RESULT, "packing.source"},
    {"packing_id", CR_COL_RESULT, "packing.id"},
    {"requested_grains", CR_COL_RESULT, "packing.requested_grains"},
    {"grains", CR_COL_RESULT, "packing.grains"},
    {"frozen_grains", CR_COL_RESULT, "packing.frozen_grains"},
    {"mobile_grains", CR_COL_RESULT, "packing.mobile_grains"},
    {"requested_d_mean_m", CR_COL_RESULT, "packing.requested_d_mean_m"},
    {"d_mean_m", CR_COL_RESULT, "packing.d_mean_m"},
    {"L_x_m", CR_COL_RESULT, "packing.L_x_m"},
    {"L_y_m", CR_COL_RESULT, "packing.L_y_m"},
    {"timestep_s", CR_COL_RESULT, "derived.timestep_s"},
    {"run_steps", CR_COL_RESULT, "derived.run_steps"},
    {"average_steps", CR_COL_RESULT, "derived.average_steps"},
    {"wall_s", CR_COL_RESULT, "wall_s"},
};

static const cr_kind_column angle_cols[] = {
    {"theta_deg", CR_COL_ITEM, "theta_deg"},
    {"perturbation_m", CR_COL_ITEM, "perturbation_m"},
    {"state", CR_COL_ITEM, "state"},
    {"engine", CR_COL_ITEM, "engine"},
    {"z_c_m", CR_COL_ITEM, "z_c_m"},
    {"z_c_err_m", CR_COL_ITEM, "z_c_err_m"},
    {"u_x_c_m_s", CR_COL_ITEM, "u_x_c_m_s"},
    {"u_x_c_err_m_s", CR_COL_ITEM, "u_x_c_err_m_s"},
    {"mu_c", CR_COL_ITEM, "mu_c"},
    {"mu_c_err", CR_COL_ITEM, "mu_c_err"},
    {"surface_u_x_m_s", CR_COL_ITEM, "surface_u_x_m_s"},
    {"surface_flow_thickness_m", CR_COL_ITEM, "surface_flow_thickness_m"},
    {"flowing", CR_COL_ITEM, "flowing"},
    {"kink_found", CR_COL_ITEM, "transition.found"},
    {"flow_model", CR_COL_ITEM, "transition.flow_model"},
    {"steps", CR_COL_ITEM, "run.steps"},
    {"timestep_s", CR_COL_ITEM, "run.timestep_s"},
    {"simulated_s", CR_COL_ITEM, "run.simulated_s"},
    {"window_s", CR_COL_ITEM, "run.window_s"},
    {"layer_top_m", CR_COL_ITEM, "run.layer_top_m"},
    {"bins", CR_COL_ITEM, "run.bins"},
    {"d_mean_m", CR_COL_ITEM, "run.d_mean_m"},
    {"resumed", CR_COL_ITEM, "run.resumed"},
    {"wall_s", CR_COL_ITEM, "wall_s"},
    {"error", CR_COL_ITEM, "error"},
    {"z_c_reason", CR_COL_ITEM, "z_c_m_reason"},
    {"surface_u_x_reason", CR_COL_ITEM, "surface_u_x_m_s_reason"},
    {"z_c_err_reason", CR_COL_ITEM, "z_c_err_m_reason"},
    {"mu_c_reason", CR_COL_ITEM, "mu_c_reason"},
};

/* The angle's (theta, amplitude), the bin's index, then the profile
** arrays of the same name at that index. */
static const cr_kind_column bin_cols[] = {
    {"theta_deg", CR_COL_ITEM, "theta_deg"},
    {"perturbation_m", CR_COL_ITEM, "perturbation_m"},
    {"bin", CR_COL_INDEX, NULL},
    {"z_m", CR_COL_SERIES, "profile.z_m"},
    {"n_grains", CR_COL_SERIES, "profile.n_grains"},
    {"n_grains_err", CR_COL_SERIES, "profile.n_grains_err"},
    {"u_x_m_s", CR_COL_SERIES, "profile.u_x_m_s"},
    {"u_x_m_s_err", CR_COL_SERIES, "profile.u_x_m_s_err"},
    {"u_x_inst_m_s", CR_COL_SERIES, "profile.u_x_inst_m_s"},
    {"u_x_inst_m_s_err", CR_COL_SERIES, "profile.u_x_inst_m_s_err"},
    {"sigma_xx_Pa", CR_COL_SERIES, "profile.sigma_xx_Pa"},
    {"sigma_xx_Pa_err", CR_COL_SERIES, "profile.sigma_xx_Pa_err"},
    {"sigma_yy_Pa", CR_COL_SERIES, "profile.sigma_yy_Pa"},
    {"sigma_yy_Pa_err", CR_COL_SERIES, "profile.sigma_yy_Pa_err"},
    {"sigma_zz_Pa", CR_COL_SERIES, "profile.sigma_zz_Pa"},
    {"sigma_zz_Pa_err", CR_COL_SERIES, "profile.sigma_zz_Pa_err"},
    {"sigma_xy_Pa", CR_COL_SERIES, "profile.sigma_xy_Pa"},
    {"sigma_xy_Pa_err", CR_COL_SERIES, "profile.sigma_xy_Pa_err"},
    {"sigma_xz_Pa", CR_COL_SERIES, "profile.sigma_xz_Pa"},
    {"sigma_xz_Pa_err", CR_COL_SERIES, "profile.sigma_xz_Pa_err"},
    {"sigma_yz_Pa", CR_COL_SERIES, "profile.sigma_yz_Pa"},
    {"sigma_yz_Pa_err", CR_COL_SERIES, "profile.sigma_yz_Pa_err"},
    {"sigma_n_Pa", CR_COL_SERIES, "profile.sigma_n_Pa"},
    {"sigma_n_Pa_err", CR_COL_SERIES, "profile.sigma_n_Pa_err"},
    {"mu", CR_COL_SERIES, "profile.mu"},
    {"mu_err", CR_COL_SERIES, "profile.mu_err"},
    {"packing_fraction", CR_COL_SERIES, "profile.packing_fraction"},
    {"packing_fraction_err", CR_COL_SERIES, "profile.packing_fraction_err"},
    {"shear_rate_1_s", CR_COL_SERIES, "profile.shear_rate_1_s"},
    {"shear_rate_1_s_err", CR_COL_SERIES, "profile.shear_rate_1_s_err"},
    {"inertial_number", CR_COL_SERIES, "profile.inertial_number"},
    {"inertial_number_err", CR_COL_SERIES, "profile.inertial_number_err"},
    {"mu_grain", CR_COL_SERIES, "profile.mu_grain"},
    {"mu_grain_err", CR_COL_SERIES, "profile.mu_grain_err"},
    /* NULL unless the sweep's velocity_window is since_tilt */
    {"u_x_since_tilt_m_s", CR_COL_SERIES, "profile.u_x_since_tilt_m_s"},
    {"u_x_since_tilt_m_s_err", CR_COL_SERIES, "profile.u_x_since_tilt_m_s_err"},
};

#define N(a) (sizeof a / sizeof a[0])
static const cr_kind_rowset rowsets[] = {
    {"dem_sweep_angles", "angles", NULL, angle_cols, N(angle_cols)},
    {"dem_sweep_bins", "angles", "profile.z_m", bin_cols, N(bin_cols)},
};

const cr_kind_tables cr_sweep_tables = {migrations, N(migrations), "dem_sweep_summaries",
                                        summary_cols, N(summary_cols), rowsets, N(rowsets)};
