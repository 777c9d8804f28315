#!/usr/bin/python3
"""test_sweep_schema: schemas/dem_sweep.schema.json and the engine's
validation of `dem_sweep` agree on every example: schemas/examples/
dem_sweep-*.json pass both, schemas/examples/bad/dem_sweep-*.json fail both,
and for a bad one the field the engine names (or an ancestor below params)
is among the places the schema's errors point at.  Cross-field rules the
schema cannot express (d_min > d_max, window longer than the run, grains
that do not fit, cost and server limits) are the bad-input table of
test_sweep_spec.c.

usage: test_sweep_schema.py SCHEMAS_DIR VALIDATOR WORK_DIR
"""
import glob
import json
import os
import re
import sys

import jsonschema

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from schema_verdicts import check_blame, check_good, engine_verdicts, report  # noqa: E402


def engine_paths(field):
    """The engine's field ("params.theta_deg[1]") as dotted paths, with its
    ancestors below params ("params.theta_deg")."""
    dotted = re.sub(r"\[(\d+)\]", r".\1", field)
    parts = dotted.split(".")
    out = {dotted}
    for n in range(2, len(parts)):
        out.add(".".join(parts[:n]))
    return out


def main():
    schemas, validator, work = sys.argv[1:4]
    os.makedirs(work, exist_ok=True)
    with open(os.path.join(schemas, "dem_sweep.schema.json")) as f:
        schema = json.load(f)
    with open(os.path.join(schemas, "dem.schema.json")) as f:
        dem_schema = json.load(f)
    jsonschema.Draft202012Validator.check_schema(schema)
    resolver = jsonschema.RefResolver.from_schema(
        schema, store={"dem.schema.json": dem_schema, "dem_sweep.schema.json": schema})
    check = jsonschema.Draft202012Validator(schema, resolver=resolver)
    good = sorted(glob.glob(os.path.join(schemas, "examples", "dem_sweep-*.json")))
    bad = sorted(glob.glob(os.path.join(schemas, "examples", "bad", "dem_sweep-*.json")))
    assert len(good) >= 4 and len(bad) >= 15, (good, bad)
    verdicts = engine_verdicts([validator, "--make-packing", os.path.join(work, "packing.h5"),
                                "--base-dir", work, *good, *bad])
    failures = []
    check_good(check, good, verdicts, failures)
    for path in bad:
        with open(path) as f:
            errors = list(check.iter_errors(json.load(f)))
        eng = verdicts[path]
        if not errors:
            failures.append(f"{path}: schema accepts it")
        if eng[0] != "ERR":
            failures.append(f"{path}: engine accepts it")
            continue
        check_blame(path, errors, eng, lambda field, blamed: engine_paths(field) & blamed, failures)
    return report(failures, good, bad)


if __name__ == "__main__":
    sys.exit(main())
