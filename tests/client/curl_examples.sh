#!/usr/bin/env bash
# client_curl_examples: every deploy/examples/*.sh against a real creepd —
# submit, list, status, wait, result, fetch, cancel — with the exit statuses
# they share with creepctl (0, 1, 3, 4, 5, 6), and the result and HDF5 file
# they fetch checked against the server's own.
set -u
creepd=$1 src=$2
ex=$src/deploy/examples
here=$(cd "$(dirname "$0")" && pwd)
source "$here/daemon_lib.sh"
tmp=$(mktemp -d)
trap 'stop_creepd; rm -rf "$tmp"' EXIT
cd "$tmp"
fails=0 passes=0 tested=()

pass() { passes=$((passes + 1)); echo "ok   $*"; }
fail() { fails=$((fails + 1)); echo "FAIL $*"; }
# ex NAME WANT-EXIT SCRIPT ARGS...: stdout in $tmp/out, stderr in $tmp/err
ex() {
  local name=$1 want=$2 script=$3; shift 3
  tested+=("$script")
  bash "$ex/$script" "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  if [ "$got" = "$want" ]; then pass "$script $* : $name (exit $got)"; return 0; fi
  fail "$script $* : $name: exited $got, want $want"
  sed 's/^/     /' "$tmp/out" "$tmp/err"
  return 1
}
has() { if grep -qF -- "$3" "$2"; then pass "$1"; else fail "$1: no '$3' in:"; sed 's/^/     /' "$2"; fi; }

start_creepd "$creepd" "$tmp/d" 1 || exit 1

ex "submit" 0 submit.sh "$ex/ocr-fig5.json" && {
  id=$(jq -r .id "$tmp/out")
  # queued, or already taken by the worker
  case $(jq -r .state "$tmp/out") in
    queued|running|succeeded) pass "submit answers the job" ;;
    *) fail "submit: $(cat "$tmp/out")" ;;
  esac
}
ex "wait" 0 wait.sh "$id" && has "wait reports success" "$tmp/out" "job $id: succeeded"
ex "status" 0 status.sh "$id" &&
  { [ "$(jq -r .state "$tmp/out")" = succeeded ] && pass "status is the job JSON" || fail "status: $(head -c 300 "$tmp/out")"; }
ex "list" 0 list.sh && has "list has the job" "$tmp/out" "$id"$'\t'"succeeded"$'\t'"landscape"$'\t'"100%"$'\t'"ocr-fig5"
ex "list filtered" 0 list.sh succeeded landscape 1 && has "one page" "$tmp/out" "$id"$'\t'"succeeded"
ex "result" 0 result.sh "$id" && {
  acurl -sS "$CREEPD_URL/v1/jobs/$id/result" | jq . >"$tmp/direct.json"
  cmp -s "$tmp/out" "$tmp/direct.json" && pass "result is the server's result JSON" || fail "result differs"
}
ex "result field" 0 result.sh "$id" .relief_m &&
  { [ "$(cat "$tmp/out")" = "$(jq .relief_m "$tmp/direct.json")" ] && pass "jq filter" || fail "relief: $(cat "$tmp/out")"; }
ex "fetch" 0 fetch.sh "$id" "$tmp/r.h5" && {
  h5dump -H "$tmp/r.h5" >/dev/null 2>&1 && pass "h5dump -H reads the fetched file" || fail "h5dump -H failed"
  acurl -sS -o "$tmp/direct.h5" "$CREEPD_URL/v1/jobs/$id/result.h5"
  cmp -s "$tmp/r.h5" "$tmp/direct.h5" && pass "fetched bytes are the server's" || fail "fetched file differs"
  ls "$tmp"/r.h5.part.* >/dev/null 2>&1 && fail "fetch left a temporary file" || pass "no temporary file left"
}

# failed, queued, cancelled
cat >"$tmp/fails.json" <<'JSON'
{"kind": "landscape", "preset": "ocr-fig5",
 "params": {"flux_law": {"type": "glassy", "S_c": 0.5, "q_sc": 0.002, "A": 222, "beta": 2.5,
                         "creep_form": "paper"}, "steady_state_exact": "require"}}
JSON
ex "submit a failing job" 0 submit.sh "$tmp/fails.json" && failing=$(jq -r .id "$tmp/out")
ex "wait on a failing job exits 1" 1 wait.sh "$failing" && has "its error" "$tmp/err" "no_steady_state:"
echo '{"kind": "landscape", "preset": "ocr-fig5", "params": {"cells": 4000, "scheme": "explicit"}}' >"$tmp/slow.json"
ex "submit slow" 0 submit.sh "$tmp/slow.json" && slow=$(jq -r .id "$tmp/out")
ex "submit behind it" 0 submit.sh "$ex/ocr-fig5.json" && queued=$(jq -r .id "$tmp/out")
for _ in $(seq 1 100); do
  [ "$(acurl -sS "$CREEPD_URL/v1/jobs/$slow" | jq -r .state)" = running ] && break
  sleep 0.1
done
ex "result before success is an HTTP error" 6 result.sh "$queued" && has "409" "$tmp/err" "creepd answered 409 conflict:"
ex "fetch before success is an HTTP error" 6 fetch.sh "$queued" "$tmp/q.h5" && {
  has "409" "$tmp/err" "creepd answered 409 conflict:"
  [ -e "$tmp/q.h5" ] || ls "$tmp"/q.h5.* >/dev/null 2>&1 && fail "a refused fetch left a file" || pass "a refused fetch leaves no file"
}
ex "cancel queued" 0 cancel.sh "$queued" && has "cancelled" "$tmp/out" "job $queued: cancelled"
ex "wait on it exits 3" 3 wait.sh "$queued"
ex "cancel again is an HTTP error" 6 cancel.sh "$queued" && has "409" "$tmp/err" "creepd answered 409 conflict:"
ex "cancel running" 0 cancel.sh "$slow"
ex "the running job ends cancelled" 3 wait.sh "$slow"
ex "cancelled ones listed" 0 list.sh cancelled && has "both" "$tmp/out" "$queued"$'\t'"cancelled"
ex "unknown job" 6 status.sh 999999 && has "404" "$tmp/err" "creepd answered 404 not_found:"
echo '{"kind": "landscape", "preset": "ocr-fig5", "params": {"cells": -5}}' >"$tmp/bad.json"
ex "invalid spec" 6 submit.sh "$tmp/bad.json" && has "the field" "$tmp/err" "field: params.cells"
ex "usage" 4 status.sh
CREEPD_URL=http://127.0.0.1:$(free_port) ex "unreachable" 5 list.sh

# every script in deploy/examples was exercised; lib.sh, which they source,
# through each of them
for s in "$ex"/*.sh; do
  name=$(basename "$s")
  if [ "$name" = lib.sh ]; then continue; fi
  grep -q '^source .*/lib.sh"$' "$s" && pass "$name sources lib.sh" || fail "$name does not source lib.sh"
  printf '%s\n' "${tested[@]}" | grep -qx "$name" && pass "$name is tested" || fail "$name is not exercised by this test"
done
echo "$passes passed, $fails failed"
[ "$fails" = 0 ]
