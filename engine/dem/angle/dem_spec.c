/*
** dem_spec: reading, validating and canonicalizing `dem` params (see
** dem_spec.h).  Every rule names its field; the ranges here are the ones in
** schemas/dem.schema.json (tests/dem/kind checks that both agree).  The
** contact block belongs to its law (contact.h, dem_contact_read).
*/
#include "dem_spec.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "contact.h"
#include "json_build.h"
#include "profiles.h"
#include "spec_reader.h"

static const char *const weighting_names[] = {"volume", "centre", NULL};
const char *const cr_dem_velocity_window_names[] = {"average_last", "since_tilt",
                                                    NULL};

void cr_dem_measure_spec_default(cr_dem_measure_spec *m) {
  m->average_last_steps = 0; /* half the run, set by the reader */
  m->sample_every = 0;       /* min(100, window), set by the reader */
  m->blocks = 10;
  m->bins = 200;
  m->bin_width_d = 0;
  m->weighting = CR_DEM_WEIGHT_VOLUME;
  m->stress_kinetic = 1;
  m->min_grains = 1.0;
  m->velocity_window = CR_DEM_VELOCITY_AVERAGE_LAST;
}

void cr_dem_analysis_spec_default(cr_dem_analysis_spec *a) {
  cr_dem_kink_opts_default(&a->kink);
  a->z_min_d = 2.0;
  a->surface_depth_d = 1.0;
  a->flow_inertial_min = 1e-3;
  a->flow_min_thickness_d = 3.0;
  a->mu_field = CR_DEM_PF_MU_GRAIN;
}

static const char *const mu_definition_names[] = {"per_grain", "bulk", NULL};

/* A number read with a range rule [lo, hi] (hi may be INFINITY). */
static int number_in(const json_t *obj, const char *path, const char *key,
                     double dflt, double lo, double hi, double *out,
                     cr_error *err) {
  char f[CR_PATH_MAX];
  cr_path_key(f, path, key);
  if (cr_spec_number(obj, path, key, 0, dflt, out, err)) return -1;
  return cr_rule_range(*out, lo, hi, f, err);
}

static int integer_in(const json_t *obj, const char *path, const char *key,
                      int required, long long dflt, long long lo, long long hi,
                      long long *out, cr_error *err) {
  char f[CR_PATH_MAX];
  cr_path_key(f, path, key);
  if (cr_spec_integer(obj, path, key, required, dflt, out, err)) return -1;
  return cr_rule_range((double)*out, (double)lo, (double)hi, f, err);
}

/* "timestep_s": a number > 0, or "auto" (stored as 0). */
static int read_timestep(const json_t *obj, const char *path, dem_params *p,
                         cr_error *err) {
  char f[CR_PATH_MAX];
  cr_path_key(f, path, "timestep_s");
  const json_t *v = json_object_get(obj, "timestep_s");
  p->timestep_s = 0;
  if (v && json_is_string(v)) {
    if (strcmp(json_string_value(v), "auto") == 0) return 0;
    return cr_error_set(err, CR_EINVAL, f,
                        "must be a number of seconds or \"auto\", got \"%.64s\"",
                        json_string_value(v)),
           -1;
  }
  if (v && !json_is_null(v)) {
    if (cr_spec_number(obj, path, "timestep_s", 1, 0, &p->timestep_s, err) ||
        cr_rule_gt(p->timestep_s, 0, f, err) ||
        cr_rule_le(p->timestep_s, 1.0, f, err))
      return -1;
  }
  return 0;
}

int cr_dem_spec_read_sim(const json_t *obj, const char *path, dem_params *p,
                         cr_error *err) {
  dem_params_default(p);
  const json_t *contact;
  long long every, seed, threads;
  if (cr_spec_bool(obj, path, "floor_wall", 0, 1, &p->floor_wall, err) ||
      cr_spec_object(obj, path, "contact", 0, &contact, err))
    return -1;
  if (contact) {
    char f[CR_PATH_MAX];
    cr_path_key(f, path, "contact");
    if (dem_contact_read(contact, f, &p->contact, err)) return -1;
  }
  if (read_timestep(obj, path, p, err) ||
      number_in(obj, path, "timestep_fraction", 0.04, 1e-6, 1.0,
                &p->timestep_fraction, err) ||
      number_in(obj, path, "gravity_m_s2", 9.81, 0, 1000, &p->gravity_m_s2,
                err) ||
      number_in(obj, path, "skin_m", 0.001, 1e-9, 1.0, &p->skin_m, err) ||
      number_in(obj, path, "perturbation_m", 0, 0, 1.0, &p->perturbation_m,
                err) ||
      integer_in(obj, path, "perturbation_every", 0, 1, 1, 1000000000LL, &every,
                 err) ||
      integer_in(obj, path, "seed", 0, 1, 0, 9007199254740991LL, &seed, err) ||
      integer_in(obj, path, "threads", 0, 1, 1, 256, &threads, err))
    return -1;
  p->perturbation_every = (long)every;
  p->seed = (uint64_t)seed;
  p->threads = (int)threads;
  return 0;
}

static int read_bins(const json_t *obj, const char *path,
                     cr_dem_measure_spec *m, cr_error *err) {
  char f[CR_PATH_MAX];
  const json_t *bins = json_object_get(obj, "bins");
  const json_t *width = json_object_get(obj, "bin_width_d");
  if (bins && !json_is_null(bins) && width && !json_is_null(width)) {
    cr_path_key(f, path, "bin_width_d");
    return cr_error_set(err, CR_EINVAL, f, "give bins or bin_width_d, not both"),
           -1;
  }
  int wi = 0;
  if (integer_in(obj, path, "bins", 0, 200, 1, 100000, &m->bins, err) ||
      cr_spec_number(obj, path, "bin_width_d", 0, 0, &m->bin_width_d, err) ||
      cr_spec_enum(obj, path, "bin_weighting", 0, "volume", weighting_names,
                   &wi, err))
    return -1;
  m->weighting = wi ? CR_DEM_WEIGHT_CENTRE : CR_DEM_WEIGHT_VOLUME;
  if (width && !json_is_null(width)) {
    cr_path_key(f, path, "bin_width_d");
    if (cr_rule_gt(m->bin_width_d, 0, f, err) ||
        cr_rule_le(m->bin_width_d, 100, f, err))
      return -1;
    m->bins = 0;
  }
  return 0;
}

int cr_dem_spec_read_measure(const json_t *obj, const char *path,
                             long long steps, cr_dem_measure_spec *m,
                             cr_error *err) {
  cr_dem_measure_spec_default(m);
  char f[CR_PATH_MAX];
  long long half = steps / 2 > 0 ? steps / 2 : 1;
  if (integer_in(obj, path, "average_last_steps", 0, half, 1, steps,
                 &m->average_last_steps, err))
    return -1;
  if (integer_in(obj, path, "blocks", 0, 10, 2, 1000, &m->blocks, err))
    return -1;
  /* default: about 10 samples per block, but no sparser than every 100 */
  long long dflt = m->average_last_steps / (10 * m->blocks);
  dflt = dflt < 1 ? 1 : dflt > 100 ? 100 : dflt;
  if (integer_in(obj, path, "sample_every", 0, dflt, 1, m->average_last_steps,
                 &m->sample_every, err))
    return -1;
  long long samples = m->average_last_steps / m->sample_every;
  if (samples < m->blocks) {
    cr_path_key(f, path, "blocks");
    return cr_error_set(err, CR_EINVAL, f,
                        "the window has %lld samples (average_last_steps / "
                        "sample_every) but %lld blocks need at least one each",
                        samples, m->blocks),
           -1;
  }
  if (read_bins(obj, path, m, err) ||
      cr_spec_bool(obj, path, "stress_kinetic", 0, 1, &m->stress_kinetic,
                   err) ||
      number_in(obj, path, "min_grains_per_bin", 1.0, 0, 1e6, &m->min_grains,
                err))
    return -1;
  return 0;
}

int cr_dem_spec_read_analysis(const json_t *a, const char *path,
                              cr_dem_analysis_spec *s, cr_error *err) {
  static const char *const keys[] = {
      "flow_branch", "min_points_each_side", "min_snr", "z_min_d", "refine",
      "surface_depth_d", "flow_inertial_min", "flow_min_thickness_d",
      "mu_definition", NULL};
  cr_dem_analysis_spec_default(s);
  if (!a) return 0;
  int fb = 0, mu_def = 0;
  long long side, refine;
  if (cr_spec_no_unknown_keys(a, path, keys, err) ||
      cr_spec_enum(a, path, "flow_branch", 0, "auto", cr_dem_flow_branch_names,
                   &fb, err) ||
      cr_spec_enum(a, path, "mu_definition", 0, "per_grain",
                   mu_definition_names, &mu_def, err))
    return -1;
  s->mu_field = mu_def == 1 ? CR_DEM_PF_MU : CR_DEM_PF_MU_GRAIN;
  s->kink.flow_branch = (cr_dem_flow_branch)fb;
  long long min_side = s->kink.flow_branch == CR_DEM_FLOW_LOG_LINEAR ? 2 : 3;
  if (integer_in(a, path, "min_points_each_side", 0, 3, min_side, 1000, &side,
                 err) ||
      number_in(a, path, "min_snr", 2.0, 0, 1e6, &s->kink.min_snr, err) ||
      number_in(a, path, "z_min_d", 2.0, 0, 1e6, &s->z_min_d, err) ||
      integer_in(a, path, "refine", 0, 8, 1, 1024, &refine, err) ||
      number_in(a, path, "surface_depth_d", 1.0, 0, 1e6, &s->surface_depth_d,
                err) ||
      number_in(a, path, "flow_inertial_min", 1e-3, 0, 1e6,
                &s->flow_inertial_min, err) ||
      number_in(a, path, "flow_min_thickness_d", 3.0, 0, 1e6,
                &s->flow_min_thickness_d, err))
    return -1;
  s->kink.min_points_each_side = (size_t)side;
  s->kink.refine = (size_t)refine;
  return 0;
}

int cr_dem_spec_read_velocity_window(const json_t *obj, const char *path,
                                     cr_dem_velocity_window *v, cr_error *err) {
  int i = 0;
  if (cr_spec_enum(obj, path, "velocity_window", 0, "average_last",
                   cr_dem_velocity_window_names, &i, err))
    return -1;
  *v = (cr_dem_velocity_window)i;
  return 0;
}

/* side_walls, the one reader of the object for both kinds: absent (or
** null) = y periodic; {"type": "flat"} = planes at the packing's y bounds,
** optional "friction" (>= 0, default the grains': left NaN for the engine
** to resolve); {"type": "rough"} = the same planes behind a layer of frozen
** grains thickness_d mean diameters thick (default 1), which use the
** grains' law, so "friction" is refused with them. */
int cr_dem_spec_read_side_walls(const json_t *params, int allow_rough,
                                cr_dem_side_walls_spec *w, cr_error *err) {
  static const char *const keys[] = {"type", "friction", "thickness_d", NULL};
  static const char *const types[] = {"flat", "rough", NULL};
  const char *path = "params.side_walls";
  const json_t *o;
  w->type = DEM_WALLS_NONE;
  w->friction = NAN;
  w->thickness_d = CR_DEM_ROUGH_WALL_D;
  if (cr_spec_object(params, "params", "side_walls", 0, &o, err)) return -1;
  if (!o) return 0;
  int type = 0;
  if (cr_spec_is_object(o, path, err) ||
      cr_spec_no_unknown_keys(o, path, keys, err) ||
      cr_spec_enum(o, path, "type", 1, NULL, types, &type, err))
    return -1;
  int rough = type == 1;
  if (rough && !allow_rough)
    return cr_error_set(err, CR_EINVAL, "params.side_walls.type",
                        "the dem kind runs a packing as it is and cannot build "
                        "\"rough\" walls (a dem_sweep's preparation does); for "
                        "a packing whose frozen wall grains are in the file, "
                        "use \"flat\": its planes are the ones behind them"),
           -1;
  w->type = rough ? DEM_WALLS_ROUGH : DEM_WALLS_FLAT;
  const json_t *f = json_object_get(o, "friction");
  const json_t *t = json_object_get(o, "thickness_d");
  if (rough && f && !json_is_null(f))
    return cr_error_set(err, CR_EINVAL, "params.side_walls.friction",
                        "rough walls are grains with the grains' law "
                        "(params.contact); friction is for flat walls"),
           -1;
  if (!rough && t && !json_is_null(t))
    return cr_error_set(err, CR_EINVAL, "params.side_walls.thickness_d",
                        "only for \"rough\" walls"),
           -1;
  if (f && !json_is_null(f) &&
      number_in(o, path, "friction", 0, 0, 10, &w->friction, err))
    return -1;
  if (rough && (number_in(o, path, "thickness_d", CR_DEM_ROUGH_WALL_D, 0, 5,
                          &w->thickness_d, err) ||
                cr_rule_gt(w->thickness_d, 0, "params.side_walls.thickness_d",
                           err)))
    return -1;
  return 0;
}

/* perturbation_fraction ((0, 1], default 1) and perturbation_interval_s
** (> 0 s, instead of perturbation_every; the step count at the resolved dt
** is checked where dt is known, dem_perturbation_every_steps). */
static int read_sparse_perturbation(const json_t *params, dem_params *p,
                                    cr_error *err) {
  const json_t *iv = json_object_get(params, "perturbation_interval_s");
  const json_t *ev = json_object_get(params, "perturbation_every");
  if (iv && !json_is_null(iv) && ev && !json_is_null(ev))
    return cr_error_set(err, CR_EINVAL, "params.perturbation_interval_s",
                        "give either perturbation_interval_s or "
                        "perturbation_every, not both"),
           -1;
  if (cr_spec_number(params, "params", "perturbation_fraction", 0, 1.0,
                     &p->perturbation_fraction, err) ||
      cr_rule_gt(p->perturbation_fraction, 0, "params.perturbation_fraction",
                 err) ||
      cr_rule_le(p->perturbation_fraction, 1, "params.perturbation_fraction",
                 err))
    return -1;
  p->perturbation_interval_s = 0;
  if (!iv || json_is_null(iv)) return 0;
  if (cr_spec_number(params, "params", "perturbation_interval_s", 1, 0,
                     &p->perturbation_interval_s, err) ||
      cr_rule_gt(p->perturbation_interval_s, 0,
                 "params.perturbation_interval_s", err) ||
      cr_rule_le(p->perturbation_interval_s, 1e7,
                 "params.perturbation_interval_s", err))
    return -1;
  /* an explicit dt is known here already */
  long every;
  return p->timestep_s > 0 &&
                 dem_perturbation_every_steps(p, p->timestep_s, &every, err)
             ? -1
             : 0;
}

/* The new perturbation fields, written only when not at their defaults so
** that the canonical form (and hash) of a spec without them is unchanged. */
static int sparse_perturbation_to_json(json_t *o, const dem_params *p) {
  int ok = 1;
  if (p->perturbation_fraction != 1.0)
    cr_json_set(o, "perturbation_fraction",
                json_real(p->perturbation_fraction), &ok);
  if (p->perturbation_interval_s > 0) {
    if (json_object_del(o, "perturbation_every")) ok = 0;
    cr_json_set(o, "perturbation_interval_s",
                json_real(p->perturbation_interval_s), &ok);
  }
  return ok ? 0 : -1;
}

void cr_dem_side_walls_planes(const cr_dem_side_walls_spec *w,
                              dem_side_walls *out) {
  out->type = w->type == DEM_WALLS_NONE ? DEM_SIDE_WALLS_NONE
                                        : DEM_SIDE_WALLS_FLAT;
  out->friction = w->type == DEM_WALLS_FLAT ? w->friction : NAN;
}

json_t *cr_dem_side_walls_to_json(const cr_dem_side_walls_spec *w,
                                  double grains_friction) {
  if (w->type == DEM_WALLS_ROUGH)
    return json_pack("{s:s, s:f}", "type", "rough", "thickness_d",
                     w->thickness_d);
  return json_pack("{s:s, s:f}", "type", "flat", "friction",
                   isnan(w->friction) ? grains_friction : w->friction);
}

/* packing: {"lammps_data": FILE} or {"hdf5": FILE}; resolved against
** base_dir, readable, and only when paths are allowed. */
static int read_packing(const json_t *params, const cr_spec_opts *opts,
                        cr_dem_kind_spec *s, cr_error *err) {
  static const char *const keys[] = {"lammps_data", "hdf5", NULL};
  const json_t *pk;
  if (cr_spec_object(params, "params", "packing", 1, &pk, err) ||
      cr_spec_no_unknown_keys(pk, "params.packing", keys, err))
    return -1;
  if (json_object_size(pk) != 1)
    return cr_error_set(err, CR_EINVAL, "params.packing",
                        "must name exactly one file: {\"lammps_data\": FILE} "
                        "or {\"hdf5\": FILE}"),
           -1;
  const char *key = json_object_get(pk, "lammps_data") ? "lammps_data" : "hdf5";
  char f[CR_PATH_MAX];
  cr_path_key(f, "params.packing", key);
  const json_t *v = json_object_get(pk, key);
  if (!json_is_string(v) || json_string_length(v) == 0)
    return cr_error_set(err, CR_EINVAL, f, "must be a non-empty file name"), -1;
  if (!opts || !opts->allow_paths)
    return cr_error_set(err, CR_EINVAL, "params.packing",
                        "server paths are not accepted; upload a packing"),
           -1;
  s->packing_format = strcmp(key, "hdf5") == 0 ? CR_DEM_PACKING_HDF5
                                                : CR_DEM_PACKING_LAMMPS_DATA;
  const char *name = json_string_value(v);
  const char *base = opts->base_dir && opts->base_dir[0] ? opts->base_dir : ".";
  int w = name[0] == '/'
              ? snprintf(s->packing_path, sizeof s->packing_path, "%s", name)
              : snprintf(s->packing_path, sizeof s->packing_path, "%s/%s", base,
                         name);
  if (w < 0 || (size_t)w >= sizeof s->packing_path)
    return cr_error_set(err, CR_EINVAL, f, "path too long"), -1;
  if (access(s->packing_path, R_OK) != 0)
    return cr_error_set(err, CR_EINVAL, f, "cannot read %s: %s",
                        s->packing_path, strerror(errno)),
           -1;
  return 0;
}

/* The dem kind's walls: flat only (cr_dem_spec_read_side_walls). */
static int read_side_walls(const json_t *params, dem_params *p, cr_error *err) {
  cr_dem_side_walls_spec w;
  if (cr_dem_spec_read_side_walls(params, 0, &w, err)) return -1;
  cr_dem_side_walls_planes(&w, &p->side_walls);
  return 0;
}

int cr_dem_kind_spec_read(const json_t *params, const cr_spec_opts *opts,
                          cr_dem_kind_spec *s, cr_error *err) {
  static const char *const keys[] = {
      "packing", "floor_wall", "contact", "timestep_s", "timestep_fraction",
      "gravity_m_s2", "theta_deg", "steps", "skin_m", "average_last_steps",
      "sample_every", "blocks", "bins", "bin_width_d", "bin_weighting",
      "stress_kinetic", "min_grains_per_bin", "perturbation_m",
      "perturbation_every", "seed", "threads", "analysis", "side_walls",
      "velocity_window", "perturbation_fraction", "perturbation_interval_s", NULL};
  memset(s, 0, sizeof *s);
  cr_dem_angle_spec *a = &s->angle;
  const json_t *an;
  if (cr_spec_is_object(params, "params", err) ||
      cr_spec_no_unknown_keys(params, "params", keys, err) ||
      read_packing(params, opts, s, err) ||
      cr_dem_spec_read_sim(params, "params", &a->sim, err) ||
      read_side_walls(params, &a->sim, err) ||
      read_sparse_perturbation(params, &a->sim, err) ||
      cr_spec_number(params, "params", "theta_deg", 1, 0, &a->sim.theta_deg,
                     err) ||
      cr_rule_ge(a->sim.theta_deg, 0, "params.theta_deg", err) ||
      cr_rule_lt(a->sim.theta_deg, 60, "params.theta_deg", err) ||
      integer_in(params, "params", "steps", 1, 0, 1, 10000000000000LL,
                 &a->steps, err) ||
      cr_dem_spec_read_measure(params, "params", a->steps, &a->measure, err) ||
      cr_dem_spec_read_velocity_window(params, "params",
                                       &a->measure.velocity_window, err) ||
      cr_spec_object(params, "params", "analysis", 0, &an, err) ||
      cr_dem_spec_read_analysis(an, "params.analysis", &a->analysis, err) ||
      dem_params_check(&a->sim, err))
    return -1;
  return 0;
}

json_t *cr_dem_sim_to_json(const dem_params *p) {
  json_t *contact = dem_contact_to_json(&p->contact);
  json_t *dt = p->timestep_s > 0 ? json_real(p->timestep_s) : json_string("auto");
  return json_pack("{s:b, s:o, s:o, s:f, s:f, s:f, s:f, s:I, s:I, s:I}",
                   "floor_wall", p->floor_wall, "contact", contact,
                   "timestep_s", dt, "timestep_fraction", p->timestep_fraction,
                   "gravity_m_s2", p->gravity_m_s2, "skin_m", p->skin_m,
                   "perturbation_m", p->perturbation_m, "perturbation_every",
                   (json_int_t)p->perturbation_every, "seed",
                   (json_int_t)p->seed, "threads", (json_int_t)p->threads);
}

json_t *cr_dem_measure_to_json(const cr_dem_measure_spec *m) {
  json_t *o = json_pack(
      "{s:I, s:I, s:I, s:s, s:b, s:f}", "average_last_steps",
      (json_int_t)m->average_last_steps, "sample_every",
      (json_int_t)m->sample_every, "blocks", (json_int_t)m->blocks,
      "bin_weighting", weighting_names[m->weighting == CR_DEM_WEIGHT_CENTRE],
      "stress_kinetic", m->stress_kinetic, "min_grains_per_bin", m->min_grains);
  int ok = o != NULL;
  if (m->bin_width_d > 0) cr_json_set(o, "bin_width_d", json_real(m->bin_width_d), &ok);
  else cr_json_set(o, "bins", json_integer((json_int_t)m->bins), &ok);
  if (m->velocity_window != CR_DEM_VELOCITY_AVERAGE_LAST)
    cr_json_set(o, "velocity_window",
                json_string(cr_dem_velocity_window_names[m->velocity_window]), &ok);
  return cr_json_done(o, ok);
}

json_t *cr_dem_analysis_to_json(const cr_dem_analysis_spec *a) {
  return json_pack(
      "{s:s, s:s, s:I, s:f, s:f, s:I, s:f, s:f, s:f}", "mu_definition",
      a->mu_field == CR_DEM_PF_MU ? "bulk" : "per_grain", "flow_branch",
      cr_dem_flow_branch_names[a->kink.flow_branch], "min_points_each_side",
      (json_int_t)a->kink.min_points_each_side, "min_snr", a->kink.min_snr,
      "z_min_d", a->z_min_d, "refine", (json_int_t)a->kink.refine,
      "surface_depth_d", a->surface_depth_d, "flow_inertial_min",
      a->flow_inertial_min, "flow_min_thickness_d", a->flow_min_thickness_d);
}

/* Moves every key of src into dst (dst keeps its own on a clash). */
static int merge_into(json_t *dst, json_t *src) {
  if (!dst || !src) {
    json_decref(src);
    return -1;
  }
  int rc = json_object_update_missing(dst, src);
  json_decref(src);
  return rc;
}

json_t *cr_dem_kind_spec_to_json(const cr_dem_kind_spec *s) {
  const cr_dem_angle_spec *a = &s->angle;
  json_t *o = json_pack(
      "{s:{s:s}, s:f, s:I}", "packing",
      s->packing_format == CR_DEM_PACKING_HDF5 ? "hdf5" : "lammps_data",
      s->packing_path, "theta_deg", a->sim.theta_deg, "steps",
      (json_int_t)a->steps);
  if (merge_into(o, cr_dem_sim_to_json(&a->sim)) ||
      merge_into(o, cr_dem_measure_to_json(&a->measure))) {
    json_decref(o);
    return NULL;
  }
  json_t *an = cr_dem_analysis_to_json(&a->analysis);
  if (!an || json_object_set_new(o, "analysis", an)) {
    json_decref(o);
    return NULL;
  }
  /* only with walls, so specs without them keep their canonical form */
  if (a->sim.side_walls.type != DEM_SIDE_WALLS_NONE) {
    cr_dem_side_walls_spec ws = {DEM_WALLS_FLAT, a->sim.side_walls.friction,
                                 CR_DEM_ROUGH_WALL_D};
    json_t *w = cr_dem_side_walls_to_json(&ws, a->sim.contact.friction);
    if (!w || json_object_set_new(o, "side_walls", w)) {
      json_decref(o);
      return NULL;
    }
  }
  if (sparse_perturbation_to_json(o, &a->sim)) {
    json_decref(o);
    return NULL;
  }
  return o;
}
