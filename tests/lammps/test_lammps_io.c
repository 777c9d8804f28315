/*
** test_lammps_io: the LAMMPS backend's parts that need no LAMMPS: the log
** parser (fed in arbitrary pieces), the dump reader (columns in any order,
** truncated frames), the deck writer (the contact string of the reference
** deck, the segment schedule) and the process runner (exit codes, a missing
** program, killing a process group within the grace time).
*/
#include <jansson.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "check.h"
#include "lammps_deck.h"
#include "lammps_dump.h"
#include "lammps_log.h"
#include "lammps_proc.h"

static char tmpdir[256];

static const char *log_text =
    "LAMMPS (29 Sep 2021 - Update 2)\n"
    "read_data       packing.data\n"
    "  308 atoms\n"
    "  1 by 1 by 1 MPI processor grid\n"
    "Step Time Atoms KinEng CPU \n"
    "       0            0      308            0            0 \n"
    "     100       0.0006      308 4.1230648e-08  0.010141444 \n"
    "Loop time of 0.0101 on 1 procs for 100 steps with 308 atoms\n"
    "\n"
    "Step Time Atoms KinEng CPU \n"
    "     100       0.0006      308 4.1230648e-08            0 \n"
    "     250       0.0015      308 7.6529447e-07  0.009747866 \n"
    "Loop time of 0.0150 on 1 procs for 150 steps with 308 atoms\n"
    "print \"CREEPD_STEP $(step)\"\n"
    "CREEPD_STEP 250\n"
    "ERROR: Lost atoms: original 308 current 307 (src/thermo.cpp:481)\n"
    "Last command: run 500 upto\n";

static void test_log(void) {
  /* Feed in pieces of every size up to 17 bytes: the result must not depend
  ** on where the reads split the lines. */
  for (size_t piece = 1; piece <= 17; piece += 4) {
    cr_lammps_log lg;
    cr_lammps_log_init(&lg);
    size_t n = strlen(log_text);
    for (size_t i = 0; i < n; i += piece)
      cr_lammps_log_feed(&lg, log_text + i, i + piece <= n ? piece : n - i);
    cr_lammps_log_finish(&lg);
    CHECK(lg.have_step);
    CHECK_INT(lg.step, 250);
    CHECK_NEAR(lg.time_s, 0.0015, 1e-15, 0);
    CHECK(lg.have_final);
    CHECK_INT(lg.final_step, 250);
    CHECK_INT(lg.loop_steps, 250);
    CHECK_NEAR(lg.loop_time_s, 0.0251, 1e-12, 0);
    CHECK(strncmp(lg.error, "ERROR: Lost atoms", 17) == 0);
    char tail[2048];
    cr_lammps_log_tail(&lg, 2, tail, sizeof tail);
    CHECK_STR(tail, "ERROR: Lost atoms: original 308 current 307 (src/thermo.cpp:481) | "
                    "Last command: run 500 upto");
  }
  /* Growing file: update reads only what is new. */
  char path[512];
  snprintf(path, sizeof path, "%s/log.lammps", tmpdir);
  cr_lammps_log lg;
  cr_lammps_log_init(&lg);
  CHECK(cr_lammps_log_update(&lg, path) == 0 && !lg.have_step); /* no file yet */
  FILE *f = fopen(path, "w");
  fputs("Step Time Atoms KinEng CPU\n  10 0.1 5 0 0\n  2", f);
  fclose(f);
  CHECK(cr_lammps_log_update(&lg, path) == 0);
  CHECK_INT(lg.step, 10);
  f = fopen(path, "a");
  fputs("0 0.2 5 0 0\n", f);
  fclose(f);
  CHECK(cr_lammps_log_update(&lg, path) == 0);
  CHECK_INT(lg.step, 20);
  CHECK_NEAR(lg.time_s, 0.2, 1e-15, 0);
}

static void test_dump(void) {
  char path[512];
  snprintf(path, sizeof path, "%s/d.txt", tmpdir);
  FILE *f = fopen(path, "w");
  fputs("ITEM: TIMESTEP\n300\nITEM: NUMBER OF ATOMS\n2\n"
        "ITEM: BOX BOUNDS pp pp fm\n0 0.05\n0 0.01\n0 0.07\n"
        "ITEM: ATOMS id type xu yu zu vx vy vz radius mass c_sa[1] c_sa[2] "
        "c_sa[3] c_sa[4] c_sa[5] c_sa[6]\n"
        "23 1 -0.003 0.002 0.0042 -0.0126 0.0047 0.0051 0.00149 3.47e-05 -1 -2 -3 4 5 6\n"
        "30 1 0.0362 0.0020 0.0047 0.0079 -0.0042 0.0101 0.00189 7.06e-05 -7 -8 -9 10 11 12\n"
        "ITEM: TIMESTEP\n350\nITEM: NUMBER OF ATOMS\n1\n"
        "ITEM: BOX BOUNDS pp pp fm\n0 0.05\n0 0.01\n0 0.07\n"
        "ITEM: ATOMS diameter z y x type id ix iy iz\n"
        "0.004 0.01 0.02 0.03 2 7 -1 2 0\n"
        "ITEM: TIMESTEP\n400\nITEM: NUMBER OF ATOMS\n2\n"
        "ITEM: BOX BOUNDS pp pp fm\n0 0.05\n0 0.01\n0 0.07\n"
        "ITEM: ATOMS id type x y z radius\n"
        "1 1 0 0 0 0.001\n",
        f);
  fclose(f);
  f = fopen(path, "r");
  cr_lammps_dump_frame fr = {0};
  cr_error err;
  cr_error_clear(&err);
  CHECK(cr_lammps_dump_read(f, path, &fr, &err) == 1);
  CHECK_INT(fr.step, 300);
  CHECK_INT(fr.n, 2);
  CHECK(fr.unwrapped && fr.ix == NULL && fr.stress && fr.mass && fr.vx);
  CHECK(fr.id[1] == 30 && fr.type[0] == 1);
  CHECK(fr.x[0] == -0.003 && fr.z[1] == 0.0047 && fr.radius[1] == 0.00189);
  CHECK(fr.stress[0] == -1 && fr.stress[5] == 6 && fr.stress[6] == -7 && fr.stress[11] == 12);
  CHECK(fr.hi[0] == 0.05 && fr.hi[2] == 0.07);
  CHECK(cr_lammps_dump_read(f, path, &fr, &err) == 1);
  CHECK_INT(fr.step, 350);
  CHECK(!fr.unwrapped && fr.ix && fr.ix[0] == -1 && fr.iy[0] == 2);
  CHECK(fr.x[0] == 0.03 && fr.z[0] == 0.01 && fr.radius[0] == 0.002 && fr.id[0] == 7);
  CHECK(fr.stress == NULL && fr.mass == NULL && fr.vx == NULL);
  /* The third frame is cut short: a file LAMMPS is still writing. */
  CHECK(cr_lammps_dump_read(f, path, &fr, &err) == -1);
  CHECK(err.code == CR_EIO && strstr(err.message, "row 2 of 2"));
  cr_error_clear(&err);
  CHECK(cr_lammps_dump_read(f, path, &fr, &err) == 0); /* end of file */
  fclose(f);
  cr_lammps_dump_frame_free(&fr);
  /* Integer columns out of an int's range, or not whole, are refused
  ** (converting such a double is undefined behaviour). */
  static const char *const rows[] = {"1 1 0 0 0 0.001 99999999999 0 0\n",
                                     "1 1e300 0 0 0 0.001 0 0 0\n",
                                     "1.5 1 0 0 0 0.001 0 0 0\n",
                                     "nan 1 0 0 0 0.001 0 0 0\n"};
  for (size_t k = 0; k < sizeof rows / sizeof *rows; k++) {
    f = fopen(path, "w");
    fprintf(f, "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ATOMS\n1\n"
               "ITEM: BOX BOUNDS pp pp fm\n0 0.05\n0 0.01\n0 0.07\n"
               "ITEM: ATOMS id type x y z radius ix iy iz\n%s", rows[k]);
    fclose(f);
    f = fopen(path, "r");
    cr_error_clear(&err);
    CHECK_MSG(cr_lammps_dump_read(f, path, &fr, &err) == -1 && strstr(err.message, "row 1 of 1"),
              "row %s", rows[k]);
    fclose(f);
    cr_lammps_dump_frame_free(&fr);
  }
}

static char *slurp(const char *path) {
  FILE *f = fopen(path, "r");
  if (!f) return NULL;
  static char buf[65536];
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  buf[n] = '\0';
  fclose(f);
  return buf;
}

static cr_lammps_deck sample_deck(void) {
  cr_lammps_deck d = {0};
  d.data_file = "packing.data";
  d.restart_out = "restart.out";
  d.dump_prefix = "frame";
  d.E_Pa = 5e10;
  d.poisson = 0.45;
  d.friction = 0.5;
  d.restitution = 0.01;
  d.tangential_damping = 1.0;
  d.floor_wall = 1;
  d.gravity_m_s2 = 9.81;
  d.theta_deg = 30;
  d.timestep_s = 7e-8;
  d.skin_m = 0.001;
  d.start_step = 0;
  d.end_step = 4000;
  d.window_start_step = 3000;
  d.sample_every_steps = 100;
  d.seed = 5;
  d.thermo_every_steps = 500;
  return d;
}

static void test_deck(void) {
  cr_lammps_deck d = sample_deck();
  char contact[512];
  CHECK(cr_lammps_contact_string(&d, contact, sizeof contact) == 0);
  /* The reference deck's law, in.incline: hertz/material E e nu damping
  ** tsuji tangential mindlin NULL 1.0 mu. */
  CHECK_STR(contact, "hertz/material 50000000000 0.01 0.45000000000000001 damping "
                     "tsuji tangential mindlin NULL 1 0.5");
  char path[512];
  snprintf(path, sizeof path, "%s/in.seg", tmpdir);
  cr_error err;
  cr_error_clear(&err);
  CHECK(cr_lammps_deck_write(path, &d, &err) == 0);
  const char *t = slurp(path);
  CHECK(t && strstr(t, "read_data       packing.data\n"));
  CHECK(t && strstr(t, "fix             wall all wall/gran granular hertz/material"));
  CHECK(t && strstr(t, "fix             frz base freeze\n"));
  CHECK(t && strstr(t, "vector 0.49999999999999994 0 -0.86602540378443871\n"));
  CHECK(t && strstr(t, "run             3000 upto post no\n"));
  CHECK(t && strstr(t, "dump            d all custom 100 frame.*.txt id type xu yu zu"));
  CHECK(t && strstr(t, "run             4000 upto post no\n"));
  CHECK(t && strstr(t, "run             0 post no\nwrite_restart   restart.out\n"));
  CHECK(t && !strstr(t, "displace_atoms"));
  /* A resumed segment inside the window, with perturbation and no floor. */
  d.restart_in = "restart.in";
  d.start_step = 3500;
  d.perturbation_m = 1e-5;
  d.perturbation_every_steps = 10;
  d.floor_wall = 0;
  d.limit_damping = 1;
  CHECK(cr_lammps_deck_write(path, &d, &err) == 0);
  t = slurp(path);
  CHECK(t && strstr(t, "read_restart    restart.in\n") && !strstr(t, "read_data"));
  CHECK(t && !strstr(t, "wall/gran") && strstr(t, "0.5 limit_damping\n"));
  CHECK(t && !strstr(t, "run             3000 upto"));
  CHECK(t && strstr(t, "variable        ps equal (5+step)%899999999+1\n"));
  CHECK(t && strstr(t, "run             4000 upto post no every 10 \"displace_atoms "
                       "mobile random 1.0000000000000001e-05 1.0000000000000001e-05 "
                       "1.0000000000000001e-05 ${ps} units box\"\n"));
  /* Nothing to run is an internal error, not a deck. */
  d.end_step = d.start_step;
  CHECK(cr_lammps_deck_write(path, &d, &err) < 0);
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void test_proc(void) {
  char out[512], which[4096];
  snprintf(out, sizeof out, "%s/out.txt", tmpdir);
  cr_error err;
  cr_error_clear(&err);
  CHECK(cr_proc_which("sh", which, sizeof which) == 0 && which[0] == '/');
  CHECK(cr_proc_which("no-such-program-creepd", which, sizeof which) < 0);
  /* Exit code, working directory, extra environment, output capture. */
  char *argv1[] = {"sh", "-c", "pwd; echo $CREEPD_X; exit 3", NULL};
  char *env[] = {"CREEPD_X=hello", NULL};
  cr_proc p;
  CHECK(cr_proc_spawn(&p, argv1, tmpdir, out, env, &err) == 0);
  CHECK(cr_proc_wait(&p, 10) == 1);
  CHECK_INT(p.exit_code, 3);
  char expect[600];
  snprintf(expect, sizeof expect, "%s\nhello\n", tmpdir);
  const char *t = slurp(out);
  CHECK(t && strstr(t, expect));
  /* A program that does not exist: spawn says so. */
  char *argv2[] = {"no-such-program-creepd", NULL};
  CHECK(cr_proc_spawn(&p, argv2, NULL, NULL, NULL, &err) < 0);
  CHECK(strstr(err.message, "no-such-program-creepd") != NULL);
  /* A directory that does not exist: the child's chdir error comes back. */
  cr_error_clear(&err);
  char *argv3[] = {"sh", "-c", "exit 0", NULL};
  CHECK(cr_proc_spawn(&p, argv3, "/nonexistent/dir", NULL, NULL, &err) < 0);
  CHECK(strstr(err.message, "No such file") != NULL);
  /* A group that ignores SIGTERM (a shell and its child sleep): SIGKILL after
  ** the grace time reaches both, well within a second. */
  cr_error_clear(&err);
  char pidfile[600];
  snprintf(pidfile, sizeof pidfile, "%s/child.pid", tmpdir);
  char script[1024];
  snprintf(script, sizeof script,
           "trap '' TERM; sleep 30 & echo $! > %s; wait", pidfile);
  char *argv4[] = {"sh", "-c", script, NULL};
  CHECK(cr_proc_spawn(&p, argv4, NULL, NULL, NULL, &err) == 0);
  pid_t grandchild = 0;
  for (int i = 0; i < 200 && grandchild <= 0; i++) {
    FILE *f = fopen(pidfile, "r");
    if (f) {
      if (fscanf(f, "%d", &grandchild) != 1) grandchild = 0;
      fclose(f);
    }
    if (grandchild <= 0) usleep(10000);
  }
  CHECK(grandchild > 0);
  CHECK(cr_proc_poll(&p) == 0);
  double t0 = now_s();
  cr_proc_kill(&p, 0.2);
  double dt = now_s() - t0;
  CHECK(p.exited && p.signaled);
  CHECK_MSG(dt < 1.0, "kill took %.3f s", dt);
  /* The sleep was in the same group: gone (or a zombie of init). */
  int alive = 0;
  for (int i = 0; i < 100; i++) {
    char stat_path[64], line[512];
    snprintf(stat_path, sizeof stat_path, "/proc/%d/stat", (int)grandchild);
    FILE *f = fopen(stat_path, "r");
    alive = 0;
    if (f) {
      if (fgets(line, sizeof line, f)) {
        char *rp = strrchr(line, ')');
        alive = rp && rp[2] != 'Z';
      }
      fclose(f);
    }
    if (!alive) break;
    usleep(10000);
  }
  CHECK_MSG(!alive, "pid %d survived the group kill", (int)grandchild);
}

int main(void) {
  snprintf(tmpdir, sizeof tmpdir, "/tmp/test_lammps_io.XXXXXX");
  if (!mkdtemp(tmpdir)) return 1;
  test_log();
  test_dump();
  test_deck();
  test_proc();
  char cmd[512];
  snprintf(cmd, sizeof cmd, "rm -rf %s", tmpdir);
  if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", tmpdir);
  return check_report("test_lammps_io");
}
