#!/usr/bin/python3
"""contract_prism_proxy: creepd's answers against schemas/openapi.yaml.

Starts the real creepd (one worker, a temporary data directory, a free
loopback port) and two Prism proxies in front of it, built from the OpenAPI
document:

* strict (`prism proxy --errors`): every request the document allows, the
  error answers included (404, 409, 413, 422).  Prism checks each request and
  each answer; a violation turns the answer into Prism's own problem+json
  (422 for the request, 500 for the response) and is logged.  A case passes
  only when the daemon's own status comes back with no violation.
* lenient (`prism proxy`, no --errors): requests that break the document on
  purpose (malformed JSON 400, wrong content type 415, wrong method 405, ids
  that are not ids 404, bad query values 422).  Prism forwards them and lists
  violations in the `sl-violations` header; request-side ones are the point,
  any response-side one fails.  The error envelope is also checked here
  against the document's Error schema (Prism does not check answers to
  methods the document does not list).

At the end both Prism logs are scanned: any response violation fails, and in
the strict log any violation at all.  Prints one line per case and
"N passed, M failed".
"""

import argparse
import http.client
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time

import jsonschema
import yaml

# A job that finishes in well under a second: a small flux_fit.
FAST_SPEC = {
    "kind": "flux_fit",
    "name": "contract-fast",
    "params": {"S": [0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9],
               "q": [1.1e-5, 1.3e-5, 1.9e-5, 2.6e-5, 3.7e-5, 5.2e-5, 8.8e-5,
                     4.0e-4, 1.8e-3, 5.5e-3]},
}
# A job that keeps the single worker busy for seconds (cancelled by the test).
# (ocr-fig5 on 4000 cells with the explicit scheme: hours of steps.)
SLOW_SPEC = {
    "kind": "landscape",
    "name": "contract-slow",
    "preset": "ocr-fig5",
    "params": {"cells": 4000, "scheme": "explicit"},
}


# A small DEM sweep (200 grains, two angles, about a second): its progress
# (per-angle entries), result and HDF5 go through the proxies.
SWEEP_SPEC = {
    "kind": "dem_sweep",
    "name": "contract-sweep",
    "params": {"grains": {"count": 200, "diameter_m": [0.0026, 0.0042]},
               "box": {"L_x_d": 8, "L_y_d": 4},
               "contact": {"E_Pa": 5e6, "damping": "tsuji"},
               "prepare": {"settle_s": 0.12}, "timestep_s": 6e-6, "skin_m": 0.001,
               "theta_deg": [10, 35], "run_steps": 3000, "average_last_steps": 1500,
               "samples": 20, "blocks": 5, "bins": 10, "seed": 3},
}


# The admin's bearer token (DATA_DIR/admin.token, written by the daemon's
# first start), sent with every request unless a case sets its own
# Authorization header, or None to send none.
TOKEN = None
# A user who is not an admin (`creepd user add`), for the 403 and 404 cases.
USER_TOKEN = None
# `creepd user ...` on the daemon's data directory (the quota cases).
USER_CMD = None


def with_token(headers):
    h = dict(headers or {})
    if "Authorization" not in h and TOKEN:
        h["Authorization"] = "Bearer " + TOKEN
    return {k: v for k, v in h.items() if v is not None}


def lattice_packing(n=3, d=0.003):
    """A LAMMPS data file: n^3 grains on a cubic lattice, the bottom layer
    frozen (type 2)."""
    atoms, vel, gid = [], [], 0
    for k in range(n):
        for j in range(n):
            for i in range(n):
                gid += 1
                atoms.append(f"{gid} {2 if k == 0 else 1} {d!r} 2500.0 {(i + .5) * d!r} "
                             f"{(j + .5) * d!r} {(k + .5) * d!r} 0 0 0")
                vel.append(f"{gid} 0 0 0 0 0 0")
    head = [f"contract lattice", "", f"{gid} atoms", "2 atom types", "",
            f"0 {n * d!r} xlo xhi", f"0 {n * d!r} ylo yhi", f"0 {(n + 2) * d!r} zlo zhi", "",
            "Atoms # sphere", ""]
    return ("\n".join(head + atoms + ["", "Velocities", ""] + vel) + "\n").encode()


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Runner:
    def __init__(self, spec_path):
        with open(spec_path) as f:
            self.doc = yaml.safe_load(f)
        with open(spec_path, "rb") as f:
            self.doc_bytes = f.read()  # what GET /v1/openapi.yaml serves
        self.passed = 0
        self.failed = 0
        self.strict_port = None
        self.lenient_port = None
        self.daemon_port = None

    # -- checks ------------------------------------------------------------

    def record(self, name, problems):
        if problems:
            self.failed += 1
            print(f"FAIL {name}")
            for p in problems:
                print(f"     {p}")
        else:
            self.passed += 1
            print(f"ok   {name}")

    def schema_errors(self, ref, value):
        """Errors of value against a components/schemas entry."""
        schema = {"$schema": "https://json-schema.org/draft/2020-12/schema",
                  "$ref": f"#/components/schemas/{ref}",
                  "components": self.doc["components"]}
        validator = jsonschema.Draft202012Validator(schema)
        return [f"{ref} schema: {e.message} at {list(e.absolute_path)}"
                for e in validator.iter_errors(value)]

    # -- HTTP --------------------------------------------------------------

    @staticmethod
    def request(port, method, path, body=None, ctype="application/json",
                headers=None, timeout=60):
        conn = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
        h = with_token(headers)
        if body is not None:
            if not isinstance(body, (bytes, bytearray)):
                body = json.dumps(body).encode()
            if ctype:
                h["Content-Type"] = ctype
        conn.request(method, path, body=body, headers=h)
        resp = conn.getresponse()
        data = resp.read()
        out = (resp.status, {k.lower(): v for k, v in resp.getheaders()}, data)
        conn.close()
        return out

    def strict(self, name, method, path, want, body=None, ctype="application/json",
               check=None, headers=None):
        """A request the document allows, through the --errors proxy."""
        status, headers, data = self.request(self.strict_port, method, path, body, ctype, headers)
        problems = []
        if "sl-violations" in headers:
            problems.append(f"violations: {headers['sl-violations']}")
        if headers.get("content-type", "").startswith("application/problem+json"):
            problems.append(f"Prism answered for the daemon: {data[:400]!r}")
        if status != want:
            problems.append(f"status {status}, want {want}: {data[:300]!r}")
        parsed = None
        if not problems and headers.get("content-type", "").startswith("application/json"):
            try:
                parsed = json.loads(data)
            except ValueError as e:
                problems.append(f"body is not JSON: {e}")
        if not problems and want >= 400:
            problems += self.schema_errors("Error", parsed)
        if not problems and check:
            problems += check(parsed, headers, data) or []
        self.record(f"{method} {path[:70]} -> {want}  ({name})", problems)
        return parsed, headers, data

    def lenient(self, name, method, path, want, body=None, ctype="application/json",
                field=None, allow=False, prism_sees_it=True, headers=None):
        """A request that breaks the document on purpose, through the plain
        proxy: the daemon's answer must still be the documented error."""
        status, headers, data = self.request(self.lenient_port, method, path, body, ctype, headers)
        problems = []
        violations = json.loads(headers.get("sl-violations", "[]"))
        for v in violations:
            if v.get("location", [""])[0] == "response":
                problems.append(f"response violation: {v}")
        if prism_sees_it and not any(v.get("location", [""])[0] == "request" for v in violations):
            problems.append("Prism saw no request violation: the case does not test what it says")
        if status != want:
            problems.append(f"status {status}, want {want}: {data[:300]!r}")
        try:
            env = json.loads(data)
            problems += self.schema_errors("Error", env)
            if field is not None and env.get("error", {}).get("field") != field:
                problems.append(f"error.field {env.get('error', {}).get('field')!r}, want {field!r}")
        except ValueError as e:
            problems.append(f"body is not JSON: {e}: {data[:200]!r}")
        if allow and not headers.get("allow"):
            problems.append("405 without an Allow header")
        self.record(f"{method} {path[:70]} -> {want}  ({name}, request off-contract)", problems)

    @staticmethod
    def request_expect(port, method, path, body, ctype):
        """A request with `Expect: 100-continue`, as curl sends large bodies:
        the daemon may refuse (413) before the body is sent, where a plain
        upload would meet a closed connection."""
        if not isinstance(body, (bytes, bytearray)):
            body = json.dumps(body).encode()
        with socket.create_connection(("127.0.0.1", port), timeout=60) as s:
            auth = "".join(f"{k}: {v}\r\n" for k, v in with_token({}).items())
            s.sendall((f"{method} {path} HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: {ctype}\r\n{auth}"
                       f"Content-Length: {len(body)}\r\nExpect: 100-continue\r\n"
                       "Connection: close\r\n\r\n").encode())
            f = s.makefile("rb")

            def head():
                status = int(f.readline().split()[1])
                headers = {}
                for line in iter(f.readline, b"\r\n"):
                    k, _, v = line.decode().partition(":")
                    headers[k.strip().lower()] = v.strip()
                return status, headers

            status, headers = head()
            if status == 100:
                s.sendall(body)
                status, headers = head()
            return status, headers, f.read(int(headers.get("content-length", 0)))

    def direct(self, name, method, path, want, body=None, ctype="application/json", check=None,
               expect_continue=False):
        """Straight to the daemon, for what Prism cannot carry (it reads
        bodies as text, and an early 413 breaks its upload): the answer is
        checked against the document here."""
        if expect_continue:
            status, headers, data = self.request_expect(self.daemon_port, method, path, body, ctype)
        else:
            status, headers, data = self.request(self.daemon_port, method, path, body, ctype)
        problems = []
        if status != want:
            problems.append(f"status {status}, want {want}: {data[:300]!r}")
        responses = self.doc["paths"][self.template(path)][method.lower()]["responses"]
        if str(want) not in responses:
            problems.append(f"status {want} is not documented for {method} {self.template(path)}")
        if not problems and want >= 400:
            try:
                problems += self.schema_errors("Error", json.loads(data))
            except ValueError as e:
                problems.append(f"body is not JSON: {e}")
        if not problems and check:
            problems += check(None, headers, data) or []
        self.record(f"{method} {path[:70]} -> {want}  ({name}, direct)", problems)

    @staticmethod
    def template(path):
        def segment(p):
            if p.isdigit():
                return "{id}"
            if p.startswith("pk-"):  # packing ids: pk-0001, pk-0001.h5
                return "{id}.h5" if p.endswith(".h5") else "{id}"
            return p
        return "/".join(segment(p) for p in path.split("?")[0].split("/"))

    # -- job helpers -------------------------------------------------------

    def wait_state(self, job_id, states, timeout_s=120):
        """Polls through the strict proxy (each poll is checked too, but
        recorded once) until the job is in one of states."""
        deadline = time.time() + timeout_s
        while time.time() < deadline:
            status, headers, data = self.request(self.strict_port, "GET", f"/v1/jobs/{job_id}")
            if status != 200 or "sl-violations" in headers:
                self.record(f"poll job {job_id}", [f"status {status}: {data[:300]!r} "
                                                   f"{headers.get('sl-violations', '')}"])
                return None
            job = json.loads(data)
            if job["state"] in states:
                return job
            time.sleep(0.1)
        self.record(f"poll job {job_id}", [f"not {states} within {timeout_s} s"])
        return None


def h5_check(_, headers, data):
    """The HDF5 file whole: its signature, Content-Length and SHA-256."""
    import hashlib
    problems = []
    if data[:8] != b"\x89HDF\r\n\x1a\n":
        problems.append("no HDF5 signature")
    if int(headers.get("content-length", -1)) != len(data):
        problems.append(f"Content-Length {headers.get('content-length')} but {len(data)} bytes")
    if headers.get("x-content-sha256") != hashlib.sha256(data).hexdigest():
        problems.append("X-Content-SHA256 does not match the bytes")
    return problems


def job_check(kind=None, state=None):
    def check(job, headers, data):
        problems = []
        if kind and job.get("kind") != kind:
            problems.append(f"kind {job.get('kind')!r}, want {kind!r}")
        if state and job.get("state") not in (state if isinstance(state, tuple) else (state,)):
            problems.append(f"state {job.get('state')!r}, want {state!r}")
        return problems
    return check


def created_check(kind):
    def check(job, headers, data):
        problems = job_check(kind)(job, headers, data)
        if headers.get("location") != f"/v1/jobs/{job.get('id')}":
            problems.append(f"Location {headers.get('location')!r}")
        return problems
    return check


def www_check(_, headers, data):
    return [] if headers.get("www-authenticate", "").startswith("Bearer") else \
        [f"WWW-Authenticate {headers.get('www-authenticate')!r}"]


def drive_auth(r, fid):
    """Tokens and owners: 401, 403 and another user's job as 404."""
    user = {"Authorization": "Bearer " + USER_TOKEN}
    wrong = {"Authorization": "Bearer creepd_" + "0" * 64}
    r.strict("unknown token", "GET", "/v1/jobs", 401, headers=wrong, check=www_check)
    r.strict("unknown token, job", "GET", f"/v1/jobs/{fid}", 401, headers=wrong, check=www_check)
    r.strict("metrics as a user", "GET", "/metrics", 403, headers=user)
    r.strict("owner= as a user", "GET", "/v1/jobs?owner=admin", 403, headers=user)
    r.strict("another user's job", "GET", f"/v1/jobs/{fid}", 404, headers=user)
    r.strict("another user's result", "GET", f"/v1/jobs/{fid}/result", 404, headers=user)
    r.strict("cancel another user's job", "DELETE", f"/v1/jobs/{fid}", 404, headers=user)
    r.strict("a user's own list", "GET", "/v1/jobs", 200, headers=user,
             check=lambda v, h, d: [] if v["jobs"] == [] else [f"jobs {v['jobs']}"])
    r.lenient("no token", "GET", "/v1/jobs", 401, headers={"Authorization": None})
    r.lenient("no token, submit", "POST", "/v1/jobs", 401, body=FAST_SPEC,
              headers={"Authorization": None})
    r.lenient("token in the query", "GET", "/v1/jobs?access_token=" + USER_TOKEN, 401,
              prism_sees_it=False)


def retry_check(_, headers, data):
    got = headers.get("retry-after", "")
    return [] if got.isdigit() and int(got) >= 1 else [f"Retry-After {got!r}"]


def drive_exports(r, fid):
    """HEAD and byte ranges of result.h5, the CSV export and the served
    document (issue 17), on the finished flux_fit job fid."""
    h5 = f"/v1/jobs/{fid}/result.h5"
    r.strict("HEAD result.h5", "HEAD", h5, 200,
             check=lambda v, h, d: [] if h.get("accept-ranges") == "bytes" and d == b""
             else [f"Accept-Ranges {h.get('accept-ranges')!r}, {len(d)} bytes"])
    r.strict("result.h5 first bytes", "GET", h5, 206, headers={"Range": "bytes=0-7"},
             # (Prism re-encodes binary bodies as text: the bytes are checked in server.exports)
             check=lambda v, h, d: [] if d.endswith(b"HDF\r\n\x1a\n") and h.get("content-range", "").startswith("bytes 0-7/")
             else [f"{d!r} {h.get('content-range')!r}"])
    r.strict("result.h5 last bytes", "GET", h5, 206, headers={"Range": "bytes=-4"})
    r.strict("HEAD result.h5 range", "HEAD", h5, 206, headers={"Range": "bytes=1-2"})
    r.strict("result.h5 range past the end", "GET", h5, 416, headers={"Range": "bytes=999999999-"},
             check=lambda v, h, d: [] if v["error"]["field"] == "Range" and h.get("content-range", "").startswith("bytes */")
             else [f"{v} {h.get('content-range')!r}"])
    r.strict("summaries as CSV", "GET", f"/v1/jobs/{fid}/result.csv?table=summaries", 200,
             check=lambda v, h, d: [] if d.startswith(b"job_id,") and d.count(b"\r\n") == 2
             else [f"{d[:200]!r}"])
    r.strict("HEAD CSV", "HEAD", f"/v1/jobs/{fid}/result.csv?table=summaries", 200)
    r.strict("CSV of an unknown table", "GET", f"/v1/jobs/{fid}/result.csv?table=bins", 404,
             check=lambda v, h, d: [] if v["error"].get("field") == "table" else [f"{v}"])
    r.strict("CSV angles of a flux_fit", "GET", f"/v1/jobs/{fid}/result.csv?table=angles", 409,
             check=lambda v, h, d: [] if "flux_fit job has no angles" in v["error"]["message"] else [f"{v}"])
    r.strict("CSV of unknown job", "GET", "/v1/jobs/987654321/result.csv?table=summaries", 404)
    r.lenient("CSV without a table", "GET", f"/v1/jobs/{fid}/result.csv", 422, field="table")
    r.strict("final.data of a flux_fit", "GET", f"/v1/jobs/{fid}/final.data?theta_deg=20", 409)
    r.strict("final.dump of unknown job", "GET", "/v1/jobs/987654321/final.dump?theta_deg=20", 404)
    r.lenient("final.data without theta", "GET", f"/v1/jobs/{fid}/final.data", 422, field="theta_deg")
    r.strict("the API document", "GET", "/v1/openapi.yaml", 200,
             check=lambda v, h, d: [] if d == r.doc_bytes else ["not schemas/openapi.yaml"])


def drive_users(r):
    """/v1/users: admins only; add, one, a new token, revoke."""
    user = {"Authorization": "Bearer " + USER_TOKEN}
    r.strict("users as a user", "GET", "/v1/users", 403, headers=user)
    r.strict("list users", "GET", "/v1/users", 200)
    made, _, _ = r.strict("add a user", "POST", "/v1/users", 201, body={"name": "zoe"})
    r.strict("add a taken name", "POST", "/v1/users", 409, body={"name": "zoe"})
    r.lenient("add a bad name", "POST", "/v1/users", 422, body={"name": "zoe", "shell": "sh"})
    r.strict("one user", "GET", "/v1/users/zoe", 200)
    r.strict("a new token", "POST", "/v1/users/zoe/token", 200)
    r.strict("revoke", "DELETE", "/v1/users/zoe", 200)
    r.strict("unknown user", "GET", "/v1/users/nobody", 404)


def drive_quota(r):
    """A quota's 429 with Retry-After and the limit named (alice, one
    submission a minute), then her limits back to the config's."""
    user = {"Authorization": "Bearer " + USER_TOKEN}
    subprocess.run(USER_CMD + ["set", "alice", "submissions_per_minute=1"], check=True,
                   capture_output=True)
    job, _, _ = r.strict("alice's first in a minute", "POST", "/v1/jobs", 201, body=FAST_SPEC,
                         headers=user)
    r.strict("alice over submissions_per_minute", "POST", "/v1/jobs", 429, body=FAST_SPEC,
             headers=user, check=retry_check)
    subprocess.run(USER_CMD + ["set", "alice", "submissions_per_minute=default"], check=True,
                   capture_output=True)
    if job and r.wait_state(job["id"], ("succeeded",)):
        r.strict("purge alice's job", "DELETE", f"/v1/jobs/{job['id']}?purge=true", 200,
                 headers=user)
        r.strict("a purged job", "GET", f"/v1/jobs/{job['id']}", 404, headers=user)


def drive_web(r, fid):
    """The web page's files and its endpoints (docs/web.md).  The event
    stream never ends, so only its refusals go through Prism; its stream is
    tested in tests/server/test_events.py."""
    r.strict("summary", "GET", f"/v1/jobs/{fid}/summary", 200,
             check=lambda v, h, d: [] if b"flux_fit" in d or b"glassy" in d else [f"summary {d[:200]!r}"])
    r.strict("summary of a missing job", "GET", "/v1/jobs/999999/summary", 404)
    r.strict("page", "GET", "/", 200, headers={"Authorization": None},
             check=lambda v, h, d: [] if b"/web/app.js" in d else ["no app.js in the page"])
    for f in ("app.js", "style.css", "chart.js"):
        r.strict(f"page file {f}", "GET", f"/web/{f}", 200)
    r.lenient("a file the page does not have", "GET", "/web/passwd", 404)
    r.lenient("events without a token", "GET", "/v1/events", 401, headers={"Authorization": None})


def drive(r, tmp):
    """Every endpoint, in an order that produces each state it needs."""
    # system endpoints
    r.strict("health", "GET", "/v1/health", 200)
    r.strict("version", "GET", "/v1/version", 200,
             check=lambda v, h, d: [] if "landscape" in v["kinds"] else ["landscape not in kinds"])
    r.strict("metrics", "GET", "/metrics", 200,
             check=lambda v, h, d: [] if b"creepd_" in d else ["no creepd_ metric"])

    # a job that succeeds, its result in both forms, and a reuse of it
    fast, _, _ = r.strict("submit", "POST", "/v1/jobs", 201, body=FAST_SPEC,
                          check=created_check("flux_fit"))
    if not fast:
        return
    done = r.wait_state(fast["id"], ("succeeded", "failed", "cancelled"))
    if not done or done["state"] != "succeeded":
        r.record("fast job succeeds", [f"job: {done}"])
        return
    fid = fast["id"]
    r.strict("job", "GET", f"/v1/jobs/{fid}", 200, check=job_check("flux_fit", "succeeded"))
    r.strict("result", "GET", f"/v1/jobs/{fid}/result", 200,
             check=lambda v, h, d: [] if v.get("job_id") == fid else [f"job_id {v.get('job_id')}"])
    r.strict("result.h5", "GET", f"/v1/jobs/{fid}/result.h5", 200,
             check=lambda v, h, d: [] if h.get("content-type") == "application/x-hdf5"
             else [f"content-type {h.get('content-type')!r}"])
    r.direct("result.h5 bytes", "GET", f"/v1/jobs/{fid}/result.h5", 200, check=h5_check)
    r.strict("reuse", "POST", "/v1/jobs", 201, body=dict(FAST_SPEC, reuse=True),
             check=lambda v, h, d: [] if v.get("reused_from") == fid and v.get("state") == "succeeded"
             else [f"reused_from {v.get('reused_from')}, state {v.get('state')}"])
    r.strict("cancel a finished job", "DELETE", f"/v1/jobs/{fid}", 409)
    drive_web(r, fid)
    drive_auth(r, fid)
    drive_quota(r)
    drive_users(r)
    drive_exports(r, fid)

    # a running job keeps the one worker busy; a second one waits queued
    slow, _, _ = r.strict("submit slow", "POST", "/v1/jobs", 201, body=SLOW_SPEC,
                          check=created_check("landscape"))
    queued, _, _ = r.strict("submit behind it", "POST", "/v1/jobs", 201,
                            body=dict(FAST_SPEC, name="contract-queued", priority=-5),
                            check=created_check("flux_fit"))
    if slow and queued:
        running = r.wait_state(slow["id"], ("running", "succeeded", "failed", "cancelled"))
        if running and running["state"] != "running":
            r.record("slow job is still running", [f"state {running['state']}: make SLOW_SPEC slower"])
        qid = queued["id"]
        r.strict("queued job", "GET", f"/v1/jobs/{qid}", 200, check=job_check("flux_fit", "queued"))
        r.strict("queued job's place", "GET", f"/v1/jobs/{qid}", 200,
                 check=lambda v, h, d: [] if v["queue_position"] == 1 else [f"queue_position {v['queue_position']}"])
        r.strict("result of a queued job", "GET", f"/v1/jobs/{qid}/result", 409)
        r.strict("result.h5 of a queued job", "GET", f"/v1/jobs/{qid}/result.h5", 409)
        r.strict("cancel queued", "DELETE", f"/v1/jobs/{qid}", 200, check=job_check(state="cancelled"))
        r.strict("cancel it again", "DELETE", f"/v1/jobs/{qid}", 409)
        r.strict("result of a cancelled job", "GET", f"/v1/jobs/{qid}/result", 409)
        r.strict("cancel running", "DELETE", f"/v1/jobs/{slow['id']}", 200,
                 check=job_check(state=("running", "cancelled")))
        gone = r.wait_state(slow["id"], ("cancelled", "succeeded", "failed"), timeout_s=30)
        r.record("running job ends cancelled",
                 [] if gone and gone["state"] == "cancelled" else [f"job: {gone and gone['state']}"])

    # an array submission: the second waits for the first; a refused one
    batch, _, _ = r.strict("submit an array", "POST", "/v1/jobs", 201,
                           body=[dict(FAST_SPEC, name="contract-first"),
                                 dict(FAST_SPEC, name="contract-after", after=[{"array_index": 0}])],
                           check=lambda v, h, d: [] if len(v["jobs"]) == 2 and
                           v["jobs"][1]["after"] == [v["jobs"][0]["id"]] else [f"jobs {v.get('jobs')}"])
    if batch:
        last = r.wait_state(batch["jobs"][1]["id"], ("succeeded", "failed", "cancelled"))
        r.record("the dependent job succeeds after its parent",
                 [] if last and last["state"] == "succeeded" else [f"job: {last}"])
    r.strict("an array with one bad spec", "POST", "/v1/jobs", 422,
             body=[FAST_SPEC, {"kind": "flux_fit", "params": {"S": "steep"}}],
             check=lambda v, h, d: [] if v["error"]["field"].startswith("[1].params") else [f"field {v['error']}"])
    r.strict("a dependency cycle", "POST", "/v1/jobs", 422,
             body=[dict(FAST_SPEC, after=[{"array_index": 1}]), dict(FAST_SPEC, after=[{"array_index": 0}])],
             check=lambda v, h, d: [] if v["error"]["field"] == "[0].after" else [f"field {v['error']}"])
    r.strict("list by name prefix and time", "GET",
             "/v1/jobs?name=contract-f&created_after=2000-01-01T00:00:00Z&created_before=2999-01-01T00:00:00.5Z",
             200, check=lambda v, h, d: [] if v["jobs"] and all(j["name"].startswith("contract-f") for j in v["jobs"])
             else [f"names {[j['name'] for j in v['jobs']]}"])
    r.lenient("a bad time", "GET", "/v1/jobs?created_after=yesterday", 422, field="created_after")

    # listing and paging
    r.strict("list", "GET", "/v1/jobs", 200,
             check=lambda v, h, d: [] if len(v["jobs"]) >= 4 else [f"{len(v['jobs'])} jobs"])
    r.strict("list by state", "GET", "/v1/jobs?state=cancelled", 200,
             check=lambda v, h, d: [] if v["jobs"] and all(j["state"] == "cancelled" for j in v["jobs"])
             else ["not only cancelled jobs"])
    page, _, _ = r.strict("list page 1", "GET", "/v1/jobs?kind=flux_fit&limit=1", 200,
                          check=lambda v, h, d: [] if len(v["jobs"]) == 1 and v["next_cursor"]
                          else ["want one job and a cursor"])
    if page and page.get("next_cursor"):
        import urllib.parse
        cur = urllib.parse.quote(page["next_cursor"], safe="")
        r.strict("list page 2", "GET", f"/v1/jobs?kind=flux_fit&limit=1&cursor={cur}", 200,
                 check=lambda v, h, d: [] if v["jobs"] and v["jobs"][0]["id"] < page["jobs"][0]["id"]
                 else ["page 2 is not older than page 1"])

    # errors the document allows the request for
    r.strict("unknown job", "GET", "/v1/jobs/987654321", 404)
    r.strict("cancel unknown job", "DELETE", "/v1/jobs/987654321", 404)
    r.strict("result of unknown job", "GET", "/v1/jobs/987654321/result", 404)
    r.strict("result.h5 of unknown job", "GET", "/v1/jobs/987654321/result.h5", 404)
    r.strict("bad params", "POST", "/v1/jobs", 422, body={"kind": "landscape", "preset": "ocr-fig5", "params": {"cells": -5}},
             check=lambda v, h, d: [] if v["error"].get("field") == "params.cells"
             else [f"field {v['error'].get('field')!r}"])
    r.strict("unknown kind", "POST", "/v1/jobs", 422, body={"kind": "no_such_kind", "params": {}},
             check=lambda v, h, d: [] if v["error"].get("field") == "kind"
             else [f"field {v['error'].get('field')!r}"])
    big = {"kind": "flux_fit", "params": {"S": [0.5] * 1200000}}  # about 6 MB of JSON
    r.direct("oversized body", "POST", "/v1/jobs", 413, body=big, expect_continue=True)

    # requests off the contract on purpose
    # (Prism does not parse a body it cannot read, so it flags nothing here)
    r.lenient("malformed JSON", "POST", "/v1/jobs", 400, body=b'{"kind": "landscape",',
              prism_sees_it=False)
    r.lenient("wrong content type", "POST", "/v1/jobs", 415, body=b"kind=landscape", ctype="text/plain")
    r.lenient("wrong method", "PUT", "/v1/jobs", 405, body={"kind": "landscape"}, allow=True)
    r.lenient("wrong method", "POST", "/v1/health", 405, body={}, allow=True)
    r.lenient("wrong method", "PATCH", f"/v1/jobs/{fid}", 405, body={}, allow=True)
    r.lenient("id not a number", "GET", "/v1/jobs/abc", 404)
    r.lenient("id zero", "GET", "/v1/jobs/0", 404)
    r.lenient("path trick in id", "GET", "/v1/jobs/..%2F..%2Fetc%2Fpasswd", 404)
    r.lenient("limit out of range", "GET", "/v1/jobs?limit=0", 422, field="limit")
    r.lenient("unknown state", "GET", "/v1/jobs?state=done", 422, field="state")
    r.lenient("unknown submission key", "POST", "/v1/jobs", 422,
              body={"kind": "landscape", "params": {}, "colour": "red"}, field="colour")
    drive_packings(r)
    drive_sweep(r)


def packing_check(source):
    def check(v, headers, data):
        problems = []
        if v.get("source") != source or v.get("grains") != 27 or v.get("mobile_grains") != 18:
            problems.append(f"packing {v}")
        if headers.get("location") not in (None, f"/v1/packings/{v.get('id')}"):
            problems.append(f"Location {headers.get('location')!r}")
        return problems
    return check


def drive_packings(r):
    """Upload (LAMMPS text through the proxy; HDF5 is binary, so direct),
    describe, download, and the packing errors."""
    body = lattice_packing()
    pk, _, _ = r.strict("upload packing", "POST", "/v1/packings", 201, body=body,
                        ctype="application/x-lammps-data", check=packing_check("upload"))
    extra, _, _ = r.strict("upload packing as text/plain", "POST", "/v1/packings", 201,
                           body=body, ctype="text/plain", check=packing_check("upload"))
    if extra:
        r.strict("delete packing", "DELETE", f"/v1/packings/{extra['id']}", 200)
        r.strict("deleted packing", "GET", f"/v1/packings/{extra['id']}", 404)
    if not pk:
        return
    pid = pk["id"]
    r.strict("packing", "GET", f"/v1/packings/{pid}", 200, check=packing_check("upload"))
    r.strict("packing.h5", "GET", f"/v1/packings/{pid}.h5", 200,
             check=lambda v, h, d: [] if h.get("content-type") == "application/x-hdf5"
             else [f"content-type {h.get('content-type')!r}"])
    r.direct("packing.h5 bytes", "GET", f"/v1/packings/{pid}.h5", 200, check=h5_check)
    _, _, h5 = r.request(r.daemon_port, "GET", f"/v1/packings/{pid}.h5")
    r.direct("upload HDF5 packing", "POST", "/v1/packings", 201, body=h5, ctype="application/x-hdf5")
    r.strict("unknown packing", "GET", "/v1/packings/pk-987654", 404)
    r.strict("unknown packing.h5", "GET", "/v1/packings/pk-987654.h5", 404)
    r.strict("not a packing", "POST", "/v1/packings", 422, body=b"hello\n",
             ctype="application/x-lammps-data",
             check=lambda v, h, d: [] if v["error"].get("field") == "body"
             else [f"field {v['error'].get('field')!r}"])
    r.direct("oversized packing", "POST", "/v1/packings", 413, body=b"1 atoms\n" * (9 << 20),
             ctype="text/plain", expect_continue=True)
    r.lenient("packing as JSON", "POST", "/v1/packings", 415, body={"atoms": []})
    r.lenient("list packings", "GET", "/v1/packings", 405, allow=True)
    r.lenient("packing id not canonical", "GET", "/v1/packings/pk-1", 404)
    r.lenient("path trick in packing id", "GET", "/v1/packings/..%2F..%2Fcreepd.db", 404)


def drive_sweep(r):
    """A dem_sweep: submitted, polled while running (progress.angles checked
    against the document on every poll), its result and HDF5, a bad one and
    two refused presets."""
    status, _, data = r.request(r.daemon_port, "GET", "/v1/version")
    if "dem_sweep" not in json.loads(data)["kinds"]:
        r.record("dem_sweep (not built into this creepd: skipped)", [])
        return
    r.strict("bad sweep", "POST", "/v1/jobs", 422,
             body={"kind": "dem_sweep", "params": dict(SWEEP_SPEC["params"], theta_deg=[20, 60])},
             check=lambda v, h, d: [] if v["error"].get("field") == "params.theta_deg[1]"
             else [f"field {v['error'].get('field')!r}"])
    # presets: an unknown name, and the paper's system over the default cost limit
    r.strict("unknown sweep preset", "POST", "/v1/jobs", 422,
             body={"kind": "dem_sweep", "preset": "paper"},
             check=lambda v, h, d: [] if v["error"].get("field") == "preset" and
             "paper-fig2-small" in v["error"]["message"] else [f"error {v['error']!r}"])
    r.strict("paper-fig2 preset over the cost limit", "POST", "/v1/jobs", 422,
             body={"kind": "dem_sweep", "preset": "paper-fig2"},
             check=lambda v, h, d: [] if v["error"].get("field") == "params" and
             "estimated cost" in v["error"]["message"] else [f"error {v['error']!r}"])
    job, _, _ = r.strict("submit sweep", "POST", "/v1/jobs", 201, body=SWEEP_SPEC,
                         check=created_check("dem_sweep"))
    if not job:
        return
    jid = job["id"]
    done = r.wait_state(jid, ("succeeded", "failed", "cancelled"), timeout_s=300)
    if not done or done["state"] != "succeeded":
        r.record("sweep succeeds", [f"job: {done and (done['state'], done['error'])}"])
        return
    r.strict("sweep job", "GET", f"/v1/jobs/{jid}", 200,
             check=lambda v, h, d: [] if len(v["progress"].get("angles", [])) == 2
             else [f"progress {v['progress']}"])
    r.strict("sweep result", "GET", f"/v1/jobs/{jid}/result", 200,
             check=lambda v, h, d: [] if v.get("kind") == "dem_sweep" and len(v.get("angles", [])) == 2
             and v.get("packing_id") else ["result without two angles or packing_id"])
    r.direct("sweep result.h5 bytes", "GET", f"/v1/jobs/{jid}/result.h5", 200, check=h5_check)
    # the angles' final states as LAMMPS files (issue 17)
    r.strict("final.data", "GET", f"/v1/jobs/{jid}/final.data?theta_deg=10", 200,
             check=lambda v, h, d: [] if b"Atoms # sphere" in d else [f"{d[:200]!r}"])
    r.strict("final.dump range", "GET", f"/v1/jobs/{jid}/final.dump?theta_deg=35&perturbation_m=0", 206,
             headers={"Range": "bytes=0-13"},
             check=lambda v, h, d: [] if d == b"ITEM: TIMESTEP" else [f"{d!r}"])
    r.strict("HEAD final.dump", "HEAD", f"/v1/jobs/{jid}/final.dump?theta_deg=35", 200)
    r.strict("final.data of no such angle", "GET", f"/v1/jobs/{jid}/final.data?theta_deg=11", 404,
             check=lambda v, h, d: [] if v["error"].get("field") == "theta_deg" else [f"{v}"])


def start(cmd, log_path):
    log = open(log_path, "wb")
    return subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                            start_new_session=True)


def start_creepd(binary, tmp):
    """creepd on a free port; a parallel test can take the port between the
    probe and the bind, so a start that dies is retried on another."""
    for attempt in range(3):
        port = free_port()
        proc = start([binary, "serve", "--listen", "127.0.0.1", "--port", str(port),
                      "--data-dir", os.path.join(tmp, "var"), "--workers", "1"],
                     os.path.join(tmp, f"creepd.log" if attempt == 0 else f"creepd.{attempt}.log"))
        try:
            wait_http(port, "/v1/health", proc, 30, "creepd")
            global TOKEN, USER_TOKEN, USER_CMD
            USER_CMD = [binary, "user", "--data-dir", os.path.join(tmp, "var")]
            with open(os.path.join(tmp, "var", "admin.token")) as f:
                TOKEN = f.read().strip()
            USER_TOKEN = subprocess.run([binary, "user", "--data-dir", os.path.join(tmp, "var"),
                                         "add", "alice"], capture_output=True, text=True,
                                        check=True).stdout.strip()
            return proc, port
        except RuntimeError:
            if proc.poll() is None:
                stop(proc)
                raise
    raise RuntimeError("creepd did not start in 3 tries")


def wait_http(port, path, proc, timeout_s, what, any_status=False):
    """Until GET path answers 200 (or anything, with any_status: a proxy is
    up even when what it proxies breaks the contract)."""
    deadline = time.time() + timeout_s
    while time.time() < deadline:
        if proc.poll() is not None:
            raise RuntimeError(f"{what} exited with {proc.returncode}")
        try:
            status, _, _ = Runner.request(port, "GET", path, timeout=2)
            if status == 200 or any_status:
                return
        except OSError:
            pass
        time.sleep(0.2)
    raise RuntimeError(f"{what} did not answer GET {path} within {timeout_s} s")


def stop(proc):
    if proc and proc.poll() is None:
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


def scan_logs(r, strict_log, lenient_log):
    with open(strict_log, errors="replace") as f:
        # a violation is logged as "Violation: ..." or, with --errors, as the
        # problem type it answered with ("...prism/errors#VIOLATIONS")
        bad = [l.strip() for l in f if "Violation" in l or "prism/errors#" in l]
    r.record("strict Prism log has no violation", bad[:10])
    with open(lenient_log, errors="replace") as f:
        bad = [l.strip() for l in f if "Violation: response" in l]
    r.record("lenient Prism log has no response violation", bad[:10])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--creepd", required=True)
    ap.add_argument("--prism", required=True)
    ap.add_argument("--spec", required=True)
    args = ap.parse_args()
    r = Runner(args.spec)
    procs = []
    with tempfile.TemporaryDirectory(prefix="creepd-contract-") as tmp:
        try:
            creepd, port = start_creepd(args.creepd, tmp)
            procs.append(creepd)
            upstream = f"http://127.0.0.1:{port}"
            r.daemon_port = port
            r.strict_port, r.lenient_port = free_port(), free_port()
            strict_log = os.path.join(tmp, "prism-strict.log")
            lenient_log = os.path.join(tmp, "prism-lenient.log")
            for p, log, extra in ((r.strict_port, strict_log, ["--errors"]),
                                  (r.lenient_port, lenient_log, [])):
                procs.append(start([args.prism, "proxy", args.spec, upstream, "--host", "127.0.0.1",
                                    "--port", str(p)] + extra, log))
            for p, proc in ((r.strict_port, procs[1]), (r.lenient_port, procs[2])):
                wait_http(p, "/v1/health", proc, 90, "prism", any_status=True)
            drive(r, tmp)
            scan_logs(r, strict_log, lenient_log)
            r.record("creepd is still up", [] if creepd.poll() is None else
                     [f"creepd exited with {creepd.returncode}"])
        except Exception as e:  # report, then clean up
            r.record("harness", [repr(e)])
        finally:
            for p in reversed(procs):
                stop(p)
            if r.failed:
                for name in ("creepd.log", "prism-strict.log", "prism-lenient.log"):
                    path = os.path.join(tmp, name)
                    if os.path.exists(path):
                        with open(path, errors="replace") as f:
                            tail = f.readlines()[-25:]
                        print(f"--- last lines of {name}:\n" + "".join(tail))
    print(f"{r.passed} passed, {r.failed} failed")
    return 1 if r.failed else 0


if __name__ == "__main__":
    sys.exit(main())
