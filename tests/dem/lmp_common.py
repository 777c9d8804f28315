"""Shared helpers of the DEM-vs-LAMMPS tests: run lmp, write decks and data
files, read dumps.  Used by tests/dem/*.py and engine/dem/bench/."""
import math
import os
import random
import subprocess

LMP = os.environ.get("LMP", "lmp")

PREP_DECK = """# test packing: lattice rain of N grains at a soft modulus, settle,
# freeze the grains below 1.2 d_mean as the base (after in.incline prep)
variable dmin   equal 0.0026
variable dmax   equal 0.0042
variable dm     equal 0.0033
units           si
atom_style      sphere
atom_modify     map array
boundary        p p fm
comm_modify     vel yes
variable d3     equal (${dmax}^4-${dmin}^4)/(4*(${dmax}-${dmin}))
variable Vg     equal PI/6*${d3}
variable Ly     equal sqrt(${N}*${Vg}/(0.6*${hd}*${dm}*5.0))
variable Lx     equal 5.0*${Ly}
variable a      equal 1.05*${dmax}
variable nx     equal floor(${Lx}/${a})
variable ny     equal floor(${Ly}/${a})
variable nz     equal ceil(${N}/(${nx}*${ny}))
variable Hc     equal ${dmax}+(${nz}+1)*${a}
region          box block 0 ${Lx} 0 ${Ly} 0 ${Hc} units box
create_box      2 box
lattice         sc ${a} origin 0.5 0.5 0.5
variable xcr    equal ${nx}*${a}
variable ycr    equal ${ny}*${a}
variable zcr1   equal ${dmax}
variable zcr2   equal ${dmax}+${nz}*${a}
region          cr block 0 ${xcr} 0 ${ycr} ${zcr1} ${zcr2} units box
create_atoms    1 region cr
variable dv     atom ${dmin}+(${dmax}-${dmin})*random(0,1,${seed})
set             group all diameter v_dv
set             group all density 2500
displace_atoms  all random 1e-4 1e-4 1e-4 ${seed} units box
velocity        all create 1e-3 ${seed} dist gaussian
pair_style      granular
pair_coeff      * * hertz/material ${E} 0.01 0.45 damping tsuji tangential mindlin NULL 1.0 0.5
fix             wall all wall/gran granular hertz/material ${E} 0.01 0.45 damping tsuji tangential mindlin NULL 1.0 0.5 zplane 0.0 NULL
fix             int all nve/sphere
fix             grav all gravity 9.81 vector 0 0 -1
timestep        ${dt}
neighbor        0.001 bin
neigh_modify    delay 0 every 1 check yes
thermo          10000
run             ${steps}
variable        zb equal 1.2*${dm}
region          basereg block INF INF INF INF INF ${zb} units box
set             region basereg type 2
velocity        all set 0 0 0
set             group all omega 0 0 0
write_data      ${out}
"""

# The inclined-layer setup every comparison deck shares (in.incline's run
# mode): the packing, Hertz-Mindlin with LAMMPS 29 Sep 2021's tsuji damping,
# the floor wall, the frozen base, nve/sphere.  {ld} is "" or
# " limit_damping".
INCLINE_SETUP = """units           si
atom_style      sphere
atom_modify     map array
boundary        p p fm
comm_modify     vel yes
read_data       {data}
group           base type 2
group           mobile type 1
pair_style      granular
pair_coeff      * * hertz/material {E!r} {e!r} {nu!r} damping tsuji tangential mindlin NULL 1.0 {mu!r}{ld}
fix             wall all wall/gran granular hertz/material {E!r} {e!r} {nu!r} damping tsuji tangential mindlin NULL 1.0 {mu!r}{ld} zplane 0.0 NULL
fix             frz base freeze
fix             int mobile nve/sphere
"""

RUN_DECK = """# same packing, same parameters as dem_tool: frozen base, floor wall,
# tilted gravity; dumps in full precision
""" + INCLINE_SETUP + """fix             grav all gravity 9.81 vector {gx!r} 0 {gz!r}
timestep        {dt!r}
neighbor        {skin!r} bin
neigh_modify    delay 0 every 1 check yes
compute         sa all stress/atom NULL virial
dump            d all custom {every} {dump} id type x y z ix iy iz vx vy vz diameter fx fy fz tqx tqy tqz c_sa[1] c_sa[2] c_sa[3] c_sa[4] c_sa[5] c_sa[6]
dump_modify     d format float %.17g sort id
thermo          {every}
run             {steps}
"""

STIFFEN_DECK = """# quasi-static geometric ramp of the modulus E0 -> E (gravity along -z,
# frozen base), avoiding the elastic explosion of a sudden switch
units           si
atom_style      sphere
atom_modify     map array
boundary        p p fm
comm_modify     vel yes
read_data       ${data}
group           base type 2
group           mobile type 1
pair_style      granular
pair_coeff      * * hertz/material ${E0} 0.01 0.45 damping tsuji tangential mindlin NULL 1.0 0.5
fix             wall all wall/gran granular hertz/material ${E0} 0.01 0.45 damping tsuji tangential mindlin NULL 1.0 0.5 zplane 0.0 NULL
fix             frz base freeze
fix             int mobile nve/sphere
fix             grav all gravity 9.81 vector 0 0 -1
neighbor        0.001 bin
neigh_modify    delay 0 every 1 check yes
thermo          100000
variable        k loop ${nramp}
label           ramp
variable        Ek equal ${E0}*(${E}/${E0})^(v_k/${nramp})
variable        dtk equal ${dt0}*sqrt(${E0}/v_Ek)
variable        Eks string $(v_Ek:%.6g)
pair_coeff      * * hertz/material ${Eks} 0.01 0.45 damping tsuji tangential mindlin NULL 1.0 0.5
unfix           wall
fix             wall all wall/gran granular hertz/material ${Eks} 0.01 0.45 damping tsuji tangential mindlin NULL 1.0 0.5 zplane 0.0 NULL
timestep        $(v_dtk)
run             ${rsteps}
next            k
jump            SELF ramp
velocity        mobile set 0 0 0
set             group all omega 0 0 0
write_data      ${out}
"""

REPLICATE_DECK = """units si
atom_style sphere
atom_modify map array
boundary p p fm
read_data ${data}
replicate ${rep} ${rep} 1
write_data ${out}
"""

BENCH_DECK = """# timed run for the speed comparison: the same law and fixes as creepd
""" + INCLINE_SETUP.replace("{e!r} {nu!r}", "0.01 0.45").replace("{mu!r}{ld}", "0.5") + """fix             grav all gravity 9.81 vector {gx!r} 0 {gz!r}
timestep        {dt!r}
neighbor        0.001 bin
neigh_modify    delay 0 every 1 check yes
thermo          1000000
run             0
run             {steps}
"""

RESTITUTION_DECK = """# head-on collision of two d = 3.3 mm grains, damping tsuji: prints the
# measured restitution -v_rel,after / v_rel,before
units si
atom_style sphere
atom_modify map array
boundary p p p
comm_modify vel yes
region b block -0.02 0.02 -0.02 0.02 -0.02 0.02 units box
create_box 1 b
create_atoms 1 single -0.00166 0 0 units box
create_atoms 1 single  0.00166 0 0 units box
set group all diameter 0.0033
set group all density 2500
pair_style granular
pair_coeff * * hertz/material ${E} ${e} 0.45 damping tsuji tangential mindlin NULL 1.0 0.5
group one id 1
group two id 2
variable vh equal ${v}/2
variable mvh equal -${vh}
velocity one set ${vh} 0 0
velocity two set ${mvh} 0 0
fix 1 all nve/sphere
timestep ${dt}
neighbor 0.001 bin
neigh_modify delay 0 every 1 check yes
variable vrel equal vx[2]-vx[1]
thermo 1000000
run $(round((4e-5/v_v+0.002)/v_dt))
print "RESULT e_meas=$(v_vrel/v_v:%.9f)"
"""


def walled_prep_deck(mu_w=0.5):
    """PREP_DECK between two flat side walls at y = 0 and L_y (boundary
    p f fm), so that the settled grains rest against both walls."""
    return PREP_DECK.replace("boundary        p p fm", "boundary        p f fm").replace(
        "zplane 0.0 NULL\n",
        "zplane 0.0 NULL\nfix             wally all wall/gran granular hertz/material "
        "${E} 0.01 0.45 damping tsuji tangential mindlin NULL 1.0 %r yplane 0.0 ${Ly}\n" % mu_w)


def with_side_walls(deck, E, e, nu, mu_w, ylo, yhi, ld=""):
    """A run deck (RUN_DECK / INCLINE_SETUP text, formatted) with the two
    flat side walls of creepd's side_walls {"type": "flat"}: y fixed, and
    fix wall/gran with the grains' law and friction mu_w at the box's y
    bounds, defined right after the floor (the order of the forces)."""
    assert "boundary        p p fm" in deck
    deck = deck.replace("boundary        p p fm", "boundary        p f fm")
    floor_end = deck.index("zplane 0.0 NULL\n") + len("zplane 0.0 NULL\n")
    line = ("fix             wally all wall/gran granular hertz/material %r %r %r "
            "damping tsuji tangential mindlin NULL 1.0 %r%s yplane %r %r\n"
            % (E, e, nu, mu_w, ld, ylo, yhi))
    return deck[:floor_end] + line + deck[floor_end:]


def run_lmp(deck_text, workdir, name, variables=None, np=1):
    path = os.path.join(workdir, name)
    with open(path, "w") as f:
        f.write(deck_text)
    cmd = [LMP, "-in", name, "-log", name + ".log", "-screen", "none"]
    for k, v in (variables or {}).items():
        cmd += ["-var", k, str(v)]
    if np > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np",
               str(np)] + cmd
    subprocess.run(cmd, cwd=workdir, check=True)
    return path + ".log"


def prep_packing(workdir, out="prep.data", N=420, hd=6, E=5e6, dt=6e-6,
                 steps=40000, seed=12345, deck=PREP_DECK):
    """A settled packing with a frozen base, cached in workdir."""
    path = os.path.join(workdir, out)
    if not os.path.exists(path):
        run_lmp(deck, workdir, out + ".in",
                dict(N=N, hd=hd, E=E, dt=dt, steps=steps, seed=seed, out=out))
    return path


def gravity_vector(theta_deg):
    """sin/cos exactly as creepd computes them (theta * pi / 180)."""
    th = theta_deg * math.pi / 180.0
    return math.sin(th), -math.cos(th)


def read_data(path):
    """(header lines up to Atoms, atoms {id: fields}, velocities {id: ...})"""
    with open(path) as f:
        lines = f.read().split("\n")
    head, atoms, vel, sec = [], {}, {}, None
    for ln in lines:
        s = ln.split("#")[0].strip()
        if s in ("Atoms", "Velocities"):
            sec = s
            continue
        if sec is None:
            head.append(ln)
        elif s:
            p = s.split()
            (atoms if sec == "Atoms" else vel)[int(p[0])] = p[1:]
    return head, atoms, vel


def write_data(path, head, atoms, vel):
    with open(path, "w") as f:
        f.write("\n".join(head).rstrip() + "\n\nAtoms # sphere\n\n")
        for i in sorted(atoms):
            f.write("%d %s\n" % (i, " ".join(atoms[i])))
        f.write("\nVelocities\n\n")
        for i in sorted(vel):
            f.write("%d %s\n" % (i, " ".join(vel[i])))


def randomize_velocities(src, dst, v=0.01, w=5.0, seed=7):
    """Random v, omega on mobile (type 1) grains so that damping and the
    tangential law are exercised from the first evaluation."""
    head, atoms, vel = read_data(src)
    rng = random.Random(seed)
    for i in atoms:
        if atoms[i][0] == "1":
            vel[i] = [repr(rng.uniform(-v, v)) for _ in range(3)] + \
                     [repr(rng.uniform(-w, w)) for _ in range(3)]
        else:
            vel[i] = ["0"] * 6
    write_data(dst, head, atoms, vel)


def read_dump(path):
    """{step: {id: {column: float}}}"""
    frames = {}
    with open(path) as f:
        lines = f.read().split("\n")
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step = int(lines[k + 1])
            n = int(lines[k + 3])
            cols = lines[k + 8].split()[2:]
            rows = {}
            for ln in lines[k + 9:k + 9 + n]:
                p = ln.split()
                rows[int(p[0])] = {c: float(x) for c, x in zip(cols, p)}
            frames[step] = rows
            k += 9 + n
        else:
            k += 1
    return frames
