"""test_fault_disk: the data directory fails under a running daemon
(docs/daemon.md, "Faults: disk, signals, permissions").  Each case mounts a
small tmpfs of its own (root only; the README's commands run as root) and
unmounts it on every exit path:

* full: the disk fills while a job runs.  Health turns 503 "degraded"
  (low_space), submissions and uploads 507, a cancel is refused (not 500,
  no hang); the job's outcome is kept and, once space is freed, stored:
  the job ends failed (io_error, no server path in its message), never
  left running, and new jobs run again.
* full at stop: the same, but the daemon is stopped while the disk is
  still full; the next start records the job as failed from
  outcomes.journal instead of re-running it.
* landscape at stop: the production binary's landscape kind, whose HDF5
  file's final flush fails: SIGTERM then exits 0 (it used to die of
  SIGSEGV inside HDF5's library shutdown).
* read-only: the data directory turned read-only (a read-only bind mount
  over it: Linux refuses `remount,ro` while the daemon holds files open
  for writing) makes health 503 (not_writable) and submissions and uploads
  503; the running job fails (never left running); made writable again,
  health is 200 and jobs run.
* deleted: the data directory deleted (then recreated) under the daemon:
  health 503 (replaced), submissions and uploads 503, nothing answered 201.

usage: test_fault_disk.py CREEPD_SELFTEST CREEPD"""
import contextlib
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

from harness import Daemon, Failure, check, main

MIN_FREE = 1 << 20  # --min-free-bytes of every daemon here


class Tmpfs:
    """A tmpfs of size bytes, mounted for the with-block and always unmounted."""

    def __init__(self, size):
        self.size = size
        self.path = tempfile.mkdtemp(prefix="creepd-fault-")

    def __enter__(self):
        out = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=%d" % self.size, "tmpfs", self.path],
                             capture_output=True, text=True)
        if out.returncode != 0:
            os.rmdir(self.path)
            raise Failure("mount -t tmpfs failed: %s" % out.stderr)
        return self

    def read_only(self, path):
        """Makes path read-only for every open from now on.  Linux refuses
        `mount -o remount,ro` while files are open for writing (the daemon
        always holds its database so), so a read-only bind mount goes over
        the directory instead: new opens, creations, statvfs and access see
        a read-only file system, as after a remount; descriptors opened
        before keep writing underneath."""
        for args in (["--bind", path, path], ["-o", "remount,bind,ro", path]):
            out = subprocess.run(["mount"] + args, capture_output=True, text=True)
            check(out.returncode == 0, "mount %s: %s" % (" ".join(args), out.stderr))
        self.ro_path = path

    def writable(self):
        if getattr(self, "ro_path", None):
            # Lazy: the daemon may hold files opened through the bind mount.
            out = subprocess.run(["umount", "-l", self.ro_path], capture_output=True, text=True)
            check(out.returncode == 0, "umount %s: %s" % (self.ro_path, out.stderr))
            self.ro_path = None

    def fill(self):
        """Writes a filler file until the file system is full."""
        fd = os.open(os.path.join(self.path, "filler"), os.O_WRONLY | os.O_CREAT, 0o600)
        try:
            while True:
                os.write(fd, b"\0" * 65536)
        except OSError:
            pass
        try:
            while True:
                os.write(fd, b"\0" * 512)
        except OSError:
            pass
        os.close(fd)

    def unfill(self):
        os.unlink(os.path.join(self.path, "filler"))

    def __exit__(self, *exc):
        self.writable()
        for _ in range(50):
            if subprocess.run(["umount", self.path], capture_output=True).returncode == 0:
                break
            time.sleep(0.1)
        else:
            subprocess.run(["umount", "-l", self.path])
        os.rmdir(self.path)
        return False


@contextlib.contextmanager
def daemon_on_tmpfs(size, binary, log_dir):
    """A started daemon whose data directory is on a tmpfs of size bytes;
    the daemon is killed and the tmpfs unmounted however the case ends."""
    with Tmpfs(size) as fs:
        d = Daemon(binary, workers=1, data_dir=os.path.join(fs.path, "var"),
                   extra=["--min-free-bytes", str(MIN_FREE)])
        # Off the tmpfs, so that the log survives a full disk; one per case.
        fd, d.log_path = tempfile.mkstemp(suffix=".log", dir=log_dir)
        os.close(fd)
        try:
            d.start()
            yield fs, d
        finally:
            d.cleanup()


def health(d):
    status, body, _ = d.get("/v1/health", token=None)
    return status, body


def refused(d, want_status, want_code):
    """A submission and an upload are both refused with want_status."""
    status, body, _ = d.post_json({"kind": "selftest", "params": {"duration_s": 0}})
    check(status == want_status and body["error"]["code"] == want_code,
          "submission while degraded: %d %r" % (status, body))
    status, _h, data = d.request("POST", "/v1/packings", b"x" * 4096, {"Content-Type": "text/plain"})
    check(status == want_status, "upload while degraded: %d %r" % (status, data))
    check("cannot create an upload file" not in d.log_text() and not d.tmp_files(),
          "a refused upload writes nothing")
    return body


def no_server_path(d, text):
    check(d.data_dir not in text and "/tmp/" not in text, "a server path in %r" % text)


def wait_health(d, status, timeout=20.0):
    return d.wait_until("health %d" % status, lambda: health(d)[0] == status, timeout)


def recovers(d):
    """Healthy again: health 200, a new job runs, a clean stop."""
    wait_health(d, 200)
    status, job, _ = d.post_json({"kind": "selftest", "params": {"duration_s": 0, "n": 8}})
    check(status == 201, "a submission once healthy: %d %r\n%s" % (status, job, d.log_text()))
    d.wait_state(job["id"], "succeeded", timeout=120)
    check(d.stop() == 0, "clean exit\n" + d.log_text())


def ended_failed(d, job_id, removable=True):
    """The job ends failed; where the directory could be written, its empty
    work directory is gone (a read-only one keeps what it had)."""
    job = d.wait_state(job_id, "failed", timeout=120)
    check(job["error"]["code"] == "io_error", "error of the job: %r" % job["error"])
    no_server_path(d, job["error"]["message"])
    check(not removable or not os.path.isdir(os.path.join(d.data_dir, "results", str(job_id))),
          "no empty job or checkpoint directory left")
    return job


def run_into_full_disk(fs, d):
    """A job whose result write meets a full disk; returns its id once its
    run has ended (its outcome then kept, the store refusing it)."""
    job_id = d.submit({"duration_s": 1.0, "n": 100000})["id"]  # 800 kB of HDF5
    d.wait_state(job_id, "running", timeout=120)
    fs.fill()
    d.wait_until("the kept outcome", lambda: "outcome cannot be stored" in d.log_text(), 30)
    return job_id


def case_full(selftest, log_dir):
    with daemon_on_tmpfs(8 << 20, selftest, log_dir) as (fs, d):
        check(health(d)[0] == 200, "healthy at start")
        job_id = run_into_full_disk(fs, d)
        status, body = health(d)
        check(status == 503 and body["status"] == "degraded" and body["disk"]["status"] == "low_space",
              "health on a full disk: %d %r" % (status, body))
        err = refused(d, 507, "insufficient_storage")
        check(err["error"]["limit"] == "min_free_bytes" and err["error"]["limit_value"] == MIN_FREE,
              "507 names the limit: %r" % err)
        status, body, _ = d.delete("/v1/jobs/%d" % job_id)
        check(status in (503, 507), "cancel on a full disk: %d %r" % (status, body))
        fs.unfill()
        ended_failed(d, job_id)
        recovers(d)


def case_full_at_stop(selftest, log_dir):
    with daemon_on_tmpfs(8 << 20, selftest, log_dir) as (fs, d):
        job_id = run_into_full_disk(fs, d)
        check(d.stop() == 0, "clean exit on a full disk\n" + d.log_text())
        fs.unfill()
        d.start()
        check(d.job(job_id)["state"] == "failed", "failed at the next start, not re-run: %r" % d.job(job_id))
        ended_failed(d, job_id)
        check("recorded 1 job outcome(s) left in outcomes.journal" in d.log_text(), "the journal's note")
        check(d.stop() == 0, "clean exit")


LANDSCAPE = {"kind": "landscape", "params": {
    "length_m": 20, "cells": 2000, "scheme": "explicit", "solver": {"courant": 0.25},
    "schedule": [{"duration_yr": 3000.0, "uplift_m_per_yr": 0.0001}],
    "flux_law": {"type": "nonlinear", "K": 0.003, "S_c": 1.25}, "stop_at_steady": False,
    "snapshots_yr": [100.0 * i for i in range(1, 30)]}}


def case_landscape_at_stop(creepd, log_dir):
    with daemon_on_tmpfs(8 << 20, creepd, log_dir) as (fs, d):
        status, job, _ = d.post_json(LANDSCAPE)
        check(status == 201, "landscape job: %d %r" % (status, job))
        # A few snapshots in: the file exists and HDF5 caches what follows,
        # so that the file's final flush is what meets the full disk.
        d.wait_until("a fifth of the run", lambda: (d.job(job["id"]).get("progress") or {}).get("fraction", 0) >= 0.2, 120)
        fs.fill()
        d.wait_until("the job's end", lambda: "failed after" in d.log_text(), 120)
        rc = d.stop()
        check(rc == 0, "SIGTERM after an HDF5 I/O error: exit %d (-11: SIGSEGV)\n%s" % (rc, d.log_text()))


def case_read_only(selftest, log_dir):
    with daemon_on_tmpfs(32 << 20, selftest, log_dir) as (fs, d):
        job_id = d.submit({"duration_s": 1.0, "n": 1000})["id"]
        d.wait_state(job_id, "running", timeout=120)
        fs.read_only(d.data_dir)
        status, body = health(d)
        check(status == 503 and body["disk"]["status"] == "not_writable", "health read-only: %d %r" % (status, body))
        refused(d, 503, "unavailable")
        d.wait_until("the job's end", lambda: "failed after" in d.log_text(), 30)
        fs.writable()  # the store takes the kept outcome at its next retry
        ended_failed(d, job_id, removable=False)
        recovers(d)


def case_deleted(selftest, log_dir):
    with daemon_on_tmpfs(32 << 20, selftest, log_dir) as (fs, d):
        token = d.token
        shutil.rmtree(d.data_dir)
        status, body = health(d)
        check(status == 503 and body["disk"]["status"] == "replaced", "health after rm -rf: %d %r" % (status, body))
        refused(d, 503, "unavailable")
        os.mkdir(d.data_dir)  # another directory at the same path is not the one opened
        check(health(d)[0] == 503, "health after the directory was recreated")
        body = refused(d, 503, "unavailable")
        no_server_path(d, body["error"]["message"])
        d.token = token
        check(d.stop() == 0, "clean exit\n" + d.log_text())


def test(selftest, creepd):
    if os.geteuid() != 0:
        print("FAIL: test_fault_disk mounts tmpfs file systems and must run as root "
              "(the README's test commands do); it did not pass", file=sys.stderr)
        sys.exit(1)
    # Killed by SIGTERM or SIGHUP (a runner giving up), unwind anyway: every
    # daemon is stopped and every tmpfs unmounted by the finally blocks.
    for sig in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, lambda signum, _frame: sys.exit(128 + signum))
    log_dir = tempfile.mkdtemp(prefix="creepd-fault-log-")
    try:
        for case in (case_full, case_full_at_stop, case_read_only, case_deleted):
            case(selftest, log_dir)
        case_landscape_at_stop(creepd, log_dir)
    finally:
        shutil.rmtree(log_dir, ignore_errors=True)


if __name__ == "__main__":
    main(test)
