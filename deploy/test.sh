#!/usr/bin/env bash
# Sets up, builds and runs the test suite. Labels (tests/CMakeLists.txt):
# unit, validation, service, stability, slurm. Default: all of them; pass a
# ctest label regex to narrow, e.g. deploy/test.sh 'unit|service'.
# The build shows its progress (deploy/build.sh); ctest prints a line per test.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
labels=${1:-}
say() { echo "test: $*" >&2; }
"$root/deploy/build.sh" --slurm
cd "${RHEO_BUILD_DIR:-$root/build}"
say "running ctest -j2 ${labels:+-L '$labels' }(the whole suite is a few minutes on 2 cores)"
if [[ -n "$labels" ]]; then
  ctest --output-on-failure -j2 -L "$labels"
else
  ctest --output-on-failure -j2
fi
