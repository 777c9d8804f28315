"""test_sweep_kill9: kill -9 the daemon while both angles of a sweep run
(each has written a checkpoint), restart it, and the sweep completes from
its checkpoints (the job's work directory survived, the angles say
"resumed") with results equal, bit for bit, to an uninterrupted run of the
same spec with `creepd run` (same threads per angle; that run takes the
angles one at a time, the daemon two at once).  Afterwards the work
directory is gone, the prepared packing kept, no temporary file left."""
import json
import os
import shutil
import subprocess
import tempfile

import h5py
import numpy

from harness import Daemon, check, check_clean_stop, main
from sweep_util import first_difference, require_sweep_kind, science, submit, sweep_spec

# About 4 s per angle in a release build: long enough to be killed mid-run
# after a checkpoint (checkpoint_interval_s = 1).
SPEC = sweep_spec(name="kill9", run_steps=150000, average_last_steps=75000, samples=50)


def reference(binary, workdir):
    spec_path = os.path.join(workdir, "spec.json")
    with open(spec_path, "w") as f:
        json.dump(SPEC, f)
    out = os.path.join(workdir, "ref")
    run = subprocess.run([binary, "run", spec_path, "--out", out, "--threads", "1"],
                         capture_output=True, text=True, timeout=600)
    check(run.returncode == 0, "creepd run failed: %s" % run.stderr[-2000:])
    with open(os.path.join(out, "result.json")) as f:
        return json.load(f), os.path.join(out, "result.h5")


def checkpoints(d, job_id):
    work = os.path.join(d.data_dir, "results", str(job_id), "checkpoint")
    return [os.path.join(work, "angle-%03d" % k, "checkpoint.h5") for k in range(2)]


def same_profiles(path_a, path_b):
    """Every profile dataset of every angle, bitwise."""
    with h5py.File(path_a, "r") as a, h5py.File(path_b, "r") as b:
        for theta in ("theta_deg=10", "theta_deg=35"):
            ga, gb = a[theta + "/perturbation_m=0/profile"], b[theta + "/perturbation_m=0/profile"]
            check(sorted(ga) == sorted(gb), "profile datasets")
            for name in ga:
                x, y = ga[name][...], gb[name][...]
                check(x.tobytes() == y.tobytes(), "%s/%s differs bitwise" % (theta, name))


def test(binary, *_unused):
    work = tempfile.mkdtemp(prefix="creepd-sweep-kill9-")
    d = Daemon(binary, workers=2, extra=["--checkpoint-interval-s", "1"]).start()
    require_sweep_kind(d)
    try:
        job_id = submit(d, SPEC)["id"]
        paths = checkpoints(d, job_id)

        def both_checkpointed():
            job = d.job(job_id)
            check(job["state"] in ("queued", "running"), "sweep ended before the kill: %s" % job["state"])
            return all(os.path.exists(p) for p in paths)

        d.wait_until("a checkpoint of each angle", both_checkpointed, timeout=300)
        d.kill9()
        (state, attempts), = d.sql("SELECT state, attempts FROM jobs WHERE id = ?", (job_id,))
        check(state == "running" and attempts == 1, "after kill -9: %s, %d attempts" % (state, attempts))
        check(all(os.path.exists(p) for p in paths), "checkpoints survive kill -9")
        packing = os.path.join(d.data_dir, "results", str(job_id), "checkpoint", "packing.h5")
        check(os.path.exists(packing), "the prepared packing survives in the work directory")

        d.start()
        done = d.wait_state(job_id, ("succeeded", "failed", "cancelled"), timeout=600)
        check(done["state"] == "succeeded", "after restart: %s %r\n%s" % (done["state"], done["error"], d.log_text()))
        (attempts,), = d.sql("SELECT attempts FROM jobs WHERE id = ?", (job_id,))
        check(attempts == 2, "attempts %d" % attempts)
        status, res, _ = d.get("/v1/jobs/%d/result" % job_id)
        check(all(a["run"]["resumed"] for a in res["angles"]), "every angle resumed from its checkpoint: %r"
              % [a["run"]["resumed"] for a in res["angles"]])

        ref, ref_h5 = reference(binary, work)
        check(not any(a["run"]["resumed"] for a in ref["angles"]), "the reference ran straight through")
        diff = first_difference(science(ref), science(res))
        check(diff is None, "resumed sweep differs from the uninterrupted run: %s" % diff)
        same_profiles(ref_h5, os.path.join(d.data_dir, "results", str(job_id), "result.h5"))

        result_dir = os.path.join(d.data_dir, "results", str(job_id))
        work_dir = os.path.join(result_dir, "checkpoint")
        d.wait_until("the work directory removed", lambda: not os.path.exists(work_dir))
        check(os.path.exists(os.path.join(result_dir, "packing.h5")), "prepared packing kept")
        check_clean_stop(d)
        check(d.sqlite3_shell("PRAGMA integrity_check").strip() == "ok", "integrity_check")
    finally:
        d.cleanup()
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main(test)
