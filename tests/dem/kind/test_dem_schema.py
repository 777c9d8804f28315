#!/usr/bin/python3
"""test_dem_schema: schemas/dem.schema.json and the engine's validation of the
`dem` kind agree on every example: schemas/examples/dem-*.json pass both,
schemas/examples/bad/dem-*.json fail both, and for a bad one the field the
engine names is among the places the schema's errors point at.

A bad example may also be wrapped, as schemas/examples/README.md describes:
{"spec": ..., "field": F, "rule_contains": T, "schema_rejects": false}: the
engine must name F exactly with a message containing T, and (for a rule
that needs the packing, such as the side walls' box width) the schema must
accept the spec.  Such specs refer to narrow.data, a packing this test
writes into BASE_DIR: a box 3 d_max - 0.5 mm wide in y.

usage: test_dem_schema.py SCHEMAS_DIR VALIDATOR BASE_DIR
(VALIDATOR is dem_validate_spec, BASE_DIR holds packing.data / packing.h5.)
"""
import glob
import json
import os
import sys

import jsonschema

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "common"))
from schema_verdicts import check_blame, check_good, engine_verdicts, report  # noqa: E402


NARROW_DATA = """creepd test: a box narrower than 3 d_max = 0.0126 m in y

2 atoms
2 atom types

0 0.05 xlo xhi
0 0.0121 ylo yhi
0 0.05 zlo zhi

Atoms # sphere

1 1 0.0042 2500 0.01 0.006 0.003 0 0 0
2 1 0.0030 2500 0.03 0.006 0.003 0 0 0

Velocities

1 0 0 0 0 0 0
2 0 0 0 0 0 0
"""


def unwrap(path, base):
    """(spec path the validator reads, expectation or None): wrapped bad
    examples are written out to BASE_DIR, unwrapped."""
    with open(path) as f:
        doc = json.load(f)
    if "spec" not in doc:
        return path, doc, None
    out = os.path.join(base, "unwrapped-" + os.path.basename(path))
    with open(out, "w") as f:
        json.dump(doc["spec"], f)
    return out, doc["spec"], doc


def main():
    schemas, validator, base = sys.argv[1:4]
    with open(os.path.join(schemas, "dem.schema.json")) as f:
        schema = json.load(f)
    jsonschema.Draft202012Validator.check_schema(schema)
    check = jsonschema.Draft202012Validator(schema)
    good = sorted(glob.glob(os.path.join(schemas, "examples", "dem-*.json")))
    bad = sorted(glob.glob(os.path.join(schemas, "examples", "bad", "dem-*.json")))
    assert len(good) >= 3 and len(bad) >= 10, (good, bad)
    with open(os.path.join(base, "narrow.data"), "w") as f:
        f.write(NARROW_DATA)
    unwrapped = {p: unwrap(p, base) for p in bad}
    verdicts = engine_verdicts([validator, "--base-dir", base, *good,
                                *[unwrapped[p][0] for p in bad]])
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
        check_blame(path, errors, eng, lambda field, blamed: field in blamed, failures)
    return report(failures, good, bad)


if __name__ == "__main__":
    sys.exit(main())
