"""test_sweep_cancel: DELETE of a running sweep stops all its angles at
their next cancel check and keeps what finished.

1. Both angles running on two slots: the job becomes `cancelled`, nothing
   had finished, so there is no result (409), no SQL row, no packing, and
   the work directory is removed.
2. Three angles on two slots: the first two finish, the third runs alone;
   cancelled then, the job keeps a partial result ("partial": true, the two
   finished angles, in the JSON, the HDF5 file and dem_sweep_angles).

The time from the DELETE answer to `cancelled` is printed; the kind polls
its cancel flag every ~100 ms, so it is well under a second (the check
here only bounds it loosely, not as a timing test)."""
import os
import time

from harness import Daemon, check, check_clean_stop, main
from sweep_util import require_sweep_kind, submit, sweep_spec

# Long angles: cancelled long before they could end.
LONG = dict(run_steps=2000000, average_last_steps=1000000, samples=20)


def angles(d, job_id):
    return d.job(job_id)["progress"].get("angles") or []


def cancel_and_time(d, job_id):
    status, job, _ = d.delete("/v1/jobs/%d" % job_id)
    check(status == 200 and job["state"] in ("running", "cancelled"), "DELETE -> %d %r" % (status, job["state"]))
    t0 = time.monotonic()
    done = d.wait_state(job_id, ("cancelled", "succeeded", "failed"), timeout=60)
    dt = time.monotonic() - t0
    check(done["state"] == "cancelled", "ended %s: %r" % (done["state"], done["error"]))
    print("job %d cancelled %.3f s after the DELETE answer" % (job_id, dt))
    check(dt < 10, "cancel took %.1f s" % dt)
    return done


def both_running(d, job_id):
    a = angles(d, job_id)
    return len(a) == 2 and all(x["state"] == "running" and x["step"] > 0 for x in a)


def third_alone(d, job_id):
    job = d.job(job_id)
    # A job that ended before the poll saw the window is a failure now, not
    # after the wait's timeout.
    check(job["state"] in ("queued", "running"), "the sweep ended (%s) before its third angle was seen "
          "running alone" % job["state"])
    a = job["progress"].get("angles") or []
    return (len(a) == 3 and [x["state"] for x in a] == ["done", "done", "running"]
            and a[2]["step"] > 0)


def test(binary, *_unused):
    d = Daemon(binary, workers=2).start()
    require_sweep_kind(d)
    try:
        # 1. nothing finished
        job_id = submit(d, sweep_spec(name="cancel-running", **LONG))["id"]
        d.wait_until("both angles running", lambda: both_running(d, job_id), timeout=300)
        done = cancel_and_time(d, job_id)
        check(done["progress"]["message"] == "cancelled", "message %r" % done["progress"]["message"])
        status, body, _ = d.get("/v1/jobs/%d/result" % job_id)
        check(status == 409, "no result without a finished angle: %d" % status)
        check(d.sql("SELECT count(*) FROM dem_sweep_angles WHERE job_id = ?", (job_id,))[0][0] == 0, "no rows")
        check(d.sql("SELECT count(*) FROM packings")[0][0] == 0, "no packing registered")
        work_dir = os.path.join(d.data_dir, "results", str(job_id), "checkpoint")
        d.wait_until("the work directory removed", lambda: not os.path.exists(work_dir))

        # 2. two of three angles finished
        spec = sweep_spec(name="cancel-partial", theta_deg=[10, 20, 35], run_steps=200000,
                          average_last_steps=100000)
        job_id = submit(d, spec)["id"]
        # Angles 0 and 1 start together and end together; angle 2 then runs
        # alone for as long as each of them took (about 5 s on an idle core;
        # at 60,000 steps the window was short enough for a loaded CI
        # machine's poll to miss it).
        d.wait_until("the third angle running alone", lambda: third_alone(d, job_id), timeout=300)
        done = cancel_and_time(d, job_id)
        check(done["progress"]["message"] == "cancelled; partial result kept", "message %r" % done["progress"])
        status, res, _ = d.get("/v1/jobs/%d/result" % job_id)
        check(status == 200 and res["partial"] is True, "partial result: %d %r" % (status, res.get("partial")))
        check([a["theta_deg"] for a in res["angles"]] == [10, 20], "finished angles %r" % res["angles"])
        status, data, _ = d.get("/v1/jobs/%d/result.h5" % job_id)
        check(status == 200 and data[:4] == b"\x89HDF", "partial HDF5")
        rows = d.sql("SELECT theta_deg, state FROM dem_sweep_angles WHERE job_id = ? ORDER BY theta_deg", (job_id,))
        check(rows == [(10.0, "done"), (20.0, "done")], "rows of the finished angles %r" % rows)
        work_dir = os.path.join(d.data_dir, "results", str(job_id), "checkpoint")
        d.wait_until("the work directory removed", lambda: not os.path.exists(work_dir))
        status, body, _ = d.delete("/v1/jobs/%d" % job_id)
        check(status == 409, "cancel of a cancelled job: %d" % status)
        check_clean_stop(d)
    finally:
        d.cleanup()


if __name__ == "__main__":
    main(test)
