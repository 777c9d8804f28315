/*
** screen: which neighbour-list entries the force loop looks at.
**
** The list holds every pair within the skin at the build, but a pair whose
** gap at the build (|x_i - x_j| - R_i - R_j) exceeds what its two grains
** can have moved since cannot touch.  Rows are sorted by that gap, so row i
** needs looking at only up to the first entry whose gap exceeds
** sqrt(disp_sq[i]) + reach (reach: the team's largest displacement since
** the build, plus a margin).  Each row's looked-at part, first[i] to
** row_end[i], only grows until the next build.
**
** Each thread keeps the looked-at entries of its rows as one flat list of
** candidates, in row order, so the force loop runs without a branch per
** row (the variable trip counts of two or three entries per row cost a
** mispredicted branch on most rows).  The list is remade only when rows
** grow.  When one row is due, every row of the thread is extended to twice
** its present reach plus a small margin, so that the team-wide reach, which
** dominates, has to double before any row is due again: the thread then
** regathers a few times between builds.  (Growing only the due rows made
** some row due every few steps, and each time the whole list was
** regathered: 297 times in 1,200 steps at 32,000 grains, against 2 now.)
**
** Which non-touching entries are candidates never changes a result: the
** force loop takes the touching ones in (row, entry) order, whatever else
** the list holds.
*/
#include <math.h>
#include <stdlib.h>

#include "dem_internal.h"

/* Extension beyond twice the reach, in skins: keeps rows whose reach is
** still ~0 right after a build from growing on every step. */
#define GROW_MARGIN_SKINS (1.0 / 64.0)

void dem_screen_reset(dem_nlist *nl) {
  for (size_t i = 0; i < nl->n; i++) {
    nl->row_end[i] = nl->first[i];
    nl->next_gap[i] =
        nl->first[i] < nl->first[i + 1] ? nl->gap[nl->first[i]] : INFINITY;
  }
}

/* True if some row of [a, b) may need to grow: a superset of the exact test
** next_gap <= sqrt(disp_sq) + reach, without the square roots (for t > 0,
** t <= sqrt(d) iff t * t <= d). */
static int any_row_due(const double *restrict next_gap,
                       const double *restrict disp_sq, size_t a, size_t b,
                       double reach) {
  int due = 0;
  for (size_t i = a; i < b; i++) {
    double t = next_gap[i] - reach;
    due |= (t <= 0.0) | (t * t <= disp_sq[i]);
  }
  return due;
}

/* Extends every row of [a, b) that ends short of twice its reach plus the
** margin (called when one is due); returns whether any grew. */
static int grow_rows(dem_nlist *nl, const double *disp_sq, size_t a, size_t b,
                     double reach, double margin) {
  int grew = 0;
  for (size_t i = a; i < b; i++) {
    double cut = 2.0 * (sqrt(disp_sq[i]) + reach) + margin;
    if (nl->next_gap[i] > cut) continue;
    int p = nl->row_end[i], end = nl->first[i + 1];
    while (p < end && nl->gap[p] <= cut) p++;
    nl->row_end[i] = p;
    nl->next_gap[i] = p < end ? nl->gap[p] : INFINITY;
    grew = 1;
  }
  return grew;
}

/* Rows of up to GATHER_WIDE screened entries (most rows: two or three)
** are copied with a fixed number of stores, past their end into the slack
** that dem_screen_size leaves, so the copy has no data-dependent branch;
** in flowing layers rows grow on most steps and this runs as often as the
** force loop. */
#define GATHER_WIDE 4

static void gather_candidates(const dem_nlist *nl, dem_worker *w) {
  int *restrict cp = w->cand_p, *restrict ci = w->cand_i;
  const int *restrict first = nl->first, *restrict row_end = nl->row_end;
  size_t k = 0;
  for (size_t i = w->p0; i < w->p1; i++) {
    int p0 = first[i], len = row_end[i] - p0;
    if (len <= GATHER_WIDE) {
      for (int q = 0; q < GATHER_WIDE; q++) {
        cp[k + (size_t)q] = p0 + q;
        ci[k + (size_t)q] = (int)i;
      }
    } else {
      for (int q = 0; q < len; q++) {
        cp[k + (size_t)q] = p0 + q;
        ci[k + (size_t)q] = (int)i;
      }
    }
    k += (size_t)len;
  }
  w->cand_n = k;
  w->cand_stale = 0;
}

void dem_screen_update(dem_sim *sim, dem_worker *w, double reach) {
  dem_nlist *nl = &sim->nl;
  int due = any_row_due(nl->next_gap, sim->disp_sq, w->p0, w->p1, reach);
  double margin = GROW_MARGIN_SKINS * sim->p.skin_m;
  if (due && grow_rows(nl, sim->disp_sq, w->p0, w->p1, reach, margin))
    w->cand_stale = 1;
  if (w->cand_stale) gather_candidates(nl, w);
}

int dem_screen_size(dem_sim *sim) {
  const dem_nlist *nl = &sim->nl;
  for (int t = 0; t < sim->nthreads; t++) {
    dem_worker *w = &sim->workers[t];
    size_t need = (size_t)(nl->first[w->p1] - nl->first[w->p0]) + GATHER_WIDE;
    if (w->cand_cap < need) {
      int *p = realloc(w->cand_p, need * sizeof *p);
      if (p) w->cand_p = p;
      int *i = realloc(w->cand_i, need * sizeof *i);
      if (i) w->cand_i = i;
      if (!p || !i) return -1;
      w->cand_cap = need;
    }
    w->cand_n = 0;
    w->cand_stale = 1;
  }
  return 0;
}
