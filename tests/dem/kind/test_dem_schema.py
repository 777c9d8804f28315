#!/usr/bin/python3
"""test_dem_schema: schemas/dem.schema.json and the engine's validation of the
`dem` kind agree on every example: schemas/examples/dem-*.json pass both,
schemas/examples/bad/dem-*.json fail both, and for a bad one the field the
engine names is among the places the schema's errors point at.

usage: test_dem_schema.py SCHEMAS_DIR VALIDATOR BASE_DIR
(VALIDATOR is dem_validate_spec, BASE_DIR holds packing.data / packing.h5.)
"""
import glob
import json
import os
import subprocess
import sys

import jsonschema


def schema_error_paths(err):
    """Dotted JSON paths an error can be blamed on (its instance path, plus
    the offending key for required / additionalProperties / not-required)."""
    base = ".".join(str(p) for p in err.absolute_path)
    join = lambda k: f"{base}.{k}" if base else k
    paths = {base}
    v, inst = err.validator, err.instance
    if v == "required":
        paths |= {join(k) for k in err.validator_value if k not in inst}
    elif v == "additionalProperties" and isinstance(inst, dict):
        known = set(err.schema.get("properties", {}))
        paths |= {join(k) for k in inst if k not in known}
    elif v == "not" and "required" in err.validator_value:
        paths |= {join(k) for k in err.validator_value["required"]}
    for sub in err.context or []:
        paths |= schema_error_paths(sub)
    return paths


def engine_verdicts(validator, base, files):
    out = subprocess.run([validator, "--base-dir", base, *files], check=True,
                         capture_output=True, text=True).stdout
    verdicts = {}
    for line in out.splitlines():
        parts = line.split("\t")
        verdicts[parts[0]] = (parts[1], parts[2] if len(parts) > 2 else "",
                              parts[3] if len(parts) > 3 else "")
    return verdicts


def main():
    schemas, validator, base = sys.argv[1:4]
    with open(os.path.join(schemas, "dem.schema.json")) as f:
        schema = json.load(f)
    jsonschema.Draft202012Validator.check_schema(schema)
    check = jsonschema.Draft202012Validator(schema)
    good = sorted(glob.glob(os.path.join(schemas, "examples", "dem-*.json")))
    bad = sorted(glob.glob(os.path.join(schemas, "examples", "bad", "dem-*.json")))
    assert len(good) >= 3 and len(bad) >= 10, (good, bad)
    verdicts = engine_verdicts(validator, base, good + bad)
    failures = []
    for path in good:
        with open(path) as f:
            errors = list(check.iter_errors(json.load(f)))
        eng = verdicts[path]
        if errors:
            failures.append(f"{path}: schema rejects: {errors[0].message}")
        if eng[0] != "OK":
            failures.append(f"{path}: engine rejects: {eng[2]}")
    for path in bad:
        with open(path) as f:
            errors = list(check.iter_errors(json.load(f)))
        eng = verdicts[path]
        if not errors:
            failures.append(f"{path}: schema accepts it")
        if eng[0] != "ERR":
            failures.append(f"{path}: engine accepts it")
            continue
        blamed = set().union(*(schema_error_paths(e) for e in errors)) if errors else set()
        if errors and eng[1] not in blamed:
            failures.append(f"{path}: engine blames {eng[1]!r} ({eng[2]}), "
                            f"schema blames {sorted(blamed)}")
        print(f"{os.path.basename(path)}: {eng[2]}")
    for f in failures:
        print("FAIL", f)
    print(f"{len(good)} good and {len(bad)} bad examples, {len(failures)} disagreements")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
