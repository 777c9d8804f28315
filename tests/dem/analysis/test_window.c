/*
** test_window: the measurement pipeline (window + profiles) on synthetic
** frames whose answers are known exactly.
**
** World: 5 layers of 10 x 10 mobile grains (r = 0.5) at heights 1..5 above a
** frozen layer at 0.5, box 10 x 10 (units: m, kg, s).  Layer k drifts
** downslope at u(z) = 0.1 z and wraps through the periodic x boundary
** (image counts), and every grain vibrates with v = u + s A cos(w t), s = +-1
** alternating, the period fitting a block exactly.  Each grain carries a
** fixed contact virial chosen so that mu = 0.3.  Checks: displacement-based
** and instantaneous u_x exact, stress = virial * n_grains / V_bin, kinetic
** stress m A^2 <cos^2>, mu, the per-grain friction mu_grain (a mean of
** ratios, not a ratio of means: checked on mixed loads), packing fraction (exact slab volumes, frozen
** grains included), shear rate and inertial number, frozen grains ignored for
** velocity and stress, slots permuted between frames, jackknife errors of
** known block means, and a checkpoint round trip that continues bit for bit.
*/
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "h5util.h"
#include "profiles.h"
#include "window.h"

#define NL 5
#define NG (10 * 10 * (NL + 1))
#define AMP 0.02
#define OMEGA (2 * M_PI / 0.5) /* period 0.5 s */

typedef struct world {
  long long id[NG];
  int type[NG], ix[NG], iy[NG];
  double r[NG], m[NG], x[NG], y[NG], z[NG], vx[NG], vy[NG], vz[NG];
  double vir[6 * NG];
  double x0[NG], sgn[NG], speed_scale;
  size_t perm[NG];
} world;

static double u_of(double z) { return 0.1 * z; }

static void world_init(world *w) {
  size_t i = 0;
  for (int k = 0; k <= NL; k++)
    for (int a = 0; a < 10; a++)
      for (int b = 0; b < 10; b++, i++) {
        w->id[i] = 1000 + (long long)i * 3; /* sparse ids */
        w->type[i] = k == 0 ? 2 : 1;
        w->r[i] = 0.5;
        w->m[i] = 2.0;
        w->x0[i] = a + 0.5;
        w->y[i] = b + 0.5;
        w->z[i] = k == 0 ? 0.5 : (double)k;
        w->sgn[i] = ((a + b) % 2) ? 1.0 : -1.0;
        double c = k == 0 ? 1e6 : 10.0 * (NL + 1 - k); /* frozen: huge */
        double v[6] = {-c, -c, -c, 0, 0.3 * c, 0};
        memcpy(w->vir + 6 * i, v, sizeof v);
        w->perm[i] = i;
      }
  w->speed_scale = 1.0;
}

/* Grain state at time t, stored in slot order perm (a permutation). */
static void world_at(world *w, double t, cr_dem_frame *f, int with_virial) {
  static world out;
  for (size_t s = 0; s < NG; s++) {
    size_t i = w->perm[s];
    int mobile = w->type[i] != 2;
    double u = mobile ? u_of(w->z[i]) * w->speed_scale : 0;
    double a = mobile ? AMP * w->sgn[i] : 0;
    double xu = w->x0[i] + u * t + a / OMEGA * sin(OMEGA * t);
    double img = floor(xu / 10.0);
    out.id[s] = w->id[i];
    out.type[s] = w->type[i];
    out.r[s] = w->r[i];
    out.m[s] = w->m[i];
    out.x[s] = xu - 10.0 * img;
    out.ix[s] = (int)img;
    out.y[s] = w->y[i];
    out.iy[s] = 0;
    out.z[s] = w->z[i];
    out.vx[s] = u + a * cos(OMEGA * t);
    out.vy[s] = out.vz[s] = 0;
    memcpy(out.vir + 6 * s, w->vir + 6 * i, 6 * sizeof(double));
  }
  *f = (cr_dem_frame){.n = NG, .t_s = t, .L_x_m = 10, .L_y_m = 10,
                      .id = out.id, .type = out.type, .radius = out.r,
                      .mass = out.m, .x = out.x, .y = out.y, .z = out.z,
                      .ix = out.ix, .iy = out.iy, .vx = out.vx, .vy = out.vy,
                      .vz = out.vz, .virial = with_virial ? out.vir : NULL};
}

static void shuffle(world *w, unsigned seed) {
  srand(seed);
  for (size_t i = NG - 1; i > 0; i--) {
    size_t j = (size_t)rand() % (i + 1), t = w->perm[i];
    w->perm[i] = w->perm[j];
    w->perm[j] = t;
  }
}

/* 4 blocks of 10 samples, dt = 0.05 s: one vibration period per block. */
static cr_dem_window *run_window(world *w, const cr_dem_window_opts *o,
                                 int nblocks, int shuffle_each) {
  cr_error err = {0};
  cr_dem_frame f;
  world_at(w, 0.0, &f, 1);
  cr_dem_window *win = cr_dem_window_create(o, &f, &err);
  CHECK(win != NULL);
  if (!win) return NULL;
  for (int s = 1; s <= 10 * nblocks; s++) {
    if (shuffle_each) shuffle(w, (unsigned)s);
    world_at(w, 0.05 * s, &f, 1);
    CHECK(cr_dem_window_sample(win, &f, &err) == 0);
  }
  CHECK(cr_dem_window_finish(win, &err) == 0);
  CHECK(cr_dem_window_block_count(win) == (size_t)nblocks);
  return win;
}

static double mean_cos2(void) {
  double s = 0;
  for (int k = 1; k <= 10; k++) s += cos(OMEGA * 0.05 * k) * cos(OMEGA * 0.05 * k);
  return s / 10;
}

/* Per-grain ratio of a grain with contact trace 3c and xz 0.3c vibrating at
** A cos(w t) in x about its bin's mean: kinetic m A^2 cos^2 adds to the
** trace only; averaged over a block's samples. */
static double mean_grain_mu(double c, double m) {
  double s = 0;
  for (int k = 1; k <= 10; k++) {
    double cs = cos(OMEGA * 0.05 * k), kin = m * AMP * AMP * cs * cs;
    s += 0.3 * c / ((3 * c + kin) / 3);
  }
  return s / 10;
}

static double surface_u(const cr_dem_window *w, const cr_dem_profile_opts *o,
                        double depth_m) {
  double u = -1;
  CHECK(cr_dem_profile_surface_u_x(w, o, depth_m, &u) == 0);
  return u;
}

/* Centre weighting over the mobile layers: bins from 0.5 to the top, 5.5. */
static cr_dem_window_opts centre_opts(size_t n_bins) {
  cr_dem_window_opts o;
  cr_dem_window_opts_default(&o);
  o.weighting = CR_DEM_WEIGHT_CENTRE;
  o.z_lo_m = 0.5;
  o.z_hi_m = NAN; /* the top of the layer */
  o.n_bins = n_bins;
  return o;
}

/* Centre weighting, one bin per layer: exact values of every field. */
static void centre_layers(void) {
  static world w;
  world_init(&w);
  cr_dem_window_opts o = centre_opts(5);
  cr_dem_window *win = run_window(&w, &o, 4, 1);
  if (!win) return;
  CHECK_NEAR(cr_dem_window_top_m(win), 5.5, 0, 1e-15);
  cr_dem_profile p;
  cr_dem_profile_opts po = {.rho_kg_m3 = 2.0 / (4.0 / 3.0 * M_PI * 0.125),
                            .d_mean_m = 1.0, .min_grains = 1};
  cr_error err = {0};
  CHECK(cr_dem_profile_compute(win, &po, &p, &err) == 0);
  double V = 100.0, c2 = mean_cos2();
  for (size_t k = 0; k < 5; k++) {
    double z = 1.0 + (double)k, c = 10.0 * (NL - (double)k);
    CHECK_NEAR(p.z_m[k], z, 0, 1e-14);
    CHECK_NEAR(p.val[CR_DEM_PF_N_GRAINS][k], 100, 0, 1e-12);
    CHECK_NEAR(p.val[CR_DEM_PF_U_X][k], u_of(z), 1e-13, 0);
    CHECK_NEAR(p.val[CR_DEM_PF_U_X_INST][k], u_of(z), 1e-13, 0);
    /* stress: 100 grains of W = c on the diagonal, kinetic m A^2 cos^2 in xx */
    double kin = 100 * 2.0 * AMP * AMP * c2 / V;
    CHECK_NEAR(p.val[CR_DEM_PF_SIGMA_XX][k], 100 * c / V + kin, 0, 1e-12);
    CHECK_NEAR(p.val[CR_DEM_PF_SIGMA_ZZ][k], 100 * c / V, 0, 1e-12);
    CHECK_NEAR(p.val[CR_DEM_PF_SIGMA_XZ][k], -0.3 * 100 * c / V, 0, 1e-12);
    double sn = 100 * c / V + kin / 3;
    CHECK_NEAR(p.val[CR_DEM_PF_SIGMA_N][k], sn, 0, 1e-12);
    CHECK_NEAR(p.val[CR_DEM_PF_MU][k], 0.3 * 100 * c / V / sn, 0, 1e-12);
    CHECK_NEAR(p.val[CR_DEM_PF_MU_GRAIN][k], mean_grain_mu(c, 2.0), 0, 1e-12);
    /* the frozen layer's centres (z = 0.5) fall in the first bin */
    CHECK_NEAR(p.val[CR_DEM_PF_PHI][k], (k ? 100 : 200) * (M_PI / 6) / V, 0, 1e-12);
    CHECK_NEAR(p.val[CR_DEM_PF_SHEAR_RATE][k], 0.1, 1e-12, 0);
    CHECK_NEAR(p.val[CR_DEM_PF_INERTIAL][k], 0.1 * 1.0 / sqrt(sn / po.rho_kg_m3), 0, 1e-12);
    /* every block is identical: zero error bars (to rounding) */
    CHECK(p.err[CR_DEM_PF_U_X][k] < 1e-14);
    CHECK(p.err[CR_DEM_PF_MU][k] < 1e-12);
  }
  CHECK_NEAR(p.window_s, 2.0, 0, 1e-14);
  CHECK(p.n_samples == 40 && p.n_blocks == 4 && p.n_stress_samples == 40);
  CHECK_NEAR(surface_u(win, &po, 0.6), u_of(5.0), 1e-13, 0);
  cr_dem_profile_free(&p);
  /* without kinetic stress the stress is the virial alone */
  cr_dem_window_destroy(win);
  o.stress_kinetic = 0;
  win = run_window(&w, &o, 2, 0);
  if (!win) return;
  CHECK(cr_dem_profile_compute(win, &po, &p, &err) == 0);
  CHECK_NEAR(p.val[CR_DEM_PF_SIGMA_XX][0], 100 * 50.0 / V, 0, 1e-12);
  CHECK_NEAR(p.val[CR_DEM_PF_MU][0], 0.3, 0, 1e-12);
  CHECK_NEAR(p.val[CR_DEM_PF_MU_GRAIN][0], 0.3, 0, 1e-12);
  cr_dem_profile_free(&p);
  cr_dem_window_destroy(win);
}

/* The surface velocity pools the bins overlapping the top layer: it stays
** defined where each bin alone is below min_grains (bin by bin, the mean
** was NaN there) and where the band is thinner than one bin. */
static void surface_band(void) {
  static world w;
  world_init(&w);
  cr_dem_window_opts o = centre_opts(5); /* layers of 100 grains, z = 1..5 */
  cr_dem_window *win = run_window(&w, &o, 2, 0);
  if (!win) return;
  cr_dem_profile_opts po = {.d_mean_m = 1.0, .min_grains = 150};
  cr_dem_profile p;
  cr_error err = {0};
  CHECK(cr_dem_profile_compute(win, &po, &p, &err) == 0);
  CHECK(isnan(p.val[CR_DEM_PF_U_X][4])); /* 100 grains < 150 in every bin */
  cr_dem_profile_free(&p);
  /* the top 1.6 m reaches into the bins of z = 4 and 5: 200 grains */
  CHECK_NEAR(surface_u(win, &po, 1.6), 0.5 * (u_of(4.0) + u_of(5.0)), 1e-13,
             0);
  po.min_grains = 250;
  CHECK(isnan(surface_u(win, &po, 1.6)));
  cr_dem_window_destroy(win);
  /* one bin for the whole layer: the band is inside it, so all 500 */
  o.n_bins = 1;
  win = run_window(&w, &o, 2, 0);
  if (!win) return;
  po.min_grains = 1;
  CHECK_NEAR(surface_u(win, &po, 0.6), u_of(3.0), 1e-13, 0);
  cr_dem_window_destroy(win);
  /* bins of 0.05 m: only the z = 5 layer lies in the top 0.6 m */
  o.n_bins = 100;
  win = run_window(&w, &o, 2, 0);
  if (!win) return;
  CHECK_NEAR(surface_u(win, &po, 0.6), u_of(5.0), 1e-13, 0);
  cr_dem_window_destroy(win);
}

/* Mixed loads in each layer: half the grains carry W = 100 with ratio 0.5,
** a quarter W = 1 with ratio 0.1, a quarter no contacts.  The bulk mu is the
** ratio of the summed stresses, so the loaded grains dominate it; mu_grain
** is the plain mean of the loaded grains' ratios; grains with no contacts
** (and no kinetic stress) have no ratio and are left out.  Then the quarter
** at W = 1 becomes a near-cancellation (trace 0.03, xz 1: what tensile
** contacts leave), whose ratio 100 swamps the mean unless the load
** criterion (grain_mu_min_load, the bound of non-tensile frictional
** contacts at mu_s = 0.5) leaves it out. */
static void per_grain_mixed(void) {
  static world w;
  world_init(&w);
  for (size_t i = 0; i < NG; i++) {
    if (w.type[i] == 2) continue;
    int q = (int)(i % 4);
    double c = q < 2 ? 100.0 : q == 2 ? 1.0 : 0.0;
    double ratio = q < 2 ? 0.5 : 0.1;
    double v[6] = {-c, -c, -c, 0, ratio * c, 0};
    memcpy(w.vir + 6 * i, v, sizeof v);
  }
  w.speed_scale = 0.0;
  cr_dem_window_opts o;
  cr_dem_window_opts_default(&o);
  o.weighting = CR_DEM_WEIGHT_CENTRE;
  o.z_lo_m = 0.5;
  o.n_bins = 5;
  o.stress_kinetic = 0; /* vibration still on: contact stress only */
  cr_dem_window *win = run_window(&w, &o, 2, 0);
  if (!win) return;
  cr_dem_profile p;
  cr_dem_profile_opts po = {.rho_kg_m3 = 1, .d_mean_m = 1, .min_grains = 1};
  cr_error err = {0};
  CHECK(cr_dem_profile_compute(win, &po, &p, &err) == 0);
  for (size_t k = 0; k < 5; k++) {
    /* per layer: 50 grains at 100, 25 at 1, 25 at 0 */
    CHECK_NEAR(p.val[CR_DEM_PF_MU][k], (50 * 50.0 + 25 * 0.1) / (50 * 100.0 + 25 * 1.0), 0, 1e-12);
    CHECK_NEAR(p.val[CR_DEM_PF_MU_GRAIN][k], (50 * 0.5 + 25 * 0.1) / 75.0, 0, 1e-12);
  }
  cr_dem_profile_free(&p);
  cr_dem_window_destroy(win);
  for (size_t i = 0; i < NG; i++)
    if (w.type[i] != 2 && i % 4 == 2) {
      double v[6] = {-0.01, -0.01, -0.01, 0, 1.0, 0};
      memcpy(w.vir + 6 * i, v, sizeof v);
    }
  for (int crit = 0; crit < 2; crit++) {
    o.grain_mu_min_load = crit ? 1.0 / (3.0 * sqrt(1.25)) : 0.0;
    win = run_window(&w, &o, 2, 0);
    if (!win) return;
    CHECK(cr_dem_profile_compute(win, &po, &p, &err) == 0);
    double want = crit ? 0.5 : (50 * 0.5 + 25 * 100.0) / 75.0;
    for (size_t k = 0; k < 5; k++)
      CHECK_NEAR(p.val[CR_DEM_PF_MU_GRAIN][k], want, 0, 1e-12);
    cr_dem_profile_free(&p);
    cr_dem_window_destroy(win);
  }
}

/* pi (r^2 (b - a) - ((b - z)^3 - (a - z)^3) / 3) for a slab inside the sphere */
static double slab(double zc, double r, double a, double b) {
  return M_PI * (r * r * (b - a) - (pow(b - zc, 3) - pow(a - zc, 3)) / 3);
}

/* Volume weighting, quarter-grain bins from the floor: packing fraction of
** exact slabs, total grain volume conserved, u_x of a layer in its bins. */
static void volume_bins(void) {
  static world w;
  world_init(&w);
  cr_dem_window_opts o;
  cr_dem_window_opts_default(&o);
  o.bin_width_m = 0.25; /* from 0 to the top 5.5: 22 bins */
  cr_dem_window *win = run_window(&w, &o, 2, 0);
  if (!win) return;
  CHECK(cr_dem_window_bins(win)->n == 22);
  cr_dem_profile p;
  cr_dem_profile_opts po = {.rho_kg_m3 = 1, .d_mean_m = 1, .min_grains = 1};
  cr_error err = {0};
  CHECK(cr_dem_profile_compute(win, &po, &p, &err) == 0);
  double V = 100 * 0.25, total = 0;
  for (size_t k = 0; k < 22; k++) total += p.val[CR_DEM_PF_PHI][k] * V;
  CHECK_NEAR(total, NG * M_PI / 6, 0, 1e-12);
  /* bin [2.0, 2.25] lies in layer z = 2 only */
  CHECK_NEAR(p.val[CR_DEM_PF_PHI][8], 100 * slab(2.0, 0.5, 2.0, 2.25) / V, 0, 1e-12);
  CHECK_NEAR(p.val[CR_DEM_PF_U_X][8], u_of(2.0), 1e-13, 0);
  CHECK_NEAR(p.val[CR_DEM_PF_U_X][7], u_of(2.0), 1e-13, 0);
  /* bin [0.75, 1.0]: frozen (z 0.5) and layer 1 (z 1) share it; only the
  ** mobile layer moves and carries stress, both fill it */
  double ph = 100 * (slab(0.5, 0.5, 0.75, 1.0) + slab(1.0, 0.5, 0.75, 1.0)) / V;
  CHECK_NEAR(p.val[CR_DEM_PF_PHI][3], ph, 0, 1e-12);
  CHECK_NEAR(p.val[CR_DEM_PF_U_X][3], u_of(1.0), 1e-13, 0);
  double ng = 100 * slab(1.0, 0.5, 0.75, 1.0) / (M_PI / 6);
  CHECK_NEAR(p.val[CR_DEM_PF_N_GRAINS][3], ng, 0, 1e-12);
  CHECK_NEAR(p.val[CR_DEM_PF_SIGMA_ZZ][3], ng * 50.0 / V, 0, 1e-12);
  /* bins [0, 0.5) hold only frozen grains: no velocity, no stress */
  CHECK(isnan(p.val[CR_DEM_PF_U_X][0]) && isnan(p.val[CR_DEM_PF_MU][1]));
  CHECK(p.val[CR_DEM_PF_PHI][0] > 0);
  cr_dem_profile_free(&p);
  cr_dem_window_destroy(win);
}

/* Block means that differ: the jackknife error equals std / sqrt(B). */
static void jackknife_errors(void) {
  static world w;
  world_init(&w);
  cr_dem_window_opts o;
  cr_dem_window_opts_default(&o);
  o.weighting = CR_DEM_WEIGHT_CENTRE;
  o.z_lo_m = 0.5;
  o.n_bins = 5;
  cr_error err = {0};
  cr_dem_frame f;
  world_at(&w, 0, &f, 1);
  cr_dem_window *win = cr_dem_window_create(&o, &f, &err);
  /* block b runs at speed scale (1 + 0.1 b^2): the x positions must stay
  ** continuous, so x0 is re-anchored at each block boundary */
  double scales[4] = {1.0, 1.1, 1.4, 1.9};
  for (int b = 0; b < 4; b++) {
    double t0 = 0.5 * b;
    for (int i = 0; i < NG; i++) {
      double u = w.type[i] != 2 ? u_of(w.z[i]) : 0;
      w.x0[i] += u * w.speed_scale * t0 - u * scales[b] * t0;
    }
    w.speed_scale = scales[b];
    for (int s = 1; s <= 10; s++) {
      world_at(&w, t0 + 0.05 * s, &f, 1);
      CHECK(cr_dem_window_sample(win, &f, &err) == 0);
    }
  }
  cr_dem_profile p;
  cr_dem_profile_opts po = {.rho_kg_m3 = 1, .d_mean_m = 1, .min_grains = 1};
  CHECK(cr_dem_profile_compute(win, &po, &p, &err) == 0);
  double mean = 0, var = 0;
  for (int b = 0; b < 4; b++) mean += scales[b] / 4;
  for (int b = 0; b < 4; b++) var += (scales[b] - mean) * (scales[b] - mean) / 3;
  for (size_t k = 0; k < 5; k++) {
    double u = u_of(1.0 + (double)k);
    CHECK_NEAR(p.val[CR_DEM_PF_U_X][k], u * mean, 1e-13, 0);
    CHECK_NEAR(p.err[CR_DEM_PF_U_X][k], u * sqrt(var / 4), 1e-13, 0);
    CHECK_NEAR(p.err[CR_DEM_PF_U_X_INST][k], u * sqrt(var / 4), 1e-13, 0);
  }
  cr_dem_profile_free(&p);
  cr_dem_window_destroy(win);
}

/* Save after 15 samples, restore, continue: profiles equal bit for bit. */
static void checkpoint_roundtrip(void) {
  static world w;
  world_init(&w);
  cr_dem_window_opts o;
  cr_dem_window_opts_default(&o);
  o.n_bins = 17;
  cr_error err = {0};
  cr_dem_frame f;
  world_at(&w, 0, &f, 1);
  cr_dem_window *a = cr_dem_window_create(&o, &f, &err), *b = NULL;
  const char *path = "test_window_ckpt.h5";
  for (int s = 1; s <= 35; s++) {
    world_at(&w, 0.05 * s, &f, s % 3 != 0); /* every third without virial */
    CHECK(cr_dem_window_sample(a, &f, &err) == 0);
    if (b) CHECK(cr_dem_window_sample(b, &f, &err) == 0);
    if (s == 15) {
      cr_h5_lock();
      hid_t file = cr_h5_create(path);
      hid_t g = cr_h5_group(file, "window");
      CHECK(cr_dem_window_write_h5(a, g, &err) == 0);
      H5Gclose(g);
      H5Fclose(file);
      file = cr_h5_open_read(path);
      g = H5Gopen2(file, "window", H5P_DEFAULT);
      b = cr_dem_window_read_h5(g, &err);
      H5Gclose(g);
      H5Fclose(file);
      cr_h5_unlock();
      CHECK(b != NULL);
      if (!b) break;
    }
  }
  remove(path);
  if (!b) { cr_dem_window_destroy(a); return; }
  CHECK(cr_dem_window_finish(a, &err) == 0 && cr_dem_window_finish(b, &err) == 0);
  CHECK(cr_dem_window_block_count(a) == 4 && cr_dem_window_block_count(b) == 4);
  cr_dem_profile pa, pb;
  cr_dem_profile_opts po = {.rho_kg_m3 = 1, .d_mean_m = 1, .min_grains = 1};
  CHECK(cr_dem_profile_compute(a, &po, &pa, &err) == 0);
  CHECK(cr_dem_profile_compute(b, &po, &pb, &err) == 0);
  int same = 1;
  for (int q = 0; q < CR_DEM_PF_COUNT; q++)
    same = same && memcmp(pa.val[q], pb.val[q], sizeof(double) * pa.n) == 0 &&
           memcmp(pa.err[q], pb.err[q], sizeof(double) * pa.n) == 0;
  CHECK(same);
  CHECK(pa.n_stress_samples == 24 && pa.n_samples == 35);
  cr_dem_profile_free(&pa);
  cr_dem_profile_free(&pb);
  cr_dem_window_destroy(a);
  cr_dem_window_destroy(b);
}

static void bad_frames(void) {
  static world w;
  world_init(&w);
  cr_dem_window_opts o;
  cr_dem_window_opts_default(&o);
  cr_error err = {0};
  cr_dem_frame f;
  world_at(&w, 1.0, &f, 1);
  cr_dem_window *win = cr_dem_window_create(&o, &f, &err);
  CHECK(win != NULL);
  world_at(&w, 1.0, &f, 1);
  CHECK(cr_dem_window_sample(win, &f, &err) != 0); /* not later */
  CHECK(err.code == CR_EINVAL);
  cr_error_clear(&err);
  world_at(&w, 2.0, &f, 1);
  ((long long *)f.id)[3] = 7; /* unknown grain */
  CHECK(cr_dem_window_sample(win, &f, &err) != 0);
  cr_error_clear(&err);
  f.n = NG - 1;
  CHECK(cr_dem_window_sample(win, &f, &err) != 0);
  cr_dem_window_destroy(win);
}

int main(void) {
  cr_h5_quiet();
  centre_layers();
  per_grain_mixed();
  surface_band();
  volume_bins();
  jackknife_errors();
  checkpoint_roundtrip();
  bad_frames();
  return check_report("test_window");
}
