#!/usr/bin/env bash
# Independent runs of one point end to end (docs/store.md "Grid syntax",
# docs/report.md "Independent runs"): `rheosweep run --seeds` runs one job
# per seed at every point, a later submit adds seeds without --variant, and
# the report draws each point's runs as one pooled point, with replicas.csv
# and the index's table agreeing with the results of the runs. Two of the
# seeds run again at a smaller dt (a --variant) are then compared with the
# pooled point, paired by seed (dt_checks.csv, "dt checked against a smaller
# dt").
# Args: $1 source dir, $2 build dir.
set -euo pipefail
build=$(cd "${2:?build dir}" && pwd)
rheosweep=$build/scheduler/rheosweep
[[ -x $rheosweep ]] || { echo "FAIL: $rheosweep not built" >&2; exit 1; }
base=$(mktemp -d /tmp/rheo-replicas.XXXXXX)
trap 'rm -rf "$base"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
db=$base/sweep.db
common=(--sweep reps --phi 0.80 --rate 1e-2,2e-2 --set n=64 --set observables=flow
        --set run.strain_max=1.0 --set run.strain_transient_min=0.2)

timeout 180 "$rheosweep" run --db "$db" "${common[@]}" --seeds 1:3:1 --workers 2 >"$base/run.log" 2>&1 ||
  { tail -n 20 "$base/run.log" >&2; fail "rheosweep run --seeds failed"; }
n=$(sqlite3 -readonly "$db" "SELECT count(*) FROM jobs WHERE state = 'done'")
[[ $n == 6 ]] || fail "run --seeds 1:3:1 at 2 points: $n done jobs, want 6"
seeds=$(sqlite3 -readonly "$db" "SELECT group_concat(s, ',') FROM (SELECT DISTINCT json_extract(spec, '\$.seed') AS s FROM jobs ORDER BY s)")
[[ $seeds == 1,2,3 ]] || fail "stored seeds: $seeds"

# More seeds at the same points are runs of the same settings: no --variant.
out=$("$rheosweep" submit --db "$db" "${common[@]}" --seeds 4,5)
[[ $out == "sweep reps: 4 added, 0 existing (1 phi x 2 rates x 2 seeds)" ]] || fail "submit --seeds: $out"
"$rheosweep" cancel --db "$db" --sweep reps >/dev/null
# Another setting at those points is still refused.
rc=0; "$rheosweep" submit --db "$db" "${common[@]}" --seeds 6 --set model.mu=0.5 2>"$base/err" || rc=$?
[[ $rc == 2 ]] && grep -q "other settings (model.mu 1.0 there, 0.5 here)" "$base/err" ||
  fail "another setting with a new seed: $rc $(cat "$base/err")"

rep=$base/report
timeout 120 "$rheosweep" report --db "$db" --sweep reps --out "$rep" >"$base/report.log" 2>&1 ||
  { cat "$base/report.log" >&2; fail "rheosweep report failed"; }
grep -q "6 finished results" "$base/report.log" || { cat "$base/report.log" >&2; fail "report did not use 6 results"; }
"$rheosweep" results --db "$db" --sweep reps --state done --format csv --columns rate,seed,sigma,sigma_err >"$base/runs.csv"

/usr/bin/python3 - "$rep" "$base/runs.csv" <<'PY'
import csv, math, sys
from pathlib import Path
rep, runs = Path(sys.argv[1]), list(csv.DictReader(open(sys.argv[2])))
assert len(runs) == 6, runs
flow = list(csv.DictReader(open(rep / "flow_curve.csv")))
assert len(flow) == 2, f"flow curve has {len(flow)} points, want 2 (3 runs each pooled)"
for row in flow:
    assert row["job_id"].count("+") == 2, row["job_id"]
reps = list(csv.DictReader(open(rep / "replicas.csv")))
assert len(reps) == 2, reps
for r in reps:
    mine = [x for x in runs if math.isclose(float(x["rate"]), float(r["rate"]))]
    assert r["runs"] == "3" and r["seeds"] == "1 2 3", r
    xs = [float(x["sigma"]) for x in mine]
    es = [float(x["sigma_err"]) for x in mine]
    mean = sum(xs) / 3
    internal = math.sqrt(sum(e * e for e in es)) / 3
    # The Student-t factor at 2 dof for a 0.6827 interval: (2p - 1) / sqrt(2p(1 - p)), p = 0.84134.
    p = 0.5 * (1 + math.erf(1 / math.sqrt(2)))
    external = (2 * p - 1) / math.sqrt(2 * p * (1 - p)) * math.sqrt(sum((x - mean) ** 2 for x in xs) / 2) / math.sqrt(3)
    assert math.isclose(float(r["sigma"]), mean, rel_tol=1e-9), (r["sigma"], mean)
    assert math.isclose(float(r["sigma_internal"]), internal, rel_tol=1e-6), (r["sigma_internal"], internal)
    assert math.isclose(float(r["sigma_external"]), external, rel_tol=1e-6), (r["sigma_external"], external)
    assert math.isclose(float(r["sigma_err"]), max(internal, external), rel_tol=1e-6)
    assert r["sigma_dof"] == "2", r
    # eta = sigma / rate is drawn from the pooled point.
    eta = [float(f["eta"]) for f in flow if math.isclose(float(f["sigma"]), mean, rel_tol=1e-9)]
    assert len(eta) == 1 and math.isclose(eta[0], mean / float(r["rate"]), rel_tol=1e-9), (eta, mean)
html = (rep / "index.html").read_text()
assert 'id="replicas"' in html and "3 (1-3)" in html, "index has no table of pooled runs"
assert "6 runs (seeds) drawn as 2 points" in html, "caption does not say what was pooled"
print("pooled points agree with their runs:", [(r["rate"], r["sigma"], r["sigma_err"]) for r in reps])
PY
# The same preparations at a smaller dt: seeds 1 and 2 at rate 1e-2 (run
# also resumes the cancelled seeds 4 and 5, so dt 0.05 pools five runs).
timeout 120 "$rheosweep" run --db "$db" --sweep reps --phi 0.80 --rate 1e-2 --set n=64 --set observables=flow \
  --set run.strain_max=1.0 --set run.strain_transient_min=0.2 --set numerics.dt=0.025 --seeds 1,2 --variant \
  --workers 2 >"$base/run2.log" 2>&1 || { tail -n 20 "$base/run2.log" >&2; fail "run --variant at dt 0.025 failed"; }
rep2=$base/report2
timeout 120 "$rheosweep" report --db "$db" --sweep reps --out "$rep2" >"$base/report2.log" 2>&1 ||
  { cat "$base/report2.log" >&2; fail "rheosweep report (two dt) failed"; }
"$rheosweep" results --db "$db" --sweep reps --state done --format csv \
  --columns rate,seed,dt,sigma,sigma_err >"$base/runs2.csv"
/usr/bin/python3 - "$rep2" "$base/runs2.csv" <<'PY'
import csv, math, sys
from pathlib import Path
rep, runs = Path(sys.argv[1]), list(csv.DictReader(open(sys.argv[2])))
at = lambda dt: {int(r["seed"]): (float(r["sigma"]), float(r["sigma_err"])) for r in runs
                 if math.isclose(float(r["rate"]), 1e-2) and math.isclose(float(r["dt"]), dt)}
big, small = at(0.05), at(0.025)
assert sorted(big) == [1, 2, 3, 4, 5] and sorted(small) == [1, 2], (big, small)
checks = [c for c in csv.DictReader(open(rep / "dt_checks.csv")) if c["observable"] == "sigma"]
assert len(checks) == 1, checks
c = checks[0]
assert (c["dt"], c["runs"], c["dt_ref"], c["runs_ref"], c["paired"]) == ("0.05", "5", "0.025", "2", "2"), c
m_big = sum(x for x, _ in big.values()) / 5
m_small = sum(x for x, _ in small.values()) / 2
assert math.isclose(float(c["difference"]), m_big / m_small - 1, rel_tol=1e-9, abs_tol=1e-12), (c, m_big, m_small)
d = [(big[s][0] - small[s][0]) / m_small for s in (1, 2)]
assert math.isclose(float(c["paired_difference"]), sum(d) / 2, rel_tol=1e-9, abs_tol=1e-12), (c, d)
internal = math.sqrt(sum(big[s][1] ** 2 + small[s][1] ** 2 for s in (1, 2))) / 2 / abs(m_small)
# Two pairs: the scatter's error with the Student-t factor at 1 dof, tan(pi (p - 1/2)).
p = 0.5 * (1 + math.erf(1 / math.sqrt(2)))
external = math.tan(math.pi * (p - 0.5)) * abs(d[0] - d[1]) / math.sqrt(2) / math.sqrt(2)
assert math.isclose(float(c["paired_err"]), max(internal, external), rel_tol=1e-6), (c, internal, external)
# The unpaired error from the two pooled errors, as replicas.csv has them.
pooled = {float(r["dt"]): r for r in csv.DictReader(open(rep / "replicas.csv")) if math.isclose(float(r["rate"]), 1e-2)}
e_big, e_small = float(pooled[0.05]["sigma_err"]), float(pooled[0.025]["sigma_err"])
want = math.hypot(e_big / m_small, m_big * e_small / m_small ** 2)
assert math.isclose(float(c["difference_err"]), want, rel_tol=1e-6), (c, want)
assert c["correlation"] == "", c  # two pairs: no correlation
html = (rep / "index.html").read_text()
assert 'id="dt-checks"' in html and "dt checked against a smaller dt" in html, "index has no dt check"
print("dt check agrees with its runs:", c["difference"], c["paired_difference"], c["paired_err"])
PY
# The plan forecasts the pooled error of a point with more seeds, from the
# runs the store holds there (scheduler/plan_pooled.h), and writes nothing.
# The store's content: the file and its write-ahead log (a reader may create an empty one).
store_sum() { { cat "$db"; if [[ -e $db-wal ]]; then cat "$db-wal"; fi; } | sha256sum; }
sum_before=$(store_sum)
"$rheosweep" plan --db "$db" --sweep reps --phi 0.80 --rate 1e-2 --set n=64 --set observables=flow \
  --set run.strain_max=1.0 --set run.strain_transient_min=0.2 --seeds 1:8:1 --pooled-error 0.02 --format json \
  >"$base/plan.json" 2>"$base/plan.err" || fail "plan --pooled-error failed: $(cat "$base/plan.err")"
[[ $(store_sum) == "$sum_before" ]] || fail "plan --db changed the store"
/usr/bin/python3 - "$base/plan.json" "$base/runs2.csv" "$rep2/replicas.csv" <<'PY'
import csv, json, math, sys
plan = json.load(open(sys.argv[1]))
runs = [r for r in csv.DictReader(open(sys.argv[2]))
        if math.isclose(float(r["rate"]), 1e-2) and math.isclose(float(r["dt"]), 0.05)]
rep = [r for r in csv.DictReader(open(sys.argv[3]))
       if math.isclose(float(r["rate"]), 1e-2) and math.isclose(float(r["dt"]), 0.05)]
assert len(plan["pooled"]) == 1, plan["pooled"]  # dt 0.025 is not planned
f = plan["pooled"][0]
assert (f["stored_runs"], f["planned_runs"], f["dt"]) == (5, 3, 0.05), f  # seeds 6 - 8 are new
xs = [float(r["sigma"]) for r in runs]
m = sum(xs) / 5
scatter = math.sqrt(sum((x - m) ** 2 for x in xs) / 4) / m
own = math.sqrt(sum(float(r["sigma_err"]) ** 2 for r in runs) / 5) / m  # rms error over the mean
assert math.isclose(f["scatter"], scatter, rel_tol=1e-9), (f, scatter)
assert math.isclose(f["own_error"], own, rel_tol=1e-9), (f, own)
now = float(rep[0]["sigma_err"]) / float(rep[0]["sigma"])  # as the report pools them
assert math.isclose(f["pooled_error_now"], now, rel_tol=1e-9), (f, now)
assert f["pooled_error_planned"] < f["pooled_error_now"], f
# At the stored runs alone the forecast is the pooled error now.
t = {4: 1.1417}  # t_4(0.8413), Student's t tables
at5 = max(own / math.sqrt(5), t[4] * scatter / math.sqrt(5))
assert math.isclose(at5, now, rel_tol=2e-3), (at5, now)
assert f["runs_for_target"] is None or f["runs_for_target"] >= 8, f
print("plan forecast agrees with the stored runs:", f["scatter"], f["pooled_error_now"], f["pooled_error_planned"],
      f["runs_for_target"])
PY
rc=0; "$rheosweep" plan --db "$db" "${common[@]}" --seeds 1 --pooled-error 2 2>"$base/err" || rc=$?
[[ $rc == 2 ]] && grep -q "^rheosweep: --pooled-error: must be in (0, 1)" "$base/err" || fail "--pooled-error 2: $rc $(cat "$base/err")"
rc=0; "$rheosweep" plan "${common[@]}" --seeds 1 --pooled-error 0.02 2>"$base/err" || rc=$?
[[ $rc == 2 ]] && grep -q "^rheosweep: --pooled-error: needs --db" "$base/err" || fail "--pooled-error without --db: $rc"
# An empty file is not given a schema (a writing open would create one).
: >"$base/empty.db"
rc=0; "$rheosweep" plan --db "$base/empty.db" "${common[@]}" --seeds 1 2>"$base/err" || rc=$?
[[ $rc == 2 && ! -s $base/empty.db ]] && grep -q "not a rheosweep store" "$base/err" ||
  fail "plan --db on an empty file: $rc, $(stat -c %s "$base/empty.db") bytes, $(cat "$base/err")"
echo "report_replicas: ok"
