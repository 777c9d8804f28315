#!/usr/bin/env bash
# Download a succeeded job's HDF5 result.  curl writes to a temporary name
# and the file is renamed only when complete (curl checks Content-Length), so
# FILE is never a truncated download.
#   bash deploy/examples/fetch.sh ID [FILE]      (default FILE: job-ID.h5)
#   h5dump -H job-ID.h5
# The request:  curl -sS --fail -o FILE "$CREEPD_URL/v1/jobs/ID/result.h5"
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
[ $# -ge 1 ] && [ $# -le 2 ] || usage "ID [FILE]"
out=${2:-job-$1.h5}
tmp=$(mktemp "$out.part.XXXXXX")
trap 'rm -f "$tmp"' EXIT

code=$(creepd_curl -sS -o "$tmp" -w '%{http_code}' "$URL/v1/jobs/$1/result.h5") \
  || { echo "cannot reach creepd at $URL (or the download broke off)" >&2; exit 5; }
if [ "$code" -ge 400 ]; then
  http_error "$code" <"$tmp"
  exit 6
fi
chmod 0644 "$tmp"
mv -f "$tmp" "$out"
trap - EXIT
echo "wrote $out ($(stat -c %s "$out") bytes)"
