#!/usr/bin/env bash
# Variants of the physics check of docs/dem-physics.md (not run in CI): its
# geometry and protocol with another modulus or layer depth, at chosen
# angles, to see what moves the transition.  The simulated times are
# run_physics.sh's (2 s of settling at most, then 6 s per angle, the last
# 2 s averaged), so the steps scale with sqrt(E / 5e5 Pa) (the auto time
# step is a fixed fraction of the Rayleigh time).  The angles run two at a
# time, one core each.
#
#   bash docs/dem-physics/run_variant.sh BUILD_DIR WORK_DIR E_PA DEPTH_D ANGLES...
#
# The modulus check:  run_variant.sh build /tmp/dem-stiff 5e7 15 20 21 22
#   (11-12 minutes of one core per angle at the last run)
# The depth check:    run_variant.sh build /tmp/dem-deep 5e5 45 22 23 24 25
set -euo pipefail
usage="usage: run_variant.sh BUILD_DIR WORK_DIR E_PA DEPTH_D ANGLES..."
[ $# -ge 5 ] || { echo "$usage" >&2; exit 2; }
build=$1 work=$2 E=$3 depth=$4
shift 4
tool="$build/tests/dem/analysis/dem_analysis_tool"
# steps per angle and their split, as run_physics.sh's at 5e5 Pa (580
# samples apart, the last 200 averaged), scaled to the same simulated times
every=$(/usr/bin/python3 -c "import math; print(max(1, round(500 * math.sqrt($E / 5e5))))")
steps=$((580 * every)) average=$((200 * every))
mkdir -p "$work"
cd "$work"

[ -f packing.data ] ||
  nice "$tool" prepare --depth-d "$depth" --lx-d 25 --ly-d 5 --E "$E" \
    --settle-s 2 --seed 1 --data packing.data --h5 packing.h5 | tee prepare.json

run_angle() {
  local theta=$1
  mkdir -p "theta_$theta"
  cat > "theta_$theta/spec.json" <<SPEC
{"kind": "dem", "name": "physics check variant (E $E Pa, $depth d), theta $theta",
 "params": {"packing": {"lammps_data": "../packing.data"},
            "contact": {"E_Pa": $E, "poisson": 0.45, "friction": 0.5,
                        "restitution": 0.01, "damping": "tsuji"},
            "timestep_s": "auto", "theta_deg": $theta,
            "steps": $steps, "average_last_steps": $average,
            "sample_every": $every, "blocks": 10, "bins": $((4 * depth)),
            "seed": 1, "threads": 1}}
SPEC
  local start
  start=$(date +%s)
  nice "$tool" run-kind --spec "theta_$theta/spec.json" \
    --base-dir "theta_$theta" --out "theta_$theta" > "theta_$theta/run.log"
  echo "theta $theta: $(( $(date +%s) - start )) s"
}

angles="$*"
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
