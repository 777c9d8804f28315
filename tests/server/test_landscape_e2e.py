"""test_landscape_e2e: the production creepd runs the landscape and flux_fit
kinds end to end: the ocr-fig5 preset through the daemon (result JSON, HDF5,
summary row equal to the result), a run started from that job's final
profile ("initial": {"type": "job"}), a flux fit, reuse, and no test kinds
in the production binary."""
import io
import os

import h5py
import numpy

from harness import Daemon, check, main


def summary_text(d, job_id):
    status, headers, data = d.request("GET", "/v1/jobs/%d/summary" % job_id)
    check(status == 200 and headers.get("content-type", "").startswith("text/plain"),
          "summary of job %d -> %d %r" % (job_id, status, headers.get("content-type")))
    return data.decode()


def check_summary(d, job_id, reused_id):
    """GET /summary streams DIR/summary.txt, written when the job ended; a
    directory without one (a job from before summaries) gets it made once."""
    (result_dir,), = d.sql("SELECT result_dir FROM jobs WHERE id = ?", (job_id,))
    stored = os.path.join(d.data_dir, result_dir, "summary.txt")
    with open(stored) as f:
        written = f.read()
    check("relief" in written and written == summary_text(d, job_id), "the stored summary is served")
    check(summary_text(d, reused_id) == written, "a reusing job serves the same summary")
    os.unlink(stored)
    check(summary_text(d, job_id) == written and os.path.exists(stored),
          "a missing summary is made from the result, the same text, and stored")
    status, body, _ = d.get("/v1/jobs/999999/summary")
    check(status == 404, "summary of no job -> %d" % status)


def test(binary, *_unused):
    d = Daemon(binary, workers=2).start()
    try:
        status, version, _ = d.get("/v1/version")
        check("landscape" in version["kinds"] and "flux_fit" in version["kinds"],
              "production creepd has the landscape kinds")
        check("selftest" not in version["kinds"], "production creepd carries no test kinds")
        status, body, _ = d.post_json({"kind": "selftest"})
        check(status == 422 and body["error"]["field"] == "kind", "selftest refused by creepd")

        job = d.submit({}, kind="landscape", preset="ocr-fig5", name="ocr-fig5")
        done = d.wait_state(job["id"], ("succeeded", "failed"), timeout=120)
        check(done["state"] == "succeeded", "ocr-fig5: %r" % done["error"])
        check(done["params"]["flux_law"]["type"] == "glassy" and done["params"]["cells"] == 40, "canonical params")
        status, result, _ = d.get("/v1/jobs/%d/result" % job["id"])
        check(status == 200 and result["kind"] == "landscape" and result["job_id"] == job["id"], "result")
        check(abs(result["mass_balance_error"]) < 1e-9, "mass balance %g" % result["mass_balance_error"])
        check(result["steady"] is True, "ocr-fig5 reaches steady state in 20 Myr")
        status, headers, data = d.request("GET", "/v1/jobs/%d/result.h5" % job["id"])
        with h5py.File(io.BytesIO(data), "r") as f:
            z = f["/final/z_m"][...]
        check(status == 200 and len(z) == 40, "HDF5 final profile")
        check(numpy.allclose(z, result["final"]["z_m"], rtol=0, atol=0), "HDF5 and JSON agree")
        (relief, steady, law, mbe), = d.sql(
            "SELECT relief_m, steady, flux_law, mass_balance_error FROM landscape_summaries WHERE job_id = ?",
            (job["id"],))
        check(relief == result["relief_m"] and steady == 1 and law == "glassy" and mbe == result["mass_balance_error"],
              "summary row %r" % ((relief, steady, law, mbe),))

        # A run that starts from job 1's final profile.
        follow = d.submit({"initial": {"type": "job", "job_id": job["id"]},
                           "schedule": [{"duration_yr": 1e5, "uplift_m_per_yr": 0}], "snapshots_yr": [5e4]},
                          kind="landscape", preset="ocr-fig5")
        check(follow["spec"]["params"]["initial"] == {"type": "job", "job_id": job["id"]}, "spec as submitted")
        check(follow["params"]["initial"]["type"] == "profile"
              and numpy.allclose(follow["params"]["initial"]["z_m"], z, rtol=0, atol=0), "resolved initial profile")
        d.wait_state(follow["id"], "succeeded", timeout=120)
        status, body, _ = d.post_json({"kind": "landscape", "preset": "ocr-fig5",
                                       "params": {"initial": {"type": "job", "job_id": 999999}}})
        check(status == 422 and body["error"]["field"] == "params.initial.job_id", "unknown initial job -> %d" % status)

        fit = d.submit({"S": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8],
                        "q": [0.0002, 0.0004, 0.0007, 0.0011, 0.002, 0.005, 0.02, 0.08]}, kind="flux_fit")
        d.wait_state(fit["id"], "succeeded", timeout=120)
        status, fres, _ = d.get("/v1/jobs/%d/result" % fit["id"])
        (n_points, S_c), = d.sql("SELECT n_points, S_c FROM flux_fit_summaries WHERE job_id = ?", (fit["id"],))
        check(n_points == 8 and S_c == fres["fits"]["glassy"]["params"]["S_c"], "flux_fit summary row")
        # Every S the same: K and S_c of the nonlinear law are not identifiable, and the
        # row says why their errors are NULL.
        flat = d.submit({"S": [0.3] * 6, "q": [0.001, 0.0011, 0.0009, 0.00105, 0.00095, 0.001],
                         "laws": ["nonlinear"]}, kind="flux_fit")
        d.wait_state(flat["id"], "succeeded", timeout=120)
        status, flat_res, _ = d.get("/v1/jobs/%d/result" % flat["id"])
        why = flat_res["fits"]["nonlinear"]["sigma_reason"]
        row = d.sql("SELECT nonlinear_K_err_m2_per_yr, nonlinear_K_err_reason, nonlinear_S_c_err_reason "
                    "FROM flux_fit_summaries WHERE job_id = ?", (flat["id"],))
        check(row == [(None, why["K"], why["S_c"])] and "not identifiable" in why["K"],
              "unidentifiable flux_fit row %r, result %r" % (row, why))
        # The reference must name a succeeded job of the same kind, and nothing beside it.
        status, body, _ = d.post_json({"kind": "landscape", "preset": "ocr-fig5",
                                       "params": {"initial": {"type": "job", "job_id": fit["id"]}}})
        check(status == 422 and body["error"]["field"] == "params.initial.job_id"
              and "succeeded landscape job" in body["error"]["message"], "initial from a flux_fit job -> %d %r"
              % (status, body))
        status, body, _ = d.post_json({"kind": "landscape", "preset": "ocr-fig5",
                                       "params": {"initial": {"type": "job", "job_id": job["id"], "z_m": [0]}}})
        check(status == 422 and body["error"]["field"] == "params.initial", "job reference with extras -> %d" % status)

        # Units in names (issue 18): q_sc_m2_per_yr and the old q_sc are one
        # spec; canonical params keep the old name, so the hash is unchanged.
        check("q_sc" in done["params"]["flux_law"] and "q_sc_m2_per_yr" not in done["params"]["flux_law"],
              "canonical params keep q_sc: %r" % done["params"]["flux_law"])
        for spelling in ("q_sc_m2_per_yr", "q_sc"):
            same = d.submit({"flux_law": {"type": "glassy", spelling: 2.0e-3}}, kind="landscape",
                            preset="ocr-fig5", reuse=True)
            check(same["reused_from"] == job["id"] and same["spec_hash"] == done["spec_hash"],
                  "%s: the same spec as the preset's: %r" % (spelling, same))
        status, body, _ = d.post_json({"kind": "landscape", "preset": "ocr-fig5",
                                       "params": {"flux_law": {"type": "glassy", "q_sc": 1e-3,
                                                               "q_sc_m2_per_yr": 1e-3}}})
        check(status == 422 and body["error"]["field"] == "params.flux_law.q_sc"
              and "old name of q_sc_m2_per_yr" in body["error"]["message"], "both spellings -> %d %r" % (status, body))
        status, body, _ = d.post_json({"kind": "landscape", "preset": "ocr-fig5",
                                       "params": {"flux_law": {"type": "glassy", "q_sc": -1}}})
        check(status == 422 and body["error"]["field"] == "params.flux_law.q_sc", "the old name is named: %r" % body)
        fixed = d.submit({"S": [0.1, 0.2, 0.3, 0.4, 0.5], "q": [1e-4, 2e-4, 4e-4, 1e-3, 5e-3]}, kind="flux_fit",
                         preset="table-s1-yoo2007")
        check(fixed["params"]["glassy"]["fixed"] == {"S_c": 0.229, "q_sc": 1.66e-4}, "a fit preset's canonical fixed: %r"
              % fixed["params"]["glassy"]["fixed"])
        for spelling in ("q_sc_m2_per_yr", "q_sc"):
            over = d.submit({"S": [0.1, 0.2, 0.3, 0.4, 0.5], "q": [1e-4, 2e-4, 4e-4, 1e-3, 5e-3],
                             "glassy": {"fixed": {spelling: 1.66e-4}}}, kind="flux_fit", preset="table-s1-yoo2007")
            check(over["spec_hash"] == fixed["spec_hash"], "%s over the preset: the same spec" % spelling)
        d.wait_state(fixed["id"], ("succeeded", "failed"), timeout=120)

        # A field comparison: its RMSEs are shown and stored; a missing one says why.
        obs = d.submit({"observed": {"x_m": [5.0, 20.0, 35.0], "z_m": [9.0, 6.0, 2.0]}},
                       kind="landscape", preset="ocr-fig5")
        d.wait_state(obs["id"], "succeeded", timeout=120)
        status, ores, _ = d.get("/v1/jobs/%d/result" % obs["id"])
        fc = ores["field_comparison"]
        check(fc["rmse_z_m"] > 0 and fc["rmse_S"] is None and fc["rmse_S_reason"] == "params.observed gives no S",
              "field comparison %r" % {k: fc.get(k) for k in ("rmse_z_m", "rmse_S", "rmse_S_reason")})
        (pts, rz, rs), = d.sql("SELECT observed_points, rmse_z_m, rmse_S FROM landscape_summaries WHERE job_id = ?",
                               (obs["id"],))
        check(pts == 3 and rz == fc["rmse_z_m"] and rs is None, "stored RMSEs %r" % ((pts, rz, rs),))
        check(ores["x_c_m"] is not None or ores.get("x_c_m_reason"), "x_c_m or its reason")

        again = d.submit({}, kind="landscape", preset="ocr-fig5", reuse=True)
        check(again["state"] == "succeeded" and again["reused_from"] == job["id"], "reuse of ocr-fig5")
        check_summary(d, job["id"], again["id"])
        rc = d.stop()
        check(rc == 0, "exit status %d" % rc)
    finally:
        d.cleanup()


if __name__ == "__main__":
    main(test)
