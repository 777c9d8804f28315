#!/usr/bin/env bash
# The reproduction study of docs/paper-reproduction.md (not run in CI): runs
# each named variant's dem_sweep spec (specs/VARIANT.json) with
# `creepd run`, one after another, keeps its result in WORK_DIR/VARIANT,
# and writes the variant's plots, summary.json and result.json into
# results/VARIANT (plot.py of docs/sweep-validation); compare.py and
# figures.py read results/ as their WORK_DIR.  Angles of one variant run THREADS at
# a time (one core each); `nice` leaves the machine usable meanwhile.
#
#   bash docs/paper-reproduction/run.sh BUILD_DIR WORK_DIR THREADS VARIANT...
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
[ $# -ge 4 ] || { echo "usage: run.sh BUILD_DIR WORK_DIR THREADS VARIANT..." >&2; exit 2; }
build=$(cd "$1" && pwd) work=$2 threads=$3
shift 3
mkdir -p "$work"
for v in "$@"; do
  spec="$here/specs/$v.json"
  [ -f "$spec" ] || { echo "no spec $spec" >&2; exit 2; }
  out="$work/$v"
  if [ -f "$out/result.json" ]; then echo "$v: done already ($out)"; else
    mkdir -p "$out"
    start=$(date +%s)
    nice -n 19 "$build/server/creepd" run "$spec" --out "$out" --threads "$threads" \
      > "$out/run.log" 2>&1
    echo "$v: $(( $(date +%s) - start )) s wall on $threads thread(s)" | tee "$out/wall.txt"
  fi
  mkdir -p "$here/results/$v"
  /usr/bin/python3 "$here/../sweep-validation/plot.py" "$out/result.json" "$here/results/$v"
  cp "$out/wall.txt" "$here/results/$v/wall.txt" 2>/dev/null || true
  cp "$out/result.json" "$here/results/$v/result.json"
done
