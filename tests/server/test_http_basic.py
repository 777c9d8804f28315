"""test_http_basic: the daemon end to end over HTTP with the selftest kind:
submit, poll, result JSON, HDF5 download (h5py, SHA-256), priority order,
failure, cancel of a queued and of a running job, reuse, list paging,
health, version, metrics, and a clean SIGTERM exit."""
import hashlib
import io
import re
import sys
import time

import h5py
import numpy

from harness import Daemon, check, main


def submit_poll_result(d):
    job = d.submit({"n": 7, "duration_s": 0.2}, name="first")
    check(job["state"] == "queued" and job["name"] == "first", "new job %r" % job)
    check(re.fullmatch(r"[0-9a-f]{64}", job["spec_hash"]), "spec_hash")
    done = d.wait_state(job["id"], "succeeded")
    check(done["progress"]["fraction"] == 1, "progress at end %r" % done["progress"])
    check(done["started_at"] and done["finished_at"] and done["error"] is None, "timestamps %r" % done)
    check(isinstance(done["params"]["duration_s"], float), "params keep types")
    status, result, _ = d.get(done["links"]["result"])
    check(status == 200, "result -> %d" % status)
    check(result["job_id"] == job["id"] and result["sum_squares"] == 91, "result %r" % result)  # 0..6 squared
    check(result["duration_s"] == 0.2, "the run saw duration_s=0.2: %r" % result)
    # The selftest kind's own table (declared by the kind, nowhere else).
    rows = d.sql("SELECT mode, n, sum_squares FROM selftest_summaries WHERE job_id = ?", (job["id"],))
    check(rows == [("sleep", 7, 91)], "selftest_summaries row %r" % rows)
    status, headers, data = d.request("GET", done["links"]["result_h5"])
    check(status == 200 and headers["content-type"] == "application/x-hdf5", "h5 %d %r" % (status, headers))
    check(int(headers["content-length"]) == len(data), "Content-Length")
    check(headers["x-content-sha256"] == hashlib.sha256(data).hexdigest(), "X-Content-SHA256")
    with h5py.File(io.BytesIO(data), "r") as f:
        squares = f["squares"][...]
        check(numpy.array_equal(squares, numpy.arange(7.0) ** 2), "squares %r" % squares)
        check(f["squares"].attrs["units"] in (b"1", "1"), "units attribute")
    return job["id"]


def priority_and_failure(d):
    # One worker: a blocker runs while three wait; once it is cancelled the
    # highest priority goes first.
    blocker = d.submit({"duration_s": 60})
    d.wait_state(blocker["id"], "running")
    low = d.submit({"duration_s": 0, "n": 2}, priority=-5)
    high = d.submit({"duration_s": 0, "n": 3}, priority=50)
    failing = d.submit({"duration_s": 0, "fail": True}, priority=-10)
    d.delete("/v1/jobs/%d" % blocker["id"])
    low_done = d.wait_state(low["id"], "succeeded")
    high_done = d.wait_state(high["id"], "succeeded")
    check(high_done["started_at"] <= low_done["started_at"], "priority order %s %s" % (
        high_done["started_at"], low_done["started_at"]))
    failed = d.wait_state(failing["id"], "failed")
    check(failed["error"]["code"] == "no_steady_state" and failed["error"]["field"] == "params.fail",
          "failed job error %r" % failed["error"])
    status, body, _ = d.get(failed["links"]["result"])
    check(status == 409 and body["error"]["code"] == "conflict", "result of failed job -> %d" % status)


def cancels(d):
    running = d.submit({"duration_s": 60})
    d.wait_state(running["id"], "running")
    queued = d.submit({"duration_s": 60})
    status, job, _ = d.delete("/v1/jobs/%d" % queued["id"])
    check(status == 200 and job["state"] == "cancelled", "cancel queued -> %d %s" % (status, job["state"]))
    status, job, _ = d.delete("/v1/jobs/%d" % running["id"])
    check(status == 200, "cancel running -> %d" % status)
    check(job["state"] in ("running", "cancelled"), "cancel running state %s" % job["state"])
    if job["state"] == "running":
        check(job["progress"]["message"] == "cancelling", "message %r" % job["progress"])
    done = d.wait_state(running["id"], "cancelled", timeout=10)
    check(done["finished_at"] is not None, "cancelled job has finished_at")
    status, body, _ = d.delete("/v1/jobs/%d" % running["id"])
    check(status == 409 and body["error"]["code"] == "conflict", "cancel again -> %d" % status)
    return running["id"], queued["id"]


def reuse(d, first_id):
    job = d.submit({"n": 7, "duration_s": 0.2}, reuse=True)
    check(job["state"] == "succeeded" and job["reused_from"] == first_id, "reuse %r" % job)
    status, result, _ = d.get("/v1/jobs/%d/result" % job["id"])
    check(status == 200 and result["job_id"] == job["id"] and result["sum_squares"] == 91, "reused result")
    fresh = d.submit({"n": 7, "duration_s": 0.2})
    check(fresh["state"] == "queued" and fresh["reused_from"] is None, "no reuse unless asked")
    d.wait_state(fresh["id"], "succeeded")


def paging(d):
    status, everything, _ = d.get("/v1/jobs?limit=500")
    total = len(everything["jobs"])
    check(status == 200 and total >= 8 and everything["next_cursor"] is None, "full list")
    ids, cursor = [], None
    for _ in range(100):
        path = "/v1/jobs?limit=3" + ("&cursor=" + cursor if cursor else "")
        status, page, _ = d.get(path)
        check(status == 200 and len(page["jobs"]) <= 3, "page %s" % path)
        for j in page["jobs"]:
            check("spec" not in j and "params" not in j, "list items are light")
        ids += [j["id"] for j in page["jobs"]]
        cursor = page["next_cursor"]
        if cursor is None:
            break
    check(ids == sorted(ids, reverse=True) and len(ids) == total == len(set(ids)), "paging %r" % ids)
    status, page, _ = d.get("/v1/jobs?state=cancelled&kind=selftest")
    check(status == 200 and len(page["jobs"]) == 3 and all(j["state"] == "cancelled" for j in page["jobs"]),
          "state filter")
    status, body, _ = d.get("/v1/jobs?limit=0")
    check(status == 422 and body["error"]["field"] == "limit", "limit=0 -> 422")


def idle_health(d, timeout=10.0):
    """/v1/health once the worker has let go of its last job.  A job's state
    is final in the store a moment before its worker frees its slot, so
    right after wait_state the gauge may still count it busy."""
    deadline = time.monotonic() + timeout
    while True:
        status, health, _ = d.get("/v1/health")
        if status != 200 or health.get("workers_busy") == 0 or time.monotonic() > deadline:
            return status, health
        time.sleep(0.02)


def system(d):
    status, health = idle_health(d)
    disk = health.pop("disk", None)
    check(status == 200 and health == {"status": "ok", "workers": 1, "workers_busy": 0, "queue_depth": 0}
          and disk["status"] == "ok" and disk["free_bytes"] >= disk["min_free_bytes"] == 268435456,
          "health %r" % health)
    status, version, _ = d.get("/v1/version")
    check(version["name"] == "creepd" and version["api"] == "v1" and "selftest" in version["kinds"]
          and "selftest_cli" not in version["kinds"], "version %r" % version)
    status, text, headers = d.get("/metrics")
    text = text.decode()
    check(status == 200 and headers["content-type"].startswith("text/plain; version=0.0.4"), "metrics type")
    counts = dict(re.findall(r'^creepd_jobs\{state="(\w+)"\} (\d+)$', text, re.M))
    rows = dict(d.sql("SELECT state, count(*) FROM jobs GROUP BY state"))
    for state in ("queued", "running", "succeeded", "failed", "cancelled"):
        check(int(counts[state]) == rows.get(state, 0), "metrics jobs{%s}=%s, store %s" % (state, counts[state], rows.get(state)))
    check(re.search(r'^creepd_http_requests_total\{route="/v1/jobs",status="201"\} [1-9]', text, re.M), "POST counter")
    check(re.search(r'^creepd_http_requests_total\{route="/v1/jobs/\{id\}",status="409"\} 1$', text, re.M), "409 counter")
    check(re.search(r'^creepd_http_request_duration_seconds_count\{route="/v1/jobs/\{id\}"\} [1-9]', text, re.M), "histogram")
    check(re.search(r'^creepd_workers 1$', text, re.M) and re.search(r'^creepd_queue_depth 0$', text, re.M), "gauges")


def test(binary, *_unused):
    d = Daemon(binary, workers=1).start()
    try:
        first = submit_poll_result(d)
        priority_and_failure(d)
        cancels(d)
        reuse(d, first)
        paging(d)
        system(d)
        rc = d.stop()
        check(rc == 0, "exit status %d after SIGTERM\n%s" % (rc, d.log_text()))
        check(not d.tmp_files(), "temporary files left: %r" % d.tmp_files())
        check(d.sqlite3_shell("PRAGMA integrity_check").strip() == "ok", "integrity_check")
    finally:
        d.cleanup()


if __name__ == "__main__":
    main(test)
