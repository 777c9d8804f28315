"""test_http_result_stream: results are streamed from disk, never built in
memory per request (docs/daemon.md, "Limits of the HTTP layer").  A 12 MB
stored result.json is served byte for byte with job_id spliced in; eight
concurrent downloads of it raise the daemon's resident memory (VmRSS from
/proc, sampled throughout) by less than one copy of the file, and
/v1/health answers every poll meanwhile (its latencies are printed beside
the idle ones, not asserted).  An empty stored object and a damaged file
are served right too."""
import http.client
import json
import os
import threading
import time

from harness import check, main
from rawhttp import with_daemon

DOWNLOADS = 8


def rss_kib(pid):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise AssertionError("no VmRSS")


def store_result(path, text):
    with open(path + ".new", "wb") as f:
        f.write(text)
    os.replace(path + ".new", path)


def big_result():
    obj = {"kind": "selftest", "n": 8, "profile": [i * 0.001953125 for i in range(850_000)],
           "note": "a result of about 12 MB"}
    return obj, json.dumps(obj, separators=(",", ":")).encode() + b"\n"


def fetch(d, path, out, i):
    conn = http.client.HTTPConnection("127.0.0.1", d.port, timeout=60)
    try:
        conn.request("GET", path, headers={"Authorization": "Bearer " + d.token})
        resp = conn.getresponse()
        out[i] = (resp.status, resp.read())
    except (OSError, http.client.HTTPException) as e:
        out[i] = (0, repr(e).encode())
    finally:
        conn.close()


def sample_rss(pid, stop, samples):
    while not stop.is_set():
        samples.append(rss_kib(pid))
        time.sleep(0.005)


def poll_health(d, stop, latencies, failures):
    while not stop.is_set():
        t0 = time.monotonic()
        try:
            status, _, _ = d.request("GET", "/v1/health", timeout=10, token=None)
        except OSError as e:
            failures.append(repr(e))
            continue
        latencies.append(time.monotonic() - t0)
        if status != 200:
            failures.append(status)


def concurrent_downloads(d, path, want):
    pid = d.proc.pid
    stop = threading.Event()
    samples, latencies, failures = [], [], []
    sampler = threading.Thread(target=sample_rss, args=(pid, stop, samples))
    idle = []
    for _ in range(20):
        t0 = time.monotonic()
        d.get("/v1/health", token=None)
        idle.append(time.monotonic() - t0)
    base = rss_kib(pid)
    out = [None] * DOWNLOADS
    poller = threading.Thread(target=poll_health, args=(d, stop, latencies, failures))
    sampler.start()
    poller.start()
    threads = [threading.Thread(target=fetch, args=(d, path, out, i)) for i in range(DOWNLOADS)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(120)
    stop.set()
    poller.join(30)
    sampler.join(30)
    for i, (status, body) in enumerate(out):
        check(status == 200 and json.loads(body) == want, "download %d -> %d %r" % (i, status, body[:200]))
    rise_kib = max(samples) - base
    size_kib = len(json.dumps(want)) // 1024
    print("RSS: %d KiB before, peak %d KiB during %d downloads of a %d KiB result (%d samples); "
          "health: %d polls, max %.1f ms (idle max %.1f ms)"
          % (base, max(samples), DOWNLOADS, size_kib, len(samples), len(latencies),
             1000 * max(latencies or [0]), 1000 * max(idle)))
    check(not failures, "health failed during the downloads: %r" % failures[:5])
    check(latencies, "health was never answered during the downloads")
    check(rise_kib < size_kib, "RSS rose by %d KiB, more than the result's %d KiB" % (rise_kib, size_kib))


def test(binary, *_unused):
    def body(d):
        job = d.submit({"duration_s": 0})
        d.wait_state(job["id"], ("succeeded",))
        path = "/v1/jobs/%d/result" % job["id"]
        status, small, _ = d.get(path)
        check(status == 200 and small["job_id"] == job["id"] and small["n"] == 8, "small result %r" % small)
        stored = os.path.join(d.data_dir, d.sql("SELECT result_dir FROM jobs WHERE id = ?", (job["id"],))[0][0],
                              "result.json")
        want, text = big_result()
        store_result(stored, text)
        want["job_id"] = job["id"]
        status, headers, body = d.request("GET", path)
        check(status == 200 and headers.get("content-type") == "application/json", "big result -> %d" % status)
        check(body == text[:-2] + b',"job_id":%d}\n' % job["id"], "the stored bytes, job_id spliced in")
        concurrent_downloads(d, path, want)
        store_result(stored, b"{}\n")
        status, empty, _ = d.get(path)
        check(status == 200 and empty == {"job_id": job["id"]}, "empty stored object -> %d %r" % (status, empty))
        store_result(stored, b'{"kind": "selftest"')
        status, err, _ = d.get(path)
        check(status == 500 and err["error"]["code"] == "io_error" and stored not in json.dumps(err),
              "damaged stored result -> %d %r" % (status, err))
    with_daemon(binary, {}, body)


if __name__ == "__main__":
    main(test)
