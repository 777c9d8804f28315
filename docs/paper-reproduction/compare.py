#!/usr/bin/python3
"""compare.py: the reproduction study's side-by-side table (docs/paper-reproduction.md).

Reads WORK_DIR/VARIANT/result.json (a dem_sweep result, run.sh) for every
variant named and writes, for the unperturbed runs (perturbation_m 0):

  results/comparison.json   every number of the table, per variant and angle
  stdout                    the table in Markdown

What each column is, and the criterion behind it:
  repose      between the highest static and the lowest flowing angle, and
              the estimate between them (collapse.repose, docs/sweep.md); a
              chain adds its theta_start (up) or theta_stop (down)
  surface/mid u_x at the layer's top bin over u_x at mid-depth (z = h/2), from the
              profile the transition used (since_tilt when stored) and from the
              averaging window,
              for the steepest flowing angle: >> 1 is a surface flow over a
              slower bulk, ~1 (or < 10) a layer flowing through its depth
  decades     log10 of u_x at the top bin over u_x 2 d above the floor, same
              angle and profile: the span from the surface flow to the creep
  z_c/h       the kink's height over the layer height, same angle
  creep l/d   the creep decay length below z_c (transition.creep_length_m)
              in mean diameters, same angle
  mu_c        per flowing angle, with its jackknife error; "common" when the
              spread (max - min) is within 2 of the largest errors
  beta        the collapse's flow-branch exponent and its error
  creep (0)   creep without perturbation: at the highest static angle, the
              share of bulk bins (above 2 d, below the top 2 d) whose u_x
              exceeds 3 of its errors, and the median |u_x| against the
              median error (the noise floor)

usage: compare.py WORK_DIR VARIANT...
"""
import json
import math
import os
import statistics
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PAPER_E_PA = 5e10  # glass (Table S2)


def fnum(v, fmt="%.3g"):
    return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) else fmt % v


def profile_at(prof, key, z):
    zs = prof["z_m"]
    best = min(range(len(zs)), key=lambda i: abs(zs[i] - z))
    return prof[key][best]


def velocity_key(a):
    """The u_x profile the transition used (velocity_window)."""
    return "u_x_since_tilt_m_s" if a.get("velocity_window") == "since_tilt" else "u_x_m_s"


def top_over_mid(prof, key, h):
    if key not in prof:
        return None
    top = [u for z, u in zip(prof["z_m"], prof[key]) if u is not None and z < h]
    u_top, u_mid = (top[-1] if top else None), profile_at(prof, key, h / 2)
    return u_top / u_mid if u_top and u_mid and u_mid > 0 else None


def decades_top_to_floor(prof, key, h, d):
    """log10 of u_x at the top bin over u_x 2 d above the floor."""
    if key not in prof:
        return None
    top = [u for z, u in zip(prof["z_m"], prof[key]) if u is not None and z < h]
    u_low = profile_at(prof, key, 2 * d)
    return math.log10(top[-1] / u_low) if top and top[-1] and u_low and u_low > 0 else None


def angle_facts(a):
    run = a["run"]
    d = run["d_mean_m"]
    h = run["layer_top_m"]
    prof = a["profile"]
    key = velocity_key(a)
    cl = (a.get("transition") or {}).get("creep_length_m")
    return {"theta_deg": a["theta_deg"], "flowing": a["flowing"],
            "surface_u_x_m_s": a["surface_u_x_m_s"], "velocity_window": key,
            "u_top_over_mid": top_over_mid(prof, key, h),
            "u_top_over_mid_average_last": top_over_mid(prof, "u_x_m_s", h),
            "decades_top_to_floor": decades_top_to_floor(prof, key, h, d),
            "decades_top_to_floor_average_last": decades_top_to_floor(prof, "u_x_m_s", h, d),
            "z_c_over_h": a["z_c_m"] / h if a.get("z_c_m") is not None else None,
            "z_c_d": a["z_c_m"] / d if a.get("z_c_m") is not None else None,
            "creep_length_d": cl / d if cl is not None else None,
            "mu_c": a.get("mu_c"), "mu_c_err": a.get("mu_c_err"),
            "h_d": h / d, "simulated_s": run["simulated_s"], "window_s": run["window_s"]}


def creep_at(a, key=None):
    """Bulk bins of a static angle: share with u_x > 3 sigma, noise floor."""
    run, prof = a["run"], a["profile"]
    d, h = run["d_mean_m"], run["layer_top_m"]
    key = key or velocity_key(a)
    if key not in prof:
        return None
    rows = [(u, e) for z, u, e in zip(prof["z_m"], prof[key], prof[key + "_err"])
            if u is not None and e is not None and 2 * d < z < h - 2 * d]
    if not rows:
        return None
    sig = sum(1 for u, e in rows if u > 3 * e) / len(rows)
    return {"theta_deg": a["theta_deg"], "bins": len(rows), "share_above_3_sigma": sig,
            "median_abs_u_x_m_s": statistics.median(abs(u) for u, _ in rows),
            "median_err_m_s": statistics.median(e for _, e in rows),
            "creeps": sig >= 0.5}


def variant(work, name):
    with open(os.path.join(work, name, "result.json")) as f:
        r = json.load(f)
    # the unperturbed runs, or a perturbed-only variant's (lowest) amplitude
    amplitude = min(a["perturbation_m"] for a in r["angles"])
    angles = [a for a in r["angles"] if a["perturbation_m"] == amplitude and a.get("state") == "done"]
    facts = [angle_facts(a) for a in angles]
    col = next((c for c in r.get("collapse_by_perturbation") or []
                if c.get("perturbation_m") == amplitude), r.get("collapse") or {})
    flowing = [f for f in facts if f["flowing"]]
    static = [a for a in angles if not a["flowing"]]
    steep = max(flowing, key=lambda f: f["theta_deg"]) if flowing else None
    mus = [(f["mu_c"], f["mu_c_err"]) for f in flowing if f["mu_c"] is not None]
    common = None
    if len(mus) >= 2:
        spread = max(m for m, _ in mus) - min(m for m, _ in mus)
        errs = sorted((e for _, e in mus if e is not None), reverse=True)
        common = spread <= 2 * (errs[0] + (errs[1] if len(errs) > 1 else 0)) if errs else None
    pk, der = r["packing"], r["derived"]
    with open(os.path.join(HERE, "specs", name + ".json")) as f:
        spec = json.load(f)
    return {"variant": name, "perturbation_m": amplitude, "theta_deg": [a["theta_deg"] for a in angles],
            "any_flowing": bool(flowing),
            # requested_*: the names since issue 18 (docs/grains.md); older
            # results held the requested values under grains and d_mean_m
            "grains": pk.get("requested_grains", pk.get("grains")),
            "L_y_d": pk["L_y_m"] / pk.get("requested_d_mean_m", pk["d_mean_m"]),
            "E_Pa": spec["params"]["contact"]["E_Pa"],
            "hysteresis": col.get("hysteresis"),
            "timestep_s": der.get("timestep_s"), "repose_angle_deg": r.get("repose_angle_deg"),
            "repose": col.get("repose"), "steepest_flowing": steep, "angles": facts,
            "mu_c_common": common, "beta": col.get("beta"), "beta_err": col.get("beta_err"),
            "collapse_mu_c": col.get("mu_c"), "collapse_mu_c_err": col.get("mu_c_err"),
            "creep_k": (col.get("creep_fit") or {}).get("k"),
            "creep_without_perturbation": creep_at(max(static, key=lambda a: a["theta_deg"]))
            if static else None,
            "creep_without_perturbation_window": creep_at(max(static, key=lambda a: a["theta_deg"]),
                                                          "u_x_m_s") if static else None}


def repose(v):
    """Between the highest static and the lowest flowing angle (the
    collapse's repose, estimate in the middle); with a tilt chain also
    theta_start or theta_stop."""
    r = v.get("repose") or {}
    if not v["any_flowing"]:
        text = "> %g (none flows)" % max(v["theta_deg"])
    elif r.get("below_deg") is None:
        text = "< %g (all flow)" % min(v["theta_deg"])
    else:
        text = "%s-%s (%s)" % (fnum(r.get("below_deg"), "%g"), fnum(r.get("theta_deg"), "%g"),
                               fnum(r.get("estimate_deg"), "%g"))
    h = v.get("hysteresis") or {}
    for key, what in (("theta_start_deg", "theta_start"), ("theta_stop_deg", "theta_stop")):
        if key in h:
            value = h[key] if h[key] is not None else "> %g" % max(v["theta_deg"])
            text += "; %s %s" % (what, value if isinstance(value, str) else "%g" % value)
    return text


def table(rows):
    out = ["| variant | grains | L_y/d | E (Pa), softening | repose (deg) | surface/mid u_x "
           "(whole run; window) | decades top to 2 d (whole run; window) | z_c/h | creep l/d | mu_c per flowing angle | mu_c common | "
           "beta | creep without perturbation |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for v in rows:
        s = v["steepest_flowing"] or {}
        mus = ", ".join("%g: %s±%s" % (f["theta_deg"], fnum(f["mu_c"]), fnum(f["mu_c_err"], "%.2g"))
                        for f in v["angles"] if f["flowing"]) or "-"
        c, cw = v["creep_without_perturbation"], v["creep_without_perturbation_window"]
        name = v["variant"] + (" (A = %g m)" % v["perturbation_m"] if v["perturbation_m"] else "")
        # a flow-branch fit needs a flowing angle (a static one's post-tilt
        # slip can show a kink, but it is no flow)
        beta, beta_err = (v["beta"], v["beta_err"]) if v["any_flowing"] else (None, None)
        creep = ("%s at %g deg (%.0f%% of bins > 3 sigma; median abs(u_x) %s vs error %s m/s%s)"
                 % ("yes" if c["creeps"] else "no", c["theta_deg"], 100 * c["share_above_3_sigma"],
                    fnum(c["median_abs_u_x_m_s"], "%.1e"), fnum(c["median_err_m_s"], "%.1e"),
                    "; window: %s vs %s" % (fnum(cw["median_abs_u_x_m_s"], "%.1e"),
                                            fnum(cw["median_err_m_s"], "%.1e"))
                    if cw and cw is not c and v["steepest_flowing"] is not None
                    and (v["steepest_flowing"] or {}).get("velocity_window") != "u_x_m_s" else "")
                 if c else "- (no static angle)")
        if v["perturbation_m"]:
            creep = "n/a (perturbed)"
        where = "at %g deg" % s["theta_deg"] if s else ""
        ratio = "%s; %s" % (fnum(s.get("u_top_over_mid")), fnum(s.get("u_top_over_mid_average_last"))) \
            if s.get("velocity_window") == "u_x_since_tilt_m_s" else "-; %s" % fnum(s.get("u_top_over_mid"))
        decades = "%s; %s" % (fnum(s.get("decades_top_to_floor"), "%.1f"),
                              fnum(s.get("decades_top_to_floor_average_last"), "%.1f")) \
            if s.get("velocity_window") == "u_x_since_tilt_m_s" else \
            "-; %s" % fnum(s.get("decades_top_to_floor"), "%.1f")
        out.append("| %s | %s | %.0f | %s | %s | %s %s | %s | %s | %s | %s | %s | %s ± %s | %s |" % (
            name, v["grains"], v["L_y_d"],
            "%.3g, 1/%.0e" % (v["E_Pa"], PAPER_E_PA / v["E_Pa"]), repose(v),
            ratio, where, decades, fnum(s.get("z_c_over_h"), "%.2f"),
            fnum(s.get("creep_length_d"), "%.2f"), mus,
            {None: "-", True: "yes", False: "no"}[v["mu_c_common"]],
            fnum(beta), fnum(beta_err, "%.2g"), creep))
    return "\n".join(out)


def main():
    work, names = sys.argv[1], sys.argv[2:]
    rows = [variant(work, n) for n in names]
    here = os.path.dirname(os.path.abspath(__file__))
    os.makedirs(os.path.join(here, "results"), exist_ok=True)
    with open(os.path.join(here, "results", "comparison.json"), "w") as f:
        json.dump(rows, f, indent=1)
    print(table(rows))


if __name__ == "__main__":
    main()
