"""schema_verdicts: what the schema agreement tests share (tests/dem/kind/
test_dem_schema.py, tests/sweep/test_sweep_schema.py): where a JSON Schema
error can be blamed, the verdict lines of a validator tool
(tests/common/spec_verdict.h) and the closing report."""
import json
import os
import subprocess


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


def engine_verdicts(command):
    """Runs the validator command; {file: (OK|ERR, field, message)}."""
    out = subprocess.run(command, check=True, capture_output=True, text=True).stdout
    verdicts = {}
    for line in out.splitlines():
        parts = line.split("\t")
        verdicts[parts[0]] = (parts[1], parts[2] if len(parts) > 2 else "",
                              parts[3] if len(parts) > 3 else "")
    return verdicts


def check_good(check, good, verdicts, failures):
    """Every good example passes both the schema and the engine."""
    for path in good:
        with open(path) as f:
            errors = list(check.iter_errors(json.load(f)))
        if errors:
            failures.append(f"{path}: schema rejects: {errors[0].message}")
        if verdicts[path][0] != "OK":
            failures.append(f"{path}: engine rejects: {verdicts[path][2]}")


def check_blame(path, errors, eng, agrees, failures):
    """A bad example the engine rejects: the field it names must agree
    (agrees(field, blamed paths)) with where the schema's errors point."""
    blamed = set().union(*(schema_error_paths(e) for e in errors)) if errors else set()
    if errors and not agrees(eng[1], blamed):
        failures.append(f"{path}: engine blames {eng[1]!r} ({eng[2]}), "
                        f"schema blames {sorted(blamed)}")
    print(f"{os.path.basename(path)}: {eng[2]}")


def report(failures, good, bad):
    """Prints the failures and the count; the exit status."""
    for f in failures:
        print("FAIL", f)
    print(f"{len(good)} good and {len(bad)} bad examples, {len(failures)} disagreements")
    return 1 if failures else 0
