#!/bin/sh
# lease_next at 10^5 queued jobs with warm start on (docs/store.md, "Scale"):
# two builds of bench_lease_warm side by side, alternating, ROUNDS rounds each,
# so a loaded machine weighs on both alike. Compare the CPU medians.
#
#   scheduler/bench/compare_lease_warm.sh BEFORE_BIN AFTER_BIN [ROUNDS] [bench options]
set -eu
before=$1
after=$2
rounds=${3:-2}
shift 2
[ $# -gt 0 ] && shift
opts=${*:---phis 1000 --rates 100 --leases 5}
uptime
r=1
while [ "$r" -le "$rounds" ]; do
  for b in "$before" "$after"; do
    echo "== $b, round $r"
    # shellcheck disable=SC2086
    "$b" $opts
  done
  r=$((r + 1))
done
uptime
