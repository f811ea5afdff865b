#!/usr/bin/env bash
# Installs the Debian packages (if missing), configures and builds into
# ${RHEO_BUILD_DIR:-build}. Used by demo.sh, test.sh and .ci/run.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/deploy/install-deps.sh" "$@"
build=${RHEO_BUILD_DIR:-$root/build}
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -- -j"$(nproc)"
