/*
** sweep_packing: preparing or loading the sweep's packing (see
** sweep_packing.h).
*/
#include "sweep_packing.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sweep_angle.h"
#include "sweep_limits.h"

static int is_hdf5(const char *path) {
  static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  unsigned char buf[8];
  FILE *f = fopen(path, "rb");
  if (!f) return -1;
  size_t n = fread(buf, 1, sizeof buf, f);
  fclose(f);
  return n == sizeof buf && memcmp(buf, sig, sizeof sig) == 0;
}

int cr_sweep_packing_load(const char *path, const char *field, dem_state *s,
                          cr_error *err) {
  memset(s, 0, sizeof *s);
  int h5 = is_hdf5(path);
  if (h5 < 0)
    return cr_error_set(err, CR_EINVAL, field, "the packing file cannot be read");
  cr_error mine;
  cr_error_clear(&mine);
  int rc = h5 ? dem_packing_read_h5(path, s, &mine) : dem_lammps_data_read(path, s, &mine);
  if (rc != 0)
    return cr_error_set(err, CR_EINVAL, field, "not a usable packing (%s): %s",
                        h5 ? "HDF5" : "LAMMPS data file", mine.message);
  /* the upload's rules again: a file named by path never passed them, and
  ** the LAMMPS backend never starts the native engine that checks them */
  dem_packing_rules rules;
  dem_packing_rules_default(&rules);
  if (dem_packing_check(s, &rules, field, err) != 0) {
    dem_state_free(s);
    return err->code;
  }
  return 0;
}

static int geometry_of_summary(const dem_packing_summary *m,
                               cr_sweep_geometry *g, cr_error *err) {
  memset(g, 0, sizeof *g);
  if (m->n_mobile == 0)
    return cr_error_set(err, CR_EINVAL, "params.packing",
                        "the packing has no mobile (type 1) grains");
  g->n_grains = m->n;
  g->n_mobile = m->n_mobile;
  g->density_kg_m3 = m->density_r_min_kg_m3;
  g->d_min_m = 2 * m->r_min_m;
  g->d_max_m = 2 * m->r_max_m;
  g->d_mean_m = m->mobile_d_mean_m;
  g->L_x_m = m->hi[0] - m->lo[0];
  g->L_y_m = m->hi[1] - m->lo[1];
  g->side_walls = m->side_walls;
  g->step = m->step;
  g->has_step_figures = m->has_step_figures;
  return 0;
}

int cr_sweep_packing_geometry(const dem_state *s, cr_sweep_geometry *g,
                              cr_error *err) {
  dem_packing_summary m;
  if (dem_packing_summarize(s, &m, err) != 0) return err->code;
  return geometry_of_summary(&m, g, err);
}

int cr_sweep_packing_geometry_of_file(const char *path, const char *field,
                                      int trust_summary, cr_sweep_geometry *g,
                                      cr_error *err) {
  dem_packing_summary m;
  cr_error ignored = {0};
  /* a stored packing written before its summary kept the fastest grains
  ** is read whole (once per validation, within sweep_max_grains) */
  if (trust_summary && is_hdf5(path) == 1 &&
      dem_packing_read_summary_h5(path, &m, &ignored) == 0 && m.has_step_figures)
    return geometry_of_summary(&m, g, err);
  dem_state st;
  int rc = cr_sweep_packing_load(path, field, &st, err);
  if (rc == 0) {
    rc = cr_sweep_packing_geometry(&st, g, err);
    dem_state_free(&st);
  }
  /* what it was built for in y: an HDF5 packing says so; a LAMMPS data
  ** file cannot and counts as periodic */
  cr_error mine = {0};
  if (rc == 0 && is_hdf5(path) == 1 &&
      dem_packing_read_walls_h5(path, &g->side_walls, &mine) != 0)
    rc = cr_error_set(err, CR_EINVAL, field, "%s", mine.message);
  return rc;
}

int cr_sweep_packing_prepare(const cr_sweep_spec *spec, const cr_run_ctx *ctx,
                             dem_state *out, cr_dem_prepare_report *rep,
                             cr_error *err) {
  cr_dem_prepare_spec p;
  cr_dem_prepare_spec_default(&p);
  const cr_sweep_derived *d = &spec->d;
  p.grains = (size_t)d->geo.n_grains;
  p.d_min_m = spec->d_min_m;
  p.d_max_m = spec->d_max_m;
  p.density_kg_m3 = spec->density_kg_m3;
  p.L_x_m = d->geo.L_x_m;
  p.L_y_m = d->geo.L_y_m;
  p.insert_packing_fraction = spec->prepare.insert_packing_fraction;
  cr_dem_angle_spec a;
  cr_sweep_angle_spec_of(spec, 0, &a);
  p.sim = a.sim;
  p.sim.theta_deg = 0;
  p.sim.perturbation_m = 0;
  p.settle_s = (double)d->settle_steps * d->timestep_s;
  p.ke_ratio = spec->prepare.ke_ratio;
  p.base_height_d = spec->prepare.base_height_d;
  /* a.sim has the walls' planes (rained between them); rough walls freeze
  ** the grains next to them after settling */
  p.rough_wall_d = spec->side_walls.type == DEM_WALLS_ROUGH
                       ? spec->side_walls.thickness_d : 0;
  p.seed = (uint64_t)spec->prepare.seed;
  return cr_dem_prepare(&p, ctx, out, rep, err) ? err->code : 0;
}

int cr_sweep_packing_path(cr_sweep_spec *spec, const cr_kind_host *host, cr_error *err) {
  if (spec->packing == CR_SWEEP_PACKING_ID)
    return cr_sweep_resolve_packing(host, spec->packing_id, spec->packing_path,
                                    sizeof spec->packing_path, err);
  return 0; /* FILE: packing_path was set from the spec */
}
