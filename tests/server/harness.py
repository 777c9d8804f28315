"""harness: start the real creepd on a free loopback port in a temporary data
directory and talk HTTP to it, for the server integration tests.

Every wait is bounded; a test that hangs fails with the daemon's log.  The
daemon binds port 0 and reports the port it got in DATA_DIR/creepd.lock, so
tests never race for ports.

Every request carries the admin's token (DATA_DIR/admin.token, written by
the daemon's first start) unless token= says otherwise: token=None sends
no Authorization header, token="..." that token.  add_user makes more
users with `creepd user add`.
"""
import http.client
import json
import os
import shutil
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time


class Failure(AssertionError):
    pass


# The default of request()'s token: the admin's.
ADMIN = object()


def check(cond, what):
    if not cond:
        raise Failure(what)


def check_clean_stop(d):
    """The daemon exits 0 on SIGTERM and leaves no temporary files."""
    check(d.stop() == 0, "clean exit\n" + d.log_text())
    check(not d.tmp_files(), "temporary files left: %r" % d.tmp_files())


class Daemon:
    def __init__(self, binary, workers=2, data_dir=None, extra=(), env=None, ssl_context=None):
        self.binary = binary
        self.workers = workers
        self.own_dir = data_dir is None
        self.data_dir = data_dir or tempfile.mkdtemp(prefix="creepd-test-")
        self.extra = list(extra)
        self.env = env
        self.ssl_context = ssl_context  # set: the daemon serves HTTPS (--tls-cert)
        self.proc = None
        self.port = None
        self.log_path = os.path.join(os.path.dirname(os.path.abspath(self.data_dir)),
                                     os.path.basename(self.data_dir) + ".log")
        self.log = None
        self.token = None

    # -- process -------------------------------------------------------
    def start(self, timeout=20.0):
        """Starts the daemon; on failure cleans up (process, own directory)."""
        try:
            return self._start(timeout)
        except BaseException:
            self.cleanup()
            raise

    def _start(self, timeout):
        self.log = open(self.log_path, "ab")
        args = [self.binary, "serve", "--port", "0", "--data-dir", self.data_dir,
                "--workers", str(self.workers)] + self.extra
        self.proc = subprocess.Popen(args, stdout=self.log, stderr=self.log, env=self.env)
        deadline = time.monotonic() + timeout
        lock = os.path.join(self.data_dir, "creepd.lock")
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise Failure("creepd exited with %s at start\n%s" % (self.proc.returncode, self.log_text()))
            info = self._lock_info(lock)
            if info.get("pid") == str(self.proc.pid) and "port" in info:
                self.port = int(info["port"])
                try:
                    if self.get("/v1/health", token=None)[0] == 200:
                        self.token = self.admin_token()
                        return self
                except OSError:
                    pass
            time.sleep(0.02)
        raise Failure("creepd did not come up in %.0f s\n%s" % (timeout, self.log_text()))

    @staticmethod
    def _lock_info(path):
        try:
            with open(path) as f:
                return dict(line.strip().split("=", 1) for line in f if "=" in line)
        except OSError:
            return {}

    def stop(self, sig=signal.SIGTERM, timeout=30.0):
        """Sends sig and waits; returns the exit status."""
        self.proc.send_signal(sig)
        try:
            rc = self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            raise Failure("creepd did not exit within %.0f s of signal %d\n%s" % (timeout, sig, self.log_text()))
        self.log.close()
        return rc

    def kill9(self):
        self.proc.kill()
        self.proc.wait()
        self.log.close()

    def admin_token(self):
        with open(os.path.join(self.data_dir, "admin.token")) as f:
            return f.read().strip()

    def user(self, *args):
        """Runs `creepd user ARGS` on the data directory: (exit status, stdout, stderr)."""
        out = subprocess.run([self.binary, "user", "--data-dir", self.data_dir] + list(args),
                             capture_output=True, text=True, timeout=30)
        return out.returncode, out.stdout, out.stderr

    def add_user(self, name, admin=False):
        """Makes a user and returns its token."""
        rc, out, err = self.user("add", name, *(["--admin"] if admin else []))
        check(rc == 0, "creepd user add %s -> %d: %s" % (name, rc, err))
        return out.strip()

    def log_text(self):
        try:
            with open(self.log_path, "rb") as f:
                return f.read().decode("utf-8", "replace")[-20000:]
        except OSError:
            return ""

    def cleanup(self):
        if self.proc and self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()
        if self.own_dir:
            shutil.rmtree(self.data_dir, ignore_errors=True)
            try:
                os.unlink(self.log_path)
            except OSError:
                pass

    # -- HTTP ----------------------------------------------------------
    def request(self, method, path, body=None, headers=None, timeout=30.0, token=ADMIN):
        """Returns (status, headers dict (lower-case), body bytes)."""
        if self.ssl_context:
            conn = http.client.HTTPSConnection("127.0.0.1", self.port, timeout=timeout,
                                               context=self.ssl_context)
        else:
            conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=timeout)
        try:
            conn.putrequest(method, path, skip_accept_encoding=True)
            hdrs = dict(headers or {})
            token = self.token if token is ADMIN else token
            if token and "Authorization" not in hdrs:
                hdrs["Authorization"] = "Bearer " + token
            if body is not None and "Content-Length" not in hdrs and "Transfer-Encoding" not in hdrs:
                hdrs["Content-Length"] = str(len(body))
            for k, v in hdrs.items():
                conn.putheader(k, v)
            conn.endheaders()
            if body is not None:
                conn.send(body)
            resp = conn.getresponse()
            data = resp.read()
            return resp.status, {k.lower(): v for k, v in resp.getheaders()}, data
        finally:
            conn.close()

    def get(self, path, token=ADMIN):
        status, headers, data = self.request("GET", path, token=token)
        return status, (json.loads(data) if data and headers.get("content-type", "").startswith("application/json") else data), headers

    def post_json(self, obj, path="/v1/jobs", token=ADMIN):
        body = json.dumps(obj).encode()
        status, headers, data = self.request("POST", path, body, {"Content-Type": "application/json"},
                                             token=token)
        return status, json.loads(data), headers

    def delete(self, path, token=ADMIN):
        status, headers, data = self.request("DELETE", path, token=token)
        return status, json.loads(data), headers

    def submit(self, params=None, token=ADMIN, **top):
        spec = {"kind": top.pop("kind", "selftest")}
        if params is not None:
            spec["params"] = params
        spec.update(top)
        status, job, _ = self.post_json(spec, token=token)
        check(status == 201, "submit %r -> %d %r" % (spec, status, job))
        return job

    def job(self, job_id, token=ADMIN):
        status, job, _ = self.get("/v1/jobs/%d" % job_id, token=token)
        check(status == 200, "GET job %d -> %d" % (job_id, status))
        return job

    def wait_state(self, job_id, states, timeout=30.0):
        states = (states,) if isinstance(states, str) else tuple(states)
        deadline = time.monotonic() + timeout
        while True:
            job = self.job(job_id)
            if job["state"] in states:
                return job
            if time.monotonic() > deadline:
                raise Failure("job %d still %s (want %s) after %.0f s\n%s" % (
                    job_id, job["state"], states, timeout, self.log_text()))
            time.sleep(0.02)

    def wait_until(self, what, fn, timeout=30.0):
        deadline = time.monotonic() + timeout
        while True:
            value = fn()
            if value:
                return value
            if time.monotonic() > deadline:
                raise Failure("timed out waiting for %s\n%s" % (what, self.log_text()))
            time.sleep(0.02)

    # -- the store, read directly --------------------------------------
    def db_path(self):
        return os.path.join(self.data_dir, "creepd.db")

    def sql(self, query, args=()):
        db = sqlite3.connect("file:%s?mode=ro" % self.db_path(), uri=True, timeout=10)
        try:
            return db.execute(query, args).fetchall()
        finally:
            db.close()

    def sqlite3_shell(self, query):
        out = subprocess.run(["sqlite3", self.db_path(), query], capture_output=True, text=True, timeout=30)
        check(out.returncode == 0, "sqlite3 %r failed: %s" % (query, out.stderr))
        return out.stdout

    def tmp_files(self):
        found = []
        for root, _dirs, files in os.walk(self.data_dir):
            found += [os.path.join(root, f) for f in files if ".tmp." in f]
        return found


def with_daemon(binary, body, **daemon_args):
    """body(d) against a fresh daemon (Daemon's arguments), which must then
    stop cleanly; the daemon and its directory are cleaned up either way."""
    d = Daemon(binary, **daemon_args)
    try:
        d.start()
        body(d)
        check_clean_stop(d)
    finally:
        d.cleanup()


def main(test_fn):
    """Runs test_fn(binary) with the creepd binary named on the command line."""
    if len(sys.argv) < 2:
        print("usage: %s CREEPD_BINARY" % sys.argv[0], file=sys.stderr)
        sys.exit(2)
    try:
        test_fn(sys.argv[1], *sys.argv[2:])
    except Failure as e:
        print("FAIL: %s" % e, file=sys.stderr)
        sys.exit(1)
    print("%s: ok" % os.path.basename(sys.argv[0]))
