#!/usr/bin/env bash
# The messages of a first hour with rheosweep, on real processes: a misspelt
# command or option gets the closest one; bad arguments exit 2 in one line in
# every command (serve included); an unknown sweep has one wording in every
# command; endpoints without a scheme or with a host that does not resolve
# are named as such, a host name binds to its address; a worker logs
# "connecting" until the scheduler first answers; the outputs' directories
# are checked before work starts; a grid file with a JSON syntax error gets
# its line and column; the worker's usage names analyze and its old
# --checkpoint-every still works, with a deprecation note.
# Args: $1 source dir, $2 build dir.
set -euo pipefail
build=$(cd "${2:?build dir}" && pwd)
source "$(dirname "$0")/service_lib.bash"

# expect_bad WANTED ARGS...: exit 2 and exactly one stderr line containing WANTED.
expect_bad() {
  local want=$1 rc=0; shift
  "$@" >"$base/out" 2>"$base/err" || rc=$?
  [[ $rc == 2 ]] || fail "$* exited $rc, want 2 ($(cat "$base/err"))"
  [[ $(wc -l <"$base/err") == 1 ]] || fail "$*: stderr is not one line: $(cat "$base/err")"
  grep -qF -- "$want" "$base/err" || fail "$*: '$want' not in: $(cat "$base/err")"
}

db=$base/s.db
"$rheosweep" submit --db "$db" --sweep s --phi 0.78 --rate 1e-4 --set n=64 >/dev/null

# Typos.
expect_bad "rheosweep: unknown command 'stauts'; did you mean status?" "$rheosweep" stauts --db "$db"
expect_bad "rheosweep results: unknown option --rates; did you mean --rate?" "$rheosweep" results --db "$db" --rates 1e-4
expect_bad "rheosweep status: unknown option --swep; did you mean --sweep?" "$rheosweep" status --db "$db" --swep s
expect_bad "rheosweep-worker: unknown command 'rn'; did you mean run?" "$worker" rn job.json
expect_bad "rheosweep serve: unknown option --leese; did you mean --lease?" "$rheosweep" serve --db "$db" --leese 3

# One wording for an unknown sweep, everywhere.
for cmd in "results --sweep nope" "status --sweep nope" "cancel --sweep nope" "resume --sweep nope" \
           "extend --sweep nope --rel-error 0.01" "report --sweep nope --out $base/rep"; do
  # shellcheck disable=SC2086
  expect_bad "--sweep: no sweep named \"nope\" in $db (sweeps: s)" "$rheosweep" $cmd --db "$db"
done
expect_bad "--sweep: no sweep named \"nope\" in $db" "$rheosweep" run --sweep nope --db "$db"

# Endpoints: the scheme, the host, and exit 2 from serve like every command.
expect_bad "--bind 127.0.0.1:27556: no scheme; write tcp://127.0.0.1:27556" "$rheosweep" serve --db "$db" --bind 127.0.0.1:27556
expect_bad "host 'no-such-host.invalid' does not resolve" "$rheosweep" serve --db "$db" --bind tcp://no-such-host.invalid:27556
expect_bad "--connect $base/x.ipc: no scheme; write ipc://$base/x.ipc" "$worker" --connect "$base/x.ipc"
expect_bad "--lease: must be in [2, 86400]" "$rheosweep" serve --db "$db" --lease 0
# A host name binds to its address (ZeroMQ alone says "No such device").
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
start serve_local "$rheosweep" serve --db "$db" --bind "tcp://localhost:$port" --lease 5
wait_for 10 "serve to listen on localhost" grep -q "listening on tcp://127.0.0.1:$port" "$base/serve_local.log"
grep -q "serve: --bind tcp://localhost:$port is tcp://127.0.0.1:$port" "$base/serve_local.log" || fail "resolution not logged"
kill "$last_pid"; wait "$last_pid" || true

# A worker pointed at a socket nobody serves says "connecting", never "connected".
ep=ipc://$base/later.ipc
start worker "$worker" --connect "$ep" --worker-id w1 --idle-exit 20
wait_for 10 "the connecting line" grep -q "worker w1: connecting to $ep" "$base/worker.log"
sleep 2
! grep -q "connected" "$base/worker.log" || fail "worker claims to be connected with nothing listening"
start serve_ipc "$rheosweep" serve --db "$base/other.db" --bind "$ep"
wait_for 20 "the first answer" grep -q "worker w1: connected to $ep: the scheduler answered" "$base/worker.log"

# Outputs checked before work.
expect_bad "--db /nonexistent-rheo/x.db: directory /nonexistent-rheo does not exist" \
  "$rheosweep" submit --db /nonexistent-rheo/x.db --sweep s --phi 0.8 --rate 1e-3
expect_bad "--db /nonexistent-rheo/x.db: directory /nonexistent-rheo does not exist" \
  "$rheosweep" serve --db /nonexistent-rheo/x.db --bind "ipc://$base/y.ipc"
expect_bad "--db /nonexistent-rheo/x.db: directory /nonexistent-rheo does not exist" \
  "$rheosweep" run --db /nonexistent-rheo/x.db --sweep s --phi 0.8 --rate 1e-3
cat >"$base/job.json" <<'JSON'
{"phi": 0.8, "rate": 1e-2, "n": 64, "run": {"strain_max": 1, "strain_transient_min": 0.5}}
JSON
t0=$SECONDS
expect_bad "--out /nonexistent-rheo/r.json: directory /nonexistent-rheo does not exist" \
  "$worker" run "$base/job.json" --out /nonexistent-rheo/r.json
expect_bad "--checkpoint /nonexistent-rheo/c.bin: directory /nonexistent-rheo does not exist" \
  "$worker" run "$base/job.json" --checkpoint /nonexistent-rheo/c.bin
(( SECONDS - t0 < 5 )) || fail "the output checks came after the job ran"

# A JSON syntax error names its line and column (grid files and job files).
printf '{"sweep": "g",\n "phi": [0.8,],\n "rate": 1e-3}\n' >"$base/grid.json"
expect_bad "grid.json: not valid JSON: parse error at line 2, column" "$rheosweep" submit --db "$db" --grid "$base/grid.json"
printf '{"phi": 0.8\n "rate": 1e-3}\n' >"$base/bad_job.json"
expect_bad "bad_job.json: not valid JSON: parse error at line 2, column" "$worker" validate "$base/bad_job.json"

# The worker's usage names every subcommand; --checkpoint-every is the old name.
rc=0; "$worker" >"$base/out" 2>"$base/err" || rc=$?
[[ $rc == 2 ]] && grep -q "give a subcommand (run, validate, analyze, series)" "$base/err" || fail "worker usage: $(cat "$base/err")"
rc=0; "$worker" run "$base/missing.json" --checkpoint-every 5 2>"$base/err" || rc=$?
[[ $rc == 2 ]] || fail "run with --checkpoint-every and a missing job exited $rc"
grep -q "^rheosweep-worker run: --checkpoint-every is deprecated; use --checkpoint-interval$" "$base/err" ||
  fail "no deprecation note: $(cat "$base/err")"
"$worker" run --help | grep -q -- "--checkpoint-interval" || fail "run --help lacks --checkpoint-interval"
! "$worker" run --help | grep -q -- "--checkpoint-every" || fail "the deprecated name shows in --help"
echo ok
