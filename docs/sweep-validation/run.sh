#!/usr/bin/env bash
# The documented dem_sweep validation run of issue 5 (docs/sweep-validation.md;
# not run in CI): a 20 d_mean deep layer (L_x = 5 L_y) swept through the
# repose angle as ONE dem_sweep job of a real daemon, submitted with curl,
# followed with creepctl, queried with sqlite3, its HDF5 fetched, then
# plotted by plot.py.  About 45 minutes on 2 cores.
#
#   bash docs/sweep-validation/run.sh BUILD_DIR [WORK_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "${1:?usage: run.sh BUILD_DIR [WORK_DIR]}" && pwd)
work=${2:-/tmp/sweep-validation}
mkdir -p "$work"
port=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export CREEPD_URL=http://127.0.0.1:$port

"$build/server/creepd" serve --listen 127.0.0.1 --port "$port" \
  --data-dir "$work/var" --workers 2 --checkpoint-interval-s 120 \
  >"$work/creepd.log" 2>&1 &
daemon=$!
trap 'kill $daemon 2>/dev/null; wait $daemon 2>/dev/null || true' EXIT
for _ in $(seq 50); do curl -sf "$CREEPD_URL/v1/health" >/dev/null && break; sleep 0.1; done
# the admin's token, which the daemon's first start wrote (creepctl reads it
# from the environment; curl gets the header from a file descriptor)
CREEPD_TOKEN=$(cat "$work/var/admin.token")
export CREEPD_TOKEN
auth() { printf 'Authorization: Bearer %s\n' "$CREEPD_TOKEN"; }

# submit with plain curl, as a user would
id=$(curl -sS -X POST -H @<(auth) -H 'Content-Type: application/json' \
       --data-binary @"$here/spec.json" "$CREEPD_URL/v1/jobs" | jq -r .id)
echo "job $id submitted to $CREEPD_URL"
start=$(date +%s)
"$build/client/creepctl" wait "$id"
echo "wall: $(( $(date +%s) - start )) s"
"$build/client/creepctl" result "$id" | tee "$work/result.txt"
curl -sS -H @<(auth) "$CREEPD_URL/v1/jobs/$id/result" > "$work/result.json"
"$build/client/creepctl" fetch "$id" -o "$work/sweep.h5"
sqlite3 -header -column "$work/var/creepd.db" \
  "SELECT theta_deg, perturbation_m, flowing, round(surface_u_x_m_s, 9) AS u_surf,
          round(z_c_m / d_mean_m, 2) AS z_c_d, u_x_c_m_s, round(mu_c, 3) AS mu_c,
          round(wall_s) AS wall_s
   FROM dem_sweep_angles WHERE job_id = $id ORDER BY perturbation_m, theta_deg;" \
  | tee "$work/angles.txt"
/usr/bin/python3 "$here/plot.py" "$work/result.json" "$here"
