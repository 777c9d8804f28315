#!/usr/bin/python3
"""test_contact_rules: the contact parameters have one set of rules.

The same edge values of params.contact (just inside and just outside each
bound, for each damping mode, restitution 0.0005 among them) go to

  * the dem kind's validator (dem_validate_spec),
  * the dem_sweep kind's validator (sweep_validate_spec),
  * the engine's own check, dem_params_check, on the raw values
    (contact_check_tool),
  * schemas/dem.schema.json and schemas/dem_sweep.schema.json,

and all five must agree: accept or reject, and a rejection names the same
field (params.contact.KEY) everywhere, with the same message from the three
C checks (they are one function; the engine holds damping as an enum, so an
unknown damping name is worded by the reader).  The schemas' model enum must be the
registry's list of laws.

usage: test_contact_rules.py SCHEMAS_DIR DEM_VALIDATOR SWEEP_VALIDATOR
                             CONTACT_TOOL WORK_DIR
"""
import json
import os
import subprocess
import sys

import jsonschema

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from schema_verdicts import schema_error_paths  # noqa: E402


# (contact object, None when accepted, else the field the rejection names)
def cases():
    c = []
    def add(contact, bad_key=None):
        c.append((contact, None if bad_key is None else "params.contact." + bad_key))
    add({})
    for damping in ({}, {"damping": "coeff_restitution"}, {"damping": "tsuji"},
                    {"damping": "coeff_restitution", "limit_damping": True},
                    {"damping": "tsuji", "limit_damping": True}):
        tsuji = damping.get("damping") == "tsuji"
        edges = [
            ("E_Pa", 1e-6, 1), ("E_Pa", 0, 0), ("E_Pa", -1.0, 0),
            ("E_Pa", 1e13, 1), ("E_Pa", 1.0000001e13, 0),
            ("poisson", -0.99, 1), ("poisson", -0.9900001, 0),
            ("poisson", 0.5, 1), ("poisson", 0.5000001, 0), ("poisson", 0, 1),
            ("friction", 0, 1), ("friction", -1e-9, 0),
            ("friction", 10, 1), ("friction", 10.000001, 0),
            ("restitution", 1, 1), ("restitution", 1.0000001, 0),
            ("restitution", 0.001, 1), ("restitution", 0.000999, tsuji),
            ("restitution", 0.0005, tsuji), ("restitution", 1e-12, tsuji),
            ("restitution", 0, 0), ("restitution", -1e-9, 0),
            ("tangential_damping", 0, 1), ("tangential_damping", -1e-9, 0),
            ("tangential_damping", 100, 1), ("tangential_damping", 100.0001, 0),
        ]
        for key, value, ok in edges:
            add(dict(damping, **{key: value}), None if ok else key)
    add({"damping": "viscoelastic"}, "damping")
    add({"model": "hooke"}, "model")
    add({"model": "hertz_mindlin", "E_Pa": 5e10, "poisson": 0.45, "friction": 0.5,
         "restitution": 0.01, "damping": "coeff_restitution",
         "tangential_damping": 1.0, "limit_damping": False})
    return c


def dem_spec(contact):
    return {"kind": "dem", "params": {"packing": {"hdf5": "packing.h5"}, "theta_deg": 20,
                                      "steps": 100, "contact": contact}}


def sweep_spec(contact):
    # a packing by id: no preparation, so that no derived step count depends
    # on the modulus (an extreme E only changes the time step)
    return {"kind": "dem_sweep", "params": {
        "packing": {"id": "pk1"}, "theta_deg": [20], "run_steps": 100,
        "average_last_steps": 50, "samples": 10, "blocks": 2, "bins": 5,
        "seed": 1, "contact": contact}}


def verdicts(cmd):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    v = {}
    for line in out.splitlines():
        parts = line.split("\t")
        v[parts[0]] = ("OK", None, None) if parts[1] == "OK" else ("ERR", parts[2], parts[3])
    return v


def schema_verdict(check, spec):
    errors = list(check.iter_errors(spec))
    if not errors:
        return ("OK", set())
    return ("ERR", set().union(*(schema_error_paths(e) for e in errors)))


def main():
    schemas, dem_validator, sweep_validator, tool, work = sys.argv[1:6]
    os.makedirs(work, exist_ok=True)
    with open(os.path.join(schemas, "dem.schema.json")) as f:
        dem_schema = json.load(f)
    with open(os.path.join(schemas, "dem_sweep.schema.json")) as f:
        sweep_schema = json.load(f)
    store = {"dem.schema.json": dem_schema, "dem_sweep.schema.json": sweep_schema}
    dem_check = jsonschema.Draft202012Validator(dem_schema)
    sweep_check = jsonschema.Draft202012Validator(
        sweep_schema, resolver=jsonschema.RefResolver.from_schema(sweep_schema, store=store))

    failures = []
    models = subprocess.run([tool, "--models"], check=True, capture_output=True,
                            text=True).stdout.split()
    enum = dem_schema["$defs"]["contact"]["properties"]["model"]["enum"]
    if enum != models:
        failures.append(f"schema model enum {enum} is not the registry's {models}")
    if sweep_schema["$defs"]["contact"].get("$ref") != "dem.schema.json#/$defs/contact":
        failures.append("dem_sweep's contact is not dem's")

    table = cases()
    dem_files, sweep_files = [], []
    for i, (contact, _) in enumerate(table):
        for files, make, tag in ((dem_files, dem_spec, "dem"), (sweep_files, sweep_spec, "sweep")):
            path = os.path.join(work, f"{tag}-{i:03d}.json")
            with open(path, "w") as f:
                json.dump(make(contact), f)
            files.append(path)
    packing = os.path.join(work, "packing.h5")
    sweep_v = verdicts([sweep_validator, "--make-packing", packing, "--base-dir", work,
                        *sweep_files])
    dem_v = verdicts([dem_validator, "--base-dir", work, *dem_files])
    engine_v = verdicts([tool, *dem_files])

    rejected = 0
    for i, (contact, want) in enumerate(table):
        what = json.dumps(contact)
        c_side = {"dem kind": dem_v[dem_files[i]], "dem_sweep kind": sweep_v[sweep_files[i]],
                  "engine": engine_v[dem_files[i]]}
        s_side = {"dem schema": schema_verdict(dem_check, dem_spec(contact)),
                  "dem_sweep schema": schema_verdict(sweep_check, sweep_spec(contact))}
        want_v = "OK" if want is None else "ERR"
        for name, v in c_side.items():
            if v[0] != want_v:
                failures.append(f"{what}: {name} says {v[0]} ({v[2]}), want {want_v}")
            elif want and v[1] != want:
                failures.append(f"{what}: {name} blames {v[1]!r}, want {want!r} ({v[2]})")
        for name, (v, blamed) in s_side.items():
            if v != want_v:
                failures.append(f"{what}: {name} says {v}, want {want_v}")
            elif want and want not in blamed:
                failures.append(f"{what}: {name} blames {sorted(blamed)}, want {want!r}")
        # one function words them all; only a name the engine holds as an
        # enum (damping) reaches it as something else than the spec's text
        key = want.rsplit(".", 1)[1] if want else None
        numeric = key is not None and not isinstance(contact.get(key), str)
        messages = {v[2] for n, v in c_side.items() if numeric or n != "engine"}
        if want and len(messages) != 1:
            failures.append(f"{what}: the C checks word it differently: {sorted(messages)}")
        if want:
            rejected += 1
            print(f"{what}: {c_side['engine'][2]}")
    for f in failures:
        print("FAIL", f)
    print(f"{len(table)} contact objects ({rejected} rejected) x 5 checks, "
          f"{len(failures)} disagreements")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
