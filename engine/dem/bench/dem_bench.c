/*
** dem_bench: times the native DEM engine on one LAMMPS data file, with the
** benchmark's contact law (hertz_mindlin, damping tsuji, as the LAMMPS
** runs it is compared with) and prints one line of figures:
**   dem_bench DATA STEPS THREADS [E_Pa dt_s theta_deg [flat]]
** (flat: the two flat side walls, y not periodic; the box is widened in y
** by the largest radius on each side so that no grain of a periodic
** packing starts inside a wall: the same grains, a walled run of the same
** size, which bench_vs_lammps.py prints next to the periodic one)
** Output: grains, steps, threads, wall seconds of the timed steps (after
** the setup evaluation), particle-steps/s, peak RSS (MiB), contacts.
*/
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "dem.h"
#include "mono_clock.h"

int main(int argc, char **argv) {
  if (argc < 4) {
    fprintf(stderr, "usage: dem_bench DATA STEPS THREADS [E dt theta [flat]]\n");
    return 2;
  }
  dem_params p;
  dem_params_default(&p);
  p.contact.damping = DEM_DAMPING_TSUJI;
  p.contact.E_Pa = argc > 4 ? atof(argv[4]) : 5e10;
  p.timestep_s = argc > 5 ? atof(argv[5]) : 7e-8;
  p.theta_deg = argc > 6 ? atof(argv[6]) : 26;
  p.threads = atoi(argv[3]);
  if (argc > 7 && strcmp(argv[7], "flat") == 0)
    p.side_walls.type = DEM_SIDE_WALLS_FLAT;
  long steps = atol(argv[2]);
  cr_error err = {0};
  dem_state s;
  if (dem_lammps_data_read(argv[1], &s, &err)) {
    fprintf(stderr, "dem_bench: %s\n", err.message);
    return 1;
  }
  if (p.side_walls.type == DEM_SIDE_WALLS_FLAT) {
    double r_max = 0;
    for (size_t i = 0; i < s.n; i++)
      if (s.radius[i] > r_max) r_max = s.radius[i];
    s.lo[1] -= r_max;
    s.hi[1] += r_max;
  }
  dem_sim *sim = dem_sim_create(&p, &s, &err);
  if (!sim || dem_sim_run(sim, 0, NULL, NULL, &err)) {
    fprintf(stderr, "dem_bench: %s\n", err.message);
    return 1;
  }
  double t0 = cr_mono_s();
  if (dem_sim_run(sim, steps, NULL, NULL, &err)) {
    fprintf(stderr, "dem_bench: %s\n", err.message);
    return 1;
  }
  double wall = cr_mono_s() - t0;
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  size_t n = dem_sim_state(sim)->n;
  printf("grains %zu steps %ld threads %d side_walls %s wall_s %.4f "
         "particle_steps_per_s %.4g peak_rss_MiB %.1f contacts %zu "
         "rebuilds %lld\n",
         n, steps, p.threads,
         p.side_walls.type == DEM_SIDE_WALLS_FLAT ? "flat" : "none", wall, (double)n * steps / wall,
         ru.ru_maxrss / 1024.0, dem_sim_contacts(sim, NULL),
         dem_sim_rebuild_count(sim));
  dem_sim_destroy(sim);
  return 0;
}
