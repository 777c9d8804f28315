"""test_events: GET /v1/events on the real daemon (docs/web.md, "The event
stream"): auth and ownership, the order of a job's events, Last-Event-ID
resumes, a client that does not read while the daemon (one HTTP thread)
goes on answering, the stream limits, closed connections freed, a replaced
token ending its stream, a clean stop with streams open, and streams that
end after event_stream_lifetime_s, resumed without a loss.

Streams are read over raw sockets (HTTP/1.1, chunked) so that the test
controls when a client reads and how it goes away.
"""
import json
import os
import re
import socket
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from harness import Daemon, check, check_clean_stop, main  # noqa: E402

CONF = """
http_threads = 1
event_keepalive_s = 0.3
max_event_streams = 6
max_event_streams_per_user = 3
progress_interval_ms = 20
"""


class Stream:
    """One GET /v1/events over a socket; events() parses what has come."""

    def __init__(self, port, token, last_event_id=None, rcvbuf=None):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        if rcvbuf:
            self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, rcvbuf)
        self.sock.settimeout(10)
        self.sock.connect(("127.0.0.1", port))
        head = "GET /v1/events HTTP/1.1\r\nHost: x\r\nAccept: text/event-stream\r\n"
        if token:
            head += "Authorization: Bearer %s\r\n" % token
        if last_event_id is not None:
            head += "Last-Event-ID: %s\r\n" % last_event_id
        self.sock.sendall((head + "\r\n").encode())
        self.raw = b""
        self.body = b""
        self.status = None
        self.headers = {}
        self.ended = False
        self._read_head()

    def _recv(self, timeout):
        self.sock.settimeout(timeout)
        try:
            data = self.sock.recv(65536)
        except socket.timeout:
            return None
        if not data:
            self.ended = True
        self.raw += data
        return data

    def _read_head(self):
        while b"\r\n\r\n" not in self.raw:
            check(self._recv(10) not in (None, b""), "no answer head")
        head, self.raw = self.raw.split(b"\r\n\r\n", 1)
        lines = head.decode().split("\r\n")
        self.status = int(lines[0].split()[1])
        self.headers = {k.lower(): v.strip() for k, v in (l.split(":", 1) for l in lines[1:])}

    def _dechunk(self):
        while True:
            if b"\r\n" not in self.raw:
                return
            size_text, rest = self.raw.split(b"\r\n", 1)
            size = int(size_text.split(b";")[0], 16)
            if size == 0:
                self.ended = True
                return
            if len(rest) < size + 2:
                return
            self.body += rest[:size]
            self.raw = rest[size + 2:]

    def pump(self, timeout=0.2):
        """Reads what arrives within timeout; False once the stream ended."""
        if self.ended:
            return False
        if self.headers.get("transfer-encoding") != "chunked":
            self._recv(timeout)
            self.body += self.raw
            self.raw = b""
            return not self.ended
        self._recv(timeout)
        self._dechunk()
        return not self.ended

    def events(self):
        """[(id, type, data)] of the complete events so far."""
        out = []
        for block in self.body.decode().split("\n\n")[:-1]:
            ev = {"id": None, "event": "message", "data": None}
            for line in block.split("\n"):
                if line.startswith(":"):
                    continue
                key, _, value = line.partition(": ")
                if key in ev:
                    ev[key] = value
            if ev["data"] is not None:
                out.append((ev["id"], ev["event"], json.loads(ev["data"])))
        return out

    def wait_for(self, what, fn, timeout=30):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            value = fn(self.events())
            if value:
                return value
            if not self.pump():
                break
        raise AssertionError("stream: timed out waiting for %s; got %r" % (what, self.body[-2000:]))

    def close(self):
        self.sock.close()


def job_events(events, job_id):
    return [(i, d) for i, t, d in events if t == "job" and d["id"] == job_id]


def stream_count(d):
    status, text, _ = d.get("/metrics")
    check(status == 200, "metrics -> %d" % status)
    m = re.search(rb"^creepd_event_streams (\d+)$", text, re.M)
    check(m, "creepd_event_streams in /metrics")
    return int(m.group(1))


def test_auth(d):
    s = Stream(d.port, None)
    check(s.status == 401, "no token: 401, got %d" % s.status)
    s.close()
    s = Stream(d.port, "0" * 64)
    check(s.status == 401, "a bad token: 401, got %d" % s.status)
    s.close()
    status, _, _ = d.request("POST", "/v1/events", b"")
    check(status == 405, "POST /v1/events: 405, got %d" % status)


def test_order_and_resume(d, bob):
    s = Stream(d.port, d.token)
    check(s.status == 200, "stream: 200, got %d" % s.status)
    check(s.headers.get("content-type") == "text/event-stream", "type %r" % s.headers)
    sb = Stream(d.port, bob)
    job = d.submit({"duration_s": 0.4})
    done = s.wait_for("the job's end", lambda ev: [e for e in job_events(ev, job["id"])
                                                   if e[1]["state"] == "succeeded"])
    evs = job_events(s.events(), job["id"])
    states = [e["state"] for _, e in evs]
    check(states[0] == "queued" and states[-1] == "succeeded", "states %r" % states)
    check(states.index("running") < len(states) - 1, "running before the end: %r" % states)
    seqs = [int(i.split("-")[1]) for i, _ in evs]
    check(seqs == sorted(seqs) and len(set(seqs)) == len(seqs), "ids increase: %r" % seqs)
    fractions = [e["progress"]["fraction"] for _, e in evs if e["state"] == "running"]
    check(fractions == sorted(fractions) and len(fractions) >= 3, "progress %r" % fractions)
    check(done, "done")
    # Bob sees none of the admin's job, but his own.
    bj = d.submit({"duration_s": 0.05}, token=bob)
    sb.wait_for("bob's job", lambda ev: [e for e in job_events(ev, bj["id"])
                                         if e[1]["state"] == "succeeded"])
    check(not job_events(sb.events(), job["id"]), "bob saw the admin's job")
    sb.close()
    # Resume after the first event: the same events, from the second on.
    first_id = evs[0][0]
    r = Stream(d.port, d.token, last_event_id=first_id)
    r.wait_for("the replay", lambda ev: [e for e in job_events(ev, job["id"])
                                         if e[1]["state"] == "succeeded"])
    replay = job_events(r.events(), job["id"])
    check([i for i, _ in replay] == [i for i, _ in evs[1:]],
          "replay %r vs %r" % ([i for i, _ in replay], [i for i, _ in evs[1:]]))
    check(not [e for e in r.events() if e[1] == "reset"], "no reset on a resume")
    r.close()
    # An id the daemon never gave: a reset naming the newest id.
    r = Stream(d.port, d.token, last_event_id="1-1")
    resets = r.wait_for("a reset", lambda ev: [e for e in ev if e[1] == "reset"])
    check(resets[0][0] is not None and "reason" in resets[0][2], "reset %r" % (resets,))
    r.close()
    s.close()


def test_dependents(d):
    """A job that waits on another ("after") is failed by the store's
    trigger when that one is cancelled: its event comes too, and so does the
    one of a job waiting on it in turn."""
    d.wait_until("earlier streams closed", lambda: stream_count(d) == 0, timeout=20)
    s = Stream(d.port, d.token)
    parent = d.submit({"duration_s": 30})
    child = d.submit({"duration_s": 0}, after=[parent["id"]])
    grandchild = d.submit({"duration_s": 0}, after=[child["id"]])
    status, _, _ = d.delete("/v1/jobs/%d" % parent["id"])
    check(status == 200, "cancel the parent -> %d" % status)
    for job in (child, grandchild):
        got = s.wait_for("job %d failed with its dependency" % job["id"],
                         lambda ev, i=job["id"]: [e for e in job_events(ev, i)
                                                  if e[1]["state"] == "failed"])
        check(got[-1][1]["error"]["code"] == "dependency_failed", "event %r" % (got[-1],))
    s.close()


def test_slow_client(d):
    """A client that reads nothing (a tiny receive buffer) while jobs report
    progress: the one HTTP thread answers others, a reading stream gets
    every event, and the slow one later gets its events in order or a
    reset, never a gap."""
    d.wait_until("earlier streams closed", lambda: stream_count(d) == 0, timeout=20)
    slow = Stream(d.port, d.token, rcvbuf=2048)
    fast = Stream(d.port, d.token)
    jobs = [d.submit({"duration_s": 0.5}) for _ in range(4)]
    for j in jobs:
        while True:
            status, body, _ = d.get("/v1/jobs/%d" % j["id"])
            check(status == 200, "the daemon answers while a client is slow")
            if body["state"] == "succeeded":
                break
            fast.pump(0.02)
    fast.wait_for("every job's end", lambda ev: all(
        [e for e in job_events(ev, j["id"]) if e[1]["state"] == "succeeded"] for j in jobs))
    for _ in range(50):
        slow.pump(0.05)
    evs = slow.events()
    seqs = [int(i.split("-")[1]) for i, t, _ in evs if t == "job"]
    check(seqs == sorted(seqs), "the slow stream's events are in order")
    fast_seqs = [int(i.split("-")[1]) for i, t, _ in fast.events() if t == "job"]
    resets = [e for e in evs if e[1] == "reset"]
    if not resets:
        check(seqs == fast_seqs[:len(seqs)] and len(seqs) > 0,
              "without a reset, nothing is skipped: %r vs %r" % (seqs, fast_seqs))
    slow.close()
    fast.close()


def test_limits_and_closed(d, bob):
    d.wait_until("earlier streams closed", lambda: stream_count(d) == 0, timeout=20)
    streams = [Stream(d.port, bob) for _ in range(3)]
    check(all(s.status == 200 for s in streams), "three streams for bob")
    over = Stream(d.port, bob)
    check(over.status == 429, "a fourth stream of bob's: 429, got %d" % over.status)
    over.pump(0.5)
    err = json.loads(over.body)["error"]
    check(err["code"] == "too_many_requests" and err["limit"] == "max_event_streams_per_user"
          and err["limit_value"] == 3, "429 names the limit: %r" % err)
    check(over.headers.get("retry-after") == "10", "Retry-After: %r" % over.headers)
    over.close()
    admin = [Stream(d.port, d.token) for _ in range(3)]
    full = Stream(d.port, d.token)
    check(full.status == 429, "the seventh stream in all: 429, got %d" % full.status)
    full.pump(0.5)
    check(json.loads(full.body)["error"]["limit"] == "max_event_streams", "429 %r" % full.body)
    full.close()
    check(stream_count(d) == 6, "six streams open")
    # Tabs closed without a word (a reset, then a plain close): the
    # keep-alive comment finds them gone, and the slots are free again.
    streams[0].sock.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, b"\x01\x00\x00\x00\x00\x00\x00\x00")
    for s in streams + admin:
        s.close()
    d.wait_until("closed streams freed", lambda: stream_count(d) == 0, timeout=20)
    again = [Stream(d.port, bob) for _ in range(3)]
    check(all(s.status == 200 for s in again), "bob's slots are free again")
    for s in again:
        s.close()
    d.wait_until("closed streams freed", lambda: stream_count(d) == 0, timeout=20)


def test_revoked(d):
    """A token revoked or replaced beside the running daemon ends its streams
    (within a keep-alive period); a new stream with it is 401."""
    carol = d.add_user("carol")
    s = Stream(d.port, carol)
    check(s.status == 200, "carol's stream")
    rc, _, err = d.user("token", "carol")
    check(rc == 0, "creepd user token carol: %s" % err)
    end = time.monotonic() + 20
    while s.pump(0.2) and time.monotonic() < end:
        pass
    check(s.ended, "a replaced token's stream ended")
    s.close()
    again = Stream(d.port, carol)
    check(again.status == 401, "the old token: 401, got %d" % again.status)
    again.close()


def read_to_end(s, limit_s=20):
    """Pumps s until it ends (or limit_s passes: a hang guard, not a check)."""
    deadline = time.monotonic() + limit_s
    while s.pump(0.2) and time.monotonic() < deadline:
        pass
    check(s.ended, "the stream ended by itself")


def test_lifetime(binary):
    """With event_stream_lifetime_s, a stream ends by itself, after the
    comment that says so and never inside an event; reconnections with
    the last id get what came in between, each event once, and the ended
    streams are freed."""
    with tempfile.NamedTemporaryFile("w", suffix=".conf", delete=False) as conf:
        conf.write("http_threads = 1\nevent_keepalive_s = 0.3\nevent_stream_lifetime_s = 1\n"
                   "progress_interval_ms = 20\n")
    d = Daemon(binary, workers=1, extra=["--config", conf.name])
    try:
        d.start()
        s = Stream(d.port, d.token)
        job = d.submit({"duration_s": 3})
        read_to_end(s)
        check(b": this stream has lived event_stream_lifetime_s" in s.body, "the comment: %r" % s.body[-300:])
        check(s.body.endswith(b"\n\n"), "it ended between two events: %r" % s.body[-200:])
        evs = job_events(s.events(), job["id"])
        check(evs, "the job's first events came before the end")
        s.close()
        ids = [i for i, _ in evs]
        state = evs[-1][1]["state"]
        for _ in range(20):
            if state == "succeeded":
                break
            r = Stream(d.port, d.token, last_event_id=ids[-1])
            read_to_end(r)
            check(not [e for e in r.events() if e[1] == "reset"], "no reset on a resume")
            for i, e in job_events(r.events(), job["id"]):
                ids.append(i)
                state = e["state"]
            r.close()
        check(state == "succeeded", "the job's end came over the reconnections")
        seqs = [int(i.split("-")[1]) for i in ids]
        check(seqs == sorted(set(seqs)), "every event once, in order: %r" % seqs)
        d.wait_until("the ended streams freed", lambda: stream_count(d) == 0, timeout=20)
        check_clean_stop(d)
    finally:
        d.cleanup()
        os.unlink(conf.name)


def run(binary, *_):
    with tempfile.NamedTemporaryFile("w", suffix=".conf", delete=False) as conf:
        conf.write(CONF)
    d = Daemon(binary, workers=2, extra=["--config", conf.name])
    try:
        d.start()
        bob = d.add_user("bob")
        test_auth(d)
        test_order_and_resume(d, bob)
        test_dependents(d)
        test_slow_client(d)
        test_limits_and_closed(d, bob)
        test_revoked(d)
        # A stream open at the stop ends; the daemon exits cleanly.
        s = Stream(d.port, d.token)
        s.pump(0.1)
        check_clean_stop(d)
        end = time.monotonic() + 10
        while s.pump(0.2) and time.monotonic() < end:
            pass
        check(s.ended, "the stream ended at the stop")
        s.close()
    finally:
        d.cleanup()
        os.unlink(conf.name)
    test_lifetime(binary)


if __name__ == "__main__":
    main(run)
