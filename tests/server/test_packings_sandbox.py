"""test_packings_sandbox: an uploaded HDF5 packing is read in a child process
with bounded memory and time (issue 15; docs/daemon.md, "Limits on hostile
input").  Through the real daemon:

* the files on which HDF5 1.10.8 itself allocates without end
  (hdf5-hostile/local-heap-unbounded.h5: in process, 2 GB and still
  running after 120 s), reads past its own buffers (the other files of
  hdf5-hostile/, which the fuzzers' bounded runs judge the library's:
  tests/fuzz/bounded_run.py) or sizes buffers from what the file says (the
  fuzzers' regressions/packing_h5) are each answered 422 on `body`;
  the unbounded one names the memory limit (packing_read_max_bytes);
* /v1/health answers while such an upload is being read;
* the daemon's own resident memory (VmRSS from /proc) stays flat;
* no reader process is left behind, running or zombie;
* with a short packing_read_timeout_s the same file is refused naming the
  time limit instead;
* a sound HDF5 packing is still accepted, and stored as creepd's
  canonical file;
* in the ASan build no leak is reported by a reader (HDF5's own leak on a
  corrupt object header is suppressed in the children only, through
  CREEPD_SANDBOX_LSAN_OPTIONS; the daemon runs unsuppressed).

Before the child existed the daemon itself grew by 4 GB in the first 20 s
of the unbounded upload; the test fails as soon as the daemon has grown by
256 MiB, and no upload is waited for beyond the limit plus 60 s."""
import glob
import base64
import json
import os
import threading
import time

import h5py

from harness import check, main
from rawhttp import with_daemon
from test_packings_hostile import HDF5, h5_bytes, upload

HERE = os.path.dirname(os.path.abspath(__file__))
HOSTILE = os.path.join(HERE, "hdf5-hostile")
UNBOUNDED = os.path.join(HOSTILE, "local-heap-unbounded.h5.b64")
REGRESSIONS = os.path.join(HERE, "..", "fuzz", "regressions", "packing_h5")
MAX_BYTES = 256 << 20
TIMEOUT_S = 20
# The client's own bound on one upload: far beyond the daemon's deadline.
CLIENT_S = TIMEOUT_S + 60


def rss_bytes(pid):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) * 1024
    raise AssertionError("no VmRSS")


def children(pid):
    """The daemon's child processes, zombies included: [(pid, state)]."""
    found = []
    for stat in glob.glob("/proc/[0-9]*/stat"):
        try:
            with open(stat) as f:
                text = f.read()
        except OSError:
            continue
        fields = text[text.rindex(")") + 2:].split()
        if int(fields[1]) == pid:
            found.append((int(stat.split("/")[2]), fields[0]))
    return found


def body_of(path):
    """The bytes of a hostile file, kept in the repository as base64 text
    (NAME.h5.b64) so that no binary HDF5 file is tracked."""
    with open(path, "rb") as f:
        return base64.b64decode(f.read())


def refused(d, what, body, words=()):
    status, _h, data = d.request("POST", "/v1/packings", body, HDF5, timeout=CLIENT_S)
    answer = json.loads(data) if data else {}
    err = answer.get("error", {})
    check(status == 422 and err.get("field") == "body", "%s: %d %r" % (what, status, answer))
    for w in words:
        check(w in err.get("message", ""), "%s: %r not in %r" % (what, w, err.get("message")))
    check(children(d.proc.pid) == [], "%s: reader processes left: %r" % (what, children(d.proc.pid)))
    return err["message"]


def health_during(d, body, before):
    """Uploads body on a thread while polling /v1/health and the daemon's
    memory; the polls' statuses.  A daemon that reads the body itself (and
    grows by gigabytes) fails here at once, before it takes the machine."""
    done = threading.Event()
    out = {}

    def run():
        try:
            out["message"] = refused(d, "unbounded (with health polls)", body,
                                     ["packing_read_max_bytes"])
        except BaseException as e:  # reported below, on the main thread
            out["error"] = e
        done.set()

    t = threading.Thread(target=run, daemon=True)
    t.start()
    statuses = []
    while not done.is_set() or not statuses:
        statuses.append(d.request("GET", "/v1/health", timeout=10.0, token=None)[0])
        grown = rss_bytes(d.proc.pid) - before
        check(grown < 256 << 20, "the daemon grew by %d MiB while the upload was read"
              % (grown >> 20))
        time.sleep(0.05)
    t.join()
    if "error" in out:
        raise out["error"]
    return statuses


def memory_cases(d):
    pid = d.proc.pid
    status, pk = upload(d, h5_bytes(None), HDF5)
    check(status == 201, "a sound HDF5 packing before: %d %r" % (status, pk))
    before = rss_bytes(pid)
    body = body_of(UNBOUNDED)
    statuses = health_during(d, body, before)
    check(statuses and all(s == 200 for s in statuses), "health meanwhile: %r" % statuses)
    for _ in range(2):
        refused(d, "unbounded", body, ["could not be read within 256 MiB", "packing_read_max_bytes"])
    # The other files that break the library: its memory errors (a heap
    # over-read in H5O__msg_iterate_real), refused like the rest; in the
    # ASan build the child dies of its report, in the release build the
    # library reads a little past its buffer: either way 422, never a
    # stored packing or a daemon that stops.
    hostile = sorted(n for n in os.listdir(HOSTILE) if n.endswith(".h5.b64")
                     and os.path.join(HOSTILE, n) != UNBOUNDED)
    check(len(hostile) >= 1, "hdf5-hostile/ beyond the unbounded file: %r" % hostile)
    for name in hostile:
        message = refused(d, name, body_of(os.path.join(HOSTILE, name)))
        print("%s: %s" % (name, message))
        # a reader the library crashed was stopped by no limit of ours
        check("could not be read within" not in message, "%s: blamed on a limit" % name)
    names = sorted(n for n in os.listdir(REGRESSIONS) if n.endswith(".h5.b64"))
    check(len(names) >= 4, "the fuzzers' HDF5 regressions: %r" % names)
    for name in names:
        print("%s: %s" % (name, refused(d, name, body_of(os.path.join(REGRESSIONS, name)))))
    grown = rss_bytes(pid) - before
    print("daemon VmRSS: %.1f MiB before the hostile uploads, %+.1f MiB after"
          % (before / 2 ** 20, grown / 2 ** 20))
    check(grown < 64 << 20, "the daemon's memory grew by %d bytes" % grown)
    status, pk = upload(d, h5_bytes(None), HDF5)
    check(status == 201 and pk["format"] == "hdf5" and pk["grains"] == 36,
          "a sound HDF5 packing after: %d %r" % (status, pk))
    stored = os.path.join(d.data_dir, "packings", pk["id"] + ".h5")
    with h5py.File(stored, "r") as f:
        check(len(f["packing/id"]) == 36 and "summary_n" in f["packing"].attrs,
              "stored as creepd's canonical packing: %r" % list(f["packing"].attrs))
    check(children(pid) == [], "reader processes left: %r" % children(pid))
    rows = d.sql("SELECT id FROM packings")
    check(len(rows) == 2, "only the sound packings stored: %r" % rows)
    # The readers' stderr is the daemon's log: in the ASan build a leak
    # beyond HDF5's own (suppressed in the children only) shows there.
    check("LeakSanitizer" not in d.log_text(), "a leak reported:\n" + d.log_text()[-4000:])


def time_case(d):
    # Memory enough for seconds of the library's allocating: the clock stops it.
    refused(d, "unbounded, 2 s", body_of(UNBOUNDED), ["within 2 s", "packing_read_timeout_s"])
    status, pk = upload(d, h5_bytes(None), HDF5)
    check(status == 201, "a sound HDF5 packing within 2 s: %d %r" % (status, pk))


def test(binary, *_unused):
    with_daemon(binary, {"packing_read_max_bytes": MAX_BYTES,
                         "packing_read_timeout_s": TIMEOUT_S}, memory_cases)
    with_daemon(binary, {"packing_read_max_bytes": 16 << 30,
                         "packing_read_timeout_s": 2}, time_case)


if __name__ == "__main__":
    main(test)
