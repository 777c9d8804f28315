/*
** lammps_deck: the generated LAMMPS input deck (see lammps_deck.h).
*/
#include "lammps_deck.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"

/* Seeds of LAMMPS's RanPark must lie in [1, 900000000). */
#define LAMMPS_SEED_SPAN 899999999LL

/* The law with sliding friction mu (the grains', or the side walls'). */
static int law_string(const cr_lammps_deck *d, double mu, char *out, size_t n) {
  int w = snprintf(out, n,
                   "hertz/material %.17g %.17g %.17g damping tsuji tangential "
                   "mindlin NULL %.17g %.17g%s",
                   d->E_Pa, d->restitution, d->poisson, d->tangential_damping,
                   mu, d->limit_damping ? " limit_damping" : "");
  return (w < 0 || (size_t)w >= n) ? -1 : 0;
}

int cr_lammps_contact_string(const cr_lammps_deck *d, char *out, size_t n) {
  return law_string(d, d->friction, out, n);
}

static void write_setup(FILE *f, const cr_lammps_deck *d, const char *contact,
                        const char *wall_law) {
  fprintf(f, "units           si\n"
             "atom_style      sphere\n"
             "atom_modify     map array\n"
             "boundary        p %s fm\n"
             "comm_modify     vel yes\n"
             "processors      * * 1\n", d->side_walls ? "f" : "p");
  if (d->restart_in) {
    fprintf(f, "read_restart    %s\n", d->restart_in);
  } else {
    fprintf(f, "read_data       %s\n", d->data_file);
  }
  fprintf(f, "group           base type 2\n"
             "group           mobile type 1\n");
  if (!d->restart_in)
    fprintf(f, "velocity        base set 0 0 0\n"
               "set             group base omega 0 0 0\n");
  fprintf(f, "pair_style      granular\n"
             "pair_coeff      * * %s\n", contact);
  if (d->floor_wall)
    fprintf(f, "fix             wall all wall/gran granular %s zplane 0.0 NULL\n",
            contact);
  if (d->side_walls)
    fprintf(f, "fix             wally all wall/gran granular %s yplane %.17g %.17g\n",
            wall_law, d->side_wall_lo_m, d->side_wall_hi_m);
  double th = d->theta_deg * M_PI / 180.0;
  fprintf(f, "fix             frz base freeze\n"
             "fix             int mobile nve/sphere\n"
             "fix             grav all gravity %.17g vector %.17g 0 %.17g\n"
             "timestep        %.17g\n"
             "neighbor        %.17g bin\n"
             "neigh_modify    delay 0 every 1 check yes\n"
             "compute         sa all stress/atom NULL virial\n"
             "thermo_style    custom step time atoms ke cpu\n"
             "thermo          %lld\n"
             "thermo_modify   lost error norm no flush yes\n",
          d->gravity_m_s2, sin(th), -cos(th), d->timestep_s, d->skin_m,
          d->thermo_every_steps > 0 ? d->thermo_every_steps : 1000);
}

/* "run N upto post no [every k "displace_atoms ..."]" */
static void write_run(FILE *f, const cr_lammps_deck *d, long long to_step) {
  fprintf(f, "run             %lld upto post no", to_step);
  if (d->perturbation_m > 0)
    fprintf(f, " every %lld \"displace_atoms mobile random %.17g %.17g %.17g "
               "${ps} units box\"",
            d->perturbation_every_steps, d->perturbation_m, d->perturbation_m,
            d->perturbation_m);
  fputc('\n', f);
}

static void write_schedule(FILE *f, const cr_lammps_deck *d) {
  if (d->perturbation_m > 0) {
    long long base = (d->seed % LAMMPS_SEED_SPAN + LAMMPS_SEED_SPAN) % LAMMPS_SEED_SPAN;
    fprintf(f, "variable        ps equal (%lld+step)%%%lld+1\n", base,
            LAMMPS_SEED_SPAN);
  }
  long long w0 = d->window_start_step;
  if (d->start_step < w0) write_run(f, d, d->end_step < w0 ? d->end_step : w0);
  if (d->end_step > w0) {
    fprintf(f, "dump            d all custom %lld %s.*.txt id type xu yu zu "
               "vx vy vz radius mass c_sa[1] c_sa[2] c_sa[3] c_sa[4] c_sa[5] "
               "c_sa[6]\n"
               "dump_modify     d sort id format float %%.17g first yes\n",
            d->sample_every_steps, d->dump_prefix);
    write_run(f, d, d->end_step);
    fprintf(f, "undump          d\n");
  }
  /* Refresh the per-atom copy of the contact history before saving it. */
  fprintf(f, "run             0 post no\n"
             "write_restart   %s\n", d->restart_out);
  /* nocoeff, nofix: the grains alone, what read_data and creepd's reader
  ** take (the contact law is the spec's, not the file's) */
  if (d->final_data) fprintf(f, "write_data      %s nocoeff nofix\n", d->final_data);
  fprintf(f, "print           \"CREEPD_STEP $(step)\"\n");
}

int cr_lammps_deck_write(const char *path, const cr_lammps_deck *d,
                         cr_error *err) {
  char contact[512], wall_law[512];
  if (cr_lammps_contact_string(d, contact, sizeof contact) < 0 ||
      law_string(d, d->side_wall_friction, wall_law, sizeof wall_law) < 0)
    return cr_error_set(err, CR_EINTERNAL, "", "contact string too long"), -1;
  if (d->end_step <= d->start_step || d->sample_every_steps < 1 ||
      (d->perturbation_m > 0 && d->perturbation_every_steps < 1) ||
      (!d->restart_in && !d->data_file) || !d->restart_out || !d->dump_prefix)
    return cr_error_set(err, CR_EINTERNAL, "", "inconsistent LAMMPS deck "
                        "(steps %lld..%lld)", d->start_step, d->end_step), -1;
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f) return cr_error_set(err, CR_ENOMEM, "", "out of memory"), -1;
  fprintf(f, "# creepd dem_sweep: one segment of one angle (generated; "
             "steps %lld to %lld, theta %.17g deg)\n",
          d->start_step, d->end_step, d->theta_deg);
  write_setup(f, d, contact, wall_law);
  write_schedule(f, d);
  if (fclose(f) != 0) {
    free(buf);
    return cr_error_set(err, CR_ENOMEM, "", "out of memory"), -1;
  }
  int rc = cr_file_write_atomic(path, buf, len);
  free(buf);
  if (rc < 0) return cr_error_set(err, CR_EIO, "", "cannot write %s", path), -1;
  return 0;
}
