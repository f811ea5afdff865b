#!/usr/bin/env bash
# Warm start with workers on "other hosts": `serve` and two workers that dial
# it over tcp, each started in its own empty working directory, with nothing
# of the scheduler's directory visible to them (no DB.warm/, no shared
# filesystem). A two-job chain (phi 0.80, rates 1e-2 then 1e-3) must still
# warm-start: the start travels as data, the source's final state sent with
# its result and handed to the next job in its job message.
#  - the low-rate job records its source (warm_starts.source_id) and the
#    start it was sent is byte for byte the source's final state as stored;
#  - its result names the source (notes.warm_start), its echoed spec names
#    no file, and its strain continues from the source's final strain;
#  - no file appears beside the store or in either worker's directory.
# Args: $1 source dir, $2 build dir.
set -euo pipefail
build=$(cd "${2:?build dir}" && pwd)
source "$(dirname "$0")/service_lib.bash"

mkdir -p "$base/sched" "$base/host-a" "$base/host-b"
db=$base/sched/s.db
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
ep=tcp://127.0.0.1:$port

"$rheosweep" submit --db "$db" --sweep ws --phi 0.80 --rate 1e-3,1e-2 --warm-start \
  --set n=100 --set run.strain_max=2 --set run.strain_transient_min=0.5 --set run.rel_error=1e-6 >"$base/submit.out"
grep -q "2 added, 0 existing (1 phi x 2 rates, warm start)" "$base/submit.out" || fail "submit: $(cat "$base/submit.out")"
start serve env -C "$base/sched" "$rheosweep" serve --db "$db" --bind "$ep" --lease 10
wait_for 10 "the scheduler to listen" grep -q "broker: listening" "$base/serve.log"
for w in a b; do
  start "worker-$w" env -C "$base/host-$w" "$worker" --connect "$ep" --checkpoint-interval 5 --worker-id "host-$w"
done
wait_for 90 "both jobs done" \
  bash -c "[[ \$(sqlite3 -readonly '$db' \"SELECT count(*) FROM jobs WHERE state = 'done'\" 2>/dev/null) -eq 2 ]]"

top=$(sql "SELECT id FROM jobs WHERE rate > 5e-3")
low=$(sql "SELECT id FROM jobs WHERE rate < 5e-3")
[[ $(sql "SELECT source_id FROM warm_starts WHERE job_id = '$low'") == "$top" ]] ||
  fail "job $low should record its source $top"
[[ $(sql "SELECT count(*) FROM warm_starts WHERE job_id = '$top'") == 0 ]] || fail "the top of the chain has no source"
sent=$(sql "SELECT hex(xyz) FROM warm_starts WHERE job_id = '$low'")
final=$(sql "SELECT hex(xyz) FROM final_states WHERE job_id = '$top'")
[[ -n $final && $sent == "$final" ]] || fail "the start sent is not the source's final state (${#sent} vs ${#final} hex digits)"
[[ $(sql "SELECT text FROM events WHERE job_id = '$low' AND kind = 'warm-start'") == "from $top" ]] ||
  fail "the warm-start event should name the source"
grep -q "job $low attempt 1 -> host-[ab] (warm start from job $top)" "$base/serve.log" ||
  fail "serve should log the warm-started dispatch"
grep -hq "job $low attempt 1 (phi 0.8, rate 0.001), warm start from job $top" "$base"/worker-*.log ||
  fail "a worker should log that it starts the job from $top"

sql "SELECT json FROM results WHERE job_id = '$top'" >"$base/src.json"
sql "SELECT json FROM results WHERE job_id = '$low'" >"$base/job.json"
python3 - "$base/src.json" "$base/job.json" "$top" <<'PY' || fail "job $low's result does not show its warm start"
import json, sys
src, job = (json.load(open(p)) for p in sys.argv[1:3])
assert job["notes"]["warm_start"] == sys.argv[3], job["notes"]
assert job["job"]["init"]["from_file"] == "", job["job"]["init"]
assert job["status"] == "budget_exhausted", job["status"]
# The start is the source's final state, strain included: this job's own
# budget of 2 comes on top of the source's final strain.
assert job["strain"] > src["strain"] + 1.9, (job["strain"], src["strain"])
PY
[[ ! -e $db.warm ]] || fail "a hand-over directory $db.warm appeared"
left=$(find "$base/host-a" "$base/host-b" -mindepth 1 | head -3)
[[ -z $left ]] || fail "a worker wrote files in its working directory: $left"
echo "PASS"
