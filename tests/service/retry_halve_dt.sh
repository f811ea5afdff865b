#!/usr/bin/env bash
# Retry on `unstable` with dt halved, end to end with real
# processes: `rheosweep run` with one real worker.
#  1. A job whose dt is far beyond the stability limit (dt = 1.0 blows up
#     within a strain of ~0.1 at phi 0.80, N = 100:
#     tests/stability/test_extremes.cpp) but whose half (0.5) is stable (dt
#     0.4 runs 100 strain units there). With numerics.retry_halve_dt the
#     scheduler retries once with dt = 0.5 from the last good state (here the
#     prepared packing, strain 0), and the job must end in a steady state
#     whose stored result says it was retried. Without the flag the same job
#     fails as unstable, with no retry.
#  2. A job that blows up late: dt = 0.8 with the overlap limit raised to 1.0
#     runs to strain 16 before the energy audit stops it (docs/accuracy.md),
#     so the runner has kept a good state well inside the run (at 1000 steps,
#     strain 8). The retry must start from that checkpoint: the event log and
#     notes.retry name its strain, the lease hands it over, and the result's
#     step count is that of 8 strain units at dt 0.8 plus the rest at 0.4,
#     not of a fresh run at 0.4.
set -euo pipefail
build=$(cd "$2" && pwd)
rs="$build/scheduler/rheosweep"
worker="$build/worker/rheosweep-worker"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
common=(--phi 0.80 --rate 1e-2 --set n=100 --set numerics.dt=1.0 --set run.strain_max=3 --set run.strain_transient_min=1
        --workers 1 --worker-binary "$worker")

cd "$tmp"
timeout 120 "$rs" run --db retry.db --sweep retry "${common[@]}" --set numerics.retry_halve_dt=true >run.log 2>&1 ||
  fail "rheosweep run (retry) exited non-zero: $(tail -3 run.log)"
row=$(sqlite3 retry.db "select r.status || '|' || j.state from results r join jobs j on j.id = r.job_id")
[[ "$row" == "budget_exhausted|done" || "$row" == "converged|done" ]] ||
  fail "with retry_halve_dt the job should end in a steady state, got '$row': $(sqlite3 retry.db 'select reason from jobs' 2>/dev/null; tail -3 run.log)"
json=$(sqlite3 retry.db "select json from results")
python3 - "$json" <<'PY' || fail "stored result does not record the halved dt"
import json, sys
r = json.loads(sys.argv[1])
assert r["job"]["numerics"]["dt"] == 0.5, r["job"]["numerics"]
assert "retried once with dt halved from the" in r.get("notes", {}).get("retry", ""), r.get("notes")
PY

timeout 120 "$rs" run --db plain.db --sweep plain "${common[@]}" >plain.log 2>&1 || true
row=$(sqlite3 plain.db "select r.status || '|' || j.state from results r join jobs j on j.id = r.job_id")
[[ "$row" == "unstable|failed" ]] || fail "without the flag the job should fail as unstable, got '$row'"
retries=$(sqlite3 plain.db "select count(*) from events where kind like 'retry%'" 2>/dev/null || echo 0)
[[ "$retries" == "0" ]] || fail "retried without numerics.retry_halve_dt"

# 2. From a checkpoint inside the run.
timeout 120 "$rs" run --db late.db --sweep late --phi 0.80 --rate 1e-2 --set n=100 --set numerics.dt=0.8 \
  --set numerics.max_overlap=1.0 --set run.strain_max=30 --set run.strain_transient_min=1 \
  --set numerics.retry_halve_dt=true --workers 1 --worker-binary "$worker" >late.log 2>&1 ||
  fail "rheosweep run (late blow-up) exited non-zero: $(tail -3 late.log)"
row=$(sqlite3 late.db "select r.status || '|' || j.state from results r join jobs j on j.id = r.job_id")
[[ "$row" == "budget_exhausted|done" || "$row" == "converged|done" ]] ||
  fail "the late blow-up retried should end in a steady state, got '$row': $(tail -3 late.log)"
json=$(sqlite3 late.db "select json from results")
events=$(sqlite3 late.db "select kind || '|' || text from events order by rowid")
python3 - "$json" "$events" <<'PY' || fail "the retry did not start from the checkpoint: $events"
import json, re, sys
r = json.loads(sys.argv[1])
events = sys.argv[2].splitlines()
notes = r.get("notes", {})
m = re.search(r"retried once with dt halved from the checkpoint at strain ([0-9.e+-]+)$", notes.get("retry", ""))
assert m, notes
x = float(m.group(1))
assert x > 0.0, notes  # a good state inside the run, not the preparation
assert r["job"]["numerics"]["dt"] == 0.4, r["job"]["numerics"]
assert r["strain"] > x and abs(r["strain"] - 30.0) < 1e-6, r["strain"]
def strains(pattern):
    return [float(m.group(1)) for e in events for m in [re.match(pattern, e)] if m]
close = lambda a, b: abs(a - b) <= 1e-9 * max(1.0, abs(b))
# The retry's lease carried the checkpoint at that strain, the one attempt 1 stored.
assert any(close(s, x) for s in strains(r"checkpoint\|attempt 1 at strain ([0-9.e+-]+),")), events
assert any(close(s, x) for s in strains(r"lease\|attempt 2 .*from checkpoint at strain ([0-9.e+-]+)$")), events
# The runner continued it: its own note, and the steps of strain x at dt 0.8
# (8e-3 per step) plus the rest at dt 0.4 (4e-3 per step).
m = re.match(r"continued at dt 0.4 from strain done ([0-9.e+-]+) ", notes.get("dt_change", ""))
assert m and abs(float(m.group(1)) - x) < 1e-5 * x, notes
assert r["steps"] == round(x / 8e-3) + round((30.0 - x) / 4e-3), (r["steps"], x)
# The steady state is sought only after the change of dt.
assert r["steady_state_strain"] > x, r["steady_state_strain"]
PY
echo "ok"
