"""test_quotas: per-user quotas and the global queue limit answer with
their status, Retry-After and the limit's name and value (docs/daemon.md,
"Quotas and back-pressure"); `creepd user set` overrides the config for
one user.

One daemon with one worker, user_max_queued_jobs = 2, max_queued_jobs = 5
and retry_after_s = 7:
* dave (stored_bytes=1): his first result fills his storage; the next
  submission and an upload are 507 without Retry-After; "default" lifts it.
* alice: one job running, two queued; a third is 429 queued_jobs with
  Retry-After 7.
* carol (submissions_per_minute=2, queued_jobs=0): the third in a minute
  is 429 submissions_per_minute, Retry-After within the minute.
* bob (queued_jobs=0): the fifth queued job of the server is his; the next
  is 503 max_queued_jobs with Retry-After 7.
* the per-user queued and running counts in /metrics and GET /v1/jobs.

Usage: test_quotas.py CREEPD_SELFTEST_BINARY
"""
import os
import tempfile

from harness import Daemon, check, check_clean_stop, main


def refused(d, token, status, limit, value, retry=None, params=None):
    code, err, headers = d.post_json({"kind": "selftest", "params": params or {"duration_s": 0.01}},
                                     token=token)
    check(code == status, "want %d over %s, got %d %r" % (status, limit, code, err))
    e = err["error"]
    check(e["limit"] == limit and e["limit_value"] == value, "error object %r" % e)
    got = headers.get("retry-after")
    if retry is None:
        check(got is None, "%s: no Retry-After expected, got %r" % (limit, got))
    else:
        check(got is not None and retry(int(got)), "%s: Retry-After %r" % (limit, got))
    return e


def set_limits(d, name, *settings):
    rc, _out, err = d.user("set", name, *settings)
    check(rc == 0, "creepd user set %s %r -> %d: %s" % (name, settings, rc, err))


def storage(d, dave):
    set_limits(d, "dave", "stored_bytes=1")
    first = d.submit({"duration_s": 0.01}, token=dave)["id"]
    d.wait_state(first, "succeeded")
    size = d.sql("SELECT result_bytes FROM jobs WHERE id = ?", (first,))[0][0]
    check(size and size > 0, "result_bytes of a finished job: %r" % size)
    refused(d, dave, 507, "stored_bytes", 1)
    status, _h, body = d.request("POST", "/v1/packings", b"x" * 64,
                                 {"Content-Type": "application/x-hdf5"}, token=dave)
    check(status == 507, "an upload over stored_bytes -> %d %r" % (status, body))
    set_limits(d, "dave", "stored_bytes=default")
    d.wait_state(d.submit({"duration_s": 0.01}, token=dave)["id"], "succeeded")


def counts(d, alice):
    """Per-user queued and running counts: /metrics, and the list's users
    (the caller's own; an admin's: everyone's)."""
    _s, _h, metrics = d.request("GET", "/metrics")
    want = {("alice", "running"): 1, ("alice", "queued"): 2, ("carol", "queued"): 2,
            ("bob", "queued"): 1, ("bob", "running"): 0}
    for (user, state), n in want.items():
        line = 'creepd_user_jobs{user="%s",state="%s"} %d' % (user, state, n)
        check(line.encode() in metrics, "metrics lack %s:\n%s" % (line, metrics.decode()))
    status, page, _ = d.get("/v1/jobs", token=alice)
    check(status == 200 and page["users"] == [{"user": "alice", "queued": 2, "running": 1}],
          "alice's list counts: %r" % page.get("users"))
    status, page, _ = d.get("/v1/jobs")
    check([u["user"] for u in page["users"]] == ["alice", "bob", "carol"],
          "the admin's list counts: %r" % page["users"])


def queues(d, alice, bob, carol):
    long_job = d.submit({"duration_s": 60}, token=alice)["id"]
    d.wait_state(long_job, "running")
    for _ in range(2):
        d.submit({"duration_s": 0.01}, token=alice)
    refused(d, alice, 429, "queued_jobs", 2, retry=lambda s: s == 7)

    set_limits(d, "carol", "submissions_per_minute=2", "queued_jobs=0")
    for _ in range(2):
        d.submit({"duration_s": 0.01}, token=carol)
    refused(d, carol, 429, "submissions_per_minute", 2, retry=lambda s: 1 <= s <= 60)

    set_limits(d, "bob", "queued_jobs=0")
    d.submit({"duration_s": 0.01}, token=bob)
    e = refused(d, bob, 503, "max_queued_jobs", 5, retry=lambda s: s == 7)
    check("queue is full" in e["message"], "503 message: %r" % e["message"])
    counts(d, alice)
    rc, out, _err = d.user("list")
    check(rc == 0 and "submissions_per_minute=2" in out and "queued_jobs=0" in out,
          "creepd user list shows the overrides:\n" + out)
    d.delete("/v1/jobs/%d" % long_job)


def test(binary, *_unused):
    conf = tempfile.NamedTemporaryFile("w", suffix=".conf", delete=False)
    conf.write("user_max_queued_jobs = 2\nmax_queued_jobs = 5\nretry_after_s = 7\n")
    conf.close()
    d = Daemon(binary, workers=1, extra=["--config", conf.name])
    try:
        d.start()
        users = {n: d.add_user(n) for n in ("alice", "bob", "carol", "dave")}
        rc, _o, err = d.user("set", "alice", "stored_bytes=x")
        check(rc == 2 and "queued_jobs" in err, "a bad value -> %d %s" % (rc, err))
        storage(d, users["dave"])
        queues(d, users["alice"], users["bob"], users["carol"])
        check_clean_stop(d)
    finally:
        d.cleanup()
        os.unlink(conf.name)


if __name__ == "__main__":
    main(test)
