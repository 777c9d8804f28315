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

# The fuzzing harnesses' bounded libFuzzer runs (ctest label `fuzz`, also
# `fault`: CREEPD_FUZZ_SECONDS, 30 s, each), in a clang build of its own;
# install-deps.sh --test-tools installs clang.
if command -v clang >/dev/null 2>&1; then
  CC=clang cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCREEPD_FUZZ=ON \
    -DCREEPD_BENCH=OFF -DCREEPD_TESTS=ON -DCREEPD_LAMMPS_TESTS=OFF -DCREEPD_CONTRACT_TESTS=OFF >/dev/null
  cmake --build build-fuzz -j"$jobs" --target fuzz_spec fuzz_lammps_data fuzz_packing_h5 fuzz_http \
    fuzz_packing_wire fuzz_selftest
  ctest --test-dir build-fuzz --output-on-failure -j"$jobs" -L fuzz
else
  echo "test.sh: clang is missing: the libFuzzer runs (tests/fuzz) did not run" >&2
  exit 1
fi
