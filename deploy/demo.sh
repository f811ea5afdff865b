#!/usr/bin/env bash
# Sets up, builds and runs one small job (deploy/demo/job.json: N = 256,
# phi = 0.80, rate 1e-3, strain budget 25), then prints its result as a table.
# What it does and how long each part takes is said on stderr as it goes;
# the result table is the only thing on stdout.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
say() { echo "demo: $*" >&2; }
say "builds rheosweep (first time about 4 min on 2 cores), then shears one packing of"
say "256 frictional disks at phi 0.80, rate 1e-3 to steady state (about 3 s on an idle core) and prints its result"
"$root/deploy/build.sh"
say "running deploy/demo/job.json (about 3 s on an idle core, longer on a busy machine; progress below on a terminal)"
start=$SECONDS
"${RHEO_BUILD_DIR:-$root/build}/worker/rheosweep-worker" run "$root/deploy/demo/job.json" --format table
say "job done in $((SECONDS - start)) s; a sweep on one machine: see README.md, \"A sweep on one machine\""
