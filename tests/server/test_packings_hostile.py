"""test_packings_hostile: packings that are well formed but physically absurd
or lie about their size are refused at upload (issue 15), 422 on `body`
naming the grain or dataset, before the daemon allocates or writes what
they declare, and nothing is stored.

LAMMPS data: a coordinate of 1e15, a velocity of 1e300, an unknown type.
HDF5 (written with h5py in creepd's layout): the same coordinate and
velocity, duplicate ids, a radius outside the declared summary range, a
dataset larger than n_grains (once a 633 TB malloc), datasets never written
(fill values: a 5.5 KB file once stored as 640 MB) and a compressed file
declaring more grains than its bytes can hold.  The sound packing of each
format is accepted, so the checks refuse what they should and only that.
Then grains a packing may carry but a sweep's time step may not: refused
when the sweep is submitted (422), never when it runs."""
import json
import os
import tempfile

import h5py
import numpy

from harness import Daemon, check, main
from sweep_util import lattice_lammps_data
from test_packings import by_id

LAMMPS = {"Content-Type": "application/x-lammps-data"}
HDF5 = {"Content-Type": "application/x-hdf5"}


def upload(d, body, headers):
    status, _h, data = d.request("POST", "/v1/packings", body, headers)
    return status, (json.loads(data) if data else None)


def refused(d, what, body, headers, words):
    status, answer = upload(d, body, headers)
    err = (answer or {}).get("error", {})
    check(status == 422 and err.get("field") == "body", "%s: %d %r" % (what, status, answer))
    for w in words:
        check(w in err.get("message", ""), "%s: %r not in %r" % (what, w, err.get("message")))


def lattice_arrays():
    _text, grains = lattice_lammps_data()
    n = len(grains)
    a = {
        "id": numpy.array([g[0] for g in grains], dtype="<i8"),
        "type": numpy.array([g[1] for g in grains], dtype="<i8"),
        "radius": numpy.array([0.5 * g[2] for g in grains]),
        "mass": numpy.array([g[3] * numpy.pi / 6 * g[2] ** 3 for g in grains]),
        "position": numpy.array([[g[4], g[5], g[6]] for g in grains]),
        "image": numpy.zeros((n, 3), dtype="<i8"),
        "velocity": numpy.zeros((n, 3)),
        "omega": numpy.zeros((n, 3)),
    }
    return a, (0.0, 0.0, 0.0), (0.012, 0.009, 0.015)


def h5_bytes(fill, n_grains=None, summary=None, **datasets):
    """An HDF5 packing; fill(group, arrays) may create datasets itself."""
    a, lo, hi = lattice_arrays()
    a.update(datasets)
    path = os.path.join(tempfile.mkdtemp(prefix="creepd-hostile-"), "p.h5")
    try:
        with h5py.File(path, "w") as f:
            g = f.create_group("packing")
            g.attrs["n_grains"] = numpy.int64(len(a["id"]) if n_grains is None else n_grains)
            for k, ax in enumerate("xyz"):
                g.attrs["box_lo_" + ax] = lo[k]
                g.attrs["box_hi_" + ax] = hi[k]
            if summary:
                for k, v in summary.items():
                    g.attrs[k] = v
            if fill:
                fill(g, a)
            else:
                for k, v in a.items():
                    g[k] = v
        with open(path, "rb") as f:
            return f.read()
    finally:
        os.unlink(path)
        os.rmdir(os.path.dirname(path))


def never_written(g, a):
    """Declared millions, datasets created but never written (fill values)."""
    n = 3_000_000
    g.attrs["n_grains"] = numpy.int64(n)
    for k, v in a.items():
        shape = (n,) + v.shape[1:]
        fv = 0.0015 if k == "radius" else 1e-5 if k == "mass" else 1 if k in ("id", "type") else 0
        g.create_dataset(k, shape=shape, dtype=v.dtype, fillvalue=fv)


def omega_unwritten(g, a):
    """36 grains, omega created but never written."""
    for k, v in a.items():
        if k == "omega":
            g.create_dataset(k, shape=v.shape, dtype=v.dtype)
        else:
            g[k] = v


def oversized(g, a):
    """A dataset of 10^13 points (chunked, compressed, unwritten) beside n_grains = 36."""
    for k, v in a.items():
        if k == "position":
            g.create_dataset(k, shape=(10 ** 13, 3), dtype="<f8", chunks=(1024, 3),
                             compression="gzip")
        else:
            g[k] = v


def compressed_many(g, a):
    """200,000 grains, written and compressed to a few kilobytes."""
    n = 200_000
    g.attrs["n_grains"] = numpy.int64(n)
    for k, v in a.items():
        shape = (n,) + v.shape[1:]
        ds = g.create_dataset(k, shape=shape, dtype=v.dtype, chunks=(n,) + v.shape[1:],
                              compression="gzip")
        ds[...] = numpy.arange(1, n + 1) if k == "id" else (
            1 if k == "type" else 0.0015 if k == "radius" else 1e-5 if k == "mass" else 0)


def edit_line(text, section, gid, col, value):
    """text with column col of grain gid's line in section set to value."""
    lines = text.split("\n")
    start = lines.index(section) + 1
    for k in range(start, len(lines)):
        f = lines[k].split()
        if f and f[0] == str(gid):
            f[col] = value
            lines[k] = " ".join(f)
            return "\n".join(lines)
    raise AssertionError("no grain %d in %s" % (gid, section))


def lammps_cases(d):
    text, _grains = lattice_lammps_data()
    status, pk = upload(d, text.encode(), LAMMPS)
    check(status == 201, "the sound LAMMPS packing: %d %r" % (status, pk))
    refused(d, "x = 1e15", edit_line(text, "Atoms # sphere", 25, 4, "1e15").encode(), LAMMPS,
            ["grain 25", "outside the box"])
    refused(d, "vx = 1e300", edit_line(text, "Velocities", 27, 1, "1e300").encode(), LAMMPS,
            ["grain 27", "speed"])
    refused(d, "type 7", edit_line(text, "Atoms # sphere", 30, 1, "7").encode(), LAMMPS,
            ["grain 30", "type 7"])


def hdf5_cases(d):
    status, pk = upload(d, h5_bytes(None), HDF5)
    check(status == 201, "the sound HDF5 packing: %d %r" % (status, pk))
    a, _lo, _hi = lattice_arrays()
    pos = a["position"].copy()
    pos[20, 2] = 1e15
    refused(d, "z = 1e15", h5_bytes(None, position=pos), HDF5, ["grain 21", "outside the box"])
    vel = a["velocity"].copy()
    vel[3, 0] = 1e300
    refused(d, "vx = 1e300", h5_bytes(None, velocity=vel), HDF5, ["grain 4", "speed"])
    ids = a["id"].copy()
    ids[10] = ids[11]
    refused(d, "duplicate ids", h5_bytes(None, id=ids), HDF5, ["grain id 12 appears twice"])
    summary = {"summary_n": numpy.int64(36), "summary_n_mobile": numpy.int64(24),
               "summary_r_min_m": 0.0015, "summary_r_max_m": 0.0015,
               "summary_mobile_d_mean_m": 0.003, "summary_density_r_min_kg_m3": 2500.0}
    rad = a["radius"].copy()
    rad[30] = 0.002
    refused(d, "radius outside the summary", h5_bytes(None, summary=summary, radius=rad), HDF5,
            ["grain 31", "declared range"])
    body = h5_bytes(oversized)
    check(len(body) < 64 * 1024, "the oversized case is small: %d bytes" % len(body))
    refused(d, "dataset larger than n_grains", body, HDF5, ["position", "36 grains"])
    body = h5_bytes(never_written)
    check(len(body) < 64 * 1024, "the fill-value case is small: %d bytes" % len(body))
    refused(d, "3e6 grains in fill values", body, HDF5,
            ["declares 3000000 grains", "in a body this size"])
    refused(d, "omega never written", h5_bytes(omega_unwritten), HDF5,
            ["omega", "never written"])
    body = h5_bytes(compressed_many)
    refused(d, "2e5 grains in %d bytes" % len(body), body, HDF5,
            ["declares 200000 grains", "in a body this size"])


def sweep_on(pid, timestep_s):
    spec = by_id(pid, timestep_s=timestep_s)
    spec["params"]["theta_deg"] = [10]
    return spec


def refused_sweep(d, what, spec, field, words):
    status, answer, _h = d.post_json(spec)
    err = (answer or {}).get("error", {})
    check(status == 422 and err.get("field") == field, "%s: %d %r" % (what, status, answer))
    for w in words:
        check(w in err.get("message", ""), "%s: %r not in %r" % (what, w, err.get("message")))


def fast_grain_cases(d):
    """Grains within the upload's bound (1000 m/s) but faster than a sweep's
    time step allows (r_min / dt: 250 m/s at 6e-6 s for these 1.5 mm
    radii) are accepted as packings and refused when a sweep names them
    (issue 15: once a 201 and then a failed job), on the time step it
    gives, else on the packing; the summary keeps the fastest grains, and
    a stored file without them is read whole.  Likewise a time step above
    the Rayleigh time of a light grain (the engine's, not the smallest
    grain's)."""
    text, _grains = lattice_lammps_data()
    status, fast = upload(d, edit_line(text, "Velocities", 27, 1, "500").encode(), LAMMPS)
    check(status == 201, "a grain at 500 m/s is a packing: %d %r" % (status, fast))
    a, _lo, _hi = lattice_arrays()
    omega = a["omega"].copy()
    omega[4, 1] = 300 / 0.0015
    status, spin = upload(d, h5_bytes(None, omega=omega), HDF5)
    check(status == 201, "a spin of 300 m/s is a packing: %d %r" % (status, spin))
    if not fast or not spin:
        return
    rule = "a time step of 6e-06 s allows at most 250 m/s"
    refused_sweep(d, "500 m/s at 6e-6 s", sweep_on(fast["id"], 6e-6), "params.timestep_s",
                  ["grain 27 of the packing has a speed of 500 m/s", rule, "r_min / dt"])
    refused_sweep(d, "spin at 6e-6 s", sweep_on(spin["id"], 6e-6), "params.timestep_s",
                  ["grain 5 of the packing has a surface speed of its spin of 300 m/s", rule])
    refused_sweep(d, "500 m/s, auto", sweep_on(fast["id"], "auto"), "params.packing.id",
                  ["grain 27 of the packing has a speed of 500 m/s", "allows at most"])
    path = os.path.join(d.data_dir, "packings", fast["id"] + ".h5")
    with h5py.File(path, "r") as f:
        kept = {k: f["packing"].attrs[k] for k in f["packing"].attrs if "speed_max" in k}
    check(abs(kept.get("summary_speed_max_m_s", 0) - 500) < 1e-3
          and kept.get("summary_speed_max_id") == 27,
          "the summary's fastest grain: %r" % kept)
    with h5py.File(path, "r+") as f:  # as a packing stored before issue 15
        for k in kept:
            del f["packing"].attrs[k]
    refused_sweep(d, "500 m/s, no summary of it", sweep_on(fast["id"], 6e-6),
                  "params.timestep_s", ["grain 27 of the packing has a speed of 500 m/s"])
    # a mobile grain 100 times lighter than the rest has a Rayleigh time ten
    # times shorter than the smallest (first) grain's: the engine's T_R
    status, light = upload(d, edit_line(text, "Atoms # sphere", 27, 3, "25").encode(), LAMMPS)
    check(status == 201, "a light grain is a packing: %d %r" % (status, light))
    if light:
        refused_sweep(d, "5e-5 s, a light grain", sweep_on(light["id"], 5e-5),
                      "params.timestep_s",
                      ["a time step of 5e-05 s is above the Rayleigh time 1.8",
                       "radius 0.0015 m and density 25 kg/m^3"])
    status, job, _h = d.post_json(sweep_on(fast["id"], 1e-6))
    check(status == 201, "at 1e-6 s it may run: %d %r" % (status, job))
    if status == 201:
        d.request("DELETE", "/v1/jobs/%d" % job["id"])
        d.wait_state(job["id"], ("cancelled", "succeeded", "failed"), timeout=120)


def test(binary, *_unused):
    d = Daemon(binary, workers=1).start()
    try:
        lammps_cases(d)
        hdf5_cases(d)
        rows = d.sql("SELECT id FROM packings")
        check(sorted(r[0] for r in rows) == [1, 2], "only the sound packings stored: %r" % rows)
        files = sorted(os.listdir(os.path.join(d.data_dir, "packings")))
        check(files == ["pk-0001.h5", "pk-0002.h5"], "packings/ holds %r" % files)
        fast_grain_cases(d)
        check(d.stop() == 0, "clean exit\n" + d.log_text())
    finally:
        d.cleanup()


if __name__ == "__main__":
    main(test)
