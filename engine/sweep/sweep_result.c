/*
** sweep_result: HDF5 file and result JSON of a sweep (see sweep_result.h).
*/
#include "sweep_result.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dem_result.h"
#include "sweep_angle.h"
#include "h5_scales.h"
#include "h5util.h"
#include "json_build.h"
#include "result_format.h"

static const char *const engine_names[] = {"native", "lammps"};

/* ------------------------------------------------------------- HDF5 */

static hid_t open_or_create(hid_t loc, const char *name) {
  if (H5Lexists(loc, name, H5P_DEFAULT) > 0) return H5Gopen2(loc, name, H5P_DEFAULT);
  return cr_h5_group(loc, name);
}

/* The angle's end state (CR_SWEEP_END_STATE) as group final_state of g,
** with the side walls it ran between (the dump export's y boundary); an
** angle without one (a result from before final states) has none.  Read
** and written again rather than copied (H5Ocopy): the packing writer puts
** the dimension scales in, and a copied scale's references would point
** into the work file. */
static int copy_end_state(hid_t g, const cr_sweep_run_outcome *r, dem_walls_kind walls) {
  char path[CR_SWEEP_PATH_MAX + 32];
  if (!r->dir) return 0;
  snprintf(path, sizeof path, "%s/" CR_SWEEP_END_STATE, r->dir);
  if (access(path, F_OK) != 0) return 0;
  hid_t src = cr_h5_open_read(path);
  hid_t p = src < 0 ? -1 : H5Gopen2(src, "packing", H5P_DEFAULT);
  dem_state s;
  cr_error err;
  cr_error_clear(&err);
  int rc = p < 0 || dem_packing_read_h5_loc(p, &s, &err) ? -1 : 0;
  if (p >= 0) H5Gclose(p);
  if (src >= 0) H5Fclose(src);
  if (rc) return -1;
  hid_t fs = cr_h5_group(g, "final_state");
  rc = fs < 0 || dem_packing_write_h5_loc(fs, &s, &err) ||
               dem_packing_write_walls_loc(fs, walls) ||
               cr_h5_attr_string(fs, "description", "the grains at the end of the angle's "
                                 "run (GET /v1/jobs/{id}/final.data and final.dump)")
           ? -1
           : 0;
  if (fs >= 0) H5Gclose(fs);
  dem_state_free(&s);
  return rc;
}

static int write_run(hid_t f, const cr_sweep_run_outcome *r, dem_walls_kind walls) {
  char tname[64], aname[64];
  snprintf(tname, sizeof tname, "theta_deg=%.10g", r->angle->sim.theta_deg);
  snprintf(aname, sizeof aname, "perturbation_m=%.10g", r->angle->sim.perturbation_m);
  hid_t t = open_or_create(f, tname);
  if (t < 0) return -1;
  hid_t g = cr_h5_group(t, aname);
  int rc = g < 0 ? -1 : 0;
  if (rc == 0) {
    rc |= cr_h5_attr_string(g, "state", r->state);
    rc |= cr_h5_attr_string(g, "engine", r->engine);
    rc |= cr_h5_attr_double(g, "wall_s", r->wall_s);
    if (r->done) {
      rc |= cr_dem_result_write_h5(g, r->angle, r->res);
      rc |= copy_end_state(g, r, walls);
    } else {
      rc |= cr_h5_attr_double(g, "theta_deg", r->angle->sim.theta_deg);
      rc |= cr_h5_attr_double(g, "perturbation_m", r->angle->sim.perturbation_m);
      if (r->error) rc |= cr_h5_attr_string(g, "error", r->error);
    }
    H5Gclose(g);
  }
  H5Gclose(t);
  return rc ? -1 : 0;
}

static int write_collapses(hid_t f, const cr_sweep_outcome *o) {
  hid_t c = cr_h5_group(f, "collapse");
  if (c < 0) return -1;
  int rc = 0;
  for (size_t i = 0; i < o->n_collapses && rc == 0; i++) {
    char name[64];
    snprintf(name, sizeof name, "perturbation_m=%.10g", o->collapses[i].perturbation_m);
    hid_t g = cr_h5_group(c, name);
    rc = g < 0 ? -1 : cr_sweep_collapse_write_h5(g, &o->collapses[i]);
    if (g >= 0) H5Gclose(g);
  }
  H5Gclose(c);
  return rc;
}

static int write_root(hid_t f, const cr_sweep_outcome *o) {
  const cr_sweep_spec *s = o->spec;
  char *params = json_dumps(o->params, JSON_COMPACT | JSON_SORT_KEYS);
  if (!params) return -1;
  const cr_sweep_collapse *c = o->n_collapses ? &o->collapses[0] : NULL;
  int rc = cr_h5_attr_string(f, "kind", "dem_sweep") |
           cr_h5_attr_string(f, "engine", engine_names[s->engine]) |
           cr_h5_attr_string(f, "params", params) |
           cr_h5_attr_int(f, "partial", o->partial) |
           cr_h5_attr_double(f, "timestep_s", s->d.timestep_s) |
           cr_h5_attr_int(f, "run_steps", s->d.run_steps) |
           cr_h5_attr_int(f, "average_steps", s->d.average_steps) |
           cr_h5_attr_double(f, "wall_s", o->wall_s);
  free(params);
  if (c) {
    char why[160], repose_why[320], mu_why[160];
    cr_sweep_collapse_flow_reason(c, why, sizeof why);
    cr_sweep_collapse_repose_reason(c, repose_why, sizeof repose_why);
    cr_sweep_collapse_mu_c_reason(c, mu_why, sizeof mu_why);
    rc |= cr_h5_attr_double_why(f, "repose_angle_deg", c->repose.theta_deg, repose_why) |
          cr_h5_attr_double_why(f, "mu_c", c->mu_c, mu_why) |
          cr_h5_attr_double_why(f, "beta", c->flow_ok ? c->flow.beta : NAN, why);
  }
  rc |= cr_h5_write_doubles(f, "theta_deg", s->theta_deg, s->n_theta, "deg",
                            "the sweep's inclinations");
  rc |= cr_h5_write_doubles(f, "perturbation_m", s->perturbation_m,
                            s->n_perturbation, "m", "the sweep's perturbation amplitudes");
  /* coordinates of the angles' groups (docs/results-hdf5.md) */
  rc |= cr_h5_make_scale(f, "theta_deg") | cr_h5_make_scale(f, "perturbation_m");
  return rc ? -1 : 0;
}

int cr_sweep_result_write_h5(const char *path, const cr_sweep_outcome *o,
                             cr_error *err) {
  cr_h5_lock();
  hid_t f = cr_h5_create(path);
  int rc = f < 0 ? -1 : write_root(f, o);
  for (size_t k = 0; rc == 0 && k < o->n; k++)
    if (o->runs[k].done || !strcmp(o->runs[k].state, "failed"))
      rc = write_run(f, &o->runs[k], o->spec->side_walls.type);
  if (rc == 0) rc = write_collapses(f, o);
  if (rc == 0 && o->packing) {
    hid_t g = cr_h5_group(f, "packing");
    cr_error mine;
    cr_error_clear(&mine);
    rc = g < 0 ? -1 : dem_packing_write_h5_loc(g, o->packing, &mine) ? -1 : 0;
    if (g >= 0) {
      if (rc == 0)
        rc = cr_h5_attr_string(g, "description",
                               "the packing every angle started from") ? -1 : 0;
      H5Gclose(g);
    }
  }
  if (f >= 0 && H5Fclose(f) < 0) rc = -1;
  cr_h5_unlock();
  if (rc) return cr_error_set(err, CR_EIO, "", "cannot write the sweep result %s", path);
  return 0;
}

/* ------------------------------------------------------------- JSON */

static json_t *run_json(const cr_sweep_run_outcome *r) {
  json_t *o;
  int ok;
  if (r->done) {
    o = cr_dem_result_to_json(r->angle, r->res);
    ok = o != NULL;
  } else {
    o = json_pack("{s:f,s:f}", "theta_deg", r->angle->sim.theta_deg,
                  "perturbation_m", r->angle->sim.perturbation_m);
    ok = o != NULL;
    if (r->error) cr_json_set(o, "error", json_string(r->error), &ok);
  }
  cr_json_set(o, "state", json_string(r->state), &ok);
  cr_json_set(o, "engine", json_string(r->engine), &ok);
  cr_json_set(o, "wall_s", json_real(r->wall_s), &ok);
  return cr_json_done(o, ok);
}

/* The packing's grains in the one vocabulary of counts (docs/grains.md):
** requested (the spec's plan), grains (inserted: every grain of the packing
** simulated, frozen ones included), frozen_grains (base and rough walls),
** mobile_grains (the rest); d_mean_m is measured over the mobile grains,
** requested_d_mean_m the midpoint of the requested diameters. */
static json_t *packing_json(const cr_sweep_outcome *o) {
  const cr_sweep_spec *s = o->spec;
  const cr_sweep_geometry *g = &s->d.geo;
  static const char *const sources[] = {"prepared", "id", "file"};
  /* Without a packing (not written) the plan is all there is. */
  long long inserted = g->n_grains, mobile = g->n_mobile;
  double d_mean_m = g->d_mean_m;
  if (o->packing) {
    double sum_d = 0;
    inserted = (long long)o->packing->n;
    mobile = 0;
    for (size_t i = 0; i < o->packing->n; i++)
      if (o->packing->type[i] != DEM_TYPE_FROZEN) {
        mobile++;
        sum_d += 2 * o->packing->radius[i];
      }
    if (mobile > 0) d_mean_m = sum_d / (double)mobile;
  }
  json_t *p = json_pack("{s:s,s:I,s:I,s:I,s:I,s:f,s:f,s:f,s:f,s:f,s:f}", "source",
                        sources[s->packing], "requested_grains", (json_int_t)g->n_grains,
                        "grains", (json_int_t)inserted, "frozen_grains",
                        (json_int_t)(inserted - mobile), "mobile_grains", (json_int_t)mobile,
                        "d_min_m", g->d_min_m, "d_max_m", g->d_max_m, "requested_d_mean_m",
                        g->d_mean_m, "d_mean_m", d_mean_m, "L_x_m", g->L_x_m, "L_y_m", g->L_y_m);
  int ok = p != NULL;
  if (s->packing == CR_SWEEP_PACKING_ID) cr_json_set(p, "id", json_string(s->packing_id), &ok);
  if (o->prep) {
    const cr_dem_prepare_report *r = o->prep;
    /* (its frozen count, "prepare.frozen" before issue 18, is frozen_grains) */
    cr_json_set(
        p, "prepare",
        json_pack("{s:f,s:f,s:I,s:f,s:o,s:b,s:f}", "insert_height_m",
                  r->insert_height_m, "insert_packing_fraction",
                  r->insert_packing_fraction, "steps", (json_int_t)r->steps,
                  "settle_time_s", r->settle_time_s, "ke_per_grain_J",
                  cr_dem_json_number(r->ke_per_grain_J), "reached_ke", r->reached_ke,
                  "layer_top_m", r->layer_top_m),
        &ok);
  }
  return cr_json_done(p, ok);
}

static json_t *derived_json(const cr_sweep_spec *s) {
  const cr_sweep_derived *d = &s->d;
  return json_pack("{s:f,s:f,s:I,s:I,s:I,s:I,s:f,s:f}", "timestep_s", d->timestep_s,
                   "rayleigh_time_s", d->rayleigh_time_s, "settle_steps",
                   (json_int_t)d->settle_steps, "run_steps", (json_int_t)d->run_steps,
                   "average_steps", (json_int_t)d->average_steps,
                   "sample_every_steps", (json_int_t)d->sample_every_steps,
                   "skin_m", d->skin_m, "estimated_grain_steps", d->grain_steps);
}

json_t *cr_sweep_result_json(const cr_sweep_outcome *o) {
  const cr_sweep_spec *s = o->spec;
  json_t *angles = json_array();
  int ok = angles != NULL;
  size_t failed = 0;
  for (size_t k = 0; k < o->n; k++) {
    const cr_sweep_run_outcome *r = &o->runs[k];
    if (!strcmp(r->state, "failed")) failed++;
    if (!r->done && strcmp(r->state, "failed")) continue; /* not run (cancel) */
    if (ok) cr_json_append(angles, run_json(r), &ok);
  }
  if (!ok) {
    json_decref(angles);
    return NULL;
  }
  json_t *res = json_pack("{s:s,s:s,s:o,s:I,s:b,s:f}", "kind", "dem_sweep", "engine",
                          engine_names[s->engine], "angles", angles, "failed_angles",
                          (json_int_t)failed, "partial", o->partial, "wall_s", o->wall_s);
  ok = res != NULL;
  const cr_sweep_collapse *c0 = o->n_collapses ? &o->collapses[0] : NULL;
  cr_json_set(res, "collapse", c0 ? cr_sweep_collapse_to_json(c0) : json_null(), &ok);
  cr_json_set(res, "repose_angle_deg",
              c0 ? cr_dem_json_number(c0->repose.theta_deg) : json_null(), &ok);
  if (c0 && ok) {
    char why[320];
    cr_sweep_collapse_repose_reason(c0, why, sizeof why);
    cr_result_reason_if_null(res, "repose_angle_deg", why, &ok);
  }
  json_t *by = json_array();
  int by_ok = by != NULL;
  for (size_t i = 0; by_ok && i < o->n_collapses; i++)
    cr_json_append(by, cr_sweep_collapse_to_json(&o->collapses[i]), &by_ok);
  cr_json_set(res, "collapse_by_perturbation", cr_json_done(by, by_ok), &ok);
  cr_json_set(res, "packing", packing_json(o), &ok);
  cr_json_set(res, "derived", derived_json(s), &ok);
  return cr_json_done(res, ok);
}
