/*
** flux_fit: models in log q, starting points and the fits themselves (see
** flux_fit.h).
*/
#include "flux_fit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lm.h"

static const double E = 2.718281828459045235360287;

typedef struct fit_ctx {
  const cr_fit_params *p;
  int law;            /* 0 glassy, 1 nonlinear, 2 linear */
  size_t k_all;       /* parameters of the law */
  double fixed[4];    /* NAN = free */
  int free_index[4];  /* position in theta, or -1 */
  const double *w;    /* 1/sigma of ln q per point */
} fit_ctx;

/* ln q of the glassy law at S > 0; v = S_c, q_sc, A, beta. */
static double ln_glassy(const double *v, cr_creep_form form, double S) {
  double S_c = v[0];
  if (S >= S_c) return log(v[1]) + log1p(v[2] * pow(S - S_c, v[3]));
  double s = S / S_c;
  double creep = form == CR_CREEP_PAPER ? s - 1.0 : log(expm1(s) / (E - 1.0));
  return log(v[1]) + creep;
}

/* ln q of law l with natural parameters v; -1 where undefined. */
static int ln_model(int l, const double *v, cr_creep_form form, double S,
                    double *out) {
  if (l == 0) {
    *out = ln_glassy(v, form, S);
  } else if (l == 1) {
    double s = S / v[1];
    if (!(s < 1.0)) return -1;
    *out = log(v[0]) + log(S) - log1p(-s * s);
  } else {
    *out = log(v[0]) + log(S);
  }
  return isfinite(*out) ? 0 : -1;
}

static void natural(const fit_ctx *c, const double *theta, double *v) {
  for (size_t a = 0; a < c->k_all; a++)
    v[a] = c->free_index[a] >= 0 ? exp(theta[c->free_index[a]]) : c->fixed[a];
}

static int residuals(void *user, const double *theta, double *r) {
  const fit_ctx *c = user;
  double v[4];
  natural(c, theta, v);
  for (size_t a = 0; a < c->k_all; a++)
    if (!(v[a] > 0.0) || !isfinite(v[a])) return -1;
  for (size_t i = 0; i < c->p->n; i++) {
    double m;
    if (ln_model(c->law, v, c->p->creep_form, c->p->S[i], &m) < 0) return -1;
    r[i] = (m - log(c->p->q[i])) * c->w[i];
  }
  return 0;
}

/* The start's natural parameters for a guess of S_c (glassy). */
static void glassy_start(const fit_ctx *c, double S_c, double *v) {
  const cr_fit_params *p = c->p;
  v[0] = S_c;
  double unit[4] = {S_c, 1.0, 1.0, 1.0};
  /* ln q_sc: mean offset of the creep points from the unit-q_sc law. */
  double sum = 0, cnt = 0;
  for (size_t i = 0; i < p->n; i++)
    if (p->S[i] < S_c) {
      sum += log(p->q[i]) - ln_glassy(unit, p->creep_form, p->S[i]);
      cnt++;
    }
  v[1] = !isnan(c->fixed[1]) ? c->fixed[1] : cnt > 0 ? exp(sum / cnt) : p->q[0];
  /* beta, ln A: line through ln(q/q_sc - 1) against ln(S - S_c). */
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  cnt = 0;
  for (size_t i = 0; i < p->n; i++) {
    double d = p->S[i] - S_c, y = p->q[i] / v[1] - 1.0;
    if (d <= 0 || y <= 0) continue;
    double lx = log(d), ly = log(y);
    sx += lx; sy += ly; sxx += lx * lx; sxy += lx * ly; cnt++;
  }
  double beta = !isnan(c->fixed[3]) ? c->fixed[3] : 2.0;
  if (isnan(c->fixed[3]) && cnt >= 2 && cnt * sxx - sx * sx > 1e-12)
    beta = (cnt * sxy - sx * sy) / (cnt * sxx - sx * sx);
  if (!(beta > 0.2)) beta = 0.2;
  if (beta > 10) beta = 10;
  v[3] = beta;
  v[2] = !isnan(c->fixed[2]) ? c->fixed[2]
         : cnt > 0           ? exp((sy - beta * sx) / cnt)
                             : 100.0;
  for (int a = 0; a < 4; a++)
    if (!isnan(c->fixed[a])) v[a] = c->fixed[a];
}

static void nonlinear_start(const fit_ctx *c, double S_c, double *v) {
  const cr_fit_params *p = c->p;
  v[1] = !isnan(c->fixed[1]) ? c->fixed[1] : S_c;
  double sum = 0;
  for (size_t i = 0; i < p->n; i++) {
    double s = p->S[i] / v[1];
    sum += log(p->q[i]) - log(p->S[i]) + log1p(-(s < 1 ? s * s : 0.999));
  }
  v[0] = !isnan(c->fixed[0]) ? c->fixed[0] : exp(sum / (double)p->n);
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Candidate S_c values for the starts. */
static size_t sc_candidates(const fit_ctx *c, double *out, size_t max) {
  const cr_fit_params *p = c->p;
  int sc = c->law == 0 ? 0 : 1;
  if (!isnan(c->fixed[sc]) || c->law == 2) {
    out[0] = c->law == 2 ? 0 : c->fixed[sc];
    return 1;
  }
  double *s = malloc(p->n * sizeof *s);
  if (!s) return 0;
  memcpy(s, p->S, p->n * sizeof *s);
  qsort(s, p->n, sizeof *s, cmp_double);
  size_t k = 0;
  if (c->law == 0) {
    for (size_t j = 0; j < max; j++) {
      double f = 0.1 + 0.8 * (double)j / (double)(max - 1);
      double pos = f * (double)(p->n - 1);
      size_t i = (size_t)pos;
      double w = pos - (double)i;
      out[k++] = i + 1 < p->n ? s[i] + w * (s[i + 1] - s[i]) : s[i];
    }
  } else {
    static const double m[] = {1.001, 1.01, 1.05, 1.2, 1.5, 2.0, 4.0};
    for (size_t j = 0; j < sizeof m / sizeof *m && k < max; j++)
      out[k++] = s[p->n - 1] * m[j];
  }
  free(s);
  return k;
}

static void setup(fit_ctx *c, const cr_fit_params *p, int l, const double *w) {
  memset(c, 0, sizeof *c);
  c->p = p;
  c->law = l;
  c->w = w;
  c->k_all = l == 0 ? 4 : l == 1 ? 2 : 1;
  for (size_t a = 0; a < 4; a++) c->fixed[a] = NAN;
  const double *fx = l == 0 ? p->glassy_fixed : l == 1 ? p->nonlinear_fixed : NULL;
  int k = 0;
  for (size_t a = 0; a < c->k_all; a++) {
    if (fx) c->fixed[a] = fx[a];
    c->free_index[a] = isnan(c->fixed[a]) ? k++ : -1;
  }
}

static void law_from(int l, const double *v, cr_creep_form form,
                     cr_flux_law *law) {
  memset(law, 0, sizeof *law);
  if (l == 0) {
    law->type = CR_LAW_GLASSY;
    law->S_c = v[0]; law->q_sc = v[1]; law->A = v[2]; law->beta = v[3];
    law->creep_form = form;
  } else if (l == 1) {
    law->type = CR_LAW_NONLINEAR;
    law->K = v[0]; law->S_c = v[1];
  } else {
    law->type = CR_LAW_LINEAR;
    law->D = v[0];
  }
}

/* Carries the log-parameter covariance to the natural parameters. */
static void report(const fit_ctx *c, const double *theta, const cr_lm_out *lm,
                   size_t k, cr_fit_result *out) {
  const cr_fit_params *p = c->p;
  static const char *const names[3][4] = {{"S_c", "q_sc", "A", "beta"},
                                          {"K", "S_c"}, {"D"}};
  double v[4];
  natural(c, theta, v);
  out->n_params = c->k_all;
  out->chi2 = lm->chi2;
  out->dof = (long)p->n - (long)k;
  out->iterations = lm->iterations;
  out->converged = lm->converged;
  out->identifiable = lm->identifiable;
  double scale = p->from_errors ? 1.0 : lm->chi2 / (double)out->dof;
  for (size_t a = 0; a < c->k_all; a++) {
    out->names[a] = names[c->law][a];
    out->value[a] = v[a];
    out->fixed[a] = c->free_index[a] < 0;
    for (size_t b = 0; b < c->k_all; b++) {
      int ia = c->free_index[a], ib = c->free_index[b];
      out->cov[a * c->k_all + b] =
          ia >= 0 && ib >= 0 && lm->identifiable
              ? v[a] * v[b] * scale * lm->cov[ia * k + ib]
              : (ia >= 0 && ib >= 0 ? NAN : 0.0);
    }
    out->sigma[a] = out->fixed[a] ? NAN : sqrt(out->cov[a * c->k_all + a]);
    out->lo[a] = out->hi[a] = out->fixed[a] ? v[a] : NAN;
  }
  /* Profile-likelihood intervals, in log parameters, then mapped. */
  double delta = p->from_errors ? 1.0 : lm->chi2 / (double)out->dof;
  for (size_t a = 0; a < c->k_all && !p->skip_profile; a++) {
    int ia = c->free_index[a];
    if (ia < 0) continue;
    double step0 = lm->identifiable ? sqrt(scale * lm->cov[ia * k + ia]) : 0.1;
    double tlo, thi;
    if (cr_lm_profile(residuals, (void *)c, p->n, k, theta, lm->chi2, (size_t)ia,
                      delta, step0, &tlo, &thi) == 0) {
      out->lo[a] = v[a] * exp(tlo);
      out->hi[a] = v[a] * exp(thi);
    }
  }
  double ss = 0;
  for (size_t i = 0; i < p->n; i++) {
    double m = 0;
    ln_model(c->law, v, p->creep_form, p->S[i], &m);
    ss += (m - log(p->q[i])) * (m - log(p->q[i]));
  }
  out->rms_log_residual = sqrt(ss / (double)p->n);
  law_from(c->law, v, p->creep_form, &out->law);
  out->ok = 1;
  snprintf(out->message, sizeof out->message, "%s",
           !lm->identifiable ? "fit found, but the data do not constrain every "
                               "free parameter (singular J^T J): no uncertainties"
           : !lm->converged ? "iteration limit reached before convergence"
                            : "converged");
}

static void run_starts(fit_ctx *c, cr_fit_result *out) {
  const cr_fit_params *p = c->p;
  size_t k = (size_t)cr_fit_free_count(p, c->law);
  double cand[16], best_theta[4] = {0}, best = INFINITY;
  cr_lm_out best_lm = {0};
  size_t nc = sc_candidates(c, cand, c->law == 0 ? 12 : 7);
  for (size_t j = 0; j < nc; j++) {
    double v[4] = {1, 1, 1, 1}, theta[4];
    if (c->law == 0) glassy_start(c, cand[j], v);
    else if (c->law == 1) nonlinear_start(c, cand[j], v);
    else {
      double sum = 0;
      for (size_t i = 0; i < p->n; i++) sum += log(p->q[i] / p->S[i]);
      v[0] = exp(sum / (double)p->n);
    }
    for (size_t a = 0; a < c->k_all; a++)
      if (c->free_index[a] >= 0) theta[c->free_index[a]] = log(v[a]);
    cr_lm_out lm;
    if (cr_lm_fit(residuals, c, p->n, k, theta, &lm) < 0) continue;
    if (lm.chi2 < best) {
      best = lm.chi2;
      best_lm = lm;
      memcpy(best_theta, theta, sizeof theta);
    }
  }
  if (!isfinite(best)) {
    snprintf(out->message, sizeof out->message,
             "no start gave a finite misfit (for the nonlinear law every S "
             "must stay below S_c)");
    return;
  }
  report(c, best_theta, &best_lm, k, out);
}

void cr_fit_law(const cr_fit_params *p, int l, cr_fit_result *out) {
  memset(out, 0, sizeof *out);
  out->attempted = 1;
  double *w = malloc(p->n * sizeof *w);
  if (!w) {
    snprintf(out->message, sizeof out->message, "out of memory");
    return;
  }
  for (size_t i = 0; i < p->n; i++)
    w[i] = p->q_err ? p->q[i] / p->q_err[i] : 1.0;
  fit_ctx c;
  setup(&c, p, l, w);
  run_starts(&c, out);
  free(w);
}
