"""test_jobs_after: finding jobs and chaining them (docs/daemon.md, "Array
submissions", "Dependencies", "Listing jobs"), through the real daemon.

* An array with one invalid spec is refused whole: 422 naming the element
  and field, no row stored.
* "after": the dependent waits (queue_position null, message "waiting for
  job N") and starts once its parent has succeeded; under kill -9 of the
  daemon while the parent runs, the dependent still starts once, after the
  parent's (second) run.
* A failed parent fails its dependents and theirs with dependency_failed
  (field "after"); a cycle in an array is a 422; naming a failed job is a
  422.
* queue_position counts the queued jobs ahead; GET /v1/jobs filters by name
  prefix and by created_after / created_before; a misspelt query key
  suggests the known one.

Usage: test_jobs_after.py CREEPD_SELFTEST_BINARY
"""
import time
import urllib.parse

from harness import Daemon, check, main


def job_rows(d):
    return d.sql("SELECT count(*) FROM jobs")[0][0]


def started_ms(d, job_id):
    return d.sql("SELECT started_at, finished_at, attempts FROM jobs WHERE id = ?", (job_id,))[0]


def array_all_or_nothing(d):
    before = job_rows(d)
    status, err, _ = d.post_json([{"kind": "selftest", "name": "ok"},
                                  {"kind": "selftest", "params": {"n": 0}},
                                  {"kind": "selftest"}])
    check(status == 422 and err["error"]["field"] == "[1].params.n",
          "array with a bad element -> %d %r" % (status, err))
    check(err["error"]["message"].startswith("[1].params.n: "), "message %r" % err["error"]["message"])
    check(job_rows(d) == before, "nothing stored from a refused array")
    status, err, _ = d.post_json([{"kind": "selftest", "after": [{"array_index": 1}]},
                                  {"kind": "selftest", "after": [{"array_index": 0}]}])
    check(status == 422 and err["error"]["field"] == "[0].after" and "[0] -> [1] -> [0]" in err["error"]["message"],
          "a cycle -> %d %r" % (status, err))
    check(job_rows(d) == before, "nothing stored from a cycle")


def chain_under_kill9(d):
    status, batch, headers = d.post_json([
        {"kind": "selftest", "name": "chain-parent", "params": {"duration_s": 1.5, "n": 3}},
        {"kind": "selftest", "name": "chain-child", "params": {"n": 4}, "after": [{"array_index": 0}]}])
    check(status == 201 and len(batch["jobs"]) == 2, "array -> %d %r" % (status, batch))
    parent, child = (j["id"] for j in batch["jobs"])
    check(headers.get("location") == "/v1/jobs/%d" % parent, "Location names the first job")
    c = batch["jobs"][1]
    check(c["after"] == [parent] and c["queue_position"] is None and
          c["progress"]["message"] == "waiting for job %d" % parent, "the child waits: %r" % c)
    d.wait_state(parent, "running", timeout=30)
    check(d.job(child)["state"] == "queued", "the child waits while its parent runs")
    d.kill9()
    d.start()
    done = d.wait_state(child, ("succeeded", "failed", "cancelled"), timeout=60)
    check(done["state"] == "succeeded", "the child ends %s: %r" % (done["state"], done["error"]))
    p_start, p_end, p_attempts = started_ms(d, parent)
    c_start, _c_end, c_attempts = started_ms(d, child)
    check(p_attempts == 2, "the parent ran again after kill -9 (attempts %d)" % p_attempts)
    check(c_attempts == 1, "the child started once (attempts %d)" % c_attempts)
    check(c_start >= p_end, "the child started at %d, before its parent ended at %d" % (c_start, p_end))


def failure_cascades(d):
    parent = d.submit({"fail": True, "duration_s": 0.2})["id"]
    child = d.submit(after=[parent])["id"]
    grandchild = d.submit(after=[child])["id"]
    for job_id in (child, grandchild):
        job = d.wait_state(job_id, ("succeeded", "failed", "cancelled"), timeout=30)
        check(job["state"] == "failed" and job["error"]["code"] == "dependency_failed" and
              job["error"]["field"] == "after" and job["started_at"] is None,
              "job %d after a failed one: %r" % (job_id, job))
    check("job %d, which this job runs after, failed" % parent in d.job(child)["error"]["message"],
          "the reason names the parent")
    status, err, _ = d.post_json({"kind": "selftest", "after": [parent]})
    check(status == 422 and err["error"]["field"] == "after[0]" and "failed" in err["error"]["message"],
          "after a failed job -> %d %r" % (status, err))
    status, err, _ = d.post_json({"kind": "selftest", "after": [parent + 1000]})
    check(status == 422 and err["error"]["field"] == "after[0]", "after no job -> %d %r" % (status, err))
    # Cancelling a queued parent fails the dependent at once.
    blocker = d.submit({"duration_s": 1.0})["id"]
    queued = d.submit({"duration_s": 0.1})["id"]
    dep = d.submit(after=[queued])["id"]
    check(d.delete("/v1/jobs/%d" % queued)[0] == 200, "cancel the queued parent")
    job = d.job(dep)
    check(job["state"] == "failed" and "was cancelled" in job["error"]["message"], "after a cancelled job: %r" % job)
    d.wait_state(blocker, "succeeded", timeout=30)


def queue_and_filters(d):
    t0 = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime(time.time() - 1))
    running = d.submit({"duration_s": 1.0}, name="find-run")["id"]
    d.wait_state(running, "running", timeout=30)
    first = d.submit(name="find-a1")["id"]
    second = d.submit(name="find-a2")
    check(second["queue_position"] == 2, "the second queued job's position: %r" % second["queue_position"])
    check(d.job(first)["queue_position"] == 1, "the first queued job's position")
    check(d.job(running)["queue_position"] is None, "a running job has no position")
    status, page, _ = d.get("/v1/jobs?name=find-a")
    check(status == 200 and [j["id"] for j in page["jobs"]] == [second["id"], first],
          "name prefix find-a: %r" % page)
    t1 = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime(time.time() + 2))
    q = urllib.parse.urlencode({"name": "find-", "created_after": t0, "created_before": t1})
    status, page, _ = d.get("/v1/jobs?" + q)
    check(status == 200 and len(page["jobs"]) == 3, "a time range: %r" % page)
    status, page, _ = d.get("/v1/jobs?name=find-&created_before=" + t0)
    check(status == 200 and page["jobs"] == [], "nothing before t0: %r" % page)
    status, err, _ = d.get("/v1/jobs?created_after=2026-02-30T00:00:00Z")
    check(status == 422 and err["error"]["field"] == "created_after", "31 Feb -> %d %r" % (status, err))
    status, err, _ = d.get("/v1/jobs?nam=x")
    check(status == 422 and 'did you mean "name"' in err["error"]["message"], "a misspelt key: %r" % err)
    status, err, _ = d.post_json({"kind": "selftest", "params": {"duratoin_s": 1}})
    check(status == 422 and err["error"]["field"] == "params.duratoin_s" and
          'did you mean "duration_s"' in err["error"]["message"], "a misspelt field: %r" % err)
    d.wait_state(second["id"], "succeeded", timeout=30)


def test(binary, *_unused):
    d = Daemon(binary, workers=1).start()
    try:
        array_all_or_nothing(d)
        chain_under_kill9(d)
        failure_cascades(d)
        queue_and_filters(d)
        check(d.stop() == 0, "clean exit\n" + d.log_text())
    finally:
        d.cleanup()


if __name__ == "__main__":
    main(test)
