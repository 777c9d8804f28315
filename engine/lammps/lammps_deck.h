/*
** lammps_deck: writes the LAMMPS input deck for one segment of one angle.
**
** The deck is the spec's physics in LAMMPS 29 Sep 2021 words, as in the
** reference deck shared/reference/lammps/in.incline (run mode):
**   atom_style sphere, boundary p p fm, the packing from a data file (type 1
**   mobile, type 2 the frozen base) or, when resuming, a restart file;
**   pair_style granular with
**     hertz/material E e nu damping tsuji tangential mindlin NULL x_gt mu
**   [limit_damping], the same law on the floor (fix wall/gran ... zplane 0.0
**   NULL), fix freeze on the base, fix nve/sphere on the rest, gravity tilted
**   by theta (g sin theta along +x, -g cos theta along z).
** With side walls: boundary p f fm and, right after the floor (the order
** of the native engine's forces), fix wall/gran granular with the same law
** and the walls' friction, yplane ylo yhi (docs/dem-engine.md "Side
** walls").  Rough walls are the same planes: their frozen grains are type
** 2 grains of the data file, frozen with the base.
** A run is cut into segments (each one process start) so that the angle can
** be checkpointed between them: a segment runs from its start step up to
** end_step, in two phases, before and inside the averaging window; inside
** it, a dump of every grain (the frozen base too, for the packing fraction) (id type xu yu zu vx vy vz radius mass and
** compute stress/atom NULL virial) is written every sample_every steps, one
** file per frame, plus the frame at the window's start.  The perturbation
** (SI 3) is `displace_atoms mobile random A A A seed` between run chunks of
** perturbation_every steps (`run ... every`), its seed changing with the
** step.  The segment ends with `run 0` (29 Sep 2021's write_restart would
** otherwise store granular contact history as of the last neighbour
** rebuild), `write_restart` and a line "CREEPD_STEP N" in the log.
** The angle's last segment also writes its grains with `write_data`
** (final_data): the angle's final state, which creepd reads back with its
** own data-file reader (dem_lammps_data_read).
*/
#ifndef CR_LAMMPS_DECK_H
#define CR_LAMMPS_DECK_H

#include <stddef.h>

#include "cr_error.h"

typedef struct cr_lammps_deck {
  /* files, relative to the directory LAMMPS runs in */
  const char *data_file;          /* used when restart_in is NULL */
  const char *restart_in;         /* NULL: a fresh start from data_file */
  const char *restart_out;        /* written at the end of the segment */
  const char *dump_prefix;        /* frames go to PREFIX.<step>.txt */
  const char *final_data;         /* NULL, or write_data here at the end */
  /* contact law (damping is tsuji: the only restitution model here) */
  double E_Pa, poisson, friction, restitution, tangential_damping;
  int limit_damping;
  int floor_wall;
  /* side walls: planes at y = side_wall_lo_m and side_wall_hi_m (the data
  ** file's ylo yhi) with friction side_wall_friction; 0: y periodic */
  int side_walls;
  double side_wall_friction, side_wall_lo_m, side_wall_hi_m;
  double gravity_m_s2, theta_deg;
  double timestep_s, skin_m;
  /* the schedule, in steps counted from the start of the angle */
  long long start_step;           /* where this segment starts (restart) */
  long long end_step;             /* where it stops */
  long long window_start_step;    /* the averaging window opens here */
  long long sample_every_steps;
  double perturbation_m;          /* 0: none */
  long long perturbation_every_steps;
  long long seed;                 /* perturbation seeds derive from it */
  long long thermo_every_steps;
} cr_lammps_deck;

/* Writes the deck to path (atomically).  Returns 0, -1 with err. */
int cr_lammps_deck_write(const char *path, const cr_lammps_deck *d,
                         cr_error *err);
/* The contact-law words after "hertz/material" (for tests and docs). */
int cr_lammps_contact_string(const cr_lammps_deck *d, char *out, size_t n);

#endif
