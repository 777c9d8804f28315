# Sourced by the client and curl-example end-to-end tests: starts the real
# creepd on a free loopback port in a temporary data directory and stops it.
#   start_creepd CREEPD DATA_DIR [WORKERS]   sets CREEPD_PID, CREEPD_URL and
#                                            CREEPD_TOKEN (the admin's, from
#                                            DATA_DIR/var/admin.token)
#   stop_creepd                              SIGTERM, then the exit status
free_port() {
  /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

# A free port can be taken by a parallel test between the probe and creepd's
# bind, so a start that dies is retried on another port.
start_creepd() {
  local bin=$1 dir=$2 workers=${3:-1} port try
  mkdir -p "$dir"
  CREEPD_LOG=$dir/creepd.log
  for try in 1 2 3; do
    port=$(free_port)
    "$bin" serve --listen 127.0.0.1 --port "$port" --data-dir "$dir/var" --workers "$workers" \
      >>"$CREEPD_LOG" 2>&1 </dev/null &
    CREEPD_PID=$!
    CREEPD_URL=http://127.0.0.1:$port
    export CREEPD_URL
    for _ in $(seq 1 300); do
      if curl -sf "$CREEPD_URL/v1/health" >/dev/null 2>&1; then
        CREEPD_TOKEN=$(cat "$dir/var/admin.token")
        export CREEPD_TOKEN
        return 0
      fi
      kill -0 "$CREEPD_PID" 2>/dev/null || break
      sleep 0.1
    done
    if kill -0 "$CREEPD_PID" 2>/dev/null; then
      echo "creepd did not answer on $CREEPD_URL"
      return 1
    fi
    wait "$CREEPD_PID" 2>/dev/null
    CREEPD_PID=
    echo "creepd exited at start (try $try):"
    tail -n 5 "$CREEPD_LOG"
  done
  return 1
}

stop_creepd() {
  [ -n "${CREEPD_PID:-}" ] || return 0
  kill -TERM "$CREEPD_PID" 2>/dev/null || true
  local rc=0
  wait "$CREEPD_PID" || rc=$?
  CREEPD_PID=
  return "$rc"
}

# curl as the admin, for the tests' own direct requests.
acurl() {
  curl -H "Authorization: Bearer $CREEPD_TOKEN" "$@"
}
