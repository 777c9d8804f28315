"""The Python client against a real creepd: every method, the server's
errors as exceptions, resumable checked downloads (a kill -9 of the daemon
during a fetch, then a resume), the datasets of each kind (dims, coords,
units) and the plots (written, and their data series)."""
import hashlib
import json
import os
import socket
import time

import numpy as np
import pytest
import requests
from requests.adapters import HTTPAdapter

import creepd
from conftest import example


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


# -- methods ----------------------------------------------------------------

def test_health_version_openapi(client):
    assert client.health()["status"] == "ok"
    assert {"landscape", "flux_fit", "dem_sweep"} <= set(client.version()["kinds"])
    assert client.openapi().startswith("openapi:")


def test_submit_wait_job_result(client, jobs):
    land = jobs["landscape"]
    assert land["state"] == "succeeded"
    assert client.job(land["id"])["spec_hash"] == land["spec_hash"]
    res = client.result(land["id"])
    assert res["job_id"] == land["id"] and res["relief_m"] == pytest.approx(20.10, abs=0.01)


def test_submit_progress_callback_and_file(client, tmp_path):
    seen = []
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps(example("flux_fit-synthetic.json")))
    job = client.submit(str(spec), wait=True, progress=seen.append, timeout=60)
    assert job["state"] == "succeeded"
    assert seen and seen[-1]["state"] == "succeeded" and all(j["id"] == job["id"] for j in seen)


def test_submit_without_wait_and_cancel(client):
    slow = dict(example("landscape-ocr-fig5.json"), params={"cells": 4000, "scheme": "explicit"})
    job = client.submit(slow, wait=False)
    assert job["state"] in ("queued", "running")
    assert client.cancel(job["id"])["id"] == job["id"]
    with pytest.raises(creepd.JobFailed) as e:
        client.wait(job["id"], timeout=30)
    assert e.value.job["state"] == "cancelled"


def test_jobs_filters_and_pages(client, jobs):
    listed = client.jobs(kind="dem_sweep")
    assert [j["id"] for j in listed] == [jobs["dem_sweep"]["id"]]
    one = client.jobs(limit=1)
    every = client.jobs(limit=1, all_pages=True)
    assert len(one) == 1 and len(every) >= 3
    assert [j["id"] for j in every] == sorted((j["id"] for j in every), reverse=True)
    assert all(j["state"] == "succeeded" for j in client.jobs(state="succeeded"))


def test_csv(client, jobs):
    text = client.csv(jobs["dem_sweep"]["id"], "angles")
    lines = text.strip().split("\r\n")
    assert lines[0].startswith("job_id,theta_deg,perturbation_m")
    assert len(lines) == 1 + len(client.result(jobs["dem_sweep"]["id"])["angles"])


# -- errors -----------------------------------------------------------------

def test_validation_error_carries_code_and_field(client):
    with pytest.raises(creepd.ApiError) as e:
        client.submit({"kind": "landscape", "preset": "ocr-fig5", "params": {"cells": -5}})
    assert (e.value.status, e.value.code, e.value.field) == (422, "validation_failed", "params.cells")
    assert "params.cells" in e.value.message


def test_not_found_conflict_and_auth(client, daemon, jobs):
    with pytest.raises(creepd.ApiError) as e:
        client.job(987654321)
    assert (e.value.status, e.value.code) == (404, "not_found")
    with pytest.raises(creepd.ApiError) as e:
        client.cancel(jobs["landscape"]["id"])
    assert (e.value.status, e.value.code) == (409, "conflict")
    with pytest.raises(creepd.ApiError) as e:
        client.csv(jobs["landscape"]["id"], "angles")
    assert (e.value.status, e.value.field) == (409, "table") and "no angles table" in e.value.message
    with pytest.raises(creepd.ApiError) as e:
        client.csv(jobs["landscape"]["id"], "nosuch")
    assert (e.value.status, e.value.field) == (404, "table") and "nosuch" in e.value.message
    anon = creepd.Client(client.url, token="")
    with pytest.raises(creepd.ApiError) as e:
        anon.jobs()
    assert (e.value.status, e.value.code) == (401, "unauthorized")
    other = creepd.Client(client.url, token=daemon.add_user("py-other"))
    with pytest.raises(creepd.ApiError) as e:
        other.result(jobs["landscape"]["id"])
    assert e.value.status == 404


def test_failed_job_raises(client):
    spec = {"kind": "landscape", "preset": "ocr-fig5",
            "params": {"solver": {"max_steps": 2}}}
    with pytest.raises(creepd.JobFailed) as e:
        client.submit(spec, timeout=60)
    assert e.value.job["state"] == "failed" and e.value.code


def test_connection_refused(tmp_path):
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    with pytest.raises(requests.ConnectionError):
        creepd.Client("http://127.0.0.1:%d" % port, token="x", timeout=5).health()


# -- downloads --------------------------------------------------------------

def test_fetch_checks_sha256(client, jobs, tmp_path):
    job = jobs["landscape"]
    path = client.fetch(job["id"], tmp_path / "r.h5")
    assert sha256(path) == job_sha(client, job["id"]) and not os.path.exists(path + ".part")


def job_sha(client, job_id):
    return client.request("HEAD", "/v1/jobs/%d/result.h5" % job_id).headers["X-Content-SHA256"]


def test_fetch_resumes_a_part_and_rejects_a_corrupt_one(client, jobs, tmp_path):
    job_id = jobs["dem_sweep"]["id"]
    whole = client.request("GET", "/v1/jobs/%d/result.h5" % job_id).content
    out = str(tmp_path / "s.h5")
    for keep in (1, len(whole) // 2, len(whole)):
        with open(out + ".part", "wb") as f:
            f.write(whole[:keep])
        client.fetch(job_id, out)
        with open(out, "rb") as f:
            assert f.read() == whole
    with open(out + ".part", "wb") as f:
        f.write(b"\xff" * 100)
    with pytest.raises(creepd.ChecksumError) as e:
        client.fetch(job_id, out)
    assert e.value.want == job_sha(client, job_id)
    assert not os.path.exists(out + ".part")


def test_fetch_final_data_and_dump(client, jobs, tmp_path):
    job_id = jobs["dem_sweep"]["id"]
    data = client.fetch_final(job_id, 35, path=tmp_path / "f.data")
    dump = client.fetch_final(job_id, 35, 0, fmt="dump", path=tmp_path / "f.dump")
    text = open(data).read()
    assert "Atoms # sphere" in text and "200 atoms" in text
    frame = open(dump).read()
    assert frame.startswith("ITEM: TIMESTEP\n") and "ITEM: ATOMS id type x y z" in frame
    with pytest.raises(creepd.ApiError) as e:
        client.fetch_final(job_id, 11, path=tmp_path / "none.data")
    assert (e.value.status, e.value.field) == (404, "theta_deg")
    with pytest.raises(creepd.ApiError) as e:
        client.fetch_final(jobs["landscape"]["id"], 10, path=tmp_path / "l.data")
    assert e.value.status == 409
    with pytest.raises(ValueError):
        client.fetch_final(job_id, 35, fmt="xyz")


# -- datasets ---------------------------------------------------------------

def test_dataset_landscape(client, jobs):
    ds = client.dataset(jobs["landscape"]["id"])
    assert ds["z_m"].dims == ("time", "x") and ds["S"].dims == ("time", "x_face")
    assert list(ds["time"].values) == [1e5, 1e6, 2e7]
    assert ds["x"].attrs["units"] == "m" and ds["z_m"].attrs["units"] == "m"
    assert ds["time"].attrs["units"] == "yr" and ds["q_m2_per_yr"].attrs["units"] == "m^2/yr"
    res = client.result(jobs["landscape"]["id"])
    assert np.array_equal(ds["z_final_m"].values, res["final"]["z_m"])
    assert ds.attrs["job_id"] == jobs["landscape"]["id"] and ds.attrs["kind"] == "landscape"
    assert ds.attrs["spec_hash"] == jobs["landscape"]["spec_hash"]


def test_dataset_sweep(client, jobs, tmp_path):
    ds = client.dataset(jobs["dem_sweep"]["id"], path=tmp_path / "s.h5")
    assert ds["u_x_m_s"].dims == ("theta", "perturbation", "z")
    assert ds["z_m"].dims == ("theta", "perturbation", "z") and ds["z_m"].attrs["units"] == "m"
    assert list(ds["theta"].values) == [10.0, 35.0] and ds["theta"].attrs["units"] == "deg"
    assert ds["perturbation"].attrs["units"] == "m" and ds["u_x_m_s"].attrs["units"] == "m/s"
    res = client.result(jobs["dem_sweep"]["id"])
    for i, angle in enumerate(res["angles"]):
        got = ds["u_x_m_s"].values[i, 0]
        want = np.array([np.nan if v is None else v for v in angle["profile"]["u_x_m_s"]])
        assert np.array_equal(got, want, equal_nan=True)
    assert os.path.exists(tmp_path / "s.h5")


def test_dataset_flux_fit(client, jobs):
    ds = client.dataset(jobs["flux_fit"]["id"])
    assert ds["q_m2_per_yr"].dims == ("point",) and ds["S"].dims == ("point",)
    assert ds["glassy_q_m2_per_yr"].dims == ("S_grid",)
    assert ds["q_m2_per_yr"].attrs["units"] == "m^2/yr"
    assert np.array_equal(ds["S"].values, example("flux_fit-synthetic.json")["params"]["S"])


# -- plots ------------------------------------------------------------------

def test_plot_hillslope(client, jobs, tmp_path):
    ds = client.dataset(jobs["landscape"]["id"])
    fig, ax = creepd.plot_hillslope(ds, path=tmp_path / "h.png")
    assert (tmp_path / "h.png").stat().st_size > 1000
    lines = ax.get_lines()
    assert len(lines) == 3 + 1 + 1  # snapshots, final, exact steady state
    assert np.array_equal(lines[0].get_xdata(), ds["x"].values)
    assert np.array_equal(lines[2].get_ydata(), ds["z_m"].values[2])
    assert np.array_equal(lines[3].get_ydata(), ds["z_final_m"].values)


def test_plot_profiles(client, jobs, tmp_path):
    ds = client.dataset(jobs["dem_sweep"]["id"])
    fig, ax = creepd.plot_profiles(ds, path=tmp_path / "p.png")
    assert (tmp_path / "p.png").stat().st_size > 1000
    lines = ax.get_lines()
    assert len(lines) == 2
    for i, line in enumerate(lines):
        v, z = ds["u_x_m_s"].values[i, 0], ds["z_m"].values[i, 0]
        keep = np.isfinite(v) & np.isfinite(z)
        assert np.array_equal(line.get_xdata(), v[keep]) and np.array_equal(line.get_ydata(), z[keep])


def test_plot_collapse(client, jobs, tmp_path):
    res = client.result(jobs["dem_sweep"]["id"])
    fig, ax = creepd.plot_collapse(res, path=tmp_path / "c.png")
    assert (tmp_path / "c.png").stat().st_size > 1000
    pts = np.array(res["collapse"]["points"], dtype=float)
    line = ax.get_lines()[0]
    assert np.array_equal(line.get_xdata(), pts[:, 0]) and np.array_equal(line.get_ydata(), pts[:, 1])
    fitted = res["collapse"]["flow_fit"]["beta"] is not None
    assert len(ax.get_lines()) == 2 + (1 if fitted else 0)  # points, the fit, mu = mu_c


# -- last: a kill of the daemon ------------------------------------------------

def small_window_session():
    """A session whose sockets have a 4 KiB receive buffer, so that a
    download cannot sit whole in the kernel's buffers: a kill of the daemon
    lands while the file is still streaming."""
    class Small(HTTPAdapter):
        def init_poolmanager(self, *args, **kw):
            kw["socket_options"] = [(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096),
                                    (socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)]
            super().init_poolmanager(*args, **kw)
    s = requests.Session()
    s.mount("http://", Small())
    return s


def test_kill_during_fetch_then_resume(daemon, client, tmp_path):
    """Last in the file: it restarts the session's daemon.  The file is a
    60,000-cell hillslope's over 1000 years (about 10 MB, well beyond the 4
    MB a loopback socket's send buffer grows to), so that the daemon dies
    with most of it unsent."""
    spec = dict(example("landscape-ocr-fig5.json"),
                params={"cells": 60000, "snapshots_yr": [250, 500, 750, 1000],
                        "schedule": [{"duration_yr": 1000, "uplift_m_per_yr": 7.5e-5}]})
    job_id = client.submit(spec, progress=False, timeout=120)["id"]
    c = creepd.Client(client.url, token=daemon.token, session=small_window_session())
    head = c.request("HEAD", "/v1/jobs/%d/result.h5" % job_id).headers
    want, size = head["X-Content-SHA256"], int(head["Content-Length"])
    out = str(tmp_path / "k.h5")
    seen = []

    def kill_at_first_chunk(n):
        seen.append(n)
        if len(seen) == 1:
            daemon.kill9()
            time.sleep(0.2)

    try:
        with pytest.raises((requests.ConnectionError, requests.exceptions.ChunkedEncodingError,
                            creepd.IncompleteDownload)):
            c.fetch(job_id, out, chunk_bytes=1024, on_chunk=kill_at_first_chunk)
    finally:
        if daemon.proc.poll() is not None:
            daemon.start()
    kept = os.path.getsize(out + ".part")
    assert 0 < kept < size, "the kill interrupted the stream (%d of %d bytes)" % (kept, size)
    assert not os.path.exists(out)
    c = creepd.Client("http://127.0.0.1:%d" % daemon.port, token=daemon.token)
    resumed_from = []
    c.fetch(job_id, out, on_chunk=lambda n: resumed_from.append(n))
    assert sha256(out) == want
    assert resumed_from and resumed_from[0] > kept, "the second fetch resumed (a 206)"
