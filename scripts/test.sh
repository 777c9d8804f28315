#!/usr/bin/env bash
# Builds creepd twice (release and ASan+UBSan) and runs the whole ctest suite
# in both.  This is the README's test command and what .ci/run calls.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
bash scripts/install-deps.sh --test-tools

jobs=$(nproc)
# The test options are named: a cache left by quickstart.sh (CREEPD_TESTS=OFF)
# must not shrink the suite.
all_tests=(-DCREEPD_TESTS=ON -DCREEPD_LAMMPS_TESTS=ON -DCREEPD_CONTRACT_TESTS=ON -DCREEPD_BROWSER_TESTS=ON)
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo "${all_tests[@]}" >/dev/null
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs" --timeout 900

cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DCREEPD_SANITIZE=ON -DCREEPD_BENCH=OFF "${all_tests[@]}" >/dev/null
cmake --build build-asan -j"$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j"$jobs" --timeout 1800 -L sanitize
