/*
** flux_fit_tables: the SQL table of the flux_fit kind and where its values
** come from (docs/daemon.md documents every column): one summary row per
** finished job, from the result's fits.
*/
#include "flux_fit_kind.h"

#define N(a) (sizeof a / sizeof a[0])

/* The table was the store's migration 2 before kinds owned it. */
static const cr_kind_migration flux_fit_migrations[] = {
    {1, "flux_fit summaries for SQL queries",
     "CREATE TABLE flux_fit_summaries (\n"
     "  job_id INTEGER PRIMARY KEY REFERENCES jobs(id),\n"
     "  n_points INTEGER,\n"
     "  creep_form TEXT,\n"
     "  uncertainty TEXT,\n"
     "  glassy_converged INTEGER,\n"
     "  S_c REAL,\n"
     "  S_c_err REAL,\n"
     "  q_sc_m2_per_yr REAL,\n"
     "  q_sc_err_m2_per_yr REAL,\n"
     "  A REAL,\n"
     "  A_err REAL,\n"
     "  beta REAL,\n"
     "  beta_err REAL,\n"
     "  glassy_reduced_chi2 REAL,\n"
     "  glassy_rms_log_residual REAL,\n"
     "  nonlinear_converged INTEGER,\n"
     "  nonlinear_K_m2_per_yr REAL,\n"
     "  nonlinear_K_err_m2_per_yr REAL,\n"
     "  nonlinear_S_c REAL,\n"
     "  nonlinear_S_c_err REAL,\n"
     "  nonlinear_rms_log_residual REAL\n"
     ");\n",
     2},
    /* Why an uncertainty is NULL: the result's sigma_reason beside it. */
    {2, "flux_fit: the reasons beside NULL uncertainties",
     "ALTER TABLE flux_fit_summaries ADD COLUMN S_c_err_reason TEXT;\n"
     "ALTER TABLE flux_fit_summaries ADD COLUMN q_sc_err_reason TEXT;\n"
     "ALTER TABLE flux_fit_summaries ADD COLUMN A_err_reason TEXT;\n"
     "ALTER TABLE flux_fit_summaries ADD COLUMN beta_err_reason TEXT;\n"
     "ALTER TABLE flux_fit_summaries ADD COLUMN nonlinear_K_err_reason TEXT;\n"
     "ALTER TABLE flux_fit_summaries ADD COLUMN nonlinear_S_c_err_reason TEXT;\n",
     0},
};

static const cr_kind_column flux_fit_cols[] = {
    {"n_points", CR_COL_RESULT, "n_points"},
    {"creep_form", CR_COL_RESULT, "creep_form"},
    {"uncertainty", CR_COL_RESULT, "uncertainty"},
    {"glassy_converged", CR_COL_RESULT, "fits.glassy.converged"},
    {"S_c", CR_COL_RESULT, "fits.glassy.params.S_c"},
    {"S_c_err", CR_COL_RESULT, "fits.glassy.sigma.S_c"},
    {"q_sc_m2_per_yr", CR_COL_RESULT, "fits.glassy.params.q_sc"},
    {"q_sc_err_m2_per_yr", CR_COL_RESULT, "fits.glassy.sigma.q_sc"},
    {"A", CR_COL_RESULT, "fits.glassy.params.A"},
    {"A_err", CR_COL_RESULT, "fits.glassy.sigma.A"},
    {"beta", CR_COL_RESULT, "fits.glassy.params.beta"},
    {"beta_err", CR_COL_RESULT, "fits.glassy.sigma.beta"},
    {"glassy_reduced_chi2", CR_COL_RESULT, "fits.glassy.reduced_chi2"},
    {"glassy_rms_log_residual", CR_COL_RESULT, "fits.glassy.rms_log_residual"},
    {"nonlinear_converged", CR_COL_RESULT, "fits.nonlinear.converged"},
    {"nonlinear_K_m2_per_yr", CR_COL_RESULT, "fits.nonlinear.params.K"},
    {"nonlinear_K_err_m2_per_yr", CR_COL_RESULT, "fits.nonlinear.sigma.K"},
    {"nonlinear_S_c", CR_COL_RESULT, "fits.nonlinear.params.S_c"},
    {"nonlinear_S_c_err", CR_COL_RESULT, "fits.nonlinear.sigma.S_c"},
    {"nonlinear_rms_log_residual", CR_COL_RESULT, "fits.nonlinear.rms_log_residual"},
    {"S_c_err_reason", CR_COL_RESULT, "fits.glassy.sigma_reason.S_c"},
    {"q_sc_err_reason", CR_COL_RESULT, "fits.glassy.sigma_reason.q_sc"},
    {"A_err_reason", CR_COL_RESULT, "fits.glassy.sigma_reason.A"},
    {"beta_err_reason", CR_COL_RESULT, "fits.glassy.sigma_reason.beta"},
    {"nonlinear_K_err_reason", CR_COL_RESULT, "fits.nonlinear.sigma_reason.K"},
    {"nonlinear_S_c_err_reason", CR_COL_RESULT, "fits.nonlinear.sigma_reason.S_c"},
};

const cr_kind_tables cr_flux_fit_tables = {
    flux_fit_migrations, N(flux_fit_migrations), "flux_fit_summaries",
    flux_fit_cols, N(flux_fit_cols), NULL, 0};
