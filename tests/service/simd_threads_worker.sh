#!/usr/bin/env bash
# rheosweep-worker run, real processes: the kernel path forced by RHEO_SIMD
# (baseline, the path every x86-64 CI machine has) and the widest path, each
# at 1 and 2 threads, give results with the same observables bit for bit
# (JSON numbers printed with 17 digits); the provenance names the path and
# the thread count; a bad RHEO_SIMD or --threads is refused with one line,
# exit 2 and no result file.
set -euo pipefail
src="$1"; bin="$2"
w="$bin/worker/rheosweep-worker"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
job="$src/deploy/demo/job.json"
run() {  # NAME SIMD THREADS
  RHEO_SIMD=$2 "$w" run "$job" --set n=200 --set run.strain_max=1.2 --threads "$3" --out "$tmp/$1.json"
}
run base1 baseline 1
run base2 baseline 2
run best1 auto 1
run best2 auto 2
python3 - "$tmp" <<'PY'
import json, sys
d = sys.argv[1]
r = {k: json.load(open(f"{d}/{k}.json")) for k in ("base1", "base2", "best1", "best2")}
assert r["base1"]["provenance"]["simd"] == "baseline", r["base1"]["provenance"]
assert r["base2"]["provenance"]["threads"] == 2, r["base2"]["provenance"]
assert r["best1"]["provenance"]["simd"] in ("baseline", "avx2", "avx512", "plain")
for k in ("base2", "best1", "best2"):
    assert r[k]["observables"] == r["base1"]["observables"], k
    assert r[k]["steps"] == r["base1"]["steps"], k
print("same observables:", ", ".join(f"{k} ({v['provenance']['simd']}, {v['provenance']['threads']} threads)" for k, v in r.items()))
PY
if RHEO_SIMD=sse9 "$w" run "$job" --set n=300 --out "$tmp/bad.json" 2> "$tmp/err"; then
  echo "RHEO_SIMD=sse9 was accepted" >&2; exit 1
fi
grep -q "RHEO_SIMD: 'sse9' is not a kernel path" "$tmp/err" || { cat "$tmp/err" >&2; exit 1; }
[ ! -e "$tmp/bad.json" ] || { echo "a result was written for a refused run" >&2; exit 1; }
set +e
"$w" run "$job" --threads 0 --out "$tmp/bad.json" 2> "$tmp/err"; rc=$?
set -e
[ "$rc" = 2 ] && grep -q -- "--threads" "$tmp/err" && [ ! -e "$tmp/bad.json" ] || { echo "rc $rc"; cat "$tmp/err" >&2; exit 1; }
echo ok
