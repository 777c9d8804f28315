"""open_dataset: a result file (docs/results-hdf5.md) as one xarray.Dataset
with named dimensions, coordinates and units (the `units` and `long_name`
attributes of the file), and the file's root attributes (creepd_version,
job_id, spec_hash, spec, created_utc, kind, ...) as the dataset's:

  landscape  z_m (time, x), S and q_m2_per_yr (time, x_face): the snapshots,
             with the final profile as z_final_m (x) and the exact steady
             state as z_steady_m (x) where it exists; coordinates time (yr),
             x and x_face (m).
  dem_sweep  every profile field (u_x_m_s, mu, packing_fraction, ... and
             their _err) by (theta, perturbation, z), z the depth bin (0 at
             the floor); z_m (theta, perturbation, z) is each angle's bin
             centre height, since the bins follow each angle's layer;
             z_c_m, u_x_c_m_s, mu_c (theta, perturbation) where found.  An
             angle that failed is NaN.
  flux_fit   the field data q_m2_per_yr (point) against S (point), and each
             fitted law <law>_q_m2_per_yr on the gradient grid S_grid.
"""
import h5py
import numpy as np
import xarray as xr


def _attrs(obj):
    return {k: (v.decode() if isinstance(v, bytes) else v) for k, v in obj.attrs.items()
            if k not in ("CLASS", "NAME", "REFERENCE_LIST", "DIMENSION_LIST")}


def _var(dims, ds):
    return xr.Variable(dims, ds[()], attrs=_attrs(ds))


def _landscape(f):
    snaps = sorted((k for k in f["snapshots"] if k.isdigit()), key=int)
    grid = f["grid"]
    coords = {"x": _var(("x",), grid["x_m"]), "x_face": _var(("x_face",), grid["x_face_m"]),
              "time": _var(("time",), f["snapshots/t_yr"])}
    data = {}
    for name, dim in (("z_m", "x"), ("S", "x_face"), ("q_m2_per_yr", "x_face")):
        rows = [f["snapshots/%s/%s" % (k, name)][()] for k in snaps]
        first = f["final"][name]
        stacked = np.stack(rows) if rows else np.empty((0, first.shape[0]))
        data[name] = xr.Variable(("time", dim), stacked, attrs=_attrs(first))
    data["z_final_m"] = _var(("x",), f["final/z_m"])
    data["z_final_m"].attrs["long_name"] = "elevation at the end of the run"
    ex = f["steady_state_exact"]
    if ex.attrs.get("exists", 0):
        data["z_steady_m"] = _var(("x",), ex["z_m"])
        data["z_steady_m"].attrs["long_name"] = "exact steady-state elevation"
    return xr.Dataset(data, coords=coords)


def _angle_groups(f):
    for t in f["theta_deg"][()]:
        for a in f["perturbation_m"][()]:
            name = "theta_deg=%.10g/perturbation_m=%.10g" % (t, a)
            yield t, a, (f[name] if name in f else None)


def _sweep(f):
    thetas, amps = f["theta_deg"][()], f["perturbation_m"][()]
    groups = [g for _, _, g in _angle_groups(f) if g is not None and "profile" in g]
    if not groups:
        raise ValueError("the sweep has no finished angle")
    prof0 = groups[0]["profile"]
    n_bins = prof0["z_m"].shape[0]
    fields = [k for k in prof0 if isinstance(prof0[k], h5py.Dataset) and prof0[k].ndim == 1]
    cube = {k: np.full((len(thetas), len(amps), n_bins), np.nan) for k in fields}
    scalars = {k: np.full((len(thetas), len(amps)), np.nan) for k in ("z_c_m", "u_x_c_m_s", "mu_c")}
    for (i, j), (_, _, g) in zip(np.ndindex(len(thetas), len(amps)), _angle_groups(f)):
        if g is None or "profile" not in g:
            continue
        for k in fields:
            if k in g["profile"] and g["profile"][k].shape[0] == n_bins:
                cube[k][i, j] = g["profile"][k][()]
        tr = g.get("transition")
        for k in scalars:
            if tr is not None and k in tr.attrs:
                scalars[k][i, j] = tr.attrs[k]
    data = {k: xr.Variable(("theta", "perturbation", "z"), v, attrs=_attrs(prof0[k]))
            for k, v in cube.items() if k != "z_m"}
    data.update({k: xr.Variable(("theta", "perturbation"), v) for k, v in scalars.items()})
    coords = {"theta": _var(("theta",), f["theta_deg"]),
              "perturbation": _var(("perturbation",), f["perturbation_m"]),
              "z_m": xr.Variable(("theta", "perturbation", "z"), cube["z_m"],
                                 attrs=_attrs(prof0["z_m"]))}
    return xr.Dataset(data, coords=coords)


def _flux_fit(f):
    d, c = f["data"], f["curves"]
    data = {"q_m2_per_yr": _var(("point",), d["q_m2_per_yr"])}
    if "q_err_m2_per_yr" in d:
        data["q_err_m2_per_yr"] = _var(("point",), d["q_err_m2_per_yr"])
    for k in c:
        if k != "S":
            data[k] = _var(("S_grid",), c[k])
    coords = {"S": _var(("point",), d["S"]), "S_grid": _var(("S_grid",), c["S"])}
    return xr.Dataset(data, coords=coords)


BUILDERS = {"landscape": _landscape, "dem_sweep": _sweep, "flux_fit": _flux_fit}


def open_dataset(path):
    """The result file at path as an xarray.Dataset (loaded into memory)."""
    with h5py.File(path, "r") as f:
        attrs = _attrs(f)
        kind = attrs.get("kind")
        if kind not in BUILDERS:
            raise ValueError("%s: no dataset layout for kind %r" % (path, kind))
        ds = BUILDERS[kind](f)
    ds.attrs.update(attrs)
    return ds
