#!/usr/bin/python3
"""sweep_overhead: what the daemon adds to a DEM sweep's wall time (issue 5:
queueing, checkpoints and result writing under 2 % of a sweep).

The same small sweep runs, in each repetition and in this order:

  run     `creepd run SPEC --threads 2` (no daemon; the baseline);
  daemon  through a daemon with two worker slots and checkpoints off
          (checkpoint_interval_s 1e6), timed by the job's own timestamps
          (created_at -> finished_at; the client polls every 50 ms);
  ckpt    the same through a daemon checkpointing every CKPT seconds.

The daemons run with worker_nice = NICE (default 0, so that they compete
for the cores on equal terms with the baseline; the daemon's default of 10
makes its workers yield to every other process on a shared machine, which
is a choice, not an overhead).

and it prints, as medians over the repetitions:

  * run: the process's wall time and the kind's own wall_s;
  * daemon: the job's time from its submission to its success, split into
    queueing (created_at -> started_at), the kind's run() (its wall_s) and
    what the worker does after run() returns (commit of result.h5 and
    result.json, SHA-256, SQL rows, the packing's registration:
    finished_at - started_at - wall_s); overhead = that time - the
    baseline's kind wall_s, in % of that;
  * ckpt: the extra wall time against `daemon`, per checkpoint written (the
    number of checkpoints is each angle's wall time over the interval).

Usage: server/bench/sweep_overhead.py --creepd build/server/creepd
       [--grains 200] [--steps 100000] [--angles 10,35] [--repeat 3] [--ckpt 1]
       [--nice 0]
"""
import argparse
import json
import os
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.request

HERE = os.path.dirname(os.path.abspath(__file__))


def spec(grains, steps, angles):
    box = {"L_x_d": 8, "L_y_d": 4} if grains <= 400 else {"L_x_d": 16, "L_y_d": 8}
    return {"kind": "dem_sweep", "name": "overhead",
            "params": {"grains": {"count": grains, "diameter_m": [0.0026, 0.0042]}, "box": box,
                       "contact": {"E_Pa": 5e6, "damping": "tsuji"}, "prepare": {"settle_s": 0.12},
                       "timestep_s": 6e-6, "skin_m": 0.001, "theta_deg": angles,
                       "run_steps": steps, "average_last_steps": steps // 2, "samples": 20,
                       "blocks": 5, "bins": 10, "seed": 3}}


class Daemon:
    def __init__(self, binary, tmp, name, ckpt_s, nice):
        self.dir = os.path.join(tmp, name)
        self.log = open(self.dir + ".log", "wb")
        conf = self.dir + ".conf"
        with open(conf, "w") as f:
            f.write("worker_nice = %d\n" % nice)
        self.proc = subprocess.Popen(
            [binary, "serve", "--config", conf, "--port", "0", "--data-dir", self.dir,
             "--workers", "2", "--checkpoint-interval-s", str(ckpt_s)],
            stdout=self.log, stderr=self.log)
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            try:
                info = dict(l.strip().split("=", 1) for l in open(os.path.join(self.dir, "creepd.lock"))
                            if "=" in l)
                if info.get("pid") == str(self.proc.pid) and "port" in info:
                    self.url = "http://127.0.0.1:%s" % info["port"]
                    self.get("/v1/health")
                    with open(os.path.join(self.dir, "admin.token")) as f:
                        self.auth = {"Authorization": "Bearer " + f.read().strip()}
                    return
            except (OSError, ValueError):
                pass
            time.sleep(0.02)
        raise RuntimeError("creepd did not start")

    def get(self, path):
        req = urllib.request.Request(self.url + path, headers=getattr(self, "auth", {}))
        with urllib.request.urlopen(req, timeout=30) as r:
            return json.load(r)

    def run(self, sp):
        req = urllib.request.Request(self.url + "/v1/jobs", json.dumps(sp).encode(),
                                     dict(self.auth, **{"Content-Type": "application/json"}))
        t0 = time.monotonic()
        with urllib.request.urlopen(req, timeout=30) as r:
            job = json.load(r)
        while True:
            j = self.get("/v1/jobs/%d" % job["id"])
            if j["state"] in ("succeeded", "failed", "cancelled"):
                break
            time.sleep(0.05)
        t_client = time.monotonic() - t0
        if j["state"] != "succeeded":
            raise RuntimeError("sweep %s: %r" % (j["state"], j["error"]))
        res = self.get("/v1/jobs/%d/result" % job["id"])
        return ms(j["finished_at"]) - ms(j["created_at"]), j, res

    def stop(self):
        self.proc.send_signal(signal.SIGTERM)
        self.proc.wait(timeout=30)
        self.log.close()


def ms(ts):
    """RFC 3339 with milliseconds -> seconds (only differences are used)."""
    from datetime import datetime
    return datetime.strptime(ts, "%Y-%m-%dT%H:%M:%S.%fZ").timestamp()


def baseline(binary, tmp, sp, k):
    path = os.path.join(tmp, "spec.json")
    with open(path, "w") as f:
        json.dump(sp, f)
    out = os.path.join(tmp, "run-%d" % k)
    t0 = time.monotonic()
    subprocess.run([binary, "run", path, "--out", out, "--threads", "2"], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    t = time.monotonic() - t0
    with open(os.path.join(out, "result.json")) as f:
        res = json.load(f)
    shutil.rmtree(out)
    return t, res["wall_s"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--creepd", required=True)
    ap.add_argument("--grains", type=int, default=200)
    ap.add_argument("--steps", type=int, default=100000)
    ap.add_argument("--angles", default="10,35")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--ckpt", type=float, default=1.0)
    ap.add_argument("--nice", type=int, default=0)
    a = ap.parse_args()
    sp = spec(a.grains, a.steps, [float(x) for x in a.angles.split(",")])
    tmp = tempfile.mkdtemp(prefix="creepd-sweep-overhead-")
    plain = Daemon(a.creepd, tmp, "plain", 1e6, a.nice)
    ckpt = Daemon(a.creepd, tmp, "ckpt", a.ckpt, a.nice)
    rows = []
    try:
        for k in range(a.repeat):
            t_run, w_run = baseline(a.creepd, tmp, sp, k)
            t_d, job, res = plain.run(sp)
            t_c, job_c, res_c = ckpt.run(sp)
            queue = ms(job["started_at"]) - ms(job["created_at"])
            in_worker = ms(job["finished_at"]) - ms(job["started_at"])
            angle_wall = [x["wall_s"] for x in res_c["angles"]]
            n_ckpt = sum(int(w // a.ckpt) for w in angle_wall)
            rows.append(dict(t_run=t_run, w_run=w_run, t_d=t_d, w_d=res["wall_s"], queue=queue,
                             after=in_worker - res["wall_s"], t_c=t_c, w_c=res_c["wall_s"],
                             n_ckpt=n_ckpt))
            print("rep %d: run %.3f s (kind %.3f s); daemon %.3f s (kind %.3f s, queue %.3f s, "
                  "after run() %.3f s); checkpointing every %g s: %.3f s (kind %.3f s, %d checkpoints)"
                  % (k + 1, t_run, w_run, t_d, res["wall_s"], queue, in_worker - res["wall_s"],
                     a.ckpt, t_c, res_c["wall_s"], n_ckpt), flush=True)
    finally:
        plain.stop()
        ckpt.stop()
        shutil.rmtree(tmp, ignore_errors=True)
    med = {k: statistics.median(r[k] for r in rows) for k in rows[0]}
    over = med["t_d"] - med["w_run"]
    print("\nmedians over %d repetitions (%d grains, %d steps per angle, %d angles, 2 slots):"
          % (a.repeat, a.grains, a.steps, len(sp["params"]["theta_deg"])))
    print("  baseline  creepd run            %.3f s   (kind's wall_s %.3f s)" % (med["t_run"], med["w_run"]))
    print("  daemon    submitted -> succeeded %.3f s  (kind's wall_s %.3f s; worker_nice %d)"
          % (med["t_d"], med["w_d"], a.nice))
    print("            queueing              %.4f s" % med["queue"])
    print("            after run() returns   %.4f s   (commit, SHA-256, SQL rows, packing)" % med["after"])
    print("            overhead vs baseline  %.3f s = %.2f %% of the sweep (target < 2 %%)"
          % (over, 100 * over / med["w_run"]))
    dc = med["w_c"] - med["w_d"]
    spread = max(r["w_d"] for r in rows) - min(r["w_d"] for r in rows)
    per = dc / med["n_ckpt"] if med["n_ckpt"] else float("nan")
    print("  checkpoints every %g s: kind's wall_s %+.3f s for %d checkpoints (%.4f s each); "
          "run-to-run spread of the daemon's wall_s: %.3f s" % (a.ckpt, dc, med["n_ckpt"], per, spread))
    return 0


if __name__ == "__main__":
    sys.exit(main())
