"""test_permissions: what the daemon writes is 0640 or stricter (docs/daemon.md,
"Faults: disk, signals, permissions"): the database and its WAL, results
(HDF5 and JSON), uploaded packings, the lock and journal files, directories
0750, under the default umask 027; a config umask that would let others
read is refused at start, naming the key.  A job that fails or is
cancelled before writing anything leaves no directory behind.  Listening
on 0.0.0.0 logs a warning.

usage: test_permissions.py CREEPD_SELFTEST"""
import os
import subprocess
import tempfile

from harness import Daemon, check, main
from sweep_util import lattice_lammps_data


def modes_under(top):
    """(path, mode) of every file and directory under top, top excluded."""
    found = []
    for root, dirs, files in os.walk(top):
        for name in dirs + files:
            path = os.path.join(root, name)
            found.append((os.path.relpath(path, top), os.lstat(path).st_mode & 0o777))
    return found


def written_files(binary):
    d = Daemon(binary, workers=1)
    try:
        d.start()
        ok = d.submit({"duration_s": 0, "n": 16})["id"]
        landscape = d.submit(kind="landscape", preset="ocr-fig5")["id"]
        failed = d.submit({"duration_s": 0, "fail": True})["id"]
        cancelled = d.submit({"duration_s": 30})["id"]
        text, _grains = lattice_lammps_data()
        status, _h, body = d.request("POST", "/v1/packings", text.encode(),
                                     {"Content-Type": "application/x-lammps-data"})
        check(status == 201, "upload: %d %r" % (status, body))
        for job_id, state in ((ok, "succeeded"), (landscape, "succeeded"), (failed, "failed")):
            d.wait_state(job_id, state, timeout=120)
        d.wait_state(cancelled, "running")
        d.delete("/v1/jobs/%d" % cancelled)
        d.wait_state(cancelled, "cancelled")
        check(d.stop() == 0, "clean exit\n" + d.log_text())
        found = modes_under(d.data_dir)
        names = [p for p, _m in found]
        for want in ("creepd.db", "outcomes.journal", "creepd.lock", "results/%d/result.h5" % ok,
                     "results/%d/result.json" % landscape, "packings/pk-0001.h5"):
            check(want in names, "%s written (found %r)" % (want, names))
        loose = [(p, oct(m)) for p, m in found if m & 0o027]
        check(not loose, "group-writable or others-readable files: %r" % loose)
        for job_id in (failed, cancelled):
            check(not os.path.exists(os.path.join(d.data_dir, "results", str(job_id))),
                  "job %d left a directory: %r" % (job_id, names))
    finally:
        d.cleanup()


def loose_umask_refused(binary):
    with tempfile.TemporaryDirectory(prefix="creepd-umask-") as top:
        conf = os.path.join(top, "creepd.conf")
        with open(conf, "w") as f:
            f.write("umask = 022\n")
        out = subprocess.run([binary, "serve", "--config", conf, "--data-dir", os.path.join(top, "var"),
                              "--port", "0"], capture_output=True, text=True, timeout=30)
        check(out.returncode == 2 and "umask" in out.stderr and "027" in out.stderr,
              "umask = 022 refused: %d %r" % (out.returncode, out.stderr))
        check(not os.path.exists(os.path.join(top, "var")), "nothing made by a refused start")


def wildcard_warned(binary):
    d = Daemon(binary, workers=1, extra=["--listen", "0.0.0.0", "--insecure-http"])
    try:
        d.start()
        check(d.stop() == 0, "clean exit")
        check("listening on every interface (0.0.0.0)" in d.log_text(), "the 0.0.0.0 warning\n" + d.log_text())
    finally:
        d.cleanup()


def test(binary, *_unused):
    written_files(binary)
    loose_umask_refused(binary)
    wildcard_warned(binary)


if __name__ == "__main__":
    main(test)
