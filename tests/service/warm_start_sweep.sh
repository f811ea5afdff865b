#!/usr/bin/env bash
# Warm start through the real service: `rheosweep run --warm-start`
# with one worker runs the phi chain from high to low rate (the store's queue
# order), and the lower-rate job starts from the higher-rate job's final
# state: one `warm-start` event naming the source, its result names the
# source (notes.warm_start) and its strain continues from the source's, and
# no hand-over file is written (the start travels in the job message). The
# same grid without --warm-start starts every job cold. The flag is kept on
# the sweep (sweeps.warm_start; `status --sweep` says so), so `serve` treats
# the sweep the same way (tests/service/warm_start_serve.sh).
set -euo pipefail
build=$(cd "$2" && pwd)
rs="$build/scheduler/rheosweep"
worker="$build/worker/rheosweep-worker"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
cd "$tmp"
grid=(--phi 0.80 --rate 1e-3,1e-2 --set n=64 --set run.strain_max=1 --set run.strain_transient_min=0.5 --set run.rel_error=1e-6
      --workers 1 --worker-binary "$worker")

timeout 120 "$rs" run --db warm.db --sweep warm "${grid[@]}" --warm-start >warm.log 2>&1 ||
  fail "rheosweep run --warm-start: $(tail -3 warm.log)"
[[ $(sqlite3 warm.db "select count(*) from jobs where state = 'done'") == 2 ]] || fail "both jobs should be done"
[[ $(sqlite3 warm.db "select warm_start from sweeps where name = 'warm'") == 1 ]] || fail "the sweep should record warm start"
"$rs" status --db warm.db --sweep warm | grep -q "^warm start: " || fail "status should say the sweep is warm-started"
high=$(sqlite3 warm.db "select id from jobs where rate > 5e-3")
low=$(sqlite3 warm.db "select id from jobs where rate < 5e-3")
events=$(sqlite3 warm.db "select text from events where kind = 'warm-start' and job_id = '$low'")
[[ "$events" == "from $high" ]] || fail "the low-rate job should record its source $high, got '$events'"
[[ ! -e warm.db.warm ]] || fail "no hand-over directory should be written"
[[ $(sqlite3 warm.db "select count(*) from events where kind = 'warm-start' and job_id = '$high'") == 0 ]] ||
  fail "the top of the chain has no source"
json=$(sqlite3 warm.db "select json from results where job_id = '$low'")
python3 - "$json" "$high" <<'PY' || fail "the low-rate result does not show the warm start"
import json, sys
r = json.loads(sys.argv[1])
assert r["notes"]["warm_start"] == sys.argv[2], r["notes"]
assert r["job"]["init"]["from_file"] == "", r["job"]["init"]
# strain accumulates from the source's final state (strain 1): this job's own
# budget is 1 more
assert r["strain"] > 1.9, r["strain"]
PY

timeout 120 "$rs" run --db cold.db --sweep cold "${grid[@]}" >cold.log 2>&1 || fail "rheosweep run: $(tail -3 cold.log)"
[[ $(sqlite3 cold.db "select count(*) from events where kind = 'warm-start'") == 0 ]] || fail "warm start without --warm-start"
[[ $(sqlite3 cold.db "select warm_start from sweeps where name = 'cold'") == 0 ]] || fail "a sweep is cold unless asked"
echo ok
