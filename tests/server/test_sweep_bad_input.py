"""test_sweep_bad_input: issue 5's table of bad dem_sweep submissions over
HTTP, against a daemon whose config limits MPI ranks and cost: each is
answered 422 validation_failed with `field` naming the offending field and
a message that says what is wrong (the cost refusal gives its estimate;
the paper-fig2 preset is refused for its cost too);
no job is stored (the one packing uploaded for the side-walls case is) and
the daemon stays up."""
import json
import os

from harness import Daemon, check, main
from sweep_util import lattice_lammps_data, require_sweep_kind, sweep_spec

LIMITS = "sweep_max_mpi_ranks = 2\nsweep_max_grain_steps = 1e9\n"
FROM_ID = ("grains", "box", "prepare")  # a packing by id fixes these

# (what, params overrides (None deletes), field, words in the message)
CASES = [
    ("angle at 60 degrees", {"theta_deg": [20, 60]}, "params.theta_deg[1]", ["< 60"]),
    ("negative angle", {"theta_deg": [-1]}, "params.theta_deg[0]", [">= 0"]),
    ("one angle out of range", {"theta_deg": 75}, "params.theta_deg[0]", ["< 60"]),
    ("diameters min > max", {"grains": {"count": 200, "diameter_m": [0.0042, 0.0026]}},
     "params.grains.diameter_m", ["larger than the maximum"]),
    ("box of one grain", {"box": {"L_x_d": 1, "L_y_d": 4}}, "params.box.L_x_d", ["at least"]),
    ("more grains than fit", {"grains": {"count": 100000, "diameter_m": [0.0026, 0.0042]},
                              "box": {"L_x_d": 8, "L_y_d": 4, "L_z_d": 10}},
     "params.grains.count", ["do not fit"]),
    ("zero run", {"run_steps": None, "run_s": 0}, "params.run_s", ["> 0"]),
    ("negative run", {"run_steps": None, "run_s": -1.0}, "params.run_s", ["> 0"]),
    ("zero settling time", {"prepare": {"settle_s": 0}}, "params.prepare.settle_s", ["> 0"]),
    ("negative time step", {"timestep_s": -6e-6}, "params.timestep_s", []),
    ("window longer than the run", {"average_last_steps": 4000}, "params.average_last_steps",
     ["longer than the run"]),
    ("window longer than the run, seconds", {"run_steps": None, "average_last_steps": None,
                                            "run_s": 0.01, "average_last_s": 0.02},
     "params.average_last_s", ["longer than the run"]),
    ("unknown engine", {"engine": "gpu"}, "params.engine", ["native", "lammps"]),
    # params.tilt (issue 13 item 3)
    ("tilt chain with one angle", {"theta_deg": [20], "tilt": {"chain": "up"}},
     "params.tilt.chain", ["at least two angles"]),
    ("tilt chain up, angles descending", {"theta_deg": [35, 10], "tilt": {"chain": "up"}},
     "params.theta_deg[1]", ["ascending"]),
    ("unknown tilt mode", {"tilt": {"mode": "gradual"}}, "params.tilt.mode", ["sudden", "ramp"]),
    ("tilt ramp without a rate", {"tilt": {"mode": "ramp"}}, "params.tilt.rate_deg_per_s",
     ["required"]),
    ("tilt ramp rate 0", {"tilt": {"mode": "ramp", "rate_deg_per_s": 0}},
     "params.tilt.rate_deg_per_s", ["> 0"]),
    ("tilt ramp into the averaging window", {"tilt": {"mode": "ramp", "rate_deg_per_s": 1000}},
     "params.tilt.rate_deg_per_s", ["before the averaging window"]),
    ("tilt chain with engine lammps", {"engine": "lammps", "tilt": {"chain": "up"}},
     "params.tilt", ["native"]),
    ("MPI ranks above the server's maximum", {"engine": "lammps", "mpi_ranks": 4}, "params.mpi_ranks",
     ["at most 2"]),
    ("cost above the server's limit", {"run_steps": 10000000, "average_last_steps": 5000000}, "params",
     ["estimated cost", "4.004e+09 grain-steps", "1e+09"]),
    ("unknown packing id", {"packing": {"id": "pk-0042"}}, "params.packing.id", ["no packing"]),
    ("malformed packing id", {"packing": {"id": "../creepd.db"}}, "params.packing.id", []),
    ("server path", {"packing": {"file": "/etc/passwd"}}, "params.packing.file", ["server paths"]),
    ("restitution below coeff_restitution's calibration (once accepted, then failed in the engine)",
     {"contact": {"E_Pa": 5e6, "restitution": 0.0005}}, "params.contact.restitution",
     ["[0.001, 1]", "coeff_restitution", "0.0005"]),
    ("tsuji restitution 0", {"contact": {"E_Pa": 5e6, "damping": "tsuji", "restitution": 0}},
     "params.contact.restitution", ["(0, 1]"]),
    ("unknown velocity window", {"velocity_window": "final"}, "params.velocity_window",
     ["average_last", "since_tilt"]),
    ("since_tilt with engine lammps (its dumps cover only the averaging window)",
     {"engine": "lammps", "contact": {"E_Pa": 5e6, "damping": "tsuji"},
      "velocity_window": "since_tilt"}, "params.velocity_window", ["since_tilt", "lammps"]),
    ("side walls in a box narrower than 3 d_max",
     {"grains": {"count": 200, "diameter_m": [0.001, 0.005]}, "side_walls": {"type": "flat"}},
     "params.side_walls", ["narrower than 3 d_max"]),
    ("unknown side wall type", {"side_walls": {"type": "smooth"}}, "params.side_walls.type",
     ["\"flat\", \"rough\""]),
    ("negative side wall friction", {"side_walls": {"type": "flat", "friction": -0.1}},
     "params.side_walls.friction", ["[0, 10]"]),
    ("unknown field", {"thetas": [1]}, "params.thetas", []),
    ("no angles", {"theta_deg": None}, "params.theta_deg", []),
]

# Sparse, timed perturbation (issue 13 item 2).
SPARSE_PERTURBATION_CASES = [
    ("perturbation fraction 0", {"perturbation_fraction": 0}, "params.perturbation_fraction", ["> 0"]),
    ("perturbation fraction 1.5", {"perturbation_fraction": 1.5}, "params.perturbation_fraction",
     ["<= 1"]),
    ("kick interval below the time step", {"perturbation_interval_s": 1e-12},
     "params.perturbation_interval_s", ["shorter than the time step"]),
    ("kick interval and kick steps", {"perturbation_interval_s": 1e-3, "perturbation_every": 5},
     "params.perturbation_interval_s", ["not both"]),
    ("sparse kicks on LAMMPS", {"engine": "lammps", "contact": {"damping": "tsuji"},
                                "perturbation_fraction": 0.5},
     "params.perturbation_fraction", ['"native"']),
]


def spec_for(over):
    spec = sweep_spec(name="bad")
    p = spec["params"]
    if "packing" in over:
        for k in FROM_ID:
            p.pop(k)
    for k, v in over.items():
        if v is None:
            p.pop(k, None)
        else:
            p[k] = v
    return spec


def test(binary, *_unused):
    d = Daemon(binary, workers=1)
    conf = d.data_dir + ".conf"
    with open(conf, "w") as f:
        f.write(LIMITS)
    d.extra = ["--config", conf]
    d.start()
    require_sweep_kind(d)
    try:
        for what, over, field, words in CASES + SPARSE_PERTURBATION_CASES:
            status, body, _ = d.post_json(spec_for(over))
            check(status == 422, "%s: %d %r" % (what, status, body))
            err = body["error"]
            check(err["code"] == "validation_failed" and err.get("field") == field,
                  "%s: field %r, want %r (%s)" % (what, err.get("field"), field, err["message"]))
            check(err["message"].startswith(field + ":"), "%s: message %r" % (what, err["message"]))
            for w in words:
                check(w in err["message"], "%s: %r not in %r" % (what, w, err["message"]))
        # side walls on a packing stored periodic: its grains straddle y = 0
        text, _ = lattice_lammps_data(nx=8, ny=6, nz=4)
        status, hdrs, data = d.request("POST", "/v1/packings", text.encode(),
                                       {"Content-Type": "application/x-lammps-data"})
        check(status == 201, "upload: %d %r" % (status, data))
        pid = json.loads(data)["id"]
        status, body, _ = d.post_json(spec_for({"packing": {"id": pid},
                                                "side_walls": {"type": "flat"}}))
        err = body.get("error", {}) if isinstance(body, dict) else {}
        check(status == 422 and err.get("field") == "params.side_walls" and
              "built periodic in y" in err.get("message", ""),
              "side walls on a periodic packing: %d %r" % (status, body))
        # presets (docs/sweep.md, "Presets"): an unknown name, and the paper's
        # system over this daemon's cost limit
        status, body, _ = d.post_json(dict(sweep_spec(), preset="paper"))
        check(status == 422 and body["error"]["field"] == "preset" and
              'must be one of "paper-fig2", "paper-fig2-small", got "paper"' in body["error"]["message"],
              "preset: %r" % body)
        status, body, _ = d.post_json({"kind": "dem_sweep", "preset": "paper-fig2"})
        check(status == 422 and body["error"]["field"] == "params" and
              "limit of 1e+09 grain-steps" in body["error"]["message"], "paper-fig2: %r" % body)
        check(d.sql("SELECT count(*) FROM jobs")[0][0] == 0, "nothing stored")
        check(d.get("/v1/health")[0] == 200, "the daemon is up")
        check(d.stop() == 0, "clean exit\n" + d.log_text())
    finally:
        d.cleanup()
        os.unlink(conf)


if __name__ == "__main__":
    main(test)
