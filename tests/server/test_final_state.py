"""final_state: a dem_sweep angle's last state over the API (docs/daemon.md,
"Downloads and exports"): GET /v1/jobs/{id}/final.data and final.dump
?theta_deg=T&perturbation_m=A are the result file's <angle>/final_state
group written as a LAMMPS data file and a one-frame dump, and read back by
the project's own readers (tests/lammps/lammps_cat) to the same values,
bit for bit; HEAD, a Range and X-Content-SHA256 as for the stored files;
creepctl fetch --format lammps-data|dump; bad input: another kind (409), an
angle the sweep lacks (404), a missing or unknown parameter (422), an angle
of a job from before final states (409, saying so).  With --lammps, LAMMPS
itself reads the data file and then the dump (read_data, read_dump) and
writes back the same numbers (positions unwrapped: LAMMPS wraps a grain
that just crossed a periodic side), the format OVITO reads; and the same
sweep run by the LAMMPS engine (engine "lammps", one rank: its last
segment's write_data read back by creepd) serves its angles' final states
through the same endpoints, checked the same way.  A sweep between flat
side walls keeps them in its final_state group (side_walls), and its dump
says y fixed (BOX BOUNDS pp ff fm; pp pp fm without walls), which LAMMPS
reads under boundary p f fm.

Usage: test_final_state.py CREEPD_BINARY CREEPCTL LAMMPS_CAT [--lammps]
"""
import hashlib
import os
import subprocess
import tempfile

import h5py

from harness import check, main, with_daemon
from sweep_util import sweep_spec

LMP = os.environ.get("LMP", "lmp")


def rows(text):
    """id -> (type, x, y, z, ix, iy, iz, vx, vy, vz, radius) of lines of numbers."""
    out = {}
    for line in text.splitlines():
        f = line.split()
        if len(f) < 12 or not f[0].isdigit():
            continue
        out[int(f[0])] = (int(f[1]),) + tuple(float(v) for v in f[2:5]) + \
            tuple(int(v) for v in f[5:8]) + tuple(float(v) for v in f[8:12])
    return out


def from_h5(path, angle):
    with h5py.File(path, "r") as f:
        g = f[angle + "/final_state"]
        ids, types, radius = g["id"][()], g["type"][()], g["radius"][()]
        pos, img, vel = g["position"][()], g["image"][()], g["velocity"][()]
    return {int(i): (int(types[k]), *map(float, pos[k]), *map(int, img[k]), *map(float, vel[k]),
                     float(radius[k])) for k, i in enumerate(ids)}


def same_grains(lmp, want, h5, group):
    """LAMMPS's grains equal final_state's: types, velocities and radii bit
    for bit, positions unwrapped (x + ix L) to rounding, since LAMMPS wraps
    a grain that has just crossed a periodic side (the engine wraps at its
    next neighbour-list rebuild)."""
    with h5py.File(h5, "r") as f:
        g = f[group + "/final_state"]
        length = [g.attrs["box_hi_" + a] - g.attrs["box_lo_" + a] for a in "xyz"]
    if set(lmp) != set(want):
        return False
    for i, w in want.items():
        got = lmp[i]
        if got[0] != w[0] or got[7:] != w[7:]:
            return False
        for k in range(3):
            if abs((got[1 + k] + got[4 + k] * length[k]) - (w[1 + k] + w[4 + k] * length[k])) > 1e-15:
                return False
    return True


def lammps_reads(tmp, data_path, dump_path, step, walled):
    deck = os.path.join(tmp, "in.read")
    out = os.path.join(tmp, "lmp_out.txt")
    with open(deck, "w") as f:
        f.write("units si\natom_style sphere\natom_modify map array\nboundary p %s fm\n"
                "read_data %s\n"
                "read_dump %s %d x y z vx vy vz ix iy iz box yes replace yes\n"
                "write_dump all custom %s id type x y z ix iy iz vx vy vz radius "
                "modify sort id format float %%.17g\n"
                % ("f" if walled else "p", data_path, dump_path, step, out))
    p = subprocess.run([LMP, "-in", deck, "-log", "none", "-screen", "none"], cwd=tmp,
                       capture_output=True, text=True, timeout=120)
    check(p.returncode == 0, "lmp read_data/read_dump failed: %s %s" % (p.stdout[-2000:], p.stderr[-2000:]))
    with open(out) as f:
        return rows(f.read())


def exports(d, creepctl, lammps_cat, with_lammps, engine, walls=None):
    """walls: the sweep's side_walls type (None: y periodic); the dump's
    BOX BOUNDS then says y fixed, and LAMMPS reads it so."""
    over = {"engine": engine}
    if walls:
        over["side_walls"] = {"type": walls}
    job = d.submit(**sweep_spec("final-state-%s-%s" % (engine, walls or "periodic"), **over))
    done = d.wait_state(job["id"], ("succeeded", "failed"), timeout=120)
    check(done["state"] == "succeeded", "%s sweep: %r" % (engine, done))
    jid = job["id"]
    status, body, _ = d.get("/v1/jobs/%d/result.h5" % jid)
    tmp = tempfile.mkdtemp(prefix="creepd-final-")
    h5 = os.path.join(tmp, "result.h5")
    with open(h5, "wb") as f:
        f.write(body)
    status, res, _ = d.get("/v1/jobs/%d/result" % jid)
    for angle in res["angles"]:
        check(angle["engine"] == engine, "angle engine %r, want %s" % (angle["engine"], engine))
        q = "theta_deg=%g&perturbation_m=%g" % (angle["theta_deg"], angle["perturbation_m"])
        group = "theta_deg=%g/perturbation_m=%g" % (angle["theta_deg"], angle["perturbation_m"])
        want = from_h5(h5, group)
        check(len(want) == res["packing"]["grains"], "final_state holds every grain")
        files = {}
        for ext, kind in (("data", "data"), ("dump", "dump")):
            status, data, headers = d.get("/v1/jobs/%d/final.%s?%s" % (jid, ext, q))
            check(status == 200, "final.%s -> %d %r" % (ext, status, data))
            check(headers["x-content-sha256"] == hashlib.sha256(data).hexdigest(), "final.%s hash" % ext)
            again = d.get("/v1/jobs/%d/final.%s?%s" % (jid, ext, q))[1]
            check(again == data, "final.%s is the same bytes each time (resumable)" % ext)
            st, h, part = d.request("GET", "/v1/jobs/%d/final.%s?%s" % (jid, ext, q), headers={"Range": "bytes=10-19"})
            check(st == 206 and part == data[10:20], "final.%s range -> %d" % (ext, st))
            st, h, _ = d.request("HEAD", "/v1/jobs/%d/final.%s?%s" % (jid, ext, q))
            check(st == 200 and h["content-length"] == str(len(data)), "HEAD final.%s" % ext)
            path = os.path.join(tmp, "a.%s" % ext)
            with open(path, "wb") as f:
                f.write(data)
            files[ext] = path
            p = subprocess.run([lammps_cat, kind, path], capture_output=True, text=True, timeout=60)
            check(p.returncode == 0, "lammps_cat %s: %s" % (kind, p.stderr))
            got = rows(p.stdout)
            check(got == want, "%s read back by the project's reader differs from final_state" % ext)
        dump = open(files["dump"], "rb").read()
        check(b"ITEM: TIMESTEP\n%d\n" % angle["run"]["steps"] in dump,
              "the dump's step is the angle's")
        bounds = b"ITEM: BOX BOUNDS pp %s fm\n" % (b"ff" if walls else b"pp")
        check(bounds in dump, "the dump's boundary flags: want %r in %r" % (bounds, dump[:200]))
        with h5py.File(h5, "r") as f:
            recorded = f[group + "/final_state"].attrs.get("side_walls")
        check(recorded == (walls or "none"), "final_state side_walls %r, want %r" % (recorded, walls))
        if with_lammps:
            lmp = lammps_reads(tmp, files["data"], files["dump"], angle["run"]["steps"], walls)
            check(same_grains(lmp, want, h5, group), "LAMMPS read_data + read_dump differ from final_state")
        for fmt in ("lammps-data", "dump"):
            out = os.path.join(tmp, "c.%s" % fmt)
            env = dict(os.environ, CREEPD_URL="http://127.0.0.1:%d" % d.port, CREEPD_TOKEN=d.token)
            p = subprocess.run([creepctl, "fetch", str(jid), "--format", fmt, "--theta", "%g" % angle["theta_deg"],
                                "--perturbation", "%g" % angle["perturbation_m"], "-o", out],
                               capture_output=True, text=True, env=env, timeout=60)
            check(p.returncode == 0 and "sha256 checked" in p.stdout, "creepctl --format %s: %r" % (fmt, p.stderr))
            with open(out, "rb") as f, open(files["data" if fmt == "lammps-data" else "dump"], "rb") as g:
                check(f.read() == g.read(), "creepctl's %s is the API's" % fmt)
    subprocess.run(["rm", "-rf", tmp], check=False)
    return jid, res


def bad_input(d, jid, res):

    def error(path, want_status, want_field, words):
        status, body, _ = d.get(path)
        check(status == want_status, "%s -> %d, want %d: %r" % (path, status, want_status, body))
        err = body["error"]
        check(err.get("field") == want_field, "%s: field %r" % (path, err))
        for w in words:
            check(w in err["message"], "%s: %r lacks %r" % (path, err["message"], w))
    error("/v1/jobs/%d/final.data?theta_deg=11" % jid, 404, "theta_deg", ["theta_deg=11"])
    error("/v1/jobs/%d/final.dump?theta_deg=10&perturbation_m=1e-5" % jid, 404, "theta_deg", ["perturbation_m=1e-05"])
    error("/v1/jobs/%d/final.data" % jid, 422, "theta_deg", ["required"])
    error("/v1/jobs/%d/final.data?theta_deg=abc" % jid, 422, "theta_deg", ["number"])
    error("/v1/jobs/%d/final.data?theta_deg=10&angle=1" % jid, 422, "angle", ["unknown query parameter"])
    land = d.submit(kind="landscape", preset="ocr-fig5")
    d.wait_state(land["id"], "succeeded", timeout=60)
    error("/v1/jobs/%d/final.data?theta_deg=10" % land["id"], 409, None, ["landscape", "dem_sweep"])
    other = d.add_user("final-other")
    check(d.get("/v1/jobs/%d/final.data?theta_deg=10" % jid, token=other)[0] == 404, "another user's: 404")
    left = [os.path.join(r, f) for r, _, fs in os.walk(d.data_dir) for f in fs if "export.tmp" in f]
    check(not left, "export temporaries left: %r" % left)
    # a job from before final states: its angles' groups have none
    angle = res["angles"][0]
    group = "theta_deg=%g/perturbation_m=%g" % (angle["theta_deg"], angle["perturbation_m"])
    rel = d.sql("SELECT result_dir FROM jobs WHERE id = ?", (jid,))[0][0]
    with h5py.File(os.path.join(d.data_dir, rel, "result.h5"), "r+") as f:
        del f[group + "/final_state"]
    error("/v1/jobs/%d/final.dump?theta_deg=%g" % (jid, angle["theta_deg"]), 409, "theta_deg",
          ["has no final state", "predates final states"])


def test(binary, creepctl, lammps_cat, *flags):
    """Both engines' angles keep a final state; the LAMMPS engine's only
    with --lammps (it runs lmp)."""
    def run(d):
        engines = ("native", "lammps") if "--lammps" in flags else ("native",)
        first = [exports(d, creepctl, lammps_cat, "--lammps" in flags, e) for e in engines][0]
        exports(d, creepctl, lammps_cat, "--lammps" in flags, "native", walls="flat")
        bad_input(d, *first)
    with_daemon(binary, run)


if __name__ == "__main__":
    main(test)
