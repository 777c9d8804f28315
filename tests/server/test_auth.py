"""test_auth: users, tokens and who sees what (docs/daemon.md, "Users and
tokens"), against one daemon with an admin and two users:

* every /v1 request but GET /v1/health needs a bearer token: missing,
  malformed, unknown and revoked tokens are all 401 with WWW-Authenticate:
  Bearer and the same body; a token in the query string is refused even
  when valid; a non-admin on /metrics is 403;
* `creepd user add|list|revoke|token` act on a running daemon's database,
  and a revoked or replaced token fails at its very next request;
* no token appears in plain text in the database file or the daemon's log;
* creepctl refuses a token file that group or others may read;
* ownership: a user lists, reads, fetches and cancels only their own jobs
  and packings (others' ids are 404, as if absent), admins see all and
  filter with ?owner=, "shared": true makes a job readable by all (not
  cancellable), and reuse, job references and packing ids only reach what
  the caller can read.

Usage: test_auth.py CREEPD_SELFTEST_BINARY CREEPCTL_BINARY
"""
import json
import os
import subprocess
import tempfile

from harness import Daemon, check, check_clean_stop, main
from sweep_util import lattice_lammps_data, sweep_params

JSON = {"Content-Type": "application/json"}


def answer_401(d, path, token, method="GET"):
    """(status, WWW-Authenticate, body) of a request with this token."""
    headers = {} if token is None else {"Authorization": token}
    status, hdrs, data = d.request(method, path, b"{}" if method == "POST" else None,
                                   dict(headers, **JSON), token=None)
    return status, hdrs.get("www-authenticate"), data


def refusals(d, alice):
    bad = [None, "", "Bearer", "Basic YWxpY2U6eA==", "Bearer creepd_nothex",
           "Bearer creepd_" + "0" * 64,            # well formed, nobody's
           "Bearer " + alice + "x",                 # alice's plus a byte
           "bearer " + alice[:-1] + "0" if alice[-1] != "0" else "Bearer " + alice[:-1] + "1"]
    seen = set()
    for token in bad:
        for method, path in (("GET", "/v1/jobs"), ("POST", "/v1/jobs"), ("GET", "/v1/version"),
                             ("GET", "/metrics"), ("DELETE", "/v1/jobs/1"),
                             ("GET", "/v1/packings/pk-0001")):
            status, www, data = answer_401(d, path, token, method)
            check(status == 401 and www == 'Bearer realm="creepd"',
                  "%s %s with %r -> %d %r" % (method, path, token, status, www))
            seen.add(data)
    check(len(seen) == 1, "one 401 body for every bad token: %r" % seen)
    # Health is public; everything else is not.
    check(d.get("/v1/health", token=None)[0] == 200, "health without a token")
    # A token in the query string is refused, valid or not, on any route.
    for q in ("access_token=" + alice, "token=" + alice, "x=" + alice, "access_token=x"):
        for path in ("/v1/jobs?", "/v1/health?"):
            status, hdrs, data = d.request("GET", path + q, token=alice)
            check(status == 401 and "query string" in json.loads(data)["error"]["message"],
                  "token in the query %s%s -> %d %r" % (path, q, status, data))
    # Admin routes: 403 for a user, 200 for the admin.
    status, _, data = d.request("GET", "/metrics", token=alice)
    check(status == 403 and json.loads(data)["error"]["code"] == "forbidden", "metrics as alice -> %d" % status)
    check(d.request("GET", "/metrics")[0] == 200, "metrics as the admin")


def cli(d):
    rc, out, err = d.user("list")
    lines = out.splitlines()
    check(rc == 0 and lines[0].split()[:3] == ["NAME", "ADMIN", "TOKEN"], "user list: %r %r" % (out, err))
    rows = {l.split()[0]: l.split()[1:3] for l in lines[1:]}
    check(rows == {"admin": ["yes", "active"], "alice": ["no", "active"], "bob": ["no", "active"],
                   "carol": ["yes", "active"]}, "user list rows %r" % rows)
    check(d.user("add", "alice")[0] == 1, "a second alice is refused")
    check(d.user("add", "Alice")[0] == 2 and d.user("add", "1x")[0] == 2, "bad names are usage errors")
    check(d.user("revoke", "nobody")[0] == 1, "revoking nobody fails")
    check(d.user("list", "extra")[0] == 2 and d.user("frobnicate")[0] == 2, "usage errors")


def revocation(d, bob):
    check(d.get("/v1/jobs", token=bob)[0] == 200, "bob before revocation")
    check(d.user("revoke", "bob")[0] == 0, "revoke bob")
    check(d.get("/v1/jobs", token=bob)[0] == 401, "bob's token fails at the next request")
    rc, out, _ = d.user("token", "bob")
    new = out.strip()
    check(rc == 0 and new.startswith("creepd_") and new != bob, "a new token for bob %r" % out)
    check(d.get("/v1/jobs", token=bob)[0] == 401, "bob's old token stays dead")
    check(d.get("/v1/jobs", token=new)[0] == 200, "bob's new token works at once")
    rc, out, _ = d.user("list")
    return new


def not_in_plain_text(d, tokens):
    for root, _dirs, files in os.walk(d.data_dir):
        for name in files:
            if name == "admin.token":
                continue
            with open(os.path.join(root, name), "rb") as f:
                blob = f.read()
            for t in tokens:
                check(t.encode() not in blob, "a token in plain text in %s" % name)
    log = d.log_text()
    for t in tokens:
        check(t not in log, "a token in the daemon's log")
    check("admin.token" in log, "the log says where the admin's token is")
    mode = os.stat(os.path.join(d.data_dir, "admin.token")).st_mode & 0o777
    check(mode == 0o600, "admin.token mode %o" % mode)


def creepctl_token_file(d, creepctl, alice):
    home = tempfile.mkdtemp(prefix="creepd-home-")
    try:
        os.makedirs(os.path.join(home, ".config", "creepd"))
        path = os.path.join(home, ".config", "creepd", "token")
        with open(path, "w") as f:
            f.write(alice + "\n")
        env = {"HOME": home, "PATH": os.environ.get("PATH", ""),
               "CREEPD_URL": "http://127.0.0.1:%d" % d.port}

        def run(*args, extra=None):
            return subprocess.run([creepctl] + list(args), capture_output=True, text=True,
                                  timeout=30, env=dict(env, **(extra or {})))
        os.chmod(path, 0o644)
        out = run("--json", "list")
        check(out.returncode == 2 and "group or others" in out.stderr, "0644 token file: %d %r" % (out.returncode, out.stderr))
        os.chmod(path, 0o640)
        check(run("--json", "list").returncode == 2, "0640 token file refused")
        os.chmod(path, 0o600)
        out = run("--json", "list")
        check(out.returncode == 0 and "jobs" in json.loads(out.stdout), "0600 token file: %d %r" % (out.returncode, out.stderr))
        # $CREEPD_TOKEN wins over the file, --token over both.
        out = run("--json", "list", extra={"CREEPD_TOKEN": "creepd_" + "0" * 64})
        check(out.returncode == 6 and "401" in out.stderr, "a wrong $CREEPD_TOKEN: %d %r" % (out.returncode, out.stderr))
        out = run("--token", alice, "--json", "list", extra={"CREEPD_TOKEN": "creepd_" + "0" * 64})
        check(out.returncode == 0, "--token over $CREEPD_TOKEN: %r" % out.stderr)
        os.unlink(path)
        out = run("--json", "list")
        check(out.returncode == 6 and "401" in out.stderr, "no token at all: %d %r" % (out.returncode, out.stderr))
    finally:
        subprocess.run(["rm", "-rf", home])


def ids(d, token, query=""):
    status, page, _ = d.get("/v1/jobs" + query, token=token)
    check(status == 200, "list %s -> %d %r" % (query, status, page))
    return {j["id"] for j in page["jobs"]}


def readable(d, job_id, token, want):
    for suffix in ("", "/result", "/result.h5"):
        status, _, _ = d.request("GET", "/v1/jobs/%d%s" % (job_id, suffix), token=token)
        check(status == want, "GET job %d%s -> %d, want %d" % (job_id, suffix, status, want))


def job_isolation(d, alice, bob, carol):
    quick = {"duration_s": 0.05, "n": 3}
    a1 = d.submit(quick, token=alice)["id"]
    a_long = d.submit({"duration_s": 60, "n": 5}, token=alice)["id"]
    b1 = d.submit({"duration_s": 0.05, "n": 4}, token=bob)["id"]
    a_shared = d.submit({"duration_s": 0.05, "n": 6}, token=alice, shared=True)
    check(a_shared["shared"] is True and a_shared["owner"] == "alice", "shared job %r" % a_shared)
    a_shared = a_shared["id"]
    for j in (a1, b1, a_shared):
        d.wait_state(j, "succeeded")
    check(d.job(a1)["owner"] == "alice" and d.job(b1)["owner"] == "bob", "owners in the job object")
    # Others' jobs are 404 everywhere; the owner and the admins read them.
    readable(d, a1, bob, 404)
    readable(d, a1, alice, 200)
    readable(d, a1, carol, 200)
    readable(d, a1, d.token, 200)
    readable(d, b1, alice, 404)
    readable(d, a_shared, bob, 200)
    body404 = d.request("GET", "/v1/jobs/%d" % a1, token=bob)[2]
    check(b"no job %d" % a1 in body404, "another's job reads as absent: %r" % body404)
    # Cancel: another's job is 404 and left alone; a shared one is 403.
    status, _, _ = d.delete("/v1/jobs/%d" % a_long, token=bob)
    check(status == 404 and not d.job(a_long)["progress"]["message"].startswith("cancel"),
          "bob cancelling alice's job -> %d" % status)
    check(d.delete("/v1/jobs/%d" % a_shared, token=bob)[0] == 403, "bob cancelling a shared job")
    # Lists: one's own; the admins all, or one owner's.
    check(ids(d, bob) == {b1}, "bob's list %r" % ids(d, bob))
    check(ids(d, alice) == {a1, a_long, a_shared}, "alice's list %r" % ids(d, alice))
    check({a1, a_long, b1, a_shared} <= ids(d, carol), "an admin lists all")
    check(ids(d, carol, "?owner=bob") == {b1}, "?owner=bob")
    check(ids(d, d.token, "?owner=alice&state=succeeded") == {a1, a_shared}, "?owner&state")
    check(d.get("/v1/jobs?owner=alice", token=bob)[0] == 403, "?owner= is for admins")
    status, err, _ = d.get("/v1/jobs?owner=nobody", token=carol)
    check(status == 422 and err["error"]["field"] == "owner", "?owner=nobody -> %d %r" % (status, err))
    # Reuse only reaches readable jobs.
    mine = d.submit(quick, token=bob, reuse=True)
    check(mine["reused_from"] is None and mine["owner"] == "bob", "bob reused alice's private job %r" % mine)
    shared = d.submit({"duration_s": 0.05, "n": 6}, token=bob, reuse=True)
    check(shared["reused_from"] == a_shared and shared["state"] == "succeeded", "reuse of a shared job %r" % shared)
    again = d.submit(quick, token=alice, reuse=True)
    check(again["reused_from"] == a1, "alice reuses her own %r" % again)
    # A job reference to another's job reads as no job.
    spec = {"kind": "landscape", "preset": "ocr-fig5",
            "params": {"initial": {"type": "job", "job_id": a1}}}
    status, err, _ = d.post_json(spec, token=bob)
    check(status == 422 and "no job %d" % a1 in err["error"]["message"], "bob's reference %r" % err)
    status, err, _ = d.post_json(spec, token=alice)
    check(status == 422 and "no job" not in err["error"]["message"], "alice's reference %r" % err)
    check(d.delete("/v1/jobs/%d" % a_long, token=alice)[0] == 200, "alice cancels her own")
    d.wait_state(a_long, "cancelled")
    d.wait_state(mine["id"], "succeeded")


def packing_isolation(d, alice, bob):
    status, hdrs, data = d.request("POST", "/v1/packings", lattice_lammps_data()[0].encode(),
                                   {"Content-Type": "application/x-lammps-data"}, token=alice)
    check(status == 201, "alice's upload -> %d %r" % (status, data))
    pid = json.loads(data)["id"]
    for suffix in ("", ".h5"):
        path = "/v1/packings/%s%s" % (pid, suffix)
        check(d.request("GET", path, token=bob)[0] == 404, "bob GET %s" % path)
        check(d.request("GET", path, token=alice)[0] == 200, "alice GET %s" % path)
        check(d.request("GET", path)[0] == 200, "admin GET %s" % path)
    owner = d.sql("SELECT u.name FROM packings p JOIN users u ON u.id = p.owner_id")
    check(owner == [("alice",)], "the packing's owner %r" % owner)
    p = sweep_params()
    for k in ("grains", "box", "prepare"):
        p.pop(k)
    p["packing"] = {"id": pid}
    status, err, _ = d.post_json({"kind": "dem_sweep", "params": p}, token=bob)
    check(status == 422 and "no packing" in err["error"]["message"], "bob's sweep on alice's packing %r" % err)


def request_ids_and_audit(d, alice):
    _, hdrs, _ = d.request("GET", "/v1/health", headers={"X-Request-Id": "probe-1.a:b_c"})
    check(hdrs.get("x-request-id") == "probe-1.a:b_c", "a valid id is echoed: %r" % hdrs)
    made = set()
    for bad in (None, "has space", "x" * 65, "semi;colon"):
        _, hdrs, _ = d.request("GET", "/v1/health", headers={"X-Request-Id": bad} if bad else {})
        rid = hdrs.get("x-request-id", "")
        check(len(rid) == 32 and all(ch in "0123456789abcdef" for ch in rid), "made id %r for %r" % (rid, bad))
        made.add(rid)
    check(len(made) == 4, "made ids differ")
    body = json.dumps({"kind": "selftest", "params": {"duration_s": 0.05, "n": 9}}).encode()
    status, hdrs, data = d.request("POST", "/v1/jobs", body, dict(JSON, **{"X-Request-Id": "sub-42"}),
                                   token=alice)
    check(status == 201 and hdrs.get("x-request-id") == "sub-42", "submit with an id -> %d" % status)
    job = json.loads(data)["id"]
    d.wait_state(job, "succeeded")
    # The worker logs "succeeded" just after it commits the state this
    # waited for: wait for the line rather than race it.
    for what in ("accepted", "started", "succeeded", "audit user=alice"):
        d.wait_until("log line '%s' of job %d with req=sub-42" % (what, job),
                     lambda: any("job=%d req=sub-42 " % job in l and what in l
                                 for l in d.log_text().splitlines()), timeout=10)
    rows = d.sql("SELECT user_name, client, method, path, status, outcome, job_id FROM audit "
                 "WHERE request_id = 'sub-42'")
    check(rows == [("alice", "127.0.0.1", "POST", "/v1/jobs", 201, "ok", job)], "audit row %r" % rows)
    status, hdrs, _ = d.request("DELETE", "/v1/jobs/%d" % job, headers={"X-Request-Id": "nobody-1"},
                                token=None)
    rows = d.sql("SELECT user_id, user_name, status, outcome, job_id FROM audit WHERE request_id = 'nobody-1'")
    check(status == 401 and rows == [(None, None, 401, "unauthorized", job)], "refused delete audited %r" % rows)
    reads = d.sql("SELECT count(*) FROM audit WHERE method IN ('GET', 'HEAD')")
    check(reads == [(0,)], "reads are not audited: %r" % reads)


def test(binary, creepctl=None, *_unused):
    d = Daemon(binary, workers=2)
    try:
        d.start()
        alice, bob = d.add_user("alice"), d.add_user("bob")
        carol = d.add_user("carol", admin=True)
        refusals(d, alice)
        cli(d)
        job_isolation(d, alice, bob, carol)
        packing_isolation(d, alice, bob)
        request_ids_and_audit(d, alice)
        bob = revocation(d, bob)
        if creepctl:
            creepctl_token_file(d, creepctl, alice)
        check_clean_stop(d)
        not_in_plain_text(d, [d.token, alice, bob, carol])
    finally:
        d.cleanup()


if __name__ == "__main__":
    main(test)
