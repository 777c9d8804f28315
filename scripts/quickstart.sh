#!/usr/bin/env bash
# The README's first command.  On a fresh Debian 12 machine (as root):
# installs what is missing, builds creepd and creepctl (release, into build/),
# starts creepd on loopback with its data in ./var, submits the `ocr-fig5`
# landscape job with creepctl, follows it with a progress bar, and prints the
# result summary.
#
# The daemon is left running afterwards so that the job, its HDF5 file and
# more jobs can be explored with creepctl or curl; the script prints its URL,
# PID and how to stop it.  Re-running is safe: a daemon started by an earlier
# run is stopped cleanly (SIGTERM; queued jobs persist in ./var) and a fresh
# one is started from the binary just built.
#
#   bash scripts/quickstart.sh          # everything above
#   bash scripts/quickstart.sh --stop   # stop the quickstart daemon
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
var=$here/var
pidfile=$var/quickstart.pid
urlfile=$var/quickstart.url
creepd=$here/build/server/creepd
creepctl=$here/build/client/creepctl

say() { printf '\n== %s\n' "$*"; }

# The pid in the pid file, if that process is still our creepd.
running_pid() {
  [ -r "$pidfile" ] || return 1
  local pid
  pid=$(cat "$pidfile")
  [ -n "$pid" ] && [ -r "/proc/$pid/cmdline" ] || return 1
  tr '\0' ' ' <"/proc/$pid/cmdline" | grep -q "creepd serve .*--data-dir $var" || return 1
  echo "$pid"
}

stop_daemon() {
  local pid
  pid=$(running_pid) || { rm -f "$pidfile" "$urlfile"; return 0; }
  echo "stopping the quickstart creepd (pid $pid)"
  kill -TERM "$pid" 2>/dev/null || true
  for _ in $(seq 1 100); do
    [ -d "/proc/$pid" ] || break
    sleep 0.1
  done
  if [ -d "/proc/$pid" ]; then
    echo "creepd $pid did not stop within 10 s; killing it (accepted jobs are kept)"
    kill -KILL "$pid" 2>/dev/null || true
  fi
  rm -f "$pidfile" "$urlfile"
}

port_free() {
  /usr/bin/python3 - "$1" <<'PY'
import socket, sys
s = socket.socket()
try:
    s.bind(("127.0.0.1", int(sys.argv[1])))
except OSError:
    sys.exit(1)
PY
}

# 8080 (creepctl's default server) when free, else any free loopback port.
pick_port() {
  if port_free 8080; then echo 8080; return; fi
  /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

start_daemon() {
  local port=$1 url=http://127.0.0.1:$1
  mkdir -p "$var"
  echo "starting creepd on $url (data in $var, log in $var/creepd.log)"
  # setsid: the daemon outlives this script and a Ctrl-C while waiting.
  setsid "$creepd" serve --listen 127.0.0.1 --port "$port" --data-dir "$var" --workers "$(nproc)" \
    >>"$var/creepd.log" 2>&1 </dev/null &
  local pid=$!
  echo "$pid" >"$pidfile"
  echo "$url" >"$urlfile"
  for _ in $(seq 1 300); do
    if curl -sf "$url/v1/health" >/dev/null 2>&1; then return 0; fi
    if ! [ -d "/proc/$pid" ]; then
      echo "creepd exited during start-up; the end of $var/creepd.log:" >&2
      tail -n 20 "$var/creepd.log" >&2
      rm -f "$pidfile" "$urlfile"
      exit 1
    fi
    sleep 0.1
  done
  echo "creepd did not answer $url/v1/health within 30 s; see $var/creepd.log" >&2
  exit 1
}

if [ "${1:-}" = "--stop" ]; then
  stop_daemon
  exit 0
fi
[ $# -eq 0 ] || { echo "usage: $0 [--stop]" >&2; exit 4; }

say "installing missing packages"
bash scripts/install-deps.sh

say "building creepd and creepctl (release) in build/"
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCREEPD_TESTS=OFF >/dev/null
cmake --build build -j"$(nproc)" --target creepd creepctl

say "starting the daemon"
stop_daemon
start_daemon "$(pick_port)"
url=$(cat "$urlfile")
pid=$(cat "$pidfile")
# The daemon's first start made the admin and wrote its token there (mode
# 0600); creepctl reads CREEPD_TOKEN from the environment, so the token never
# shows on a command line.
if ! [ -r "$var/admin.token" ]; then
  echo "no $var/admin.token (removed?); make a new admin token with:" >&2
  echo "  $creepd user --data-dir $var token admin > $var/admin.token" >&2
  exit 1
fi
CREEPD_TOKEN=$(cat "$var/admin.token")
export CREEPD_TOKEN

say "submitting deploy/examples/ocr-fig5.json and waiting for it"
# -q: stdout carries only the job id; the progress bar is drawn on stderr.
status=0
id=$("$creepctl" --server "$url" submit -q --wait deploy/examples/ocr-fig5.json) || status=$?
if [ -z "$id" ]; then
  echo "the submission failed (creepctl exit $status)" >&2
  exit "$status"
fi

if [ "$status" = 0 ]; then
  say "result of job $id"
  "$creepctl" --server "$url" result "$id"
else
  say "job $id did not succeed (creepctl exit $status)"
  "$creepctl" --server "$url" status "$id" || true
fi

cat <<MSG

== creepd keeps running
  URL   $url   (export CREEPD_URL=$url for creepctl and deploy/examples/*.sh)
  TOKEN the admin's, in $var/admin.token: export CREEPD_TOKEN=\$(cat $var/admin.token)
        (more users: build/server/creepd user --data-dir $var add NAME)
  PID   $pid   log: $var/creepd.log, data: $var
  try   build/client/creepctl --server $url list
        build/client/creepctl --server $url fetch $id -o job-$id.h5
  stop  bash scripts/quickstart.sh --stop   (or: kill $pid)
MSG
exit "$status"
