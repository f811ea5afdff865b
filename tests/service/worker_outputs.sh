#!/usr/bin/env bash
# rheosweep-worker run never loses a computed result, and a kill loses little:
#  1. the --out directory vanishes while the job runs: the result goes to a
#     spool file in $TMPDIR, stderr says where, exit 3;
#  2. the spool cannot be written either: the result JSON goes to stdout;
#  3. SIGKILL 4 s into a long job: checkpoints kept coming, the last one
#     well under the 4 s before the kill (the interval adapts: worker/run/
#     checkpoint_pacing.h, 0.5 s this early), where the old fixed 60 s lost
#     everything, and resuming from it finishes the job;
#  4. --progress prints its lines to a redirected stderr, and nothing
#     does without it.
# Args: $1 source dir, $2 build dir.
set -euo pipefail
build=$(cd "${2:?build dir}" && pwd)
source "$(dirname "$0")/service_lib.bash"

# A few seconds of shearing at n = 64 (0.25 s per strain 40 on an idle core).
cat >"$base/job.json" <<'JSON'
{"phi": 0.8, "rate": 1e-2, "n": 64, "seed": 5, "run": {"strain_max": 300, "strain_transient_min": 1, "rel_error": 1e-6}}
JSON

check_result() {  # check_result FILE: a whole result of this job
  python3 - "$1" <<'PY' || fail "$1 is not a whole result"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["status"] == "budget_exhausted" and r["job"]["phi"] == 0.8 and "sigma" in r["observables"], r
PY
}

# 1. The output directory goes away mid-run.
mkdir -p "$base/out1" "$base/spool"
TMPDIR=$base/spool start run1 "$worker" run "$base/job.json" --out "$base/out1/r.json"
pid=$last_pid
sleep 0.5
rm -rf "$base/out1"
rc=0; wait "$pid" || rc=$?
[[ $rc == 3 ]] || fail "run 1 exited $rc, want 3"
spool=$(ls "$base"/spool/rheosweep-result-*.json)
grep -qF -- "--out $base/out1/r.json: cannot write result (open: No such file or directory); the result is in $spool" \
  "$base/run1.log" || fail "run 1: no message saying where the result is: $(cat "$base/run1.log")"
check_result "$spool"

# 2. Neither --out nor the spool can be written: stdout gets the JSON.
mkdir -p "$base/out2"
rc=0
(sleep 0.5; rm -rf "$base/out2") &
TMPDIR=$base/no-such-spool "$worker" run "$base/job.json" --out "$base/out2/r.json" >"$base/run2.json" 2>"$base/run2.log" || rc=$?
wait
[[ $rc == 3 ]] || fail "run 2 exited $rc, want 3"
grep -q "the result JSON is on stdout" "$base/run2.log" || fail "run 2: $(cat "$base/run2.log")"
check_result "$base/run2.json"

# 3. A SIGKILL loses at most about a second of a few seconds' work.
# Few samples, so that the checkpoint stays small and its cost floor (100x
# its CPU time) stays under the 0.5 s floor.
long=(--set run.strain_max=2000 --set run.sample_strain=2)
start run3 "$worker" run "$base/job.json" "${long[@]}" --checkpoint "$base/cp.bin"
pid=$last_pid
wait_for 30 "the first checkpoint" test -s "$base/cp.bin"
# The pacing counts the job's own CPU time (a loaded machine must not stretch
# the interval in work), so the loss is measured in the worker's CPU time:
# poll its CPU time and the checkpoint's mtime for 4 s, kill -9, and compare
# the CPU time at the kill with that when the last checkpoint appeared.
# Interval 0.5 s of CPU here; 1 s of slack for the poll and the write.
python3 - "$pid" "$base/cp.bin" <<'PY' || fail "checkpoints not kept up (CPU seconds lost above)"
import os, signal, sys, time
pid, path = int(sys.argv[1]), sys.argv[2]
tick = os.sysconf("SC_CLK_TCK")
def cpu():
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / tick
last_m, cpu_at_ckpt, seen = os.stat(path).st_mtime, cpu(), 0
end = time.time() + 4
while time.time() < end:
    m = os.stat(path).st_mtime
    if m != last_m:
        last_m, cpu_at_ckpt, seen = m, cpu(), seen + 1
    time.sleep(0.05)
lost = cpu() - cpu_at_ckpt
os.kill(pid, signal.SIGKILL)
print(f"checkpoints in 4 s: {seen}; CPU seconds since the last one at the kill: {lost:.2f}", file=sys.stderr)
sys.exit(0 if seen >= 2 and lost < 1.5 else 1)
PY
wait "$pid" 2>/dev/null || true
"$worker" run "$base/job.json" --resume "$base/cp.bin" --set run.strain_max=2001 --set run.sample_strain=2 --out "$base/resumed.json" 2>/dev/null ||
  fail "resuming from the checkpoint failed"

# 4. --progress with stderr redirected: one line per report (phase, strain,
#    steps, error, speed, and at that speed when the error should reach its
#    target and when the budget ends), the
#    strain never falling, the last line the finished job's, and lines at
#    the interval between the phase changes (at most one per 0.2 s of wall
#    time beside the four phase changes). Without --progress a redirected
#    stderr gets none.
t0=$(date +%s.%N)
"$worker" run "$base/job.json" --progress 0.2 --out "$base/r4.json" 2>"$base/run4.log" || fail "run 4 failed"
t1=$(date +%s.%N)
python3 - "$base/run4.log" "$t0" "$t1" <<'PY' || fail "run 4: progress lines: $(cat "$base/run4.log")"
import re, sys
lines = open(sys.argv[1]).read().splitlines()
wall = float(sys.argv[3]) - float(sys.argv[2])
pat = re.compile(r"^(preparing|transient|measuring|done) +strain ([0-9.]+) / 300  steps (\d+)  rel\.err (-|[0-9.e+-]+)"
                 r"  ([0-9.e+]+) p-steps/s(  target [0-9.e-]+ (in ~[0-9.]+ (s|min|h|days)|past the budget))?"
                 r"(  budget ends in [0-9.]+ (s|min|h|days))?$")
m = [pat.match(l) for l in lines]
assert all(m), [l for l, x in zip(lines, m) if not x]
assert m[-1].group(1) == "done" and float(m[-1].group(2)) == 300.0 and not m[-1].group(6) and not m[-1].group(9), lines[-1]
strains = [float(x.group(2)) for x in m]
assert strains == sorted(strains), strains
assert any(x.group(1) == "measuring" and x.group(9) for x in m), "no measuring line says when the budget ends"
assert 4 + 2 <= len(lines) <= 4 + wall / 0.2 + 2, (len(lines), wall)
PY
"$worker" run "$base/job.json" --set run.strain_max=20 --out "$base/r5.json" 2>"$base/run5.log" || fail "run 5 failed"
[[ ! -s $base/run5.log ]] || fail "run 5: progress on a redirected stderr without --progress: $(cat "$base/run5.log")"
echo ok
