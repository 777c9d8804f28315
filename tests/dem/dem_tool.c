/*
** dem_tool: a command-line driver of the DEM engine for the LAMMPS
** comparison tests and the benchmark: reads a LAMMPS data file, runs the
** given steps with the given parameters, writes LAMMPS-style dumps.
**
**   dem_tool --data IN [--E Pa] [--nu v] [--mu v] [--e v] [--damping tsuji|cr]
**            [--limit-damping] [--dt s] [--theta deg] [--skin m] [--no-wall]
**            [--threads n] [--steps n] [--dump-every k] [--dump FILE]
**            [--forces] [--virial FILE] [--write-data FILE] [--sort k]
**            [--time] [--pert A] [--side-walls] [--wall-mu v]
**   dem_tool --collide V [--diameter D] [contact options]   (prints e_meas)
** The dump gets frames at step 0 (after setup) and every k steps.  --virial
** writes "id v1..v6" of the last step.  --time prints particle-steps/s of
** the timed steps (everything after the setup) and peak RSS.
*/
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "dem.h"
#include "dem_test.h"
#include "mono_clock.h"

typedef struct opts {
  const char *data, *dump, *virial, *write_data;
  double collide_v, collide_d;
  long steps, dump_every;
  int forces, timing;
} opts;

static int parse(int argc, char **argv, dem_params *p, opts *o) {
  for (int a = 1; a < argc; a++) {
    const char *k = argv[a];
    const char *v = a + 1 < argc ? argv[a + 1] : NULL;
#define ARG(name) (strcmp(k, name) == 0 && v && (a++, 1))
    if (ARG("--data")) o->data = v;
    else if (ARG("--E")) p->contact.E_Pa = atof(v);
    else if (ARG("--nu")) p->contact.poisson = atof(v);
    else if (ARG("--mu")) p->contact.friction = atof(v);
    else if (ARG("--e")) p->contact.restitution = atof(v);
    else if (ARG("--damping"))
      p->contact.damping = strcmp(v, "tsuji") == 0
                               ? DEM_DAMPING_TSUJI
                               : DEM_DAMPING_COEFF_RESTITUTION;
    else if (strcmp(k, "--limit-damping") == 0) p->contact.limit_damping = 1;
    else if (ARG("--dt")) p->timestep_s = atof(v);
    else if (ARG("--theta")) p->theta_deg = atof(v);
    else if (ARG("--skin")) p->skin_m = atof(v);
    else if (strcmp(k, "--no-wall") == 0) p->floor_wall = 0;
    else if (strcmp(k, "--side-walls") == 0)
      p->side_walls.type = DEM_SIDE_WALLS_FLAT;
    else if (ARG("--wall-mu")) p->side_walls.friction = atof(v);
    else if (ARG("--threads")) p->threads = atoi(v);
    else if (ARG("--sort")) p->sort_every = atoi(v);
    else if (ARG("--pert")) p->perturbation_m = atof(v);
    else if (ARG("--steps")) o->steps = atol(v);
    else if (ARG("--dump-every")) o->dump_every = atol(v);
    else if (ARG("--dump")) o->dump = v;
    else if (ARG("--virial")) o->virial = v;
    else if (ARG("--write-data")) o->write_data = v;
    else if (strcmp(k, "--forces") == 0) o->forces = 1;
    else if (strcmp(k, "--time") == 0) o->timing = 1;
    else if (ARG("--collide")) o->collide_v = atof(v);
    else if (ARG("--diameter")) o->collide_d = atof(v);
    else {
      fprintf(stderr, "dem_tool: unknown or incomplete option %s\n", k);
      return -1;
    }
#undef ARG
  }
  if (!o->data && o->collide_v <= 0) {
    fprintf(stderr, "dem_tool: --data or --collide is required\n");
    return -1;
  }
  return 0;
}

static int write_virial(const char *path, const dem_state *s) {
  FILE *f = fopen(path, "w");
  if (!f) return -1;
  for (size_t i = 0; i < s->n; i++) {
    fprintf(f, "%lld", s->id[i]);
    for (int k = 0; k < 6; k++) fprintf(f, " %.17g", s->virial[6 * i + k]);
    fputc('\n', f);
  }
  return fclose(f);
}

int main(int argc, char **argv) {
  dem_params p;
  dem_params_default(&p);
  p.contact.damping = DEM_DAMPING_TSUJI;
  opts o = {0};
  if (parse(argc, argv, &p, &o)) return 2;
  if (o.collide_v > 0) {
    /* 2e-5 m apart, as the LAMMPS restitution deck starts */
    double e = dem_test_collide(&p, o.collide_d > 0 ? o.collide_d : 0.0033,
                                o.collide_v, 2e-5, NULL);
    printf("e_meas %.9f\n", e);
    return isnan(e) ? 1 : 0;
  }
  cr_error err = {0};
  dem_state s;
  if (dem_lammps_data_read(o.data, &s, &err)) {
    fprintf(stderr, "dem_tool: %s\n", err.message);
    return 1;
  }
  dem_sim *sim = dem_sim_create(&p, &s, &err);
  if (!sim) {
    fprintf(stderr, "dem_tool: %s\n", err.message);
    return 1;
  }
  if (o.dump) remove(o.dump);
  if (dem_sim_run(sim, 0, NULL, NULL, &err) ||
      (o.dump && dem_lammps_dump_append(o.dump, dem_sim_state(sim), 0,
                                        o.forces, &err))) {
    fprintf(stderr, "dem_tool: %s\n", err.message);
    return 1;
  }
  long every = o.dump_every > 0 ? o.dump_every : (o.steps > 0 ? o.steps : 1);
  double t0 = cr_mono_s();
  for (long done = 0; done < o.steps;) {
    long chunk = o.steps - done < every ? o.steps - done : every;
    if (dem_sim_run(sim, chunk, NULL, NULL, &err)) {
      fprintf(stderr, "dem_tool: %s\n", err.message);
      return 1;
    }
    done += chunk;
    if (o.dump && dem_lammps_dump_append(o.dump, dem_sim_state(sim),
                                         dem_sim_step(sim), o.forces, &err)) {
      fprintf(stderr, "dem_tool: %s\n", err.message);
      return 1;
    }
  }
  double wall = cr_mono_s() - t0;
  if (o.virial) {
    if (dem_sim_compute_virial(sim, &err) ||
        write_virial(o.virial, dem_sim_state(sim))) {
      fprintf(stderr, "dem_tool: cannot write virial %s\n", err.message);
      return 1;
    }
  }
  if (o.write_data &&
      dem_lammps_data_write(o.write_data, dem_sim_state(sim), NULL, &err)) {
    fprintf(stderr, "dem_tool: %s\n", err.message);
    return 1;
  }
  if (o.timing) {
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    size_t n = dem_sim_state(sim)->n;
    printf("grains %zu steps %ld wall_s %.4f particle_steps_per_s %.4g "
           "peak_rss_MiB %.1f contacts %zu rebuilds %lld\n",
           n, o.steps, wall, wall > 0 ? (double)n * o.steps / wall : 0.0,
           ru.ru_maxrss / 1024.0, dem_sim_contacts(sim, NULL),
           dem_sim_rebuild_count(sim));
  }
  dem_sim_destroy(sim);
  return 0;
}
