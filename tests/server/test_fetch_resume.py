"""fetch_resume: creepctl fetch checks X-Content-SHA256 and resumes with
Range (README, "creepctl"):
  - a whole fetch says "sha256 checked" and leaves no FILE.part;
  - a FILE.part holding the first bytes (what an interrupted fetch keeps)
    is resumed from its end: "resumed at byte N", the file equals the
    server's; a FILE.part as long as the file is taken as done (416);
  - a FILE.part with wrong bytes gives a checksum mismatch (exit 2), no
    FILE and no FILE.part;
  - with the daemon killed (kill -9), a fetch fails (exit 5) keeping the
    FILE.part an interrupted download left, and the same command against
    the restarted daemon finishes it with the right hash (a kill in the
    middle of a stream: test_fetch_kill.py, and the Python client's tests,
    client/python);
  - a stored file changed behind the daemon's back is a mismatch (exit 2);
  - --format csv --table angles writes the CSV export; bad --format or
    --table values are usage errors (4), an unknown table the server's 404
    (6).

Usage: test_fetch_resume.py CREEPD_BINARY CREEPCTL
"""
import hashlib
import os
import subprocess
import tempfile

from harness import Daemon, check, check_clean_stop, main
from sweep_util import sweep_spec


def ctl(d, creepctl, *args):
    env = dict(os.environ, CREEPD_URL="http://127.0.0.1:%d" % d.port, CREEPD_TOKEN=d.token)
    p = subprocess.run([creepctl] + list(args), capture_output=True, text=True, env=env, timeout=120)
    return p.returncode, p.stdout, p.stderr


def sha(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def resume_cases(d, creepctl, job_id, body, tmp):
    want = hashlib.sha256(body).hexdigest()
    out = os.path.join(tmp, "r.h5")
    rc, so, se = ctl(d, creepctl, "fetch", str(job_id), "-o", out)
    check(rc == 0 and "sha256 checked" in so, "whole fetch: %d %r %r" % (rc, so, se))
    check(sha(out) == want and not os.path.exists(out + ".part"), "whole fetch's file")
    for keep in (1, len(body) // 3, len(body) - 1, len(body)):
        os.unlink(out)
        with open(out + ".part", "wb") as f:
            f.write(body[:keep])
        rc, so, se = ctl(d, creepctl, "fetch", str(job_id), "-o", out)
        check(rc == 0, "resume from %d: %d %r" % (keep, rc, se))
        check(("resumed at byte %d" % keep) in so, "resume from %d says so: %r" % (keep, so))
        check(sha(out) == want and not os.path.exists(out + ".part"), "resumed file from %d" % keep)
    os.unlink(out)
    with open(out + ".part", "wb") as f:
        f.write(b"\0" * 64)
    rc, so, se = ctl(d, creepctl, "fetch", str(job_id), "-o", out)
    check(rc == 2 and "checksum mismatch" in se, "corrupt part: %d %r" % (rc, se))
    check(not os.path.exists(out) and not os.path.exists(out + ".part"), "corrupt part left files")


def csv_cases(d, creepctl, job_id, tmp):
    out = os.path.join(tmp, "a.csv")
    rc, so, se = ctl(d, creepctl, "fetch", str(job_id), "--format", "csv", "--table", "angles", "-o", out)
    check(rc == 0, "csv fetch: %d %r" % (rc, se))
    status, body, _ = d.get("/v1/jobs/%d/result.csv?table=angles" % job_id)
    with open(out, "rb") as f:
        check(f.read() == body, "csv file is the server's export")
    rc, so, se = ctl(d, creepctl, "fetch", str(job_id), "--format", "csv", "--table", "summaries")
    check(rc == 0 and os.path.exists("job-%d-summaries.csv" % job_id), "default csv name: %r" % se)
    os.unlink("job-%d-summaries.csv" % job_id)
    for args, code, words in ((["--format", "pdf"], 4, "--format must be h5, csv, lammps-data or dump"),
                              (["--theta", "10"], 4, "only with --format lammps-data or dump"),
                              (["--format", "dump"], 4, "needs --theta"),
                              (["--format", "dump", "--theta", "1+1"], 4, "--theta must be a number"),
                              (["--format", "csv"], 4, "needs --table"),
                              (["--table", "angles"], 4, "only with --format csv"),
                              (["--format", "csv", "--table", "a&b=1"], 4, "table name"),
                              (["--format", "csv", "--table", "bins"], 6, "no table \"bins\"")):
        rc, so, se = ctl(d, creepctl, "fetch", str(job_id), *args)
        check(rc == code and words in se, "%r -> %d %r, want %d" % (args, rc, se, code))


def tamper(d, job_id, tmp):
    """A stored file that no longer matches its recorded checksum."""
    rel = d.sql("SELECT result_dir FROM jobs WHERE id = ?", (job_id,))[0][0]
    path = os.path.join(d.data_dir, rel, "result.h5")
    with open(path, "r+b") as f:
        f.seek(-1, os.SEEK_END)
        last = f.read(1)
        f.seek(-1, os.SEEK_END)
        f.write(bytes([last[0] ^ 0xFF]))
    return path


def test(binary, creepctl):
    tmp = tempfile.mkdtemp(prefix="creepctl-fetch-")
    os.chdir(tmp)
    d = Daemon(binary)
    try:
        d.start()
        job = d.submit(**sweep_spec("fetch"))
        done = d.wait_state(job["id"], ("succeeded", "failed"), timeout=120)
        check(done["state"] == "succeeded", "sweep: %r" % done)
        status, body, _ = d.get("/v1/jobs/%d/result.h5" % job["id"])
        resume_cases(d, creepctl, job["id"], body, tmp)
        csv_cases(d, creepctl, job["id"], tmp)

        # the daemon killed with a partial file left: the part stays, and the
        # restarted daemon's answer to a Range finishes it
        out = os.path.join(tmp, "k.h5")
        with open(out + ".part", "wb") as f:
            f.write(body[:100])  # what the interrupted download had
        d.kill9()
        rc, so, se = ctl(d, creepctl, "fetch", str(job["id"]), "-o", out)
        check(rc == 5 and os.path.getsize(out + ".part") == 100, "daemon down: %d %r" % (rc, se))
        check("resumes" in se, "says it resumes: %r" % se)
        d.start()
        rc, so, se = ctl(d, creepctl, "fetch", str(job["id"]), "-o", out)
        check(rc == 0 and "resumed at byte 100" in so, "after restart: %d %r %r" % (rc, so, se))
        check(sha(out) == hashlib.sha256(body).hexdigest(), "resumed file's hash")

        tamper(d, job["id"], tmp)
        rc, so, se = ctl(d, creepctl, "fetch", str(job["id"]), "-o", os.path.join(tmp, "t.h5"))
        check(rc == 2 and "checksum mismatch" in se, "tampered file: %d %r" % (rc, se))
        check(not os.path.exists(os.path.join(tmp, "t.h5")), "a mismatch leaves no file")
        check_clean_stop(d)
    finally:
        d.cleanup()
        subprocess.run(["rm", "-rf", tmp], check=False)


if __name__ == "__main__":
    main(test)
