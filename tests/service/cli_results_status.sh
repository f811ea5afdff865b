#!/usr/bin/env bash
# What `results` and `status` give a researcher, on a sweep run by real
# workers: every observable each result measured with its error and n_eff,
# N, seed, mu and the provenance, in JSON and CSV alike; --columns; --rate as
# the table prints it and as a range; status --json; cancel --id; the same
# sweep with other settings refused (submit and run); a running job whose
# worker was SIGKILLed shown as "worker silent for N s, lease expires in M s".
# Args: $1 source dir, $2 build dir.
set -euo pipefail
build=$(cd "${2:?build dir}" && pwd)
source "$(dirname "$0")/service_lib.bash"

db=$base/s.db
sets=(--set n=64 --set run.strain_max=2 --set run.strain_transient_min=0.5)
"$rheosweep" run --db "$db" --sweep flow --phi 0.8 --rate 3e-3:3e-2:3log "${sets[@]}" --workers 2 \
  >"$base/run.log" 2>&1 || fail "run exited $?"
grep -q "every observable, its error and n_eff: rheosweep results" "$base/run.log" || fail "run does not point to results"
# strain_max 2 ends every job on its budget: the table says the target was not met.
[[ $(grep -c "budget_exhausted .*error target not met$" "$base/run.log") == 3 ]] || fail "no 'error target not met' notes"

"$rheosweep" results --db "$db" --format json >"$base/r.json"
"$rheosweep" results --db "$db" --format csv >"$base/r.csv"
sqlite3 -readonly "$db" "SELECT json FROM results" >"$base/stored.jsonl"
python3 - "$base/r.json" "$base/r.csv" "$base/stored.jsonl" <<'PY'
import csv, json, sys
rows = json.load(open(sys.argv[1]))
table = list(csv.DictReader(open(sys.argv[2])))
stored = {}
for line in open(sys.argv[3]):
    r = json.loads(line)
    stored[(r["job"]["phi"], r["job"]["rate"])] = r
assert len(rows) == 3 and len(table) == 3, (len(rows), len(table))
assert list(rows[0].keys()) == list(table[0].keys()), "json and csv columns differ"
for row, c in zip(rows, table):
    r = stored[(row["phi"], row["rate"])]
    for k in ("status", "strain", "steps", "wall_s"):
        assert row[k] == r[k], k
    assert row["n"] == 64 and row["seed"] == r["job"]["seed"] and row["mu"] == r["job"]["model"]["mu"]
    for k, v in r["provenance"].items():
        assert row["provenance." + k] == v, k
    assert len(r["observables"]) > 11, "expected more than the headline observables"
    for name, est in r["observables"].items():
        assert row[name] == est["mean"] and row[name + "_err"] == est["stderr"], name
        assert row[name + "_n_eff"] == est["n_eff"], name
        assert float(c[name]) == est["mean"], name  # csv reads back the same double
PY

# Filters: the middle rate 3e-3 * 10^0.5 = 0.0094868... prints as 0.009487,
# and that text finds it.
mid=$("$rheosweep" results --db "$db" --columns rate | awk 'NR == 3 {print $1}')
[[ $mid == 0.009487 ]] || fail "table prints the middle rate as '$mid'"
n=$("$rheosweep" results --db "$db" --rate "$mid" --format json | python3 -c 'import json,sys; print(len(json.load(sys.stdin)))')
[[ $n == 1 ]] || fail "--rate $mid (as printed): $n rows, want 1"
n=$("$rheosweep" results --db "$db" --rate 3e-3:1e-2 --format json | python3 -c 'import json,sys; print(len(json.load(sys.stdin)))')
[[ $n == 2 ]] || fail "--rate 3e-3:1e-2: $n rows, want 2"
head=$("$rheosweep" results --db "$db" --columns phi,rate,sigma,sigma_err,sigma_n_eff --format csv | head -1)
[[ $head == "phi,rate,sigma,sigma_err,sigma_n_eff" ]] || fail "--columns csv header: $head"
"$rheosweep" results --db "$db" --columns phi,rate,sigma,sigma_err | head -1 | grep -q "^phi  *rate  *sigma$" ||
  fail "--columns table header"
rc=0; "$rheosweep" results --db "$db" --columns phi,sigm 2>"$base/err" || rc=$?
[[ $rc == 2 ]] && grep -q "unknown column 'sigm' (did you mean sigma?)" "$base/err" || fail "--columns typo: $rc $(cat "$base/err")"

# status --json for scripts.
"$rheosweep" status --db "$db" --json | python3 -c '
import json, sys
s = json.load(sys.stdin)
assert s["counts"]["done"] == 3 and s["total"] == 3 and s["remaining"] == 0 and s["running"] == [], s'
"$rheosweep" status --db "$db" --format json | python3 -c 'import json,sys; json.load(sys.stdin)'

# The same sweep name with other settings is refused, the store unchanged.
dump() { sqlite3 "$db" .dump | sha256sum; }
before=$(dump)
rc=0; "$rheosweep" submit --db "$db" --sweep flow --phi 0.8 --rate 3e-3 --set n=128 --set run.strain_max=2 \
  --set run.strain_transient_min=0.5 2>"$base/err" || rc=$?
[[ $rc == 2 ]] || fail "submit with another --set exited $rc"
grep -q "sweep flow already has a job at phi 0.8, rate 0.003 with other settings (n 64 there, 128 here)" "$base/err" ||
  fail "other settings: $(cat "$base/err")"
rc=0; "$rheosweep" run --db "$db" --sweep flow --phi 0.8 --rate 3e-3 --set n=128 >/dev/null 2>"$base/err" || rc=$?
[[ $rc == 2 ]] && grep -q "already has a job at phi 0.8" "$base/err" || fail "run with another --set: $rc $(cat "$base/err")"
[[ $(dump) == "$before" ]] || fail "a refused submit changed the store"

# cancel --id: one job of a new sweep, by a prefix of its id.
"$rheosweep" submit --db "$db" --sweep more --phi 0.8,0.81 --rate 1e-2 --set n=64 >/dev/null
id=$(sqlite3 -readonly "$db" "SELECT id FROM jobs WHERE state = 'queued' ORDER BY phi LIMIT 1")
out=$("$rheosweep" cancel --db "$db" --id "${id:0:8}")
[[ $out == "1 job cancelled by id" ]] || fail "cancel --id: $out"
[[ $(sql "SELECT state FROM jobs WHERE id = '$id'") == cancelled ]] || fail "job not cancelled"
[[ $(sql "SELECT count(*) FROM jobs WHERE state = 'queued'") == 1 ]] || fail "cancel --id touched another job"

# A worker killed mid-job: status says its worker is silent and when the lease ends.
"$rheosweep" cancel --db "$db" --sweep more >/dev/null
"$rheosweep" submit --db "$db" --sweep long --phi 0.8 --rate 1e-2 --set n=64 --set run.strain_max=1000 \
  --set run.rel_error=1e-6 >/dev/null
ep=ipc://$base/s.ipc
start serve "$rheosweep" serve --db "$db" --bind "$ep" --lease 60
start worker "$worker" --connect "$ep" --worker-id doomed
w=$last_pid
wait_for 30 "the job to run" bash -c "[[ \$(sqlite3 -readonly '$db' \"SELECT count(*) FROM jobs WHERE state = 'running'\") == 1 ]]"
"$rheosweep" status --db "$db" | grep -q "heard [0-9]* s ago" || fail "a live worker is not shown as heard"
kill -9 "$w"
sleep 5
"$rheosweep" status --db "$db" >"$base/status.txt"
grep -Eq "doomed .* silent for [0-9]+ s, lease expires in [0-9]+ s" "$base/status.txt" ||
  fail "silent worker not marked: $(cat "$base/status.txt")"
grep -q "1 of 1 running jobs listed have a silent worker" "$base/status.txt" || fail "no silent summary line"
"$rheosweep" status --db "$db" --json | python3 -c '
import json, sys
r = json.load(sys.stdin)["running"]
assert len(r) == 1 and r[0]["worker_silent"] and r[0]["last_heard_s"] > 3 and r[0]["lease_left_s"] < 60, r'
echo ok
