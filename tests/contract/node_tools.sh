# Sourced by the contract tests: finds the npm-installed tools (Redocly CLI,
# Prism) in $CREEPD_NODE_BIN (set by ctest from the CMake cache variable of
# that name), else tests/node/node_modules.  A missing tool fails the test:
# configure already refused a build whose contract tests could not run.
node_bin=${CREEPD_NODE_BIN:-$root/tests/node/node_modules/.bin}
require_tool() {
  [ -x "$node_bin/$1" ] && return 0
  echo "FAIL: $node_bin/$1 is missing; run: bash scripts/install-deps.sh --test-tools"
  exit 1
}
# No phoning home: CI reaches no network but the package registries.
export REDOCLY_TELEMETRY=off REDOCLY_SUPPRESS_UPDATE_NOTICE=true NO_UPDATE_NOTIFIER=1
