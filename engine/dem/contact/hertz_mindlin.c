/*
** hertz_mindlin: the paper's contact law, as LAMMPS 29 Sep 2021 computes
**     pair_style granular
**     pair_coeff * * hertz/material E e nu damping tsuji tangential mindlin NULL 1.0 mu
** and, for the floor and side walls, fix wall/gran granular (same keywords)
** zplane 0 NULL / yplane ylo yhi.
**
** The arithmetic follows LAMMPS's operation order (PairGranular::compute,
** FixWallGran::granular of that release) so that forces agree to round-off:
**   k_n = 4/3 E*, E* = 1/((1-nu^2)/E + (1-nu^2)/E);   k_t0 = 8 G*,
**   G* = 1/(2(2-nu)(1+nu)/E + 2(2-nu)(1+nu)/E)
**   a = sqrt(R* delta), knfac = k_n a, F_ne = k_n delta a
**   eta_n = alpha sqrt(m* knfac) (tsuji: alpha = LAMMPS polynomial of e;
**           coeff_restitution: alpha calibrated, restitution.c)
**   F_n = F_ne - eta_n v_n (no clamp unless limit_damping)
**   Mindlin: k_t = k_t0 a on the total stored displacement xi; xi rotated
**   into the tangent plane when |xi.n| k_t > 1e-10 F_s,crit, then
**   xi += v_t,rel dt; F_t = -k_t xi - x_gt eta_n v_t,rel; Coulomb cap
**   |F_t| <= mu |F_n| with xi reset to the capped force.
**   Torques -(R - delta/2) n x F_t on each grain.
** The 29 Sep 2021 wall (measured against the binary, docs/dem-engine.md)
** has its own constants: k_n,wall = E/(2(1-nu)) * 1.333333333333333 and
** k_t0,wall = E/4 (2-nu)(1+nu), R* = R_i, m* = m_i, lever arm R_i, and the
** older frame rotation (only when xi.n > 1e-10).
*/
#include <math.h>
#include <string.h>

#include "contact.h"
#include "hertz_mindlin_impl.h"
#include "restitution.h"

#define FOURTHIRDS (4.0 / 3.0)
#define FOURTHIRDS_WALL 1.333333333333333

static double tsuji_alpha(double e) {
  double e2 = e * e, e3 = e2 * e, e4 = e2 * e2, e5 = e4 * e, e6 = e3 * e3;
  return 1.2728 - 4.2783 * e + 11.087 * e2 - 22.348 * e3 + 27.467 * e4 -
         18.022 * e5 + 4.8218 * e6;
}

double dem_damping_alpha(dem_damping model, double restitution) {
  if (model == DEM_DAMPING_TSUJI) return tsuji_alpha(restitution);
  return dem_restitution_alpha(restitution, 0);
}

static int hm_setup(double *c, const dem_contact_params *p, double dt_s,
                    cr_error *err) {
  double E = p->E_Pa, nu = p->poisson;
  memset(c, 0, DEM_COEFFS_MAX * sizeof *c);
  c[C_KN] = FOURTHIRDS * (1 / ((1 - nu * nu) / E + (1 - nu * nu) / E));
  c[C_KT] = 8 * (1 / ((2 * (2 - nu) * (1 + nu) / E) +
                      (2 * (2 - nu) * (1 + nu) / E)));
  if (p->damping == DEM_DAMPING_TSUJI) {
    c[C_ALPHA] = tsuji_alpha(p->restitution);
  } else {
    c[C_ALPHA] = dem_restitution_alpha(p->restitution, p->limit_damping);
    if (!(c[C_ALPHA] >= 0))
      return cr_error_set(err, CR_EINVAL, "params.contact.restitution",
                          "no damping gives restitution %g", p->restitution);
  }
  c[C_XT] = p->tangential_damping;
  c[C_MU] = p->friction;
  c[C_DT] = dt_s;
  c[C_LIMIT] = p->limit_damping ? 1.0 : 0.0;
  c[C_KN_WALL] = E / (2 * (1 - nu)) * FOURTHIRDS_WALL;
  c[C_KT_WALL] = E / 4 * (2 - nu) * (1 + nu);
  return 0;
}

/* Mindlin tangential force with history h (i's frame); returns F_t in fs.
** n: unit normal, vtr: relative tangential velocity at the contact. */
static inline __attribute__((always_inline)) void mindlin_pair(const double *c, const double n[3],
                                const double vtr[3], double a, double Fscrit,
                                double damp_t, double *h, int update,
                                double fs[3]) {
  double k_t = c[C_KT];
  k_t *= a;
  if (update) {
    double rsht = h[0] * n[0] + h[1] * n[1] + h[2] * n[2];
    if (fabs(rsht) * k_t > FRAME_EPSILON * Fscrit) {
      double shrmag = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
      h[0] -= rsht * n[0];
      h[1] -= rsht * n[1];
      h[2] -= rsht * n[2];
      double prjmag = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
      double scalefac = prjmag > 0 ? shrmag / prjmag : 0;
      h[0] *= scalefac;
      h[1] *= scalefac;
      h[2] *= scalefac;
    }
    double dt = c[C_DT];
    h[0] += vtr[0] * dt;
    h[1] += vtr[1] * dt;
    h[2] += vtr[2] * dt;
  }
  fs[0] = -k_t * h[0] - damp_t * vtr[0];
  fs[1] = -k_t * h[1] - damp_t * vtr[1];
  fs[2] = -k_t * h[2] - damp_t * vtr[2];
  double fsm = sqrt(fs[0] * fs[0] + fs[1] * fs[1] + fs[2] * fs[2]);
  if (fsm > Fscrit) {
    double shrmag = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    if (shrmag != 0.0) {
      /* Coulomb cap: the spring is reset to what the capped force needs. */
      h[0] = -1.0 / k_t * (Fscrit * fs[0] / fsm + damp_t * vtr[0]);
      h[1] = -1.0 / k_t * (Fscrit * fs[1] / fsm + damp_t * vtr[1]);
      h[2] = -1.0 / k_t * (Fscrit * fs[2] / fsm + damp_t * vtr[2]);
      fs[0] *= Fscrit / fsm;
      fs[1] *= Fscrit / fsm;
      fs[2] *= Fscrit / fsm;
    } else {
      fs[0] = fs[1] = fs[2] = 0.0;
    }
  }
}

/* The whole pair contact (LAMMPS PairGranular::compute, one touching pair).
** Writes force on i (f), the cross product tor = n x F_t, and delta. */
static inline __attribute__((always_inline)) void hm_kernel(const double *c, double delx, double dely,
                             double delz, double rsq, double radi, double radj,
                             double mi, double mj, int frz_i, int frz_j,
                             const double vi[3], const double vj[3],
                             const double wi[3], const double wj[3], double *h,
                             int update, double f[3], double tor[3],
                             double *delta_out) {
  double radsum = radi + radj;
  double Reff = radi * radj / radsum;
  double r = sqrt(rsq);
  double rinv = 1.0 / r;
  double n[3] = {delx * rinv, dely * rinv, delz * rinv};
  double vr1 = vi[0] - vj[0], vr2 = vi[1] - vj[1], vr3 = vi[2] - vj[2];
  double vnnr = vr1 * n[0] + vr2 * n[1] + vr3 * n[2];
  double meff = mi * mj / (mi + mj);
  if (frz_i) meff = mj;
  if (frz_j) meff = mi;
  double delta = radsum - r;
  double dR = delta * Reff;
  double knfac = c[C_KN];
  double Fne = knfac * delta;
  double a = sqrt(dR);
  Fne *= a;
  knfac *= a;
  double damp_np = c[C_ALPHA] * sqrt(meff * knfac);
  double Fntot = Fne + (-damp_np * vnnr);
  if (c[C_LIMIT] != 0.0 && Fntot < 0.0) Fntot = 0.0;
  double vt1 = vr1 - n[0] * vnnr, vt2 = vr2 - n[1] * vnnr,
         vt3 = vr3 - n[2] * vnnr;
  double wr1 = radi * wi[0] + radj * wj[0];
  double wr2 = radi * wi[1] + radj * wj[1];
  double wr3 = radi * wi[2] + radj * wj[2];
  double vtr[3] = {vt1 - (n[2] * wr2 - n[1] * wr3),
                   vt2 - (n[0] * wr3 - n[2] * wr1),
                   vt3 - (n[1] * wr1 - n[0] * wr2)};
  double Fscrit = c[C_MU] * fabs(Fntot);
  double fs[3];
  mindlin_pair(c, n, vtr, a, Fscrit, c[C_XT] * damp_np, h, update, fs);
  f[0] = n[0] * Fntot + fs[0];
  f[1] = n[1] * Fntot + fs[1];
  f[2] = n[2] * Fntot + fs[2];
  tor[0] = n[1] * fs[2] - n[2] * fs[1];
  tor[1] = n[2] * fs[0] - n[0] * fs[2];
  tor[2] = n[0] * fs[1] - n[1] * fs[0];
  *delta_out = delta;
}

static void hm_pair(const double *c, const dem_pair_in *in, double *h,
                    int update, dem_pair_out *out) {
  double tor[3], delta;
  hm_kernel(c, in->delx, in->dely, in->delz, in->rsq, in->radi, in->radj,
            in->mi, in->mj, in->frozen_i, in->frozen_j, in->vi, in->vj, in->wi,
            in->wj, h, update, out->f, tor, &delta);
  double di = in->radi - 0.5 * delta, dj = in->radj - 0.5 * delta;
  for (int k = 0; k < 3; k++) {
    out->ti[k] = -(di * tor[k]);
    out->tj[k] = -(dj * tor[k]);
  }
  out->delta = delta;
}

/* Plane wall contact, FixWallGran::granular of 29 Sep 2021 (rwall = 0):
** del = (dx, dy, dz) as its post_force gives them, zero but along the
** wall's axis (for the floor rsq = 0 + 0 + dz dz = dz dz exactly). */
static void hm_wall(const double *c, const double del[3], double radius,
                    double mass, const double v[3], const double w[3],
                    double *h, int update, double f[3], double t[3]) {
  double rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
  double r = sqrt(rsq);
  double Reff = radius;
  double rinv = 1.0 / r;
  double n[3] = {del[0] * rinv, del[1] * rinv, del[2] * rinv};
  double vr1 = v[0], vr2 = v[1], vr3 = v[2];
  double vnnr = vr1 * n[0] + vr2 * n[1] + vr3 * n[2];
  double delta = radius - r;
  double dR = delta * Reff;
  double knfac = c[C_KN_WALL];
  double a = sqrt(dR);
  knfac *= a;
  double Fne = knfac * delta;
  double damp_np = c[C_ALPHA] * sqrt(mass * knfac);
  double Fntot = Fne + (-damp_np * vnnr);
  if (c[C_LIMIT] != 0.0 && Fntot < 0.0) Fntot = 0.0;
  double vt1 = vr1 - n[0] * vnnr, vt2 = vr2 - n[1] * vnnr,
         vt3 = vr3 - n[2] * vnnr;
  double wr1 = radius * w[0], wr2 = radius * w[1], wr3 = radius * w[2];
  double vtr[3] = {vt1 - (n[2] * wr2 - n[1] * wr3),
                   vt2 - (n[0] * wr3 - n[2] * wr1),
                   vt3 - (n[1] * wr1 - n[0] * wr2)};
  double Fscrit = c[C_MU] * fabs(Fntot);
  double damp_t = c[C_XT] * damp_np;
  double k_t = c[C_KT_WALL] * a;
  if (update) {
    double shrmag = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    double rsht = h[0] * n[0] + h[1] * n[1] + h[2] * n[2];
    if (fabs(rsht) < FRAME_EPSILON) rsht = 0;
    if (rsht > 0) {
      double scalefac = shrmag / (shrmag - rsht);
      for (int k = 0; k < 3; k++) h[k] -= rsht * n[k];
      for (int k = 0; k < 3; k++) h[k] *= scalefac;
    }
    double dt = c[C_DT];
    for (int k = 0; k < 3; k++) h[k] += vtr[k] * dt;
  }
  double fs[3];
  for (int k = 0; k < 3; k++) fs[k] = -k_t * h[k] - damp_t * vtr[k];
  double fsm = sqrt(fs[0] * fs[0] + fs[1] * fs[1] + fs[2] * fs[2]);
  if (fsm > Fscrit) {
    double shrmag = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    if (shrmag != 0.0) {
      for (int k = 0; k < 3; k++)
        h[k] = -1.0 / k_t * (Fscrit * fs[k] / fsm + damp_t * vtr[k]);
      for (int k = 0; k < 3; k++) fs[k] *= Fscrit / fsm;
    } else {
      fs[0] = fs[1] = fs[2] = 0.0;
    }
  }
  f[0] += n[0] * Fntot + fs[0];
  f[1] += n[1] * Fntot + fs[1];
  f[2] += n[2] * Fntot + fs[2];
  double tor1 = n[1] * fs[2] - n[2] * fs[1];
  double tor2 = n[2] * fs[0] - n[0] * fs[2];
  double tor3 = n[0] * fs[1] - n[1] * fs[0];
  t[0] -= radius * tor1;
  t[1] -= radius * tor2;
  t[2] -= radius * tor3;
}

/* Hertz energy: integral of k_n sqrt(R*) d^(3/2) = 2/5 k_n sqrt(R*) d^(5/2). */
static double hm_pair_energy(const double *c, double delta, double radi,
                             double radj) {
  if (delta <= 0) return 0;
  double Reff = radi * radj / (radi + radj);
  return 0.4 * c[C_KN] * sqrt(Reff) * delta * delta * sqrt(delta);
}

static double hm_wall_energy(const double *c, double delta, double radius) {
  if (delta <= 0) return 0;
  return 0.4 * c[C_KN_WALL] * sqrt(radius) * delta * delta * sqrt(delta);
}

const dem_contact_law dem_law_hertz_mindlin = {
    .name = "hertz_mindlin",
    .history_size = 3,
    .setup = hm_setup,
    .pair = hm_pair,
    .wall = hm_wall,
    .pair_energy = hm_pair_energy,
    .wall_energy = hm_wall_energy,
    .pair_loop = dem_hm_pair_loop,
    .default_params = dem_hm_default_params,
    .read_params = dem_hm_read_params,
    .check_params = dem_hm_check_params,
    .write_params = dem_hm_write_params,
};
