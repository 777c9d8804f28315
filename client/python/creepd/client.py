"""Client: the daemon's HTTP API (/v1) as methods.

The token is `token=`, else $CREEPD_TOKEN, else ~/.config/creepd/token (as
creepctl reads them); every request but health() carries it as
`Authorization: Bearer`.  A refusal raises ApiError; a connection that
cannot be made raises requests' ConnectionError.
"""
import json
import os
import sys
import time

import requests

from .download import fetch_file
from .errors import ApiError, JobFailed

FINAL_STATES = ("succeeded", "failed", "cancelled")
DEFAULT_URL = "http://127.0.0.1:8080"


def _default_token():
    token = os.environ.get("CREEPD_TOKEN")
    if token:
        return token.strip()
    path = os.path.expanduser("~/.config/creepd/token")
    try:
        with open(path) as f:
            return f.read().strip() or None
    except OSError:
        return None


def _print_progress(job):
    p = job.get("progress") or {}
    frac = p.get("fraction")
    pct = "%5.1f%%" % (100 * frac) if isinstance(frac, (int, float)) else "   ? %"
    print("job %s %-9s %s %s" % (job["id"], job["state"], pct, p.get("message") or ""),
          file=sys.stderr, flush=True)


class Client:
    """A creepd daemon at url (default $CREEPD_URL or http://127.0.0.1:8080)."""

    def __init__(self, url=None, token=None, timeout=30.0, session=None):
        self.url = (url or os.environ.get("CREEPD_URL") or DEFAULT_URL).rstrip("/")
        self.token = token if token is not None else _default_token()
        self.timeout = timeout
        self.session = session or requests.Session()

    # -- transport ------------------------------------------------------
    def _headers(self, extra=None):
        h = {"Accept": "application/json"}
        if self.token:
            h["Authorization"] = "Bearer " + self.token
        h.update(extra or {})
        return h

    def request(self, method, path, json_body=None, params=None, headers=None, stream=False,
                ok=(200,)):
        """The raw response of one request; ApiError unless its status is in ok."""
        resp = self.session.request(method, self.url + path, json=json_body, params=params,
                                    headers=self._headers(headers), timeout=self.timeout,
                                    stream=stream)
        if resp.status_code not in ok:
            err = ApiError.from_response(resp)
            resp.close()
            raise err
        return resp

    def _json(self, method, path, **kw):
        return self.request(method, path, **kw).json()

    # -- the API --------------------------------------------------------
    def health(self):
        return self._json("GET", "/v1/health")

    def version(self):
        return self._json("GET", "/v1/version")

    def openapi(self):
        """The OpenAPI document the daemon was built with (text)."""
        return self.request("GET", "/v1/openapi.yaml").text

    def submit(self, spec, wait=True, progress=True, timeout=None, poll_s=0.2):
        """Submits spec (a dict, or the path of a JSON file); with wait, follows
        the job to its end (progress: True prints lines to stderr, a callable
        gets each job record) and returns the final record, raising JobFailed
        if it failed or was cancelled."""
        if isinstance(spec, (str, os.PathLike)):
            with open(spec) as f:
                spec = json.load(f)
        job = self._json("POST", "/v1/jobs", json_body=spec, ok=(200, 201))
        if not wait:
            return job
        return self.wait(job["id"], progress=progress, timeout=timeout, poll_s=poll_s)

    def wait(self, job_id, progress=False, timeout=None, poll_s=0.2):
        deadline = None if timeout is None else time.monotonic() + timeout
        report = _print_progress if progress is True else (progress or None)
        delay = poll_s
        while True:
            job = self.job(job_id)
            if report:
                report(job)
            if job["state"] in FINAL_STATES:
                if job["state"] != "succeeded":
                    raise JobFailed(job)
                return job
            if deadline is not None and time.monotonic() > deadline:
                raise TimeoutError("job %s still %s after %s s" % (job_id, job["state"], timeout))
            time.sleep(delay)
            delay = min(delay * 1.5, 2.0)

    def jobs(self, state=None, kind=None, limit=None, owner=None, all_pages=False):
        """Jobs, newest first: one page, or every page with all_pages."""
        params = {k: v for k, v in (("state", state), ("kind", kind), ("limit", limit),
                                    ("owner", owner)) if v is not None}
        out = []
        while True:
            page = self._json("GET", "/v1/jobs", params=params)
            out += page["jobs"]
            if not all_pages or not page.get("next_cursor"):
                return out
            params["cursor"] = page["next_cursor"]

    def job(self, job_id):
        return self._json("GET", "/v1/jobs/%d" % job_id)

    def cancel(self, job_id):
        return self._json("DELETE", "/v1/jobs/%d" % job_id)

    def result(self, job_id):
        """The result JSON (a dict)."""
        return self._json("GET", "/v1/jobs/%d/result" % job_id)

    def csv(self, job_id, table):
        """The job's rows of one table (summaries, angles, profiles) as CSV text."""
        return self.request("GET", "/v1/jobs/%d/result.csv" % job_id,
                            params={"table": table}).text

    def fetch(self, job_id, path=None, chunk_bytes=1 << 16, on_chunk=None):
        """Downloads result.h5 to path (default job-ID.h5) through path.part,
        resuming a part an interrupted fetch left with a Range request, and
        checks the SHA-256; returns the path.  on_chunk(bytes_so_far) is
        called after each chunk written."""
        path = os.fspath(path or "job-%d.h5" % job_id)
        return fetch_file(self, "/v1/jobs/%d/result.h5" % job_id, path, chunk_bytes, on_chunk)

    def fetch_final(self, job_id, theta_deg, perturbation_m=0.0, fmt="data", path=None,
                    chunk_bytes=1 << 16, on_chunk=None):
        """A dem_sweep angle's final grains as a LAMMPS data file (fmt
        "data") or a one-frame dump OVITO opens ("dump"), downloaded and
        checked as fetch does; returns the path."""
        if fmt not in ("data", "dump"):
            raise ValueError("fmt must be 'data' or 'dump', got %r" % (fmt,))
        path = os.fspath(path or "job-%d-theta%g-A%g.%s" % (job_id, theta_deg, perturbation_m, fmt))
        url = "/v1/jobs/%d/final.%s?theta_deg=%r&perturbation_m=%r" % (
            job_id, fmt, float(theta_deg), float(perturbation_m))
        return fetch_file(self, url, path, chunk_bytes, on_chunk)

    def dataset(self, job_id, path=None):
        """The job's result as an xarray.Dataset (creepd.open_dataset of the
        fetched file; path keeps it, else a temporary file is used)."""
        from .dataset import open_dataset
        import tempfile
        if path is not None:
            return open_dataset(self.fetch(job_id, path))
        with tempfile.TemporaryDirectory(prefix="creepd-") as tmp:
            return open_dataset(self.fetch(job_id, os.path.join(tmp, "result.h5")))
