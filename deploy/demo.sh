#!/usr/bin/env bash
# Sets up, builds and runs one small job (deploy/demo/job.json: N = 256,
# phi = 0.80, rate 1e-3, strain budget 25), then prints its result as a table.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/deploy/build.sh" >/dev/null
"${RHEO_BUILD_DIR:-$root/build}/worker/rheosweep-worker" run "$root/deploy/demo/job.json" --format table
