/*
** lm: Levenberg-Marquardt with numerical Jacobian (see lm.h).
*/
#include "lm.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define LM_MAX_IT 300

typedef struct work {
  cr_resid_fn f;
  void *user;
  size_t m, k;
  double *r, *r_try, *J, *rp, *rm;
} work;

static double sumsq(const double *r, size_t m) {
  double s = 0.0;
  for (size_t i = 0; i < m; i++) s += r[i] * r[i];
  return s;
}

static double chi2_at(work *w, const double *theta, double *r) {
  if (w->f(w->user, theta, r) < 0) return INFINITY;
  double s = sumsq(r, w->m);
  return isfinite(s) ? s : INFINITY;
}

/* Central differences; one-sided where a side is refused.  -1 if both are. */
static int jacobian(work *w, const double *theta) {
  double t[CR_LM_MAX];
  for (size_t a = 0; a < w->k; a++) {
    memcpy(t, theta, w->k * sizeof *t);
    double h = 1e-6 * (fabs(theta[a]) > 1.0 ? fabs(theta[a]) : 1.0);
    t[a] = theta[a] + h;
    int ok_p = isfinite(chi2_at(w, t, w->rp));
    t[a] = theta[a] - h;
    int ok_m = isfinite(chi2_at(w, t, w->rm));
    for (size_t i = 0; i < w->m; i++) {
      double d;
      if (ok_p && ok_m) d = (w->rp[i] - w->rm[i]) / (2 * h);
      else if (ok_p) d = (w->rp[i] - w->r[i]) / h;
      else if (ok_m) d = (w->r[i] - w->rm[i]) / h;
      else return -1;
      w->J[i * w->k + a] = d;
    }
  }
  return 0;
}

/* Cholesky solve of the k x k SPD system A x = b in place; -1 if not SPD. */
static int cholesky_solve(size_t k, const double *A, double *b) {
  double L[CR_LM_MAX * CR_LM_MAX] = {0};
  for (size_t i = 0; i < k; i++)
    for (size_t j = 0; j <= i; j++) {
      double s = A[i * k + j];
      for (size_t p = 0; p < j; p++) s -= L[i * k + p] * L[j * k + p];
      if (i == j) {
        if (!(s > 1e-14 * fabs(A[i * k + i])) || !(s > 0.0)) return -1;
        L[i * k + i] = sqrt(s);
      } else {
        L[i * k + j] = s / L[j * k + j];
      }
    }
  for (size_t i = 0; i < k; i++) {
    for (size_t p = 0; p < i; p++) b[i] -= L[i * k + p] * b[p];
    b[i] /= L[i * k + i];
  }
  for (size_t i = k; i-- > 0;) {
    for (size_t p = i + 1; p < k; p++) b[i] -= L[p * k + i] * b[p];
    b[i] /= L[i * k + i];
  }
  return 0;
}

static void normal_matrix(const work *w, double *H, double *g) {
  size_t k = w->k;
  for (size_t a = 0; a < k; a++) {
    g[a] = 0.0;
    for (size_t i = 0; i < w->m; i++) g[a] += w->J[i * k + a] * w->r[i];
    for (size_t b = 0; b < k; b++) {
      double s = 0.0;
      for (size_t i = 0; i < w->m; i++) s += w->J[i * k + a] * w->J[i * k + b];
      H[a * k + b] = s;
    }
  }
}

static void covariance(const work *w, const double *H, cr_lm_out *out) {
  size_t k = w->k;
  out->identifiable = 1;
  for (size_t c = 0; c < k; c++) {
    double col[CR_LM_MAX] = {0};
    col[c] = 1.0;
    if (cholesky_solve(k, H, col) < 0) {
      out->identifiable = 0;
      return;
    }
    for (size_t a = 0; a < k; a++) out->cov[a * k + c] = col[a];
  }
}

static int iterate(work *w, double *theta, cr_lm_out *out) {
  size_t k = w->k;
  double H[CR_LM_MAX * CR_LM_MAX], g[CR_LM_MAX], A[CR_LM_MAX * CR_LM_MAX];
  double lambda = 1e-3, chi2 = chi2_at(w, theta, w->r);
  if (!isfinite(chi2)) return -1;
  for (out->iterations = 0; out->iterations < LM_MAX_IT; out->iterations++) {
    if (jacobian(w, theta) < 0) break;
    normal_matrix(w, H, g);
    int stepped = 0;
    while (lambda < 1e12 && !stepped) {
      memcpy(A, H, k * k * sizeof *A);
      double step[CR_LM_MAX];
      for (size_t a = 0; a < k; a++) {
        A[a * k + a] += lambda * (H[a * k + a] > 0 ? H[a * k + a] : 1.0);
        step[a] = -g[a];
      }
      if (cholesky_solve(k, A, step) < 0) { lambda *= 10; continue; }
      double t[CR_LM_MAX], small = 1;
      for (size_t a = 0; a < k; a++) {
        t[a] = theta[a] + step[a];
        if (fabs(step[a]) > 1e-10 * (1 + fabs(theta[a]))) small = 0;
      }
      double c = chi2_at(w, t, w->r_try);
      if (c <= chi2) {
        int done = small || chi2 - c <= 1e-13 * chi2;
        memcpy(theta, t, k * sizeof *t);
        memcpy(w->r, w->r_try, w->m * sizeof *w->r);
        chi2 = c;
        lambda = lambda / 3 > 1e-12 ? lambda / 3 : 1e-12;
        stepped = 1;
        if (done) { out->converged = 1; goto finish; }
      } else {
        if (small) { out->converged = 1; goto finish; }
        lambda *= 4;
      }
    }
    if (!stepped) { out->converged = 1; break; } /* no descent left */
  }
finish:
  out->chi2 = chi2;
  if (jacobian(w, theta) == 0) {
    normal_matrix(w, H, g);
    covariance(w, H, out);
  }
  return 0;
}

int cr_lm_fit(cr_resid_fn f, void *user, size_t m, size_t k, double *theta,
              cr_lm_out *out) {
  memset(out, 0, sizeof *out);
  if (k < 1 || k > CR_LM_MAX || m < 1) return -1;
  work w = {.f = f, .user = user, .m = m, .k = k};
  double *buf = malloc((4 * m + m * k) * sizeof(double));
  if (!buf) return -1;
  w.r = buf;
  w.r_try = buf + m;
  w.rp = buf + 2 * m;
  w.rm = buf + 3 * m;
  w.J = buf + 4 * m;
  int rc = iterate(&w, theta, out);
  free(buf);
  return rc;
}

/* chi2 with theta_a held at a value, the others fitted (warm start). */
typedef struct held {
  cr_resid_fn f;
  void *user;
  size_t k, a;
  double value;
  double full[CR_LM_MAX];
} held;

static int held_resid(void *u, const double *theta, double *r) {
  held *h = u;
  size_t p = 0;
  for (size_t b = 0; b < h->k; b++) h->full[b] = b == h->a ? h->value : theta[p++];
  return h->f(h->user, h->full, r);
}

static double profile_chi2(held *h, size_t m, double *others) {
  if (h->k == 1) {
    double *r = malloc(m * sizeof *r);
    if (!r) return NAN;
    double t[1] = {h->value};
    double c = h->f(h->user, t, r) < 0 ? INFINITY : sumsq(r, m);
    free(r);
    return c;
  }
  cr_lm_out out;
  double trial[CR_LM_MAX];
  memcpy(trial, others, (h->k - 1) * sizeof *trial);
  if (cr_lm_fit(held_resid, h, m, h->k - 1, trial, &out) < 0) return INFINITY;
  memcpy(others, trial, (h->k - 1) * sizeof *trial);
  return out.chi2;
}

/* One side (dir = +-1): the offset where the profile crosses chi2_min +
** delta, by doubling then bisection. */
static double profile_side(held *h, size_t m, const double *theta_hat,
                           double chi2_min, double delta, double step0,
                           double dir) {
  double others[CR_LM_MAX], inside = 0.0, outside = NAN, t = step0;
  size_t p = 0;
  for (size_t b = 0; b < h->k; b++)
    if (b != h->a) others[p++] = theta_hat[b];
  for (int grow = 0; grow < 12 && isnan(outside); grow++, t *= 2) {
    h->value = theta_hat[h->a] + dir * t;
    double c = profile_chi2(h, m, others);
    if (isnan(c)) return NAN;
    if (c - chi2_min >= delta) outside = t; else inside = t;
  }
  if (isnan(outside)) return dir * INFINITY;
  for (int it = 0; it < 40 && outside - inside > 1e-4 * outside; it++) {
    double mid = 0.5 * (inside + outside);
    h->value = theta_hat[h->a] + dir * mid;
    double c = profile_chi2(h, m, others);
    if (c - chi2_min >= delta) outside = mid; else inside = mid;
  }
  return dir * 0.5 * (inside + outside);
}

int cr_lm_profile(cr_resid_fn f, void *user, size_t m, size_t k,
                  const double *theta_hat, double chi2_min, size_t a,
                  double delta, double step0, double *lo, double *hi) {
  held h = {.f = f, .user = user, .k = k, .a = a};
  if (!(step0 > 0) || !isfinite(step0)) step0 = 0.1;
  *lo = profile_side(&h, m, theta_hat, chi2_min, delta, step0, -1.0);
  *hi = profile_side(&h, m, theta_hat, chi2_min, delta, step0, 1.0);
  return isnan(*lo) || isnan(*hi) ? -1 : 0;
}
