"""fetch_kill: a real kill -9 of the daemon while `creepctl fetch` is
streaming a result, then a resumed download with the right hash (README,
"creepctl"; issue 17).

creepctl talks to the daemon through a relay in this process (Relay) that
passes the first HOLD bytes of the first download's body and then stops
reading from the daemon, as a slow reader would: the daemon is left in the
middle of the stream (its socket buffers full, the rest of the file not
sent), however fast the machine.  With creepctl holding those bytes in
FILE.part, the daemon is killed (SIGKILL); the relay then passes on
whatever the dead daemon's kernel still delivers and closes, and creepctl
must fail (exit 5) keeping a FILE.part that is at least HOLD bytes and
shorter than the file.  The daemon is started again on the same data
directory; the same command must send `Range: bytes=N-` with N the part's
length (seen by the relay), say "resumed at byte N", and leave FILE with
the server's SHA-256 and no FILE.part.

The kill lands mid-stream only if the file is larger than what can be in
flight when the relay stops reading: HOLD, the daemon's largest socket send
buffer (net.ipv4.tcp_wmem) and the relay's receive buffer.  The test checks
that first and fails, saying so, on a machine where it is not.

Usage: test_fetch_kill.py CREEPD_BINARY CREEPCTL EXAMPLES_DIR
"""
import hashlib
import json
import os
import socket
import subprocess
import tempfile
import threading
import time

from harness import Daemon, check, check_clean_stop, main

HOLD = 256 * 1024        # body bytes passed before the relay stops reading
RELAY_RCVBUF = 16 * 1024  # the relay's receive buffer towards the daemon


class Relay:
    """A TCP relay from a loopback port to the daemon's.  The first
    connection's response is held after HOLD body bytes until release is
    set; every request head is kept (heads) to see what the client asked."""

    def __init__(self, upstream_port):
        self.upstream_port = upstream_port
        self.heads = []
        self.held = threading.Event()     # the first response stopped at HOLD
        self.release = threading.Event()
        self.listener = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self.listener.bind(("127.0.0.1", 0))
        self.listener.listen(4)
        self.port = self.listener.getsockname()[1]
        self.connections = 0
        threading.Thread(target=self._accept, daemon=True).start()

    def _accept(self):
        while True:
            try:
                client, _ = self.listener.accept()
            except OSError:
                return
            self.connections += 1
            hold = self.connections == 1
            up = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
            # a small window towards the daemon: what the relay has not read
            # stays with the daemon
            up.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, RELAY_RCVBUF)
            up.connect(("127.0.0.1", self.upstream_port))
            threading.Thread(target=self._requests, args=(client, up), daemon=True).start()
            threading.Thread(target=self._response, args=(up, client, hold), daemon=True).start()

    def _requests(self, client, up):
        head = b""
        while True:
            data = recv(client, 65536)
            if not data or not send(up, data):
                break
            if b"\r\n\r\n" not in head:
                head += data
                if b"\r\n\r\n" in head:
                    self.heads.append(head.split(b"\r\n\r\n", 1)[0].decode("latin-1"))

    def _response(self, up, client, hold):
        head, body = b"", 0
        while True:
            want = 65536
            if hold and b"\r\n\r\n" in head:
                if body >= HOLD:
                    self.held.set()
                    self.release.wait()
                    hold = False
                else:
                    want = min(want, HOLD - body)
            data = recv(up, want)
            if b"\r\n\r\n" in head:
                body += len(data)
            else:
                head += data
                body = len(head.partition(b"\r\n\r\n")[2])
            if not data or not send(client, data):
                break
        for sock in (client, up):
            try:
                sock.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass
            sock.close()

    def close(self):
        self.listener.close()


def recv(sock, n):
    """Up to n bytes, b"" at the end of the stream or when it broke."""
    try:
        return sock.recv(n)
    except OSError:
        return b""


def send(sock, data):
    try:
        sock.sendall(data)
        return True
    except OSError:
        return False


def sha(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def fetch(creepctl, relay, token, job_id, out):
    env = dict(os.environ, CREEPD_URL="http://127.0.0.1:%d" % relay.port, CREEPD_TOKEN=token)
    return subprocess.Popen([creepctl, "fetch", str(job_id), "-o", out], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env)


def wait_for(what, cond, timeout=60):
    """Waits for a state the test itself brings about (the relay holds the
    stream until released): the deadline only bounds a broken run."""
    deadline = time.monotonic() + timeout
    while not cond():
        check(time.monotonic() < deadline, "timed out waiting for %s" % what)
        time.sleep(0.01)


def big_result(d, examples):
    """A hillslope of 60,000 cells over 1000 years: a result file of about
    10 MB, made in about a second."""
    with open(os.path.join(examples, "landscape-ocr-fig5.json")) as f:
        spec = json.load(f)
    spec["params"] = {"cells": 60000, "snapshots_yr": [250, 500, 750, 1000],
                      "schedule": [{"duration_yr": 1000, "uplift_m_per_yr": 7.5e-5}]}
    job = d.submit(**spec)
    done = d.wait_state(job["id"], ("succeeded", "failed"), timeout=120)
    check(done["state"] == "succeeded", "landscape: %r" % done)
    status, headers, _ = d.request("HEAD", "/v1/jobs/%d/result.h5" % job["id"])
    check(status == 200, "HEAD result.h5 -> %d" % status)
    return job["id"], int(headers["content-length"]), headers["x-content-sha256"]


def test(binary, creepctl, examples):
    tmp = tempfile.mkdtemp(prefix="creepctl-kill-")
    d = Daemon(binary)
    relay = None
    ctl = None
    try:
        d.start()
        job_id, size, want = big_result(d, examples)
        with open("/proc/sys/net/ipv4/tcp_wmem") as f:
            wmem_max = int(f.read().split()[2])
        in_flight = HOLD + wmem_max + 2 * RELAY_RCVBUF
        check(size > in_flight + (1 << 20),
              "the result (%d bytes) is not larger than what can be in flight when the relay "
              "stops reading (%d bytes: tcp_wmem max %d): a kill could not land mid-stream"
              % (size, in_flight, wmem_max))

        relay = Relay(d.port)
        out = os.path.join(tmp, "k.h5")
        part = out + ".part"
        ctl = fetch(creepctl, relay, d.token, job_id, out)
        wait_for("the relay to hold the stream", relay.held.is_set)
        # creepctl has written what it was given (stdio may keep a block)
        wait_for("creepctl to write the held bytes",
                 lambda: os.path.exists(part) and os.path.getsize(part) >= HOLD - 64 * 1024)
        if ctl.poll() is not None:
            check(False, "creepctl ended while the stream was held: %r" % (ctl.communicate(),))

        d.kill9()
        relay.release.set()
        so, se = ctl.communicate(timeout=60)
        check(ctl.returncode == 5, "fetch cut by the kill: exit %d, want 5: %r %r" % (ctl.returncode, so, se))
        check("resumes" in se, "creepctl says the same command resumes: %r" % se)
        check(not os.path.exists(out), "an interrupted fetch left %s" % out)
        kept = os.path.getsize(part)
        check(HOLD <= kept < size, "the part holds %d bytes: want at least %d and fewer than %d"
              % (kept, HOLD, size))
        check(("%d bytes kept" % kept) in se, "creepctl names what it kept: %r" % se)

        d.start()  # the same data directory, a new port
        relay.upstream_port = d.port
        ctl = fetch(creepctl, relay, d.token, job_id, out)
        so, se = ctl.communicate(timeout=120)
        check(ctl.returncode == 0, "resumed fetch: exit %d %r %r" % (ctl.returncode, so, se))
        check(("resumed at byte %d" % kept) in so and "sha256 checked" in so, "resumed fetch says: %r" % so)
        ranges = [h for h in relay.heads[1:] if ("range: bytes=%d-" % kept) in h.lower()]
        check(len(relay.heads) == 2 and ranges, "the second fetch asked for bytes=%d-: %r" % (kept, relay.heads))
        check("range:" not in relay.heads[0].lower(), "the first fetch asked for a range: %r" % relay.heads[0])
        check(sha(out) == want, "the resumed file's SHA-256 is not the server's")
        check(not os.path.exists(part), "a finished fetch left %s" % part)
        check_clean_stop(d)
    finally:
        if ctl and ctl.poll() is None:
            ctl.kill()
            ctl.wait()
        if relay:
            relay.release.set()
            relay.close()
        d.cleanup()
        subprocess.run(["rm", "-rf", tmp], check=False)


if __name__ == "__main__":
    main(test)
