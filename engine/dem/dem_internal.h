/*
** dem_internal.h: what the engine's own files share and callers never see:
** the per-grain field table, the neighbour list, the thread pool and the
** dem_sim record itself.
*/
#ifndef CR_DEM_INTERNAL_H
#define CR_DEM_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "contact.h"
#include "dem.h"
#include "thread_pool.h"

/* One per-grain array of dem_state (virial excluded: optional). */
typedef struct dem_field {
  size_t offset; /* of the pointer inside dem_state */
  size_t size;   /* bytes per grain */
  const char *name;
} dem_field;

const dem_field *dem_state_fields(size_t *count);
/* Staggered layout of arrays in one block (state.c); returns total bytes. */
size_t dem_slab_layout(const size_t *bytes, size_t count, size_t *offset);
void **dem_state_field_ptr(dem_state *s, const dem_field *f);

/* Half neighbour list in CSR form, with contact history per entry. */
typedef struct dem_nlist {
  size_t n;              /* grains it was built for */
  int *first;            /* n + 1 */
  size_t cap_first;
  int *jn;               /* partner slot */
  unsigned char *shift;  /* image code of the partner: (sx+1)*3 + (sy+1) */
  unsigned char *touch;
  double *hist;          /* 3 per entry */
  double *gap;           /* |x_i - x_j| - R_i - R_j at the build, m; each
                         ** row is sorted by it */
  int *row_end;          /* n: rows are screened up to here (grows) */
  double *next_gap;      /* n: gap of the first entry past row_end, +inf
                         ** at the row's end (screen.c) */
  size_t cap_row_end;    /* of row_end and next_gap */
  size_t npairs, cap_pairs;
  double *xhold, *yhold, *zhold; /* positions at the build */
  size_t cap_hold;
  /* binning scratch */
  int *cell_of;          /* per grain */
  int *cell_start;       /* ncell + 1 */
  int *cell_atoms;
  size_t cap_cells, cap_cell_of, cap_cell_atoms;
  int ncx, ncy, ncz;
  double cell_x, cell_y, cell_z, zlo;
} dem_nlist;

/* One plane wall (fix wall/gran granular ... {y,z}plane): the floor and the
** two side walls are the same model, a plane normal to an axis at a
** position, with the grains on one side.  Slots are fixed: DEM_WALL_FLOOR,
** DEM_WALL_Y_LO, DEM_WALL_Y_HI (checkpoint names, the order of the forces
** on a grain: the floor's first, as the deck defines its fixes). */
enum { DEM_WALL_FLOOR = 0, DEM_WALL_Y_LO = 1, DEM_WALL_Y_HI = 2,
       DEM_WALLS_MAX = 3 };

typedef struct dem_wall {
  int active;
  int axis;              /* 1 (y) or 2 (z) */
  double pos_m;          /* the plane: x[axis] = pos_m */
  double side;           /* +1: grains at x[axis] > pos_m, -1: below it */
  const double *coeffs;  /* law coefficients: sim->coeffs, or the side
                         ** walls' own (their friction) */
  double *hist;          /* 3 per grain: tangential history */
  unsigned char *touch;  /* per grain: 1 while touching */
  int *cand;             /* mobile grains that may touch it before the next
                         ** build, ascending (dem_sim_index_walls) */
  size_t cand_n;
} dem_wall;

/* Per-thread share of the work. */
typedef struct dem_worker {
  size_t a0, a1;          /* grains it integrates and reduces */
  size_t p0, p1;          /* grains whose neighbour rows it evaluates */
  double *buf;            /* the thread's forces and torques (6 per grain,
                          ** interleaved), then its virial (6 n); NULL for
                          ** thread 0, which adds into the state in place */
  size_t buf_cap;
  double max_disp_sq;     /* since the last build, after initial_integrate */
  double reach_sq;        /* running max over the team of max_disp_sq since
                          ** the build (each thread keeps its own copy) */
  size_t contacts;
  size_t wall_contacts;
  /* the screened entries of rows p0..p1 in row order (screen.c) */
  int *cand_p, *cand_i;   /* list entry and its row */
  size_t cand_n, cand_cap;
  int cand_stale;         /* rows grew or were repartitioned: regather */
} dem_worker;

/* A grain's rank key in a sparse kick: (u, id), ordered by u then id, a
** total order (ids are unique), so the chosen set does not depend on the
** grain order or the thread count. */
typedef struct dem_perturb_pick {
  uint64_t u, id;
} dem_perturb_pick;

struct dem_sim {
  dem_params p;
  char model[32];
  dem_state s;
  const dem_contact_law *law;
  double coeffs[DEM_COEFFS_MAX];
  double dt;
  double g_acc[3];        /* gravity acceleration, m/s^2 */
  long long step;
  /* Simulated time is t0_s + (step - step_t0) dt, with t0_s and step_t0 the
  ** time and step at the last change of dt (create, set_params, checkpoint
  ** read): a function of the step, not of how a run was cut into calls.
  ** Nothing in the dynamics reads it. */
  double t0_s;
  long long step_t0;
  int need_setup;         /* next run begins with a setup evaluation */
  int need_rebuild;       /* next evaluation rebuilds the list first */
  unsigned char *frozen;  /* per grain, from type */
  dem_wall walls[DEM_WALLS_MAX];
  int wall_on[DEM_WALLS_MAX]; /* slots of the active walls, in order */
  int nwalls;
  int periodic_y;         /* 0 with side walls: no y images, no y wrap */
  double side_coeffs[DEM_COEFFS_MAX]; /* the side walls' law */
  double *pos4;           /* x y z R per grain for the pair screen */
  double *kin;            /* vx vy vz wx wy wz m frozen-mask per grain */
  double *ft6;            /* fx fy fz tx ty tz per grain.  During a run's
                          ** steps pos4, kin and ft6 are the state; s is
                          ** brought up to date from them before each
                          ** rebuild and at the end of each chunk
                          ** (sim.c, sync_state) */
  double *disp_sq;        /* per grain: running max of |x - x_build|^2 */
  double *kick_f, *kick_r; /* per grain: dt/2 / m, dt/2 / (0.4 m r^2);
                          ** zero for frozen grains (whose drift is 0 dt) */
  void *grain_slab;       /* the block the per-grain arrays above live in */
  size_t cap_grains;      /* of frozen, walls' arrays */
  dem_nlist nl;
  double shift_x[9], shift_y[9];
  double cutoff_max;      /* 2 R_max + skin */
  long long sort_count, rebuild_count;
  long long rebuild_step;  /* the step a rebuild runs at, for its errors */
  int rebuilds_since_sort;
  /* threads */
  int nthreads;
  dem_pool *pool;
  dem_worker *workers;
  /* run-time flags read by the workers */
  int virial_this_step;
  size_t contacts_last;
  long perturb_every_run;  /* steps between kicks, from perturbation_every
                          ** or _interval_s at the resolved dt (prepare) */
  /* sparse perturbation (perturb.c): the kick's cut, chosen by thread 0
  ** before the barrier that precedes the grain phases, and its scratch */
  dem_perturb_pick *perturb_pick;
  size_t perturb_pick_cap;
  dem_perturb_pick perturb_cut;
};

/* neighbor.c */
void dem_nlist_free(dem_nlist *nl);
/* Wraps positions into the box (LAMMPS Domain::pbc), optionally sorts the
** grains spatially, rebuilds the list and carries contact history over by
** partner id.  Updates sim->nl, the state order and per-grain arrays. */
int dem_neighbor_rebuild(dem_sim *sim, int sort, cr_error *err);
/* Distributes the neighbour rows over workers so that each gets a similar
** share of the expected screen and contact work at the build positions
** (deterministic for a given list and thread count); integration and
** reduction are split by grain count.  -1: out of memory. */
int dem_partition(dem_sim *sim);
/* Sets the workers' row ranges from rows[0..T] (a partition saved in a
** checkpoint), as dem_partition would.  -1: out of memory. */
int dem_partition_set(dem_sim *sim, const size_t *rows);

/* sim.c: the grains each wall is evaluated on until the next build, from
** the positions at the build (called with each new list or row split). */
void dem_sim_index_walls(dem_sim *sim);

/* neighbor.c: image code -> offsets shift_x, shift_y from the box (y
** offsets 0 when y is not periodic: no code with a y image is made then). */
void dem_neighbor_set_shifts(dem_sim *sim);

/* screen.c: the entries the force loop looks at (see there). */
/* After a build or restore: nothing screened yet (needs first and gap). */
void dem_screen_reset(dem_nlist *nl);
/* Sizes each worker's candidate list for its rows; -1: out of memory. */
int dem_screen_size(dem_sim *sim);
/* Grows w's rows to what grains can reach (m) and regathers its
** candidates if anything changed. */
void dem_screen_update(dem_sim *sim, dem_worker *w, double reach_m);

/* sim.c internals used by checkpoint.c and neighbor.c */
void dem_sim_refresh_packed(dem_sim *sim, size_t a0, size_t a1);
void dem_sim_refresh_kicks(dem_sim *sim, size_t a0, size_t a1);
int dem_sim_alloc_grain_arrays(dem_sim *sim, size_t n, cr_error *err);
int dem_sim_prepare(dem_sim *sim, cr_error *err);

/* Counter-based RNG (rng.c): uniform in [0, 1) from (seed, step, id, k).
** dem_rng_uniform(seed, step, id, k) ==
** dem_rng_uniform_keyed(dem_rng_step_key(seed, step), id, k); the keyed form
** lets a step's loop over grains mix (seed, step) once. */
double dem_rng_uniform(uint64_t seed, uint64_t step, uint64_t id, unsigned k);
uint64_t dem_rng_step_key(uint64_t seed, uint64_t step);
double dem_rng_uniform_keyed(uint64_t step_key, uint64_t id, unsigned k);
/* The 64 bits dem_rng_uniform_keyed draws its number from (component k of
** 0..3; the displacement uses 0..2, the choice of grains 3). */
uint64_t dem_rng_bits_keyed(uint64_t step_key, uint64_t id, unsigned k);

/* perturb.c: the kick of SI 3.  dem_perturb_reserve sizes the scratch of a
** sparse kick (before a run; -1 with err when out of memory);
** dem_perturb_choose (one thread, between barriers) finds the cut of the
** kick with key step_key; dem_perturb_grains displaces grains a0..a1: all
** mobile ones at fraction 1, else those at or below the cut. */
int dem_perturb_reserve(dem_sim *sim, cr_error *err);
void dem_perturb_choose(dem_sim *sim, uint64_t step_key);
void dem_perturb_grains(dem_sim *sim, size_t a0, size_t a1,
                        uint64_t step_key);

#endif
