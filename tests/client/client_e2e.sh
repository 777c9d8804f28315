#!/usr/bin/env bash
# client_e2e: creepctl against a real creepd (one worker, temporary data
# directory, free loopback port): submit --wait, status, list, result (its
# numbers checked against the result JSON), fetch (h5dump -H of the file, its
# SHA-256 against the server's), a live progress bar on a pseudo-terminal,
# cancel of a queued and of a running job, and the exit statuses scripts rely
# on: 0 succeeded, 1 failed, 3 cancelled, 4 usage, 5 unreachable, 6 HTTP error;
# a one-angle sweep that does not flow: its plain wait lines and the reasons
# its summary prints.
set -u
ctl=$1 creepd=$2 src=$3
here=$(cd "$(dirname "$0")" && pwd)
source "$here/daemon_lib.sh"
tmp=$(mktemp -d)
trap 'stop_creepd; rm -rf "$tmp"' EXIT
fails=0 passes=0

pass() { passes=$((passes + 1)); echo "ok   $*"; }
fail() { fails=$((fails + 1)); echo "FAIL $*"; }
# run NAME WANT-EXIT ARGS...: creepctl's stdout in $tmp/out, stderr in $tmp/err
run() {
  local name=$1 want=$2; shift 2
  "$ctl" "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  if [ "$got" = "$want" ]; then pass "$name (exit $got)"; return 0; fi
  fail "$name: creepctl $* exited $got, want $want"
  sed 's/^/     /' "$tmp/out" "$tmp/err"
  return 1
}
has() { # has NAME FILE TEXT: FILE contains the fixed string TEXT
  if grep -qF -- "$3" "$2"; then pass "$1"; else fail "$1: no '$3' in:"; sed 's/^/     /' "$2"; fi
}

cd "$tmp"
start_creepd "$creepd" "$tmp/d" 1 || exit 1
spec=$src/deploy/examples/ocr-fig5.json

# --- a job that succeeds ------------------------------------------------------
run "submit --wait" 0 submit --wait "$spec" && {
  # (queued, or already running: the worker may take it before the answer)
  has "submit prints the job" "$tmp/out" "submitted job 1 (landscape, "
  has "wait ends succeeded" "$tmp/out" "job 1 landscape: succeeded"
  [ "$(grep -c succeeded "$tmp/out")" = 1 ] && pass "the final state is printed once" ||
    fail "the final state more than once: $(cat "$tmp/out")"
}
run "submit -q" 0 submit -q "$spec"
id=$(cat "$tmp/out")
[ "$id" = 2 ] && pass "submit -q prints only the id" || fail "submit -q printed '$id'"
run "wait" 0 wait "$id"
run "status" 0 status "$id" && {
  has "status shows the state" "$tmp/out" "  state        succeeded"
  has "status shows the kind and name" "$tmp/out" "job $id: landscape \"ocr-fig5\""
}
run "status --json" 0 --json status "$id" &&
  { [ "$(jq -r '.id,.state' "$tmp/out" | tr '\n' ' ')" = "$id succeeded " ] &&
    pass "status --json is the job JSON" || fail "status --json: $(head -c 200 "$tmp/out")"; }
run "list" 0 list && has "list shows job $id" "$tmp/out" "       $id  succeeded  landscape        100%"
run "list --limit 1" 0 list --state succeeded --kind landscape --limit 1 && {
  [ "$(grep -c landscape "$tmp/out")" = 1 ] && pass "one row" || fail "list --limit 1: $(cat "$tmp/out")"
  has "a next page is announced" "$tmp/err" "more jobs: creepctl list --cursor "
}

# the summary prints the server's own numbers
acurl -sS "$CREEPD_URL/v1/jobs/$id/result" >"$tmp/result.json"
run "result" 0 result "$id" && {
  has "result names the kind" "$tmp/out" "job $id: landscape result (glassy law, implicit scheme)"
  has "result: cells" "$tmp/out" "  cells                40"
  has "result: relief" "$tmp/out" "  relief               $(jq -r '.relief_m' "$tmp/result.json" | xargs printf '%.6g') m"
  has "result: max gradient" "$tmp/out" "  max gradient         $(jq -r '.max_gradient' "$tmp/result.json" | xargs printf '%.6g') (S_c 0.5)"
  has "result: x_c" "$tmp/out" "  x_c (S > S_c from)   $(jq -r '.x_c_m' "$tmp/result.json" | xargs printf '%.6g') m"
  has "result: steady" "$tmp/out" "  steady               $(jq -r 'if .steady then "yes" else "no" end' "$tmp/result.json")"
  has "result: mass balance" "$tmp/out" "  mass-balance error   $(jq -r '.mass_balance_error' "$tmp/result.json" | xargs printf '%.6g')"
  has "result: steps" "$tmp/out" "  steps                $(jq -r '"\(.steps) (\(.rejected_steps) rejected)"' "$tmp/result.json")"
}

# --- fetch: the HDF5 file, whole --------------------------------------------
run "fetch" 0 fetch "$id" -o "$tmp/r.h5" && {
  h5dump -H "$tmp/r.h5" >"$tmp/h5" 2>&1 && pass "h5dump -H reads the file" || fail "h5dump -H: $(head -5 "$tmp/h5")"
  has "the file holds the final profile" "$tmp/h5" 'GROUP "final"'
  want=$(acurl -sS -D - -o /dev/null "$CREEPD_URL/v1/jobs/$id/result.h5" | tr -d '\r' | awk -F': ' 'tolower($1)=="x-content-sha256"{print $2}')
  got=$(sha256sum "$tmp/r.h5" | cut -d' ' -f1)
  [ -n "$want" ] && [ "$want" = "$got" ] && pass "fetched bytes match X-Content-SHA256" || fail "sha256 $got, server says '$want'"
  ls "$tmp"/r.h5.part.* >/dev/null 2>&1 && fail "fetch left a temporary file" || pass "no temporary file left"
}
run "fetch default name" 0 fetch "$id"
[ -s "job-$id.h5" ] && pass "fetch without -o writes job-$id.h5" || fail "no job-$id.h5"
rm -f "job-$id.h5"

# --- a live progress bar on a terminal (util-linux script gives a pty) --------
if command -v script >/dev/null; then
  script -qec "$ctl wait $id" /dev/null </dev/null >"$tmp/tty" 2>&1
  rc=$?
  [ "$rc" = 0 ] && pass "wait on a terminal (exit 0)" || fail "wait on a terminal exited $rc"
  has "the bar is drawn in place" "$tmp/tty" $'\r'"job $id [####"
  has "the bar shows 100% and an ETA" "$tmp/tty" "100.0%  eta 0s"
fi

# --- failed, cancelled ----------------------------------------------------------
cat >"$tmp/fails.json" <<'JSON'
{"kind": "landscape", "name": "fails", "preset": "ocr-fig5",
 "params": {"flux_law": {"type": "glassy", "S_c": 0.5, "q_sc": 0.002, "A": 222, "beta": 2.5,
                         "creep_form": "paper"}, "steady_state_exact": "require"}}
JSON
run "submit --wait of a failing job exits 1" 1 submit --wait "$tmp/fails.json" &&
  has "the job's error is printed" "$tmp/out" "no_steady_state: params.steady_state_exact:"

cat >"$tmp/slow.json" <<'JSON'
{"kind": "landscape", "name": "slow", "preset": "ocr-fig5", "params": {"cells": 4000, "scheme": "explicit"}}
JSON
run "submit slow" 0 submit -q "$tmp/slow.json"
slow=$(cat "$tmp/out")
run "submit queued behind it" 0 submit -q "$spec"
queued=$(cat "$tmp/out")
for _ in $(seq 1 100); do
  [ "$(acurl -sS "$CREEPD_URL/v1/jobs/$slow" | jq -r .state)" = running ] && break
  sleep 0.1
done
run "status of the queued job" 0 status "$queued" && has "it is queued" "$tmp/out" "  state        queued"
run "list shows the user's counts" 0 list && has "the counts" "$tmp/out" "user admin: 1 running, 1 queued"

# --- arrays, "after", --name/--priority, list filters, the queue (golden) --------
cat >"$tmp/pair.json" <<'JSON'
[{"kind": "landscape", "preset": "ocr-fig5", "name": "pair-a"},
 {"kind": "landscape", "preset": "ocr-fig5", "name": "pair-b", "after": [{"array_index": 0}]}]
JSON
pa=$((queued + 1)) pb=$((queued + 2))
run "submit an array" 0 submit --priority -3 "$tmp/pair.json" && {
  printf 'submitted job %s (landscape, queued)\nsubmitted job %s (landscape, queued)\n' "$pa" "$pb" >"$tmp/want"
  diff "$tmp/want" "$tmp/out" >/dev/null && pass "submit of an array: golden text" ||
    { fail "submit of an array:"; diff "$tmp/want" "$tmp/out"; }
}
run "status of the array's first" 0 status "$pa" && {
  sed -n '1,4p' "$tmp/out" >"$tmp/got"
  printf 'job %s: landscape "pair-a"\n  state        queued\n  queue        position 2 (1 job ahead)\n  priority     -3\n' "$pa" >"$tmp/want"
  diff "$tmp/want" "$tmp/got" >/dev/null && pass "status of a queued job: golden text" ||
    { fail "status of a queued job:"; diff "$tmp/want" "$tmp/got"; }
}
run "status of its dependent" 0 status "$pb" && {
  sed -n '1,4p' "$tmp/out" >"$tmp/got"
  printf 'job %s: landscape "pair-b"\n  state        queued, waiting for job %s\n  after        job %s\n  priority     -3\n' "$pb" "$pa" "$pa" >"$tmp/want"
  diff "$tmp/want" "$tmp/got" >/dev/null && pass "status of a waiting job: golden text" ||
    { fail "status of a waiting job:"; diff "$tmp/want" "$tmp/got"; }
}
run "list --name" 0 list --name pair- && {
  [ "$(grep -c ' pair-' "$tmp/out")" = 2 ] && pass "list --name finds the two" || fail "list --name: $(cat "$tmp/out")"
}
run "list --created-before" 0 list --name pair- --created-before 2000-01-01T00:00:00Z &&
  has "none before 2000" "$tmp/out" "no jobs"
run "submit --name" 0 submit -q --name renamed "$spec"
named=$(cat "$tmp/out")
run "status of the renamed job" 0 status "$named" && has "its name" "$tmp/out" "job $named: landscape \"renamed\""
run "list --created-after" 0 list --name renamed --created-after 2000-01-01T00:00:00Z &&
  [ "$(grep -c ' renamed' "$tmp/out")" = 1 ] && pass "list --created-after" || fail "list --created-after: $(cat "$tmp/out")"
run "a misspelt flag" 4 list --nmae pair- && has "the nearest flag" "$tmp/err" "unknown option '--nmae' (did you mean \"--name\"?)"
# plain wait lines (not a terminal): where a queued job stands, once (the
# renamed job, at priority 0, is now ahead of pair-a at -3)
# (--foreground: one SIGINT, to creepctl alone.  Without it timeout also
# signals its whole process group, and under ASan that second INT could
# reach LeakSanitizer's tracer, a clone of creepctl's at its exit: creepctl
# had said "stopped waiting" and never exited, twice in the fresh-clone CI.)
for j in "$pa" "$pb"; do
  timeout --foreground --preserve-status -s INT 1.5 "$ctl" wait "$j" >"$tmp/out" 2>"$tmp/err"
  rc=$?
  [ "$rc" = 130 ] && pass "wait on queued job $j, interrupted (exit 130)" || fail "wait on job $j exited $rc"
  [ "$j" = "$pa" ] && want="job $pa: queued, position 3 in the queue" || want="job $pb: queued, waiting for job $pa"
  printf '%s\n' "$want" >"$tmp/want"
  diff "$tmp/want" "$tmp/out" >/dev/null && pass "wait line of queued job $j: golden text" ||
    { fail "wait line of queued job $j:"; diff "$tmp/want" "$tmp/out"; }
done
run "cancel the array's first" 0 cancel "$pa"
run "its dependent fails" 1 wait "$pb" && {
  has "the reason" "$tmp/out" "dependency_failed: after: job $pa, which this job runs after, was cancelled"
  has "the field" "$tmp/out" "field: after"
}
run "cancel the renamed job" 0 cancel "$named"
run "result of a queued job is an HTTP error" 6 result "$queued" &&
  has "the server's message" "$tmp/err" "creepctl: server answered 409 conflict:"
run "cancel queued" 0 cancel "$queued" && has "cancelled at once" "$tmp/out" "job $queued: cancelled"
run "wait on a cancelled job exits 3" 3 wait "$queued"
run "cancel it again is an HTTP error" 6 cancel "$queued" &&
  has "409 with the server's message" "$tmp/err" "creepctl: server answered 409 conflict:"
run "cancel running" 0 cancel "$slow" && has "cancel requested" "$tmp/out" "job $slow: "
run "submit --wait ends cancelled... wait exits 3" 3 wait "$slow"
has "the final line says cancelled" "$tmp/out" "job $slow landscape: cancelled"
run "purge the cancelled job" 0 purge "$queued" && has "purged" "$tmp/out" "job $queued: purged"
run "a purged job is gone" 6 status "$queued" &&
  has "404 for it" "$tmp/err" "creepctl: server answered 404 not_found:"

# --- HTTP errors, usage errors, an unreachable daemon ------------------------------
run "unknown job" 6 status 999999 && has "404 message" "$tmp/err" "creepctl: server answered 404 not_found:"
echo '{"kind": "landscape", "preset": "ocr-fig5", "params": {"cells": -5}}' >"$tmp/bad.json"
run "invalid params" 6 submit "$tmp/bad.json" && {
  has "422 message" "$tmp/err" "creepctl: server answered 422 validation_failed: params.cells:"
  has "the field" "$tmp/err" "creepctl: field: params.cells"
}
/usr/bin/python3 -c 'import json; print(json.dumps({"kind": "flux_fit", "params": {"S": [0.5] * 1200000}}))' >"$tmp/big.json"
run "oversized spec" 6 submit "$tmp/big.json" &&
  has "413 message" "$tmp/err" "creepctl: server answered 413 payload_too_large:"
run "usage error" 4 status
run "unreachable" 5 --server "http://127.0.0.1:$(free_port)" list

# --- reuse of an identical spec --------------------------------------------------
jq '. + {reuse: true}' "$spec" >"$tmp/reuse.json"
run "submit with reuse" 0 submit "$tmp/reuse.json" &&
  has "answered from job 1" "$tmp/out" "answered from job 1 (identical spec)"

# --- a real sweep whose only angle does not flow: the summary says why -----------
cat >"$tmp/gentle.json" <<'EOF'
{"kind": "dem_sweep", "params": {"grains": {"count": 200, "diameter_m": [0.0026, 0.0042]},
 "box": {"L_x_d": 8, "L_y_d": 4}, "contact": {"E_Pa": 5e6, "damping": "tsuji"},
 "prepare": {"settle_s": 0.12}, "timestep_s": 6e-6, "skin_m": 0.001, "theta_deg": [1],
 "run_steps": 3000, "average_last_steps": 1500, "samples": 20, "blocks": 5, "bins": 10, "seed": 3}}
EOF
run "a one-angle sweep, plain wait lines" 0 submit --wait "$tmp/gentle.json" && {
  sweep=$(sed -n 's/^submitted job \([0-9]*\) .*/\1/p' "$tmp/out")
  # a running line lists the angle once the sweep reports it (the sweep is
  # short: there may be no such line), as "theta  1.00 PERCENT%" or its state
  bad=$(grep ' | ' "$tmp/out" | grep -Ev ': running [0-9]+% eta .* \| theta  1\.00 ([0-9]+%|[a-z]+)$')
  [ -z "$bad" ] && pass "the running lines list the angle" || fail "a sweep's plain line: $bad"
  [ "$(grep -c 'succeeded' "$tmp/out")" = 1 ] && pass "the sweep's final state once" ||
    fail "the sweep's final state: $(cat "$tmp/out")"
  run "the sweep's summary" 0 result "$sweep" && {
    has "the repose angle's reason" "$tmp/out" \
      "  repose angle         not reached: none of the 1 finished angle has a surface flow layer"
    reason=$("$ctl" --json result "$sweep" | jq -r '.collapse.mu_c_err_reason')
    [ -n "$reason" ] && [ "$reason" != null ] && pass "mu_c_err has its reason" ||
      fail "mu_c_err without a reason"
  }
}

stop_creepd && pass "creepd stops cleanly on SIGTERM" || fail "creepd exit status on SIGTERM"
echo "$passes passed, $fails failed"
[ "$fails" = 0 ]
