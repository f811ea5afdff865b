#!/usr/bin/env bash
# The paper's recipe (docs/paper.md) cannot rot: its smallest slice, one phi
# and the two fastest rates of examples/paper/1_high_rates.json (N = 2500,
# the recipe's own budgets and observable groups), through the recipe's own
# run.sh, then the report from the result files it writes (as committed in
# docs/paper/data/) and the claims script on them.
#   tests/service/paper_recipe_slice.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=${1:?source dir}; build=${2:?build dir}
base=$(mktemp -d /tmp/rheo-paper.XXXXXX)
trap 'rm -rf "$base"' EXIT
fail() { echo "FAIL: $*" >&2; tail -n 20 "$base/run.log" >&2 2>/dev/null || true; exit 1; }
cd "$base"
RHEO_BUILD_DIR=$build RHEO_WORKERS=2 timeout 300 "$src/examples/paper/run.sh" slice.db \
  --grids 1_high_rates --phi 0.80 --rate 1e-2,3e-3 >run.log 2>&1 || fail "run.sh exited $?"
"$build/scheduler/rheosweep" results --db slice.db --sweep paper --format json >results.json ||
  fail "results"
python3 - results.json <<'PY' || fail "the slice's results"
import json, sys
rows = json.load(open(sys.argv[1]))
assert len(rows) == 2, f"{len(rows)} jobs, want 2"
for r in rows:
    assert r["state"] == "done" and r["status"] in ("converged", "budget_exhausted"), r
    assert r["n"] == 2500 and r["phi"] == 0.8, r
    assert r["sigma"] > 0 and r["z"] > 2, r
    # the recipe's groups: loops and connectivity were measured
    assert r.get("n3_over_nl") is not None, sorted(r)
PY
"$build/scheduler/rheosweep" report --sweep paper --db slice.db --out report >report.log 2>&1 || fail "report"
ls report/data/*.json >/dev/null || fail "the report wrote no data/"
"$build/scheduler/rheosweep" report --from-results report/data --out again >again.log 2>&1 ||
  fail "report --from-results"
cmp report/flow_curve.csv again/flow_curve.csv || fail "flow_curve.csv differs when drawn from the files"
python3 "$src/examples/paper/claims.py" report/data >claims.txt || fail "claims.py"
grep -q "^flow curve .*N 2500, φ 0.8" claims.txt || fail "claims.py: no flow curve row: $(cat claims.txt)"
echo "ok: $(wc -l <claims.txt) claim rows from the slice"
