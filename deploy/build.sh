#!/usr/bin/env bash
# Installs the Debian packages (if missing), configures and builds into
# ${RHEO_BUILD_DIR:-build}. Used by demo.sh, test.sh and .ci/run.
# Progress goes to stderr: one "build:" line per phase, then ninja's own
# "[k/N] ..." line per compile and link step (one line rewritten in place on
# a terminal), so a first build never looks hung.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${RHEO_BUILD_DIR:-$root/build}
say() { echo "build: $*" >&2; }
say "1/3 Debian packages (deploy/install-deps.sh; nothing to do when all are there)"
"$root/deploy/install-deps.sh" "$@"
say "2/3 configuring $build (CMake, Ninja, Release)"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
say "3/3 compiling with $(nproc) jobs (a first build is about 4 min on 2 cores; a rebuild, seconds)"
start=$SECONDS
cmake --build "$build" -- -j"$(nproc)" >&2
say "done in $((SECONDS - start)) s: $build/scheduler/rheosweep, $build/worker/rheosweep-worker"
