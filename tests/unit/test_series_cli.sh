#!/usr/bin/env bash
# rheosweep-worker series: the series in a real checkpoint of a short run, as
# CSV: one line per sample (strain 0.02 per sample here, so 1.5 / 0.02 = 75
# rows at the end of a run to strain 1.5), strain rising by sample_strain, and
# the mean of sigma over the steady part equal to the result's (the same
# samples; docs/result.md). Refusals: an unknown column, a checkpoint of
# another job, a missing file, a bad job, an --out in no directory; each
# one line, exit 2, nothing on stdout.
# Called as: test_series_cli.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
build=$2
worker=$build/worker/rheosweep-worker
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cat > "$dir/job.json" <<'JSON'
{"phi": 0.80, "rate": 0.01, "n": 64, "seed": 3, "observables": ["flow"],
 "run": {"strain_max": 1.5, "strain_transient_min": 0.5, "sample_strain": 0.02, "rel_error": 0.0001}}
JSON
"$worker" run "$dir/job.json" --out "$dir/result.json" --checkpoint "$dir/ck.bin" --checkpoint-interval 1000 > /dev/null
"$worker" series "$dir/job.json" "$dir/ck.bin" --columns strain,sigma --out "$dir/s.csv"
"$worker" series "$dir/job.json" "$dir/ck.bin" > "$dir/all.csv"
python3 - "$dir/s.csv" "$dir/all.csv" "$dir/result.json" <<'PY'
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 75, len(rows)
strain = [float(r["strain"]) for r in rows]
assert all(abs(b - a - 0.02) < 1e-9 for a, b in zip(strain, strain[1:])), strain[:5]
allrows = list(csv.DictReader(open(sys.argv[2])))
assert [r["sigma"] for r in allrows] == [r["sigma"] for r in rows]
assert list(allrows[0].keys())[:4] == ["step", "strain", "sigma", "p"], list(allrows[0].keys())
res = json.load(open(sys.argv[3]))
start = res["steady_state_strain"]
steady = [float(r["sigma"]) for r in rows if float(r["strain"]) > start - 1e-9]
mean = sum(steady) / len(steady)
want = res["observables"]["sigma"]["mean"]
assert abs(mean - want) <= 1e-12 * abs(want), (mean, want, len(steady))
PY
refused() {  # refused EXPECTED-TEXT ARGS...: exit 2, one line naming it, no stdout
  local want=$1; shift
  set +e
  "$worker" series "$@" > "$dir/o" 2> "$dir/e"
  local rc=$?
  set -e
  test "$rc" -eq 2 || { echo "exit $rc for $*"; exit 1; }
  test "$(wc -l < "$dir/e")" -eq 1 || { cat "$dir/e"; exit 1; }
  grep -qF -- "$want" "$dir/e" || { echo "want '$want', got: $(cat "$dir/e")"; exit 1; }
  test ! -s "$dir/o"
}
refused "--columns: unknown column 'tau'" "$dir/job.json" "$dir/ck.bin" --columns strain,tau
refused "belongs to another job" "$dir/job.json" "$dir/ck.bin" --set seed=4
refused "$dir/none.bin: cannot open checkpoint" "$dir/job.json" "$dir/none.bin"
refused "job.phi: must be in (0, 1) (got 2)" "$dir/job.json" "$dir/ck.bin" --set phi=2
refused "--out $dir/no/s.csv: directory $dir/no does not exist" "$dir/job.json" "$dir/ck.bin" --out "$dir/no/s.csv"
echo "series CLI ok"
