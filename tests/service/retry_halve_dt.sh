#!/usr/bin/env bash
# Retry on `unstable` with dt halved (issue 6), end to end with real
# processes: `rheosweep run` with one real worker and a job whose dt is beyond
# the stability limit (dt = 1.0 blows up within a strain of ~0.1 at phi 0.80,
# N = 100: tests/stability/test_extremes.cpp) but whose half (0.5) is stable
# (dt 0.4 runs 100 strain units there). With numerics.retry_halve_dt the
# scheduler retries once from the last checkpoint with dt = 0.5, and the job
# must end in a steady state whose stored result says it was retried. Without
# the flag the same job fails as unstable, with no retry.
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
assert "dt halved" in r.get("notes", {}).get("retry", ""), r.get("notes")
PY

timeout 120 "$rs" run --db plain.db --sweep plain "${common[@]}" >plain.log 2>&1 || true
row=$(sqlite3 plain.db "select r.status || '|' || j.state from results r join jobs j on j.id = r.job_id")
[[ "$row" == "unstable|failed" ]] || fail "without the flag the job should fail as unstable, got '$row'"
retries=$(sqlite3 plain.db "select count(*) from events where kind like 'retry%'" 2>/dev/null || echo 0)
[[ "$retries" == "0" ]] || fail "retried without numerics.retry_halve_dt"
echo "ok"
