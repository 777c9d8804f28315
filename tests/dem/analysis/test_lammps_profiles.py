#!/usr/bin/python3
"""test_lammps_profiles: statistics of the native engine against LAMMPS.

One packing (prepared by creepd, 800 grains, 16 x 4 d_mean box, E = 5e5 Pa)
is tilted in both engines with the same parameters (Hertz-Mindlin, tsuji
damping as LAMMPS 29 Sep 2021 computes it, frozen base, floor wall), once
well above the thin layer's repose (flowing) and once well below (creeping).
Both are measured by the same code: creepd's `dem` kind measures its own run;
LAMMPS writes per-grain dumps (positions, images, velocities, compute
stress/atom NULL virial) every sample_every steps of the same window, and
`dem_analysis_tool dump-profiles` feeds them through the same window and
profile functions.  The trajectories part after a few hundred steps (chaos),
so what must agree are the statistics.  The bins have a fixed width (half a
mean diameter from the floor up) so that both runs bin the same heights (by
default the bins end at the top of the layer, which one saltating grain can
move).  For every well-filled bin, the
profiles of u_x, mu, mu_grain (the mean of per-grain ratios, which checks
the per-grain virials), packing fraction and sigma_zz agree within their combined error
bars (jackknife over time blocks), bin by bin within 4 sigma and on average
(chi^2 per bin below 3).  Two absolute floors are added to the error bars,
because within-run errors measure time fluctuations only: the creeping
layer's (1e-4 m/s, 0.01 in mu, 0.005 in packing fraction) for rare slips,
and 0.01 in packing fraction for the flowing layer, whose structure
(layering) differs between realizations by 0.01-0.02 and persists through
the window (measured here: sigma_zz agrees to ~2% where phi differs).

usage: test_lammps_profiles.py TOOL WORKDIR
"""
import json
import math
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import lmp_common as L  # noqa: E402

DECK = L.INCLINE_SETUP.replace("{ld}", "") + """fix grav all gravity 9.81 vector {gx!r} 0 {gz!r}
timestep {dt!r}
neighbor 0.001 bin
neigh_modify delay 0 every 1 check yes
compute sa all stress/atom NULL virial
thermo 5000
run {pre}
dump d all custom {every} {dump} id type x y z ix iy vx vy vz radius mass c_sa[1] c_sa[2] c_sa[3] c_sa[4] c_sa[5] c_sa[6]
dump_modify d format float %.12g sort id
run {window}
"""

CASES = [("flowing", 26.0), ("creeping", 16.0)]
STEPS, WINDOW, EVERY, BLOCKS, BIN_D = 16000, 8000, 100, 8, 1.0
E, E_REST, NU, MU = 5e5, 0.01, 0.45, 0.5


def run(cmd, **kw):
    t0 = time.time()
    subprocess.run(cmd, check=True, **kw)
    return time.time() - t0


def spec(theta):
    return {"kind": "dem", "params": {
        "packing": {"lammps_data": "packing.data"},
        "contact": {"E_Pa": E, "poisson": NU, "friction": MU, "restitution": E_REST,
                    "damping": "tsuji"},
        "timestep_s": "auto", "theta_deg": theta, "steps": STEPS,
        "average_last_steps": WINDOW, "sample_every": EVERY, "blocks": BLOCKS,
        "bin_width_d": BIN_D, "bin_weighting": "volume", "stress_kinetic": True}}


def compare(name, a, b, fields, floors):
    """Returns failure messages; prints a table."""
    pa, pb = a["profile"], b["profile"]
    fails, lines = [], []
    for field, floor in zip(fields, floors):
        chi2, n, worst = 0.0, 0, 0.0
        for k, z in enumerate(pa["z_m"]):
            va, vb = pa[field][k], pb[field][k]
            ea, eb = pa[field + "_err"][k], pb[field + "_err"][k]
            if None in (va, vb, ea, eb) or min(pa["n_grains"][k], pb["n_grains"][k]) < 5:
                continue
            sig = math.sqrt(ea * ea + eb * eb + floor * floor)
            dev = abs(va - vb) / sig
            chi2 += dev * dev
            n += 1
            worst = max(worst, dev)
            if field == "u_x_m_s":
                lines.append(f"  z={z:.4f} {field}: creepd {va:.4g} +- {ea:.2g}, "
                             f"lammps {vb:.4g} +- {eb:.2g} ({dev:.1f} sigma)")
        print(f"{name} {field}: {n} bins, chi2/bin {chi2 / max(n, 1):.2f}, worst {worst:.2f} sigma")
        if n < 8:
            fails.append(f"{name} {field}: only {n} comparable bins")
        elif worst > 4 or chi2 / n > 3:
            fails.append(f"{name} {field}: worst {worst:.2f} sigma, chi2/bin {chi2 / n:.2f}")
    print("\n".join(lines))
    return fails


def main():
    tool, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    os.chdir(work)
    t = run([tool, "prepare", "--grains", "800", "--lx-d", "16", "--ly-d", "4",
             "--E", repr(E), "--settle-s", "1.5", "--seed", "11",
             "--data", "packing.data"], stdout=subprocess.DEVNULL)
    print(f"prepared 800 grains in {t:.1f} s")
    fails = []
    for name, theta in CASES:
        os.makedirs(name, exist_ok=True)
        with open(f"{name}/spec.json", "w") as f:
            json.dump(spec(theta), f)
        t_c = run([tool, "run-kind", "--spec", f"{name}/spec.json", "--out", name])
        with open(f"{name}/result.json") as f:
            native = json.load(f)
        dt = native["run"]["timestep_s"]
        th = math.radians(theta)
        with open(f"{name}/in.lmp", "w") as f:
            f.write(DECK.format(data="packing.data", E=E, e=E_REST, nu=NU, mu=MU,
                                gx=math.sin(th), gz=-math.cos(th), dt=dt,
                                pre=STEPS - WINDOW, window=WINDOW, every=EVERY,
                                dump=f"{name}/dump.txt"))
        t_l = run(["lmp", "-in", f"{name}/in.lmp", "-log", f"{name}/log.lammps",
                   "-screen", "none"])
        run([tool, "dump-profiles", "--spec", f"{name}/spec.json", "--dump",
             f"{name}/dump.txt", "--dt", repr(dt), "--out", f"{name}/lammps.json"])
        with open(f"{name}/lammps.json") as f:
            lmp = json.load(f)
        print(f"{name} (theta {theta}): creepd {t_c:.1f} s, lmp {t_l:.1f} s; surface u_x "
              f"creepd {native['surface_u_x_m_s']:.4g}, lammps {lmp['surface_u_x_m_s']:.4g} m/s")
        floors = (1e-4, 0.01, 0.01, 0.005, 1.0) if name == "creeping" else (0.0, 0.0, 0.0, 0.01, 0.0)
        fails += compare(name, native, lmp,
                         ["u_x_m_s", "mu", "mu_grain", "packing_fraction", "sigma_zz_Pa"],
                         floors)
        os.remove(f"{name}/dump.txt")
    for f in fails:
        print("FAIL", f)
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
