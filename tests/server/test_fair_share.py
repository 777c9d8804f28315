"""test_fair_share: the next job comes from the user whose running jobs
hold the fewest worker slots, and user_max_running_slots caps one user
(docs/daemon.md, "Fair share"); only admins submit above priority 0.

* Two workers.  alice queues six jobs that fill both slots; bob then
  submits one: his starts at the first free slot, before alice's third.
* user_max_running_slots = 1: alice never has two jobs running, even with
  a worker idle; bob's job starts at once beside hers.

Usage: test_fair_share.py CREEPD_SELFTEST_BINARY
"""
import os
import tempfile
import time

from harness import check, main, with_daemon


def started(d, job_id):
    return d.sql("SELECT started_at FROM jobs WHERE id = ?", (job_id,))[0][0]


def running_of(d, owner):
    return d.sql("SELECT count(*) FROM jobs j JOIN users u ON u.id = j.owner_id "
                 "WHERE j.state = 'running' AND u.name = ?", (owner,))[0][0]


def with_users(binary, body, extra=()):
    """body(d, alice, bob) against a fresh two-worker daemon with two users."""
    with_daemon(binary, lambda d: body(d, d.add_user("alice"), d.add_user("bob")),
                workers=2, extra=extra)


def first_free_slot(d, alice, bob):
    # Her first two end 0.3 s apart: the first free slot is one moment (two
    # slots freed together are a tie between 0 and 0 slots, which age wins).
    mine = [d.submit({"duration_s": 0.6 + 0.3 * (i == 1), "n": i + 1}, token=alice)["id"]
            for i in range(6)]
    d.wait_until("alice fills both slots", lambda: running_of(d, "alice") == 2)
    his = d.submit({"duration_s": 0.05, "n": 1}, token=bob)["id"]
    for j in mine + [his]:
        d.wait_state(j, "succeeded", timeout=60)
    third = sorted(started(d, j) for j in mine)[2]
    check(started(d, his) <= third, "bob's job started at %d, after alice's third at %d"
          % (started(d, his), third))
    # Priority orders a user's own jobs; above 0 is for admins.
    status, err, _ = d.post_json({"kind": "selftest", "priority": 5}, token=alice)
    check(status == 403 and err["error"]["field"] == "priority", "alice at priority 5 -> %d %r" % (status, err))
    check(d.post_json({"kind": "selftest", "priority": 5})[0] == 201, "the admin at priority 5")


def capped(d, alice, bob):
    mine = [d.submit({"duration_s": 0.4, "n": i + 1}, token=alice)["id"] for i in range(3)]
    d.wait_until("alice's first runs", lambda: running_of(d, "alice") == 1)
    his = d.submit({"duration_s": 0.4, "n": 1}, token=bob)["id"]
    d.wait_state(his, ("running", "succeeded"), timeout=10)
    most = 0
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and \
            d.sql("SELECT count(*) FROM jobs WHERE state IN ('queued', 'running')")[0][0]:
        most = max(most, running_of(d, "alice"))
        time.sleep(0.02)
    for j in mine + [his]:
        d.wait_state(j, "succeeded", timeout=30)
    check(most == 1, "alice had %d jobs running under a cap of 1" % most)
    check(started(d, his) < max(started(d, j) for j in mine), "bob's job waited for alice's")


def test(binary, *_unused):
    with_users(binary, first_free_slot)
    conf = tempfile.NamedTemporaryFile("w", suffix=".conf", delete=False)
    try:
        conf.write("user_max_running_slots = 1\n")
        conf.close()
        with_users(binary, capped, extra=["--config", conf.name])
    finally:
        os.unlink(conf.name)


if __name__ == "__main__":
    main(test)
