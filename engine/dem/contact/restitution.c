/*
** restitution: inverts e(alpha) of the scaled Hertz collision with
** sqrt(m* k_n)-form damping (restitution.h).
**
** The ODE is integrated with classical RK4 at a fixed dimensionless step
** (2e-4 of the ~3.2 long undamped collision); the end of contact is the
** linear interpolation of the sign change of u.  Halving the step changes e
** by < 1e-6 (relative).  Results are cached per (e, limit_damping), so a
** process pays the ~0.1 s inversion once per restitution it uses.  alpha is then found by the Illinois variant of regula falsi
** on [0, 2.5] (widened for limit_damping), where e falls monotonically.
*/
#include "restitution.h"

#include <math.h>
#include <pthread.h>

#define ODE_STEP 2e-4
#define ODE_T_MAX 60.0 /* scaled time; near-sticking collisions stop here */

static double accel(double u, double up, double alpha, int limit) {
  if (u <= 0) return 0.0;
  double s = sqrt(u);
  double a = -u * s - alpha * sqrt(s) * up;
  if (limit && a > 0) a = 0; /* u'' > 0 would be attraction */
  return a;
}

double dem_restitution_of_alpha(double alpha, int limit) {
  const double h = ODE_STEP;
  double u = 0.0, up = 1.0, t = 0.0;
  while (t < ODE_T_MAX) {
    double k1u = up, k1v = accel(u, up, alpha, limit);
    double k2u = up + 0.5 * h * k1v;
    double k2v = accel(u + 0.5 * h * k1u, up + 0.5 * h * k1v, alpha, limit);
    double k3u = up + 0.5 * h * k2v;
    double k3v = accel(u + 0.5 * h * k2u, up + 0.5 * h * k2v, alpha, limit);
    double k4u = up + h * k3v;
    double k4v = accel(u + h * k3u, up + h * k3v, alpha, limit);
    double un = u + h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
    double upn = up + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    t += h;
    if (un < 0 && t > h) {
      double fr = u / (u - un);
      return -(up + fr * (upn - up));
    }
    u = un;
    up = upn;
  }
  return 0.0; /* still in contact: no rebound */
}

static double solve_alpha(double e, int limit) {
  if (e == 1.0) return 0.0;
  double lo = 0.0, hi = 2.5;
  double flo = dem_restitution_of_alpha(lo, limit) - e;
  double fhi = dem_restitution_of_alpha(hi, limit) - e;
  while (fhi >= 0 && hi < 64) { /* limit_damping rebounds longer */
    lo = hi;
    flo = fhi;
    hi *= 2;
    fhi = dem_restitution_of_alpha(hi, limit) - e;
  }
  if (!(flo > 0 && fhi < 0)) return -1.0;
  int side = 0;
  for (int it = 0; it < 200 && hi - lo > 1e-12; it++) {
    double mid = (lo * fhi - hi * flo) / (fhi - flo);
    double fm = dem_restitution_of_alpha(mid, limit) - e;
    if (fabs(fm) < 1e-10) return mid;
    if (fm > 0) {
      lo = mid;
      flo = fm;
      if (side == 1) fhi *= 0.5;
      side = 1;
    } else {
      hi = mid;
      fhi = fm;
      if (side == -1) flo *= 0.5;
      side = -1;
    }
  }
  return 0.5 * (lo + hi);
}

#define CACHE_SIZE 32

static pthread_mutex_t cache_mu = PTHREAD_MUTEX_INITIALIZER;
static struct {
  double e, alpha;
  int limit;
} cache[CACHE_SIZE];
static int cache_n, cache_next;

double dem_restitution_alpha(double e, int limit) {
  if (!(e >= DEM_RESTITUTION_MIN && e <= 1.0)) return -1.0;
  limit = limit ? 1 : 0;
  pthread_mutex_lock(&cache_mu);
  for (int k = 0; k < cache_n; k++)
    if (cache[k].e == e && cache[k].limit == limit) {
      double a = cache[k].alpha;
      pthread_mutex_unlock(&cache_mu);
      return a;
    }
  pthread_mutex_unlock(&cache_mu);
  double a = solve_alpha(e, limit);
  pthread_mutex_lock(&cache_mu);
  cache[cache_next].e = e;
  cache[cache_next].limit = limit;
  cache[cache_next].alpha = a;
  cache_next = (cache_next + 1) % CACHE_SIZE;
  if (cache_n < CACHE_SIZE) cache_n++;
  pthread_mutex_unlock(&cache_mu);
  return a;
}
