"""test_sweep_e2e: a small dem_sweep (200 grains, two angles, a few thousand
steps) submitted over HTTP to a daemon with two worker slots, followed to
the end, and checked where users find it:

* GET /v1/jobs/{id}: progress.angles[] (one per angle, the fields creepctl
  draws bars from), the two slots granted to the sweep;
* the result JSON: the shape issue 5 names, packing_id of the prepared
  packing;
* SQL (sqlite3 shell): dem_sweep_angles and dem_sweep_bins hold exactly the
  result's numbers, SELECT theta_deg, mu_c works, and the summary row
  (its reason columns: the result's KEY_reason beside each null);
* HDF5 (GET result.h5, h5py): every angle's profile equals the JSON's;
* the prepared packing: registered (source sweep), downloadable, and a
  second sweep from it by id reproduces the first sweep's angles exactly;
* the work directory is gone, the packing kept;
* the sweep queries documented in docs/daemon.md run with the sqlite3 shell
  and agree with the API."""
import json
import math
import os
import re
import subprocess

import h5py
import numpy

from harness import Daemon, check, check_clean_stop, main
from sweep_util import first_difference, require_sweep_kind, science, submit, sweep_spec

PROFILE_KEYS = ("z_m", "u_x_m_s", "u_x_inst_m_s", "mu", "packing_fraction", "inertial_number",
                "shear_rate_1_s", "sigma_xz_Pa", "sigma_n_Pa")


def same_number(json_value, other):
    """JSON numbers are written shortest-round-trip, NaN as null."""
    if json_value is None:
        return other is None or (isinstance(other, float) and math.isnan(other))
    return other == json_value


def shell_json(d, sql):
    out = subprocess.run(["sqlite3", "-readonly", "-json", d.db_path(), sql],
                         capture_output=True, text=True, timeout=30)
    check(out.returncode == 0, "sqlite3 failed on %r: %s" % (sql, out.stderr))
    return json.loads(out.stdout) if out.stdout.strip() else []


def check_result_shape(res):
    check(res["kind"] == "dem_sweep" and res["engine"] == "native" and res["partial"] is False,
          "result header %r" % {k: res.get(k) for k in ("kind", "engine", "partial")})
    check([a["theta_deg"] for a in res["angles"]] == [10, 35], "angles %r" % [a["theta_deg"] for a in res["angles"]])
    for a in res["angles"]:
        for k in ("perturbation_m", "z_c_m", "u_x_c_m_s", "mu_c", "surface_u_x_m_s", "profile", "state"):
            check(k in a, "angle field %s" % k)
        check(a["state"] == "done" and a["perturbation_m"] == 0, "angle state %r" % a["state"])
        n = len(a["profile"]["z_m"])
        check(n == 10, "bins %d" % n)
        for k in PROFILE_KEYS:
            check(len(a["profile"][k]) == n, "profile.%s length" % k)
    for k in ("beta", "beta_err", "mu_c", "points"):
        check(k in res["collapse"], "collapse.%s" % k)
    check("repose_angle_deg" in res, "repose_angle_deg")
    # 35 degrees flows, 10 does not: the steep angle's surface moves faster.
    lo, hi = res["angles"]
    check(hi["surface_u_x_m_s"] > lo["surface_u_x_m_s"], "surface velocity grows with the angle")


def check_sql(d, job_id, res):
    rows = shell_json(d, "SELECT theta_deg, perturbation_m, mu_c, z_c_m, u_x_c_m_s, state, bins "
                         "FROM dem_sweep_angles WHERE job_id = %d ORDER BY theta_deg" % job_id)
    check(len(rows) == 2, "dem_sweep_angles rows %r" % rows)
    for row, a in zip(rows, res["angles"]):
        check(row["theta_deg"] == a["theta_deg"] and row["state"] == "done" and row["bins"] == 10,
              "angle row %r" % row)
    # Exact values through Python's sqlite3 (the shell prints 15 digits).
    exact = d.sql("SELECT theta_deg, mu_c, z_c_m, u_x_c_m_s, surface_u_x_m_s FROM dem_sweep_angles "
                  "WHERE job_id = ? ORDER BY theta_deg", (job_id,))
    for (theta, mu_c, z_c, u_c, surf), a in zip(exact, res["angles"]):
        for name, got in (("mu_c", mu_c), ("z_c_m", z_c), ("u_x_c_m_s", u_c), ("surface_u_x_m_s", surf)):
            check(same_number(a[name], got), "dem_sweep_angles.%s at %g: %r vs %r" % (name, theta, got, a[name]))
    bins = d.sql("SELECT theta_deg, bin, z_m, u_x_m_s, u_x_inst_m_s, mu, packing_fraction, "
                 "inertial_number, shear_rate_1_s, sigma_xz_Pa, sigma_n_Pa FROM dem_sweep_bins "
                 "WHERE job_id = ? ORDER BY theta_deg, bin", (job_id,))
    check(len(bins) == 20, "dem_sweep_bins rows: %d" % len(bins))
    cols = ("z_m", "u_x_m_s", "u_x_inst_m_s", "mu", "packing_fraction", "inertial_number",
            "shear_rate_1_s", "sigma_xz_Pa", "sigma_n_Pa")
    for row in bins:
        a = res["angles"][0 if row[0] == 10 else 1]
        for name, got in zip(cols, row[2:]):
            check(same_number(a["profile"][name][row[1]], got), "bin %d %s at %g" % (row[1], name, row[0]))
    summary = shell_json(d, "SELECT engine, collapse_angles, failed_angles, repose_angle_deg, mu_c, "
                            "packing_source, grains FROM dem_sweep_summaries WHERE job_id = %d" % job_id)
    check(len(summary) == 1 and summary[0]["engine"] == "native" and summary[0]["collapse_angles"] == 2
          and summary[0]["failed_angles"] == 0 and summary[0]["packing_source"] == "prepared"
          and summary[0]["grains"] == 200, "summary row %r" % summary)
    # Each reason column holds the result's KEY_reason (NULL where the value is there).
    c = res["collapse"]
    reasons = {"beta_reason": c.get("beta_reason"), "beta_err_reason": c.get("beta_err_reason"),
               "mu_c_reason": c.get("mu_c_reason"), "mu_c_err_reason": c.get("mu_c_err_reason"),
               "creep_k_reason": c["creep_fit"].get("k_reason"),
               "repose_reason": res.get("repose_angle_deg_reason"),
               "repose_below_reason": c["repose"].get("below_deg_reason")}
    row = d.sql("SELECT %s FROM dem_sweep_summaries WHERE job_id = ?" % ", ".join(reasons), (job_id,))
    check(row == [tuple(reasons.values())], "reason columns %r, the result's %r" % (row, reasons))
    angle_reasons = d.sql("SELECT z_c_reason, z_c_err_reason, mu_c_reason FROM dem_sweep_angles "
                          "WHERE job_id = ? ORDER BY theta_deg", (job_id,))
    want = [(a.get("z_c_m_reason"), a.get("z_c_err_m_reason"), a.get("mu_c_reason")) for a in res["angles"]]
    check(angle_reasons == want, "angle reason columns %r, the result's %r" % (angle_reasons, want))


def check_hdf5(d, job_id, res):
    status, data, headers = d.get("/v1/jobs/%d/result.h5" % job_id)
    check(status == 200 and int(headers["content-length"]) == len(data), "result.h5 download")
    path = os.path.join(d.data_dir, "dl-%d.h5" % job_id)
    with open(path, "wb") as f:
        f.write(data)
    with h5py.File(path, "r") as f:
        check(f.attrs["kind"] in (b"dem_sweep", "dem_sweep"), "kind attribute")
        for a in res["angles"]:
            g = f["theta_deg=%.10g/perturbation_m=0/profile" % a["theta_deg"]]
            for k in PROFILE_KEYS:
                got = g[k][...]
                check(all(same_number(j, float(h)) for j, h in zip(a["profile"][k], got)),
                      "HDF5 %s at %g differs from the JSON" % (k, a["theta_deg"]))
            check("units" in g["u_x_m_s"].attrs, "units attribute")


def documented_queries(doc_path):
    text = open(doc_path).read()
    found = dict(re.findall(r"<!-- query: ([\w-]+) -->\s*```sql\n(.*?)```", text, re.S))
    want = ("sweep-mu-c", "sweep-profile", "sweep-collapse", "sweep-summaries", "packings")
    check(all(k in found for k in want), "documented sweep queries: %r" % sorted(found))
    return found


def check_documented(d, doc_path, job_ids, res, pid):
    q = documented_queries(doc_path)
    rows = shell_json(d, q["sweep-mu-c"])
    check(len(rows) == 2 * len(job_ids) and {r["job_id"] for r in rows} == set(job_ids),
          "sweep-mu-c: %r" % rows)
    by_theta = {a["theta_deg"]: a for a in res["angles"]}
    for r in rows:
        a = by_theta[r["theta_deg"]]
        check((r["mu_c"] is None) == (a["mu_c"] is None), "sweep-mu-c mu_c %r" % r)
        if a["mu_c"] is not None:
            check(abs(r["mu_c"] - a["mu_c"]) <= 1e-12 * abs(a["mu_c"]), "sweep-mu-c %r" % r)
    rows = shell_json(d, q["sweep-profile"])
    steep = res["angles"][1]["profile"]
    check([r["bin"] for r in rows] == list(range(10)), "sweep-profile bins %r" % rows)
    check(all(abs(r["z_m"] - z) <= 1e-12 * abs(z) for r, z in zip(rows, steep["z_m"])), "sweep-profile z_m")
    rows = shell_json(d, q["sweep-collapse"])
    check(len(rows) > 0 and all(r["theta_deg"] == 35 for r in rows if r["job_id"] == job_ids[0]),
          "sweep-collapse: only the angle with a kink: %r" % rows[:3])
    rows = shell_json(d, q["sweep-summaries"])
    check([r["job_id"] for r in rows] == job_ids and rows[0]["prepared_packing"] == int(pid[3:])
          and rows[1]["prepared_packing"] is None, "sweep-summaries %r" % rows)
    rows = shell_json(d, q["packings"])
    check([(r["packing"], r["source"], r["job_id"]) for r in rows] == [(pid, "sweep", job_ids[0])],
          "packings query %r" % rows)


def test(binary, doc_path=None, *_unused):
    d = Daemon(binary, workers=2).start()
    require_sweep_kind(d)
    try:
        job = submit(d, sweep_spec())
        job_id = job["id"]
        seen = d.wait_until("progress.angles of the running sweep",
                            lambda: (lambda j: j if j["progress"].get("angles") or j["state"] != "running"
                                     else None)(d.job(job_id)), timeout=120)
        done = d.wait_state(job_id, ("succeeded", "failed", "cancelled"), timeout=300)
        check(done["state"] == "succeeded", "sweep ended %s: %r\n%s" % (done["state"], done["error"], d.log_text()))
        for j in (seen, done):
            for a in j["progress"].get("angles", []):
                check(set(a) >= {"theta_deg", "perturbation_m", "fraction", "state"}, "angle progress %r" % a)
                check(0 <= a["fraction"] <= 1, "fraction %r" % a)
        angles = done["progress"]["angles"]
        check([a["theta_deg"] for a in angles] == [10, 35] and all(a["state"] == "done" and a["fraction"] == 1
                                                                  and a["eta_s"] == 0 for a in angles),
              "final per-angle progress %r" % angles)
        check(done["progress"]["workers"] == 2, "the sweep got both slots: %r" % done["progress"])
        check("slots=2 of 2 parts" in d.log_text(), "slots logged")

        status, res, _ = d.get("/v1/jobs/%d/result" % job_id)
        check(status == 200, "result %d" % status)
        check_result_shape(res)
        check_sql(d, job_id, res)
        check_hdf5(d, job_id, res)
        rows = shell_json(d, "SELECT theta_deg, mu_c FROM dem_sweep_angles ORDER BY job_id, theta_deg")
        check([r["theta_deg"] for r in rows] == [10, 35], "SELECT theta_deg, mu_c: %r" % rows)

        # The prepared packing: registered, downloadable, reusable by id.
        result_dir = os.path.join(d.data_dir, "results", str(job_id))
        work_dir = os.path.join(result_dir, "checkpoint")
        d.wait_until("the work directory removed", lambda: not os.path.exists(work_dir))
        pid = res.get("packing_id")
        check(pid, "packing_id in the result: %r" % sorted(res))
        status, pk, _ = d.get("/v1/packings/%s" % pid)
        check(status == 200 and pk["source"] == "sweep" and pk["job_id"] == job_id and pk["grains"] == 200,
              "registered packing %r" % pk)
        status, data, _ = d.get("/v1/packings/%s.h5" % pid)
        with open(os.path.join(result_dir, "packing.h5"), "rb") as f:
            check(status == 200 and data == f.read(), "packing download is the prepared packing")
        again = sweep_spec(name="from-packing", packing={"id": pid})
        for k in ("grains", "box", "prepare"):
            del again["params"][k]
        job2 = submit(d, again)
        done2 = d.wait_state(job2["id"], ("succeeded", "failed", "cancelled"), timeout=300)
        check(done2["state"] == "succeeded", "sweep from %s: %r" % (pid, done2["error"]))
        status, res2, _ = d.get("/v1/jobs/%d/result" % job2["id"])
        check(res2["packing"]["source"] == "id" and res2["packing"]["id"] == pid, "packing %r" % res2["packing"])
        check("packing_id" not in res2, "a sweep from an id registers no new packing")
        diff = first_difference(science(res["angles"]), science(res2["angles"]))
        check(diff is None, "the angles from %s differ from the first sweep's: %s" % (pid, diff))
        if doc_path:
            check_documented(d, doc_path, [job_id, job2["id"]], res, pid)
        check_clean_stop(d)
    finally:
        d.cleanup()


if __name__ == "__main__":
    main(test)
