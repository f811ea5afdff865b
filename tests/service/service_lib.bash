# Shared by the service shell tests (sourced; not a test itself: the test glob
# takes *.sh and *.py). Expects $build; sets $base, $rheosweep, $worker and an
# EXIT trap that kills, by pid, every process started with `start`.
rheosweep=$build/scheduler/rheosweep
worker=$build/worker/rheosweep-worker
for b in "$rheosweep" "$worker"; do
  [[ -x $b ]] || { echo "FAIL: $b not built" >&2; exit 1; }
done
base=$(mktemp -d /tmp/rheo-svc.XXXXXX)
pids=()
cleanup() {
  local rc=$?
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  if [[ $rc -ne 0 ]]; then
    echo "--- logs ($base) ---" >&2
    for f in "$base"/*.log; do [[ -f $f ]] && { echo "== $f" >&2; tail -n 30 "$f" >&2; }; done
  fi
  [[ -n ${KEEP_BASE:-} ]] || rm -rf "$base"
  exit $rc
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
# start NAME CMD...: runs CMD in the background, output in $base/NAME.log;
# its pid is in $last_pid.
start() {
  local name=$1; shift
  "$@" >"$base/$name.log" 2>&1 &
  last_pid=$!
  pids+=("$last_pid")
}
wait_for() {  # wait_for SECONDS DESCRIPTION COMMAND...
  local t=$1 what=$2; shift 2
  local deadline=$((SECONDS + t))
  until "$@"; do
    (( SECONDS < deadline )) || fail "timed out after ${t}s waiting for $what"
    sleep 0.1
  done
}
sql() { sqlite3 -readonly "$db" "$@" 2>/dev/null; }
