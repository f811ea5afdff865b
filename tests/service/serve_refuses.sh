#!/usr/bin/env bash
# `serve`, `run`, `keygen` and `rheosweep-worker --connect` refuse bad input
# with exit 2 and one line naming the option, and start nothing: a
# non-loopback tcp bind without CURVE, half a CURVE configuration, a lease
# shorter than two heartbeats, a missing key file, a key file that is not a
# key, keygen over existing keys. Then `serve` exits 0 on SIGTERM and on
# SIGINT.
# Args: $1 source dir, $2 build dir.
set -euo pipefail
build=$(cd "${2:?build dir}" && pwd)
source "$(dirname "$0")/service_lib.bash"
db=$base/s.db

refuses() {  # refuses EXPECTED-TEXT CMD...
  local want=$1; shift
  local out rc=0
  out=$("$@" 2>&1 >/dev/null) || rc=$?
  [[ $rc -eq 2 ]] || fail "'$*' exited $rc, expected 2"
  [[ $(wc -l <<<"$out") -eq 1 ]] || fail "'$*' gave more than one line: $out"
  grep -qF -- "$want" <<<"$out" || fail "'$*' said '$out', expected '$want'"
}

refuses "requires CURVE" "$rheosweep" serve --db "$db" --bind tcp://0.0.0.0:5599
refuses "requires CURVE" "$rheosweep" serve --db "$db" --bind tcp://10.1.2.3:5599
refuses "needs both --curve-secret FILE and --authorized-keys DIR" \
  "$rheosweep" serve --db "$db" --bind tcp://0.0.0.0:5599 --curve-secret "$base/none.key"
refuses "--lease: must be in [2, 86400]" "$rheosweep" serve --db "$db" --bind "ipc://$base/x.ipc" --lease 0.5
"$rheosweep" keygen --out "$base/server" >/dev/null
[[ $(stat -c %a "$base/server.key") == 600 && $(stat -c %a "$base/server.pub") == 644 ]] || fail "key file modes"
refuses "refusing to overwrite" "$rheosweep" keygen --out "$base/server"
mkdir "$base/authorized"
echo "not a key" >"$base/bad.key"
refuses "not a Z85 CURVE key" "$rheosweep" serve --db "$db" --bind tcp://0.0.0.0:0 \
  --curve-secret "$base/bad.key" --authorized-keys "$base/authorized"
refuses "--workers: must be in [0, 4096]" "$rheosweep" run --db "$db" --sweep x --phi 0.8 --rate 0.01 --workers -1
refuses "cannot open key file" "$worker" --connect "ipc://$base/x.ipc" --server-key "$base/server.pub" --key "$base/nope.key"
refuses "CURVE needs both" "$worker" --connect "ipc://$base/x.ipc" --server-key "$base/server.pub"
refuses "--checkpoint-interval: must be > 0" "$worker" --connect "ipc://$base/x.ipc" --checkpoint-interval 0
[[ ! -e $db ]] || fail "a refused command created the database"

for sig in TERM INT; do
  start "serve-$sig" "$rheosweep" serve --db "$db" --bind "ipc://$base/s-$sig.ipc"
  p=$last_pid
  wait_for 10 "the scheduler to listen" grep -q "serve: store" "$base/serve-$sig.log"
  kill -"$sig" "$p"
  rc=0
  wait "$p" || rc=$?
  [[ $rc -eq 0 ]] || fail "serve exited $rc on SIG$sig"
  grep -q "stopping on signal" "$base/serve-$sig.log" || fail "no clean stop on SIG$sig"
done
echo "PASS"
