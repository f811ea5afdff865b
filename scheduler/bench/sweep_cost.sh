#!/usr/bin/env bash
# Makespan and ETA of one mixed sweep (docs/performance.md "Cost model"):
# the same grid run by `rheosweep run` in today's rate order and in the lpt
# order, alternately (REPEATS times each, default 1), each in a fresh store,
# side by side in this one script. Prints, per run, the plan's prediction
# (prior only), the wall time (the makespan) and the ETA the run showed at
# 25 % and 50 % of its wall time against the time that really remained.
#
#   scheduler/bench/sweep_cost.sh BUILD_DIR OUT_DIR --phi 0.78,0.80 --rate 1e-5:1e-2:4log \
#       --set n=16 --workers 2
# (the flags after OUT_DIR go to both `plan` and `run`; --workers K too).
set -euo pipefail
build=$1 out=$2
shift 2
rs="$build/scheduler/rheosweep"
mkdir -p "$out"
printf "%-5s %-4s %10s %10s %10s   %s\n" order rep "plan s" "wall s" "wall/plan" "ETA at 25 % / 50 % of the wall time: shown, really left, ratio"
for rep in $(seq 1 "${REPEATS:-1}"); do
  for order in rate lpt; do
    db="$out/$order-$rep.db"
    rm -f "$db" "$db-wal" "$db-shm"
    plan=$("$rs" plan --sweep mixed "$@" --order "$order" --format json |
      python3 -c 'import json,sys; p=json.load(sys.stdin); print("%.1f" % p["makespan_s"][sys.argv[1]])' "$order")
    t0=$(date +%s.%N)
    "$rs" run --db "$db" --sweep mixed --order "$order" "$@" >"$out/$order-$rep.log" 2>&1
    t1=$(date +%s.%N)
    python3 - "$out/$order-$rep.log" "$t0" "$t1" "$order" "$rep" "$plan" <<'PY'
import re, sys
log, t0, t1, order, rep, plan = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4], sys.argv[5], float(sys.argv[6])
pts = []  # (time since the progress view started, ETA shown)
end = None
for line in open(log):
    m = re.match(r"\[([0-9.]+) s\] (.*)", line)
    if not m:
        continue
    t = float(m.group(1))
    end = t
    e = re.search(r"ETA ([0-9.]+) s", m.group(2).split(";")[0])
    pts.append((t, float(e.group(1)) if e else None))
wall = end
cols = []
for frac in (0.25, 0.5):
    at = [p for p in pts if p[0] <= frac * wall and p[1] is not None]
    if not at:
        cols.append("%d %%: no ETA yet" % (100 * frac))
        continue
    t, eta = at[-1]
    left = wall - t
    cols.append("%d %%: %.0f s, %.0f s, %.2f" % (100 * frac, eta, left, eta / left))
print("%-5s %-4s %10.1f %10.1f %10.2f   %s" % (order, rep, plan, wall, wall / plan, "; ".join(cols)))
PY
  done
done
