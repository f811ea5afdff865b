#!/usr/bin/env python3
"""A worker whose parent is alive but waiting for a core does not exit on
its scheduler's silence.

Usage: worker_parent_starved.py SOURCE_DIR BUILD_DIR

`rheosweep run` starts its workers with --parent-pid and --exit-on-silence
20. A niced sweep on a loaded machine can wait tens of seconds for a core,
and its workers used to read that silence as a dead scheduler and exit,
ending the sweep ("all workers exited"). Here this script is the parent: it
starts a real rheosweep-worker with --parent-pid (itself) and
--exit-on-silence 2 against an ipc endpoint where nobody answers, then
  1. busy-loops for 6 s (its thread in state R, as a starved process's is):
     the worker must still be running after 3x its silence limit;
  2. sleeps (state S: alive, idle, still silent): the worker must exit with
     code 1 and "scheduler silent for 2 s" within a few seconds.
"""
import os
import subprocess
import sys
import tempfile
import time

src, build = sys.argv[1], sys.argv[2]
worker = os.path.join(build, "worker", "rheosweep-worker")

with tempfile.TemporaryDirectory() as tmp:
    endpoint = "ipc://" + os.path.join(tmp, "nobody.ipc")
    log = open(os.path.join(tmp, "worker.log"), "w+")
    p = subprocess.Popen([worker, "--connect", endpoint, "--parent-pid", str(os.getpid()),
                          "--exit-on-silence", "2", "--worker-id", "starved-parent-test"],
                         stdout=log, stderr=subprocess.STDOUT)
    try:
        # 1. Busy: runnable the whole time.
        t0 = time.monotonic()
        x = 0
        while time.monotonic() - t0 < 6.0:
            x += 1
        if p.poll() is not None:
            log.seek(0)
            sys.exit(f"FAIL: the worker exited ({p.returncode}) while its parent was runnable:\n{log.read()}")
        # 2. Asleep: alive and silent; the silence now counts.
        t1 = time.monotonic()
        while p.poll() is None and time.monotonic() - t1 < 15.0:
            time.sleep(0.2)
        waited = time.monotonic() - t1
        log.seek(0)
        text = log.read()
        if p.returncode != 1:
            sys.exit(f"FAIL: worker still running or exit {p.returncode} {waited:.1f} s after its parent slept:\n{text}")
        if "scheduler silent for 2 s; exiting" not in text:
            sys.exit(f"FAIL: the worker did not say why it exited:\n{text}")
        if not (0.5 <= waited <= 6.0):  # the last look at the busy parent was up to 1 s before it slept
            sys.exit(f"FAIL: exited {waited:.1f} s after the parent slept (silence limit 2 s)")
        print(f"ok: alive through 6 s of a busy parent, exited {waited:.1f} s after it slept")
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
