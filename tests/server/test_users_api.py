"""test_users_api: /v1/users for admins (docs/daemon.md, "Users and
tokens"), over HTTP and through `creepctl user ...`.

* POST /v1/users makes a user and answers its token once (201); the token
  works at once; a taken name is 409, a bad name or member 422.
* POST /v1/users/{name}/token replaces the token (the old one is 401 on the
  next request); DELETE /v1/users/{name} revokes it; an unknown name: 404.
* a user who is not an admin: 403 on every /v1/users route.
* creepctl user add|list|token|revoke do the same; the token is on stdout
  alone; no token is in the daemon's log.

Usage: test_users_api.py CREEPD_SELFTEST_BINARY CREEPCTL_BINARY
"""
import json
import os
import subprocess

from harness import check, main, with_daemon


def post(d, path, obj=None, token=None):
    body = json.dumps(obj).encode() if obj is not None else b""
    kw = {} if token is None else {"token": token}
    status, _h, data = d.request("POST", path, body, {"Content-Type": "application/json"}, **kw)
    return status, json.loads(data)


def works(d, token):
    return d.get("/v1/jobs", token=token)[0] == 200


def over_http(d):
    alice = d.add_user("alice")
    for method, path in (("GET", "/v1/users"), ("POST", "/v1/users"), ("GET", "/v1/users/alice"),
                         ("DELETE", "/v1/users/alice"), ("POST", "/v1/users/alice/token")):
        status, _h, data = d.request(method, path, b"{}" if method == "POST" else None, token=alice)
        check(status == 403, "%s %s as alice -> %d %r" % (method, path, status, data))

    status, made = post(d, "/v1/users", {"name": "carol"})
    check(status == 201 and made["name"] == "carol" and made["admin"] is False
          and made["token"].startswith("creepd_"), "add carol -> %d %r" % (status, made))
    check(works(d, made["token"]), "carol's token works at once")
    check(post(d, "/v1/users", {"name": "carol"})[0] == 409, "carol twice")
    for bad in ({"name": "Carol"}, {"name": "9x"}, {}, {"name": "dave", "admin": "yes"},
                {"name": "dave", "shell": "/bin/sh"}):
        status, err = post(d, "/v1/users", bad)
        check(status == 422, "add %r -> %d %r" % (bad, status, err))
    status, listed, _ = d.get("/v1/users")
    names = {u["name"]: u for u in listed["users"]}
    check(status == 200 and set(names) == {"admin", "alice", "carol"} and names["admin"]["admin"],
          "the list: %r" % listed)

    status, fresh = post(d, "/v1/users/carol/token")
    check(status == 200 and fresh["token"] != made["token"], "a new token -> %d" % status)
    check(not works(d, made["token"]) and works(d, fresh["token"]), "the old token stopped")
    status, revoked, _ = d.delete("/v1/users/carol")
    check(status == 200 and revoked["active"] is False, "revoke -> %d %r" % (status, revoked))
    check(not works(d, fresh["token"]), "a revoked token still works")
    check(d.delete("/v1/users/nobody")[0] == 404, "revoke nobody")
    check(post(d, "/v1/users/nobody/token")[0] == 404, "token for nobody")
    check(made["token"] not in d.log_text() and fresh["token"] not in d.log_text(),
          "a token is in the log")


def through_creepctl(d, ctl):
    env = dict(os.environ, CREEPD_URL="http://127.0.0.1:%d" % d.port, CREEPD_TOKEN=d.token)

    def run(*args):
        out = subprocess.run([ctl] + list(args), capture_output=True, text=True, env=env, timeout=30)
        return out.returncode, out.stdout, out.stderr

    rc, out, err = run("user", "add", "erin", "--admin")
    token = out.strip()
    check(rc == 0 and token.startswith("creepd_") and "\n" not in token, "user add: %s %s" % (out, err))
    check(works(d, token) and d.get("/metrics", token=token)[0] == 200, "erin is an admin")
    rc, out, _ = run("user", "list")
    check(rc == 0 and "erin" in out and "yes" in out, "user list:\n" + out)
    rc, out, _ = run("user", "token", "erin")
    check(rc == 0 and out.strip() != token and works(d, out.strip()), "user token")
    rc, out, _ = run("user", "revoke", "erin")
    check(rc == 0 and "revoked" in out, "user revoke: " + out)
    rc, _out, err = run("user", "revoke")
    check(rc == 4, "user revoke without a name -> %d %s" % (rc, err))
    rc, _out, err = run("user", "list", "--admin")
    check(rc == 4, "--admin on user list -> %d" % rc)
    env["CREEPD_TOKEN"] = d.add_user("frank")
    rc, _out, err = run("user", "list")
    check(rc == 6 and "403" in err, "user list as frank -> %d %s" % (rc, err))


def test(binary, ctl=None, *_unused):
    with_daemon(binary, over_http, workers=1)
    if ctl:
        with_daemon(binary, lambda d: through_creepctl(d, ctl), workers=1)


if __name__ == "__main__":
    main(test)
