/*
** dem.h: public API of the creepd DEM engine (cr_dem).
**
** A polydisperse packing of spheres on an inclined, x-periodic, open-top
** box, y periodic or between two flat side walls, integrated the way
** LAMMPS 29 Sep 2021 does it with
**     pair_style granular + pair_coeff * * hertz/material E e nu damping tsuji
**                          tangential mindlin NULL 1.0 mu
**     fix wall/gran granular ... zplane 0.0 NULL   (floor at z = 0)
**     fix wall/gran granular ... mu_w yplane ylo yhi (side walls, optional)
**     fix freeze (type 2 grains), fix nve/sphere (the others), fix gravity
** so that one input gives the same trajectory in both (docs/dem-engine.md).
**
** Units are SI throughout (m, kg, s, N, N m, rad/s).
**
** Life cycle:
**     dem_state s;  dem_state_alloc(&s, n, &err);  ... fill arrays ...
**       (or dem_lammps_data_read / dem_packing_read_h5)
**     dem_params p; dem_params_default(&p); p.theta_deg = 26; ...
**     dem_sim *sim = dem_sim_create(&p, &s, &err);   (takes over s's arrays)
**     dem_sim_run(sim, steps, &obs, ctx, &err);       (any number of times)
**     dem_lammps_data_write(path, dem_sim_state(sim), NULL, &err);
**     dem_sim_destroy(sim);
**
** Slot order: the engine sorts grains spatially (at neighbour rebuilds) to
** keep neighbours close in memory, so the slot i of a grain changes during a
** run.  Identify grains by state->id[i] (stable; LAMMPS atom ids), e.g. index
** per-grain accumulators by id.  dem_sim_sort_count() changes whenever slots
** were permuted.
**
** Threads: a sim uses params.threads worker threads (1: serial).  For a given
** thread count and seed, results are bit-identical between runs and across
** checkpoint/resume; different thread counts differ in the last bits (the
** order of the force sums differs).
**
** Not thread-safe: one thread drives one sim.  Different sims are independent.
**
** Errors: functions returning int give 0 on success and a nonzero value
** (normally the cr_code) on failure, with *err filled; field paths follow
** the dem spec ("params.contact.E_Pa", "params.timestep_s", ...).
*/
#ifndef CR_DEM_H
#define CR_DEM_H

#include <hdf5.h>
#include <stddef.h>
#include <stdint.h>

#include "cr_error.h"
#include "run_ctx.h"

/* ------------------------------------------------------------------ state */

/* LAMMPS atom types used by creepd packings. A grain is frozen (never moves,
** its force and torque are discarded, LAMMPS `fix freeze`) iff its type is
** DEM_TYPE_FROZEN; every other type is mobile. */
#define DEM_TYPE_MOBILE 1
#define DEM_TYPE_FROZEN 2

typedef struct dem_state {
  size_t n;          /* number of grains */
  size_t cap;        /* allocated slots (>= n) */
  long long *id;     /* LAMMPS atom id, unique, >= 1 */
  int *type;         /* DEM_TYPE_MOBILE or DEM_TYPE_FROZEN (others: mobile) */
  double *radius;    /* m */
  double *mass;      /* kg */
  double *x, *y, *z; /* m; x, y in [lo, hi) after each neighbour rebuild, may
                     ** stray slightly outside between rebuilds (as LAMMPS) */
  int *ix, *iy, *iz; /* image counts: unwrapped x = x + ix * (hi[0]-lo[0]) */
  double *vx, *vy, *vz; /* m/s */
  double *wx, *wy, *wz; /* angular velocity, rad/s */
  double *fx, *fy, *fz; /* force of the last evaluation, N (frozen: gravity
                        ** only, as LAMMPS reports them; see docs) */
  double *tx, *ty, *tz; /* torque, N m (frozen: 0) */
  /* Per-grain contact virial, 6 per grain (xx yy zz xy xz yz), N m, the
  ** LAMMPS `compute stress/atom NULL virial` numbers: each grain of a contact
  ** gets -1/2 del_a F_b (del = x_i - x_j centre to centre, F the force on i),
  ** frozen grains their half of contacts with mobile grains (contacts of two
  ** frozen grains are not computed), wall contacts (floor and side walls)
  ** nothing, as fix wall/gran of 29 Sep 2021; compression
  ** gives negative diagonal entries (checked against lmp).  Filled on the
  ** steps an observer asks for it; NULL until first asked for. */
  double *virial;
  double lo[3], hi[3]; /* box, m: x periodic; y periodic, or the side
                       ** walls' planes (params.side_walls); z open
                       ** (lo[2] = floor, hi[2] only written to data files) */
  void *slab;          /* internal: the block dem_state_alloc carved the
                       ** arrays from (NULL: each array is its own malloc) */
} dem_state;

/* Allocates n zeroed grains (types DEM_TYPE_MOBILE, ids 1..n), all arrays
** in one block at staggered offsets (separate page-aligned arrays would
** all map element i to the same cache set: 4x slower at 30,000 grains). */
int dem_state_alloc(dem_state *s, size_t n, cr_error *err);
void dem_state_free(dem_state *s);
int dem_state_copy(dem_state *dst, const dem_state *src, cr_error *err);
/* Unwrapped coordinates (periodic images accounted for), m. */
double dem_state_unwrapped_x(const dem_state *s, size_t i);
double dem_state_unwrapped_y(const dem_state *s, size_t i);
long long dem_state_max_id(const dem_state *s);
/* Mass of a sphere as LAMMPS computes it from diameter and density. */
double dem_sphere_mass(double radius_m, double density_kg_m3);

/* ----------------------------------------------------------------- params */

typedef enum {
  /* eta_n = alpha * sqrt(m_eff k_n), alpha calibrated so that a binary Hertz
  ** collision rebounds with e = restitution (speed-independent, 1%). */
  DEM_DAMPING_COEFF_RESTITUTION = 0,
  /* LAMMPS 29 Sep 2021 `damping tsuji`: the same form with Tsuji's alpha(e)
  ** polynomial; its measured restitution is not e (0.01 gives ~0.125). */
  DEM_DAMPING_TSUJI = 1
} dem_damping;

typedef struct dem_contact_params {
  const char *model;          /* "hertz_mindlin" (the only one so far) */
  double E_Pa;                /* Young's modulus */
  double poisson;             /* Poisson ratio */
  double friction;            /* sliding friction mu_s */
  double restitution;         /* e: (0, 1] for tsuji, [1e-3, 1] for
                              ** coeff_restitution */
  dem_damping damping;
  double tangential_damping;  /* x_gammat: eta_t = x * eta_n (LAMMPS 1.0) */
  int limit_damping;          /* 1: no attractive normal force (LAMMPS
                              ** keyword limit_damping); default 0 */
} dem_contact_params;

#define DEM_THREADS_MAX 256

typedef enum {
  DEM_SIDE_WALLS_NONE = 0, /* y periodic */
  /* Two frictional planes at y = lo[1] and y = hi[1] of the box with the
  ** floor's contact law (LAMMPS fix wall/gran granular <the pair's law>
  ** yplane ylo yhi, boundary p f fm); y is then not periodic. */
  DEM_SIDE_WALLS_FLAT = 1
} dem_side_walls_type;

/* A gravity ramp (a dem_sweep's tilt "ramp", docs/sweep.md): the slope
** goes linearly from from_deg at step step0 to theta_deg at step step0 +
** steps and then stays there; the force evaluation of step n (and a setup
** at step n) uses dem_params_theta_at(p, n).  steps 0 (the default): no
** ramp, theta_deg throughout, and the time loop never looks at it. */
typedef struct dem_tilt_ramp {
  long long steps;            /* >= 0 */
  long long step0;            /* >= 0 */
  double from_deg;            /* in [-90, 90] */
} dem_tilt_ramp;

/* The side walls, one struct so that a caller passes them on whole. */
typedef struct dem_side_walls {
  dem_side_walls_type type;
  double friction;            /* the walls' sliding friction, >= 0; NaN (the
                              ** default): the grains' contact.friction.  The
                              ** walls' law differs from the grains' in
                              ** nothing else. */
} dem_side_walls;

typedef struct dem_params {
  dem_contact_params contact;
  double timestep_s;          /* > 0: explicit; 0: auto */
  double timestep_fraction;   /* auto: dt = fraction * T_R(R_min), 0.04 */
  double theta_deg;           /* slope: gravity g sin(theta) along +x,
                              ** -g cos(theta) along z */
  double gravity_m_s2;        /* 9.81 */
  double skin_m;              /* neighbour skin, 0.001 */
  int floor_wall;             /* 1: frictional floor at z = floor_z_m */
  double floor_z_m;           /* 0 */
  dem_side_walls side_walls;  /* default none (y periodic) */
  dem_tilt_ramp tilt_ramp;    /* default none (theta_deg from the start) */
  double perturbation_m;      /* A: every perturbation_every steps each mobile
                              ** grain moves by U[-A, A]^3; 0: off */
  long perturbation_every;    /* k >= 1 */
  /* Sparse, timed perturbation (SI 3: "added to the locations of some
  ** grains"; issue 13 item 2).  The defaults (1, 0) are the mode above, to
  ** the bit. */
  double perturbation_fraction;   /* (0, 1]: each kick displaces exactly
                                  ** dem_perturbation_grains_per_kick()
                                  ** mobile grains, a subset chosen anew at
                                  ** every kick from (seed, step, id); 1 */
  double perturbation_interval_s; /* > 0: a kick every
                                  ** round(interval / dt) steps (nearest,
                                  ** halves up), replacing perturbation_every;
                                  ** 0: perturbation_every steps */
  uint64_t seed;              /* perturbation RNG seed */
  int threads;                /* 1 .. DEM_THREADS_MAX */
  int sort_every;             /* spatial sort every k-th neighbour rebuild
                              ** (0: never); 20 */
} dem_params;

/* Fills the defaults above (contact: hertz_mindlin, E 5e10, nu 0.45, mu 0.5,
** e 0.01, coeff_restitution, x_gammat 1, no limit_damping; dt auto). */
void dem_params_default(dem_params *p);
/* Checks ranges; err->field names the spec path ("params.contact.E_Pa",
** "params.timestep_s", ...) so the dem kind can pass errors on as they are. */
int dem_params_check(const dem_params *p, cr_error *err);
/* The rules that need the packing's box (lo, hi) and largest radius: with
** side walls the box must be at least 3 d_max wide in y (field
** "params.side_walls").  dem_sim_create applies it; validators that hold
** only a dem_packing_summary call it with its fields. */
int dem_params_check_box(const dem_params *p, const double lo[3],
                         const double hi[3], double r_max_m, cr_error *err);
/* The neighbour search's cells: its cutoff 2 r_max + skin, and how many
** cells a width holds, floor(width / cutoff) (at most INT_MAX).  A
** periodic direction needs 2 (else a pair would meet twice), one between
** side walls 1: the engine's rule at its first neighbour build, which a
** sweep's validator applies to the packing's figures first. */
double dem_neighbour_cutoff_m(double r_max_m, double skin_m);
int dem_cells_across(double width_m, double cutoff_m);
/* The slope of step `step` (the ramp's value there, else theta_deg). */
double dem_params_theta_at(const dem_params *p, long long step);
/* The side walls' sliding friction (side_walls.friction or, when NaN, the
** grains'). */
double dem_side_walls_friction(const dem_params *p);

/* Steps between kicks at time step dt_s: perturbation_every, or with
** perturbation_interval_s > 0, llround(interval / dt) (nearest, halves away
** from zero).  An interval shorter than dt fails (field
** "params.perturbation_interval_s"). */
int dem_perturbation_every_steps(const dem_params *p, double dt_s,
                                 long *every, cr_error *err);
/* The rule above for an interval alone (the sweep spec's derive uses it). */
int dem_perturbation_interval_steps(double interval_s, double dt_s,
                                    long *steps, cr_error *err);
/* Mobile grains one kick displaces: n_mobile at fraction 1, else
** floor(f n_mobile + 0.5), at least 1 when n_mobile > 0. */
size_t dem_perturbation_grains_per_kick(const dem_params *p, size_t n_mobile);

/* Rayleigh time pi R sqrt(rho/G) / (0.1631 nu + 0.8766), G = E/(2(1+nu)), s. */
double dem_rayleigh_time_s(double radius_m, double density_kg_m3, double E_Pa,
                           double poisson);
/* Time step a sim would use: explicit, or auto from the smallest grain.
** Fails (field "params.timestep_s") if above T_R of the smallest grain. */
int dem_timestep_resolve(const dem_params *p, const dem_state *s,
                         double *dt_s, cr_error *err);

/* Damping constant alpha(e) of eta_n = alpha sqrt(m_eff k_n) for each damping
** model (coeff_restitution: the calibrated table; tsuji: LAMMPS polynomial). */
double dem_damping_alpha(dem_damping model, double restitution);

/* -------------------------------------------------------------------- sim */

typedef struct dem_sim dem_sim;

/* Takes over the arrays of *state (state is zeroed; the sim frees them) and
** prepares the contact law, time step and neighbour structures.  Grains must
** have radius > 0 and mass > 0, lie at z >= floor - R if floor_wall, and the
** box must be at least 2 (2 R_max + skin) wide in x, and as wide in y when
** y is periodic (with side walls: 3 d_max, dem_params_check_box). */
dem_sim *dem_sim_create(const dem_params *p, dem_state *state, cr_error *err);
void dem_sim_destroy(dem_sim *sim);
/* Destroys the sim but hands its state back (arrays owned by *out). */
void dem_sim_release_state(dem_sim *sim, dem_state *out);

/* The live state.  Between runs a caller may change velocities freely; after
** changing positions, radii, masses or types call dem_sim_state_changed()
** (contact history is kept, matched by id). */
dem_state *dem_sim_state(dem_sim *sim);
const dem_params *dem_sim_params(const dem_sim *sim);
void dem_sim_state_changed(dem_sim *sim);
/* New parameters between runs (theta, contact law, dt, threads, perturbation).
** The next run starts with a setup force evaluation. */
int dem_sim_set_params(dem_sim *sim, const dem_params *p, cr_error *err);
int dem_sim_set_theta(dem_sim *sim, double theta_deg, cr_error *err);

/* Starts the step counter and the clock again from 0 (a chained sweep
** angle continues the previous angle's state as a run of its own: its
** steps, samples and perturbation keys count from 0).  Nothing in the
** dynamics but the perturbation keys and the ramp reads the step. */
void dem_sim_restart_clock(dem_sim *sim);
/* The gravity acceleration of the last force evaluation, m/s^2. */
void dem_sim_gravity(const dem_sim *sim, double g_m_s2[3]);

double dem_sim_timestep(const dem_sim *sim);   /* s, resolved */
long long dem_sim_step(const dem_sim *sim);    /* steps done so far */
/* Simulated time, s: t0 + (step - step0) dt with (step0, t0) at the last
** change of dt, so it depends only on the step (not on how a run was cut
** into calls, nor on checkpoints). */
double dem_sim_time_s(const dem_sim *sim);
long long dem_sim_sort_count(const dem_sim *sim); /* spatial sorts so far */
long long dem_sim_rebuild_count(const dem_sim *sim); /* neighbour builds */

/* Observer: called after the last step of every `every` steps (when
** dem_sim_step() % every == 0), after the integration is complete, so the
** state holds x(t), v(t), f(t).  With need_virial, state->virial holds the
** virial of that step's force evaluation.  Return 0 to go on, or a cr_code
** (with err set) to stop the run, which then returns that code. */
typedef struct dem_observer {
  long every;                 /* 0: never called */
  int need_virial;
  int (*fn)(void *user, dem_sim *sim, cr_error *err);
  void *user;
} dem_observer;

/* Runs `steps` steps (0 allowed: LAMMPS `run 0`, forces only).  The first run
** after create / set_params / state_changed / dem_sim_request_setup starts
** with LAMMPS's setup (forces computed without advancing contact history);
** otherwise it continues exactly where the last run stopped, so two runs of
** n steps equal one of 2n.  obs and ctx may be NULL.  Polls ctx's cancel flag
** (CR_ECANCELLED) and reports progress.  Returns 0 or a cr_code with err set. */
int dem_sim_run(dem_sim *sim, long steps, const dem_observer *obs,
                const cr_run_ctx *ctx, cr_error *err);
/* Makes the next run begin with a setup, as each LAMMPS `run` command does. */
void dem_sim_request_setup(dem_sim *sim);
/* Computes the virial (and forces) at the current positions now, without
** changing the trajectory or the contact history. */
int dem_sim_compute_virial(dem_sim *sim, cr_error *err);

typedef struct dem_energy {
  double kinetic_J;       /* sum 1/2 m v^2 over mobile grains */
  double rotational_J;    /* sum 1/2 I w^2, I = 2/5 m r^2, mobile grains */
  double elastic_J;       /* Hertz normal energy 8/15 E* sqrt(R*) delta^(5/2)
                          ** over contacts and walls (tangential not incl.) */
  double gravity_J;       /* -m g.x over mobile grains (x unwrapped) */
} dem_energy;
void dem_sim_energy(const dem_sim *sim, dem_energy *out);
/* Number of touching grain pairs (and wall contacts) at the last evaluation;
** per_grain (may be NULL, length state->n) gets each grain's count. */
size_t dem_sim_contacts(const dem_sim *sim, int *per_grain);

/* ------------------------------------------------------------------- I/O */

/* LAMMPS data file, atom_style sphere:
**   Atoms # sphere:  id type diameter density x y z ix iy iz
**   Velocities:      id vx vy vz wx wy wz
** Box "xlo xhi" etc.; the mass is density * 4/3 pi r^3 as LAMMPS computes it.
** The writer prints %.17g and picks the density so that the file reads back
** to the same mass bit for bit; it commits atomically. */
int dem_lammps_data_read(const char *path, dem_state *s, cr_error *err);
int dem_lammps_data_write(const char *path, const dem_state *s,
                          const char *title, cr_error *err);

/* Appends one frame of a LAMMPS text dump (OVITO reads it):
**   ITEM: ATOMS id type x y z ix iy iz vx vy vz diameter [fx fy fz tqx tqy tqz]
** with_forces selects the bracket.  Numbers printed %.17g. */
int dem_lammps_dump_append(const char *path, const dem_state *s,
                           long long step, int with_forces, cr_error *err);
/* dem_lammps_dump_append_walls (below, after dem_walls_kind): the same
** for a packing between side walls. */

/* HDF5 packing: datasets id, type, radius, mass, position (n x 3), image
** (n x 3), velocity (n x 3), omega (n x 3) and attributes box_lo, box_hi
** in a group.  The _loc forms write into / read from an open location (the
** caller holds cr_h5_lock); the path forms create a file atomically.
** The reader refuses, before it allocates, a packing declaring more grains
** than its file's bytes / DEM_PACKING_H5_MIN_GRAIN_BYTES (creepd writes 128
** bytes a grain; three coordinates do not compress below 16), and any
** dataset not exactly n_grains (x 3) numbers long or never written. */
#define DEM_PACKING_H5_MIN_GRAIN_BYTES 16
int dem_packing_write_h5(const char *path, const dem_state *s, cr_error *err);
int dem_packing_read_h5(const char *path, dem_state *s, cr_error *err);
int dem_packing_write_h5_loc(hid_t loc, const dem_state *s, cr_error *err);
int dem_packing_read_h5_loc(hid_t loc, dem_state *s, cr_error *err);

/* What a packing fixes for a job, without its arrays: grain counts, the
** radius range, the mobile grains' mean diameter, the density of the
** smallest grain (for the Rayleigh time) and the box.  dem_packing_write_h5
** also stores it as attributes summary_* of /packing, so that a daemon can
** size a job on a packing it stored without reading every grain
** (dem_packing_read_summary_h5: -1 when the file has no summary). */
/* What a packing was built for in y: periodic, between two flat planes
** (grains rained between them, so none overlaps a plane), or between rough
** walls (the same planes with a layer of frozen, type-2 grains glued to
** each, prepare.h).  Stored as the attribute side_walls ("none", "flat",
** "rough") of a packing file's /packing group, with lammps_boundary
** ("p p fm" or "p f fm"); a file without it is periodic (older packings). */
typedef enum {
  DEM_WALLS_NONE = 0,
  DEM_WALLS_FLAT = 1,
  DEM_WALLS_ROUGH = 2
} dem_walls_kind;
const char *dem_walls_kind_name(dem_walls_kind k);

/* What the rules of a time step need of a packing, without its arrays:
** the smallest radius and the fastest grains (dem_packing_check_step
** below), and the grain of the shortest Rayleigh time (the mobile grain,
** or any grain when none is mobile, of the smallest r sqrt(rho), rho its
** mass over its volume: dem_timestep_resolve's and a sweep validator's
** T_R, dem_packing_rayleigh_time_s). */
typedef struct dem_packing_step_figures {
  double r_min_m;            /* the smallest radius */
  double speed_max_m_s;      /* the largest speed |v| */
  long long speed_max_id;    /* of this grain (0: every grain at rest) */
  double spin_speed_max_m_s; /* the largest surface speed of a spin, |w| r */
  long long spin_speed_max_id;
  double rayleigh_r_m, rayleigh_density_kg_m3;
} dem_packing_step_figures;

typedef struct dem_packing_summary {
  long long n, n_mobile;
  double r_min_m, r_max_m, mobile_d_mean_m, density_r_min_kg_m3;
  double lo[3], hi[3];
  dem_walls_kind side_walls;  /* from the file; summarize: none */
  /* summary_speed_max_m_s, summary_speed_max_id, summary_spin_speed_max_m_s,
  ** summary_spin_speed_max_id, summary_rayleigh_r_m,
  ** summary_rayleigh_density_kg_m3; has_step_figures 0 for a file written
  ** before they were kept */
  dem_packing_step_figures step;
  int has_step_figures;
} dem_packing_summary;
/* CR_EINVAL (field "params.packing") for a grain without positive radius
** and mass; n_mobile may be 0 (callers decide). */
int dem_packing_summarize(const dem_state *s, dem_packing_summary *out,
                          cr_error *err);
int dem_packing_read_summary_h5(const char *path, dem_packing_summary *out,
                                cr_error *err);
/* dem_packing_write_h5 for a packing built for side walls (the
** attributes above; dem_packing_write_h5 writes DEM_WALLS_NONE), and the
** kind a packing file records (DEM_WALLS_NONE without the attribute). */
int dem_packing_write_h5_walls(const char *path, const dem_state *s,
                               dem_walls_kind walls, cr_error *err);
int dem_packing_read_walls_h5(const char *path, dem_walls_kind *out,
                              cr_error *err);
/* The same attributes on an open packing group (a sweep result's
** final_state); 0, or -1 on an HDF5 failure or an unknown kind. */
int dem_packing_write_walls_loc(hid_t g, dem_walls_kind walls);
int dem_packing_read_walls_loc(hid_t g, dem_walls_kind *out);
/* dem_lammps_dump_append for a packing between side walls: the frame's
** BOX BOUNDS says y fixed ("pp ff fm") where walls is not DEM_WALLS_NONE,
** so that OVITO and read_dump do not wrap the grains in y. */
int dem_lammps_dump_append_walls(const char *path, const dem_state *s, long long step,
                                 int with_forces, dem_walls_kind walls, cr_error *err);

/* The physical rules of a packing, one checker for an upload and for every
** use (packing_check.c): a box finite and non-empty in x, y, z; per grain
** an id >= 1 (no id twice), type DEM_TYPE_MOBILE or DEM_TYPE_FROZEN, radius
** and mass > 0 and finite, the radius within [r_min_m, r_max_m] when
** r_max_m > 0 (an HDF5 packing's summary declares it) and narrower than the
** box, x and y within one period of the box and z within one diameter of
** it, image counts within +-DEM_IMAGE_MAX, and a speed (and the surface
** speed of its spin) at most speed_max_m_s.  CR_EINVAL on field naming
** the grain.
** DEM_PACKING_SPEED_MAX_M_S bounds what any packing may carry: no
** gravity-driven flow of grains reaches it (free fall through 50 km).  A
** time step tightens it to r_min / dt (dem_packing_speed_limit_m_s), the
** speed at which the smallest grain moves its own radius in one step, so
** that no contact is jumped over (with the default time step that is
** about 7 times the grains' shear wave speed): dem_packing_check_step, on
** the packing's fastest grains (dem_packing_step_figures, which a packing file's
** summary keeps), the one checker that a sweep's validation and the
** engine's start both run. */
#define DEM_PACKING_SPEED_MAX_M_S 1000.0
#define DEM_IMAGE_MAX (1 << 24)
typedef struct dem_packing_rules {
  double speed_max_m_s;
  double r_min_m, r_max_m; /* declared radius range; r_max_m 0: none */
} dem_packing_rules;
void dem_packing_rules_default(dem_packing_rules *r);
int dem_packing_check(const dem_state *s, const dem_packing_rules *r,
                      const char *field, cr_error *err);
void dem_packing_step_figures_of(const dem_state *s, dem_packing_step_figures *m);
double dem_packing_speed_limit_m_s(double r_min_m, double dt_s);
double dem_packing_rayleigh_time_s(const dem_packing_step_figures *m, double E_Pa,
                                   double poisson);
/* CR_EINVAL on field, naming the grain, its speed, dt and the limit. */
int dem_packing_check_step(const dem_packing_step_figures *m, double dt_s, const char *field,
                           cr_error *err);

/* Checkpoints: full state (forces included), params, contact and wall
** (floor, side walls) history, neighbour list, step counter, time and RNG state, written
** atomically (tmp + cr_file_commit).  dem_checkpoint_read gives a sim that
** continues bit-identically (with the same thread count; threads > 0
** overrides the saved count).  A caller adds its own datasets through the
** hook: write() gets an open group "/user" to fill, read() the same group
** back.  The engine holds cr_h5_lock() around both calls: use the cr_h5_*
** helpers or plain HDF5 calls, never cr_h5_lock() inside them. */
typedef struct dem_checkpoint_hook {
  int (*write)(void *user, hid_t group, cr_error *err);
  int (*read)(void *user, hid_t group, cr_error *err);
  void *user;
} dem_checkpoint_hook;
int dem_checkpoint_write(const dem_sim *sim, const char *path,
                         const dem_checkpoint_hook *hook, cr_error *err);
dem_sim *dem_checkpoint_read(const char *path, int threads,
                             const dem_checkpoint_hook *hook, cr_error *err);

#endif
