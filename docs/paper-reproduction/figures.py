#!/usr/bin/python3
"""figures.py: the paper's Figs 2, 3 and S2 redrawn from the reproduction runs.

Reads dem_sweep results (WORK_DIR/VARIANT/result.json, run.sh) and writes
plain SVG into docs/paper-reproduction/figures/ (the Plot class of
docs/dem-physics/summarize.py):

  fig2_VARIANT_ux.svg       Fig 2D: u_x(z) per angle (log), z_c marked.  With
                            velocity_window since_tilt the whole-run profile
                            is the line and the averaging window's is drawn
                            as open points, so both windows can be compared
  fig2_VARIANT_mu.svg       Fig 2E: mu(z) = sigma_xz / sigma_n per grain,
                            mu_c marked at z_c
  fig3_VARIANT_ux_mu.svg    Fig 3A: u_x against mu per angle
  fig3_VARIANT_collapse.svg Fig 3B: u_x/u_x(z_c) against mu/mu_c with the
                            sweep's fits and the paper's illustrative
                            curves (exp(mu/mu_c - 1) below, (mu/mu_c - 1)^(5/2)
                            above; "not fit to the data" in the paper)
  figS2.svg                 Fig S2 (with --s2 BASE PERTURBED): the collapse of
                            the unperturbed and the perturbed angles
  figS2_ux.svg              and their u_x(z) over the averaging window

usage: figures.py WORK_DIR VARIANT... [--s2 BASE_VARIANT PERTURBED_VARIANT]
"""
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "dem-physics"))
from summarize import COLORS, Plot  # noqa: E402


def load(work, name):
    with open(os.path.join(work, name, "result.json")) as f:
        return json.load(f)


def done(res, amplitude=0.0):
    return sorted((a for a in res["angles"] if a.get("state") == "done"
                   and a["perturbation_m"] == amplitude), key=lambda a: a["theta_deg"])


def velocity_key(a):
    """The profile the transition used (velocity_window)."""
    return "u_x_since_tilt_m_s" if a.get("velocity_window") == "since_tilt" else "u_x_m_s"


def label(a):
    return f"{a['theta_deg']:g} deg" + (" (flow)" if a.get("flowing") else "")


def fig2(res, name, out):
    angles = done(res)
    d = angles[0]["run"]["d_mean_m"]
    key = velocity_key(angles[0])
    window = "whole run since the tilt" if key != "u_x_m_s" else "averaging window"
    pu = Plot(f"{name}: u_x(z), line: {window}", "u_x (m/s)", "z (d_mean)", xlog=True)
    pm = Plot(f"{name}: mu(z) per grain", "mu = sigma_xz / sigma_n", "z (d_mean)")
    for i, a in enumerate(angles):
        p, c = a["profile"], COLORS[i % len(COLORS)]
        z = [v / d for v in p["z_m"]]
        # a static angle's whole-run error bars span decades (its one
        # post-tilt slip); only the flowing angles' are drawn
        pu.add(p[key], z, label(a), c, err=p[key + "_err"] if a.get("flowing") else None)
        if key != "u_x_m_s":
            pu.add(p["u_x_m_s"], z, f"{a['theta_deg']:g} deg, window", c, line=False)
        pm.add(p["mu_grain"], z, label(a), c, err=p["mu_grain_err"])
        if a.get("z_c_m") is not None:
            pu.mark(a["u_x_c_m_s"], a["z_c_m"] / d, c, "z_c")
            if a.get("mu_c") is not None:
                pm.mark(a["mu_c"], a["z_c_m"] / d, c, "mu_c")
    write(out, f"fig2_{name}_ux.svg", pu)
    write(out, f"fig2_{name}_mu.svg", pm)


def add_collapse(plot, col, tag, shift=0):
    pts, th = col.get("points") or [], col.get("point_theta_deg") or []
    for i, t in enumerate(sorted(set(th))):
        xs = [p[0] for p, q in zip(pts, th) if q == t]
        ys = [p[1] for p, q in zip(pts, th) if q == t]
        plot.add(xs, ys, f"{t:g} deg{tag}", COLORS[(i + shift) % len(COLORS)], line=False)


def x_span(col):
    """The collapse points' mu/mu_c range below and above 1."""
    xs = [p[0] for p in col.get("points") or [] if p[0] is not None]
    below, above = [x for x in xs if x < 1], [x for x in xs if x > 1]
    return (min(below) if below else 0.8), (max(above) if above else 1.5)


def grid(lo, hi, n=80):
    return [lo + (hi - lo) * i / n for i in range(n + 1)]


def paper_curves(plot, col):
    """The paper's illustrative relations (Fig 3B: "not fit to the data"):
    exp(mu/mu_c - 1) through (1, 1), and the 5/2 power anchored to this
    sweep's flow fit at mu/mu_c = 1.1 (the paper gives no prefactor)."""
    lo, hi = x_span(col)
    xs = grid(lo, 1.0)
    plot.curve(xs, [math.exp(x - 1) for x in xs], "paper: exp(mu/mu_c - 1)", "black")
    fl = col.get("flow_fit") or {}
    if fl.get("beta") is not None and fl.get("log_A") is not None:
        a = math.exp(fl["log_A"]) * 0.1 ** fl["beta"] / 0.1 ** 2.5
        xs = grid(1.02, hi)
        plot.curve(xs, [a * (x - 1) ** 2.5 for x in xs],
                   "paper: (mu/mu_c - 1)^(5/2), anchored at 1.1", "gray")


def fig3(res, name, out):
    angles = done(res)
    key = velocity_key(angles[0])
    pa = Plot(f"{name}: u_x against mu", "mu (per grain)", "u_x (m/s)", ylog=True)
    for i, a in enumerate(angles):
        p = a["profile"]
        pa.add(p["mu_grain"], p[key], label(a), COLORS[i % len(COLORS)], line=False)
    write(out, f"fig3_{name}_ux_mu.svg", pa)
    col = res.get("collapse") or {}
    beta = col.get("beta")
    pb = Plot(f"{name}: collapse, mu_c = {fmt(col.get('mu_c'))}, beta = {fmt(beta)}",
              "mu / mu_c", "u_x / u_x(z_c)", ylog=True)
    add_collapse(pb, col, "")
    fits(pb, col)
    paper_curves(pb, col)
    pb.hline(1.0, "gray")
    write(out, f"fig3_{name}_collapse.svg", pb)


def fits(plot, col):
    lo, hi = x_span(col)
    k = (col.get("creep_fit") or {}).get("k")
    if k is not None:
        xs = grid(lo, 1.0)
        plot.curve(xs, [math.exp(k * (x - 1)) for x in xs], f"creep fit k = {k:.1f}", "#884400")
    fl = col.get("flow_fit") or {}
    if fl.get("beta") is not None and fl.get("log_A") is not None:
        xs = grid(fl.get("x_lo", 1.05), hi)
        plot.curve(xs, [math.exp(fl["log_A"]) * (x - 1) ** fl["beta"] for x in xs],
                   f"flow fit beta = {fl['beta']:.2f}", "#004488")


def figS2(base, perturbed, out):
    p = Plot("Fig S2: collapse with and without the kicks (angles with a kink)",
             "mu / mu_c", "u_x / u_x(z_c)", ylog=True)
    amps = sorted({a["perturbation_m"] for a in perturbed["angles"]} - {0.0})
    thetas = {a["theta_deg"] for a in perturbed["angles"]}
    col0 = dict(base.get("collapse") or {})
    keep = [i for i, t in enumerate(col0.get("point_theta_deg") or []) if t in thetas]
    col0["points"] = [col0["points"][i] for i in keep]
    col0["point_theta_deg"] = [col0["point_theta_deg"][i] for i in keep]
    add_collapse(p, col0, ", A = 0")
    for c in perturbed.get("collapse_by_perturbation") or []:
        if c.get("perturbation_m") in amps:
            add_collapse(p, c, f", A = {c['perturbation_m']:g} m", shift=3)
    p.hline(1.0, "gray")
    write(out, "figS2.svg", p)
    figS2_profiles(base, perturbed, thetas, out)


def figS2_profiles(base, perturbed, thetas, out):
    """u_x(z) over the last window at the perturbed angles, with and without
    the kicks: the creep below the flow is where the paper sees the change."""
    p = Plot("Fig S2 (profiles): u_x(z) in the averaging window, A = 0 (line) and A > 0 (points)",
             "u_x (m/s)", "z (d_mean)", xlog=True)
    for i, t in enumerate(sorted(thetas)):
        c = COLORS[i % len(COLORS)]
        for res, line in ((base, True), (perturbed, False)):
            for a in res["angles"]:
                if a["theta_deg"] != t or a.get("state") != "done":
                    continue
                if line != (a["perturbation_m"] == 0):
                    continue
                d = a["run"]["d_mean_m"]
                prof = a["profile"]
                p.add(prof["u_x_m_s"], [z / d for z in prof["z_m"]],
                      f"{t:g} deg, A = {a['perturbation_m']:g} m", c, line=line, marker=not line)
    write(out, "figS2_ux.svg", p)


def fmt(v):
    return "-" if v is None else f"{v:.3g}"


def write(out, name, plot):
    with open(os.path.join(out, name), "w") as f:
        f.write(plot.svg())


def main():
    args = sys.argv[1:]
    s2 = None
    if "--s2" in args:
        i = args.index("--s2")
        s2, args = args[i + 1:i + 3], args[:i] + args[i + 3:]
    work, names = args[0], args[1:]
    out = os.path.join(HERE, "figures")
    os.makedirs(out, exist_ok=True)
    for n in names:
        res = load(work, n)
        fig2(res, n, out)
        fig3(res, n, out)
    if s2:
        figS2(load(work, s2[0]), load(work, s2[1]), out)


if __name__ == "__main__":
    main()
