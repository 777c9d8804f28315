#!/usr/bin/env python3
"""bounded_run: one bounded libFuzzer run of a harness (ctest fuzz.NAME),
and the verdict on what it found.

A harness that opens HDF5 files in process (fuzz_packing_h5, fuzz_http's
uploads) fuzzes HDF5 1.10.8's own parser with creepd's reader, and that
library has memory errors of its own on corrupt files (a heap over-read
in H5O__msg_iterate_real was the first: tests/server/hdf5-hostile/).
creepd cannot mend them; the daemon contains them instead: it never parses
an uploaded HDF5 byte itself, a child under limits does
(server/packing_sandbox.c), and server.packings_sandbox uploads every file
of hdf5-hostile/ to the real daemon.  A run that stopped at the first such
fault would fail CI at random (a longer or faster run reaches one) and stop
exploring creepd's own code behind it.

So the run is libFuzzer's fork mode with crashes, timeouts and
out-of-memory stops ignored (-fork=1 -ignore_crashes=1, the others fork
mode's defaults), and each input it saved is replayed here with the run's
limits and judged from its report: it is the library's own fault, and
contained, only when every stack in the report (the access; the
allocation or free of the memory it touched; the frame that owns a stack
address; for a timeout or an out-of-memory stop, where the run was when
the limit struck) first leaves the sanitizer and fuzzer runtime, libc and
the unwinder in a module named by --contained, and the error is
AddressSanitizer's or libFuzzer's (never UndefinedBehaviorSanitizer's: the
library is not instrumented, so those are creepd's).  An over-read of a
buffer that creepd allocated, a leak, or any creepd frame on top is
creepd's and fails the test.  A crash that does not come back in three
replays cannot be judged (fork mode keeps no report of it): in a harness
with a contained library it is printed as not judged and kept, not
failed, because the library's wild reads depend on the heap a fuzzing job
left, while ASan finds creepd's own bad accesses at the access (a fault of
creepd's that depends on state an earlier input left, as fuzz_http's
store could hold, would slip through here); in any other harness it
fails.  A
timeout that does not come back on replay was a slow input on a busy
machine, printed with its time and not failed.  libFuzzer's own exit
status counts only when the run stopped before its end: fork mode exits
with its last job's code, which may be an ignored timeout (70, once in
CI).  A SEGV has no
allocation to look at: a wild pointer that creepd handed the library
would pass here as the library's, so the harnesses' replays in the ASan
and release builds (fuzz.NAME.replay) and the readers' unit tests are
what hold creepd's buffers to their sizes.  Contained faults are
printed with their file, so that they can be kept in hdf5-hostile/ (HDF5
1.10.8 also allocates without end on some files, a timeout or an
out-of-memory stop here: tests/server/hdf5-hostile/README.md); the
daemon's child is bounded in time and memory for them.

Usage: bounded_run.py --artifacts DIR [--contained PREFIX]... -- HARNESS ARGS...
"""
import argparse
import os
import re
import subprocess
import sys
import time

# Stack frames as the replay prints them (ASAN_OPTIONS stack_trace_format).
FRAME_FORMAT = "'#%n|%m|%f|%s'"
FRAME = re.compile(r"^#(\d+)\|([^|]*)\|([^|]*)\|(.*)$")
ERROR = re.compile(r"ERROR: (AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer|libFuzzer)"
                   r"[: ]+(.*)")
UBSAN = re.compile(r"runtime error:")
EXITING = re.compile(r"^INFO: exiting: -?\d+ time: \d+s")
REPLAY_TIMEOUT_S = 120
REPLAY_TRIES = 3


def stacks(report):
    """The report's stack traces, each a list of (module, function, source)."""
    out, cur = [], None
    for line in report.splitlines():
        m = FRAME.match(line.strip())
        if not m:
            cur = None
            continue
        if m.group(1) == "0" or cur is None:
            cur = []
            out.append(cur)
        cur.append((m.group(2), m.group(3), m.group(4)))
    return out


def first_own_frame(stack, harness):
    """The first frame outside the sanitizer runtime (linked into the
    harness, with no source of creepd's) and libc; None if none."""
    for module, function, source in stack:
        base = os.path.basename(module)
        if base.startswith(("libc.so", "ld-linux", "libgcc_s.so")):
            continue
        if os.path.realpath(module) == harness and source in ("", "<null>"):
            continue
        return module, function, source
    return None


def where(stack, harness):
    """The first named function at or below the top frame of stack, in
    its module: libhdf5 has no symbols for its static functions."""
    top = first_own_frame(stack, harness)
    for module, function, _ in stack[stack.index(top):]:
        if module == top[0] and function != "<null>":
            return "%s (%s)" % (function, os.path.basename(module))
    return "an unnamed function (%s)" % os.path.basename(top[0])


def limits(args):
    """The run's own per-input limits, for the replay."""
    return [x for x in args if x.startswith(("-timeout=", "-rss_limit_mb=", "-malloc_limit_mb="))]


def replay(harness, run_args, path, env, fast):
    """(exit status, report, seconds) of one replay of path.  fast: with
    ASan's fast unwinder on allocations and no leak check.  The suite's
    runs unwind every allocation slowly (the leak suppressions match whole
    stacks, and libhdf5 has no frame pointers), which makes an input on
    which HDF5 allocates without end run into the time limit, and then no
    stack can be taken (the limit strikes inside the unwinder); fast, the
    same input reaches the memory limit instead, with a stack."""
    renv = dict(env)
    opts = renv.get("ASAN_OPTIONS", "")
    if fast:
        opts += ":fast_unwind_on_malloc=1:detect_leaks=0"
    renv["ASAN_OPTIONS"] = (opts + ":fast_unwind_on_fatal=0:symbolize=1:stack_trace_format="
                            + FRAME_FORMAT).lstrip(":")
    t0 = time.monotonic()
    try:
        p = subprocess.run([harness] + limits(run_args) + [path], env=renv, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, timeout=REPLAY_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        return None, "", time.monotonic() - t0
    return p.returncode, p.stdout.decode("utf-8", "replace"), time.monotonic() - t0


def judge(path, kind, harness, run_args, contained, env):
    """(verdict, words): verdict True (contained), False (creepd's) or None
    (a timeout that did not come back: not judged, not failed)."""
    rc, report, seconds = replay(harness, run_args, path, env, False)
    if rc is not None and "libFuzzer: timeout" in report:
        rc, report, seconds = replay(harness, run_args, path, env, True)
    if rc is None:
        return False, "the replay ran past %d s" % REPLAY_TIMEOUT_S
    if rc == 0 and kind in ("timeout", "oom"):
        return None, "ran in %.1f s on replay: a slow input, not a hang" % seconds
    if rc == 0 and os.path.getsize(path) == 0:
        # libFuzzer names a fault at a job's exit (LeakSanitizer's last
        # check) by the empty input, which no harness reads
        return False, "a fault at the end of a fuzzing job (a leak found at exit), not of an input"
    for _ in range(REPLAY_TRIES - 1):
        if rc != 0:
            break
        rc, report, seconds = replay(harness, run_args, path, env, False)
    if rc == 0 and not contained:
        return False, "the crash did not come back in %d replays (no library is contained here: " \
                      "it is creepd's)" % REPLAY_TRIES
    if rc == 0:
        return None, ("did not come back in %d replays: not judged (a wild read of the library's "
                      "depends on the heap the fuzzing job left; creepd's own faults come back "
                      "under ASan); kept for a look" % REPLAY_TRIES)
    if UBSAN.search(report):
        print(report[-6000:])
        return False, "an UndefinedBehaviorSanitizer error (creepd's: the library is not instrumented)"
    err = ERROR.search(report)
    if not err or err.group(1) not in ("AddressSanitizer", "libFuzzer"):
        print(report[-6000:])
        return False, "not an AddressSanitizer or libFuzzer stop: %s" % (
            err.group(0) if err else "no sanitizer report")
    traces = stacks(report)
    if not traces:
        print(report[-6000:])
        return False, "%s, with no stack in the report" % err.group(0)
    for trace in traces:
        own = first_own_frame(trace, harness)
        if own is None or not any(os.path.basename(own[0]).startswith(c) for c in contained):
            print(report[-6000:])
            return False, "%s, with a stack whose first frame is %s in %s" % (
                err.group(0), own[1] if own else "?", own[0] if own else "?")
    return True, "%s in %s" % (err.group(2).split(" on ")[0].strip(), where(traces[0], harness))


def fork_run(run):
    """(exit status, whether libFuzzer reached its own end): the run's
    output passes through, and its closing line says it ended."""
    p = subprocess.Popen(run, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    ended = False
    for raw in p.stdout:
        line = raw.decode("utf-8", "replace")
        sys.stdout.write(line)
        ended = ended or EXITING.match(line) is not None
    sys.stdout.flush()
    return p.wait(), ended


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--artifacts", required=True)
    ap.add_argument("--contained", action="append", default=[])
    ap.add_argument("command", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    cmd = a.command[1:] if a.command[:1] == ["--"] else a.command
    harness = os.path.realpath(cmd[0])
    os.makedirs(a.artifacts, exist_ok=True)
    for old in os.listdir(a.artifacts):
        os.unlink(os.path.join(a.artifacts, old))
    run = [harness, "-fork=1", "-ignore_crashes=1", "-ignore_ooms=1", "-ignore_timeouts=1",
           "-artifact_prefix=" + a.artifacts.rstrip("/") + "/"] + cmd[1:]
    print("bounded_run:", " ".join(run), flush=True)
    rc, ended = fork_run(run)
    found = sorted(os.listdir(a.artifacts))
    # Fork mode exits with the last job's code, which may be an ignored
    # timeout or crash (70 once, in CI): what that job saved is judged
    # below.  A run that did not reach its own end failed in itself.
    failed = rc != 0 and not ended
    if failed:
        print("bounded_run: libFuzzer itself failed (exit %d, before its end)" % rc)
    elif rc != 0:
        print("bounded_run: libFuzzer ended at its bound with its last job's exit %d "
              "(an ignored stop; its inputs are judged below)" % rc)
    held = 0
    for name in found:
        path = os.path.join(a.artifacts, name)
        kind = name.split("-")[0]
        if kind not in ("crash", "timeout", "oom"):
            print("bounded_run: FAIL %s: a %s is creepd's" % (path, kind))
            failed = True
            continue
        verdict, words = judge(path, kind, harness, cmd[1:], a.contained, os.environ)
        if verdict:
            held += 1
            print("bounded_run: contained: %s: %s; the daemon reads such a file only in its "
                  "bounded, sandboxed child: keep it as tests/server/hdf5-hostile/NAME.h5.b64 "
                  "(server.packings_sandbox uploads each)" % (path, words))
        elif verdict is None:
            print("bounded_run: %s: %s" % (path, words))
        else:
            print("bounded_run: FAIL %s: %s" % (path, words))
            failed = True
    print("bounded_run: %d saved input(s), %d contained in %s, verdict: %s"
          % (len(found), held, ", ".join(a.contained) or "no library", "FAIL" if failed else "pass"))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
