"""test_auth: users, tokens and who sees what (docs/daemon.md, "Users and
tokens"), against one daemon with an admin and two users:

* every /v1 request but GET /v1/health needs a bearer token: missing,
  malformed, unknown and revoked tokens are all 401 with WWW-Authenticate:
  Bearer and the same body; a token in the query string is refused even
  when valid; a non-admin on /metrics is 403;
* `creepd user add|list|revoke|token` act on a running daemon's database,
  and a revoked or replaced token fails at its very next request;
* no token appears in plain text in the database file or the daemon's log;
* creepctl refuses a token file that group or others may read.

Usage: test_auth.py CREEPD_SELFTEST_BINARY CREEPCTL_BINARY
"""
import json
import os
import subprocess
import tempfile

from harness import Daemon, check, check_clean_stop, main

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


def test(binary, creepctl=None, *_unused):
    d = Daemon(binary, workers=2)
    try:
        d.start()
        alice, bob = d.add_user("alice"), d.add_user("bob")
        carol = d.add_user("carol", admin=True)
        refusals(d, alice)
        cli(d)
        bob = revocation(d, bob)
        if creepctl:
            creepctl_token_file(d, creepctl, alice)
        check_clean_stop(d)
        not_in_plain_text(d, [d.token, alice, bob, carol])
    finally:
        d.cleanup()


if __name__ == "__main__":
    main(test)
