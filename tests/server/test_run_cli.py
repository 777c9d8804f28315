"""test_run_cli: `creepd run SPEC.json --out DIR`: exit 0 with DIR/result.h5
and DIR/result.json on success, 2 on a validation error (message names the
field), 1 on a run failure (no result files, no temporary files), CLI-only
kinds reading files relative to the spec's directory, and a progress line."""
import json
import os
import shutil
import subprocess
import tempfile

import h5py

from harness import check, main


def run(binary, spec, out, *extra, spec_name="spec.json", workdir):
    path = os.path.join(workdir, spec_name)
    with open(path, "w") as f:
        f.write(spec if isinstance(spec, str) else json.dumps(spec))
    return subprocess.run([binary, "run", path, "--out", out] + list(extra),
                          capture_output=True, text=True, timeout=60)


def test(binary, *_unused):
    work = tempfile.mkdtemp(prefix="creepd-run-")
    try:
        out = os.path.join(work, "out")
        p = run(binary, {"kind": "selftest", "params": {"n": 5, "duration_s": 0.1}}, out, "--threads", "2", workdir=work)
        check(p.returncode == 0, "success exit %d: %s" % (p.returncode, p.stderr))
        with open(os.path.join(out, "result.json")) as f:
            result = json.load(f)
        check(result["sum_squares"] == 30 and "job_id" not in result, "result.json %r" % result)
        with h5py.File(os.path.join(out, "result.h5"), "r") as f:
            check(list(f["squares"][...]) == [0, 1, 4, 9, 16], "result.h5")
        check("%" in p.stderr, "a progress line on stderr: %r" % p.stderr)

        bad = os.path.join(work, "bad")
        p = run(binary, {"kind": "selftest", "params": {"n": -1}}, bad, workdir=work)
        check(p.returncode == 2 and "params.n" in p.stderr, "validation exit %d: %s" % (p.returncode, p.stderr))
        check(not os.path.exists(bad), "nothing written on a validation error")
        p = run(binary, '{"kind": "selftest", "params": {"n": NaN}}', bad, workdir=work)
        check(p.returncode == 2 and "not valid JSON" in p.stderr, "malformed exit %d: %s" % (p.returncode, p.stderr))
        p = run(binary, {"kind": "no_such_kind"}, bad, workdir=work)
        check(p.returncode == 2 and "kind" in p.stderr, "unknown kind exit %d" % p.returncode)

        failing = os.path.join(work, "failing")
        p = run(binary, {"kind": "selftest", "params": {"fail": True, "duration_s": 0}}, failing, workdir=work)
        check(p.returncode == 1 and "failed on purpose" in p.stderr, "run failure exit %d: %s" % (p.returncode, p.stderr))
        check(os.listdir(failing) == [], "no files after a failed run: %r" % os.listdir(failing))

        # A CLI-only kind reads a file named relative to the spec, from any cwd.
        sub = os.path.join(work, "specs")
        os.makedirs(sub)
        with open(os.path.join(sub, "numbers.json"), "w") as f:
            json.dump([1.5, 2.5, 6], f)
        cli_out = os.path.join(work, "cli")
        with open(os.path.join(sub, "cli.json"), "w") as f:
            json.dump({"kind": "selftest_cli", "params": {"input": "numbers.json"}}, f)
        p = subprocess.run([binary, "run", os.path.join(sub, "cli.json"), "--out", cli_out],
                           capture_output=True, text=True, timeout=60, cwd="/")
        check(p.returncode == 0, "CLI-only kind exit %d: %s" % (p.returncode, p.stderr))
        with open(os.path.join(cli_out, "result.json")) as f:
            check(json.load(f)["sum"] == 10, "CLI-only kind result")

        # A relative --out is taken against the working directory, and the
        # kind is handed it absolute (the LAMMPS backend runs lmp elsewhere).
        p = subprocess.run([binary, "run", os.path.join(sub, "cli.json"), "--out", "rel/out"],
                           capture_output=True, text=True, timeout=60, cwd=work)
        check(p.returncode == 0 and os.path.exists(os.path.join(work, "rel", "out", "result.json"))
              and "wrote %s/rel/out/result.h5" % os.path.realpath(work) in p.stderr,
              "relative --out exit %d: %s" % (p.returncode, p.stderr))

        p = subprocess.run([binary, "run", "--out", out], capture_output=True, text=True, timeout=30)
        check(p.returncode == 2 and "usage" in p.stderr, "usage exit %d" % p.returncode)
        # Each refusal names the flag and the rule, or the nearest flag.
        spec_path = os.path.join(work, "spec.json")
        for args, said in ((["--out", out, "--threads", "abc"],
                            "--threads must be an integer from 1 to 1024, got 'abc'"),
                           (["--out", out, "--threads=0"], "got '0'"),
                           (["--out", out, "--threds", "2"],
                            "unknown option '--threds' (did you mean \"--threads\"?)"),
                           (["--threads", "2"], "--out DIR is required"),
                           (["--out"], "--out needs a value")):
            p = subprocess.run([binary, "run", spec_path] + args, capture_output=True, text=True, timeout=30)
            check(p.returncode == 2 and said in p.stderr, "creepd run %r -> %d: %s" % (args, p.returncode, p.stderr))
        p = subprocess.run([binary, "serve", "--prot", "1"], capture_output=True, text=True, timeout=30)
        check(p.returncode == 2 and "unknown flag --prot (did you mean --port?)" in p.stderr,
              "creepd serve --prot -> %d: %s" % (p.returncode, p.stderr))
        for root, _d, files in os.walk(work):
            check(not [f for f in files if ".tmp." in f], "temporary files in %s" % root)
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main(test)
