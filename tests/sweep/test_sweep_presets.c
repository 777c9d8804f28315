/*
** test_sweep_presets: the dem_sweep presets through the kind's validate,
** the path of every submission (docs/sweep.md, "Presets").
**
** paper-fig2 expands to exactly the canonical params of the paper's system
** written out by hand, under limits raised by settings (a daemon's config);
** under a 2-core server's limits it is refused for its cost (field params,
** the estimate and the limit), and with the cost allowed but not its 32
** ranks, for the ranks.  paper-fig2-small is accepted under the default
** limits and costs about an hour of 2 cores.  Overrides merge into a preset
** and go through the same rules as a hand-written spec (a null removes a
** preset's field; two exclusive fields are refused as they always are); an
** unknown name is refused on "preset" with the known names.
*/
#include <jansson.h>
#include <string.h>

#include "check.h"
#include "sweep_kind.h"
#include "sweep_spec.h"

/* SI sections 1-3 and Table S2, as docs/sweep.md's paper-fig2 table reads
** them, in other but equivalent words than the preset's (packing.prepare
** for prepare, integers for reals, defaults spelled out). */
static const char *paper_fig2_by_hand =
    "{\"grains\": {\"count\": 54780, \"diameter_m\": [0.0026, 0.0042],"
    "             \"density_kg_m3\": 2500.0, \"layer_packing_fraction\": 0.6},"
    " \"box\": {\"L_x_d\": 90.0, \"L_y_d\": 18.0},"
    " \"side_walls\": {\"type\": \"flat\", \"friction\": 0.5},"
    " \"contact\": {\"model\": \"hertz_mindlin\", \"E_Pa\": 50000000000, \"poisson\": 0.45,"
    "             \"friction\": 0.5, \"restitution\": 0.01, \"damping\": \"tsuji\"},"
    " \"floor_wall\": true, \"gravity_m_s2\": 9.81, \"timestep_s\": 0.00000007,"
    " \"skin_d\": 0.3,"
    " \"packing\": {\"prepare\": {\"settle_s\": 35.0, \"insert_packing_fraction\": 0.4,"
    "                           \"ke_ratio\": 0.0, \"base_height_d\": 1.2, \"seed\": 1}},"
    " \"theta_deg\": [24.0, 24.6, 25.0, 26.0, 27.0, 28.0, 29.0],"
    " \"perturbation_m\": [0.0, 0.00001], \"perturbation_interval_s\": 0.01,"
    " \"run_steps\": 900000000, \"average_last_steps\": 1000000,"
    " \"samples\": 100, \"blocks\": 10, \"bins\": 200, \"seed\": 1,"
    " \"velocity_window\": \"average_last\","
    " \"engine\": \"lammps\", \"mpi_ranks\": 32, \"threads_per_angle\": 16}";

static json_t *parse(const char *text) {
  json_error_t je;
  json_t *v = json_loads(text, 0, &je);
  CHECK_MSG(v != NULL, "test JSON: %s", je.text);
  return v;
}

/* The kind's validate with the limits of settings (a JSON object of the
** daemon's config keys; NULL: the kind's defaults). */
static json_t *validate(const char *params_text, const char *preset,
                        const char *settings_text, cr_error *err) {
  cr_sweep_limits lim;
  cr_sweep_limits_default(&lim);
  if (settings_text) {
    json_t *settings = parse(settings_text);
    CHECK_MSG(cr_sweep_limits_from_settings(settings, &lim, err) == 0, "%s", err->message);
    json_decref(settings);
  }
  json_t *params = params_text ? parse(params_text) : NULL;
  cr_spec_opts opts = {.config = &lim};
  cr_error_clear(err);
  json_t *canon = cr_kind_dem_sweep.validate(params, preset, &opts, err);
  json_decref(params);
  return canon;
}

static void check_refused(json_t *canon, const cr_error *err, const char *field,
                          const char *words) {
  CHECK_MSG(canon == NULL, "accepted, want a refusal on %s", field);
  json_decref(canon);
  CHECK_STR(err->field, field);
  CHECK_HAS(err->message, words);
}

static const char *RAISED = "{\"sweep_max_grain_steps\": 1e15, \"sweep_max_mpi_ranks\": 32}";
/* a 2-core server's: default cost limit, as many ranks as cores */
static const char *TWO_CORES = "{\"sweep_max_mpi_ranks\": 2}";

static void paper_fig2(void) {
  cr_error err;
  json_t *preset = validate(NULL, "paper-fig2", RAISED, &err);
  CHECK_MSG(preset != NULL, "paper-fig2 under raised limits: %s", err.message);
  json_t *hand = validate(paper_fig2_by_hand, NULL, RAISED, &err);
  CHECK_MSG(hand != NULL, "the hand-written spec: %s", err.message);
  if (preset && hand) {
    char *a = json_dumps(preset, JSON_SORT_KEYS), *b = json_dumps(hand, JSON_SORT_KEYS);
    CHECK_MSG(json_equal(preset, hand), "the preset's canonical params\n%s\n"
              "are not the hand-written spec's\n%s", a, b);
    free(a);
    free(b);
  }
  json_decref(hand);
  json_decref(preset);

  /* A small server refuses it for its cost, the normal 422. */
  check_refused(validate(NULL, "paper-fig2", TWO_CORES, &err), &err, "params",
                "estimated cost 54780 grains x 1.31e+10 steps (500000000 preparation + "
                "14 runs x 900000000) = 7.176e+14 grain-steps exceeds this server's "
                "limit of 1e+13 grain-steps");
  /* With the cost allowed, the ranks are the next limit. */
  check_refused(validate(NULL, "paper-fig2", "{\"sweep_max_grain_steps\": 1e15,"
                         " \"sweep_max_mpi_ranks\": 2}", &err),
                &err, "params.mpi_ranks", "32 MPI ranks requested; this server allows at most 2");
}

static void paper_fig2_small(void) {
  cr_error err;
  json_t *c = validate(NULL, "paper-fig2-small", TWO_CORES, &err);
  CHECK_MSG(c != NULL, "paper-fig2-small on a 2-core server: %s", err.message);
  if (!c) return;
  CHECK_STR(json_string_value(json_object_get(c, "engine")), "native");
  CHECK_STR(json_string_value(json_object_get(json_object_get(c, "side_walls"), "type")),
            "flat");
  /* About an hour on 2 cores: docs/sweep.md's native rate, ~6e6 grain-steps
  ** per second per thread, two angles at once. */
  json_t *merged = cr_sweep_apply_preset(NULL, "paper-fig2-small", &err);
  cr_sweep_limits lim;
  cr_sweep_limits_default(&lim);
  cr_sweep_spec s;
  CHECK(merged && cr_sweep_spec_read(merged, NULL, &lim, &s, &err) == 0);
  cr_sweep_geometry g;
  cr_sweep_spec_planned_geometry(&s, &g);
  CHECK_MSG(cr_sweep_spec_derive(&s, &g, &lim, &err) == 0, "%s", err.message);
  CHECK_MSG(s.d.grain_steps < 6e6 * 2 * 3600, "%.4g grain-steps: more than an hour",
            s.d.grain_steps);
  cr_sweep_spec_free(&s);

  /* Overrides: the preset's params with the override laid over by hand,
  ** then read as a plain spec, give the same canonical params. */
  json_object_set_new(merged, "theta_deg", json_pack("[i]", 24));
  json_object_del(merged, "velocity_window");
  json_object_set_new(json_object_get(merged, "box"), "L_x_d", json_integer(40));
  char *by_hand = json_dumps(merged, 0);
  json_decref(merged);
  json_t *want = validate(by_hand, NULL, TWO_CORES, &err);
  CHECK_MSG(want != NULL, "%s", err.message);
  free(by_hand);
  json_t *got = validate("{\"theta_deg\": 24, \"velocity_window\": null, \"box\": {\"L_x_d\": 40}}",
                         "paper-fig2-small", TWO_CORES, &err);
  CHECK_MSG(got && want && json_equal(got, want), "override: %s", err.message);
  CHECK(!json_equal(got, c));
  json_decref(got);
  json_decref(want);
  json_decref(c);
}

/* The preset is the reproduction study's walled variant, the spec file
** its numbers are quoted from (docs/paper-reproduction.md). */
static void small_is_the_study_variant(void) {
  json_error_t je;
  json_t *spec = json_load_file(CREEPD_STUDY_SPEC, 0, &je);
  CHECK_MSG(spec != NULL, "%s: %s", CREEPD_STUDY_SPEC, je.text);
  if (!spec) return;
  char *params = json_dumps(json_object_get(spec, "params"), 0);
  cr_error err;
  json_t *want = validate(params, NULL, TWO_CORES, &err);
  CHECK_MSG(want != NULL, "the study's spec: %s", err.message);
  json_t *got = validate(NULL, "paper-fig2-small", TWO_CORES, &err);
  CHECK_MSG(want && got && json_equal(want, got),
            "paper-fig2-small differs from %s", CREEPD_STUDY_SPEC);
  json_decref(want);
  json_decref(got);
  free(params);
  json_decref(spec);
}

static void rules(void) {
  cr_error err;
  check_refused(validate(NULL, "paper", NULL, &err), &err, "preset",
                "must be one of \"paper-fig2\", \"paper-fig2-small\", got \"paper\"");
  check_refused(validate("[1]", "paper-fig2-small", NULL, &err), &err, "params",
                "must be an object");
  /* the rules of a hand-written spec: count and layer_depth_d exclude each
  ** other, and a null removes the preset's */
  check_refused(validate("{\"grains\": {\"layer_depth_d\": 30}}", "paper-fig2", RAISED, &err),
                &err, "params.grains.layer_depth_d", "give either count or layer_depth_d");
  json_t *c = validate("{\"grains\": {\"layer_depth_d\": 30, \"count\": null}}", "paper-fig2",
                       RAISED, &err);
  CHECK_MSG(c != NULL, "%s", err.message);
  CHECK(json_real_value(json_object_get(json_object_get(c, "grains"), "layer_depth_d")) == 30);
  json_decref(c);
  /* an override the LAMMPS backend cannot run: its rule, its field */
  check_refused(validate("{\"velocity_window\": \"since_tilt\"}", "paper-fig2", RAISED, &err),
                &err, "params.velocity_window", "not available with \"engine\": \"lammps\"");
  check_refused(validate(NULL, NULL, NULL, &err), &err, "params", "is required");
}

int main(void) {
  paper_fig2();
  paper_fig2_small();
  small_is_the_study_variant();
  rules();
  return check_report("test_sweep_presets");
}
