#!/usr/bin/env bash
# One-thread engine speed of several bench_engine binaries (an older and a
# newer build, say) compared on a loaded, shared machine: all binaries run at
# the same time, ROUNDS times, so each sees the same competition for the
# cores and caches; prints each run's particle-steps per CPU-second of the
# process (and wall) and, per round, the ratio to the first binary.
# docs/performance.md quotes the median of the per-round ratios.
#
#   worker/bench/concurrent_ab.sh N ROUNDS BENCH_A BENCH_B [BENCH_C ...]
#
# Settings as the speed table (phi 0.80, rate 1e-4, dt 0.05, the full model,
# auto skin); RHEO_SIMD (default avx512 where the CPU has it), REPEATS,
# STEPS, WARMUP override. PIN=CORE runs the binaries one after another,
# each pinned to that core (taskset), instead of at the same time: on a VM
# whose vCPUs run at different speeds, concurrent runs compare the vCPUs
# as much as the binaries (docs/performance.md), so quote pinned rounds.
# THREADS=T (default 1) times T engine threads; with T > 1 the binaries
# always run one after another (each needs the cores to itself; PIN, if
# set, is then a CPU list such as 0,1) and the ratio is of wall
# particle-steps/s, the measure of a threaded run.
set -euo pipefail
[ $# -ge 4 ] || { sed -n 2,16p "$0" >&2; exit 2; }
n="$1"; rounds="$2"; shift 2
simd="${RHEO_SIMD:-auto}"
threads="${THREADS:-1}"
ratio_of=cpu; [ "$threads" -eq 1 ] || ratio_of=wall
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
echo "# $(date -u +%FT%TZ) $(uname -n), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg); N $n, RHEO_SIMD=$simd, $threads threads"
printf "%5s %-40s %12s %12s %10s\n" round binary "wall ps/s" "cpu ps/s" "$ratio_of vs 1st"
for r in $(seq "$rounds"); do
  pids=()
  k=0
  for b in "$@"; do
    cmd=(env RHEO_SIMD="$simd" "$b" --n "$n" --repeats "${REPEATS:-5}" --steps "${STEPS:-2000}"
         --warmup "${WARMUP:-2000}" --threads "$threads")
    if [ -n "${PIN:-}" ]; then
      taskset -c "$PIN" "${cmd[@]}" > "$tmp/$r.$k" 2>&1
    elif [ "$threads" -gt 1 ]; then
      "${cmd[@]}" > "$tmp/$r.$k" 2>&1
    else
      "${cmd[@]}" > "$tmp/$r.$k" 2>&1 &
      pids+=($!)
    fi
    k=$((k + 1))
  done
  [ ${#pids[@]} -eq 0 ] || wait "${pids[@]}"
  k=0; first=""
  for b in "$@"; do
    read -r wall cpu < <(awk '$3 == "off" { print $4, $6 }' "$tmp/$r.$k")
    measure="$cpu"; [ "$ratio_of" = cpu ] || measure="$wall"
    [ -n "$first" ] || first="$measure"
    printf "%5s %-40s %12s %12s %10.3f\n" "$r" "$b" "$wall" "$cpu" "$(awk -v a="$measure" -v b="$first" 'BEGIN { print a / b }')"
    k=$((k + 1))
  done
done
