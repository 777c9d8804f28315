/*
** neighbor: cell binning, spatial sort and the Verlet half list with skin
** (dem_internal.h).
**
** A pair (i, j) enters the list when |x_i - x_j'| <= R_i + R_j + skin for the
** periodic image j' of j in x and y (in x only with side walls, where y is
** bounded: no y image is made and no grain wraps in y); the list is rebuilt when some grain
** has moved more than skin/2 since the last build (sim.c decides), which is
** LAMMPS's `neigh_modify delay 0 every 1 check yes` and is exact for any
** radii.  Cells are at least 2 R_max + skin wide, so 13 upper neighbour
** cells plus the own cell see every pair exactly once; x and y wrap with an
** image code per entry, z is open (cells span the grains' z range).
** Whether y is periodic changes only the rare wrap branches of the
** rebuild, never a per-step loop.
** Pairs of two frozen grains are left out: their forces are discarded.
**
** Contact history survives a rebuild: the touching pairs of the old list
** are filed under both grains with the partner's id (i's view +xi, j's
** view -xi, as LAMMPS's fix NEIGH_HISTORY does) and looked up by id.
*/
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dem_internal.h"
#include "free_all.h"

#define MAX_CELLS_PER_GRAIN 8

static int grow(void **p, size_t *cap, size_t need, size_t elsize) {
  if (need <= *cap) return 0;
  size_t c = *cap ? *cap : 64;
  while (c < need) c *= 2;
  void *q = realloc(*p, c * elsize);
  if (!q) return -1;
  *p = q;
  *cap = c;
  return 0;
}

void dem_nlist_free(dem_nlist *nl) {
  CR_FREE_ALL(nl->first, nl->jn, nl->shift, nl->touch, nl->hist, nl->gap,
              nl->row_end, nl->next_gap, nl->xhold, nl->yhold, nl->zhold,
              nl->cell_of, nl->cell_start, nl->cell_atoms);
  memset(nl, 0, sizeof *nl);
}

/* Domain::pbc of LAMMPS: at most one period per rebuild, as there; y only
** when it is periodic (with side walls it is a fixed boundary). */
static void wrap_positions(dem_state *s, int wrap_y) {
  double lo0 = s->lo[0], hi0 = s->hi[0], lo1 = s->lo[1], hi1 = s->hi[1];
  double px = hi0 - lo0, py = hi1 - lo1;
  for (size_t i = 0; i < s->n; i++) {
    if (s->x[i] < lo0) {
      s->x[i] += px;
      s->ix[i]--;
    }
    if (s->x[i] >= hi0) {
      s->x[i] -= px;
      s->x[i] = s->x[i] > lo0 ? s->x[i] : lo0;
      s->ix[i]++;
    }
    if (!wrap_y) continue;
    if (s->y[i] < lo1) {
      s->y[i] += py;
      s->iy[i]--;
    }
    if (s->y[i] >= hi1) {
      s->y[i] -= py;
      s->y[i] = s->y[i] > lo1 ? s->y[i] : lo1;
      s->iy[i]++;
    }
  }
}

/* The domain a run's grains stay in: after wrap_positions, x (and y when
** periodic) within the box (a grain still outside moved more than one
** period since the last build, though a build follows every skin/2 of
** motion: the run blew up); y between the side walls give or take one
** width; z from one box height below the floor to DEM_DOMAIN_Z_HEIGHTS box
** heights above its top.  Outside it the run ends, naming the grain and
** the step, rather than shifting it back period by period (a grain at
** 1e15 m took ~1e17 shifts, and its image count overflowed). */
#define DEM_DOMAIN_Z_HEIGHTS 100.0
static int check_domain(const dem_sim *sim, cr_error *err) {
  const dem_state *s = &sim->s;
  double ly = s->hi[1] - s->lo[1], lz = s->hi[2] - s->lo[2];
  double ylo = sim->periodic_y ? s->lo[1] : s->lo[1] - ly;
  double yhi = sim->periodic_y ? s->hi[1] : s->hi[1] + ly;
  double zlo = s->lo[2] - lz, zhi = s->hi[2] + DEM_DOMAIN_Z_HEIGHTS * lz;
  for (size_t i = 0; i < s->n; i++) {
    double p[3] = {s->x[i], s->y[i], s->z[i]};
    double lo[3] = {s->lo[0], ylo, zlo}, hi[3] = {s->hi[0], yhi, zhi};
    for (int k = 0; k < 3; k++)
      if (!(p[k] >= lo[k] && p[k] <= hi[k]))
        return cr_error_set(err, CR_ENOSTEADY, "",
                            "grain %lld left the box at step %lld: %c = %g m, outside "
                            "[%g, %g] m (the run blew up; time step too large for the "
                            "modulus?)",
                            s->id[i], sim->rebuild_step, "xyz"[k], p[k], lo[k], hi[k]);
  }
  return 0;
}

static int clampi(int v, int lo, int hi) { return v < lo ? lo : v > hi ? hi : v; }

/* Cells are numbered x fastest, then y, then z, as LAMMPS bins them.
** (z fastest, which keeps vertical neighbours closer in a thin layer,
** measured no faster at 32,000 grains.) */
static inline int cell_index(const dem_nlist *nl, int cx, int cy, int cz) {
  return (cz * nl->ncy + cy) * nl->ncx + cx;
}

static int setup_cells(dem_sim *sim, cr_error *err) {
  dem_state *s = &sim->s;
  dem_nlist *nl = &sim->nl;
  double cut = sim->cutoff_max;
  double lx = s->hi[0] - s->lo[0], ly = s->hi[1] - s->lo[1];
  nl->ncx = dem_cells_across(lx, cut);
  nl->ncy = dem_cells_across(ly, cut);
  /* a periodic direction needs two cells, or a pair would meet twice;
  ** a bounded y (side walls) one */
  int ncy_min = sim->periodic_y ? 2 : 1;
  if (nl->ncx < 2 || nl->ncy < ncy_min)
    return cr_error_set(err, CR_EINVAL, "params.packing",
                        "box %g x %g m is narrower than %s = %g m in x or y",
                        lx, ly, "2 (2 R_max + skin)", 2 * cut);
  nl->cell_x = lx / nl->ncx;
  nl->cell_y = ly / nl->ncy;
  double zmin = INFINITY, zmax = -INFINITY;
  for (size_t i = 0; i < s->n; i++) {
    if (s->z[i] < zmin) zmin = s->z[i];
    if (s->z[i] > zmax) zmax = s->z[i];
  }
  if (s->n == 0) zmin = zmax = 0;
  if (!isfinite(zmin) || !isfinite(zmax))
    return cr_error_set(err, CR_ENOSTEADY, "",
                        "grain positions are not finite (the run blew up; "
                        "time step too large for the modulus?)");
  double zspan = zmax - zmin;
  long ncz = (long)floor(zspan / cut) + 1;
  long limit = (long)(MAX_CELLS_PER_GRAIN * (s->n + 64)) /
               ((long)nl->ncx * nl->ncy);
  if (limit < 1) limit = 1;
  if (ncz > limit) ncz = limit; /* far-flung grains share the top cell */
  nl->ncz = (int)ncz;
  nl->cell_z = cut;
  nl->zlo = zmin;
  size_t ncell = (size_t)nl->ncx * nl->ncy * nl->ncz;
  if (grow((void **)&nl->cell_start, &nl->cap_cells, ncell + 1, sizeof(int)) ||
      grow((void **)&nl->cell_of, &nl->cap_cell_of, s->n + 1, sizeof(int)))
    return cr_error_set(err, CR_ENOMEM, "", "out of memory (cells)");
  for (size_t i = 0; i < s->n; i++) {
    int cx = clampi((int)((s->x[i] - s->lo[0]) / nl->cell_x), 0, nl->ncx - 1);
    int cy = clampi((int)((s->y[i] - s->lo[1]) / nl->cell_y), 0, nl->ncy - 1);
    double fz = (s->z[i] - zmin) / cut;
    int cz = fz >= nl->ncz ? nl->ncz - 1 : clampi((int)fz, 0, nl->ncz - 1);
    nl->cell_of[i] = cell_index(nl, cx, cy, cz);
  }
  return 0;
}

/* Counting sort of grain slots by cell: cell_start, and cell_atoms in
** ascending slot order within a cell. */
static int bin_grains(dem_sim *sim, cr_error *err) {
  dem_nlist *nl = &sim->nl;
  size_t n = sim->s.n, ncell = (size_t)nl->ncx * nl->ncy * nl->ncz;
  if (grow((void **)&nl->cell_atoms, &nl->cap_cell_atoms, n + 1, sizeof(int)))
    return cr_error_set(err, CR_ENOMEM, "", "out of memory (bins)");
  memset(nl->cell_start, 0, (ncell + 1) * sizeof(int));
  for (size_t i = 0; i < n; i++) nl->cell_start[nl->cell_of[i] + 1]++;
  for (size_t c = 0; c < ncell; c++) nl->cell_start[c + 1] += nl->cell_start[c];
  int *fill = malloc((ncell + 1) * sizeof(int));
  if (!fill) return cr_error_set(err, CR_ENOMEM, "", "out of memory (bins)");
  memcpy(fill, nl->cell_start, (ncell + 1) * sizeof(int));
  for (size_t i = 0; i < n; i++) nl->cell_atoms[fill[nl->cell_of[i]]++] = (int)i;
  free(fill);
  return 0;
}

/* Reorders every per-grain array by perm (new slot k <- old slot perm[k]). */
static int permute_grains(dem_sim *sim, const int *perm, cr_error *err) {
  dem_state *s = &sim->s;
  size_t n = s->n, count;
  const dem_field *fields = dem_state_fields(&count);
  void *tmp = malloc((n ? n : 1) * 6 * sizeof(double));
  if (!tmp) return cr_error_set(err, CR_ENOMEM, "", "out of memory (sort)");
  for (size_t k = 0; k < count; k++) {
    char *a = *dem_state_field_ptr(s, &fields[k]);
    size_t sz = fields[k].size;
    for (size_t i = 0; i < n; i++)
      memcpy((char *)tmp + i * sz, a + (size_t)perm[i] * sz, sz);
    memcpy(a, tmp, n * sz);
  }
#define PERMUTE(arr, width, type)                                          \
  do {                                                                     \
    if (arr) {                                                             \
      for (size_t i = 0; i < n; i++)                                       \
        memcpy((type *)tmp + i * (width), (arr) + (size_t)perm[i] * (width), \
               (width) * sizeof(type));                                    \
      memcpy((arr), tmp, n * (width) * sizeof(type));                      \
    }                                                                      \
  } while (0)
  PERMUTE(s->virial, 6, double);
  for (int q = 0; q < sim->nwalls; q++) {
    dem_wall *w = &sim->walls[sim->wall_on[q]];
    PERMUTE(w->hist, 3, double);
    PERMUTE(w->touch, 1, unsigned char);
  }
  PERMUTE(sim->frozen, 1, unsigned char);
#undef PERMUTE
  free(tmp);
  return 0;
}

/* History of the old list, filed by grain (new slots) and partner id. */
typedef struct partners {
  int *start;          /* n + 1 */
  long long *id;
  double *h;           /* 3 per entry */
} partners;

static void partners_free(partners *pt) {
  free(pt->start);
  free(pt->id);
  free(pt->h);
}

static int collect_partners(dem_sim *sim, const int *old_to_new, partners *pt,
                            cr_error *err) {
  dem_nlist *nl = &sim->nl;
  size_t n = sim->s.n;
  memset(pt, 0, sizeof *pt);
  pt->start = calloc(n + 1, sizeof(int));
  if (!pt->start) return cr_error_set(err, CR_ENOMEM, "", "out of memory");
  size_t nold = nl->n == n && nl->first ? n : 0, total = 0;
  for (size_t a = 0; a < nold; a++)
    for (int p = nl->first[a]; p < nl->first[a + 1]; p++)
      if (nl->touch[p]) {
        pt->start[old_to_new[a] + 1]++;
        pt->start[old_to_new[nl->jn[p]] + 1]++;
        total += 2;
      }
  for (size_t i = 0; i < n; i++) pt->start[i + 1] += pt->start[i];
  pt->id = malloc((total + 1) * sizeof *pt->id);
  pt->h = malloc((3 * total + 1) * sizeof *pt->h);
  int *fill = malloc((n + 1) * sizeof(int));
  if (!pt->id || !pt->h || !fill) {
    free(fill);
    partners_free(pt);
    return cr_error_set(err, CR_ENOMEM, "", "out of memory (history)");
  }
  memcpy(fill, pt->start, (n + 1) * sizeof(int));
  const long long *id = sim->s.id; /* already in new order */
  for (size_t a = 0; a < nold; a++)
    for (int p = nl->first[a]; p < nl->first[a + 1]; p++) {
      if (!nl->touch[p]) continue;
      int A = old_to_new[a], B = old_to_new[nl->jn[p]];
      const double *h = nl->hist + 3 * (size_t)p;
      int ea = fill[A]++, eb = fill[B]++;
      pt->id[ea] = id[B];
      pt->id[eb] = id[A];
      for (int k = 0; k < 3; k++) {
        pt->h[3 * ea + k] = h[k];
        pt->h[3 * eb + k] = -h[k];
      }
    }
  free(fill);
  return 0;
}

typedef struct offset {
  int dx, dy, dz;
} offset;

/* The 13 neighbour cells "above" a cell in (dz, dy, dx) order. */
static const offset upper[13] = {
    {1, 0, 0},  {-1, 1, 0}, {0, 1, 0},  {1, 1, 0},  {-1, -1, 1},
    {0, -1, 1}, {1, -1, 1}, {-1, 0, 1}, {0, 0, 1},  {1, 0, 1},
    {-1, 1, 1}, {0, 1, 1},  {1, 1, 1}};

static int push_pair(dem_nlist *nl, int j, int code, double gap) {
  if (nl->npairs + 1 > nl->cap_pairs) {
    size_t c = nl->cap_pairs ? 2 * nl->cap_pairs : 1024;
    int *jn = realloc(nl->jn, c * sizeof *jn);
    if (jn) nl->jn = jn;
    unsigned char *sh = realloc(nl->shift, c);
    if (sh) nl->shift = sh;
    unsigned char *to = realloc(nl->touch, c);
    if (to) nl->touch = to;
    double *h = realloc(nl->hist, 3 * c * sizeof *h);
    if (h) nl->hist = h;
    double *g = realloc(nl->gap, c * sizeof *g);
    if (g) nl->gap = g;
    if (!jn || !sh || !to || !h || !g) return -1;
    nl->cap_pairs = c;
  }
  nl->jn[nl->npairs] = j;
  nl->shift[nl->npairs] = (unsigned char)code;
  nl->gap[nl->npairs] = gap;
  nl->npairs++;
  return 0;
}

/* Insertion sort of one row by gap (rows are short). */
static void sort_row_by_gap(dem_nlist *nl, int p0, int p1) {
  for (int p = p0 + 1; p < p1; p++) {
    double g = nl->gap[p];
    int j = nl->jn[p];
    unsigned char sh = nl->shift[p];
    int q = p - 1;
    while (q >= p0 && nl->gap[q] > g) {
      nl->gap[q + 1] = nl->gap[q];
      nl->jn[q + 1] = nl->jn[q];
      nl->shift[q + 1] = nl->shift[q];
      q--;
    }
    nl->gap[q + 1] = g;
    nl->jn[q + 1] = j;
    nl->shift[q + 1] = sh;
  }
}

static int build_list(dem_sim *sim, cr_error *err) {
  dem_state *s = &sim->s;
  dem_nlist *nl = &sim->nl;
  size_t n = s->n;
  double skin = sim->p.skin_m;
  if (grow((void **)&nl->first, &nl->cap_first, n + 1, sizeof(int)))
    return cr_error_set(err, CR_ENOMEM, "", "out of memory (list)");
  nl->npairs = 0;
  int ncx = nl->ncx, ncy = nl->ncy, ncz = nl->ncz, wrap_y = sim->periodic_y;
  for (size_t i = 0; i < n; i++) {
    nl->first[i] = (int)nl->npairs;
    int c = nl->cell_of[i];
    int cx = c % ncx, cy = (c / ncx) % ncy, cz = c / (ncx * ncy);
    double xi = s->x[i], yi = s->y[i], zi = s->z[i], ri = s->radius[i];
    int fi = sim->frozen[i];
    for (int o = -1; o < 13; o++) {
      int dx = o < 0 ? 0 : upper[o].dx, dy = o < 0 ? 0 : upper[o].dy;
      int dz = o < 0 ? 0 : upper[o].dz;
      int nz = cz + dz;
      if (nz >= ncz) continue;
      int nx = cx + dx, ny = cy + dy, sx = 0, sy = 0;
      if (nx < 0) { nx += ncx; sx = -1; }
      if (nx >= ncx) { nx -= ncx; sx = 1; }
      if (ny < 0) {
        if (!wrap_y) continue;
        ny += ncy;
        sy = -1;
      }
      if (ny >= ncy) {
        if (!wrap_y) continue;
        ny -= ncy;
        sy = 1;
      }
      int code = (sx + 1) * 3 + (sy + 1);
      int nc = cell_index(nl, nx, ny, nz);
      double ox = sim->shift_x[code], oy = sim->shift_y[code];
      for (int q = nl->cell_start[nc]; q < nl->cell_start[nc + 1]; q++) {
        int j = nl->cell_atoms[q];
        if (o < 0 && j <= (int)i) continue;
        if (fi && sim->frozen[j]) continue;
        double delx = xi - (s->x[j] + ox), dely = yi - (s->y[j] + oy);
        double delz = zi - s->z[j];
        double rsq = delx * delx + dely * dely + delz * delz;
        double cut = ri + s->radius[j] + skin;
        if (rsq <= cut * cut &&
            push_pair(nl, j, code, sqrt(rsq) - (ri + s->radius[j])))
          return cr_error_set(err, CR_ENOMEM, "", "out of memory (list)");
      }
    }
    sort_row_by_gap(nl, nl->first[i], (int)nl->npairs);
  }
  nl->first[n] = (int)nl->npairs;
  nl->n = n;
  return 0;
}

/* A pair not touching at the build positions gets zero history, as the
** force evaluation that follows a LAMMPS rebuild (at the same positions)
** gives it; so a pair that the screen skips never holds stale history. */
static int touching_now(const dem_sim *sim, size_t i, int p) {
  const dem_state *s = &sim->s;
  int j = sim->nl.jn[p];
  unsigned c = sim->nl.shift[p];
  double dx = s->x[i] - (s->x[j] + sim->shift_x[c]);
  double dy = s->y[i] - (s->y[j] + sim->shift_y[c]);
  double dz = s->z[i] - s->z[j];
  double rs = s->radius[i] + s->radius[j];
  return dx * dx + dy * dy + dz * dz < rs * rs;
}

static void restore_history(dem_sim *sim, const partners *pt) {
  dem_nlist *nl = &sim->nl;
  const long long *id = sim->s.id;
  for (size_t i = 0; i < nl->n; i++)
    for (int p = nl->first[i]; p < nl->first[i + 1]; p++) {
      long long want = id[nl->jn[p]];
      double *h = nl->hist + 3 * (size_t)p;
      nl->touch[p] = 0;
      h[0] = h[1] = h[2] = 0.0;
      if (!touching_now(sim, i, p)) continue;
      for (int e = pt->start[i]; e < pt->start[i + 1]; e++)
        if (pt->id[e] == want) {
          nl->touch[p] = 1;
          memcpy(h, pt->h + 3 * (size_t)e, 3 * sizeof *h);
          break;
        }
    }
}

/* row_end and next_gap, one per row. */
static int grow_screen(dem_nlist *nl, size_t n) {
  if (nl->cap_row_end >= n + 1) return 0;
  int *e = realloc(nl->row_end, (n + 1) * sizeof *e);
  if (e) nl->row_end = e;
  double *g = realloc(nl->next_gap, (n + 1) * sizeof *g);
  if (g) nl->next_gap = g;
  if (!e || !g) return -1;
  nl->cap_row_end = n + 1;
  return 0;
}

static int rebuild(dem_sim *sim, int sort, cr_error *err) {
  dem_state *s = &sim->s;
  dem_nlist *nl = &sim->nl;
  size_t n = s->n;
  wrap_positions(s, sim->periodic_y);
  if (check_domain(sim, err)) return -1;
  dem_neighbor_set_shifts(sim);
  if (setup_cells(sim, err)) return -1;
  int *perm = NULL, *old_to_new = malloc((n + 1) * sizeof(int));
  if (!old_to_new) return cr_error_set(err, CR_ENOMEM, "", "out of memory");
  for (size_t i = 0; i < n; i++) old_to_new[i] = (int)i;
  if (sort) {
    if (bin_grains(sim, err)) goto fail;
    perm = malloc((n + 1) * sizeof(int));
    if (!perm) {
      cr_error_set(err, CR_ENOMEM, "", "out of memory (sort)");
      goto fail;
    }
    memcpy(perm, nl->cell_atoms, n * sizeof(int));
    for (size_t k = 0; k < n; k++) old_to_new[perm[k]] = (int)k;
    if (permute_grains(sim, perm, err)) goto fail;
    int *cells = malloc((n + 1) * sizeof(int));
    if (!cells) {
      cr_error_set(err, CR_ENOMEM, "", "out of memory (sort)");
      goto fail;
    }
    for (size_t k = 0; k < n; k++) cells[k] = nl->cell_of[perm[k]];
    memcpy(nl->cell_of, cells, n * sizeof(int));
    free(cells);
    sim->sort_count++;
  }
  partners pt;
  if (collect_partners(sim, old_to_new, &pt, err)) goto fail;
  if (bin_grains(sim, err) || build_list(sim, err)) {
    partners_free(&pt);
    goto fail;
  }
  restore_history(sim, &pt);
  partners_free(&pt);
  if (grow_screen(nl, n)) {
    cr_error_set(err, CR_ENOMEM, "", "out of memory");
    goto fail;
  }
  dem_screen_reset(nl);
  if (grow((void **)&nl->xhold, &nl->cap_hold, n + 1, sizeof(double))) {
    cr_error_set(err, CR_ENOMEM, "", "out of memory");
    goto fail;
  }
  size_t cap = nl->cap_hold;
  double *yh = realloc(nl->yhold, cap * sizeof(double));
  if (yh) nl->yhold = yh;
  double *zh = realloc(nl->zhold, cap * sizeof(double));
  if (zh) nl->zhold = zh;
  if (!yh || !zh) {
    cr_error_set(err, CR_ENOMEM, "", "out of memory");
    goto fail;
  }
  memcpy(nl->xhold, s->x, n * sizeof(double));
  memcpy(nl->yhold, s->y, n * sizeof(double));
  memcpy(nl->zhold, s->z, n * sizeof(double));
  free(perm);
  free(old_to_new);
  sim->rebuild_count++;
  if (dem_partition(sim)) {
    cr_error_set(err, CR_ENOMEM, "", "out of memory (screen)");
    return -1;
  }
  dem_sim_refresh_packed(sim, 0, n);
  dem_sim_refresh_kicks(sim, 0, n);
  memset(sim->disp_sq, 0, n * sizeof(double));
  for (int t = 0; t < sim->nthreads; t++)
    sim->workers[t].reach_sq = sim->workers[t].max_disp_sq = 0.0;
  return 0;
fail:
  free(perm);
  free(old_to_new);
  return -1;
}

void dem_neighbor_set_shifts(dem_sim *sim) {
  const dem_state *s = &sim->s;
  double lx = s->hi[0] - s->lo[0];
  double ly = sim->periodic_y ? s->hi[1] - s->lo[1] : 0.0;
  for (int code = 0; code < 9; code++) {
    sim->shift_x[code] = (code / 3 - 1) * lx;
    sim->shift_y[code] = (code % 3 - 1) * ly;
  }
}

/* A failed rebuild (out of memory) leaves a list that no longer matches
** the state (rows half rewritten, grains re-sorted): it is marked unusable,
** so that nothing reads it, and the next run starts with a fresh build,
** without the old history. */
int dem_neighbor_rebuild(dem_sim *sim, int sort, cr_error *err) {
  if (rebuild(sim, sort, err) == 0) return 0;
  sim->nl.n = sim->nl.npairs = 0;
  sim->need_rebuild = sim->need_setup = 1;
  return -1;
}

/* Cost of evaluating row i, in units of one screened entry: the row
** itself, the entries the gap screen will read (those within a quarter skin
** at the build: the screen's reach grows from 0 to about a skin before the
** next build) and the contacts, each about CONTACT_COST screens (a contact
** is a chain of five square roots and divisions; measured at 8,064 grains:
** the contact kernel takes twice the screen's time for a quarter of its
** entries).  Weighting by list entries alone gave the thread holding the
** dense base twice the contact work of the other. */
#define CONTACT_COST 8
static size_t row_cost(const dem_nlist *nl, size_t i, double near_m) {
  size_t cost = 2;
  for (int p = nl->first[i]; p < nl->first[i + 1]; p++)
    cost += (nl->gap[p] <= near_m) + CONTACT_COST * (nl->gap[p] < 0.0);
  return cost;
}

int dem_partition(dem_sim *sim) {
  size_t n = sim->s.n;
  int T = sim->nthreads;
  const dem_nlist *nl = &sim->nl;
  double near_m = 0.25 * sim->p.skin_m;
  size_t total = 0;
  for (size_t i = 0; i < n; i++) total += row_cost(nl, i, near_m);
  size_t rows[DEM_THREADS_MAX + 1], i = 0, done = 0;
  rows[0] = 0;
  for (int t = 0; t < T; t++) {
    size_t target = total * (size_t)(t + 1) / (size_t)T;
    for (; i < n; i++) {
      size_t c = row_cost(nl, i, near_m);
      if (done + c > target) break;
      done += c;
    }
    rows[t + 1] = t == T - 1 ? n : i;
  }
  return dem_partition_set(sim, rows);
}

int dem_partition_set(dem_sim *sim, const size_t *rows) {
  size_t n = sim->s.n;
  int T = sim->nthreads;
  for (int t = 0; t < T; t++) {
    dem_worker *w = &sim->workers[t];
    w->a0 = n * (size_t)t / (size_t)T;
    w->a1 = n * (size_t)(t + 1) / (size_t)T;
    w->p0 = rows[t];
    w->p1 = rows[t + 1];
  }
  dem_sim_index_walls(sim);
  return dem_screen_size(sim);
}
