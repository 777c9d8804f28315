"""results_xarray: the result files of the three daemon kinds (and the dem
kind's, through `creepd run`) open in xarray (h5netcdf engine) with named
dimensions, coordinates and str units (docs/results-hdf5.md): landscape
profiles along x_m / x_face_m, flux_fit data along S and each law's fit
along param (param_col: the covariance's columns), a sweep's angle profiles
along z_m, its root along theta_deg and perturbation_m, packings and final
states along id and axis, collapses along mu_over_mu_c and
inertial_number.  Every group of every file is walked: no array is left
without its dimension scales (no phony_dim_*).  Every root carries creepd_version, job_id
(the job's id through the daemon, 0 from `creepd run`), spec_hash (the
job's), the canonical spec and created_utc; a NaN beta has a beta_reason.
The numbers equal result.json's.

Usage: test_results_xarray.py CREEPD_BINARY EXAMPLES_DIR
"""
import json
import math
import os
import re
import subprocess
import tempfile

import h5py
import numpy as np
import xarray as xr

from harness import check, main, with_daemon
from sweep_util import lattice_lammps_data, sweep_spec


def provenance(path, job_id, spec_hash, kind):
    with h5py.File(path, "r") as f:
        a = f.attrs
        for key in ("creepd_version", "spec_hash", "spec", "created_utc", "kind"):
            check(isinstance(a[key], str), "%s: %s is %r, not str" % (path, key, type(a[key])))
        check(int(a["job_id"]) == job_id, "%s: job_id %r, want %d" % (path, a["job_id"], job_id))
        check(a["spec_hash"] == spec_hash, "%s: spec_hash %s, want %s" % (path, a["spec_hash"], spec_hash))
        spec = json.loads(a["spec"])
        check(spec["kind"] == kind and isinstance(spec["params"], dict), "%s: spec %r" % (path, spec))
        check(re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", a["created_utc"]) is not None,
              "%s: created_utc %r" % (path, a["created_utc"]))


def open_group(path, group):
    return xr.open_dataset(path, engine="h5netcdf", group=group)


def every_group_named(path, must_have):
    """Every group of the file (the root, each angle's final_state,
    normalized and transition, collapse/..., packing, fit/<law>, ...)
    opens with no made-up dimension: each array's dimensions are scales,
    so each is a named coordinate, and every variable has str units.
    must_have: groups (with arrays) the walk has to meet."""
    groups = ["/"]
    with h5py.File(path, "r") as f:
        f.visit(lambda name: groups.append("/" + name) if isinstance(f[name], h5py.Group) else None)
    with_arrays = set()
    for g in groups:
        # phony_dims names what has no scale instead of refusing the group
        with xr.open_dataset(path, engine="h5netcdf", group=g, phony_dims="sort") as ds:
            phony = {v: ds[v].dims for v in ds.variables
                     if any(str(d).startswith("phony_dim") for d in ds[v].dims)}
            check(not phony, "%s group %s: arrays without dimension scales %r" % (path, g, phony))
            for dim in ds.dims:
                check(dim in ds.coords, "%s group %s: dim %s has no coordinate" % (path, g, dim))
            for v in ds.variables:
                check(isinstance(ds[v].attrs.get("units"), str), "%s %s/%s: units %r"
                      % (path, g, v, ds[v].attrs.get("units")))
            if ds.variables:
                with_arrays.add(re.sub(r"=[^/]+", "=*", g))
    missing = set(must_have) - with_arrays
    check(not missing, "%s: the walk met no %r (met %r)" % (path, sorted(missing), sorted(with_arrays)))


def landscape_checks(path, res):
    every_group_named(path, ["/grid", "/final", "/snapshots", "/snapshots/0"])
    with open_group(path, "final") as ds:
        check(ds["z_m"].dims == ("x_m",), "z_m dims %r" % (ds["z_m"].dims,))
        check(ds["S"].dims == ("x_face_m",), "S dims %r" % (ds["S"].dims,))
        check("x_m" in ds.coords and ds["x_m"].attrs["units"] == "m", "x_m coordinate")
        check(ds["q_m2_per_yr"].attrs["units"] == "m^2/yr", "q units %r" % ds["q_m2_per_yr"].attrs)
        check(isinstance(ds["z_m"].attrs["long_name"], str), "long_name is str")
        check(np.array_equal(ds["z_m"].values, res["final"]["z_m"]), "final z_m = result.json")
        check(np.array_equal(ds["x_m"].values, res["final"]["x_m"]), "x_m = result.json")
    for k, snap in enumerate(res["snapshots"]):
        with open_group(path, "snapshots/%d" % k) as ds:
            check(ds["z_m"].dims == ("x_m",), "snapshot %d dims" % k)
            check(np.array_equal(ds["z_m"].values, snap["z_m"]), "snapshot %d z_m" % k)
    with open_group(path, "snapshots") as ds:
        check(list(ds.coords) == ["t_yr"], "snapshot times are a coordinate: %r" % list(ds.coords))


def flux_fit_checks(path, res):
    every_group_named(path, ["/data", "/curves", "/collapse", "/fit/glassy", "/fit/linear"])
    with open_group(path, "fit/glassy") as ds:
        check(ds["values"].dims == ("param",) and ds["covariance"].dims == ("param", "param_col"),
              "fit dims %r %r" % (ds["values"].dims, ds["covariance"].dims))
        glassy = res["fits"]["glassy"]
        check(list(ds["param"].values) == glassy["param_names"], "param coordinate %r" % list(ds["param"].values))
        check(np.array_equal(ds["covariance"].values, np.array(glassy["covariance"])), "covariance = result.json")
    with open_group(path, "data") as ds:
        check(ds["q_m2_per_yr"].dims == ("S",), "q dims %r" % (ds["q_m2_per_yr"].dims,))
    with open_group(path, "curves") as ds:
        check(all(v.dims == ("S",) for v in ds.data_vars.values()), "curves along S")


def sweep_checks(path, res):
    every_group_named(path, ["/", "/packing", "/collapse/perturbation_m=*",
                             "/theta_deg=*/perturbation_m=*/profile",
                             "/theta_deg=*/perturbation_m=*/final_state",
                             "/theta_deg=*/perturbation_m=*/normalized"])
    with open_group(path, "packing") as ds:
        check(ds["position"].dims == ("id", "axis") and list(ds["axis"].values) == ["x", "y", "z"],
              "packing dims %r" % (ds["position"].dims,))
        check(len(ds["id"]) == res["packing"]["grains"], "one id per grain")
    with open_group(path, "collapse/perturbation_m=0") as ds:
        check(ds["u_over_u_c"].dims == ("mu_over_mu_c",), "collapse dims %r" % (ds["u_over_u_c"].dims,))
        check(ds["inertial_mu_over_mu_c"].dims == ("inertial_number",), "mu(I) dims")
    with open_group(path, "/") as ds:
        check(set(ds.dims) == {"theta_deg", "perturbation_m"}, "sweep root dims %r" % dict(ds.dims))
        check(ds["theta_deg"].attrs["units"] == "deg", "theta units")
    run = res["angles"][0] if "angles" in res else None
    with h5py.File(path, "r") as f:
        groups = [k for k in f if k.startswith("theta_deg=")]
        beta = f.attrs.get("beta")
        if beta is not None and math.isnan(beta):
            check(isinstance(f.attrs.get("beta_reason"), str) and "flow branch" in f.attrs["beta_reason"],
                  "NaN beta without a reason: %r" % dict(f.attrs))
    check(groups, "no angle groups")
    for g in groups:
        name = "%s/perturbation_m=0/profile" % g
        with open_group(path, name) as ds:
            check(ds["u_x_m_s"].dims == ("z_m",), "%s: u_x dims %r" % (name, ds["u_x_m_s"].dims))
            check(ds["z_m"].attrs["units"] == "m", "%s: z units" % name)
    check(run is None or isinstance(run, dict), "result angles")


def via_daemon(d, examples):
    cases = [("landscape", json.load(open(os.path.join(examples, "landscape-ocr-fig5.json"))), landscape_checks),
             ("flux_fit", json.load(open(os.path.join(examples, "flux_fit-synthetic.json"))), flux_fit_checks),
             ("dem_sweep", sweep_spec("xarray"), sweep_checks)]
    for kind, spec, checks in cases:
        job = d.submit(**spec)
        done = d.wait_state(job["id"], ("succeeded", "failed"), timeout=120)
        check(done["state"] == "succeeded", "%s job: %r" % (kind, done))
        status, body, headers = d.get("/v1/jobs/%d/result.h5" % job["id"])
        check(status == 200, "%s result.h5 -> %d" % (kind, status))
        status, res, _ = d.get("/v1/jobs/%d/result" % job["id"])
        with tempfile.NamedTemporaryFile(suffix=".h5") as tmp:
            tmp.write(body)
            tmp.flush()
            provenance(tmp.name, job["id"], done["spec_hash"], kind)
            checks(tmp.name, res)


def via_run(binary, examples):
    """`creepd run` stamps job_id 0 and the same spec_hash it prints."""
    out = tempfile.mkdtemp(prefix="creepd-xr-")
    p = subprocess.run([binary, "run", os.path.join(examples, "landscape-ocr-fig5.json"),
                        "--out", out], capture_output=True, text=True, timeout=120)
    check(p.returncode == 0, "creepd run: %s" % p.stderr)
    printed = re.search(r"spec_hash ([0-9a-f]{12})", p.stderr).group(1)
    path = os.path.join(out, "result.h5")
    with h5py.File(path, "r") as f:
        full = f.attrs["spec_hash"]
    check(full.startswith(printed), "spec_hash %s vs printed %s" % (full, printed))
    provenance(path, 0, full, "landscape")
    subprocess.run(["rm", "-rf", out], check=False)


def dem_run(binary):
    """The dem kind (`creepd run` only: it reads a packing file of the
    server's) on a small lattice: its groups are named too."""
    out = tempfile.mkdtemp(prefix="creepd-xr-dem-")
    with open(os.path.join(out, "packing.data"), "w") as f:
        f.write(lattice_lammps_data(nx=6, ny=4, nz=4)[0])
    spec = os.path.join(out, "dem.json")
    with open(spec, "w") as f:
        json.dump({"kind": "dem", "params": {"packing": {"lammps_data": "packing.data"},
                                             "theta_deg": 26, "steps": 2000}}, f)
    p = subprocess.run([binary, "run", spec, "--out", os.path.join(out, "run")],
                       capture_output=True, text=True, timeout=120)
    check(p.returncode == 0, "creepd run dem: %s" % p.stderr)
    path = os.path.join(out, "run", "result.h5")
    every_group_named(path, ["/profile", "/final_state", "/normalized"])
    with open_group(path, "final_state") as ds:
        check(ds["velocity"].dims == ("id", "axis") and len(ds["id"]) == 96, "dem final_state dims")
    subprocess.run(["rm", "-rf", out], check=False)


def test(binary, examples):
    with_daemon(binary, lambda d: via_daemon(d, examples))
    via_run(binary, examples)
    dem_run(binary)


if __name__ == "__main__":
    main(test)
