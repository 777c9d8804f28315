"""test_sweep_presets: the dem_sweep presets over HTTP (docs/sweep.md,
"Presets"), submitted as `{"kind": "dem_sweep", "preset": NAME}` like the
landscape presets.

With the default limits of this small server, paper-fig2 is refused with
the cost limit's normal 422 (field `params`, the estimate and the limit)
and an unknown name with a 422 on `preset` listing the known ones;
paper-fig2-small is accepted, and with overrides its params are the
preset's with the overrides laid over.  Restarted with its limits raised by
a config file, the daemon accepts paper-fig2.  Each preset job's canonical
params, submitted again as a plain spec, make the same spec hash: a preset
is one more way to write a spec.  A landscape job keeps the single worker
busy, so no sweep starts; every job is cancelled and the daemon exits
cleanly."""
import copy
import os

from harness import Daemon, check, check_clean_stop, main
from sweep_util import require_sweep_kind

# Hours of explicit steps: holds the one worker while sweeps are queued.
BLOCKER = {"kind": "landscape", "name": "blocker", "preset": "ocr-fig5",
           "params": {"cells": 4000, "scheme": "explicit"}}
RAISED = "sweep_max_grain_steps = 1e15\nsweep_max_mpi_ranks = 32\n"


def refused(d, spec, field, words):
    status, body, _ = d.post_json(spec)
    err = body.get("error", {})
    check(status == 422 and err.get("code") == "validation_failed" and err.get("field") == field,
          "%r: %d %r, want 422 on %s" % (spec, status, body, field))
    for w in words:
        check(w in err["message"], "%r not in %r" % (w, err["message"]))


def accepted(d, spec):
    """Submits spec (201), then its canonical params as a plain spec: the
    same spec hash.  Returns the first job."""
    status, job, _ = d.post_json(spec)
    check(status == 201 and job["state"] == "queued", "%r: %d %r" % (spec, status, job))
    status, plain, _ = d.post_json({"kind": "dem_sweep", "params": job["params"]})
    check(status == 201 and plain["spec_hash"] == job["spec_hash"],
          "%s: the canonical params as a plain spec: %d %r" % (spec.get("preset"), status, plain))
    return job, plain


def busy(d):
    status, job, _ = d.post_json(BLOCKER)
    check(status == 201, "blocker: %d %r" % (status, job))
    d.wait_state(job["id"], "running")
    return job


def cancel_all(d, jobs):
    for job in jobs:
        status, _body, _ = d.delete("/v1/jobs/%d" % job["id"])
        check(status == 200, "cancel %d: %d" % (job["id"], status))
    for job in jobs:
        d.wait_state(job["id"], "cancelled", timeout=60)


def test(binary, *_unused):
    d = Daemon(binary, workers=1).start()
    conf = d.data_dir + ".conf"
    try:
        require_sweep_kind(d)
        jobs = [busy(d)]
        refused(d, {"kind": "dem_sweep", "preset": "paper-fig2"}, "params",
                ["estimated cost 54780 grains", "7.176e+14 grain-steps",
                 "exceeds this server's limit of 1e+13 grain-steps"])
        refused(d, {"kind": "dem_sweep", "preset": "paper-fig3"}, "preset",
                ['"paper-fig2", "paper-fig2-small"', 'got "paper-fig3"'])
        refused(d, {"kind": "dem_sweep", "preset": 2}, "preset", ["must be a string"])

        small, plain = accepted(d, {"kind": "dem_sweep", "name": "small", "preset": "paper-fig2-small"})
        p = small["params"]
        check(p["engine"] == "native" and p["side_walls"]["type"] == "flat" and
              p["velocity_window"] == "since_tilt", "paper-fig2-small: %r" % p)
        # Overrides merge: objects key by key, a null removes the preset's field.
        over, plain2 = accepted(d, {"kind": "dem_sweep", "preset": "paper-fig2-small",
                                    "params": {"theta_deg": [24], "box": {"L_x_d": 40},
                                               "velocity_window": None}})
        want = copy.deepcopy(p)
        want["theta_deg"] = [24.0]
        want["box"]["L_x_d"] = 40.0
        del want["velocity_window"]
        check(over["params"] == want, "overrides: %r\nwant %r" % (over["params"], want))
        jobs += [small, plain, over, plain2]
        cancel_all(d, jobs[1:] + jobs[:1])
        check(d.stop() == 0, "clean exit\n" + d.log_text())

        # A daemon whose limits are raised (a cluster's) takes paper-fig2.
        with open(conf, "w") as f:
            f.write(RAISED)
        d.extra = ["--config", conf]
        d.start()
        jobs = [busy(d)]
        big, plain = accepted(d, {"kind": "dem_sweep", "preset": "paper-fig2"})
        p = big["params"]
        check(p["grains"]["count"] == 54780 and p["engine"] == "lammps" and p["mpi_ranks"] == 32 and
              p["timestep_s"] == 7e-8 and p["contact"]["E_Pa"] == 5e10 and
              p["side_walls"] == {"type": "flat", "friction": 0.5}, "paper-fig2: %r" % p)
        cancel_all(d, [big, plain] + jobs)
        check_clean_stop(d)
    finally:
        d.cleanup()
        if os.path.exists(conf):
            os.unlink(conf)


if __name__ == "__main__":
    main(test)
