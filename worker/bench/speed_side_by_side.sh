#!/usr/bin/env bash
# The engine's speed table of docs/performance.md, everything side by side in
# one script so that the ratios are taken under the same machine load:
#   - bench_engine of this build, every kernel path (RHEO_SIMD), 1 and 2 threads,
#   - optionally an older bench_engine (OLD_BENCH=path) at the same thread
#     counts, run after this build's paths for each N,
#   - LAMMPS (lmp, deploy/install-deps.sh --bench) at skins 0.05, 0.1, 0.2 on
#     the same packing (worker/bench/lammps/in.shear),
# then prints particle-steps per second and the ratios.
#
#   worker/bench/speed_side_by_side.sh [BUILD_DIR] [SIZES]
#   OLD_BENCH=/path/to/old/bench_engine worker/bench/speed_side_by_side.sh build "2500 10000 40000"
#
# Model and settings as docs/performance.md: phi 0.80, rate 1e-4, dt 0.05, the
# full model, auto skin. REPEATS, STEPS, WARMUP, THREADS, PATHS override;
# LAMMPS=0 leaves LAMMPS out. BRACKET=1 times the last path that ran again
# after LAMMPS (row engine-PATH-after): on a machine whose core speed
# drifts, compare the two rows before taking a ratio (docs/performance.md
# counts a run where they agree within 5 %, and quotes their mean).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="${1:-build}"
sizes="${2:-2500 10000}"
repeats="${REPEATS:-5}"
steps="${STEPS:-2000}"
warmup="${WARMUP:-20000}"
threads="${THREADS:-1 2}"
paths="${PATHS:-baseline avx2 avx512}"
bench="$build/worker/bench_engine"
[ -x "$bench" ] || { echo "no $bench (cmake --build $build --target bench_engine)" >&2; exit 2; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

echo "# $(date -u +%FT%TZ) $(uname -n), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "# sizes: $sizes; repeats $repeats x $steps steps after $warmup"
rows="$tmp/rows"
: > "$rows"
for n in $sizes; do
  ran=""
  for p in $paths; do
    # A path the CPU lacks is refused by the engine with a one-line message.
    if ! RHEO_SIMD=$p "$bench" --n "$n" --repeats "$repeats" --steps "$steps" --warmup "$warmup" \
        --threads $threads --write-lammps-data "$tmp/packing" > "$tmp/out" 2>&1; then
      echo "# $p: $(tail -1 "$tmp/out")"
      continue
    fi
    awk -v p="$p" '$3 == "off" { print $1, "engine-" p, $2, $4, $6 }' "$tmp/out" >> "$rows"
    grep '^#' "$tmp/out" | sed "s/^/# $p: /"
    ran=$p
  done
  if [ -n "${OLD_BENCH:-}" ]; then
    # Its widest path (or RHEO_SIMD's), at every thread count of this run.
    "$OLD_BENCH" --n "$n" --repeats "$repeats" --steps "$steps" --warmup "$warmup" --threads $threads \
        > "$tmp/old" 2>&1
    awk '$3 == "off" { print $1, "engine-old", $2, $4, $6 }' "$tmp/old" >> "$rows"
  fi
  if [ "${LAMMPS:-1}" != 0 ] && command -v lmp > /dev/null && [ -f "$tmp/packing$n.data" ]; then
    for s in 0.05 0.1 0.2; do
      lmp -in "$here/lammps/in.shear" -var data "$tmp/packing$n.data" -var steps 6000 -var warm 2000 \
          -var skin $s -log none > "$tmp/lmp" 2>&1 || { echo "# lammps skin $s failed"; continue; }
      # "Loop time of T on 1 procs for 6000 steps with N atoms"
      awk -v n="$n" -v s="$s" '/^Loop time/ { printf "%s lammps-skin%s 1 %.4e -\n", n, s, n * $9 / $4 }' "$tmp/lmp" \
        | tail -1 >> "$rows"
    done
  fi
  if [ "${BRACKET:-0}" = 1 ] && [ -n "$ran" ]; then
    if RHEO_SIMD=$ran "$bench" --n "$n" --repeats "$repeats" --steps "$steps" --warmup "$warmup" \
        --threads $threads > "$tmp/out" 2>&1; then
      awk -v p="$ran" '$3 == "off" { print $1, "engine-" p "-after", $2, $4, $6 }' "$tmp/out" >> "$rows"
    else
      echo "# $ran after LAMMPS: $(tail -1 "$tmp/out")"
    fi
  fi
done

echo
# ps/s: wall-clock particle-steps per second (the figure to quote on an idle
# machine); cpu: per CPU-second of the process (all threads), the steadier
# figure on a shared one; vs old, cpu vs old: wall and cpu figures against
# the older engine at the same thread count.
printf "%8s %-20s %7s %12s %12s %14s %12s %10s %10s\n" N code threads "ps/s" "cpu ps/s" "vs LAMMPS best" "vs 1 thread" "vs old" "cpu vs old"
awk '
  { n=$1; code=$2; t=$3; rate[n, code, t]=$4; cpu[n, code, t]=$5; N[NR]=n; C[NR]=code; T[NR]=t
    if (code ~ /^lammps/ && $4 > best[n]) best[n] = $4 }
  END {
    for (i = 1; i <= NR; ++i) {
      n = N[i]; c = C[i]; t = T[i]; r = rate[n, c, t]
      vl = best[n] > 0 ? sprintf("%.2f", r / best[n]) : "-"
      v1 = ((n, c, 1) in rate) ? sprintf("%.2f", r / rate[n, c, 1]) : "-"
      old = ((n, "engine-old", t) in rate)
      vw = old ? sprintf("%.2f", r / rate[n, "engine-old", t]) : "-"
      vo = (old && cpu[n, c, t] != "-") ? sprintf("%.2f", cpu[n, c, t] / cpu[n, "engine-old", t]) : "-"
      printf "%8s %-20s %7s %12.3e %12s %14s %12s %10s %10s\n", n, c, t, r, cpu[n, c, t], vl, v1, vw, vo
    }
  }' "$rows"
