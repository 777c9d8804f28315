/*
** sweep_presets: the named parameter sets of dem_sweep, `{"kind":
** "dem_sweep", "preset": NAME, "params": {overrides}}`.  This file is their
** one definition: docs/sweep.md ("Presets") gives each choice and its
** reason but not the numbers again, and the preset goes through the same
** reader and rules as a hand-written spec (sweep_kind.c), so retuning one is
** an edit of its line here.  Overrides merge as every kind's presets do
** (engine/common/presets.h); a side_walls naming another type replaces the
** preset's.
*/
#include "presets.h"
#include "sweep_spec.h"

/* The paper's system as published (SI sections 1-3, Table S2), on the
** LAMMPS/MPI backend: far beyond a small server's cost limit, meant for a
** cluster (docs/sweep.md, "Presets", has every choice and departure). */
static const char PAPER_FIG2[] =
    "{\"grains\": {\"count\": 54780, \"diameter_m\": [0.0026, 0.0042], \"density_kg_m3\": 2500},"
    " \"box\": {\"L_x_d\": 90, \"L_y_d\": 18},"
    " \"side_walls\": {\"type\": \"flat\"},"
    " \"contact\": {\"model\": \"hertz_mindlin\", \"E_Pa\": 5e10, \"poisson\": 0.45,"
    "               \"friction\": 0.5, \"restitution\": 0.01, \"damping\": \"tsuji\"},"
    " \"gravity_m_s2\": 9.81,"
    " \"timestep_s\": 7e-8,"
    " \"prepare\": {\"settle_s\": 35, \"insert_packing_fraction\": 0.4, \"ke_ratio\": 0,"
    "               \"base_height_d\": 1.2},"
    " \"theta_deg\": [24, 24.6, 25, 26, 27, 28, 29],"
    " \"perturbation_m\": [0, 1e-5],"
    " \"perturbation_interval_s\": 0.01,"
    " \"run_steps\": 900000000, \"average_last_steps\": 1000000,"
    " \"bins\": 200,"
    " \"engine\": \"lammps\", \"mpi_ranks\": 32, \"threads_per_angle\": 16}";

/* The smallest system that shows the same physics in about an hour on 2
** cores: the params of the reproduction study's walled variant,
** docs/paper-reproduction/specs/flat-walls-18d.json (a layer between flat
** walls, softened contacts, since_tilt velocities); retune it here. */
static const char PAPER_FIG2_SMALL[] =
    "{\"grains\": {\"layer_depth_d\": 20, \"diameter_m\": [0.0026, 0.0042], \"density_kg_m3\": 2500},"
    " \"box\": {\"L_x_d\": 30, \"L_y_d\": 18},"
    " \"side_walls\": {\"type\": \"flat\"},"
    " \"contact\": {\"E_Pa\": 5e5, \"poisson\": 0.45, \"friction\": 0.5, \"restitution\": 0.01,"
    "               \"damping\": \"coeff_restitution\"},"
    " \"timestep_s\": \"auto\","
    " \"prepare\": {\"settle_s\": 2.0, \"insert_packing_fraction\": 0.4, \"base_height_d\": 1.2},"
    " \"theta_deg\": [20, 22, 24, 26, 28],"
    " \"perturbation_m\": [0],"
    " \"run_s\": 7.0, \"average_last_s\": 3.0, \"samples\": 150, \"blocks\": 10, \"bins\": 80,"
    " \"seed\": 11, \"threads_per_angle\": 1,"
    " \"velocity_window\": \"since_tilt\"}";

const char *const cr_sweep_preset_names[] = {"paper-fig2", "paper-fig2-small", NULL};
static const char *const TEXTS[] = {PAPER_FIG2, PAPER_FIG2_SMALL};
static const char *const TYPED[] = {"side_walls", NULL};
static const cr_preset_table TABLE = {cr_sweep_preset_names, TEXTS, NULL, TYPED, NULL};

json_t *cr_sweep_apply_preset(const json_t *params, const char *preset, cr_error *err) {
  return cr_preset_apply(&TABLE, params, preset, err);
}
