"""test_retention: purges, retain_days and `creepd gc` (docs/daemon.md,
"Retention").

* purge: DELETE /v1/jobs/{id}?purge=true by the owner (another user: 404;
  shared with them: 403; not finished: 409; bad value: 422) removes the
  result directory and every row of the job (its summary row too); a
  result that a later job reuses is kept (409) until that job is purged.
  An uploaded packing: DELETE /v1/packings/{id} removes its file and row.
* kill -9: the states a crash can leave between a purge's steps (marked
  only; moved to the trash; rows gone, trash left) are finished at the next
  start; then purges raced by a real kill -9.  Either way every job is
  whole (row, result.h5 with its checksum) or gone (no row, no directory),
  PRAGMA integrity_check is ok and DATA/trash is empty.
* retain_days: an old result is purged, its row stays as a tombstone
  (purged_at; the result routes answer 410).
* gc: orphans in results/, packings/ and trash/ are reported (--dry-run
  keeps them) and removed; live results are not touched.

Usage: test_retention.py CREEPD_SELFTEST_BINARY
"""
import hashlib
import json
import os
import subprocess
import tempfile
import threading
import time

from harness import ADMIN, check, main, with_daemon
from sweep_util import lattice_lammps_data


def finished(d, token, n=1):
    job = d.submit({"duration_s": 0.01, "n": n}, token=token)
    d.wait_state(job["id"], "succeeded")
    return job["id"]


def result_dir(d, job_id):
    return os.path.join(d.data_dir, "results", str(job_id))


def gone(d, job_id):
    check(d.get("/v1/jobs/%d" % job_id)[0] == 404, "job %d still answers" % job_id)
    check(not d.sql("SELECT id FROM jobs WHERE id = ?", (job_id,)), "job %d's row left" % job_id)
    check(not d.sql("SELECT job_id FROM selftest_summaries WHERE job_id = ?", (job_id,)),
          "job %d's summary row left" % job_id)
    check(not os.path.exists(result_dir(d, job_id)), "results/%d left" % job_id)


def whole(d, job_id):
    (rel, sha), = d.sql("SELECT result_dir, result_sha256 FROM jobs WHERE id = ?", (job_id,))
    with open(os.path.join(d.data_dir, rel, "result.h5"), "rb") as f:
        check(hashlib.sha256(f.read()).hexdigest() == sha, "job %d's result.h5" % job_id)
    check(d.get("/v1/jobs/%d/result" % job_id)[0] == 200, "job %d's result" % job_id)


def trash_empty(d):
    trash = os.path.join(d.data_dir, "trash")
    check(not os.path.exists(trash) or not os.listdir(trash), "trash: %r" % os.listdir(trash))


def purge(d, job_id, token=ADMIN, want=200):
    status, body, _ = d.delete("/v1/jobs/%d?purge=true" % job_id, token=token)
    check(status == want, "purge %d -> %d %r, want %d" % (job_id, status, body, want))
    return body


def purges(d, alice, bob):
    mine = finished(d, alice)
    purge(d, mine, bob, 404)
    check(d.delete("/v1/jobs/%d?purge=yes" % mine, token=alice)[0] == 422, "purge=yes")
    shared = d.submit({"duration_s": 0.01, "n": 2}, token=alice, shared=True)["id"]
    d.wait_state(shared, "succeeded")
    purge(d, shared, bob, 403)
    long_job = d.submit({"duration_s": 30}, token=alice)["id"]
    d.wait_state(long_job, "running")
    purge(d, long_job, alice, 409)
    d.delete("/v1/jobs/%d" % long_job, token=alice)
    d.wait_state(long_job, "cancelled")
    check(purge(d, mine, alice) == {"id": mine, "purged": True}, "the purge's answer")
    gone(d, mine)
    purge(d, mine, alice, 404)
    for j in (shared, long_job):
        purge(d, j, alice)
        gone(d, j)
    audit = d.sql("SELECT status FROM audit WHERE method = 'DELETE' AND job_id = ?", (mine,))
    check((200,) in audit, "the purge is audited: %r" % audit)

    # A reused result is kept while the job that reuses it is not purged.
    orig = finished(d, alice, n=5)
    reuse = d.submit({"duration_s": 0.01, "n": 5}, token=alice, reuse=True)
    check(reuse["reused_from"] == orig, "reuse: %r" % reuse)
    purge(d, orig, alice, 409)
    purge(d, reuse["id"], alice)
    check(os.path.exists(result_dir(d, orig)), "the original's files went with the reuse")
    purge(d, orig, alice)
    gone(d, orig)

    # An uploaded packing.
    text, _grains = lattice_lammps_data()
    status, _h, body = d.request("POST", "/v1/packings", text.encode(),
                                 {"Content-Type": "application/x-lammps-data"}, token=alice)
    check(status == 201, "upload -> %d %r" % (status, body))
    pid = json.loads(body)["id"]
    (path,), = d.sql("SELECT path FROM packings WHERE owner_id = (SELECT id FROM users "
                     "WHERE name = 'alice')")
    check(d.delete("/v1/packings/%s" % pid, token=bob)[0] == 404, "bob deletes alice's packing")
    status, body, _ = d.delete("/v1/packings/%s" % pid, token=alice)
    check(status == 200 and body == {"id": pid, "purged": True}, "delete packing %r" % body)
    check(d.get("/v1/packings/%s" % pid, token=alice)[0] == 404, "a deleted packing answers")
    check(not os.path.exists(os.path.join(d.data_dir, path)), "the packing's file is left")
    trash_empty(d)


def crash_states(d):
    """The three states a crash can leave after a purge's first step."""
    a, b, keep = finished(d, ADMIN, 1), finished(d, ADMIN, 2), finished(d, ADMIN, 3)
    d.kill9()
    trash = os.path.join(d.data_dir, "trash")
    os.makedirs(trash, exist_ok=True)
    d.sqlite3_shell("UPDATE jobs SET purge_pending = 1 WHERE id IN (%d, %d)" % (a, b))
    os.rename(result_dir(d, b), os.path.join(trash, "job-%d" % b))  # b: moved
    os.makedirs(os.path.join(trash, "job-999", "checkpoint"))      # rows gone, trash left
    d.start()
    gone(d, a)
    gone(d, b)
    whole(d, keep)
    trash_empty(d)
    check(d.sqlite3_shell("PRAGMA integrity_check").strip() == "ok", "integrity_check")


def raced_kill9(d):
    ids = [finished(d, ADMIN, n % 8 + 1) for n in range(16)]

    def purge_all():
        for j in ids:
            try:
                d.delete("/v1/jobs/%d?purge=true" % j)
            except OSError:
                return
    t = threading.Thread(target=purge_all)
    t.start()
    time.sleep(0.05)
    d.kill9()
    t.join()
    d.start()
    left = {r[0] for r in d.sql("SELECT id FROM jobs")}
    print("kill -9 during purges: %d of %d jobs purged" % (len(set(ids) - left), len(ids)))
    for j in ids:
        if j in left:
            whole(d, j)
        else:
            gone(d, j)
    trash_empty(d)
    check(d.sqlite3_shell("PRAGMA integrity_check").strip() == "ok", "integrity_check")


def retention(d):
    old = finished(d, ADMIN, 4)
    d.wait_until("the retention pass", lambda: d.sql(
        "SELECT purged_at FROM jobs WHERE id = ?", (old,))[0][0], timeout=20)
    job = d.job(old)
    check(job["state"] == "succeeded" and job["purged_at"], "tombstone: %r" % job)
    status, err, _ = d.get("/v1/jobs/%d/result" % old)
    check(status == 410 and err["error"]["code"] == "gone", "result of a tombstone: %d" % status)
    check(d.request("GET", "/v1/jobs/%d/result.h5" % old)[0] == 410, "result.h5 of a tombstone")
    check(not os.path.exists(result_dir(d, old)), "a tombstone's files")
    check(d.sql("SELECT result_bytes FROM jobs WHERE id = ?", (old,))[0][0] is None, "bytes")
    purge(d, old)  # a tombstone can still be purged for good
    gone(d, old)


def gc(d):
    live = finished(d, ADMIN, 6)
    orphans = [os.path.join(d.data_dir, "results", "9999"),
               os.path.join(d.data_dir, "packings", "pk-9999.h5"),
               os.path.join(d.data_dir, "trash", "job-77")]
    os.makedirs(os.path.join(orphans[0], "checkpoint"))
    with open(os.path.join(orphans[0], "result.h5"), "wb") as f:
        f.write(b"x" * 1000)
    with open(orphans[1], "wb") as f:
        f.write(b"y" * 10)
    os.makedirs(orphans[2])
    out = subprocess.run([d.binary, "gc", "--data-dir", d.data_dir, "--dry-run"],
                         capture_output=True, text=True, timeout=30)
    check(out.returncode == 0 and "found 3 orphan(s), 1010 bytes" in out.stdout,
          "gc --dry-run: %s %s" % (out.stdout, out.stderr))
    check(all(os.path.exists(p) for p in orphans), "--dry-run removed something")
    out = subprocess.run([d.binary, "gc", "--data-dir", d.data_dir],
                         capture_output=True, text=True, timeout=30)
    check(out.returncode == 0 and "reclaimed 3 orphan(s)" in out.stdout, "gc: " + out.stdout)
    check(not any(os.path.exists(p) for p in orphans), "gc left orphans")
    whole(d, live)


def test(binary, *_unused):
    with_daemon(binary, lambda d: purges(d, d.add_user("alice"), d.add_user("bob")), workers=2)
    with_daemon(binary, crash_states, workers=1)
    with_daemon(binary, raced_kill9, workers=2)
    with_daemon(binary, gc, workers=1)
    conf = tempfile.NamedTemporaryFile("w", suffix=".conf", delete=False)
    conf.write("retain_days = 0.00002\nretain_check_interval_s = 0.2\n")  # 1.7 s
    try:
        conf.close()
        with_daemon(binary, retention, workers=1, extra=["--config", conf.name])
    finally:
        os.unlink(conf.name)


if __name__ == "__main__":
    main(test)
