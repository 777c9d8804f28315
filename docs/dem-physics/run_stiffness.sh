#!/usr/bin/env bash
# Modulus check of docs/dem-physics.md (not run in CI): the physics check's
# geometry and protocol with contacts 100x stiffer (E = 5e7 Pa instead of
# 5e5), at the angles around the soft layer's transition, to see how much
# the softening moves it.  Same simulated times as run_physics.sh (2 s of
# settling at most, then 6 s per angle, the last 2 s averaged), so ten
# times the steps: 11-12 minutes per angle on one core at the last run;
# the angles run two at a time.
#
#   bash docs/dem-physics/run_stiffness.sh BUILD_DIR [WORK_DIR] [ANGLES...]
set -euo pipefail
build=${1:?usage: run_stiffness.sh BUILD_DIR [WORK_DIR] [ANGLES...]}
work=${2:-/tmp/dem-stiff}
shift $(( $# < 2 ? $# : 2 ))
angles=${*:-20 22 24 26}
tool="$build/tests/dem/analysis/dem_analysis_tool"
mkdir -p "$work"
cd "$work"

[ -f packing.data ] ||
  nice "$tool" prepare --depth-d 15 --lx-d 25 --ly-d 5 --E 5e7 --settle-s 2 \
    --seed 1 --data packing.data --h5 packing.h5 | tee prepare.json

run_angle() {
  local theta=$1
  mkdir -p "theta_$theta"
  cat > "theta_$theta/spec.json" <<SPEC
{"kind": "dem", "name": "modulus check, theta $theta",
 "params": {"packing": {"lammps_data": "../packing.data"},
            "contact": {"E_Pa": 5e7, "poisson": 0.45, "friction": 0.5,
                        "restitution": 0.01, "damping": "tsuji"},
            "timestep_s": "auto", "theta_deg": $theta,
            "steps": 2900000, "average_last_steps": 1000000,
            "sample_every": 5000, "blocks": 10, "bins": 60, "seed": 1,
            "threads": 1}}
SPEC
  local start
  start=$(date +%s)
  nice "$tool" run-kind --spec "theta_$theta/spec.json" \
    --base-dir "theta_$theta" --out "theta_$theta" > "theta_$theta/run.log"
  echo "theta $theta: $(( $(date +%s) - start )) s"
}

set -- $angles
while [ $# -gt 0 ]; do
  pids=()
  run_angle "$1" & pids+=($!)
  if [ $# -gt 1 ]; then run_angle "$2" & pids+=($!); fi
  for p in "${pids[@]}"; do wait "$p"; done
  shift $(( $# < 2 ? $# : 2 ))
done

/usr/bin/python3 - "$work" $angles <<'PY'
import json, sys
work, angles = sys.argv[1], sys.argv[2:]
print("theta  surface_u_x_m_s  flowing  z_c_m  mu_c")
for a in angles:
    r = json.load(open(f"{work}/theta_{a}/result.json"))
    print(a, r["surface_u_x_m_s"], r["flowing"], r["z_c_m"], r["mu_c"])
PY
