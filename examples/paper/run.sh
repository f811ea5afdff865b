#!/usr/bin/env bash
# Runs the reduced reproduction of Maiti, Zippelius & Heussinger (docs/paper.md):
# submits every grid file of this folder into one warm-started sweep "paper"
# and runs it on this machine. Resumable: run it again after an interrupt
# (Ctrl-C, a killed shell, a new session) and it carries on where the store
# left off; jobs already in the store are not added again.
#   examples/paper/run.sh [DB]          default DB: paper.db in the current directory
# Environment: RHEO_BIN (folder with rheosweep and rheosweep-worker, default
# build/scheduler and build/worker), RHEO_WORKERS (default: one per core).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
db=${1:-paper.db}
if [[ -n "${RHEO_BIN:-}" ]]; then
  rheosweep=$RHEO_BIN/rheosweep; worker=$RHEO_BIN/rheosweep-worker
else
  rheosweep=$root/build/scheduler/rheosweep; worker=$root/build/worker/rheosweep-worker
fi
for grid in "$here"/[0-9]_*.json; do
  "$rheosweep" submit --db "$db" --grid "$grid" --warm-start
done
exec "$rheosweep" run --db "$db" --sweep paper --warm-start --workers "${RHEO_WORKERS:-0}" --worker-binary "$worker"
