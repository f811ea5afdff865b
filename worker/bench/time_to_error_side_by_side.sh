#!/usr/bin/env bash
# Time to an error target against LAMMPS (docs/accuracy.md, "Steps to 2 %"):
# on one core, ROUNDS times, the whole job (rheosweep-worker run JOB
# --threads 1: preparation, sampling and checkpoints included), then LAMMPS
# (worker/bench/lammps/in.shear) at skins 0.05, 0.1 and 0.2 on a packing of
# the same N written by bench_engine. Prints each job's dt, strain, steps,
# wall time and sigma, and LAMMPS's timed particle-steps per second; the
# ratio is LAMMPS's time for the job's strain at dt 0.05 over the job's wall
# time (the docs do that arithmetic).
#
#   worker/bench/time_to_error_side_by_side.sh BUILD_DIR JOB.json N CORE ROUNDS
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="$1" job="$2" n="$3" core="$4" rounds="$5"
command -v lmp > /dev/null || { echo "no lmp (deploy/install-deps.sh --bench)" >&2; exit 2; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$build/worker/bench_engine" --n "$n" --repeats 1 --steps 10 --warmup 10 --write-lammps-data "$tmp/packing" > /dev/null
echo "# $(date -u +%FT%TZ) core $core, job $(tr -d '\n' < "$job")"
for r in $(seq 1 "$rounds"); do
  taskset -c "$core" "$build/worker/rheosweep-worker" run "$job" --out "$tmp/result.json" --threads 1 > /dev/null 2>&1
  python3 - "$tmp/result.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
s = r["observables"]["sigma"]
print("job: dt %.4f strain %.3f steps %d wall %.2f s sigma %.7f +- %.7f (%.2f %%)" % (
    r["job"]["numerics"]["dt"], r["strain"], r["steps"], r["wall_s"], s["mean"], s["stderr"],
    100 * s["stderr"] / s["mean"]))
PY
  for s in 0.05 0.1 0.2; do
    # Two "Loop time" lines: the warm-up, then the timed 6000 steps.
    taskset -c "$core" lmp -in "$here/lammps/in.shear" -var data "$tmp/packing$n.data" -var steps 6000 \
        -var warm 2000 -var skin $s -log none 2>&1 |
      awk -v s=$s -v n="$n" '/^Loop time/ { last = n * $9 / $4 } END { printf "lammps skin %s: %.4e particle-steps/s\n", s, last }'
  done
done
