/*
** test_flux_fit: the fits recover known laws from synthetic noisy data, and
** their error bars are honest.
**
** Data: n gradients uniform in [0.1, 0.9], q from the law times lognormal
** noise of known sigma (a seeded generator), 30 seeds per case.  Honest
** error bars: over the seeds about 68% of the true values lie within the
** reported 1-sigma bars (we accept 55-82%), and no true value lies more
** than 3 sigma away by the likelihood ratio (the fit refitted with that
** parameter held at its true value), for errors given ("from_errors") and
** taken from the scatter ("from_residuals"), for the linearized sigma and
** the profile-likelihood interval.  The glassy cases are the two set-ups
** docs/landscape.md calls honest: all four parameters free with data up to
** 2.4 S_c, and beta fixed with data up to 1.8 S_c.  Fixed parameters (a
** Table S1 preset) stay fixed.
*/
#include "flux_fit.h"
#include "h5util.h"
#include "null_reasons.h"
#include "test_common.h"

/* xorshift64* and Box-Muller: reproducible on every platform. */
static unsigned long long rng_state;
static double uniform01(void) {
  rng_state ^= rng_state >> 12;
  rng_state ^= rng_state << 25;
  rng_state ^= rng_state >> 27;
  return ((rng_state * 2685821657736338717ULL) >> 11) * (1.0 / 9007199254740992.0);
}
static double normal01(void) {
  double u = uniform01(), v = uniform01();
  return sqrt(-2.0 * log(u > 0 ? u : 1e-300)) * cos(2 * M_PI * v);
}

typedef struct truth {
  cr_flux_law law;
  double value[4];
  int n_params;
} truth;

static void synth(cr_fit_params *p, const truth *tr, unsigned long long seed,
                  size_t n, double sigma, int give_errors, double S_lo,
                  double S_hi) {
  rng_state = seed * 0x9E3779B97F4A7C15ULL + 1;
  memset(p, 0, sizeof *p);
  p->n = n;
  p->S = malloc(n * sizeof(double));
  p->q = malloc(n * sizeof(double));
  p->q_err = give_errors ? malloc(n * sizeof(double)) : NULL;
  for (size_t i = 0; i < n; i++) {
    p->S[i] = S_lo + (S_hi - S_lo) * uniform01();
    p->q[i] = cr_flux_q(&tr->law, p->S[i]) * exp(sigma * normal01());
    if (p->q_err) p->q_err[i] = sigma * p->q[i];
  }
  for (int a = 0; a < 4; a++) p->glassy_fixed[a] = NAN;
  p->nonlinear_fixed[0] = p->nonlinear_fixed[1] = NAN;
  p->from_errors = give_errors;
  p->creep_form = CR_CREEP_ZERO_AT_FLAT;
  p->curve_points = 10;
}

typedef struct tally {
  int lin1, prof1, total, worst_seed;
  double worst_lr;
} tally;

/* chi2 of the best fit with parameter a held at v, minus the best chi2,
** over the scale of one sigma: the likelihood-ratio "sigmas squared". */
static double lr_at(const cr_fit_params *p0, int law, int a, double v,
                    double chi2_best, double delta) {
  cr_fit_params p = *p0;
  p.skip_profile = 1;
  if (law == 0) p.glassy_fixed[a] = v;
  else p.nonlinear_fixed[a] = v;
  cr_fit_result g;
  cr_fit_law(&p, law, &g);
  return (g.chi2 - chi2_best) / delta;
}

/* Fits many seeds of synthetic data and tallies how often the truth lies
** within the reported 1-sigma bars (linearized and profile) and the
** largest likelihood-ratio distance of the truth. */
static tally run_seeds(const truth *tr, int law, int give_errors, int seeds,
                       double S_lo, double S_hi, int fix_beta) {
  tally t = {0, 0, 0, 0, 0};
  for (int s = 1; s <= seeds; s++) {
    cr_fit_params p;
    synth(&p, tr, (unsigned long long)s, 80, 0.15, give_errors, S_lo, S_hi);
    p.want[law] = 1;
    if (fix_beta) p.glassy_fixed[3] = tr->value[3];
    cr_fit_result f;
    cr_fit_law(&p, law, &f);
    CHECK_MSG(f.ok && f.converged && f.identifiable, "seed %d: %s", s, f.message);
    double delta = give_errors ? 1.0 : f.chi2 / (double)f.dof;
    for (int a = 0; a < tr->n_params && f.ok; a++) {
      if (f.fixed[a]) continue;
      double v = tr->value[a];
      t.lin1 += fabs(f.value[a] - v) < f.sigma[a];
      t.prof1 += v >= f.lo[a] && v <= f.hi[a];
      t.total++;
      double lr = lr_at(&p, law, a, v, f.chi2, delta);
      if (lr > t.worst_lr) { t.worst_lr = lr; t.worst_seed = s; }
    }
    cr_fit_params_free(&p);
  }
  return t;
}

static void report(const char *name, tally t, int check_linear) {
  double lin = (double)t.lin1 / t.total, prof = (double)t.prof1 / t.total;
  printf("%-40s 1-sigma coverage: linearized %.2f, profile %.2f; worst truth at "
         "%.1f sigma (seed %d)\n", name, lin, prof, sqrt(t.worst_lr), t.worst_seed);
  CHECK_MSG(prof > 0.55 && prof < 0.82, "%s: profile coverage %g, want ~0.68", name,
            prof);
  if (check_linear)
    CHECK_MSG(lin > 0.55 && lin < 0.82, "%s: linearized coverage %g, want ~0.68", name,
              lin);
  CHECK_MSG(t.worst_lr < 9.0, "%s: truth %.1f sigma from the fit (seed %d)", name,
            sqrt(t.worst_lr), t.worst_seed);
}

/* fit.MAP.NAME as a string, "" when absent. */
static const char *reason_of(const json_t *fit, const char *map, const char *name) {
  const char *s = json_string_value(json_object_get(json_object_get(fit, map), name));
  return s ? s : "";
}

/* Attribute NAME_reason of fit/LAW/sigma in the run's file, "" if absent. */
static void h5_sigma_reason(const char *law, const char *name, char *out, size_t n) {
  char path[256], attr[64];
  snprintf(path, sizeof path, "%s/run.h5", t_scratch());
  snprintf(attr, sizeof attr, "%s_reason", name);
  out[0] = '\0';
  hid_t f = cr_h5_open_read(path);
  if (f < 0) return;
  char ds[64];
  snprintf(ds, sizeof ds, "fit/%s/sigma", law);
  hid_t d = H5Dopen2(f, ds, H5P_DEFAULT);
  if (d >= 0) {
    if (cr_h5_read_attr_string(d, attr, out, n) != 0) out[0] = '\0';
    H5Dclose(d);
  }
  H5Fclose(f);
}

/* Every S the same: the nonlinear law's K and S_c trade off exactly, so
** the data cannot constrain them; each null sigma says so, in the JSON and
** beside the NaNs of the HDF5 file, and no glassy fit means no collapse. */
static void check_unidentifiable(void) {
  cr_error err;
  json_t *r = t_run(&cr_kind_flux_fit,
                    "{\"S\": [0.3, 0.3, 0.3, 0.3, 0.3, 0.3],"
                    " \"q\": [0.001, 0.0011, 0.0009, 0.00105, 0.00095, 0.001],"
                    " \"laws\": [\"nonlinear\"]}", NULL, &err);
  CHECK_MSG(r, "fit failed: %s", err.message);
  if (!r) return;
  const json_t *nl = json_object_get(json_object_get(r, "fits"), "nonlinear");
  CHECK(json_is_false(json_object_get(nl, "identifiable")));
  CHECK(json_is_null(json_object_get(json_object_get(nl, "sigma"), "K")));
  CHECK_HAS(reason_of(nl, "sigma_reason", "K"), "not identifiable");
  CHECK_HAS(reason_of(nl, "sigma_reason", "S_c"), "not identifiable");
  CHECK(json_object_size(json_object_get(nl, "interval_1sigma_reason")) == 0);
  CHECK(json_is_null(json_object_get(nl, "max_abs_correlation")));
  CHECK_HAS(json_string_value(json_object_get(nl, "max_abs_correlation_reason")), "singular");
  CHECK(json_is_null(json_object_get(r, "collapse")));
  CHECK_HAS(json_string_value(json_object_get(r, "collapse_reason")), "params.laws");
  char why[512], missing[1024] = "";
  CHECK_MSG(null_reasons_missing(r, "", NULL, missing, sizeof missing) == 0,
            "nulls without a reason: %s", missing);
  h5_sigma_reason("nonlinear", "S_c", why, sizeof why);
  CHECK_STR(why, reason_of(nl, "sigma_reason", "S_c"));
  json_decref(r);
}

static void check_fixed_preset(void) {
  cr_error err;
  truth tr = {.law = {.type = CR_LAW_GLASSY, .S_c = 0.513, .q_sc = 1.11e-4, .A = 9010,
                      .beta = 1.5, .creep_form = CR_CREEP_ZERO_AT_FLAT}};
  cr_fit_params p;
  synth(&p, &tr, 99, 40, 0.1, 0, 0.1, 0.9);
  json_t *S = json_array(), *q = json_array();
  for (size_t i = 0; i < p.n; i++) {
    json_array_append_new(S, json_real(p.S[i]));
    json_array_append_new(q, json_real(p.q[i]));
  }
  json_t *params = json_pack("{s:o, s:o}", "S", S, "q", q);
  char *text = json_dumps(params, 0);
  json_t *r = t_run(&cr_kind_flux_fit, text, "table-s1-gabet2003", &err);
  CHECK_MSG(r, "preset fit failed: %s", err.message);
  const json_t *g = json_object_get(json_object_get(r, "fits"), "glassy");
  const json_t *v = json_object_get(g, "params"), *sg = json_object_get(g, "sigma");
  CHECK_MSG(t_num(v, "S_c") == 0.513 && t_num(v, "q_sc") == 1.11e-4,
            "Table S1 values must stay fixed");
  CHECK_MSG(json_is_null(json_object_get(sg, "S_c")), "a fixed parameter has no sigma");
  CHECK_HAS(reason_of(g, "sigma_reason", "S_c"), "held fixed");
  CHECK_HAS(reason_of(g, "interval_1sigma_reason", "q_sc"), "held fixed");
  CHECK(json_object_get(json_object_get(g, "sigma_reason"), "beta") == NULL);
  CHECK_MSG(fabs(t_num(v, "beta") - 1.5) < 3 * t_num(sg, "beta"), "beta %g +- %g",
            t_num(v, "beta"), t_num(sg, "beta"));
  const json_t *coll = json_object_get(r, "collapse");
  size_t n;
  double *xs = t_array(coll, "S_over_S_c", &n);
  CHECK_MSG(n == p.n && fabs(xs[0] - p.S[0] / 0.513) < 1e-15, "collapse uses S_c");
  free(xs);
  free(text);
  json_decref(params);
  json_decref(r);
  cr_fit_params_free(&p);
}

int main(void) {
  truth glassy = {.law = {.type = CR_LAW_GLASSY, .S_c = 0.5, .q_sc = 2e-3, .A = 222,
                          .beta = 2.5, .creep_form = CR_CREEP_ZERO_AT_FLAT},
                  .value = {0.5, 2e-3, 222, 2.5}, .n_params = 4};
  truth nonlinear = {.law = {.type = CR_LAW_NONLINEAR, .K = 3e-3, .S_c = 1.0},
                     .value = {3e-3, 1.0}, .n_params = 2};
  /* All four glassy parameters free: honest once the data reach far into
  ** the flow branch (up to S = 1.2 here; see flux_fit.h). */
  report("glassy, 4 free, errors given",
         run_seeds(&glassy, 0, 1, 30, 0.1, 1.2, 0), 1);
  report("glassy, 4 free, errors from scatter",
         run_seeds(&glassy, 0, 0, 30, 0.1, 1.2, 0), 1);
  /* beta fixed, as the paper does: both kinds of bars are honest. */
  report("glassy, beta fixed, errors given",
         run_seeds(&glassy, 0, 1, 30, 0.1, 0.9, 1), 1);
  report("nonlinear, errors given", run_seeds(&nonlinear, 1, 1, 30, 0.05, 0.8, 0), 1);
  report("nonlinear, errors from scatter",
         run_seeds(&nonlinear, 1, 0, 30, 0.05, 0.8, 0), 1);
  check_fixed_preset();
  check_unidentifiable();
  return check_report("test_flux_fit");
}
