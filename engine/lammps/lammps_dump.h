/*
** lammps_dump: reads LAMMPS text dump frames (dump custom) back into arrays.
**
** A frame is
**   ITEM: TIMESTEP / N / ITEM: NUMBER OF ATOMS / n / ITEM: BOX BOUNDS .. /
**   3 lines lo hi / ITEM: ATOMS col col ... / n rows
** Columns are found by name, in any order: id, type, positions as x y z
** (with ix iy iz image counts if present) or unwrapped xu yu zu, velocities
** vx vy vz, radius or diameter, mass, and six per-atom stress columns
** c_NAME[1] .. c_NAME[6] of one compute (stress/atom: xx yy zz xy xz yz,
** N m in SI units).  Missing optional columns leave their array NULL.
*/
#ifndef CR_LAMMPS_DUMP_H
#define CR_LAMMPS_DUMP_H

#include <stdio.h>

#include "cr_error.h"

typedef struct cr_lammps_dump_frame {
  long long step;
  size_t n;
  double lo[3], hi[3];
  int unwrapped;                 /* 1: x, y, z hold xu yu zu */
  long long *id;
  int *type;
  double *x, *y, *z;
  int *ix, *iy, *iz;             /* NULL unless dumped */
  double *vx, *vy, *vz;          /* NULL unless dumped */
  double *radius;
  double *mass;                  /* NULL unless dumped */
  double *stress;                /* 6 n values (xx yy zz xy xz yz) or NULL */
} cr_lammps_dump_frame;

/* Reads the next frame of f into fr (its arrays replaced).  Returns 1 when a
** frame was read, 0 at a clean end of file, -1 with err on a malformed or
** truncated frame (a file still being written reads as truncated). */
int cr_lammps_dump_read(FILE *f, const char *name, cr_lammps_dump_frame *fr,
                        cr_error *err);
/* The single (first) frame of a file. */
int cr_lammps_dump_read_file(const char *path, cr_lammps_dump_frame *fr,
                             cr_error *err);
void cr_lammps_dump_frame_free(cr_lammps_dump_frame *fr);

#endif
