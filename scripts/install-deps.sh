#!/usr/bin/env bash
# Installs, from Debian 12 packages (and npm for test-only contract tools),
# everything creepd needs to build, run and be tested.  Idempotent: packages
# already present are skipped, so a second run costs a few seconds.
set -euo pipefail

PKGS=(build-essential cmake pkg-config git curl ca-certificates
      libmicrohttpd-dev libjansson-dev libsqlite3-dev sqlite3 libhdf5-dev hdf5-tools
      libcurl4-openssl-dev jq openssl
      python3 python3-jsonschema python3-h5py python3-numpy python3-yaml
      lammps openmpi-bin wrk
      libjs-chart.js)  # the web page's plots (/usr/share/javascript/chart.js), served by creepd
# The Python client (client/python) and its tests: requests, h5py, numpy,
# xarray and matplotlib at run time; h5netcdf (xarray's reader of the result
# files) and pytest are test-only, added with --test-tools.
PKGS+=(python3-requests python3-xarray python3-matplotlib)
# GnuTLS: creepd's gate terminates TLS itself (server/http_tls.c).
PKGS+=(libgnutls28-dev)
# python3-venv, -pip and -setuptools install the client (its test does).
PKGS+=(python3-venv python3-pip python3-setuptools)
[ "${1:-}" = "--test-tools" ] && PKGS+=(python3-h5netcdf python3-pytest)
# Node.js and npm are test-only (contract tools); a machine may already have
# them from another source, so Debian's are added only when npm is missing.
command -v npm >/dev/null 2>&1 || PKGS+=(nodejs npm)

# clang, for its libFuzzer: the fuzzing harnesses (tests/fuzz), test-only.
if [ "${1:-}" = "--test-tools" ]; then
  PKGS+=(clang)
fi

missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Test-only tools from the npm registry (OpenAPI lint and contract proxy).
if [ "${1:-}" = "--test-tools" ]; then
  here=$(cd "$(dirname "$0")/.." && pwd)
  if [ ! -x "$here/tests/node/node_modules/.bin/redocly" ] || [ ! -x "$here/tests/node/node_modules/.bin/prism" ] ||
     [ ! -x "$here/tests/node/node_modules/.bin/playwright" ] ||
     [ ! -f "$here/tests/node/node_modules/puppeteer-core/package.json" ]; then
    # Playwright drives Debian's chromium and Puppeteer Debian's firefox-esr
    # (below): neither downloads a browser.
    (cd "$here/tests/node" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 PUPPETEER_SKIP_DOWNLOAD=1 \
       npm ci --no-audit --no-fund --loglevel=error)
  fi
  # The browser test's browser (tests/web).
  if ! dpkg-query -W -f='${Status}' chromium 2>/dev/null | grep -q 'install ok installed'; then
    echo "install-deps: installing chromium (browser test)"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends chromium
  fi
  # The same journey in Firefox (tests/web/firefox.js): Debian's ESR.
  if ! dpkg-query -W -f='${Status}' firefox-esr 2>/dev/null | grep -q 'install ok installed'; then
    echo "install-deps: installing firefox-esr (browser test)"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends firefox-esr
  fi
fi
