#!/usr/bin/python3
"""The native DEM engine against LAMMPS 29 Sep 2021 on the same input.

usage: test_dem_lammps.py --tool DEM_TOOL --work DIR CASE
CASE:
  prep        build the shared test packing with lmp (420 grains, frozen
              base, settled at E = 5 MPa): the fixture of the others
  forces      theta = 26 deg, random v and omega: per-grain forces, torques
              and (mobile grains) virials after `run 0` agree to 1e-9
  trajectory  positions and velocities after 100 and 1000 steps agree to the
              tolerances below (1 and 2 threads)
  floor       the same packing without a frozen base, so that grains touch
              the floor wall: forces after run 0 and the trajectory
  walls       flat side walls (boundary p f fm, fix wall/gran ... yplane
              ylo yhi) on a packing settled between them (500 grains, many
              pressed against each wall): forces, torques and virials after
              run 0 with the grains' friction and with wall friction 0.3, the
              trajectory with 0.3 (1 and 2 threads), and no grain crossing a
              wall in either code
  data        LAMMPS data file round trip creepd -> lmp -> creepd
  restitution damping tsuji: measured restitution equals LAMMPS's to 1%
              (e = 0.01, 0.5, 0.9 at 0.1 m/s; e = 0.01 at 0.01 and 1 m/s)
  growth      (not in ctest) the gap between the two trajectories over
              20000 steps, for docs/dem-engine.md

Tolerances of the trajectory check, and why: both codes do the same
arithmetic, but sum contact forces in a different order, so they start to
differ at round-off (1e-16 relative) and the gap grows exponentially in a
dense pack (e-folding ~300 steps here, docs/dem-engine.md).  After 1000
steps the measured gap is ~1e-16 m in position and ~1e-13 m/s in velocity;
the test allows |dx| < 1e-12 m (3e-10 d) and |dv| < 1e-9 m/s (1e-7 of the
grains' speeds) after 1000 steps and 100x less after 100 steps.  A real
difference in the contact law or the integrator shows far above this within
100 steps (a wrong Coulomb-cap rule on the floor gave |dx| ~ 1e-7 m).
"""
import argparse
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lmp_common as L  # noqa: E402

E, NU, MU, E_REST, DT, THETA, SKIN = 5e6, 0.45, 0.5, 0.01, 6e-6, 26.0, 0.001
TOL = {100: (1e-14, 1e-11), 1000: (1e-12, 1e-9)}
failures = []


def check(cond, msg):
    if not cond:
        failures.append(msg)
        print("FAIL:", msg)


def run_both(args, data, steps, every, tag, threads=1, walls=None):
    """lmp and dem_tool on the same data file; returns both dumps.  walls:
    None (y periodic) or the side walls' friction ("grains": dem_tool gets
    no --wall-mu, lmp the grains' mu)."""
    gx, gz = L.gravity_vector(THETA)
    deck = L.RUN_DECK.format(data=os.path.basename(data), E=E, e=E_REST, nu=NU,
                             mu=MU, ld="", gx=gx, gz=gz, dt=DT, skin=SKIN,
                             every=every, dump="lmp_%s.dump" % tag,
                             steps=steps)
    extra = []
    if walls is not None:
        ylo, yhi = y_bounds(data)
        mu_w = MU if walls == "grains" else walls
        deck = L.with_side_walls(deck, E, E_REST, NU, mu_w, ylo, yhi)
        extra = ["--side-walls"]
        if walls != "grains":
            extra += ["--wall-mu", repr(walls)]
    L.run_lmp(deck, args.work, "in.%s" % tag)
    cmd = [args.tool, "--data", data, "--E", repr(E), "--e", repr(E_REST),
           "--nu", repr(NU), "--mu", repr(MU), "--damping", "tsuji", "--dt",
           repr(DT), "--theta", repr(THETA), "--skin", repr(SKIN), "--steps",
           str(steps), "--dump-every", str(every), "--forces", "--dump",
           os.path.join(args.work, "cr_%s.dump" % tag), "--threads",
           str(threads)] + extra
    if steps == 0:
        cmd += ["--virial", os.path.join(args.work, "cr_%s.virial" % tag)]
    subprocess.run(cmd, check=True)
    return (L.read_dump(os.path.join(args.work, "lmp_%s.dump" % tag)),
            L.read_dump(os.path.join(args.work, "cr_%s.dump" % tag)))


def norm3(r, a, b, c):
    return (r[a] ** 2 + r[b] ** 2 + r[c] ** 2) ** 0.5


def compare_forces(lf, cf, tag, virial_path=None):
    fscale = max(norm3(r, "fx", "fy", "fz") for r in lf.values())
    tscale = max(norm3(r, "tqx", "tqy", "tqz") for r in lf.values())
    worst_f = worst_t = 0.0
    for i, r in lf.items():
        c = cf[i]
        df = norm3({k: r[k] - c[k] for k in ("fx", "fy", "fz")}, "fx", "fy",
                   "fz")
        dt = norm3({k: r[k] - c[k] for k in ("tqx", "tqy", "tqz")}, "tqx",
                   "tqy", "tqz")
        # relative to the grain's own force, floored at 1e-6 of the largest
        # (grains with nearly cancelling forces)
        worst_f = max(worst_f, df / max(norm3(r, "fx", "fy", "fz"),
                                        1e-6 * fscale))
        worst_t = max(worst_t, dt / max(norm3(r, "tqx", "tqy", "tqz"),
                                        1e-6 * tscale, 1e-300))
    print("%s: run 0 forces max rel %.2e, torques max rel %.2e" %
          (tag, worst_f, worst_t))
    check(worst_f < 1e-9, "%s: forces differ by %.3e" % (tag, worst_f))
    check(worst_t < 1e-9, "%s: torques differ by %.3e" % (tag, worst_t))
    if virial_path:
        vir = {}
        with open(virial_path) as f:
            for ln in f:
                p = ln.split()
                vir[int(p[0])] = [float(x) for x in p[1:]]
        worst_v = 0.0
        for i, r in lf.items():
            if r["type"] != 1:
                continue  # frozen-frozen contacts are not computed
            lv = [r["c_sa[%d]" % k] for k in range(1, 7)]
            sc = max(abs(x) for x in lv)
            if sc == 0:
                check(max(abs(x) for x in vir[i]) == 0, "virial of a free grain")
                continue
            worst_v = max(worst_v, max(abs(a - b) for a, b in
                                       zip(lv, vir[i])) / sc)
        print("%s: run 0 per-grain virial (mobile) max rel %.2e" %
              (tag, worst_v))
        check(worst_v < 1e-9, "%s: virials differ by %.3e" % (tag, worst_v))


def unwrapped(r, box):
    return (r["x"] + r["ix"] * box[0], r["y"] + r["iy"] * box[1], r["z"])


def box_of(data):
    head, _, _ = L.read_data(data)
    lx = ly = None
    for ln in head:
        p = ln.split()
        if "xlo" in p:
            lx = float(p[1]) - float(p[0])
        if "ylo" in p:
            ly = float(p[1]) - float(p[0])
    return lx, ly


def gaps(lf, cf, box):
    dx = dv = 0.0
    for i, r in lf.items():
        a, b = unwrapped(r, box), unwrapped(cf[i], box)
        dx = max(dx, max(abs(p - q) for p, q in zip(a, b)))
        dv = max(dv, max(abs(r[k] - cf[i][k]) for k in ("vx", "vy", "vz")))
    return dx, dv


def compare_trajectory(lmp, cr, tag, box):
    for step, (tx, tv) in sorted(TOL.items()):
        dx, dv = gaps(lmp[step], cr[step], box)
        print("%s: step %d max |dx| = %.2e m, max |dv| = %.2e m/s" %
              (tag, step, dx, dv))
        check(dx < tx, "%s: step %d positions differ by %.3e m" %
              (tag, step, dx))
        check(dv < tv, "%s: step %d velocities differ by %.3e m/s" %
              (tag, step, dv))


def y_bounds(data):
    head, _, _ = L.read_data(data)
    for ln in head:
        p = ln.split()
        if "ylo" in p:
            return float(p[0]), float(p[1])
    raise RuntimeError("no ylo yhi in " + data)


def init_data(args, base=True):
    prep = os.path.join(args.work, "prep.data")
    if not os.path.exists(prep):
        sys.exit("no %s: run the prep case first" % prep)
    # one file per case: ctest runs the cases in parallel in one directory
    name = ("init_%s.data" if base else "init_floor_%s.data") % args.case
    out = os.path.join(args.work, name)
    src = prep
    if not base:
        head, atoms, vel = L.read_data(prep)
        for i in atoms:
            atoms[i][0] = "1"
        src = os.path.join(args.work, "prep_nobase_%s.data" % args.case)
        L.write_data(src, head, atoms, vel)
    L.randomize_velocities(src, out)
    return out


def case_prep(args):
    os.makedirs(args.work, exist_ok=True)
    path = L.prep_packing(args.work)
    _, atoms, _ = L.read_data(path)
    frozen = sum(1 for a in atoms.values() if a[0] == "2")
    print("packing %s: %d grains, %d frozen" % (path, len(atoms), frozen))
    check(len(atoms) >= 400 and frozen > 20, "unexpected test packing")


def case_forces(args):
    data = init_data(args)
    lmp, cr = run_both(args, data, 0, 1, "forces")
    compare_forces(lmp[0], cr[0], "base",
                   os.path.join(args.work, "cr_forces.virial"))


def case_trajectory(args):
    data = init_data(args)
    box = box_of(data)
    lmp, cr = run_both(args, data, 1000, 100, "traj")
    compare_trajectory(lmp, cr, "base, 1 thread", box)
    lmp2, cr2 = run_both(args, data, 1000, 100, "traj2", threads=2)
    compare_trajectory(lmp2, cr2, "base, 2 threads", box)


def case_floor(args):
    data = init_data(args, base=False)
    box = box_of(data)
    lmp, cr = run_both(args, data, 1000, 100, "floor")
    wall = sum(1 for r in lmp[0].values() if r["z"] < 0.5 * r["diameter"])
    print("floor: %d grains touch the floor" % wall)
    check(wall > 10, "the floor case needs floor contacts")
    compare_forces(lmp[0], cr[0], "floor")
    compare_trajectory(lmp, cr, "floor", box)


def wall_grains(frame, ylo, yhi):
    """Mobile grains overlapping the lo and the hi wall; grains whose centre
    is outside [ylo, yhi]."""
    lo = sum(1 for r in frame.values()
             if r["type"] == 1 and r["y"] - ylo < 0.5 * r["diameter"])
    hi = sum(1 for r in frame.values()
             if r["type"] == 1 and yhi - r["y"] < 0.5 * r["diameter"])
    out = sum(1 for r in frame.values() if not ylo < r["y"] < yhi)
    return lo, hi, out


def case_walls(args):
    prep = L.prep_packing(args.work, out="prep_walls.data", N=500, hd=4,
                          deck=L.walled_prep_deck())
    data = os.path.join(args.work, "init_walls.data")
    L.randomize_velocities(prep, data)
    ylo, yhi = y_bounds(data)
    box = box_of(data)
    lmp, cr = run_both(args, data, 0, 1, "walls_forces", walls="grains")
    lo, hi, _ = wall_grains(lmp[0], ylo, yhi)
    print("walls: %d mobile grains overlap the lo wall, %d the hi wall "
          "(box y %.6g .. %.6g m)" % (lo, hi, ylo, yhi))
    check(lo >= 5 and hi >= 5, "the walls case needs grains on both walls")
    compare_forces(lmp[0], cr[0], "walls (grains' friction)",
                   os.path.join(args.work, "cr_walls_forces.virial"))
    lmp, cr = run_both(args, data, 0, 1, "walls_forces_mu", walls=0.3)
    compare_forces(lmp[0], cr[0], "walls (friction 0.3)",
                   os.path.join(args.work, "cr_walls_forces_mu.virial"))
    for threads in (1, 2):
        tag = "walls_traj%d" % threads
        lmp, cr = run_both(args, data, 1000, 100, tag, threads=threads,
                           walls=0.3)
        compare_trajectory(lmp, cr, "walls, %d thread(s)" % threads, box)
        for name, dump in (("lmp", lmp), ("creepd", cr)):
            lo, hi, out = wall_grains(dump[1000], ylo, yhi)
            print("walls, %d thread(s), %s, step 1000: %d / %d grains on "
                  "the walls, %d outside" % (threads, name, lo, hi, out))
            check(out == 0, "%s: %d grains crossed a side wall" % (name, out))


DATA_DECK = """units si
atom_style sphere
atom_modify map array
boundary p p fm
read_data {src}
write_data {dst}
"""


def case_data(args):
    data = init_data(args)
    ours = os.path.join(args.work, "ours.data")
    subprocess.run([args.tool, "--data", data, "--steps", "0", "--write-data",
                    ours, "--E", repr(E)], check=True)
    L.run_lmp(DATA_DECK.format(src="ours.data", dst="theirs.data"), args.work,
              "in.data")
    _, a0, v0 = L.read_data(data)
    _, a1, v1 = L.read_data(os.path.join(args.work, "theirs.data"))
    check(sorted(a0) == sorted(a1), "ids differ after the round trip")
    worst_rho = 0.0
    for i in a0:
        p, q = [float(x) for x in a0[i]], [float(x) for x in a1[i]]
        # type, diameter, x y z, images exact; density to 2 ulp
        same = p[0] == q[0] and p[1] == q[1] and p[3:] == q[3:]
        check(same, "atom %d changed: %s -> %s" % (i, a0[i], a1[i]))
        worst_rho = max(worst_rho, abs(p[2] - q[2]) / p[2])
        pv, qv = [float(x) for x in v0[i]], [float(x) for x in v1[i]]
        check(pv == qv, "velocities of atom %d changed" % i)
    print("data round trip: %d atoms, density max rel change %.1e" %
          (len(a0), worst_rho))
    check(worst_rho < 5e-16, "density changed by %.2e" % worst_rho)


def lmp_restitution(args, e, v):
    log = L.run_lmp(L.RESTITUTION_DECK, args.work,
                    "in.rest_%g_%g" % (e, v),
                    dict(E=5e10, e=e, v=v, dt=7e-8))
    with open(log) as f:
        for ln in f:
            if ln.startswith("RESULT"):
                return float(ln.split("e_meas=")[1].split()[0])
    raise RuntimeError("no RESULT line in " + log)


def ours_restitution(args, e, v):
    out = subprocess.run([args.tool, "--collide", repr(v), "--damping",
                          "tsuji", "--e", repr(e), "--E", "5e10", "--dt",
                          "7e-8"], check=True, capture_output=True,
                         text=True).stdout
    return float(out.split()[1])


def case_restitution(args):
    os.makedirs(args.work, exist_ok=True)
    for e, v in [(0.01, 0.1), (0.5, 0.1), (0.9, 0.1), (0.01, 0.01),
                 (0.01, 1.0)]:
        a, b = lmp_restitution(args, e, v), ours_restitution(args, e, v)
        print("tsuji e=%g v=%g: LAMMPS %.5f creepd %.6f (rel %.1e)" %
              (e, v, a, b, (b - a) / a))
        check(abs(b - a) < 0.01 * a, "tsuji e=%g v=%g: %g vs LAMMPS %g" %
              (e, v, b, a))


def case_growth(args):
    data = init_data(args)
    box = box_of(data)
    lmp, cr = run_both(args, data, 20000, 500, "growth")
    print("step  max|dx| (m)  max|dv| (m/s)")
    for step in sorted(lmp):
        dx, dv = gaps(lmp[step], cr[step], box)
        print("%5d  %.2e     %.2e" % (step, dx, dv))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tool", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("case")
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    globals()["case_" + args.case](args)
    if failures:
        print("%d check(s) failed" % len(failures))
        sys.exit(1)


if __name__ == "__main__":
    main()
