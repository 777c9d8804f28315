/*
** landscape_tables: the SQL table of the landscape kind and where its
** values come from (docs/daemon.md documents every column):
** one summary row per finished job, from the canonical params and the
** result.
*/
#include "landscape_kind.h"

#define N(a) (sizeof a / sizeof a[0])

/* The table was the store's migration 2 before kinds owned it. */
static const cr_kind_migration landscape_migrations[] = {
    {1, "landscape summaries for SQL queries",
     "CREATE TABLE landscape_summaries (\n"
     "  job_id INTEGER PRIMARY KEY REFERENCES jobs(id),\n"
     "  flux_law TEXT,\n"
     "  creep_form TEXT,\n"
     "  S_c REAL,\n"
     "  q_sc_m2_per_yr REAL,\n"
     "  A REAL,\n"
     "  beta REAL,\n"
     "  D_m2_per_yr REAL,\n"
     "  K_m2_per_yr REAL,\n"
     "  scheme TEXT,\n"
     "  cells INTEGER,\n"
     "  length_m REAL,\n"
     "  density_ratio REAL,\n"
     "  t_final_yr REAL,\n"
     "  relief_m REAL,\n"
     "  max_gradient REAL,\n"
     "  x_c_m REAL,\n"
     "  mass_balance_error REAL,\n"
     "  steady INTEGER,\n"
     "  stopped_early INTEGER,\n"
     "  max_dzdt_m_per_yr REAL,\n"
     "  max_rel_S_error_vs_exact REAL,\n"
     "  steps INTEGER,\n"
     "  rejected_steps INTEGER,\n"
     "  wall_time_s REAL\n"
     ");\n",
     2},
    /* The field comparison (params.observed), NULL without one. */
    {2, "landscape summaries: the comparison with an observed profile",
     "ALTER TABLE landscape_summaries ADD COLUMN observed_points INTEGER;\n"
     "ALTER TABLE landscape_summaries ADD COLUMN rmse_z_m REAL;\n"
     "ALTER TABLE landscape_summaries ADD COLUMN rmse_S REAL;\n",
     0},
};

static const cr_kind_column landscape_cols[] = {
    {"flux_law", CR_COL_PARAMS, "flux_law.type"},
    {"creep_form", CR_COL_PARAMS, "flux_law.creep_form"},
    {"S_c", CR_COL_PARAMS, "flux_law.S_c"},
    {"q_sc_m2_per_yr", CR_COL_PARAMS, "flux_law.q_sc"},
    {"A", CR_COL_PARAMS, "flux_law.A"},
    {"beta", CR_COL_PARAMS, "flux_law.beta"},
    {"D_m2_per_yr", CR_COL_PARAMS, "flux_law.D"},
    {"K_m2_per_yr", CR_COL_PARAMS, "flux_law.K"},
    {"scheme", CR_COL_PARAMS, "scheme"},
    {"cells", CR_COL_PARAMS, "cells"},
    {"length_m", CR_COL_PARAMS, "length_m"},
    {"density_ratio", CR_COL_PARAMS, "density_ratio"},
    {"t_final_yr", CR_COL_RESULT, "final.t_yr"},
    {"relief_m", CR_COL_RESULT, "relief_m"},
    {"max_gradient", CR_COL_RESULT, "max_gradient"},
    {"x_c_m", CR_COL_RESULT, "x_c_m"},
    {"mass_balance_error", CR_COL_RESULT, "mass_balance_error"},
    {"steady", CR_COL_RESULT, "steady"},
    {"stopped_early", CR_COL_RESULT, "stopped_early"},
    {"max_dzdt_m_per_yr", CR_COL_RESULT, "max_dzdt_m_per_yr"},
    {"max_rel_S_error_vs_exact", CR_COL_RESULT, "final_vs_exact.max_rel_S_error"},
    {"steps", CR_COL_RESULT, "steps"},
    {"rejected_steps", CR_COL_RESULT, "rejected_steps"},
    {"wall_time_s", CR_COL_RESULT, "wall_time_s"},
    {"observed_points", CR_COL_RESULT, "field_comparison.points"},
    {"rmse_z_m", CR_COL_RESULT, "field_comparison.rmse_z_m"},
    {"rmse_S", CR_COL_RESULT, "field_comparison.rmse_S"},
};

const cr_kind_tables cr_landscape_tables = {
    landscape_migrations, N(landscape_migrations), "landscape_summaries",
    landscape_cols, N(landscape_cols), NULL, 0};
