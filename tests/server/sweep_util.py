"""sweep_util: small dem_sweep specs and packings for the daemon's sweep and
packing tests, and the comparison of two sweeps' results.

The sweep is tests/sweep's fixture (200 grains in an 8 x 4 d_mean box,
softened E, two angles below and well above repose, short runs) with the
time step and skin given explicitly, so that a sweep from the same packing
named by id runs the same steps.  It takes about a second in a release
build.
"""
import copy
import json
import math
import os

from harness import Failure


def sweep_params(**over):
    p = {"grains": {"count": 200, "diameter_m": [0.0026, 0.0042]},
         "box": {"L_x_d": 8, "L_y_d": 4},
         "contact": {"E_Pa": 5e6, "damping": "tsuji"},
         "prepare": {"settle_s": 0.12}, "timestep_s": 6e-6, "skin_m": 0.001,
         "theta_deg": [10, 35], "run_steps": 3000, "average_last_steps": 1500,
         "samples": 20, "blocks": 5, "bins": 10, "seed": 3}
    p.update(copy.deepcopy(over))
    return p


def sweep_spec(name="sweep-test", **over):
    return {"kind": "dem_sweep", "name": name, "params": sweep_params(**over)}


def require_sweep_kind(d):
    """Fails the test when this creepd has no dem_sweep kind (it always
    should: every kind is built)."""
    status, version, _ = d.get("/v1/version")
    if "dem_sweep" not in version.get("kinds", []):
        d.cleanup()
        raise Failure("dem_sweep is not built into this creepd")


# Keys that say how a run went rather than what it measured.
RUN_ONLY = {"wall_s", "resumed", "partial", "job_id", "packing_id", "prepare"}


def science(value):
    """The result without wall times and resume flags, for exact comparison."""
    if isinstance(value, dict):
        return {k: science(v) for k, v in value.items() if k not in RUN_ONLY}
    if isinstance(value, list):
        return [science(v) for v in value]
    return value


def first_difference(a, b, path="result"):
    """None if a == b exactly (NaN-free JSON), else where they differ."""
    if type(a) is not type(b) and not (isinstance(a, (int, float)) and isinstance(b, (int, float))):
        return "%s: %r vs %r" % (path, a, b)
    if isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                return "%s.%s: only in one" % (path, k)
            d = first_difference(a[k], b[k], path + "." + k)
            if d:
                return d
        return None
    if isinstance(a, list):
        if len(a) != len(b):
            return "%s: lengths %d vs %d" % (path, len(a), len(b))
        for i, (x, y) in enumerate(zip(a, b)):
            d = first_difference(x, y, "%s[%d]" % (path, i))
            if d:
                return d
        return None
    if a != b:
        return "%s: %r vs %r" % (path, a, b)
    return None


def lattice_lammps_data(nx=4, ny=3, nz=3, d=0.003, rho=2500.0, frozen_layers=1):
    """A LAMMPS data file (atom_style sphere) of a simple cubic lattice of
    grains of diameter d; the bottom layers are type 2 (the frozen base).
    Returns (text, grains) with grains a list of (id, type, d, rho, x, y, z)."""
    grains = []
    gid = 0
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                gid += 1
                grains.append((gid, 2 if k < frozen_layers else 1, d, rho,
                               (i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d))
    lines = ["lattice packing for creepd tests", "",
             "%d atoms" % len(grains), "2 atom types", "",
             "0 %r xlo xhi" % (nx * d), "0 %r ylo yhi" % (ny * d), "0 %r zlo zhi" % ((nz + 2) * d),
             "", "Atoms # sphere", ""]
    lines += ["%d %d %r %r %r %r %r 0 0 0" % g for g in grains]
    lines += ["", "Velocities", ""]
    lines += ["%d 0 0 %r 0 0 0" % (g[0], 0.001 * g[0]) for g in grains]
    return "\n".join(lines) + "\n", grains


def sphere_mass(d, rho):
    return rho * math.pi / 6.0 * d ** 3


def submit(d, spec):
    """POST a whole spec; returns the job (201 required)."""
    status, job, _ = d.post_json(spec)
    if status != 201:
        raise AssertionError("submit %r -> %d %r" % (spec.get("name"), status, job))
    return job
