#!/usr/bin/python3
"""test_sweep_schema: schemas/dem_sweep.schema.json and the engine's
validation of `dem_sweep` agree on every example: schemas/examples/
dem_sweep-*.json pass both, schemas/examples/bad/dem_sweep-*.json fail both,
and for a bad one the field the engine names (or an ancestor below params)
is among the places the schema's errors point at.  Cross-field rules the
schema cannot express (d_min > d_max, window longer than the run, grains
that do not fit, cost and server limits) are the bad-input table of
test_sweep_spec.c.  A bad example may be wrapped as schemas/examples/README.md
describes ({"spec", "field", "rule_contains", "schema_rejects"}): the engine
must then name that field with those words, and with schema_rejects false
(a rule that needs the packing, such as side walls on a periodic packing)
the schema must accept it.

usage: test_sweep_schema.py SCHEMAS_DIR VALIDATOR WORK_DIR
"""
import glob
import json
import os
import re
import subprocess
import sys

import jsonschema


def schema_error_paths(err):
    """Dotted paths an error can be blamed on: its instance path, plus the
    keys named by required / additionalProperties / not-required, and those
    of its sub-errors (oneOf, anyOf)."""
    base = ".".join(str(p) for p in err.absolute_path)
    join = lambda k: f"{base}.{k}" if base else k
    paths = {base}
    v, inst = err.validator, err.instance
    if v == "required":
        paths |= {join(k) for k in err.validator_value if isinstance(inst, dict) and k not in inst}
    elif v == "additionalProperties" and isinstance(inst, dict):
        known = set(err.schema.get("properties", {}))
        paths |= {join(k) for k in inst if k not in known}
    elif v == "not" and isinstance(err.validator_value, dict) and "required" in err.validator_value:
        paths |= {join(k) for k in err.validator_value["required"]}
    for sub in err.context or []:
        paths |= schema_error_paths(sub)
    return paths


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
    wrapped = {}
    for path in bad:
        with open(path) as f:
            doc = json.load(f)
        if "spec" in doc:
            out_path = os.path.join(work, "unwrapped-" + os.path.basename(path))
            with open(out_path, "w") as f:
                json.dump(doc["spec"], f)
            wrapped[path] = (out_path, doc)
    read_as = {p: wrapped[p][0] if p in wrapped else p for p in bad}
    out = subprocess.run([validator, "--make-packing", os.path.join(work, "packing.h5"),
                          "--base-dir", work, *good, *read_as.values()],
                         check=True, capture_output=True, text=True).stdout
    verdicts = {}
    for line in out.splitlines():
        parts = line.split("\t")
        verdicts[parts[0]] = (parts[1], parts[2] if len(parts) > 2 else "",
                              parts[3] if len(parts) > 3 else "")
    failures = []
    for path in good:
        with open(path) as f:
            errors = list(check.iter_errors(json.load(f)))
        if errors:
            failures.append(f"{path}: schema rejects: {errors[0].message}")
        if verdicts[path][0] != "OK":
            failures.append(f"{path}: engine rejects: {verdicts[path][2]}")
    for path in bad:
        want = wrapped[path][1] if path in wrapped else None
        with open(read_as[path]) as f:
            errors = list(check.iter_errors(json.load(f)))
        eng = verdicts[read_as[path]]
        schema_rejects = want is None or want.get("schema_rejects", True)
        if schema_rejects and not errors:
            failures.append(f"{path}: schema accepts it")
        if not schema_rejects and errors:
            failures.append(f"{path}: marked schema_rejects false, but the schema "
                            f"rejects it: {errors[0].message}")
        if eng[0] != "ERR":
            failures.append(f"{path}: engine accepts it")
            continue
        if want is not None and (eng[1] != want["field"] or
                                 want.get("rule_contains", "") not in eng[2]):
            failures.append(f"{path}: engine says {eng[1]!r}: {eng[2]!r}, want "
                            f"{want['field']!r} containing {want.get('rule_contains', '')!r}")
        blamed = set().union(*(schema_error_paths(e) for e in errors)) if errors else set()
        if errors and not (engine_paths(eng[1]) & blamed):
            failures.append(f"{path}: engine blames {eng[1]!r} ({eng[2]}), "
                            f"schema blames {sorted(blamed)}")
        print(f"{os.path.basename(path)}: {eng[2]}")
    for f in failures:
        print("FAIL", f)
    print(f"{len(good)} good and {len(bad)} bad examples, {len(failures)} disagreements")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
