/*
** hertz_mindlin_loop: the hertz_mindlin contact law over a thread's
** candidate pairs (screen.c), two contacts per step in 2-lane vectors (GCC
** vector extensions; SSE2 square roots on x86-64).
**
** Every lane performs exactly the operations of the scalar kernel in
** hertz_mindlin.c, in the same order, and branches become lane selects, so
** each contact's force is bit-identical to the scalar law (tested).  The
** candidates are tested for touching first (distance only); the touching
** ones are gathered into a batch, evaluated in pairs, and scattered in
** batch order, so the sums are deterministic.  The cost of a contact is a
** chain of five square roots and divisions: several independent chains in
** flight hide most of it.
*/
#include <math.h>
#include <string.h>

#include "hertz_mindlin_impl.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

/* The 4-lane vectors never cross a non-inlined call boundary here, so the
** psABI note about passing them without AVX does not apply. */
#pragma GCC diagnostic ignored "-Wpsabi"

/* Two lanes: one SSE2 register per value (four lanes, as two registers,
** ran slower here: the kernel then spills). */
#define LANES 2
typedef double v2 __attribute__((vector_size(8 * LANES)));
typedef long long m2 __attribute__((vector_size(8 * LANES)));

static inline v2 vsqrt(v2 x) {
#if defined(__SSE2__)
  union {
    v2 v;
    __m128d h[LANES / 2];
  } u = {x};
  for (int k = 0; k < LANES / 2; k++) u.h[k] = _mm_sqrt_pd(u.h[k]);
  return u.v;
#else
  v2 r;
  for (int k = 0; k < LANES; k++) r[k] = sqrt(x[k]);
  return r;
#endif
}

static inline v2 vsel(m2 m, v2 a, v2 b) {
  return (v2)(((m2)a & m) | ((m2)b & ~m));
}

static inline v2 vabs(v2 x) {
  return (v2)((m2)x & 0x7fffffffffffffffLL);
}

static inline v2 splat(double a) { return (v2){} + a; }

static inline v2 load2(const double *p) {
  v2 x;
  memcpy(&x, p, sizeof x);
  return x;
}

static inline void store2(double *p, v2 x) { memcpy(p, &x, sizeof x); }

static inline int any(m2 m) {
  long long r = 0;
  for (int q = 0; q < LANES; q++) r |= m[q];
  return r != 0;
}

#define BATCH 128
#define SCREEN_BLOCK 32

/* Contacts found by the screen, evaluated later. */
typedef struct batch {
  int n;
  int p[BATCH], i[BATCH], j[BATCH];
  double dx[BATCH], dy[BATCH], dz[BATCH], rsq[BATCH];
} batch;

typedef struct lanes {
  v2 delx, dely, delz, rsq, radi, radj, mi, mj;
  m2 frz_i, frz_j;
  v2 vi[3], vj[3], wi[3], wj[3], h[3];
} lanes;

/* Two grains' packed kinetics (vx vy vz wx wy wz m frozen-mask) into lane
** vectors: four pairs of 2-wide loads, each pair transposed by two
** shuffles, instead of sixteen single-element inserts. */
static inline void gather_kin(const double *k0, const double *k1, v2 vel[3],
                              v2 omega[3], v2 *mass, m2 *frozen) {
  static const m2 lo = {0, 2}, hi = {1, 3};
  v2 t[8];
  for (int h = 0; h < 4; h++) {
    v2 a, b;
    memcpy(&a, k0 + 2 * h, sizeof a);
    memcpy(&b, k1 + 2 * h, sizeof b);
#if defined(__clang__) /* the fuzzing build (tests/fuzz); GCC's builtin otherwise */
    (void)lo, (void)hi;
    t[2 * h] = __builtin_shufflevector(a, b, 0, 2);
    t[2 * h + 1] = __builtin_shufflevector(a, b, 1, 3);
#else
    t[2 * h] = __builtin_shuffle(a, b, lo);
    t[2 * h + 1] = __builtin_shuffle(a, b, hi);
#endif
  }
  vel[0] = t[0], vel[1] = t[1], vel[2] = t[2];
  omega[0] = t[3], omega[1] = t[4], omega[2] = t[5];
  *mass = t[6];
  *frozen = (m2)t[7]; /* the masks' bits as they are */
}

_Static_assert(LANES == 2, "gather_kin transposes exactly two grains");

static inline void gather(const dem_force_view *v, const batch *b,
                          const int *ks, lanes *L) {
  const double *ki[LANES], *kj[LANES];
  for (int q = 0; q < LANES; q++) {
    int k = ks[q], i = b->i[k], j = b->j[k];
    ki[q] = v->kin + 8 * (size_t)i;
    kj[q] = v->kin + 8 * (size_t)j;
    L->delx[q] = b->dx[k];
    L->dely[q] = b->dy[k];
    L->delz[q] = b->dz[k];
    L->rsq[q] = b->rsq[k];
    L->radi[q] = v->pos4[4 * (size_t)i + 3];
    L->radj[q] = v->pos4[4 * (size_t)j + 3];
    const double *h = v->hist + 3 * (size_t)b->p[k];
    L->h[0][q] = h[0], L->h[1][q] = h[1], L->h[2][q] = h[2];
  }
  gather_kin(ki[0], ki[1], L->vi, L->wi, &L->mi, &L->frz_i);
  gather_kin(kj[0], kj[1], L->vj, L->wj, &L->mj, &L->frz_j);
}

/* The scalar kernel of hertz_mindlin.c, lane by lane. */
static inline void kernel2(const double *c, lanes *L, int update, v2 f[3],
                           v2 tor[3], v2 *delta_out) {
  v2 radsum = L->radi + L->radj;
  v2 Reff = L->radi * L->radj / radsum;
  v2 r = vsqrt(L->rsq);
  v2 rinv = 1.0 / r;
  v2 n[3] = {L->delx * rinv, L->dely * rinv, L->delz * rinv};
  v2 vr1 = L->vi[0] - L->vj[0], vr2 = L->vi[1] - L->vj[1],
     vr3 = L->vi[2] - L->vj[2];
  v2 vnnr = vr1 * n[0] + vr2 * n[1] + vr3 * n[2];
  v2 meff = L->mi * L->mj / (L->mi + L->mj);
  meff = vsel(L->frz_i, L->mj, meff);
  meff = vsel(L->frz_j, L->mi, meff);
  v2 delta = radsum - r;
  v2 dR = delta * Reff;
  v2 knfac = splat(c[C_KN]);
  v2 Fne = knfac * delta;
  v2 a = vsqrt(dR);
  Fne *= a;
  knfac *= a;
  v2 damp_np = c[C_ALPHA] * vsqrt(meff * knfac);
  v2 Fntot = Fne + (-damp_np * vnnr);
  if (c[C_LIMIT] != 0.0) Fntot = vsel(Fntot < 0.0, splat(0.0), Fntot);
  v2 vt1 = vr1 - n[0] * vnnr, vt2 = vr2 - n[1] * vnnr, vt3 = vr3 - n[2] * vnnr;
  v2 wr1 = L->radi * L->wi[0] + L->radj * L->wj[0];
  v2 wr2 = L->radi * L->wi[1] + L->radj * L->wj[1];
  v2 wr3 = L->radi * L->wi[2] + L->radj * L->wj[2];
  v2 vtr[3] = {vt1 - (n[2] * wr2 - n[1] * wr3), vt2 - (n[0] * wr3 - n[2] * wr1),
               vt3 - (n[1] * wr1 - n[0] * wr2)};
  v2 Fscrit = c[C_MU] * vabs(Fntot);
  v2 damp_t = c[C_XT] * damp_np;
  v2 k_t = splat(c[C_KT]);
  k_t *= a;
  v2 *h = L->h;
  if (update) {
    v2 rsht = h[0] * n[0] + h[1] * n[1] + h[2] * n[2];
    m2 fu = vabs(rsht) * k_t > FRAME_EPSILON * Fscrit;
    if (any(fu)) {
      v2 shrmag = vsqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
      v2 p[3] = {h[0] - rsht * n[0], h[1] - rsht * n[1], h[2] - rsht * n[2]};
      v2 prjmag = vsqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
      m2 pos = prjmag > 0;
      v2 scalefac = vsel(pos, shrmag / vsel(pos, prjmag, splat(1.0)),
                         splat(0.0));
      for (int k = 0; k < 3; k++) h[k] = vsel(fu, p[k] * scalefac, h[k]);
    }
    double dt = c[C_DT];
    for (int k = 0; k < 3; k++) h[k] += vtr[k] * dt;
  }
  v2 fs[3];
  for (int k = 0; k < 3; k++) fs[k] = -k_t * h[k] - damp_t * vtr[k];
  v2 fsm = vsqrt(fs[0] * fs[0] + fs[1] * fs[1] + fs[2] * fs[2]);
  m2 cap = fsm > Fscrit;
  if (any(cap)) {
    v2 shrmag = vsqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    m2 nonzero = shrmag != 0.0;
    v2 fsd = vsel(cap, fsm, splat(1.0));
    v2 kinv = -1.0 / k_t;
    for (int k = 0; k < 3; k++) {
      v2 hc = kinv * (Fscrit * fs[k] / fsd + damp_t * vtr[k]);
      h[k] = vsel(cap & nonzero, hc, h[k]);
      v2 fc = fs[k] * (Fscrit / fsd);
      fs[k] = vsel(cap, vsel(nonzero, fc, splat(0.0)), fs[k]);
    }
  }
  for (int k = 0; k < 3; k++) f[k] = n[k] * Fntot + fs[k];
  tor[0] = n[1] * fs[2] - n[2] * fs[1];
  tor[1] = n[2] * fs[0] - n[0] * fs[2];
  tor[2] = n[0] * fs[1] - n[1] * fs[0];
  *delta_out = delta;
}

static inline __attribute__((always_inline)) void
scatter(const dem_force_view *v, const batch *b, int k, int l, const lanes *L,
        const v2 f[3], const v2 tor[3], v2 delta, dem_force_accum *acc,
        int with_virial) {
  int i = b->i[k], j = b->j[k];
  double *h = v->hist + 3 * (size_t)b->p[k];
  h[0] = L->h[0][l], h[1] = L->h[1][l], h[2] = L->h[2][l];
  double f0 = f[0][l], f1 = f[1][l], f2 = f[2][l];
  double di = L->radi[l] - 0.5 * delta[l], dj = L->radj[l] - 0.5 * delta[l];
  double *fi = acc->f6 + 6 * (size_t)i, *fj = acc->f6 + 6 * (size_t)j;
  /* f_i += F, T_i -= d_i tor; f_j -= F, T_j -= d_j tor, two components at
  ** a time: a third of the loads and stores of one at a time, and the same
  ** sums (a + (-b) is a - b exactly) */
  v2 f01 = {f0, f1}, ti12 = {di * tor[1][l], di * tor[2][l]};
  v2 tj12 = {dj * tor[1][l], dj * tor[2][l]};
  store2(fi, load2(fi) + f01);
  store2(fi + 2, load2(fi + 2) + (v2){f2, -(di * tor[0][l])});
  store2(fi + 4, load2(fi + 4) - ti12);
  store2(fj, load2(fj) - f01);
  store2(fj + 2, load2(fj + 2) - (v2){f2, dj * tor[0][l]});
  store2(fj + 4, load2(fj + 4) - tj12);
  if (with_virial) {
    /* LAMMPS ev_tally_xyz halves, negated as compute stress/atom. */
    double dx = b->dx[k], dy = b->dy[k], dz = b->dz[k];
    double w6[6] = {-0.5 * dx * f0, -0.5 * dy * f1, -0.5 * dz * f2,
                    -0.5 * dx * f1, -0.5 * dx * f2, -0.5 * dy * f2};
    double *vi6 = acc->virial + 6 * (size_t)i, *vj6 = acc->virial + 6 * (size_t)j;
    for (int q = 0; q < 6; q++) {
      vi6[q] += w6[q];
      vj6[q] += w6[q];
    }
  }
}

static void flush(const double *c, const dem_force_view *v, batch *b,
                  dem_force_accum *acc, int with_virial) {
  for (int k = 0; k < b->n; k += LANES) {
    int ks[LANES], live = b->n - k < LANES ? b->n - k : LANES;
    for (int q = 0; q < LANES; q++) ks[q] = k + (q < live ? q : 0);
    lanes L;
    gather(v, b, ks, &L);
    v2 f[3], tor[3], delta;
    kernel2(c, &L, v->history_update, f, tor, &delta);
    for (int q = 0; q < live; q++)
      scatter(v, b, k + q, q, &L, f, tor, delta, acc, with_virial);
  }
  acc->contacts += (size_t)b->n;
  b->n = 0;
}

/* Distance test of candidates k0..k1-1; appends the touching ones to the
** batch (branch-free: every candidate is written, the count advances by
** the test).  The view's arrays are copied to restrict locals: the byte
** stores to touch could otherwise alias them, and GCC would reload every
** pointer on every candidate. */
static inline void screen(const dem_force_view *v, size_t k0, size_t k1,
                          batch *restrict b) {
  const double *restrict pos4 = v->pos4;
  const int *restrict cand_p = v->cand_p, *restrict cand_i = v->cand_i;
  const int *restrict jn = v->jn;
  const unsigned char *restrict shift = v->shift;
  const double *restrict sx = v->shift_x, *restrict sy = v->shift_y;
  unsigned char *restrict touch = v->touch;
  int nb = b->n;
  for (size_t k = k0; k < k1; k++) {
    int p = cand_p[k], i = cand_i[k], j = jn[p];
    const double *pi = pos4 + 4 * (size_t)i, *pj = pos4 + 4 * (size_t)j;
    unsigned s = shift[p];
    double delx = pi[0] - (pj[0] + sx[s]);
    double dely = pi[1] - (pj[1] + sy[s]);
    double delz = pi[2] - pj[2];
    double rsq = delx * delx + dely * dely + delz * delz;
    double radsum = pi[3] + pj[3];
    int t = rsq < radsum * radsum;
    /* contact lost: history restarts (one branch, rarely taken: whether a
    ** candidate touches is no better than a coin toss to the predictor) */
    if (touch[p] > t) {
      double *h = v->hist + 3 * (size_t)p;
      h[0] = h[1] = h[2] = 0.0;
    }
    touch[p] = (unsigned char)t;
    b->p[nb] = p;
    b->i[nb] = i;
    b->j[nb] = j;
    b->dx[nb] = delx;
    b->dy[nb] = dely;
    b->dz[nb] = delz;
    b->rsq[nb] = rsq;
    nb += t;
  }
  b->n = nb;
}

void dem_hm_pair_loop(const double *c, const dem_force_view *v,
                      dem_force_accum *acc) {
  int with_virial = acc->virial != NULL;
  batch b;
  b.n = 0;
  for (size_t k0 = 0; k0 < v->cand_n; k0 += SCREEN_BLOCK) {
    size_t k1 = k0 + SCREEN_BLOCK < v->cand_n ? k0 + SCREEN_BLOCK : v->cand_n;
    if (b.n > BATCH - SCREEN_BLOCK) flush(c, v, &b, acc, with_virial);
    screen(v, k0, k1, &b);
  }
  flush(c, v, &b, acc, with_virial);
}
