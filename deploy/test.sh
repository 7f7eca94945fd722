#!/usr/bin/env bash
# The test command of a fresh Debian 12 machine: install dependencies, build, run the test suite.
#   deploy/test.sh          unit, conformance and integration tests
#   deploy/test.sh --e2e    also the end-to-end tests (network namespaces, containers; needs root)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
e2e=0
for arg in "$@"; do
  case "$arg" in
    --e2e) e2e=1 ;;
    -h|--help) sed -n '2,4{s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
    *) echo "test.sh: unknown argument '$arg' (try --help)" >&2; exit 2 ;;
  esac
done

"$root/deploy/install-deps.sh"
"$root/deploy/build.sh"
build=${DATRI_BUILD_DIR:-$root/build}
export OPENBLAS_NUM_THREADS=1
if (( e2e )); then
  ctest --test-dir "$build" --output-on-failure --timeout 900
else
  ctest --test-dir "$build" --output-on-failure --timeout 600 -LE e2e
fi
