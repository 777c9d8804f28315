/*
** test_sweep_lammps: the same small sweep with both engines, from the same
** packing: the profiles agree within their error bars.
**
** The native run prepares the packing; the LAMMPS run (mpirun -np 2) names
** the kept packing by id, so both start from identical grains with the same
** contact law (tsuji damping, the only one LAMMPS 29 Sep 2021 has), time
** step, skin and schedule.  For every bin where both define a value, the
** difference of u_x, sigma_zz, mu and the packing fraction must lie within
** 3 combined standard errors (block jackknife), plus a floor of 0.1% of
** the profile's scale, because in a short window a static layer can show
** errors near zero (the packing fraction's are ~1e-7) while the engines
** differ by roundoff-born chaos.
** Both results must have the same shape (the backends store identically).
*/
#include <math.h>

#include "check.h"
#include "sweep_fixture.h"
#include "sweep_limits.h"
#include "sweep_run.h"

static char kept[600];
static int resolver(void *user, const char *id, char *path, size_t n, cr_error *err) {
  (void)user;
  (void)err;
  if (strcmp(id, "native-packing") != 0) return -1;
  snprintf(path, n, "%s", kept);
  return 0;
}

static const json_t *field(const json_t *res, size_t angle, const char *name) {
  return json_object_get(
      json_object_get(json_array_get(json_object_get(res, "angles"), angle), "profile"),
      name);
}

static double at(const json_t *arr, size_t k) {
  const json_t *v = json_array_get(arr, k);
  return json_is_number(v) ? json_number_value(v) : NAN;
}

static void compare(const json_t *a, const json_t *b, size_t angle, const char *name) {
  char ename[96];
  snprintf(ename, sizeof ename, "%s_err", name);
  const json_t *va = field(a, angle, name), *vb = field(b, angle, name);
  const json_t *ea = field(a, angle, ename), *eb = field(b, angle, ename);
  size_t n = json_array_size(va);
  CHECK_MSG(n > 0 && n == json_array_size(vb), "%s: %zu vs %zu bins", name, n,
            json_array_size(vb));
  double scale = 0;
  for (size_t k = 0; k < n; k++)
    if (isfinite(at(va, k)) && fabs(at(va, k)) > scale) scale = fabs(at(va, k));
  size_t compared = 0;
  for (size_t k = 0; k < n; k++) {
    double x = at(va, k), y = at(vb, k), sx = at(ea, k), sy = at(eb, k);
    if (!isfinite(x) || !isfinite(y)) continue;
    if (!isfinite(sx)) sx = 0;
    if (!isfinite(sy)) sy = 0;
    double tol = 3 * sqrt(sx * sx + sy * sy) + 0.001 * scale;
    if (getenv("SWEEP_TEST_VERBOSE"))
      fprintf(stderr, "angle %zu %s bin %zu: native %.5g +- %.2g, lammps %.5g +- %.2g\n",
              angle, name, k, x, sx, y, sy);
    CHECK_MSG(fabs(x - y) <= tol, "angle %zu %s bin %zu: native %.6g +- %.2g, lammps "
              "%.6g +- %.2g", angle, name, k, x, sx, y, sy);
    compared++;
  }
  CHECK_MSG(compared >= 3, "angle %zu %s: only %zu bins compared", angle, name, compared);
}

/* The deck of angle 0's last segment has the walls the spec asks for. */
static void check_deck(const char *dir, int walls) {
  char path[700], text[8192];
  snprintf(path, sizeof path, "%s/checkpoint/angle-000/lammps/in.segment", dir);
  FILE *f = fopen(path, "r");
  CHECK_MSG(f != NULL, "no deck %s", path);
  if (!f) return;
  size_t n = fread(text, 1, sizeof text - 1, f);
  fclose(f);
  text[n] = 0;
  if (walls) {
    CHECK_HAS(text, "boundary        p f fm\n");
    CHECK_HAS(text, " mindlin NULL 1 0.29999999999999999 yplane 0 ");
  } else {
    CHECK_HAS(text, "boundary        p p fm\n");
    CHECK(strstr(text, "yplane") == NULL);
  }
}

/* argv[1] "walls": both engines between flat side walls (friction 0.3, not
** the grains' 0.5, so that a wrong wall friction would show). */
int main(int argc, char **argv) {
  cr_h5_quiet();
  int walls = argc > 1 && strcmp(argv[1], "walls") == 0;
  const char *side = walls ? ", \"side_walls\": {\"type\": \"flat\", \"friction\": 0.3}" : "";
  char *tmp = fixture_tmpdir(walls ? "test_sweep_lammps_walls" : "test_sweep_lammps");
  cr_sweep_limits lim;
  cr_sweep_limits_default(&lim);
  lim.max_mpi_ranks = 2;
  fixture_limits = &lim;
  json_t *params = fixture_params(walls ? side + 2 : NULL);
  char d_native[512], d_lammps[512];
  snprintf(d_native, sizeof d_native, "%s/native", tmp);
  snprintf(d_lammps, sizeof d_lammps, "%s/lammps", tmp);
  json_t *rn, *rl = NULL;
  cr_error err;
  int rc = fixture_run(params, d_native, 2, NULL, NULL, NULL, &rn, &err);
  CHECK_MSG(rc == 0, "native: %s", err.message);
  if (rc == 0) {
    snprintf(kept, sizeof kept, "%s/packing.h5", d_native);
    static const cr_kind_host host = {resolver, NULL};
    fixture_host = &host;
    char extra[512];
    snprintf(extra, sizeof extra, "\"engine\": \"lammps\", \"mpi_ranks\": 2,"
             " \"packing\": {\"id\": \"native-packing\"}%s", side);
    json_t *lp = fixture_params(extra);
    cr_sweep_test_hooks keep = {.keep_work = 1}; /* for check_deck */
    cr_sweep_set_test_hooks(&keep);
    json_object_del(lp, "grains");
    json_object_del(lp, "box");
    json_object_del(lp, "prepare");
    rc = fixture_run(lp, d_lammps, 2, NULL, NULL, NULL, &rl, &err);
    cr_sweep_set_test_hooks(NULL);
    CHECK_MSG(rc == 0, "lammps: %s", err.message);
    json_decref(lp);
  }
  if (rc == 0) {
    check_deck(d_lammps, walls);
    CHECK_STR(json_string_value(json_object_get(rl, "engine")), "lammps");
    for (size_t i = 0; i < 2; i++) {
      const char *names[] = {"u_x_m_s", "sigma_zz_Pa", "mu", "packing_fraction"};
      for (int q = 0; q < 4; q++) compare(rn, rl, i, names[q]);
    }
    /* Stored identically: the same keys in every angle entry. */
    json_t *a = json_array_get(json_object_get(rn, "angles"), 0);
    json_t *b = json_array_get(json_object_get(rl, "angles"), 0);
    const char *key;
    json_t *v;
    json_object_foreach(a, key, v) CHECK_MSG(json_object_get(b, key) != NULL, "lammps lacks %s", key);
    json_object_foreach(b, key, v) CHECK_MSG(json_object_get(a, key) != NULL, "native lacks %s", key);
    fprintf(stderr, "wall: native %.2f s, lammps %.2f s\n",
            json_number_value(json_object_get(rn, "wall_s")),
            json_number_value(json_object_get(rl, "wall_s")));
  }
  json_decref(rn);
  json_decref(rl);
  json_decref(params);
  fixture_host = NULL;
  fixture_limits = NULL;
  if (!check_failures) fixture_rmdir(tmp);
  free(tmp);
  return check_report("test_sweep_lammps");
}
