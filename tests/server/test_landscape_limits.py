"""test_landscape_limits: the landscape cost limits of the config file reach
the kind (issue 15).  Under landscape_max_cell_steps = 1e9 the ocr-fig5
preset (40 cells x the default 1e8 steps = 4e9 cell-steps) is refused 422 on
params.solver.max_steps naming the estimate and the limit, and accepted with
max_steps 1e7; under landscape_max_result_json_bytes = 1 MiB a job with 100
full-resolution snapshots of 20,000 cells is refused on params.snapshots_yr;
a limit that is not a number stops the daemon at start."""
import os
import shutil
import subprocess
import tempfile

from harness import Daemon, check, main


def config(lines):
    fd, path = tempfile.mkstemp(prefix="creepd-limits-", suffix=".conf")
    with os.fdopen(fd, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path


def submit(d, params):
    return d.post_json({"kind": "landscape", "preset": "ocr-fig5", "params": params})


def test(binary, *_unused):
    conf = config(["landscape_max_cell_steps = 1e9", "landscape_max_result_json_bytes = 1048576"])
    d = Daemon(binary, workers=1, extra=["--config", conf]).start()
    try:
        status, body, _ = submit(d, {})
        err = body.get("error", {})
        check(status == 422 and err.get("field") == "params.solver.max_steps", "%d %r" % (status, body))
        check("40 cells x 100000000 steps = 4e+09 cell-steps exceeds this server's limit of 1e+09"
              in err.get("message", ""), "message %r" % err)
        status, body, _ = submit(d, {"solver": {"max_steps": 10000000}})
        check(status == 201, "within the limit: %d %r" % (status, body))
        snaps = [1e5 * (k + 1) for k in range(100)]
        status, body, _ = submit(d, {"cells": 20000, "result_max_points": 2000001,
                                     "snapshots_yr": snaps, "solver": {"max_steps": 10000}})
        err = body.get("error", {})
        check(status == 422 and err.get("field") == "params.snapshots_yr" and
              "landscape_max_result_json_bytes" in err.get("message", ""), "%d %r" % (status, body))
        check(d.stop() == 0, "clean exit\n" + d.log_text())
    finally:
        d.cleanup()
        os.unlink(conf)
    bad = config(["landscape_max_cell_steps = lots"])
    data = tempfile.mkdtemp(prefix="creepd-limits-data-")
    try:
        out = subprocess.run([binary, "serve", "--config", bad, "--data-dir", data, "--port", "0"],
                             capture_output=True, timeout=30)
        check(out.returncode != 0 and b"landscape_max_cell_steps" in out.stderr,
              "a bad limit must stop the start: %d %r" % (out.returncode, out.stderr))
    finally:
        os.unlink(bad)
        shutil.rmtree(data)


if __name__ == "__main__":
    main(test)
