#!/bin/sh
# Container entrypoint (Containerfile):
#   serve   the scheduler on /data/rheosweep.db, bound to $RHEO_BIND
#           (default tcp://0.0.0.0:5555, which requires CURVE: /keys/server.key
#           and /keys/authorized-keys/)
#   worker  a worker dialling $RHEO_ENDPOINT with /keys/server.pub and
#           /keys/worker.key; $RHEO_IDLE_EXIT seconds of empty queue end it
#           (unset: it waits for work)
#   anything else runs as given (e.g. `rheosweep status --db /data/rheosweep.db`).
set -eu
keys=${RHEO_KEYS:-/keys}
case "${1:-serve}" in
  serve)
    if [ $# -gt 0 ]; then shift; fi
    bind=${RHEO_BIND:-tcp://0.0.0.0:5555}
    set -- --db "${RHEO_DB:-/data/rheosweep.db}" --bind "$bind" "$@"
    if [ -f "$keys/server.key" ]; then
      set -- "$@" --curve-secret "$keys/server.key" --authorized-keys "$keys/authorized-keys"
    fi
    exec rheosweep serve "$@"
    ;;
  worker)
    if [ $# -gt 0 ]; then shift; fi
    : "${RHEO_ENDPOINT:?set RHEO_ENDPOINT to the scheduler, e.g. tcp://sched:5555}"
    set -- --connect "$RHEO_ENDPOINT" "$@"
    [ -f "$keys/server.pub" ] && set -- "$@" --server-key "$keys/server.pub"
    [ -f "$keys/worker.key" ] && set -- "$@" --key "$keys/worker.key"
    [ -n "${RHEO_IDLE_EXIT:-}" ] && set -- "$@" --idle-exit "$RHEO_IDLE_EXIT"
    exec rheosweep-worker "$@"
    ;;
  *)
    exec "$@"
    ;;
esac
