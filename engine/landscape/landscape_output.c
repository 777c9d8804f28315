/*
** landscape_output: HDF5 and JSON output of a landscape run (see
** landscape_output.h).
*/
#include "landscape_output.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "h5_scales.h"
#include "h5util.h"
#include "json_build.h"
#include "json_util.h"
#include "result_format.h"

#ifndef CREEPD_VERSION
#define CREEPD_VERSION "unknown"
#endif

static int io_error(cr_error *err, const char *what) {
  cr_error_set(err, CR_EIO, "", "writing the HDF5 result failed (%s)", what);
  return CR_EIO;
}

static int write_grid(cr_land_out *o) {
  hid_t g = cr_h5_group(o->file, "grid");
  if (g < 0) return -1;
  size_t N = o->hs->N;
  int rc = cr_h5_write_doubles(g, "x_m", o->x_m, N, "m",
                               "cell centres, distance from the divide");
  if (rc == 0)
    rc = cr_h5_write_doubles(g, "x_face_m", o->x_face_m, N + 1, "m",
                             "cell faces from the divide (x = 0) to base "
                             "level (x = L)");
  if (rc == 0) rc = cr_h5_make_scale(g, "x_m") | cr_h5_make_scale(g, "x_face_m");
  H5Gclose(g);
  return rc;
}

int cr_land_out_open(cr_land_out *o, const cr_landscape_params *p,
                     const cr_hillslope *hs, const json_t *canonical,
                     const char *h5_path, cr_error *err) {
  memset(o, 0, sizeof *o);
  o->p = p;
  o->hs = hs;
  o->file = -1;
  size_t N = hs->N, maxpts = (size_t)p->result_max_points;
  o->stride = N + 1 <= maxpts ? 1 : (N + maxpts - 3) / (maxpts - 2);
  o->x_m = malloc(N * sizeof(double));
  o->x_face_m = malloc((N + 1) * sizeof(double));
  o->snapshot_t_yr = malloc((p->n_snapshots + 1) * sizeof(double));
  o->snapshots = json_array();
  if (!o->x_m || !o->x_face_m || !o->snapshot_t_yr || !o->snapshots)
    return cr_error_set(err, CR_ENOMEM, "", "out of memory"), CR_ENOMEM;
  for (size_t i = 0; i < N; i++) o->x_m[i] = cr_hs_x_cell(hs, i);
  for (size_t j = 0; j <= N; j++) o->x_face_m[j] = cr_hs_x_face(hs, j);
  char *params_text = json_dumps(canonical, JSON_COMPACT | JSON_SORT_KEYS);
  char *law_text = NULL;
  json_t *law = cr_flux_law_to_json(&p->law);
  if (law) law_text = json_dumps(law, JSON_COMPACT | JSON_SORT_KEYS);
  json_decref(law);
  int rc = 0;
  cr_h5_lock();
  o->file = cr_h5_create(h5_path);
  if (o->file < 0 || !params_text || !law_text ||
      cr_h5_attr_string(o->file, "kind", "landscape") < 0 ||
      cr_h5_attr_string(o->file, "creepd_version", CREEPD_VERSION) < 0 ||
      cr_h5_attr_string(o->file, "params", params_text) < 0 ||
      cr_h5_attr_string(o->file, "flux_law", law_text) < 0 ||
      cr_h5_attr_string(o->file, "scheme", p->scheme == CR_SCHEME_EXPLICIT
                                               ? "explicit" : "implicit") < 0 ||
      write_grid(o) < 0)
    rc = -1;
  if (rc == 0) {
    hid_t g = cr_h5_group(o->file, "snapshots");
    if (g < 0) rc = -1; else H5Gclose(g);
  }
  cr_h5_unlock();
  free(params_text);
  free(law_text);
  return rc ? io_error(err, h5_path) : 0;
}

/* z, S, q datasets plus links to the grid in group g. */
static int h5_profile(hid_t g, size_t N, const double *z, const double *S,
                      const double *q) {
  if (cr_h5_write_doubles(g, "z_m", z, N, "m",
                          "elevation at cell centres") < 0 ||
      cr_h5_write_doubles(g, "S", S, N + 1, "1",
                          "gradient -dz/dx at faces, positive downslope") < 0 ||
      cr_h5_write_doubles(g, "q_m2_per_yr", q, N + 1, "m^2/yr",
                          "volumetric sediment flux per unit width at faces") < 0)
    return -1;
  if (H5Lcreate_hard(g, "/grid/x_m", g, "x_m", H5P_DEFAULT, H5P_DEFAULT) < 0 ||
      H5Lcreate_hard(g, "/grid/x_face_m", g, "x_face_m", H5P_DEFAULT,
                     H5P_DEFAULT) < 0)
    return -1;
  /* the links are the grid's scales: z_m along x_m, S and q along x_face_m */
  return cr_h5_scale_group(g, "x_m") | cr_h5_scale_group(g, "x_face_m");
}

static int h5_profile_group(hid_t loc, const char *name, double t_yr, size_t N,
                            const double *z, const double *S, const double *q) {
  hid_t g = cr_h5_group(loc, name);
  if (g < 0) return -1;
  int rc = (t_yr >= 0 ? cr_h5_attr_double(g, "t_yr", t_yr) : 0) < 0 ||
                   h5_profile(g, N, z, S, q) < 0
               ? -1
               : 0;
  H5Gclose(g);
  return rc;
}

static json_t *profile_json(const cr_land_out *o, double t_yr, const double *z,
                            const double *S, const double *q) {
  size_t N = o->hs->N, k = o->stride;
  json_t *j = json_object();
  int ok = j != NULL;
  if (t_yr >= 0) cr_json_set(j, "t_yr", json_real(t_yr), &ok);
  cr_json_set(j, "x_m", cr_jarray_strided(o->x_m, N, k), &ok);
  cr_json_set(j, "z_m", cr_jarray_strided(z, N, k), &ok);
  cr_json_set(j, "x_face_m", cr_jarray_strided(o->x_face_m, N + 1, k), &ok);
  cr_json_set(j, "S", cr_jarray_strided(S, N + 1, k), &ok);
  cr_json_set(j, "q_m2_per_yr", cr_jarray_strided(q, N + 1, k), &ok);
  cr_json_set(j, "stride", json_integer((json_int_t)k), &ok);
  return cr_json_done(j, ok);
}

int cr_land_out_snapshot(void *user, size_t index, double t_yr,
                         const cr_stepper *st, cr_error *err) {
  cr_land_out *o = user;
  char name[32];
  snprintf(name, sizeof name, "snapshots/%zu", index);
  cr_h5_lock();
  int rc = h5_profile_group(o->file, name, t_yr, st->hs.N, st->z, st->S, st->q);
  cr_h5_unlock();
  if (rc < 0) return io_error(err, name);
  json_t *j = profile_json(o, t_yr, st->z, st->S, st->q);
  if (!j || json_array_append_new(o->snapshots, j) < 0)
    return cr_error_set(err, CR_ENOMEM, "", "out of memory"), CR_ENOMEM;
  o->snapshot_t_yr[o->n_snapshots++] = t_yr;
  return 0;
}

/* Relief, steepest face and where S first exceeds S_c (NAN if nowhere). */
typedef struct shape {
  double relief_m, max_gradient, x_c_m;
} shape;

static shape profile_shape(const cr_hillslope *hs, const double *z,
                           const double *S) {
  shape s = {0, 0, NAN};
  double lo = hs->base_level_m, hi = hs->base_level_m;
  for (size_t i = 0; i < hs->N; i++) {
    if (z[i] < lo) lo = z[i];
    if (z[i] > hi) hi = z[i];
  }
  s.relief_m = hi - lo;
  for (size_t j = 0; j <= hs->N; j++)
    if (fabs(S[j]) > s.max_gradient) s.max_gradient = fabs(S[j]);
  double S_c = cr_flux_S_c(&hs->law);
  for (size_t j = 1; S_c > 0 && j <= hs->N; j++)
    if (S[j] > S_c) {
      double x0 = cr_hs_x_face(hs, j - 1), x1 = cr_hs_x_face(hs, j);
      s.x_c_m = x0 + (S_c - S[j - 1]) / (S[j] - S[j - 1]) * (x1 - x0);
      break;
    }
  return s;
}

/* Why the final profile has no x_c: the same words in JSON and HDF5. */
static const char *x_c_reason(const cr_landscape_params *p) {
  return p->law.type == CR_LAW_LINEAR ? "the linear law has no critical gradient S_c"
                                      : "S stays below S_c everywhere";
}

static int h5_exact(cr_land_out *o, const cr_steady_exact *se) {
  hid_t g = cr_h5_group(o->file, "steady_state_exact");
  if (g < 0) return -1;
  int rc = cr_h5_attr_int(g, "exists", se->exists) < 0 ||
                   cr_h5_attr_string(g, "reason", se->exists ? "" : se->reason) < 0 ||
                   cr_h5_attr_double(g, "uplift_m_per_yr", se->U_m_per_yr) < 0
               ? -1 : 0;
  if (rc == 0 && se->exists) rc = h5_profile(g, o->hs->N, se->z_m, se->S, se->q);
  if (rc == 0 && se->exists)
    rc = isfinite(se->x_c_m) ? cr_h5_attr_double(g, "x_c_m", se->x_c_m)
                             : cr_h5_attr_string(g, "x_c_m_reason", se->x_c_reason);
  H5Gclose(g);
  return rc;
}

static int h5_field(cr_land_out *o, const cr_field_fit *ff) {
  const cr_observed *ob = &o->p->observed;
  hid_t g = cr_h5_group(o->file, "field_comparison");
  if (g < 0) return -1;
  int rc = cr_h5_write_doubles(g, "x_m", ob->x_m, ob->n, "m",
                               "observed points, distance from the divide");
  if (rc == 0 && ob->z_m)
    rc = cr_h5_write_doubles(g, "z_obs_m", ob->z_m, ob->n, "m",
                             "observed elevation") < 0 ||
                 cr_h5_write_doubles(g, "z_model_m", ff->z_model_m, ob->n, "m",
                                     "final model elevation at the observed x") < 0 ||
                 cr_h5_attr_double(g, "rmse_z_m", ff->rmse_z_m) < 0
             ? -1 : 0;
  if (rc == 0 && ob->S)
    rc = cr_h5_write_doubles(g, "S_obs", ob->S, ob->n, "1",
                             "observed gradient, positive downslope") < 0 ||
                 cr_h5_write_doubles(g, "S_model", ff->S_model, ob->n, "1",
                                     "final model gradient at the observed x") < 0 ||
                 cr_h5_attr_double(g, "rmse_S", ff->rmse_S) < 0
             ? -1 : 0;
  if (rc == 0) rc = cr_h5_scale_group(g, "x_m");
  H5Gclose(g);
  return rc;
}

typedef struct scalars {
  const cr_integration *run;
  long long steps, rejected, newton;
  shape sh;
} scalars;

static int h5_root_scalars(cr_land_out *o, const scalars *s) {
  hid_t f = o->file;
  const cr_integration *r = s->run;
  if (cr_h5_attr_double(f, "t_end_yr", r->t_end_yr) < 0 ||
      cr_h5_attr_int(f, "steps", s->steps) < 0 ||
      cr_h5_attr_int(f, "rejected_steps", s->rejected) < 0 ||
      cr_h5_attr_int(f, "newton_iterations", s->newton) < 0 ||
      cr_h5_attr_int(f, "steady", r->steady) < 0 ||
      cr_h5_attr_int(f, "stopped_early", r->stopped_early) < 0 ||
      cr_h5_attr_double(f, "relief_m", s->sh.relief_m) < 0 ||
      cr_h5_attr_double(f, "max_gradient", s->sh.max_gradient) < 0 ||
      cr_h5_attr_double(f, "mass_balance_error", r->mass_balance_error) < 0 ||
      cr_h5_attr_double(f, "uplift_in_m2", r->uplift_in_m2) < 0 ||
      cr_h5_attr_double(f, "flux_out_m2", r->flux_out_m2) < 0 ||
      cr_h5_attr_double(f, "volume_change_m2", r->volume_change_m2) < 0 ||
      cr_h5_attr_double(f, "wall_time_s", r->wall_time_s) < 0)
    return -1;
  /* x_c_m absent where undefined (as before), its reason beside the gap */
  if (isfinite(s->sh.x_c_m) ? cr_h5_attr_double(f, "x_c_m", s->sh.x_c_m) < 0
                            : cr_h5_attr_string(f, "x_c_m_reason", x_c_reason(o->p)) < 0)
    return -1;
  hid_t g = H5Gopen2(f, "snapshots", H5P_DEFAULT);
  if (g < 0) return -1;
  int rc = cr_h5_write_doubles(g, "t_yr", o->snapshot_t_yr, o->n_snapshots,
                               "yr", "time of each snapshot group <k>");
  if (rc == 0) rc = cr_h5_make_scale(g, "t_yr");
  H5Gclose(g);
  return rc;
}

static json_t *exact_json(const cr_land_out *o, const cr_steady_exact *se) {
  if (!se->exists) return json_null();
  json_t *j = profile_json(o, -1.0, se->z_m, se->S, se->q);
  int ok = j != NULL;
  cr_json_set(j, "uplift_m_per_yr", json_real(se->U_m_per_yr), &ok);
  cr_json_set(j, "x_c_m", cr_jnum(se->x_c_m), &ok);
  cr_result_reason_if_null(j, "x_c_m", se->x_c_reason, &ok);
  return cr_json_done(j, ok);
}

/* How far the final profile is from the exact steady state. */
static json_t *final_vs_exact(const cr_hillslope *hs, const cr_stepper *st,
                              const cr_steady_exact *se) {
  if (!se->exists) return json_null();
  double rel_S = 0.0, abs_z = 0.0;
  for (size_t j = 1; j <= hs->N; j++) {
    double d = fabs(st->S[j] - se->S[j]);
    double r = se->S[j] != 0.0 ? d / fabs(se->S[j]) : d;
    if (r > rel_S) rel_S = r;
  }
  for (size_t i = 0; i < hs->N; i++)
    if (fabs(st->z[i] - se->z_m[i]) > abs_z) abs_z = fabs(st->z[i] - se->z_m[i]);
  return json_pack("{s:o, s:o}", "max_rel_S_error", cr_jnum(rel_S),
                   "max_abs_z_error_m", cr_jnum(abs_z));
}

static json_t *field_json(const cr_observed *ob, const cr_field_fit *ff) {
  json_t *j = json_pack("{s:I, s:o, s:o, s:o}", "points", (json_int_t)ob->n,
                        "rmse_z_m", cr_jnum(ff->rmse_z_m), "rmse_S",
                        cr_jnum(ff->rmse_S), "x_m", cr_jarray(ob->x_m, ob->n));
  int ok = j != NULL;
  if (ob->z_m) {
    cr_json_set(j, "z_obs_m", cr_jarray(ob->z_m, ob->n), &ok);
    cr_json_set(j, "z_model_m", cr_jarray(ff->z_model_m, ob->n), &ok);
  }
  if (ob->S) {
    cr_json_set(j, "S_obs", cr_jarray(ob->S, ob->n), &ok);
    cr_json_set(j, "S_model", cr_jarray(ff->S_model, ob->n), &ok);
  }
  cr_result_reason_if_null(j, "rmse_z_m", "params.observed gives no z_m", &ok);
  cr_result_reason_if_null(j, "rmse_S", "params.observed gives no S", &ok);
  return cr_json_done(j, ok);
}

static json_t *result_json(cr_land_out *o, const cr_stepper *st,
                           const scalars *s, const cr_steady_exact *se,
                           const cr_field_fit *ff) {
  const cr_integration *r = s->run;
  const cr_landscape_params *p = o->p;
  json_t *res = json_object();
  int ok = res != NULL;
  cr_json_set(res, "kind", json_string("landscape"), &ok);
  cr_json_set(res, "scheme", json_string(p->scheme == CR_SCHEME_EXPLICIT
                                             ? "explicit" : "implicit"), &ok);
  cr_json_set(res, "flux_law", cr_flux_law_to_json(&p->law), &ok);
  cr_json_set(res, "final", profile_json(o, r->t_end_yr, st->z, st->S, st->q), &ok);
  cr_json_set(res, "snapshots", json_incref(o->snapshots), &ok);
  cr_json_set(res, "steady", json_boolean(r->steady), &ok);
  cr_json_set(res, "max_dzdt_m_per_yr", cr_jnum(r->max_dzdt_m_per_yr), &ok);
  cr_json_set(res, "steady_threshold_m_per_yr",
              cr_jnum(r->steady_threshold_m_per_yr), &ok);
  cr_json_set(res, "stopped_early", json_boolean(r->stopped_early), &ok);
  cr_json_set(res, "steady_state_exact", exact_json(o, se), &ok);
  cr_json_set(res, "steady_state_exact_reason",
              se->exists ? json_null() : json_string(se->reason), &ok);
  cr_json_set(res, "final_vs_exact", final_vs_exact(o->hs, st, se), &ok);
  cr_result_reason_if_null(res, "final_vs_exact", se->reason, &ok);
  cr_json_set(res, "relief_m", cr_jnum(s->sh.relief_m), &ok);
  cr_json_set(res, "max_gradient", cr_jnum(s->sh.max_gradient), &ok);
  cr_json_set(res, "x_c_m", cr_jnum(s->sh.x_c_m), &ok);
  cr_json_set(res, "mass_balance_error", cr_jnum(r->mass_balance_error), &ok);
  cr_json_set(res, "uplift_in_m2", cr_jnum(r->uplift_in_m2), &ok);
  cr_json_set(res, "flux_out_m2", cr_jnum(r->flux_out_m2), &ok);
  cr_json_set(res, "volume_change_m2", cr_jnum(r->volume_change_m2), &ok);
  cr_json_set(res, "steps", json_integer(s->steps), &ok);
  cr_json_set(res, "rejected_steps", json_integer(s->rejected), &ok);
  cr_json_set(res, "newton_iterations", json_integer(s->newton), &ok);
  cr_json_set(res, "wall_time_s", cr_jnum(r->wall_time_s), &ok);
  if (p->observed.n > 0)
    cr_json_set(res, "field_comparison", field_json(&p->observed, ff), &ok);
  cr_result_reason_if_null(res, "x_c_m", x_c_reason(p), &ok);
  return cr_json_done(res, ok);
}

int cr_land_out_finish(cr_land_out *o, const cr_stepper *st,
                       const cr_integration *run, const cr_steady_exact *se,
                       const cr_field_fit *ff, json_t **result, cr_error *err) {
  scalars s = {.run = run, .steps = st->steps, .rejected = st->rejected,
               .newton = st->newton_iterations,
               .sh = profile_shape(o->hs, st->z, st->S)};
  cr_h5_lock();
  int rc = h5_profile_group(o->file, "final", run->t_end_yr, o->hs->N, st->z,
                            st->S, st->q);
  if (rc == 0) rc = h5_exact(o, se);
  if (rc == 0 && o->p->observed.n > 0) rc = h5_field(o, ff);
  if (rc == 0) rc = h5_root_scalars(o, &s);
  cr_h5_unlock();
  if (rc < 0) return io_error(err, "final groups");
  *result = result_json(o, st, &s, se, ff);
  if (!*result) return cr_error_set(err, CR_ENOMEM, "", "out of memory"), CR_ENOMEM;
  return 0;
}

int cr_land_out_close(cr_land_out *o) {
  int rc = 0;
  if (o->file >= 0) {
    cr_h5_lock();
    rc = H5Fclose(o->file) < 0 ? -1 : 0;
    cr_h5_unlock();
  }
  free(o->x_m);
  free(o->x_face_m);
  free(o->snapshot_t_yr);
  json_decref(o->snapshots);
  memset(o, 0, sizeof *o);
  o->file = -1;
  return rc;
}
