#!/usr/bin/env bash
# Bad input to rheosweep: exit code 2, one line on stderr naming the field,
# and the database exactly as it was (compared by a full SQL dump); a bad
# first submit does not even create the file.
set -euo pipefail
build=$2
rs="$build/scheduler/rheosweep"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
db="$tmp/s.db"
fail() { echo "FAIL: $*" >&2; exit 1; }

# expect_bad WANTED_TEXT ARGS...: exit 2, a single stderr line containing WANTED_TEXT.
expect_bad() {
  local want=$1; shift
  set +e
  "$rs" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  set -e
  [[ $rc == 2 ]] || fail "rheosweep $* exited $rc, want 2"
  [[ $(wc -l <"$tmp/err") == 1 ]] || fail "rheosweep $*: stderr is not one line: $(cat "$tmp/err")"
  grep -qF -- "$want" "$tmp/err" || fail "rheosweep $*: '$want' not in: $(cat "$tmp/err")"
}

expect_bad "job.phi: must be in (0, 1) (got 1.2)" submit --db "$db" --sweep s --phi 0.78,1.2 --rate 1e-4
[[ ! -e "$db" ]] || fail "a rejected first submit created the database"

"$rs" submit --db "$db" --sweep s --phi 0.78 --rate 1e-4 >/dev/null
dump() { sqlite3 "$db" .dump | sha256sum; }
before=$(dump)

expect_bad "job.phi: must be in (0, 1)" submit --db "$db" --sweep s --phi 0.79,1.2 --rate 1e-4
expect_bad "--phi: list value 'abc' is not a finite number" submit --db "$db" --sweep s --phi abc --rate 1e-4
expect_bad "--rate: a range is start:stop:step" submit --db "$db" --sweep s --phi 0.8 --rate 1e-6:1e-3
expect_bad "job.rate: must be >= 0" submit --db "$db" --sweep s --phi 0.8 --rate -1
expect_bad "job.run.strain_max" submit --db "$db" --sweep s --phi 0.8 --rate 1e-4 --set run.strain_max=-3
expect_bad "job.run.bogus: unknown key" submit --db "$db" --sweep s --phi 0.8 --rate 1e-4 --set run.bogus=1
expect_bad "--sweep: required" submit --db "$db" --phi 0.8 --rate 1e-4
expect_bad "--format: must be table, csv or json" results --db "$db" --format xml
expect_bad "--state: must be one of" results --db "$db" --state finished
expect_bad "--phi: must be a number" results --db "$db" --phi x
expect_bad "--sweep: no sweep named \"nope\"" results --db "$db" --sweep nope
expect_bad "no sweep named \"nope\"" cancel --db "$db" --sweep nope
expect_bad "extend.rel_error: must be in (0, 1]" extend --db "$db" --sweep s --rel-error 0
expect_bad "unknown job id abcdef12" extend --db "$db" --id abcdef12 --rel-error 0.01
expect_bad "no such database" status --db "$tmp/missing.db"
[[ ! -e "$tmp/missing.db" ]] || fail "status created a database"
expect_bad "--rel-error is required" extend --db "$db" --sweep s
echo "not a database" >"$tmp/text.db"
expect_bad "text.db: cannot use as a database: file is not a database" status --db "$tmp/text.db"
[[ $(cat "$tmp/text.db") == "not a database" ]] || fail "status wrote into a file that is not a database"

[[ $(dump) == "$before" ]] || fail "the database changed after rejected commands"
echo ok
