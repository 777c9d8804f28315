"""python.notebook: runs the code cells of a notebook (script extraction:
Debian 12's nbconvert would need a Jupyter kernel package on top) against a
fresh daemon, in a temporary directory, with CREEPD_URL and CREEPD_TOKEN
set; any exception fails the test, and the figures it saves must exist.

Usage: run_notebook.py NOTEBOOK.ipynb  (CREEPD_BINARY, CREEPD_REPO set)
"""
import json
import os
import sys
import tempfile
import traceback

REPO = os.environ["CREEPD_REPO"]
sys.path.insert(0, os.path.join(REPO, "tests", "server"))
sys.path.insert(0, os.path.join(REPO, "client", "python"))

from harness import Daemon  # noqa: E402


def code_cells(path):
    with open(path) as f:
        nb = json.load(f)
    return ["".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "code"]


def main(path):
    cells = code_cells(path)
    d = Daemon(os.environ["CREEPD_BINARY"])
    work = tempfile.mkdtemp(prefix="creepd-nb-")
    try:
        d.start()
        os.environ["CREEPD_URL"] = "http://127.0.0.1:%d" % d.port
        os.environ["CREEPD_TOKEN"] = d.token
        os.chdir(work)
        scope = {"__name__": "__notebook__"}
        for k, src in enumerate(cells):
            try:
                exec(compile(src, "%s[cell %d]" % (os.path.basename(path), k), "exec"), scope)
            except Exception:
                traceback.print_exc()
                print("FAIL: code cell %d of %s" % (k, path), file=sys.stderr)
                return 1
        missing = [p for p in ("hillslope.png", "profiles.png", "collapse.png")
                   if not os.path.getsize(p) if os.path.exists(p)] + \
                  [p for p in ("hillslope.png", "profiles.png", "collapse.png") if not os.path.exists(p)]
        if missing:
            print("FAIL: figures not written: %s" % missing, file=sys.stderr)
            return 1
        print("run_notebook: %d code cells ran" % len(cells))
        return 0
    finally:
        d.cleanup()
        os.chdir("/")
        import shutil
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
