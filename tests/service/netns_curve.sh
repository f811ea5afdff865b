#!/usr/bin/env bash
# Scheduler and workers on two "hosts": two network namespaces joined by a
# veth pair, with addresses of this test's own (10.213.0.1/30 and
# 10.213.0.2/30, inside the namespaces only). The scheduler binds a
# non-loopback address, so CURVE is required:
#  1. a worker whose key is not in the authorised-keys dir gets no job, and
#     the scheduler logs why;
#  2. with an authorised key the sweep completes;
#  3. the traffic on the veth, captured with tcpdump, holds no plaintext job
#     JSON (no "strain_max", no "phi").
# Needs root and `ip netns`; skips (exit 0) only when `ip netns add` is not
# permitted. Everything it creates is torn down in the EXIT trap.
# Args: $1 source dir, $2 build dir.
set -euo pipefail
src=$(cd "${1:?source dir}" && pwd)
build=$(cd "${2:?build dir}" && pwd)
rheosweep=$build/scheduler/rheosweep
worker=$build/worker/rheosweep-worker
for b in "$rheosweep" "$worker"; do
  [[ -x $b ]] || { echo "FAIL: $b not built" >&2; exit 1; }
done

ns_s=rheo-sched-$$
ns_w=rheo-work-$$
for tool in ip tcpdump sqlite3 ss; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool not installed (deploy/install-deps.sh)" >&2; exit 1; }
done
if ! why=$(ip netns add "$ns_s" 2>&1); then
  echo "SKIP: 'ip netns add' is not permitted here (needs root and CAP_SYS_ADMIN): $why"
  exit 0
fi
base=$(mktemp -d /tmp/rheo-netns.XXXXXX)
pids=()
cleanup() {
  local rc=$?
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  ip netns del "$ns_w" 2>/dev/null || true   # deleting a namespace removes its veth end
  ip netns del "$ns_s" 2>/dev/null || true
  if [[ $rc -ne 0 ]]; then
    echo "--- logs ($base) ---" >&2
    tail -n 40 "$base"/*.log >&2 2>/dev/null || true
  fi
  rm -rf "$base"
  exit $rc
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
wait_for() {  # wait_for SECONDS DESCRIPTION COMMAND...
  local t=$1 what=$2; shift 2
  local deadline=$((SECONDS + t))
  until "$@"; do
    (( SECONDS < deadline )) || fail "timed out after ${t}s waiting for $what"
    sleep 0.25
  done
}

# --- two namespaces, one veth pair, addresses of our own ---------------------
ip netns add "$ns_w"
# Created inside the scheduler's namespace, the pair never appears in the
# host's: the host network is never touched.
ip -n "$ns_s" link add veth-s type veth peer name veth-w netns "$ns_w"
ip -n "$ns_s" addr add 10.213.0.1/30 dev veth-s
ip -n "$ns_w" addr add 10.213.0.2/30 dev veth-w
for ns in "$ns_s" "$ns_w"; do ip -n "$ns" link set lo up; done
ip -n "$ns_s" link set veth-s up
ip -n "$ns_w" link set veth-w up
link_up() { ip -n "$ns_w" link show veth-w | grep -q "state UP"; }
wait_for 10 "the veth link to come up" link_up
port=5555
endpoint=tcp://10.213.0.1:$port

# --- keys --------------------------------------------------------------------
"$rheosweep" keygen --out "$base/server" >/dev/null
"$rheosweep" keygen --out "$base/worker" >/dev/null
"$rheosweep" keygen --out "$base/intruder" >/dev/null
mkdir "$base/authorized"
cp "$base/worker.pub" "$base/authorized/"

# --- a small sweep -----------------------------------------------------------
db=$base/sweep.db
"$rheosweep" submit --db "$db" --sweep ns --phi 0.8 --rate 1e-2,2e-2 \
  --set n=64 --set run.strain_max=0.5 --set run.strain_transient_min=0.1 --set run.sample_strain=0.01 >/dev/null

# Capture everything on the scheduler's veth end from before the first byte.
ip netns exec "$ns_s" tcpdump -i veth-s --immediate-mode -U -s 0 -w "$base/wire.pcap" "tcp port $port" \
  >"$base/tcpdump.log" 2>&1 &
pids+=($!)
wait_for 10 "tcpdump to listen" grep -q "listening on" "$base/tcpdump.log"

ip netns exec "$ns_s" "$rheosweep" serve --db "$db" --bind "$endpoint" \
  --curve-secret "$base/server.key" --authorized-keys "$base/authorized" >"$base/serve.log" 2>&1 &
pids+=($!)
serve_pid=$!
listening() { ip netns exec "$ns_s" ss -Hltn "sport = :$port" | grep -q LISTEN; }
wait_for 10 "the scheduler to listen on $endpoint" listening

count_state() {  # count_state STATE: jobs in that state (the store's schema, docs/store.md)
  sqlite3 -readonly -batch -noheader "file:$db?mode=ro" "SELECT count(*) FROM jobs WHERE state = '$1'"
}

# --- 1. an unauthorised worker gets nothing ------------------------------------
set +e
ip netns exec "$ns_w" timeout 6 "$worker" --connect "$endpoint" --server-key "$base/server.pub" \
  --key "$base/intruder.key" --idle-exit 3 >"$base/intruder.log" 2>&1
set -e
intruder_pub=$(grep -v '^#' "$base/intruder.pub" | grep -m1 .)
grep -F -- "$intruder_pub" "$base/serve.log" | grep -q "not in authorized-keys" ||
  fail "the scheduler did not log why it refused key $intruder_pub"
leases=$(sqlite3 -readonly -batch -noheader "file:$db?mode=ro" "SELECT count(*) FROM events WHERE kind = 'lease'")
[[ $leases -eq 0 ]] || fail "$leases job(s) were leased while only the unauthorised worker ran"
grep -F -- "$intruder_pub" "$base/serve.log" | head -n 1 | sed 's/^/scheduler log: /'
[[ $(count_state queued) -eq 2 ]] || fail "a job left the queue while only the unauthorised worker ran"


# --- 2. an authorised worker finishes the sweep ---------------------------------
ip netns exec "$ns_w" timeout 60 "$worker" --connect "$endpoint" --server-key "$base/server.pub" \
  --key "$base/worker.key" --idle-exit 2 >"$base/worker.log" 2>&1 &
pids+=($!)
all_done() { [[ $(count_state done) -eq 2 ]]; }
wait_for 60 "the authorised worker to finish both jobs" all_done
kill -0 "$serve_pid" 2>/dev/null || fail "the scheduler died"
worker_pub=$(grep -v '^#' "$base/worker.pub" | grep -m1 .)
grep -qF -- "accepted worker key $worker_pub" "$base/serve.log" || fail "the authorised key was not logged as accepted"

# --- 3. nothing readable on the wire ------------------------------------------------
# tcpdump runs in immediate mode and writes each packet as it comes (-U);
# give the last ones a moment before stopping it.
sleep 1
kill -INT "${pids[0]}"; wait "${pids[0]}" 2>/dev/null || true
packets=$(tcpdump -r "$base/wire.pcap" -nn 2>/dev/null | wc -l)
payload=$(tcpdump -r "$base/wire.pcap" -nn 2>/dev/null |
  awk '{for (i = 1; i < NF; i++) if ($i == "length") n += $(i + 1) + 0} END {print n + 0}')
echo "captured $packets packets, $payload payload bytes on veth-s"
# A job spec alone is several hundred bytes; less than that means the capture
# saw nothing and the check below would prove nothing.
(( payload > 2000 )) || fail "the capture holds only $payload payload bytes: it did not see the traffic"
for plain in strain_max '"phi"' '"observables"' sigma; do
  if grep -aq -- "$plain" "$base/wire.pcap"; then fail "plaintext '$plain' on the wire"; fi
done

# Control: the same capture and grep do see a job spec sent in plain text
# over the same veth (a bare TCP socket on another port), so the check above
# could have failed.
sqlite3 -readonly -batch -noheader "file:$db?mode=ro" "SELECT spec FROM jobs LIMIT 1" >"$base/job.json"
ip netns exec "$ns_s" tcpdump -i veth-s --immediate-mode -U -s 0 -w "$base/control.pcap" "tcp port $((port + 1))" \
  >"$base/tcpdump-control.log" 2>&1 &
pids+=($!)
control_dump=$!
wait_for 10 "the control tcpdump" grep -q "listening on" "$base/tcpdump-control.log"
ip netns exec "$ns_s" timeout 10 /usr/bin/python3 -c "
import socket
s = socket.socket(); s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
s.bind(('10.213.0.1', $((port + 1)))); s.listen(1)
c, _ = s.accept()
while c.recv(65536): pass" &
pids+=($!)
control_sink=$!
control_listening() { ip netns exec "$ns_s" ss -Hltn "sport = :$((port + 1))" | grep -q LISTEN; }
wait_for 10 "the control listener" control_listening
ip netns exec "$ns_w" timeout 10 /usr/bin/python3 -c "
import socket, sys
socket.create_connection(('10.213.0.1', $((port + 1)))).sendall(open(sys.argv[1], 'rb').read())" "$base/job.json"
wait "$control_sink" 2>/dev/null || true
control_seen() { grep -aq strain_max "$base/control.pcap"; }
wait_for 10 "control: the capture to show the plaintext job spec" control_seen
kill -INT "$control_dump"; wait "$control_dump" 2>/dev/null || true
echo "control: a plaintext job spec on the same veth is seen by the same check"
echo "PASS: unauthorised worker refused, sweep done over CURVE, no plaintext on the veth"
