#!/usr/bin/env python3
"""test_bounded_run: bounded_run.py's verdicts (ctest fuzz.bounded_run).

A bounded libFuzzer run passes on a fault of HDF5's own only; so this
plants faults (fuzz_selftest.c) and checks that each of creepd's fails the
run for the reason it is: creepd's code over-reading its buffer; HDF5
writing past a buffer that creepd allocated (the access is in libhdf5, the
memory is not the library's); a signed overflow; a leak; a loop without
end; a crash no replay brings back (creepd's unless a library is named
as contained, then printed as not judged).  A harness with no fault
passes with nothing saved, and the files
that break HDF5 1.10.8 itself (tests/server/hdf5-hostile/, through
fuzz_packing_h5) pass as contained, each named.  libFuzzer's exit status
counts only when the run stopped before its own end (stand-ins for it).

Usage: test_bounded_run.py BOUNDED_RUN SELFTEST PACKING_H5 HOSTILE_DIR WORK_DIR
"""
import base64
import os
import shutil
import subprocess
import sys

BOUNDED_RUN, SELFTEST, PACKING_H5, HOSTILE, WORK = sys.argv[1:6]
failures = []


def run(name, harness, seeds, contained, seconds, timeout_s):
    """bounded_run's exit status and output for a run from seeds."""
    top = os.path.join(WORK, name)
    shutil.rmtree(top, ignore_errors=True)
    corpus, seed_dir = os.path.join(top, "corpus"), os.path.join(top, "seeds")
    os.makedirs(corpus)
    os.makedirs(seed_dir)
    for i, data in enumerate(seeds):
        with open(os.path.join(seed_dir, "seed-%d" % i), "wb") as f:
            f.write(data)
    cmd = [sys.executable, BOUNDED_RUN, "--artifacts", os.path.join(top, "artifacts")]
    for c in contained:
        cmd += ["--contained", c]
    cmd += ["--", harness, "-max_total_time=%d" % seconds, "-seed=1", "-timeout=%d" % timeout_s,
            "-rss_limit_mb=2048", "-malloc_limit_mb=2048", corpus, seed_dir]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=240)
    out = p.stdout.decode("utf-8", "replace")
    verdicts = "\n".join(l for l in out.splitlines() if l.startswith("bounded_run:"))
    print("---- %s: exit %d\n%s" % (name, p.returncode, verdicts))
    return p.returncode, verdicts


def expect_fail(fault, words):
    """A run from the planted fault, libhdf5 named as contained (as for
    the HDF5 harnesses), fails for the fault's reason."""
    name = fault.decode()
    rc, verdicts = run(name, SELFTEST, [b"FAULT:" + fault], ["libhdf5"], 3, 2)
    if rc != 1 or "verdict: FAIL" not in verdicts:
        failures.append("%s: the run was not failed (exit %d)" % (name, rc))
    elif not any(w in verdicts for w in words):
        failures.append("%s: failed, but not for %r" % (name, words))


# Each planted fault fails, for its reason.  The libhdf5 one is the case
# that a rule looking only at the top frame would let through.
expect_fail(b"over-read", ["first frame is over_read"])
expect_fail(b"hdf5-over-write", ["first frame is hdf5_over_write"])
expect_fail(b"signed-overflow", ["an UndefinedBehaviorSanitizer error"])
expect_fail(b"leak", ["a leak is creepd's"])
expect_fail(b"endless", ["first frame is endless", "no stack in the report", "ran past"])

# A crash that no replay brings back: creepd's where no library is
# contained; where one is, printed as not judged, and the run passes.
rc, verdicts = run("unreplayable", SELFTEST, [b"FAULT:arm"], [], 3, 2)
if rc != 1 or "did not come back in 3 replays (no library is contained" not in verdicts:
    failures.append("unreplayable: exit %d" % rc)
rc, verdicts = run("unreplayable-contained", SELFTEST, [b"FAULT:arm"], ["libhdf5"], 3, 2)
if rc != 0 or "not judged" not in verdicts:
    failures.append("unreplayable-contained: exit %d" % rc)

rc, verdicts = run("no-fault", SELFTEST, [b"nothing planted here"], [], 3, 2)
if rc != 0 or "0 saved input(s)" not in verdicts:
    failures.append("no-fault: exit %d" % rc)

# HDF5's own faults: contained, each named, the run passes.
hostile = []
for leaf in sorted(os.listdir(HOSTILE)):
    if leaf.endswith(".h5.b64"):
        with open(os.path.join(HOSTILE, leaf), "rb") as f:
            hostile.append(base64.b64decode(f.read()))
if len(hostile) < 2:
    failures.append("hdf5-hostile/ holds %d files, expected 2 or more" % len(hostile))
rc, verdicts = run("hdf5-own-faults", PACKING_H5, hostile, ["libhdf5"], 3, 10)
held = verdicts.count("bounded_run: contained:")
if rc != 0 or held < len(hostile):
    failures.append("hdf5-own-faults: exit %d, %d contained of %d files" % (rc, held, len(hostile)))
# The same faults with no library named as contained: creepd's, failed.
rc, verdicts = run("hdf5-faults-not-contained", PACKING_H5, hostile[:1], [], 3, 10)
if rc != 1:
    failures.append("hdf5-faults-not-contained: exit %d" % rc)

# libFuzzer's own exit status: fork mode ends with its last job's code,
# which may be an ignored timeout (70, once in CI, with the timeout judged
# contained): not a failure when the run reached its end; a run that
# stopped before its end is.  A stand-in for libFuzzer says which.
def stand_in(name, text, code):
    path = os.path.join(WORK, name)
    with open(path, "w") as f:
        f.write("#!/bin/sh\nprintf '%s'\nexit %d\n" % (text, code))
    os.chmod(path, 0o755)
    return path


rc, verdicts = run("ended-with-70", stand_in("fake-ended", "INFO: exiting: 70 time: 31s\\n", 70),
                   [b"x"], ["libhdf5"], 3, 10)
if rc != 0 or "ended at its bound" not in verdicts:
    failures.append("ended-with-70: exit %d" % rc)
rc, verdicts = run("stopped-early", stand_in("fake-stopped", "ERROR: bad flag\\n", 1),
                   [b"x"], ["libhdf5"], 3, 10)
if rc != 1 or "before its end" not in verdicts:
    failures.append("stopped-early: exit %d" % rc)

for f in failures:
    print("FAIL:", f)
print("test_bounded_run: %s" % ("FAIL" if failures else "pass"))
sys.exit(1 if failures else 0)
