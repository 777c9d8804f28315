/*
** test_steady_state: long implicit runs of every law reach the exact steady
** state, S = q^-1((rho_r/rho_s) U x), at every face to 1e-4 relative (we
** see ~1e-12), on two grids; the explicit scheme too on a short hillslope;
** the paper creep form reports that no exact steady state exists; every run
** closes its mass balance to 1e-9; every null of every result has its
** reason beside it (issue 18).
*/
#include "h5util.h"
#include "null_reasons.h"
#include "test_common.h"

/* String attribute NAME of GROUP in the last run's file; "" when absent. */
static void h5_reason(const char *group, const char *name, char *out, size_t n) {
  char path[256];
  snprintf(path, sizeof path, "%s/run.h5", t_scratch());
  out[0] = '\0';
  hid_t f = cr_h5_open_read(path);
  hid_t g = f >= 0 ? H5Gopen2(f, group, H5P_DEFAULT) : -1;
  if (g >= 0 && cr_h5_read_attr_string(g, name, out, n) != 0) out[0] = '\0';
  if (g >= 0) H5Gclose(g);
  if (f >= 0) H5Fclose(f);
}

/* Every null has its reason; an undefined x_c has it in the HDF5 file too. */
static void check_reasons(const char *name, const json_t *r) {
  char missing[1024] = "", why[512];
  CHECK_MSG(null_reasons_missing(r, "", NULL, missing, sizeof missing) == 0,
            "%s: nulls without a reason: %s", name, missing);
  if (json_is_null(json_object_get(r, "x_c_m"))) {
    h5_reason("/", "x_c_m_reason", why, sizeof why);
    CHECK_STR(why, json_string_value(json_object_get(r, "x_c_m_reason")));
  }
  const json_t *ex = json_object_get(r, "steady_state_exact");
  if (json_is_null(json_object_get(ex, "x_c_m"))) {
    h5_reason("steady_state_exact", "x_c_m_reason", why, sizeof why);
    CHECK_STR(why, json_string_value(json_object_get(ex, "x_c_m_reason")));
  }
}

/* Runs params and compares final face gradients with the exact ones. */
static void steady_case(const char *name, const char *params) {
  cr_error err;
  json_t *r = t_run(&cr_kind_landscape, params, NULL, &err);
  CHECK_MSG(r, "%s: run failed: %s", name, err.message);
  if (!r) return;
  check_reasons(name, r);
  const json_t *fin = json_object_get(r, "final");
  const json_t *ex = json_object_get(r, "steady_state_exact");
  CHECK_MSG(json_is_object(ex), "%s: no exact steady state", name);
  if (json_is_object(ex)) {
    size_t n, m;
    double *S = t_array(fin, "S", &n), *S_ex = t_array(ex, "S", &m);
    CHECK_MSG(n == m && n > 3, "%s: face counts %zu %zu", name, n, m);
    double worst = 0.0;
    for (size_t j = 1; j < n && n == m; j++) {
      double rel = fabs(S[j] - S_ex[j]) / fabs(S_ex[j]);
      if (rel > worst) worst = rel;
    }
    CHECK_MSG(worst < 1e-4, "%s: max relative face-gradient error %g", name, worst);
    printf("%-34s faces %4zu  max rel S error %.2e  steps %4lld  mass %.1e\n",
           name, n, worst, (long long)json_integer_value(json_object_get(r, "steps")),
           t_num(r, "mass_balance_error"));
    free(S);
    free(S_ex);
  }
  CHECK_MSG(json_is_true(json_object_get(r, "steady")), "%s: not steady", name);
  CHECK_MSG(fabs(t_num(r, "mass_balance_error")) < 1e-9, "%s: mass balance %g", name,
            t_num(r, "mass_balance_error"));
  json_decref(r);
}

int main(void) {
  const char *laws[] = {
      "{\"type\": \"linear\", \"D\": 0.005}",
      "{\"type\": \"nonlinear\", \"K\": 0.003, \"S_c\": 1.25}",
      "{\"type\": \"nonlinear\", \"K\": 0.0005, \"S_c\": 0.6}",
      "{\"type\": \"glassy\", \"S_c\": 0.5, \"q_sc\": 0.002, \"A\": 222, \"beta\": 2.5}",
      "{\"type\": \"glassy\", \"S_c\": 0.513, \"q_sc\": 1.11e-4, \"A\": 9010, \"beta\": 1.5}",
      "{\"type\": \"glassy\", \"S_c\": 0.5, \"q_sc\": 0.002, \"A\": 50, \"beta\": 0.7}",
  };
  const int cells[] = {40, 17};
  for (size_t l = 0; l < sizeof laws / sizeof *laws; l++)
    for (int g = 0; g < 2; g++) {
      char params[1024], name[64];
      snprintf(params, sizeof params,
               "{\"length_m\": 40, \"cells\": %d, \"density_ratio\": 2,"
               " \"schedule\": [{\"duration_yr\": 2e7, \"uplift_m_per_yr\": 7.5e-5}],"
               " \"flux_law\": %s}",
               cells[g], laws[l]);
      snprintf(name, sizeof name, "law %zu, %d cells", l, cells[g]);
      steady_case(name, params);
    }
  /* The explicit scheme on a short, fast hillslope reaches it too. */
  steady_case("explicit nonlinear, 10 cells",
              "{\"length_m\": 10, \"cells\": 10, \"scheme\": \"explicit\","
              " \"schedule\": [{\"duration_yr\": 2e5, \"uplift_m_per_yr\": 1e-4}],"
              " \"flux_law\": {\"type\": \"nonlinear\", \"K\": 0.01, \"S_c\": 1.0}}");
  /* stop_at_steady ends the run early, still at the steady state. */
  cr_error err;
  json_t *r = t_run(&cr_kind_landscape,
                    "{\"stop_at_steady\": true, \"steady_tol\": 1e-9}", "ocr-fig5", &err);
  CHECK_MSG(r && json_is_true(json_object_get(r, "stopped_early")) &&
                t_num(json_object_get(r, "final"), "t_yr") < 2e7 &&
                t_num(json_object_get(r, "final_vs_exact"), "max_rel_S_error") < 1e-4,
            "stop_at_steady: %s", r ? "wrong result" : err.message);
  json_decref(r);

  /* Paper creep form: no inverse near the divide, so null with a reason. */
  r = t_run(&cr_kind_landscape,
            "{\"flux_law\": {\"type\": \"glassy\", \"creep_form\": \"paper\"}}",
            "ocr-fig5", &err);
  CHECK_MSG(r && json_is_null(json_object_get(r, "steady_state_exact")) &&
                strstr(json_string_value(json_object_get(r, "steady_state_exact_reason")),
                       "no inverse"),
            "paper form must report no exact steady state");
  CHECK_MSG(r && fabs(t_num(r, "mass_balance_error")) < 1e-9, "paper mass balance");
  if (r) check_reasons("paper creep form", r);
  json_decref(r);
  return check_report("test_steady_state");
}
