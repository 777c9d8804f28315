"""test_packings: POST /v1/packings over HTTP.

A LAMMPS data file and an HDF5 packing are accepted (201, an id, grains and
box read from the file) and download as HDF5 (GET /v1/packings/{id}.h5, with
Content-Length and checksum) holding exactly the grains that were sent; the
HDF5 download uploads again as the same packing.  Bodies that are not a
packing, that lie about their size, that exceed max_upload_bytes or come
with the wrong Content-Type are refused with their status and a message
naming the problem, and leave nothing behind: no row, no file.  A packing a
sweep prepared between flat side walls, downloaded and uploaded again, keeps
its side_walls: a walled sweep by its id runs, a periodic one is refused;
the API's side_walls names them, also for packings stored before the
column (filled in from their files at the next start)."""
import hashlib
import json
import os
import subprocess
import tempfile

import h5py
import numpy

from harness import Daemon, check, main
from sweep_util import lattice_lammps_data, sweep_params, sweep_spec

LIMIT = 64 * 1024  # max_upload_bytes of the daemon under test
LAMMPS = {"Content-Type": "application/x-lammps-data"}
HDF5 = {"Content-Type": "application/x-hdf5"}


def upload(d, body, headers):
    status, hdrs, data = d.request("POST", "/v1/packings", body, headers)
    return status, (json.loads(data) if data else None), hdrs


def curl_upload(d, path, headers):
    """POST a file with curl (which streams it); returns (status, answer)."""
    args = ["curl", "-sS", "-o", "-", "-w", "\n%{http_code}", "--data-binary", "@" + path,
            "-H", "Authorization: Bearer " + d.token]
    for k, v in headers.items():
        args += ["-H", "%s: %s" % (k, v)]
    out = subprocess.run(args + ["http://127.0.0.1:%d/v1/packings" % d.port], capture_output=True, timeout=60)
    text, _, code = out.stdout.rpartition(b"\n")
    return int(code), json.loads(text)


def expect_refused(d, what, body, headers, status, code, words):
    got, answer, _ = upload(d, body, headers)
    check(got == status, "%s: status %d, want %d: %r" % (what, got, status, answer))
    err = answer["error"]
    check(err["code"] == code, "%s: code %r" % (what, err))
    for w in words:
        check(w in err["message"], "%s: %r not in %r" % (what, w, err["message"]))
    if status == 422:
        check(err.get("field") == "body", "%s: field %r" % (what, err))
    check("/packings/" not in err["message"] and d.data_dir not in err["message"],
          "%s: the message shows a server path: %r" % (what, err["message"]))


def nothing_stored(d, ids):
    rows = d.sql("SELECT id FROM packings")
    check(sorted(r[0] for r in rows) == sorted(ids), "packings rows %r, want %r" % (rows, ids))
    files = sorted(os.listdir(os.path.join(d.data_dir, "packings")))
    want = sorted("pk-%04d.h5" % i for i in ids)
    check(files == want, "packings/ holds %r, want %r" % (files, want))


def check_lattice(path, grains):
    with h5py.File(path, "r") as f:
        g = f["packing"]
        check(int(g.attrs["n_grains"]) == len(grains), "n_grains")
        ids = g["id"][...]
        order = numpy.argsort(ids)
        pos = g["position"][...][order]
        want = numpy.array([[x, y, z] for (_i, _t, _d, _r, x, y, z) in grains])
        check(numpy.array_equal(ids[order], numpy.arange(1, len(grains) + 1)), "ids")
        check(numpy.array_equal(pos, want), "positions round-trip exactly")
        check(numpy.array_equal(2 * g["radius"][...][order], [gr[2] for gr in grains]), "diameters")
        check(numpy.array_equal(g["type"][...][order], [gr[1] for gr in grains]), "types")
        vz = g["velocity"][...][order][:, 2]
        check(numpy.array_equal(vz, [0.001 * gr[0] for gr in grains]), "velocities")


def download(d, pid):
    status, hdrs, data = d.request("GET", "/v1/packings/%s.h5" % pid)
    check(status == 200, "download %s: %d" % (pid, status))
    check(hdrs.get("content-type") == "application/x-hdf5", "download type %r" % hdrs)
    check(int(hdrs["content-length"]) == len(data), "Content-Length")
    check(hashlib.sha256(data).hexdigest() == hdrs["x-content-sha256"], "X-Content-SHA256")
    return data


def walls_of(data):
    """The side_walls and lammps_boundary attributes of an HDF5 packing."""
    path = os.path.join(tempfile.mkdtemp(prefix="creepd-walls-"), "p.h5")
    try:
        with open(path, "wb") as f:
            f.write(data)
        with h5py.File(path, "r") as f:
            a = f["packing"].attrs
            return tuple(a[k].decode() if isinstance(a[k], bytes) else str(a[k])
                         for k in ("side_walls", "lammps_boundary"))
    finally:
        os.unlink(path)
        os.rmdir(os.path.dirname(path))


def by_id(pid, **over):
    p = sweep_params(**over)
    for k in ("grains", "box", "prepare"):
        p.pop(k)
    p["packing"] = {"id": pid}
    return {"kind": "dem_sweep", "name": "by-id", "params": p}


def walled_round_trip(binary):
    """Uploading stores the side walls a packing was built for (the stored
    file is rewritten, and once lost them: a walled packing came back
    periodic)."""
    d = Daemon(binary, workers=1).start()
    try:
        flat = {"type": "flat"}
        status, job, _ = d.post_json(sweep_spec(name="walled", side_walls=flat))
        check(status == 201, "walled sweep: %d %r" % (status, job))
        done = d.wait_state(job["id"], ("succeeded", "failed"), timeout=300)
        check(done["state"] == "succeeded", "walled sweep: %r" % done.get("error"))
        status, res, _ = d.get("/v1/jobs/%d/result" % job["id"])
        prepared = res["packing_id"]
        data = download(d, prepared)
        check(walls_of(data) == ("flat", "p f fm"), "the sweep's packing: %r" % (walls_of(data),))
        check(d.get("/v1/packings/" + prepared)[1].get("side_walls") == "flat",
              "the API names the sweep's packing's walls")
        status, pk, _ = upload(d, data, HDF5)
        check(status == 201, "upload the walled packing: %d %r" % (status, pk))
        check(pk.get("side_walls") == "flat", "the upload's answer names its walls: %r" % pk)
        again = download(d, pk["id"])
        check(walls_of(again) == ("flat", "p f fm"), "uploaded again: %r" % (walls_of(again),))
        # packings stored before the column (migration 16): read from
        # their files when the daemon starts
        check(d.stop() == 0, "clean exit\n" + d.log_text())
        d.sqlite3_shell("UPDATE packings SET side_walls = NULL")
        d.start()
        listed = {i: d.get("/v1/packings/" + i)[1].get("side_walls") for i in (prepared, pk["id"])}
        check(listed == {prepared: "flat", pk["id"]: "flat"}, "side_walls after the start: %r" % listed)
        check("side_walls recorded for 2 older packing(s)" in d.log_text(), "the start says so")
        # the sweep's rule: a packing by id must have been built for the same walls
        status, body, _ = d.post_json(by_id(pk["id"]))
        err = body.get("error", {})
        check(status == 422 and err.get("field") == "params.side_walls" and
              "built for flat side walls" in err.get("message", ""),
              "periodic sweep on the walled packing: %d %r" % (status, body))
        status, job, _ = d.post_json(by_id(pk["id"], side_walls=flat))
        check(status == 201, "walled sweep by id: %d %r" % (status, job))
        done = d.wait_state(job["id"], ("succeeded", "failed"), timeout=300)
        check(done["state"] == "succeeded", "walled sweep by id: %r" % done.get("error"))
        check(d.stop() == 0, "clean exit\n" + d.log_text())
    finally:
        d.cleanup()


def test(binary, *_unused):
    walled_round_trip(binary)
    d = Daemon(binary, workers=1, extra=["--max-upload-bytes", str(LIMIT)]).start()
    try:
        text, grains = lattice_lammps_data()
        status, pk, hdrs = upload(d, text.encode(), LAMMPS)
        check(status == 201, "LAMMPS upload: %d %r" % (status, pk))
        check(pk["id"] == "pk-0001" and hdrs.get("location") == "/v1/packings/pk-0001", "id %r" % pk)
        check(pk["source"] == "upload" and pk["format"] == "lammps-data" and pk["job_id"] is None, "%r" % pk)
        check(pk["grains"] == 36 and pk["mobile_grains"] == 24, "grains %r" % pk)
        check(pk["side_walls"] == "none", "a LAMMPS data file is periodic: %r" % pk)
        check(pk["box"]["hi_m"] == [4 * 0.003, 3 * 0.003, 5 * 0.003] and pk["box"]["lo_m"] == [0, 0, 0], "box %r" % pk["box"])
        check(pk["d_min_m"] == pk["d_max_m"] == 0.003 and abs(pk["d_mean_m"] - 0.003) < 1e-15, "diameters %r" % pk)
        check(pk["links"] == {"self": "/v1/packings/pk-0001", "h5": "/v1/packings/pk-0001.h5"}, "links")
        status, again, _ = d.get("/v1/packings/pk-0001")
        check(status == 200 and again == pk, "GET the packing: %r" % again)

        data = download(d, "pk-0001")
        check(hashlib.sha256(data).hexdigest() == pk["sha256"] and len(data) == pk["bytes"], "checksum")
        path = os.path.join(d.data_dir, "dl.h5")
        with open(path, "wb") as f:
            f.write(data)
        check_lattice(path, grains)

        # The HDF5 download uploads again as the same grains.
        status, pk2, _ = upload(d, data, {"Content-Type": "application/x-hdf5; charset=binary"})
        check(status == 201 and pk2["id"] == "pk-0002" and pk2["format"] == "hdf5", "HDF5 upload %r" % pk2)
        check({k: pk2[k] for k in ("grains", "mobile_grains", "box", "d_min_m", "d_max_m")} ==
              {k: pk[k] for k in ("grains", "mobile_grains", "box", "d_min_m", "d_max_m")}, "same packing")
        with open(path, "wb") as f:
            f.write(download(d, "pk-0002"))
        check_lattice(path, grains)
        # text/plain is a LAMMPS data file too.
        status, pk3, _ = upload(d, text.encode(), {"Content-Type": "text/plain"})
        check(status == 201 and pk3["id"] == "pk-0003", "text/plain upload %r" % pk3)
        ids = [1, 2, 3]

        # Refused, and nothing stored.
        expect_refused(d, "garbage", b"hello, not a packing\n", LAMMPS, 422, "validation_failed",
                       ["not a usable LAMMPS data file"])
        expect_refused(d, "empty", b"", LAMMPS, 422, "validation_failed", ["empty"])
        lines = text.splitlines(True)
        expect_refused(d, "truncated", "".join(lines[:len(lines) // 3]).encode(), LAMMPS, 422,
                       "validation_failed", ["ends early"])
        expect_refused(d, "declares 10^9 atoms", text.replace("36 atoms", "1000000000 atoms").encode(),
                       LAMMPS, 422, "validation_failed", ["declares 1000000000 grains"])
        huge_id = text.replace("\n36 1 0.003", "\n900000000000 1 0.003")
        expect_refused(d, "absurd atom id", huge_id.encode(), LAMMPS, 422, "validation_failed",
                       ["atom id 900000000000"])
        frozen = text.replace(" 1 0.003 2500.0", " 2 0.003 2500.0")
        expect_refused(d, "no mobile grains", frozen.encode(), LAMMPS, 422, "validation_failed",
                       ["no mobile grains"])
        expect_refused(d, "LAMMPS sent as HDF5", text.encode(), HDF5, 422, "validation_failed",
                       ["not an HDF5 file"])
        expect_refused(d, "HDF5 sent as LAMMPS", data, LAMMPS, 422, "validation_failed",
                       ["application/x-hdf5"])
        expect_refused(d, "HDF5 signature, garbage", b"\x89HDF\r\n\x1a\n" + b"\0" * 600, HDF5, 422,
                       "validation_failed", ["HDF5 packing"])
        other = os.path.join(d.data_dir, "other.h5")
        with h5py.File(other, "w") as f:
            f["x"] = numpy.arange(3.0)
        with open(other, "rb") as f:
            expect_refused(d, "HDF5 without /packing", f.read(), HDF5, 422, "validation_failed",
                           ["no /packing group"])
        expect_refused(d, "JSON content type", text.encode(), {"Content-Type": "application/json"}, 415,
                       "unsupported_media_type", ["application/x-lammps-data", "application/x-hdf5"])
        expect_refused(d, "no content type", text.encode(), {}, 415, "unsupported_media_type", ["(none)"])
        big = (text + "\n" * LIMIT).encode()
        expect_refused(d, "too big", big, LAMMPS, 413, "payload_too_large", [str(LIMIT), "max_upload_bytes"])
        big_path = os.path.join(d.data_dir, "big.data")
        with open(big_path, "wb") as f:
            f.write(big)
        for how in ({"Expect": "100-continue"}, {"Transfer-Encoding": "chunked"}):
            status, answer = curl_upload(d, big_path, dict(LAMMPS, **how))
            check(status == 413 and answer["error"]["code"] == "payload_too_large",
                  "too big with %r: %d %r" % (how, status, answer))
        nothing_stored(d, ids)
        # Chunked (no Content-Length) is streamed like any other body.
        small_path = os.path.join(d.data_dir, "small.data")
        with open(small_path, "w") as f:
            f.write(text)
        status, pk4 = curl_upload(d, small_path, dict(LAMMPS, **{"Transfer-Encoding": "chunked"}))
        check(status == 201 and pk4["id"] == "pk-0004" and pk4["grains"] == 36, "chunked upload %r" % pk4)
        ids.append(4)
        nothing_stored(d, ids)
        check(not d.tmp_files(), "temporary upload files left: %r" % d.tmp_files())

        # Ids: only the exact form; other methods 405.
        for bad in ("pk-1", "pk-00001", "pk-0009", "pk-0001x", "..%2fcreepd.db", "pk-0001%00"):
            status, answer, _ = d.get("/v1/packings/%s" % bad)
            check(status == 404, "GET /v1/packings/%s: %d" % (bad, status))
        status, _h, _b = d.request("GET", "/v1/packings")
        check(status == 405 and _h.get("allow") == "POST", "GET /v1/packings: %d %r" % (status, _h))
        status, _h, _b = d.request("POST", "/v1/packings/pk-0001", b"")
        check(status == 405 and _h.get("allow") == "GET, DELETE", "POST to a packing: %d %r" % (status, _h))

        # A restart keeps them; a stray upload file is swept.
        d.stop()
        stray = os.path.join(d.data_dir, "packings", "upload.tmp.1.0")
        open(stray, "wb").write(b"half an upload")
        d.start()
        check(not os.path.exists(stray), "stray upload removed at start")
        status, again, _ = d.get("/v1/packings/pk-0003")
        check(status == 200 and again["grains"] == 36, "pk-0003 after restart")
        check(d.stop() == 0, "clean exit\n" + d.log_text())
    finally:
        d.cleanup()


if __name__ == "__main__":
    main(test)
