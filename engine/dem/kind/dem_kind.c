/*
** dem_kind: validate and run the `dem` kind (see dem_kind.h).
*/
#include "dem_kind.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dem.h"
#include "dem_angle.h"
#include "dem_result.h"
#include "dem_spec.h"
#include "h5util.h"

static int load_packing(const cr_dem_kind_spec *s, dem_state *st,
                        cr_error *err) {
  memset(st, 0, sizeof *st);
  const char *field = s->packing_format == CR_DEM_PACKING_HDF5
                          ? "params.packing.hdf5"
                          : "params.packing.lammps_data";
  cr_error inner = {0};
  int rc = s->packing_format == CR_DEM_PACKING_HDF5
               ? dem_packing_read_h5(s->packing_path, st, &inner)
               : dem_lammps_data_read(s->packing_path, st, &inner);
  if (rc == 0 && st->n == 0) {
    cr_error_set(&inner, CR_EINVAL, "", "the packing has no grains");
    rc = CR_EINVAL;
  }
  dem_packing_rules rules;
  dem_packing_rules_default(&rules);
  if (rc == 0) rc = dem_packing_check(st, &rules, "", &inner);
  if (rc) {
    dem_state_free(st);
    return cr_error_set(err, inner.code == CR_ENOMEM ? CR_ENOMEM : CR_EINVAL,
                        field, "%s: %s", s->packing_path, inner.message);
  }
  return 0;
}

/* The rules on the packing's box (dem_params_check_box, as the run applies
** them); without side walls there are none, and the packing is not
** summarised. */
static int check_box(const dem_params *p, const dem_state *st, cr_error *err) {
  if (p->side_walls.type == DEM_SIDE_WALLS_NONE) return 0;
  dem_packing_summary sum;
  if (dem_packing_summarize(st, &sum, err)) return -1;
  return dem_params_check_box(p, sum.lo, sum.hi, sum.r_max_m, err);
}

/* The packing's grains at the time step (the engine start's rule). */
static int check_step(const cr_dem_kind_spec *s, const dem_state *st, double dt_s,
                      cr_error *err) {
  dem_packing_step_figures m;
  dem_packing_step_figures_of(st, &m);
  return dem_packing_check_step(&m, dt_s,
                                s->angle.sim.timestep_s > 0 ? "params.timestep_s"
                                : s->packing_format == CR_DEM_PACKING_HDF5
                                    ? "params.packing.hdf5"
                                    : "params.packing.lammps_data",
                                err);
}

static json_t *dem_validate(const json_t *params, const char *preset,
                            const cr_spec_opts *opts, cr_error *err) {
  if (preset) {
    cr_error_set(err, CR_EINVAL, "preset", "the dem kind has no presets");
    return NULL;
  }
  cr_dem_kind_spec *s = malloc(sizeof *s);
  if (!s) {
    cr_error_set(err, CR_ENOMEM, "params", "out of memory");
    return NULL;
  }
  json_t *out = NULL;
  dem_state st;
  if (cr_dem_kind_spec_read(params, opts, s, err) == 0 &&
      load_packing(s, &st, err) == 0) {
    double dt;
    long kick_every;
    char abs[PATH_MAX];
    if (check_box(&s->angle.sim, &st, err) == 0 &&
        dem_timestep_resolve(&s->angle.sim, &st, &dt, err) == 0 &&
        check_step(s, &st, dt, err) == 0 &&
        dem_perturbation_every_steps(&s->angle.sim, dt, &kick_every, err) == 0) {
      if (realpath(s->packing_path, abs))
        snprintf(s->packing_path, sizeof s->packing_path, "%s", abs);
      out = cr_dem_kind_spec_to_json(s);
      if (!out) cr_error_set(err, CR_ENOMEM, "params", "out of memory");
    }
    dem_state_free(&st);
  }
  free(s);
  return out;
}

/* DIR/final.data for h5_path DIR/NAME (NAME may be a temporary name). */
static void final_data_path(const char *h5_path, char *out, size_t n) {
  const char *slash = strrchr(h5_path, '/');
  if (!slash) snprintf(out, n, "final.data");
  else snprintf(out, n, "%.*s/final.data", (int)(slash - h5_path), h5_path);
}

static int write_h5(const char *h5_path, const json_t *params,
                    const cr_dem_kind_spec *s, const cr_dem_angle_result *res,
                    const dem_state *final, cr_error *err) {
  char *text = json_dumps(params, JSON_COMPACT | JSON_SORT_KEYS);
  cr_h5_lock();
  hid_t f = cr_h5_create(h5_path);
  int rc = f < 0 ? -1 : 0;
  if (rc == 0)
    rc = cr_h5_attr_string(f, "kind", "dem") |
         cr_h5_attr_string(f, "params", text ? text : "{}") |
         cr_dem_result_write_h5(f, &s->angle, res);
  if (rc == 0) {
    hid_t g = cr_h5_group(f, "final_state");
    rc = g < 0 ? -1 : dem_packing_write_h5_loc(g, final, err);
    if (g >= 0) H5Gclose(g);
  }
  if (f >= 0 && H5Fclose(f) < 0) rc = -1;
  cr_h5_unlock();
  free(text);
  if (rc) return cr_error_set(err, CR_EIO, "", "writing %s failed", h5_path);
  return 0;
}

static json_t *summary(const cr_dem_kind_spec *s, const cr_dem_angle_result *res,
                       const char *final_path, cr_error *err) {
  json_t *r = cr_dem_result_to_json(&s->angle, res);
  if (!r || json_object_set_new(r, "kind", json_string("dem")) ||
      json_object_set_new(r, "final_data", json_string(final_path))) {
    json_decref(r);
    cr_error_set(err, CR_ENOMEM, "", "out of memory");
    return NULL;
  }
  return r;
}

static int run_parts(const json_t *params, const cr_run_ctx *ctx,
                     const char *h5_path, json_t **result, cr_dem_kind_spec *s,
                     cr_error *err) {
  cr_spec_opts opts = {.allow_paths = 1, .base_dir = "/"};
  if (cr_dem_kind_spec_read(params, &opts, s, err)) return err->code;
  dem_state packing, final = {0};
  if (load_packing(s, &packing, err)) return err->code;
  char ckpt[4200];
  if (ctx && ctx->checkpoint_dir)
    snprintf(ckpt, sizeof ckpt, "%s/dem.ckpt.h5", ctx->checkpoint_dir);
  cr_dem_angle_result res;
  int rc = cr_dem_angle_run(&s->angle, &packing, ctx,
                            ctx && ctx->checkpoint_dir ? ckpt : NULL, &final,
                            &res, err);
  if (rc) return rc;
  char fpath[4200];
  final_data_path(h5_path, fpath, sizeof fpath);
  if (dem_lammps_data_write(fpath, &final, "creepd dem: final state", err) ||
      write_h5(h5_path, params, s, &res, &final, err))
    rc = err->code ? err->code : CR_EIO;
  if (rc == 0 && !(*result = summary(s, &res, fpath, err))) rc = err->code;
  cr_dem_angle_result_free(&res);
  dem_state_free(&final);
  return rc;
}

static int dem_run(const json_t *params, const cr_run_ctx *ctx,
                   const char *h5_path, json_t **result, cr_error *err) {
  *result = NULL;
  cr_dem_kind_spec *s = malloc(sizeof *s);
  if (!s) return cr_error_set(err, CR_ENOMEM, "", "out of memory");
  int rc = run_parts(params, ctx, h5_path, result, s, err);
  free(s);
  return rc;
}

const cr_kind cr_kind_dem = {
    .name = "dem",
    .validate = dem_validate,
    .run = dem_run,
};
