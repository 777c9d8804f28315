#!/usr/bin/python3
"""plot.py: plots and summary of the dem_sweep validation run (run.sh).

Reads the sweep's result JSON (GET /v1/jobs/{id}/result) and writes into
OUT_DIR, for each perturbation amplitude A (file suffix _A0, _A1, ...):
  ux_profiles_A*.svg   u_x(z) per angle, log scale, error bars, z_c marked
  mu_profiles_A*.svg   mu_grain(z) (the paper's per-grain friction) per angle
  collapse_A*.svg      u_x/u_x(z_c) against mu/mu_c with the sweep's fits
and summary.json (per-angle values, collapse fits, repose angle).
Plain SVG from the plotting class of docs/dem-physics/summarize.py.

usage: plot.py RESULT.json OUT_DIR
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "dem-physics"))
from summarize import COLORS, Plot  # noqa: E402


def per_angle(a):
    run = a.get("run") or {}
    d = run.get("d_mean_m")
    zc = a.get("z_c_m")
    return {"theta_deg": a["theta_deg"], "perturbation_m": a["perturbation_m"],
            "state": a.get("state"), "flowing": a.get("flowing"),
            "surface_u_x_m_s": a.get("surface_u_x_m_s"),
            "surface_flow_thickness_d": (a["surface_flow_thickness_m"] / d)
            if d and a.get("surface_flow_thickness_m") is not None else None,
            "z_c_d": zc / d if zc is not None and d else None,
            "u_x_c_m_s": a.get("u_x_c_m_s"), "mu_c": a.get("mu_c"), "mu_c_err": a.get("mu_c_err"),
            "creep_length_d": ((a.get("transition") or {}).get("creep_length_m") or 0) / d
            if d and (a.get("transition") or {}).get("creep_length_m") else None,
            "layer_top_d": run.get("layer_top_m") / d if d and run.get("layer_top_m") else None,
            "simulated_s": run.get("simulated_s"), "wall_s": a.get("wall_s")}


def plots_for(angles, collapse, tag, out):
    d = angles[0]["run"]["d_mean_m"]
    A = angles[0]["perturbation_m"]
    pu = Plot(f"u_x(z), A = {A:g} m (displacement-based)", "u_x (m/s)",
              "height above the floor (d_mean)", xlog=True)
    pm = Plot(f"mu_grain(z), A = {A:g} m (per-grain ratios)", "mu_grain",
              "height above the floor (d_mean)")
    pc = Plot(f"collapse, A = {A:g} m", "mu / mu_c", "u_x / u_x(z_c)", ylog=True)
    for i, a in enumerate(angles):
        if a.get("state") != "done":
            continue
        p, c = a["profile"], COLORS[i % len(COLORS)]
        z = [v / d for v in p["z_m"]]
        lab = f"{a['theta_deg']:g} deg" + (" (flow)" if a.get("flowing") else "")
        pu.add(p["u_x_m_s"], z, lab, c, err=p["u_x_m_s_err"])
        pm.add(p["mu_grain"], z, lab, c, err=p["mu_grain_err"])
        if a.get("z_c_m") is not None:
            pu.mark(a["u_x_c_m_s"], a["z_c_m"] / d, c)
            if a.get("mu_c") is not None:
                pm.mark(a["mu_c"], a["z_c_m"] / d, c)
    if collapse:
        pts = collapse.get("points") or []
        th = collapse.get("point_theta_deg") or []
        for i, t in enumerate(sorted(set(th))):
            xs = [p[0] for p, q in zip(pts, th) if q == t]
            ys = [p[1] for p, q in zip(pts, th) if q == t]
            pc.add(xs, ys, f"{t:g} deg", COLORS[i % len(COLORS)], line=False)
        k = (collapse.get("creep_fit") or {}).get("k")
        if k is not None:
            xs = [0.5 + 0.005 * i for i in range(101)]
            pc.curve(xs, [math.exp(k * (x - 1)) for x in xs], f"creep fit k = {k:.2f}", "black")
        fl = collapse.get("flow_fit") or {}
        if fl.get("beta") is not None and fl.get("log_A") is not None:
            xs = [fl.get("x_lo", 1.05) + 0.01 * i for i in range(100)]
            pc.curve(xs, [math.exp(fl["log_A"]) * (x - 1) ** fl["beta"] for x in xs],
                     f"flow fit beta = {fl['beta']:.2f}", "gray")
        pc.hline(1.0, "gray")
    for name, plot in (("ux_profiles", pu), ("mu_profiles", pm), ("collapse", pc)):
        if not plot.series:  # e.g. no flowing angle: no collapse points
            continue
        with open(os.path.join(out, f"{name}_{tag}.svg"), "w") as f:
            f.write(plot.svg())


def main():
    res_path, out = sys.argv[1], sys.argv[2]
    with open(res_path) as f:
        res = json.load(f)
    angles = res["angles"]
    amps = sorted({a["perturbation_m"] for a in angles})
    coll = res.get("collapse_by_perturbation") or ([res["collapse"]] if res.get("collapse") else [])
    by_amp = {c.get("perturbation_m"): c for c in coll}
    summary = {"angles": [per_angle(a) for a in angles],
               "collapses": [{k: v for k, v in c.items()
                              if k not in ("points", "point_theta_deg", "mu_over_mu_c_vs_inertial",
                                           "inertial_theta_deg")} for c in coll],
               "repose_angle_deg": res.get("repose_angle_deg")}
    for i, A in enumerate(amps):
        group = sorted([a for a in angles if a["perturbation_m"] == A], key=lambda a: a["theta_deg"])
        plots_for(group, by_amp.get(A), f"A{i}", out)
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    for a in summary["angles"]:
        print(" ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in a.items()))
    for c in summary["collapses"]:
        print(json.dumps(c))


if __name__ == "__main__":
    main()
