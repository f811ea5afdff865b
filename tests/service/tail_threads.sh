#!/usr/bin/env bash
# Threads at the tail of a sweep (docs/protocol.md): `rheosweep run` with two
# one-thread workers and a sweep of two jobs, one fast and one slow. Once the
# fast one is done its worker is idle, and the slow job, running alone, must
# finish on both cores (provenance.threads 2, the broker's grant in the log)
# with the same observables and steps, bit for bit, as the same job run on
# one thread by `rheosweep-worker run`.
set -euo pipefail
src="$1"; build="$2"
source "$src/tests/service/service_lib.bash"
db="$base/tail.db"
# The slow job ends on its strain budget (the 1e-4 target is out of reach)
# after 30 000 steps at N = 2000 (threads are lent from N = 2000 on,
# scheduler/thread_grants.h): several seconds, against well under one for the
# fast one.
"$rheosweep" run --db "$db" --sweep tail --phi 0.80 --rate 1e-2,1e-3 --set n=2000 --set run.rel_error=1e-4 \
  --set run.strain_max=1.5 --workers 2 --threads-per-job 1 > "$base/run.log" 2>&1 || { cat "$base/run.log"; fail "run"; }
"$rheosweep" results --db "$db" --format json > "$base/results.json"
python3 - "$base" "$db" <<'PY'
import json, sqlite3, sys
base, db = sys.argv[1], sys.argv[2]
con = sqlite3.connect(db)
rows = con.execute("select j.rate, r.json from jobs j join results r on r.job_id = j.id").fetchall()
assert len(rows) == 2, rows
slow = json.loads([r for rate, r in rows if rate < 5e-3][0])
fast = json.loads([r for rate, r in rows if rate > 5e-3][0])
assert fast["provenance"]["threads"] == 1, fast["provenance"]
assert slow["provenance"]["threads"] == 2, ("the last job did not get the idle core", slow["provenance"])
json.dump(slow["job"], open(f"{base}/slow_job.json", "w"))
json.dump(slow, open(f"{base}/slow_result.json", "w"))
PY
"$worker" run "$base/slow_job.json" --threads 1 --out "$base/one.json" > /dev/null 2>&1 || fail "worker run"
python3 - "$base" <<'PY'
import json, sys
base = sys.argv[1]
a = json.load(open(f"{base}/slow_result.json"))
b = json.load(open(f"{base}/one.json"))
assert b["provenance"]["threads"] == 1
assert a["observables"] == b["observables"], "observables differ between the tail grant and one thread"
assert a["steps"] == b["steps"] and a["strain"] == b["strain"], (a["steps"], b["steps"])
print(f"tail job on {a['provenance']['threads']} threads, {a['steps']} steps: observables equal to one thread")
PY
echo ok
