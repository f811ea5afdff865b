#!/usr/bin/env bash
# Runs the reduced reproduction of Maiti, Zippelius & Heussinger (docs/paper.md):
# submits the grid files of this folder into one warm-started sweep "paper"
# and runs it on this machine. Resumable: run it again after an interrupt
# (Ctrl-C, a killed shell, a new session) and it carries on where the store
# left off; jobs already in the store are not added again.
#   examples/paper/run.sh [DB] [--grids 1_high_rates,7_frictionless] [SUBMIT FLAGS...]
# DB defaults to paper.db in the current directory. --grids picks grid files
# by name (default: all of them, 1_... to 7_...); further flags go to every
# `rheosweep submit` and override the files' values, e.g. a slice:
#   examples/paper/run.sh slice.db --grids 1_high_rates --phi 0.80 --rate 1e-2,3e-3
# Environment: RHEO_BIN (folder with rheosweep and rheosweep-worker; default
# the build: RHEO_BUILD_DIR, default build/), RHEO_WORKERS (default 0: one
# per core).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
db=paper.db
if [[ $# -gt 0 && "$1" != --* ]]; then db=$1; shift; fi
grids=()
if [[ "${1:-}" == "--grids" ]]; then
  IFS=, read -r -a names <<< "${2:?--grids needs a comma list of grid names}"
  for n in "${names[@]}"; do
    [[ -f "$here/${n%.json}.json" ]] || { echo "run.sh: --grids: no grid $here/${n%.json}.json" >&2; exit 2; }
    grids+=("$here/${n%.json}.json")
  done
  shift 2
else
  grids=("$here"/[0-9]_*.json)
fi
if [[ -n "${RHEO_BIN:-}" ]]; then
  rheosweep=$RHEO_BIN/rheosweep; worker=$RHEO_BIN/rheosweep-worker
else
  build=${RHEO_BUILD_DIR:-$root/build}
  rheosweep=$build/scheduler/rheosweep; worker=$build/worker/rheosweep-worker
fi
for grid in "${grids[@]}"; do
  "$rheosweep" submit --db "$db" --grid "$grid" --warm-start --variant "$@"
done
exec "$rheosweep" run --db "$db" --sweep paper --warm-start --workers "${RHEO_WORKERS:-0}" \
  --worker-binary "$worker"
