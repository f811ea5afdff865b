#!/usr/bin/env bash
# extend on real results: a 2 x 2 grid of tiny jobs run by `rheosweep run`
# (real workers), then `extend --rel-error` re-queues the finished jobs with
# the same ids, and the second run continues each from its stored final
# checkpoint (lease events "from checkpoint at strain ...", attempt 2) and
# ends with errors at or under the new target where the target was met.
set -euo pipefail
build=$2
rs="$build/scheduler/rheosweep"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
db="$tmp/s.db"
fail() { echo "FAIL: $*" >&2; exit 1; }
grid=(--sweep t --phi 0.78,0.80 --rate 1e-3,1e-2 --set n=64 --set run.strain_max=2
      --set run.strain_transient_min=0.5 --set run.rel_error=0.2)

timeout 120 "$rs" run --db "$db" "${grid[@]}" --workers 2 >"$tmp/run1.txt" 2>&1 || fail "first run: $(tail -3 "$tmp/run1.txt")"
"$rs" results --db "$db" --format json >"$tmp/r1.json"
/usr/bin/python3 - "$tmp/r1.json" <<'PY'
import json, sys
rows = json.load(open(sys.argv[1]))
assert len(rows) == 4, len(rows)
for r in rows:
    assert r["state"] == "done", r
    assert r["sigma"] > 0 and r["sigma_err"] > 0, r
    assert r["attempt"] == 1
PY
ids_before=$("$rs" results --db "$db" --format csv | cut -d, -f1 | sort)
done_checkpoints=$(sqlite3 "$db" "SELECT count(*) FROM checkpoints")
[[ "$done_checkpoints" == 4 ]] || fail "$done_checkpoints checkpoints after the first run, want one per job"

out=$("$rs" extend --db "$db" --sweep t --rel-error 0.1 --strain-max 4)
[[ "$out" == "4 finished jobs re-queued with run.rel_error 0.1, run.strain_max at least 4" ]] || fail "extend: $out"
"$rs" status --db "$db" | grep -q "queued 4" || fail "extend did not queue the jobs"

timeout 120 "$rs" run --db "$db" "${grid[@]}" --workers 2 >"$tmp/run2.txt" 2>&1 || fail "second run: $(tail -3 "$tmp/run2.txt")"
ids_after=$("$rs" results --db "$db" --format csv | cut -d, -f1 | sort)
[[ "$ids_before" == "$ids_after" ]] || fail "extend changed job ids"
n=$(sqlite3 "$db" "SELECT count(*) FROM events WHERE kind = 'lease' AND text LIKE 'attempt 2 %from checkpoint at strain%'")
[[ "$n" == 4 ]] || fail "$n of 4 extended jobs resumed from a checkpoint"
"$rs" results --db "$db" --format json >"$tmp/r2.json"
/usr/bin/python3 - "$tmp/r2.json" <<'PY'
import json, sys
rows = json.load(open(sys.argv[1]))
assert len(rows) == 4
for r in rows:
    assert r["state"] == "done" and r["attempt"] == 2, r
    if r["target_met"]:
        assert r["sigma_err"] / abs(r["sigma"]) <= 0.1 + 1e-12, r
PY
echo ok
