"""test_socket: `--socket PATH` serves the API on a Unix socket whose
callers are their Unix users (docs/daemon.md, "Local socket"), through
curl --unix-socket.

* the socket is mode 0666 and goes away at a clean stop;
* with socket_auto_users = 0 the Unix user without a creepd user is 401;
  after `creepd user add NAME` it is that user;
* with socket_auto_users = 1 it is made on first use; its jobs are its own
  (owner NAME), and an Authorization header is not what decides: the
  admin's token on the socket still lists only the Unix user's jobs;
* a revoked user is refused on the socket too;
* creepctl --socket PATH (and $CREEPD_SOCKET) submits and lists as the
  Unix user, with no token and with $CREEPD_URL naming a dead port.

Usage: test_socket.py CREEPD_SELFTEST_BINARY [CREEPCTL_BINARY]
"""
import json
import os
import pwd
import stat
import subprocess
import tempfile

from harness import check, main, with_daemon

NAME = pwd.getpwuid(os.getuid()).pw_name


def curl(sock, method, path, body=None, headers=()):
    args = ["curl", "-sS", "--unix-socket", sock, "-X", method, "-o", "-", "-w", "\n%{http_code}"]
    for h in headers:
        args += ["-H", h]
    if body is not None:
        args += ["-H", "Content-Type: application/json", "--data-binary", json.dumps(body)]
    out = subprocess.run(args + ["http://localhost" + path], capture_output=True, text=True,
                         timeout=30)
    check(out.returncode == 0, "curl failed: %s" % out.stderr)
    text, _, code = out.stdout.rpartition("\n")
    return int(code), (json.loads(text) if text.strip() else None)


def manual(d, sock):
    check(stat.S_IMODE(os.stat(sock).st_mode) == 0o666, "socket mode %o" % os.stat(sock).st_mode)
    status, err = curl(sock, "GET", "/v1/jobs")
    check(status == 401, "an unknown Unix user -> %d %r" % (status, err))
    d.add_user(NAME)
    status, page = curl(sock, "GET", "/v1/jobs")
    check(status == 200 and page["jobs"] == [], "as %s -> %d %r" % (NAME, status, page))
    rc, _o, err = d.user("revoke", NAME)
    check(rc == 0, "revoke: " + err)
    check(curl(sock, "GET", "/v1/jobs")[0] == 401, "a revoked user on the socket")


def creepctl(ctl, sock, tmp, *args, stdin=None, env_socket=False):
    env = {k: v for k, v in os.environ.items() if not k.startswith("CREEPD_")}
    env.update(HOME=tmp, CREEPD_URL="http://127.0.0.1:1")  # TCP would fail
    argv = [ctl] + ([] if env_socket else ["--socket", sock]) + list(args)
    if env_socket:
        env["CREEPD_SOCKET"] = sock
    out = subprocess.run(argv, input=stdin, capture_output=True, text=True, env=env, timeout=60)
    check(out.returncode == 0, "creepctl %r -> %d %s" % (args, out.returncode, out.stderr))
    return out.stdout


def with_creepctl(d, sock, ctl, tmp):
    spec = json.dumps({"kind": "selftest", "params": {"duration_s": 0.01}})
    job_id = int(creepctl(ctl, sock, tmp, "submit", "-q", "-", stdin=spec).strip())
    job = json.loads(creepctl(ctl, sock, tmp, "--json", "status", str(job_id)))
    check(job["owner"] == NAME, "creepctl --socket submitted as %r" % job.get("owner"))
    d.wait_state(job_id, "succeeded")
    page = json.loads(creepctl(ctl, sock, tmp, "--json", "list", env_socket=True))
    ids = [j["id"] for j in page["jobs"]]
    check(job_id in ids and all(j["owner"] == NAME for j in page["jobs"]),
          "$CREEPD_SOCKET list: %r" % page)
    text = creepctl(ctl, sock, tmp, "list")
    check(str(job_id) in text, "creepctl --socket list: %r" % text)
    check(sock in creepctl(ctl, sock, tmp, "health"), "health names the socket")
    print("creepctl --socket: job %d owned by %s" % (job_id, NAME))


def auto(d, sock, ctl=None, tmp=None):
    status, job = curl(sock, "POST", "/v1/jobs", {"kind": "selftest", "params": {"duration_s": 0.01}})
    check(status == 201 and job["owner"] == NAME, "submit on the socket -> %d %r" % (status, job))
    d.wait_state(job["id"], "succeeded")
    d.submit({"duration_s": 0.01})  # the admin's, over TCP
    status, page = curl(sock, "GET", "/v1/jobs", headers=["Authorization: Bearer " + d.token])
    check(status == 200 and [j["id"] for j in page["jobs"]] == [job["id"]],
          "the admin's token on the socket lists %r" % page)
    audit = d.sql("SELECT user_name, client FROM audit WHERE method = 'POST'")
    check((NAME, "unix") in audit, "audit of the socket's submission: %r" % audit)
    if ctl:
        with_creepctl(d, sock, ctl, tmp)


def test(binary, ctl=None, *_unused):
    tmp = tempfile.mkdtemp(prefix="creepd-sock-")
    sock = os.path.join(tmp, "creepd.sock")
    conf = os.path.join(tmp, "auto.conf")
    with open(conf, "w") as f:
        f.write("socket_auto_users = 1\n")
    try:
        if NAME == "admin":
            return  # the first admin's name: the mapping cannot be shown apart
        with_daemon(binary, lambda d: manual(d, sock), workers=1, extra=["--socket", sock])
        check(not os.path.exists(sock), "the socket is left after a clean stop")
        with_daemon(binary, lambda d: auto(d, sock, ctl, tmp), workers=1,
                    extra=["--socket", sock, "--config", conf])
    finally:
        for p in (sock, conf):
            if os.path.exists(p):
                os.unlink(p)
        os.rmdir(tmp)


if __name__ == "__main__":
    main(test)
