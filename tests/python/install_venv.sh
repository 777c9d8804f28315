#!/usr/bin/env bash
# python.install: the README's install command works offline from Debian
# packages only: a venv with the system's site packages, pip install
# --no-deps --no-build-isolation of client/python, and `import creepd`
# from the venv (outside the source tree) finds the installed package.
set -euo pipefail
repo=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
/usr/bin/python3 -m venv --system-site-packages "$tmp/venv"
# a copy: pip builds in the source directory, which stays clean this way
cp -r "$repo/client/python" "$tmp/src"
"$tmp/venv/bin/pip" install --quiet --no-deps --no-build-isolation --no-index "$tmp/src"
cd "$tmp"
where=$("$tmp/venv/bin/python" -c 'import creepd, sys; print(creepd.__file__); print(creepd.Client.__name__)')
case "$where" in
  "$tmp/venv/"*) echo "python.install: ok ($where)" | head -1 ;;
  *) echo "FAIL: creepd imported from $where, not the venv"; exit 1 ;;
esac
