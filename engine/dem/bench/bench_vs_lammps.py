#!/usr/bin/python3
"""creepd's DEM engine against LAMMPS 29 Sep 2021 (pair_style granular
hertz/material + tsuji + mindlin, fix wall/gran, fix freeze, fix nve/sphere,
fix gravity) on the same packings, in one run.

usage: bench_vs_lammps.py --bench BUILD/engine/dem/bench/dem_bench
                          [--work DIR] [--sizes 1,2,4] [--reps 2]
                          [--particle-steps 1.2e7 | --steps N]

Packings: a 2,016-grain layer (12 d_mean deep, L_x = 5 L_y) rained and
settled by lmp at E = 5 MPa, stiffened by lmp to E = 50 GPa in 16
geometric stages, then replicated 1x1, 2x2 and 4x4 in x, y (2,016, 8,064,
32,256 grains).  Each code runs the same steps at E = 50 GPa, dt = 7e-8 s,
theta = 26 deg; LAMMPS's time is its "Loop time" (setup excluded), creepd's
the wall time of dem_sim_run after its setup.  Each configuration runs
--reps times and the best is kept (the machine may be shared).  Peak RSS:
/usr/bin/time's maximum resident set, per process (for mpirun, each rank).

By default every size runs the same particle-steps, so larger packings run
fewer steps.  The packings are not steady at 26 deg (their contacts per
grain change over thousands of steps), so sizes are then compared at
different moments of the same history; --steps N runs every size for N
steps, from the same state per grain, which isolates the cost of size.
The touching pairs (and floor contacts) per grain at the end of creepd's
1-thread run are printed.

Side walls: each size also runs creepd (1 thread) with two flat side walls
(dem_bench ... flat: the same grains, the box widened in y by the largest
radius on each side so that none starts inside a wall), printed next to
the periodic run with their ratio; the issue's rule is walled >= 0.9 x
periodic.  The periodic rows are the engine without walls (the walls add
no work there: same code path, same bits).
"""
import argparse
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "tests", "dem"))
import lmp_common as L  # noqa: E402

E, DT, THETA = 5e10, 7e-8, 26.0
PARTICLE_STEPS = 1.2e7  # per configuration and repetition
RSS_FILE = object()  # stands for time_rss's output file in a command
TIME = ["/usr/bin/time", "-a", "-o", RSS_FILE, "-f", "MAXRSS %M"]


def packings(work, reps):
    prep = L.prep_packing(work, out="bench_prep.data", N=2000, hd=12,
                          steps=60000)
    stiff = os.path.join(work, "bench_stiff.data")
    if not os.path.exists(stiff):
        L.run_lmp(L.STIFFEN_DECK, work, "in.stiffen",
                  dict(data=os.path.basename(prep), out="bench_stiff.data",
                       E=E, E0=5e6, dt0=6e-6, nramp=16, rsteps=2000))
    out = []
    for r in reps:
        name = "bench_%dx%d.data" % (r, r)
        path = os.path.join(work, name)
        if not os.path.exists(path):
            L.run_lmp(L.REPLICATE_DECK, work, "in.rep%d" % r,
                      dict(data="bench_stiff.data", rep=r, out=name))
        out.append(path)
    return out


def grains(path):
    with open(path) as f:
        for ln in f:
            if ln.strip().endswith("atoms"):
                return int(ln.split()[0])
    raise RuntimeError("no atom count in " + path)


def time_rss(cmd, cwd):
    """Runs cmd (a command line that starts with TIME, below) under
    /usr/bin/time; returns (stdout+stderr, [peak RSS MiB per process]).
    The figures go to a file, appended by each process: mpirun does not
    always forward a rank's stderr written as it exits."""
    rss_file = os.path.join(cwd, "maxrss.txt")
    open(rss_file, "w").close()
    cmd = [rss_file if c is RSS_FILE else c for c in cmd]
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True,
                       check=True)
    with open(rss_file) as f:
        rss = [int(m) / 1024.0 for m in re.findall(r"MAXRSS (\d+)", f.read())]
    if not rss:
        raise RuntimeError("no peak RSS recorded by %s" % " ".join(cmd))
    return p.stdout + p.stderr, rss


def run_creepd(bench, data, steps, threads, work, walls=False):
    out, rss = time_rss(TIME + [bench, data, str(steps), str(threads),
                                repr(E), repr(DT), repr(THETA)]
                        + (["flat"] if walls else []), work)
    m = re.search(r"wall_s (\S+)", out)
    c = re.search(r"contacts (\d+)", out)
    return float(m.group(1)), max(rss), int(c.group(1))


def run_lammps(data, steps, np, work):
    gx, gz = L.gravity_vector(THETA)
    deck = os.path.join(work, "in.bench")
    with open(deck, "w") as f:
        f.write(L.BENCH_DECK.format(data=os.path.basename(data), E=E, gx=gx,
                                    gz=gz, dt=DT, steps=steps))
    lmp = TIME + [L.LMP, "-in", "in.bench", "-log", "bench.log", "-screen",
                  "none"]
    if np > 1:
        lmp = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np",
               str(np)] + lmp
    _, rss = time_rss(lmp, work)
    with open(os.path.join(work, "bench.log")) as f:
        loops = re.findall(r"Loop time of (\S+) on \d+ procs for (\d+) steps",
                           f.read())
    t, n = loops[-1]
    if int(n) != steps:
        raise RuntimeError("LAMMPS ran %s steps" % n)
    return float(t), sum(rss), max(rss)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bench", required=True)
    ap.add_argument("--work", default="/tmp/creepd_dem_bench")
    ap.add_argument("--sizes", default="1,2,4")
    ap.add_argument("--reps", type=int, default=2)
    ap.add_argument("--particle-steps", type=float, default=PARTICLE_STEPS,
                    help="particle-steps per configuration and repetition "
                         "(longer runs, steadier figures)")
    ap.add_argument("--steps", type=int, default=0,
                    help="run every size for this many steps instead "
                         "(compares sizes at the same state)")
    a = ap.parse_args()
    a.bench = os.path.abspath(a.bench)
    os.makedirs(a.work, exist_ok=True)
    reps = [int(x) for x in a.sizes.split(",")]
    rows = []
    for data in packings(a.work, reps):
        n = grains(data)
        steps = a.steps if a.steps > 0 else max(100, int(a.particle_steps / n))
        res = {}
        for label, fn in [
            ("creepd 1 thread", lambda: run_creepd(a.bench, data, steps, 1,
                                                   a.work)),
            ("creepd 1 thread, flat side walls",
             lambda: run_creepd(a.bench, data, steps, 1, a.work, walls=True)),
            ("creepd 2 threads", lambda: run_creepd(a.bench, data, steps, 2,
                                                    a.work)),
            ("lmp serial", lambda: run_lammps(data, steps, 1, a.work)),
            ("mpirun -np 2 lmp", lambda: run_lammps(data, steps, 2, a.work)),
        ]:
            best = None
            for _ in range(a.reps):
                r = fn()
                if best is None or r[0] < best[0]:
                    best = r
            res[label] = best
        contacts = res["creepd 1 thread"][2]
        for label, r in res.items():
            rows.append((n, steps, label, n * steps / r[0], r[1], contacts))
        for k1, k2 in [("creepd 1 thread, flat side walls", "creepd 1 thread"),
                       ("creepd 1 thread", "lmp serial"),
                       ("creepd 2 threads", "mpirun -np 2 lmp")]:
            rows.append((n, steps, "ratio %s / %s" % (k1, k2),
                         res[k2][0] / res[k1][0], None, None))
    print("grains  steps  code                                      "
          "particle-steps/s  peak RSS (MiB)  contacts/grain")
    for n, steps, label, v, rss, c in rows:
        if label.startswith("ratio"):
            print("%6d %6d  %-40s  %8.2fx" % (n, steps, label, v))
        elif label == "creepd 1 thread" and c is not None:
            print("%6d %6d  %-40s  %12.3e  %10.1f  %10.3f"
                  % (n, steps, label, v, rss, c / n))
        else:
            print("%6d %6d  %-40s  %12.3e  %10.1f" % (n, steps, label, v, rss))
    print("(contacts/grain: touching pairs and floor contacts at the end of "
          "creepd's 1-thread run, per grain; peak RSS of mpirun runs is the "
          "sum over ranks)")


if __name__ == "__main__":
    main()
