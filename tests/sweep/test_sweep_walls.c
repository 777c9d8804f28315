/*
** test_sweep_walls: params.side_walls of dem_sweep (issue 13 item 1).
**
**   - bad side_walls are refused naming the field (box narrower than 3
**     d_max, unknown type, negative friction, friction on rough walls, a
**     rough layer that leaves no room); without side_walls the canonical
**     params have no side_walls member, with them they read back to
**     themselves;
**   - a packing id must have been built for the same walls: a periodic
**     packing under side_walls, or a walled one without, is refused
**     naming params.side_walls;
**   - a flat-walled sweep end to end: the kept packing records "flat",
**     every centre lies in [R, L_y - R], and the steepest angle replayed
**     with the sweep's own angle params keeps every grain in [0, L_y];
**   - rough walls: the kept packing has frozen wall grains within
**     thickness_d of a plane; an angle (perturbed) leaves them bit for bit
**     where they were, and a resume through a checkpoint is bit-identical.
*/
#include <math.h>

#include "check.h"
#include "sweep_angle.h"
#include "sweep_fixture.h"
#include "sweep_spec.h"

/* ------------------------------------------------------------- validation */

static int validate(const char *extra, cr_error *err) {
  json_t *p = fixture_params(extra);
  cr_spec_opts opts = {.allow_paths = 0, .config = fixture_limits, .host = fixture_host};
  cr_error_clear(err);
  json_t *c = p ? cr_kind_dem_sweep.validate(p, NULL, &opts, err) : NULL;
  int ok = c != NULL;
  json_decref(c);
  json_decref(p);
  return ok ? 0 : -1;
}

typedef struct bad_case {
  const char *extra, *field, *words;
} bad_case;

static void bad_input(void) {
  static const bad_case cases[] = {
      /* 4 d_mean = 12 mm < 3 d_max = 15 mm */
      {"\"grains\": {\"count\": 200, \"diameter_m\": [0.001, 0.005]},"
       " \"side_walls\": {\"type\": \"flat\"}", "params.side_walls", "3 d_max"},
      {"\"side_walls\": {\"type\": \"smooth\"}", "params.side_walls.type", "\"flat\", \"rough\""},
      {"\"side_walls\": {}", "params.side_walls.type", "required"},
      {"\"side_walls\": {\"type\": \"flat\", \"friction\": -0.1}",
       "params.side_walls.friction", "[0, 10]"},
      {"\"side_walls\": {\"type\": \"flat\", \"mu\": 0.3}", "params.side_walls.mu", "unknown"},
      {"\"side_walls\": \"flat\"", "params.side_walls", "object"},
      {"\"side_walls\": {\"type\": \"rough\", \"friction\": 0.3}",
       "params.side_walls.friction", "grains' law"},
      {"\"side_walls\": {\"type\": \"flat\", \"thickness_d\": 1}",
       "params.side_walls.thickness_d", "only for"},
      {"\"side_walls\": {\"type\": \"rough\", \"thickness_d\": 0}",
       "params.side_walls.thickness_d", "> 0"},
      /* two 1 d layers in a 4 d box leave 2 d < 3 d_max */
      {"\"side_walls\": {\"type\": \"rough\"}", "params.side_walls.thickness_d",
       "less than 3 d_max"},
      {NULL, NULL, NULL}};
  for (const bad_case *c = cases; c->extra; c++) {
    cr_error err = {0};
    CHECK_MSG(validate(c->extra, &err) < 0, "accepted: %s", c->extra);
    CHECK_MSG(strcmp(err.field, c->field) == 0, "%s: field %s, want %s", c->extra,
              err.field, c->field);
    CHECK_MSG(strstr(err.message, c->words) != NULL, "%s: \"%s\" lacks \"%s\"",
              c->extra, err.message, c->words);
  }
}

static json_t *canonical(const char *extra) {
  json_t *p = fixture_params(extra);
  cr_spec_opts opts = {.config = fixture_limits, .host = fixture_host};
  cr_error err = {0};
  json_t *c = cr_kind_dem_sweep.validate(p, NULL, &opts, &err);
  CHECK_MSG(c != NULL, "%s: %s", extra ? extra : "(base)", err.message);
  json_decref(p);
  return c;
}

static void canonical_form(void) {
  json_t *c = canonical(NULL);
  CHECK(c && json_object_get(c, "side_walls") == NULL);
  json_decref(c);
  c = canonical("\"side_walls\": {\"type\": \"flat\"}");
  const json_t *w = json_object_get(c, "side_walls");
  CHECK_STR(json_string_value(json_object_get(w, "type")), "flat");
  CHECK(json_number_value(json_object_get(w, "friction")) == 0.5); /* the grains' */
  cr_spec_opts opts = {.config = fixture_limits};
  cr_error err = {0};
  json_t *again = c ? cr_kind_dem_sweep.validate(c, NULL, &opts, &err) : NULL;
  CHECK_MSG(again && json_equal(again, c), "flat walls: the canonical form moved");
  json_decref(again);
  json_decref(c);
  c = canonical("\"box\": {\"L_x_d\": 8, \"L_y_d\": 6}, \"side_walls\": {\"type\": \"rough\"}");
  w = json_object_get(c, "side_walls");
  CHECK_STR(json_string_value(json_object_get(w, "type")), "rough");
  CHECK(json_number_value(json_object_get(w, "thickness_d")) == 1.0);
  json_decref(c);
}

/* ------------------------------------------------------------- packings */

static char periodic_pk[600], walled_pk[600];
static int resolver(void *user, const char *id, char *path, size_t n, cr_error *err) {
  (void)user;
  (void)err;
  const char *p = strcmp(id, "periodic") == 0 ? periodic_pk
                  : strcmp(id, "walled") == 0 ? walled_pk
                                              : NULL;
  if (!p || !p[0]) return -1;
  snprintf(path, n, "%s", p);
  return 0;
}
static const cr_kind_host host = {resolver, NULL};

/* params naming a packing by id, with extra (side_walls) spliced in */
static json_t *by_id(const char *id, const char *extra) {
  char text[512];
  snprintf(text, sizeof text, "\"packing\": {\"id\": \"%s\"}%s%s", id,
           extra ? ", " : "", extra ? extra : "");
  json_t *p = fixture_params(text);
  json_object_del(p, "grains");
  json_object_del(p, "box");
  json_object_del(p, "prepare");
  return p;
}

static void packing_mismatch(void) {
  struct {
    const char *id, *extra, *words;
  } cases[] = {{"periodic", "\"side_walls\": {\"type\": \"flat\"}", "periodic in y"},
               {"walled", NULL, "for flat side walls"},
               {"walled", "\"side_walls\": {\"type\": \"rough\"}", "for flat side walls"}};
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    json_t *p = by_id(cases[k].id, cases[k].extra);
    cr_spec_opts opts = {.config = fixture_limits, .host = &host};
    cr_error err = {0};
    json_t *c = cr_kind_dem_sweep.validate(p, NULL, &opts, &err);
    CHECK_MSG(c == NULL, "case %zu accepted", k);
    if (!c) {
      CHECK_STR(err.field, "params.side_walls");
      CHECK_HAS(err.message, cases[k].words);
    }
    json_decref(c);
    json_decref(p);
  }
  /* the matching ones pass */
  json_t *p = by_id("walled", "\"side_walls\": {\"type\": \"flat\"}");
  cr_spec_opts opts = {.config = fixture_limits, .host = &host};
  cr_error err = {0};
  json_t *c = cr_kind_dem_sweep.validate(p, NULL, &opts, &err);
  CHECK_MSG(c != NULL, "walled packing with flat walls: %s", err.message);
  json_decref(c);
  json_decref(p);
  p = by_id("periodic", NULL);
  c = cr_kind_dem_sweep.validate(p, NULL, &opts, &err);
  CHECK_MSG(c != NULL, "periodic packing without walls: %s", err.message);
  json_decref(c);
  json_decref(p);
}

/* ------------------------------------------------------------- runs */

/* The per-angle spec k of params, as the kind derives it. */
static int angle_of(const json_t *params, size_t k, cr_dem_angle_spec *a) {
  cr_sweep_limits lim;
  cr_sweep_limits_default(&lim);
  cr_spec_opts opts = {0};
  cr_sweep_spec s;
  cr_error err = {0};
  cr_sweep_geometry g;
  if (cr_sweep_spec_read(params, &opts, &lim, &s, &err) < 0) return -1;
  cr_sweep_spec_planned_geometry(&s, &g);
  int rc = cr_sweep_spec_derive(&s, &g, &lim, &err);
  if (rc == 0) cr_sweep_angle_spec_of(&s, k, a);
  cr_sweep_spec_free(&s);
  return rc;
}

typedef struct y_watch {
  long checks;
  size_t out;   /* grain-samples outside [lo, hi] in y */
} y_watch;

static int watch_y(void *user, dem_sim *sim, cr_error *err) {
  (void)err;
  y_watch *w = user;
  const dem_state *s = dem_sim_state(sim);
  for (size_t i = 0; i < s->n; i++) w->out += !(s->y[i] >= s->lo[1] && s->y[i] <= s->hi[1]);
  w->checks++;
  return 0;
}

static dem_sim *sim_of(const char *packing, const cr_dem_angle_spec *a) {
  dem_state st;
  cr_error err = {0};
  if (dem_packing_read_h5(packing, &st, &err)) {
    CHECK_MSG(0, "%s: %s", packing, err.message);
    return NULL;
  }
  dem_sim *sim = dem_sim_create(&a->sim, &st, &err);
  CHECK_MSG(sim != NULL, "create: %s", err.message);
  if (!sim) dem_state_free(&st);
  return sim;
}

static void check_packing_walls(const char *h5, dem_walls_kind want, double *L_y) {
  dem_walls_kind got = DEM_WALLS_NONE;
  cr_error err = {0};
  CHECK_MSG(dem_packing_read_walls_h5(h5, &got, &err) == 0, "%s", err.message);
  CHECK_INT(got, want);
  dem_state st;
  if (dem_packing_read_h5(h5, &st, &err)) return;
  /* rained between the planes and settled against them: an elastic
  ** overlap (here < 1% R at E = 5 MPa), never a grain cut by a wall */
  size_t outside = 0;
  double worst = 0;
  for (size_t i = 0; i < st.n; i++) {
    double gap = fmin(st.y[i] - st.lo[1], st.hi[1] - st.y[i]) / st.radius[i];
    outside += !(gap > 0.98);
    worst = fmax(worst, 1 - gap);
  }
  CHECK_MSG(outside == 0, "%zu grains of the packing overlap a wall by > 2%% R "
            "(worst %g R)", outside, worst);
  fprintf(stderr, "%s: deepest wall overlap %.3g R\n", dem_walls_kind_name(want), worst);
  CHECK(st.lo[1] == 0);
  *L_y = st.hi[1];
  dem_state_free(&st);
}

static void flat_sweep(const char *tmp) {
  const char *extra = "\"side_walls\": {\"type\": \"flat\", \"friction\": 0.3}";
  json_t *params = fixture_params(extra), *res = NULL;
  char dir[600], h5[700];
  snprintf(dir, sizeof dir, "%s/flat", tmp);
  cr_error err = {0};
  int rc = fixture_run(params, dir, 2, NULL, NULL, NULL, &res, &err);
  CHECK_MSG(rc == 0, "flat sweep: %s", err.message);
  snprintf(h5, sizeof h5, "%s/packing.h5", dir);
  double L_y = 0;
  if (rc == 0) {
    CHECK_INT(json_array_size(json_object_get(res, "angles")), 2);
    check_packing_walls(h5, DEM_WALLS_FLAT, &L_y);
    snprintf(walled_pk, sizeof walled_pk, "%s", h5);
  }
  cr_dem_angle_spec a;
  CHECK(angle_of(params, 1, &a) == 0); /* 35 deg: flowing */
  CHECK(a.sim.side_walls.type == DEM_SIDE_WALLS_FLAT && a.sim.side_walls.friction == 0.3);
  dem_sim *sim = rc == 0 ? sim_of(h5, &a) : NULL;
  if (sim) {
    y_watch w = {0};
    dem_observer obs = {.every = 25, .fn = watch_y, .user = &w};
    CHECK_MSG(dem_sim_run(sim, a.steps, &obs, NULL, &err) == 0, "%s", err.message);
    CHECK(w.checks == a.steps / 25);
    CHECK_MSG(w.out == 0, "%zu grain-samples left [0, L_y]", w.out);
    CHECK(dem_sim_state(sim)->hi[1] == L_y);
    dem_sim_destroy(sim);
  }
  json_decref(res);
  json_decref(params);
}

/* frozen grains' positions by id */
typedef struct frozen_set {
  size_t n;
  long long *id;
  double *xyz;
} frozen_set;

static int cmp_ll(const void *a, const void *b) {
  long long x = *(const long long *)a, y = *(const long long *)b;
  return (x > y) - (x < y);
}

static frozen_set frozen_of(const dem_state *s) {
  frozen_set f = {0};
  f.id = malloc(sizeof *f.id * (s->n + 1));
  for (size_t i = 0; i < s->n; i++)
    if (s->type[i] == DEM_TYPE_FROZEN) f.id[f.n++] = s->id[i];
  qsort(f.id, f.n, sizeof *f.id, cmp_ll);
  f.xyz = malloc(sizeof *f.xyz * (3 * f.n + 1));
  for (size_t i = 0; i < s->n; i++) {
    if (s->type[i] != DEM_TYPE_FROZEN) continue;
    long long *k = bsearch(&s->id[i], f.id, f.n, sizeof *f.id, cmp_ll);
    size_t j = (size_t)(k - f.id);
    f.xyz[3 * j] = s->x[i];
    f.xyz[3 * j + 1] = s->y[i];
    f.xyz[3 * j + 2] = s->z[i];
  }
  return f;
}

/* Every grain's full state, bit for bit, matched by id. */
static void same_state(const dem_state *a, const dem_state *b) {
  CHECK_INT(a->n, b->n);
  if (a->n != b->n) return;
  size_t differ = 0;
  for (size_t i = 0; i < a->n; i++) {
    size_t j = 0;
    while (j < b->n && b->id[j] != a->id[i]) j++;
    if (j == b->n) { differ++; continue; }
    double va[] = {a->x[i], a->y[i], a->z[i], a->vx[i], a->vy[i], a->vz[i],
                   a->wx[i], a->wy[i], a->wz[i], a->fx[i], a->fy[i], a->fz[i]};
    double vb[] = {b->x[j], b->y[j], b->z[j], b->vx[j], b->vy[j], b->vz[j],
                   b->wx[j], b->wy[j], b->wz[j], b->fx[j], b->fy[j], b->fz[j]};
    differ += memcmp(va, vb, sizeof va) != 0;
  }
  CHECK_MSG(differ == 0, "%zu grains differ after the resume", differ);
}

static void rough_sweep(const char *tmp) {
  const char *extra =
      "\"grains\": {\"count\": 400, \"diameter_m\": [0.0026, 0.0042]},"
      " \"box\": {\"L_x_d\": 8, \"L_y_d\": 6}, \"theta_deg\": [35],"
      " \"perturbation_m\": [1e-6], \"run_steps\": 2000, \"average_last_steps\": 1000,"
      " \"side_walls\": {\"type\": \"rough\"}";
  json_t *params = fixture_params(extra), *res = NULL;
  char dir[600], h5[700], ckpt[700];
  snprintf(dir, sizeof dir, "%s/rough", tmp);
  cr_error err = {0};
  int rc = fixture_run(params, dir, 1, NULL, NULL, NULL, &res, &err);
  CHECK_MSG(rc == 0, "rough sweep: %s", err.message);
  snprintf(h5, sizeof h5, "%s/packing.h5", dir);
  snprintf(ckpt, sizeof ckpt, "%s/resume.h5", dir);
  double L_y = 0;
  if (rc) goto out;
  check_packing_walls(h5, DEM_WALLS_ROUGH, &L_y);
  cr_dem_angle_spec a;
  CHECK(angle_of(params, 0, &a) == 0);
  CHECK(a.sim.side_walls.type == DEM_SIDE_WALLS_FLAT && isnan(a.sim.side_walls.friction));
  CHECK(a.sim.perturbation_m == 1e-6);
  /* the wall grains: frozen, above the base, within 1 d_mean of a plane */
  dem_state st;
  dem_packing_summary sum;
  if (dem_packing_read_h5(h5, &st, &err) != 0) {
    CHECK_MSG(0, "%s", err.message);
    goto out;
  }
  if (dem_packing_summarize(&st, &sum, &err) != 0) {
    CHECK_MSG(0, "%s", err.message);
    dem_state_free(&st);
    goto out;
  }
  /* (the preparation's d_mean is of every grain drawn, this one of the
  ** mobile grains: the margins keep grains near either edge out) */
  double d = sum.mobile_d_mean_m;
  size_t wall = 0, left = 0, right = 0;
  for (size_t i = 0; i < st.n; i++) {
    double gap = fmin(st.y[i], L_y - st.y[i]);
    int frozen = st.type[i] == DEM_TYPE_FROZEN;
    if (st.z[i] < 1.3 * d) continue; /* the base */
    CHECK_MSG(gap < 1.1 * d || !frozen, "grain %lld %g d from a wall is frozen",
              st.id[i], gap / d);
    CHECK_MSG(gap > 0.9 * d || frozen, "grain %lld %g d from a wall is mobile",
              st.id[i], gap / d);
    wall += frozen;
    left += frozen && st.y[i] < 0.5 * L_y;
    right += frozen && st.y[i] > 0.5 * L_y;
  }
  CHECK_MSG(left > 10 && right > 10, "wall grains: %zu left, %zu right", left, right);
  fprintf(stderr, "rough walls: %zu wall grains (%zu, %zu) of %zu\n", wall, left, right, st.n);
  frozen_set f0 = frozen_of(&st);
  dem_state_free(&st);
  /* straight through, then half, checkpoint, resume, half */
  dem_sim *sa = sim_of(h5, &a), *sb = sim_of(h5, &a);
  long half = (long)a.steps / 2;
  if (sa && sb) {
    y_watch w = {0};
    dem_observer obs = {.every = 25, .fn = watch_y, .user = &w};
    CHECK_MSG(dem_sim_run(sa, 2 * half, &obs, NULL, &err) == 0, "%s", err.message);
    CHECK_MSG(w.out == 0, "%zu grain-samples left [0, L_y]", w.out);
    frozen_set f1 = frozen_of(dem_sim_state(sa));
    CHECK_INT(f1.n, f0.n);
    CHECK_MSG(f1.n == f0.n && memcmp(f0.id, f1.id, f0.n * sizeof *f0.id) == 0 &&
                  memcmp(f0.xyz, f1.xyz, 3 * f0.n * sizeof *f0.xyz) == 0,
              "frozen grains moved");
    free(f1.id);
    free(f1.xyz);
    CHECK_MSG(dem_sim_run(sb, half, NULL, NULL, &err) == 0, "%s", err.message);
    CHECK_MSG(dem_checkpoint_write(sb, ckpt, NULL, &err) == 0, "%s", err.message);
    dem_sim_destroy(sb);
    sb = dem_checkpoint_read(ckpt, 0, NULL, &err);
    CHECK_MSG(sb != NULL, "resume: %s", err.message);
    if (sb) {
      CHECK(dem_sim_params(sb)->side_walls.type == DEM_SIDE_WALLS_FLAT);
      CHECK_MSG(dem_sim_run(sb, half, NULL, NULL, &err) == 0, "%s", err.message);
      same_state(dem_sim_state(sa), dem_sim_state(sb));
    }
  }
  dem_sim_destroy(sa);
  dem_sim_destroy(sb);
  free(f0.id);
  free(f0.xyz);
out:
  json_decref(res);
  json_decref(params);
}

/* A periodic packing for the mismatch cases: the fixture's preparation. */
static void periodic_packing(const char *tmp) {
  json_t *params = fixture_params("\"theta_deg\": [10], \"run_steps\": 200,"
                                  " \"average_last_steps\": 100, \"samples\": 10,"
                                  " \"prepare\": {\"settle_steps\": 200}");
  json_t *res = NULL;
  char dir[600];
  snprintf(dir, sizeof dir, "%s/periodic", tmp);
  cr_error err = {0};
  int rc = fixture_run(params, dir, 1, NULL, NULL, NULL, &res, &err);
  CHECK_MSG(rc == 0, "periodic sweep: %s", err.message);
  if (rc == 0) {
    snprintf(periodic_pk, sizeof periodic_pk, "%s/packing.h5", dir);
    dem_walls_kind k = DEM_WALLS_FLAT;
    CHECK(dem_packing_read_walls_h5(periodic_pk, &k, &err) == 0 && k == DEM_WALLS_NONE);
  }
  json_decref(res);
  json_decref(params);
}

int main(void) {
  cr_h5_quiet();
  char *tmp = fixture_tmpdir("test_sweep_walls");
  bad_input();
  canonical_form();
  periodic_packing(tmp);
  flat_sweep(tmp);
  packing_mismatch();
  rough_sweep(tmp);
  if (!check_failures) fixture_rmdir(tmp);
  free(tmp);
  return check_report("test_sweep_walls");
}
