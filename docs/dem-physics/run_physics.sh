#!/usr/bin/env bash
# The DEM physics check of docs/dem-physics.md (not run in CI): a reduced
# version of the paper's geometry, tilted at six angles, each measured and
# analysed by the `dem` kind; then summarize.py writes the plots and the
# summary next to this script.  About 12 minutes of one core (11.0 at the last run).
#
#   bash docs/dem-physics/run_physics.sh BUILD_DIR [WORK_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:?usage: run_physics.sh BUILD_DIR [WORK_DIR]}
work=${2:-/tmp/dem-physics}
tool="$build/tests/dem/analysis/dem_analysis_tool"
mkdir -p "$work"
cd "$work"

# 15 d_mean deep layer (settled at ~0.6), L_x = 5 L_y = 25 d_mean, the paper's
# grains (2.6-4.2 mm, 2500 kg/m^3), modulus softened to 5e5 Pa.
nice "$tool" prepare --depth-d 15 --lx-d 25 --ly-d 5 --E 5e5 --settle-s 2 \
  --seed 1 --data packing.data --h5 packing.h5 | tee prepare.json

for theta in 20 22 24 26 28 30; do
  mkdir -p "theta_$theta"
  cat > "theta_$theta/spec.json" <<SPEC
{"kind": "dem", "name": "physics check, theta $theta",
 "params": {"packing": {"lammps_data": "../packing.data"},
            "contact": {"E_Pa": 5e5, "poisson": 0.45, "friction": 0.5,
                        "restitution": 0.01, "damping": "tsuji"},
            "timestep_s": "auto", "theta_deg": $theta,
            "steps": 290000, "average_last_steps": 100000, "sample_every": 500,
            "blocks": 10, "bins": 60, "seed": 1, "threads": 1}}
SPEC
  start=$(date +%s)
  nice "$tool" run-kind --spec "theta_$theta/spec.json" --base-dir "theta_$theta" \
    --out "theta_$theta"
  echo "theta $theta: $(( $(date +%s) - start )) s"
done
[ -f "$here/summarize.py" ] && /usr/bin/python3 "$here/summarize.py" "$work" "$here" "$tool"
