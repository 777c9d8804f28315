/*
** prepare: random insertion, rain, relaxation and the frozen base (see
** prepare.h).
*/
#include "prepare.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "h5util.h"
#include "mono_clock.h"

void cr_dem_prepare_spec_default(cr_dem_prepare_spec *s) {
  memset(s, 0, sizeof *s);
  s->d_min_m = 0.0026;
  s->d_max_m = 0.0042;
  s->density_kg_m3 = 2500;
  s->insert_packing_fraction = 0.4;
  s->max_attempts = 10000;
  dem_params_default(&s->sim);
  s->settle_s = 1.0;
  s->ke_ratio = 1e-5;
  s->check_every = 1000;
  s->base_height_d = 1.2;
  s->seed = 1;
}

/* Mean of d^3 for d uniform on [a, b]: (b^4 - a^4) / (4 (b - a)). */
static double mean_d3(double a, double b) {
  return b > a ? (pow(b, 4) - pow(a, 4)) / (4 * (b - a)) : a * a * a;
}

size_t cr_dem_prepare_grains_for_depth(double depth_d, double d_min_m,
                                       double d_max_m, double L_x_m,
                                       double L_y_m, double phi) {
  double d_mean = 0.5 * (d_min_m + d_max_m);
  double v_grain = M_PI / 6 * mean_d3(d_min_m, d_max_m);
  double n = depth_d * d_mean * L_x_m * L_y_m * phi / v_grain;
  return n < 1 ? 1 : (size_t)ceil(n);
}

/* splitmix64: small, seedable, deterministic. */
static double next_uniform(uint64_t *st) {
  uint64_t z = (*st += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return ((double)(z >> 11) + 0.5) / 9007199254740992.0;
}

typedef struct grid {
  size_t nx, ny, nz;
  double cx, cy, cz;
  long *head, *next;
} grid;

static int grid_init(grid *g, const cr_dem_prepare_spec *s, double zmax,
                     size_t n) {
  double c = s->d_max_m;
  g->nx = (size_t)fmax(1, floor(s->L_x_m / c));
  g->ny = (size_t)fmax(1, floor(s->L_y_m / c));
  g->nz = (size_t)ceil(zmax / c) + 2;
  g->cx = s->L_x_m / (double)g->nx;
  g->cy = s->L_y_m / (double)g->ny;
  g->cz = c;
  size_t cells = g->nx * g->ny * g->nz;
  g->head = malloc(sizeof(long) * cells);
  g->next = malloc(sizeof(long) * (n ? n : 1));
  if (!g->head || !g->next) return -1;
  for (size_t i = 0; i < cells; i++) g->head[i] = -1;
  return 0;
}

static size_t cell_of(const grid *g, double x, double y, double z) {
  size_t i = (size_t)fmin((double)g->nx - 1, floor(x / g->cx));
  size_t j = (size_t)fmin((double)g->ny - 1, floor(y / g->cy));
  size_t k = (size_t)fmin((double)g->nz - 1, fmax(0, floor(z / g->cz)));
  return (k * g->ny + j) * g->nx + i;
}

/* Does a sphere at (x, y, z, r) overlap any placed grain? */
static int overlaps(const grid *g, const dem_state *st, double Lx, double Ly,
                    int periodic_y, double x, double y, double z, double r) {
  long ci = (long)floor(x / g->cx), cj = (long)floor(y / g->cy);
  long ck = (long)floor(z / g->cz);
  for (long dk = -1; dk <= 1; dk++) {
    long k = ck + dk;
    if (k < 0 || k >= (long)g->nz) continue;
    for (long dj = -1; dj <= 1; dj++)
      for (long di = -1; di <= 1; di++) {
        long i = ((ci + di) % (long)g->nx + (long)g->nx) % (long)g->nx;
        long j = cj + dj;
        if (!periodic_y && (j < 0 || j >= (long)g->ny)) continue;
        j = (j % (long)g->ny + (long)g->ny) % (long)g->ny;
        for (long p = g->head[((size_t)k * g->ny + (size_t)j) * g->nx + (size_t)i];
             p >= 0; p = g->next[p]) {
          double dx = x - st->x[p], dy = y - st->y[p], dz = z - st->z[p];
          dx -= Lx * round(dx / Lx);
          if (periodic_y) dy -= Ly * round(dy / Ly);
          double rr = r + st->radius[p];
          if (dx * dx + dy * dy + dz * dz < rr * rr) return 1;
        }
      }
  }
  return 0;
}

static int cmp_desc(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x < y) - (x > y);
}

static int check_spec(const cr_dem_prepare_spec *s, cr_error *err) {
  if (s->grains < 1) return cr_error_set(err, CR_EINVAL, "grains", "must be >= 1");
  if (!(s->d_min_m > 0) || !(s->d_max_m >= s->d_min_m))
    return cr_error_set(err, CR_EINVAL, "diameter_m",
                        "need 0 < d_min <= d_max, got %g, %g", s->d_min_m,
                        s->d_max_m);
  if (!(s->L_x_m >= 2 * s->d_max_m) || !(s->L_y_m >= 2 * s->d_max_m))
    return cr_error_set(err, CR_EINVAL, "box",
                        "L_x and L_y must be at least 2 d_max");
  if (!(s->insert_packing_fraction > 0 && s->insert_packing_fraction < 0.6))
    return cr_error_set(err, CR_EINVAL, "insert_packing_fraction",
                        "must be in (0, 0.6)");
  if (!(s->density_kg_m3 > 0))
    return cr_error_set(err, CR_EINVAL, "density_kg_m3", "must be > 0");
  if (!(s->rough_wall_d >= 0 && s->rough_wall_d <= 5))
    return cr_error_set(err, CR_EINVAL, "rough_wall_d", "must be in [0, 5]");
  if (s->rough_wall_d > 0 && s->sim.side_walls.type == DEM_SIDE_WALLS_NONE)
    return cr_error_set(err, CR_EINVAL, "rough_wall_d",
                        "rough walls need the planes behind them (sim.side_walls)");
  return 0;
}

/* Tries between two looks at the cancel flag: an overlap test costs about
** a microsecond, so a cancel lands within milliseconds however many tries
** a crowded column needs. */
#define TRIES_PER_POLL 4096

/* The insertion's cancel poll: the run's context and the tries so far. */
typedef struct insert_poll {
  const cr_run_ctx *ctx;
  unsigned long tries;
} insert_poll;

static int insert_cancelled(insert_poll *poll) {
  return ++poll->tries % TRIES_PER_POLL == 0 && cr_run_cancelled(poll->ctx);
}

/* Places grain i (radius r) at a random free spot; raises *H on failure.
** Between side walls the centre stays in [r, L_y - r]: no grain starts
** inside a wall (periodic y draws the same numbers as before walls).
** 0 placed, -1 no room below zcap, -2 cancelled. */
static int place(const cr_dem_prepare_spec *s, dem_state *st, grid *g,
                 size_t i, double r, double *H, double zcap, uint64_t *rng,
                 insert_poll *poll) {
  double z0 = st->lo[2];
  int walls = s->sim.side_walls.type != DEM_SIDE_WALLS_NONE;
  for (;;) {
    for (size_t a = 0; a < s->max_attempts; a++) {
      if (insert_cancelled(poll)) return -2;
      double x = next_uniform(rng) * s->L_x_m;
      double y = walls ? r + next_uniform(rng) * (s->L_y_m - 2 * r)
                       : next_uniform(rng) * s->L_y_m;
      double z = z0 + r + next_uniform(rng) * fmax(0, *H - 2 * r);
      if (overlaps(g, st, s->L_x_m, s->L_y_m, !walls, x, y, z - z0, r)) continue;
      st->x[i] = x;
      st->y[i] = y;
      st->z[i] = z - z0; /* grid coordinates are relative to the floor */
      size_t c = cell_of(g, x, y, z - z0);
      g->next[i] = g->head[c];
      g->head[c] = (long)i;
      return 0;
    }
    *H *= 1.05;
    if (*H > zcap) return -1;
  }
}

int cr_dem_prepare_insert(const cr_dem_prepare_spec *s, const cr_run_ctx *ctx,
                          dem_state *st, cr_dem_prepare_report *rep, cr_error *err) {
  memset(rep, 0, sizeof *rep);
  if (check_spec(s, err) || dem_state_alloc(st, s->grains, err)) return -1;
  uint64_t rng = s->seed;
  double *d = malloc(sizeof(double) * s->grains), vol = 0;
  if (!d) return cr_error_set(err, CR_ENOMEM, "", "out of memory"), -1;
  for (size_t i = 0; i < s->grains; i++) {
    d[i] = s->d_min_m + (s->d_max_m - s->d_min_m) * next_uniform(&rng);
    vol += M_PI / 6 * d[i] * d[i] * d[i];
    rep->d_mean_m += d[i] / (double)s->grains;
  }
  qsort(d, s->grains, sizeof(double), cmp_desc);
  st->lo[0] = st->lo[1] = 0;
  st->hi[0] = s->L_x_m;
  st->hi[1] = s->L_y_m;
  st->lo[2] = s->sim.floor_z_m;
  double H = vol / (s->insert_packing_fraction * s->L_x_m * s->L_y_m);
  H = fmax(H, s->d_max_m);
  double zcap = 4 * H;
  grid g = {0};
  int nomem = grid_init(&g, s, zcap, s->grains) != 0, rc = nomem ? -1 : 0;
  insert_poll poll = {ctx, 0};
  size_t i = 0; /* after a failure: the failed grain's 1-based number */
  for (; rc == 0 && i < s->grains; i++) {
    st->radius[i] = d[i] / 2;
    st->mass[i] = dem_sphere_mass(st->radius[i], s->density_kg_m3);
    rc = place(s, st, &g, i, st->radius[i], &H, zcap, &rng, &poll);
  }
  for (size_t k = 0; rc == 0 && k < s->grains; k++) st->z[k] += st->lo[2];
  free(g.head);
  free(g.next);
  free(d);
  if (rc) {
    dem_state_free(st);
    if (nomem) return cr_error_set(err, CR_ENOMEM, "", "out of memory"), -1;
    if (rc == -2)
      return cr_error_set(err, CR_ECANCELLED, "", "cancelled while inserting grain %zu of %zu",
                          i, s->grains), -1;
    return cr_error_set(err, CR_EINVAL, "grains",
                        "%zu grains do not fit in the box even at 4x the "
                        "insertion height", s->grains), -1;
  }
  st->hi[2] = st->lo[2] + H + s->d_max_m;
  rep->insert_height_m = H;
  rep->insert_packing_fraction = vol / (H * s->L_x_m * s->L_y_m);
  return 0;
}

/* Rough side walls, built like the base: the settled grains whose centres
** lie within rough_wall_d d_mean of a plane freeze where they rest against
** it, a random one-grain-thick layer whose bumps are the grains' own size
** (the wall of Taberlet et al. 2003 and of the paper's Fig. S4 setup). */
static int in_rough_wall(const cr_dem_prepare_spec *s, const dem_state *st,
                         size_t i, double d_mean_m) {
  double t = s->rough_wall_d * d_mean_m;
  return s->rough_wall_d > 0 && (st->y[i] < st->lo[1] + t || st->y[i] > st->hi[1] - t);
}

static void freeze_base(const cr_dem_prepare_spec *s, dem_state *st,
                        cr_dem_prepare_report *rep) {
  double zb = st->lo[2] + s->base_height_d * rep->d_mean_m, top = st->lo[2];
  rep->frozen = rep->frozen_wall = 0;
  for (size_t i = 0; i < st->n; i++) {
    int wall = st->z[i] >= zb && in_rough_wall(s, st, i, rep->d_mean_m);
    st->type[i] = st->z[i] < zb || wall ? DEM_TYPE_FROZEN : DEM_TYPE_MOBILE;
    rep->frozen += st->type[i] == DEM_TYPE_FROZEN;
    rep->frozen_wall += wall;
    st->vx[i] = st->vy[i] = st->vz[i] = 0;
    st->wx[i] = st->wy[i] = st->wz[i] = 0;
    top = fmax(top, st->z[i] + st->radius[i]);
  }
  rep->layer_top_m = top;
  st->hi[2] = fmax(st->hi[2], top + s->d_max_m);
}

static double ke_per_grain(const dem_sim *sim, size_t n) {
  dem_energy e;
  dem_sim_energy(sim, &e);
  return (e.kinetic_J + e.rotational_J) / (double)(n ? n : 1);
}

/* The checkpoint records which preparation it belongs to, so that a file
** left by another spec is never continued: a hash (FNV-1a) of every input
** that shapes the packing.  Threads are left out: another count continues
** correctly, only not bit for bit (dem.h). */
static uint64_t fnv1a(uint64_t h, const void *p, size_t n) {
  const unsigned char *b = p;
  for (size_t i = 0; i < n; i++) h = (h ^ b[i]) * 0x100000001b3ULL;
  return h;
}

static long long spec_hash(const cr_dem_prepare_spec *s) {
  const dem_contact_params *c = &s->sim.contact;
  double d[] = {s->d_min_m, s->d_max_m, s->density_kg_m3, s->L_x_m, s->L_y_m,
                s->insert_packing_fraction, s->settle_s, s->ke_ratio,
                s->base_height_d, s->sim.timestep_s, s->sim.timestep_fraction,
                s->sim.gravity_m_s2, s->sim.skin_m, s->sim.floor_z_m, c->E_Pa,
                c->poisson, c->friction, c->restitution, c->tangential_damping};
  long long k[] = {(long long)s->grains, (long long)s->max_attempts,
                   s->check_every, (long long)s->seed, (long long)c->damping,
                   c->limit_damping, s->sim.sort_every};
  uint64_t h = fnv1a(0xcbf29ce484222325ULL, d, sizeof d);
  h = fnv1a(h, k, sizeof k);
  /* only with walls, so a periodic preparation keeps its tag */
  if (s->sim.side_walls.type != DEM_SIDE_WALLS_NONE) {
    double w[] = {(double)s->sim.side_walls.type, s->sim.side_walls.friction,
                  s->rough_wall_d};
    h = fnv1a(h, w, sizeof w);
  }
  return (long long)h;
}

static int tag_write(void *user, hid_t g, cr_error *err) {
  if (cr_h5_attr_int(g, "prepare_spec_hash", *(const long long *)user))
    return cr_error_set(err, CR_EIO, "", "prepare checkpoint: attribute write failed");
  return 0;
}

static int tag_read(void *user, hid_t g, cr_error *err) {
  long long got = 0;
  if (cr_h5_read_attr_int(g, "prepare_spec_hash", &got) || got != *(const long long *)user)
    return cr_error_set(err, CR_EINVAL, "", "prepare checkpoint: another preparation's");
  return 0;
}

/* Checkpointing of the settling loop when ctx names a directory. */
typedef struct prep_ckpt {
  char path[4096];
  double interval_s, last_s;
  long long tag;  /* spec_hash */
} prep_ckpt;

static int ckpt_init(const cr_dem_prepare_spec *s, const cr_run_ctx *ctx,
                     prep_ckpt *c) {
  if (!ctx || !ctx->checkpoint_dir || !ctx->checkpoint_dir[0]) return 0;
  int w = snprintf(c->path, sizeof c->path, "%s/" CR_DEM_PREPARE_CHECKPOINT,
                   ctx->checkpoint_dir);
  if (w < 0 || (size_t)w >= sizeof c->path) return 0;
  c->interval_s = ctx->checkpoint_interval_s;
  c->last_s = cr_mono_s();
  c->tag = spec_hash(s);
  return 1;
}

static int ckpt_write(const dem_sim *sim, prep_ckpt *c, cr_error *err) {
  dem_checkpoint_hook hook = {tag_write, tag_read, &c->tag};
  c->last_s = cr_mono_s();
  return dem_checkpoint_write(sim, c->path, &hook, err) ? err->code : 0;
}

/* Rains and relaxes until the kinetic-energy test passes or time runs out.
** Chunks end on multiples of check_every steps, so a run resumed from a
** checkpoint (written between chunks, or at a cancel) tests the kinetic
** energy at the same steps as an uninterrupted one and ends identically. */
static int settle(const cr_dem_prepare_spec *s, const cr_run_ctx *ctx,
                  dem_sim *sim, prep_ckpt *ck, cr_dem_prepare_report *rep,
                  cr_error *err) {
  double g = s->sim.gravity_m_s2 > 0 ? s->sim.gravity_m_s2 : 9.81;
  double t_fall = sqrt(2 * rep->insert_height_m / g);
  double m_mean = dem_sphere_mass(rep->d_mean_m / 2, s->density_kg_m3);
  rep->ke_threshold_J = s->ke_ratio * m_mean * g * rep->d_mean_m;
  size_t n = dem_sim_state(sim)->n;
  long long every = s->check_every > 0 ? s->check_every : 1000;
  for (;;) {
    long chunk = (long)(every - dem_sim_step(sim) % every);
    int rc = dem_sim_run(sim, chunk, NULL, ctx, err);
    if (rc == CR_ECANCELLED && ck->path[0]) {
      cr_error saved = *err;
      if (ckpt_write(sim, ck, err) != 0) cr_error_clear(err);
      *err = saved;
    }
    if (rc) return rc;
    double t = dem_sim_time_s(sim);
    rep->ke_per_grain_J = ke_per_grain(sim, n);
    cr_run_progress(ctx, fmin(1.0, t / s->settle_s), "prepare: settling");
    if (t >= t_fall && rep->ke_per_grain_J < rep->ke_threshold_J) {
      rep->reached_ke = 1;
      break;
    }
    if (t >= s->settle_s) break;
    /* only where the loop goes on: a resumed run starts with a new chunk */
    if (ck->path[0] && cr_mono_s() - ck->last_s >= ck->interval_s &&
        (rc = ckpt_write(sim, ck, err)) != 0)
      return rc;
  }
  rep->steps = dem_sim_step(sim);
  rep->settle_time_s = dem_sim_time_s(sim);
  return 0;
}

int cr_dem_prepare(const cr_dem_prepare_spec *s, const cr_run_ctx *ctx,
                   dem_state *out, cr_dem_prepare_report *rep, cr_error *err) {
  memset(out, 0, sizeof *out);
  dem_state st;
  if (cr_dem_prepare_insert(s, ctx, &st, rep, err)) return err->code;
  dem_params p = s->sim;
  p.theta_deg = 0;
  p.perturbation_m = 0;
  p.floor_wall = 1; /* nothing holds the grains up before the base exists */
  prep_ckpt ck = {0};
  dem_sim *sim = NULL;
  if (ckpt_init(s, ctx, &ck) && access(ck.path, F_OK) == 0) {
    dem_checkpoint_hook hook = {tag_write, tag_read, &ck.tag};
    sim = dem_checkpoint_read(ck.path, p.threads, &hook, err);
    if (!sim) cr_error_clear(err); /* unusable (another build?): start over */
  }
  /* resumed: the inserted grains were only needed for the report's
  ** insertion figures (column height, fraction, d_mean) */
  if (sim) dem_state_free(&st);
  else if (!(sim = dem_sim_create(&p, &st, err)))
    return err->code;
  int rc = settle(s, ctx, sim, &ck, rep, err);
  if (rc) {
    dem_sim_destroy(sim);
    return rc;
  }
  dem_sim_release_state(sim, out);
  freeze_base(s, out, rep);
  return 0;
}

int cr_dem_prepare_write(const dem_state *s, const char *h5_path,
                         const char *data_path, cr_error *err) {
  if (h5_path && dem_packing_write_h5(h5_path, s, err)) return err->code;
  if (data_path &&
      dem_lammps_data_write(data_path, s, "creepd prepared packing", err))
    return err->code;
  return 0;
}
