#!/usr/bin/python3
"""test_sweep_schema: schemas/dem_sweep.schema.json and the engine's
validation of `dem_sweep` agree on every example: schemas/examples/
dem_sweep-*.json pass both, schemas/examples/bad/dem_sweep-*.json fail both,
and for a bad one the field the engine names (or an ancestor below params)
is among the places the schema's errors point at.  Cross-field rules the
schema cannot express (d_min > d_max, window longer than the run, grains
that do not fit, cost and server limits) are the bad-input table of
test_sweep_spec.c.  A bad example may also be wrapped, as
schemas/examples/README.md describes ({"spec": ..., "field": F,
"rule_contains": T, "schema_rejects": false}): the engine must name F
exactly with a message containing T, and with schema_rejects false (a rule
that needs the resolved time step, such as perturbation_interval_s below dt,
or the packing, such as side walls on a periodic packing) the schema must
accept it.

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


def unwrap(path, work):
    """(spec path the validator reads, spec, expectation or None): wrapped
    bad examples are written out to WORK_DIR, unwrapped."""
    with open(path) as f:
        doc = json.load(f)
    if "spec" not in doc:
        return path, doc, None
    out = os.path.join(work, "unwrapped-" + os.path.basename(path))
    with open(out, "w") as f:
        json.dump(doc["spec"], f)
    return out, doc["spec"], doc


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
    unwrapped = {p: unwrap(p, work) for p in bad}
    verdicts = engine_verdicts([validator, "--make-packing", os.path.join(work, "packing.h5"),
                                "--base-dir", work, *good, *[unwrapped[p][0] for p in bad]])
    verdicts.update({p: verdicts[unwrapped[p][0]] for p in bad})
    failures = []
    check_good(check, good, verdicts, failures)
    for path in bad:
        _, spec, want = unwrapped[path]
        errors = list(check.iter_errors(spec))
        eng = verdicts[path]
        schema_rejects = want is None or want.get("schema_rejects", True)
        if schema_rejects and not errors:
            failures.append(f"{path}: schema accepts it")
        if not schema_rejects and errors:
            failures.append(f"{path}: marked schema_rejects false, but the "
                            f"schema rejects it: {errors[0].message}")
        if eng[0] != "ERR":
            failures.append(f"{path}: engine accepts it")
            continue
        if want is not None and (eng[1] != want["field"] or
                                 want.get("rule_contains", "") not in eng[2]):
            failures.append(f"{path}: engine says {eng[1]!r}: {eng[2]!r}, "
                            f"want {want['field']!r} containing "
                            f"{want.get('rule_contains', '')!r}")
        check_blame(path, errors, eng, lambda field, blamed: engine_paths(field) & blamed, failures)
    return report(failures, good, bad)


if __name__ == "__main__":
    sys.exit(main())
