# lib.sh: what every curl example in deploy/examples shares; each script
# sources it (it is not run on its own):
#     source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
#
#   URL                the daemon: $CREEPD_URL, else http://127.0.0.1:8080
#   CREEPD_TOKEN       the bearer token every request carries (the admin's is
#                      DATA_DIR/admin.token; `creepd user add NAME` makes more)
#   creepd_curl ARGS   curl with the token's Authorization header, passed as
#                      a file (-H @FILE) so that it never shows in ps
#   usage ARGS         prints "usage: SCRIPT ARGS" to stderr and exits 4
#   api CURL-ARGS...   one request with curl -sS: prints the body of a 2xx
#                      answer; exits 5 when creepd cannot be reached and 6
#                      on an HTTP error, after printing its error envelope
#   http_error STATUS  prints the error envelope {"error": {"code",
#                      "message", "field"?}} read on stdin as
#                      "creepd answered STATUS CODE: MESSAGE" (and
#                      "field: FIELD"), or just the status when the body
#                      is not JSON; for requests that do not go through api
#
# Exit statuses, as creepctl's: 0 success, 1 the job failed, 3 it was
# cancelled, 4 usage, 5 daemon unreachable, 6 HTTP error.
# shellcheck shell=bash

URL=${CREEPD_URL:-http://127.0.0.1:8080}

usage() {
  echo "usage: $0 $*" >&2
  exit 4
}

http_error() {
  jq -r --arg s "$1" '"creepd answered \($s) \(.error.code): \(.error.message)" + (if .error.field then "\nfield: \(.error.field)" else "" end)' >&2 \
    || echo "creepd answered $1" >&2
}

creepd_curl() {
  if [ -n "${CREEPD_TOKEN:-}" ]; then
    curl -H @<(printf 'Authorization: Bearer %s\n' "$CREEPD_TOKEN") "$@"
  else
    curl "$@"
  fi
}

api() {
  local out code
  # the status goes on a last line of its own, after the body
  out=$(creepd_curl -sS -w '\n%{http_code}' "$@") || { echo "cannot reach creepd at $URL" >&2; exit 5; }
  code=${out##*$'\n'}
  out=${out%$'\n'*}
  if [ "$code" -ge 400 ]; then
    http_error "$code" <<<"$out"
    exit 6
  fi
  printf '%s\n' "$out"
}
