#!/usr/bin/env python3
"""Protocol conformance, with peers that are not the C++ ones (pyzmq).

Usage: protocol_conformance.py SOURCE_DIR BUILD_DIR

Part A: a Python worker, written from docs/protocol.md, against a real
`rheosweep serve` on a real store. One numbered check per promise of
docs/protocol.md ("What the scheduler promises"):
  1. a lease belongs to its connection: a stranger's heartbeat, checkpoint,
     result, failed and released are refused with a nack and change nothing
     (the lease is not renewed); the holder is unaffected; a reconnected
     holder reclaims its lease with the lease token, and its old connection
     is refused from then on;
  2. an invalid result is answered (exactly once) and the job leaves
     `running`: re-queued, and failed at the third invalid result;
  3. a garbage checkpoint is refused on receipt; a stored checkpoint damaged
     in the file is discarded at the next lease and the job runs from the
     beginning instead of failing;
  4. a result whose echo is not the leased job (n doubled, another seed), or
     whose fields disagree (target_met vs status, strain past the budget), is
     refused;
  5. what a peer sends reaches the log escaped (newline, ANSI escape);
  6. hello with an unsupported version is answered with the versions the
     scheduler speaks; ready before hello is answered too.
Part B: a Python scheduler against a real `rheosweep-worker`: every message
the worker sends (hello, ready, heartbeat, checkpoint, result, released,
failed) validates against schemas/messages.schema.json and carries the lease
token; a result carries the job's final state; a job with a warm_start runs
from that configuration, and one whose configuration does not fit the job is
failed on receipt with the field named; a nack of its hello makes it exit
with code 3.
Every message either side receives, on every socket, is validated against
the schema as it arrives.
"""
import json
import os
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time

import zmq

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "pylib"))
from message_validator import make_validator  # noqa: E402

src, build = sys.argv[1], os.path.abspath(sys.argv[2])
rheosweep = os.path.join(build, "scheduler", "rheosweep")
worker_bin = os.path.join(build, "worker", "rheosweep-worker")
validator = make_validator(src)
failures = []
seen = {}  # command -> how many messages of it were validated


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        failures.append(what)


def validate(command, body, blob, sender):
    seen[f"{sender}:{command}"] = seen.get(f"{sender}:{command}", 0) + 1
    errors = list(validator.iter_errors({"command": command, "body": body, "blob": blob is not None}))
    check(not errors, f"{sender} {command} validates" + (f": {errors[0].message[:200]}" if errors else ""))


class Dealer:
    """A worker connection at the level of frames."""

    def __init__(self, ctx, endpoint):
        self.s = ctx.socket(zmq.DEALER)
        self.s.setsockopt(zmq.LINGER, 0)
        self.s.connect(endpoint)

    def send(self, command, body, blob=None):
        frames = [b"", command.encode(), body if isinstance(body, bytes) else json.dumps(body).encode()]
        if blob is not None:
            frames.append(blob)
        self.s.send_multipart(frames)

    def recv(self, timeout=5.0):
        """The next message other than a heartbeat, or None."""
        deadline = time.time() + timeout
        while time.time() < deadline:
            if not self.s.poll(50):
                continue
            f = self.s.recv_multipart()
            command, body = f[1].decode(), json.loads(f[2])
            blob = f[3] if len(f) > 3 else None
            validate(command, body, blob, "scheduler")
            if command != "heartbeat":
                return command, body, blob
        return None

    def hello(self, worker_id, version=1, host="py"):
        self.send("hello", {"worker_id": worker_id, "version": version, "cores": 1, "host": host})

    def take_job(self, worker_id):
        self.hello(worker_id)
        self.send("ready", {})
        m = self.recv(15)
        assert m and m[0] == "job", f"expected a job, got {m}"
        return m[1], m[2]


def ref(job, token=True):
    r = {"job_id": job["job_id"], "attempt": job["attempt"]}
    if token:
        r["lease_token"] = job["lease_token"]
    return r


def answer(peer, command, body, blob=None, timeout=5.0):
    peer.send(command, body, blob)
    return peer.recv(timeout)


def is_nack(m, of, text=""):
    return m is not None and m[0] == "nack" and m[1].get("of") == of and text in m[1].get("reason", "")


tmp = tempfile.mkdtemp(prefix="rheo-conf-")
db = os.path.join(tmp, "s.db")
endpoint = f"ipc://{tmp}/s.ipc"


def query(sql, *args):
    c = sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=10)
    try:
        return c.execute(sql, args).fetchall()
    finally:
        c.close()


def job_row(job_id):
    return query("SELECT state, attempt, lease_deadline, reason FROM jobs WHERE id = ?", job_id)[0]


real_cache = {}


def real_run(spec):
    """A genuine result and final checkpoint of `spec`, from `rheosweep-worker run`."""
    key = json.dumps(spec, sort_keys=True)
    if key not in real_cache:
        d = tempfile.mkdtemp(dir=tmp)
        with open(os.path.join(d, "job.json"), "w") as f:
            json.dump(spec, f)
        subprocess.run([worker_bin, "run", os.path.join(d, "job.json"), "--out", os.path.join(d, "r.json"),
                        "--checkpoint", os.path.join(d, "cp.bin")], check=True, capture_output=True)
        with open(os.path.join(d, "r.json")) as f:
            result = json.load(f)
        with open(os.path.join(d, "cp.bin"), "rb") as f:
            real_cache[key] = (result, f.read())
    result, cp = real_cache[key]
    return json.loads(json.dumps(result)), cp


serve = None
children = []
try:
    phis = ["0.8", "0.81", "0.82", "0.83", "0.84", "0.85", "0.86"]
    subprocess.run([rheosweep, "submit", "--db", db, "--sweep", "conf", "--phi", ",".join(phis), "--rate", "0.01",
                    "--set", "n=64", "--set", "run.strain_max=0.5", "--set", "run.strain_transient_min=0.1"],
                   check=True, capture_output=True)
    serve_log = open(os.path.join(tmp, "serve.log"), "wb")
    serve = subprocess.Popen([rheosweep, "serve", "--db", db, "--bind", endpoint], stdout=serve_log,
                             stderr=subprocess.STDOUT)
    children.append(serve)
    for _ in range(100):
        if os.path.exists(f"{tmp}/s.ipc"):
            break
        time.sleep(0.1)
    ctx = zmq.Context()

    # ---- 1. a lease belongs to its connection ----
    a = Dealer(ctx, endpoint)
    job, _ = a.take_job("holder-a")
    check(len(job["lease_token"]) == 32, "1. the job carries a 32-digit lease token")
    result, cp = real_run(job["spec"])
    stranger = Dealer(ctx, endpoint)  # never says hello
    before = job_row(job["job_id"])
    time.sleep(0.05)
    m = answer(stranger, "heartbeat", ref(job, token=False))
    check(is_nack(m, "heartbeat", "another connection"), f"1. stranger's heartbeat refused: {m and m[1]}")
    check(job_row(job["job_id"])[2] == before[2], "1. the stranger's heartbeat did not renew the lease")
    m = answer(stranger, "checkpoint",
               {**ref(job, token=False), "progress": {"phase": "transient", "strain": 0.1}}, cp)
    check(is_nack(m, "checkpoint", "another connection"), "1. stranger's checkpoint refused")
    check(not query("SELECT 1 FROM checkpoints WHERE job_id = ?", job["job_id"]), "1. no checkpoint stored")
    m = answer(stranger, "result", {**ref(job, token=False), "result": result})
    check(is_nack(m, "result", "another connection"), "1. stranger's result refused")
    m = answer(stranger, "result", {**ref(job, token=False), "lease_token": "0" * 32, "result": result})
    check(is_nack(m, "result", "wrong lease_token"), "1. stranger's result with a guessed token refused")
    m = answer(stranger, "failed", {**ref(job, token=False), "reason": "stolen"})
    check(is_nack(m, "failed", "another connection"), "1. stranger's failed refused")
    m = answer(stranger, "released", ref(job, token=False))
    check(is_nack(m, "released", "another connection"), "1. stranger's released refused")
    check(job_row(job["job_id"])[0] == "running", "1. the job is still running for its holder")
    check(not query("SELECT 1 FROM results WHERE job_id = ?", job["job_id"]), "1. no result stored")
    a.send("heartbeat", {**ref(job), "progress": {"phase": "measuring", "strain": 0.3}})
    check(a.recv(1.5) is None, "1. the holder's heartbeat is accepted (no answer)")
    check(job_row(job["job_id"])[2] > before[2], "1. the holder's heartbeat renewed the lease")
    m = answer(a, "result", {**ref(job), "result": result})
    check(m is not None and m[0] == "ack" and m[1]["of"] == "result", f"1. the holder's result acked: {m}")
    check(job_row(job["job_id"])[0] == "done", "1. the holder's result stored")

    b = Dealer(ctx, endpoint)
    job2, _ = b.take_job("holder-b")
    b_again = Dealer(ctx, endpoint)  # the same worker after a reconnect: new routing identity
    b_again.hello("holder-b")
    b_again.send("heartbeat", ref(job2))
    check(b_again.recv(1.5) is None, "1. a reconnected holder with the lease token is accepted")
    m = answer(b, "heartbeat", ref(job2, token=False))
    check(is_nack(m, "heartbeat", "another connection"), "1. its old connection, without the token, is refused")
    result2, _ = real_run(job2["spec"])
    m = answer(b_again, "result", {**ref(job2), "result": result2})
    check(m is not None and m[0] == "ack", "1. the reclaimed lease's result acked")

    # ---- 2. an invalid result is answered and the job is not stuck ----
    c = Dealer(ctx, endpoint)
    for k in (1, 2, 3):
        job3, _ = c.take_job("holder-c")
        m = answer(c, "result", {**ref(job3), "result": {"status": "converged"}})
        check(is_nack(m, "result", "invalid result"), f"2. invalid result {k} answered: {m and m[1]}")
        check(c.recv(1.0) is None, f"2. invalid result {k} answered exactly once")
        state, attempt, _, reason = job_row(job3["job_id"])
        want = "failed" if k == 3 else "queued"
        check(state == want, f"2. after invalid result {k} the job is {state} (want {want})")
    check("invalid result" in reason, f"2. the failure names the validation reason: {reason[:100]}")

    # ---- 3. checkpoints validated on receipt and at lease time ----
    d = Dealer(ctx, endpoint)
    job4, _ = d.take_job("holder-d")
    m = answer(d, "checkpoint", {**ref(job4), "progress": {"phase": "transient", "strain": 0.1}}, os.urandom(4096))
    check(is_nack(m, "checkpoint", "checksum mismatch"), f"3. garbage checkpoint refused: {m and m[1]}")
    check(not query("SELECT 1 FROM checkpoints WHERE job_id = ?", job4["job_id"]), "3. garbage not stored")
    _, cp4 = real_run(job4["spec"])
    m = answer(d, "checkpoint", {**ref(job4), "progress": {"phase": "transient", "strain": 0.1}}, cp4)
    check(m is not None and m[0] == "ack", "3. a real checkpoint acked")
    w = sqlite3.connect(db, timeout=10)
    w.execute("UPDATE checkpoints SET blob = randomblob(4096) WHERE job_id = ?", (job4["job_id"],))
    w.commit()
    w.close()
    m = answer(d, "released", ref(job4))
    check(m is not None and m[0] == "ack", "3. released acked")
    e = Dealer(ctx, endpoint)
    job4b, blob = e.take_job("holder-e")
    check(job4b["job_id"] == job4["job_id"] and not job4b["has_checkpoint"] and blob is None,
          "3. the damaged checkpoint is not handed out")
    check(job_row(job4["job_id"])[0] == "running", "3. the job runs again instead of failing")
    check(bool(query("SELECT 1 FROM events WHERE job_id = ? AND kind = 'checkpoint-discarded'", job4["job_id"])),
          "3. the discard is recorded")
    result4, _ = real_run(job4b["spec"])
    m = answer(e, "result", {**ref(job4b), "result": result4})
    check(m is not None and m[0] == "ack" and job_row(job4["job_id"])[0] == "done", "3. the job completes afresh")

    # ---- 4. a result must match its job ----
    f = Dealer(ctx, endpoint)
    wrong = [("n", lambda r: r["job"].__setitem__("n", r["job"]["n"] * 2), "differs from the leased spec at n"),
             ("seed", lambda r: r["job"].__setitem__("seed", r["job"]["seed"] + 1), "at seed"),
             ("target_met", lambda r: r.__setitem__("target_met", r["status"] != "converged"), "target_met")]
    for what, spoil, text in wrong:
        job5, _ = f.take_job("holder-f")
        r, _ = real_run(job5["spec"])
        spoil(r)
        m = answer(f, "result", {**ref(job5), "result": r})
        check(is_nack(m, "result", text), f"4. result with a wrong {what} refused: {m and m[1].get('reason')}")
    check(job_row(job5["job_id"])[0] == "failed" and not query("SELECT 1 FROM results WHERE job_id = ?",
                                                               job5["job_id"]), "4. no mismatched result stored")
    g = Dealer(ctx, endpoint)
    job6, _ = g.take_job("holder-g")
    r, _ = real_run(job6["spec"])
    r["strain"] = 1000.0
    m = answer(g, "result", {**ref(job6), "result": r})
    check(is_nack(m, "result", "exceeds the budget"), "4. result with a strain past the budget refused")

    # ---- 5. log lines are escaped ----
    forged = "2031-01-01 00:00:00.000] [info] broker: job FORGED attempt 1 converged"
    h = Dealer(ctx, endpoint)
    m = answer(h, "hello", {"worker_id": "evil\n" + forged, "version": 1, "cores": 1})
    check(is_nack(m, "hello", "printable"), "5. hello with a newline in worker_id refused")
    m = answer(h, "hello", {"worker_id": "evil", "version": 1, "cores": 1, "host": "\x1b[31mred"})
    check(is_nack(m, "hello", "printable"), "5. hello with an ANSI escape in host refused")
    # A reason quoting the peer's bytes, cut inside a UTF-8 character, is still answered.
    m = answer(h, "hello", {"worker_id": "\u20ac" * 60, "version": 1, "cores": 1})
    check(is_nack(m, "hello", "at most 128 characters"), "5. hello with a long multibyte worker_id answered")
    job6b, _ = g.take_job("holder-g")
    m = answer(g, "failed", {**ref(job6b), "reason": "boom\n" + forged + "\x1b[2J"})
    check(m is not None and m[0] == "ack", "5. failed with a forged line acked")
    h.send("x\x1b[2Jy", {})
    time.sleep(0.5)
    log = open(os.path.join(tmp, "serve.log"), "rb").read()
    check(not any(line.startswith(forged.encode()) for line in log.split(b"\n")), "5. no forged log line")
    check(b"\x1b" not in log, "5. no raw escape byte in the log")
    check(b"boom\\x0a2031-01-01" in log and b"\\x1b[2J" in log, "5. the peer's text is in the log, escaped")

    # ---- 6. versions ----
    v = Dealer(ctx, endpoint)
    m = answer(v, "hello", {"worker_id": "future", "version": 2, "cores": 1})
    check(is_nack(m, "hello", "speaks protocol 1") and m[1].get("versions") == [1],
          f"6. hello version 2 answered with the versions spoken: {m and m[1]}")
    m = answer(Dealer(ctx, endpoint), "ready", {})
    check(is_nack(m, "ready", "before hello"), "6. ready before hello answered")

    # ---- cancel reaches a holder (and validates) ----
    k = Dealer(ctx, endpoint)
    job7, _ = k.take_job("holder-k")
    subprocess.run([rheosweep, "cancel", "--db", db, "--sweep", "conf"], check=True, capture_output=True)
    m = answer(k, "heartbeat", ref(job7))
    check(m is not None and m[0] == "cancel", "a cancelled job's holder is told at its next heartbeat")

    serve.terminate()
    serve.wait(10)

    # ---- Part B: the C++ worker against a Python scheduler ----
    router = ctx.socket(zmq.ROUTER)
    router.setsockopt(zmq.LINGER, 0)
    fake = f"ipc://{tmp}/fake.ipc"
    router.bind(fake)

    def spawn(worker_id):
        p = subprocess.Popen([worker_bin, "--connect", fake, "--checkpoint-interval", "0.2", "--worker-id", worker_id],
                             stdout=subprocess.DEVNULL, stderr=open(os.path.join(tmp, worker_id + ".log"), "wb"))
        children.append(p)
        return p

    def from_worker(timeout):
        deadline = time.time() + timeout
        while time.time() < deadline:
            if router.poll(50):
                fr = router.recv_multipart()
                ident, command, body = fr[0], fr[2].decode(), json.loads(fr[3])
                blob = fr[4] if len(fr) > 4 else None
                validate(command, body, blob, "worker")
                return ident, command, body, blob
        return None

    def to_worker(ident, command, body, blob=None):
        frames = [ident, b"", command.encode(), json.dumps(body).encode()] + ([blob] if blob is not None else [])
        router.send_multipart(frames)

    spec = {"phi": 0.8, "rate": 0.01, "n": 64, "seed": 5, "run": {"strain_max": 1000, "strain_transient_min": 1,
                                                                   "rel_error": 1e-6}}
    token = os.urandom(16).hex()
    p = spawn("cxx")
    got = {"checkpoint": 0, "heartbeat-job": 0, "released": 0}
    sent_job = False
    stopped = False
    last_beat = 0.0
    deadline = time.time() + 60
    while time.time() < deadline and p.poll() is None:
        if time.time() - last_beat > 0.5 and sent_job:
            to_worker(ident, "heartbeat", {})
            last_beat = time.time()
        msg = from_worker(0.5)
        if msg is None:
            continue
        ident, command, body, blob = msg
        if command == "ready" and not sent_job:
            to_worker(ident, "job", {"job_id": "cxxjob", "attempt": 1, "lease_token": token, "spec": spec,
                                     "has_checkpoint": False, "lease_s": 30})
            sent_job = True
        if command in ("heartbeat", "checkpoint", "result", "released", "failed") and "job_id" in body:
            check(body.get("lease_token") == token, f"worker {command} echoes the lease token")
        if command == "heartbeat" and "job_id" in body:
            got["heartbeat-job"] += 1
        if command == "checkpoint":
            got["checkpoint"] += 1
            to_worker(ident, "ack", {"job_id": "cxxjob", "attempt": 1, "of": "checkpoint"})
        if got["checkpoint"] >= 2 and got["heartbeat-job"] >= 1 and not stopped:
            p.send_signal(signal.SIGTERM)  # stop: checkpoint, then released
            stopped = True
        if command == "released":
            got["released"] += 1
            to_worker(ident, "ack", {"job_id": "cxxjob", "attempt": 1, "of": "released"})
    p.wait(20)
    check(p.returncode == 0 and got["released"] == 1 and got["checkpoint"] >= 2 and got["heartbeat-job"] >= 1,
          f"B. the C++ worker ran, checkpointed, handed the job back and exited 0: {got}, rc {p.returncode}")

    # A short job to its result.
    short = dict(spec, run={"strain_max": 2, "strain_transient_min": 0.5})
    p = spawn("cxx2")
    result_seen = False
    deadline = time.time() + 60
    sent_job = False
    while time.time() < deadline and p.poll() is None:
        msg = from_worker(0.5)
        if msg is None:
            continue
        ident, command, body, blob = msg
        to_worker(ident, "heartbeat", {})
        if command == "ready" and not sent_job:
            to_worker(ident, "job", {"job_id": "cxxjob2", "attempt": 1, "lease_token": token, "spec": short,
                                     "has_checkpoint": False, "lease_s": 30})
            sent_job = True
        if command in ("checkpoint", "result"):
            check(body.get("lease_token") == token, f"worker {command} echoes the lease token")
            to_worker(ident, "ack", {"job_id": "cxxjob2", "attempt": 1, "of": command})
            if command == "result":
                result_seen = body
                p.send_signal(signal.SIGTERM)
    p.wait(20)
    check(result_seen, "B. the C++ worker delivered its result")
    final_state = (result_seen or {}).get("final_state", "")
    check(final_state.split("\n", 1)[0] == "64", "B. its result carries the final state, extended XYZ of 64 particles")

    # Warm starts from that final state: a good one runs from it (its strain
    # begins at the source's), one of another N is failed on receipt, naming
    # the field.
    p = spawn("cxx4")
    lines = final_state.split("\n")
    bad_state = "\n".join(["3", lines[1]] + lines[2:5]) + "\n" if len(lines) > 5 else "x"  # three of its particles
    jobs = [("warmgood", final_state), ("warmbad", bad_state)]
    answers = {}
    deadline = time.time() + 60
    while time.time() < deadline and p.poll() is None and len(answers) < 2:
        msg = from_worker(0.5)
        if msg is None:
            continue
        ident, command, body, blob = msg
        to_worker(ident, "heartbeat", {})
        if command == "ready" and jobs:
            job_id, state = jobs.pop(0)
            to_worker(ident, "job", {"job_id": job_id, "attempt": 1, "lease_token": token, "spec": short,
                                     "has_checkpoint": False, "lease_s": 30,
                                     "warm_start": {"source": "cxxjob2", "configuration": state}})
        if command in ("checkpoint", "result", "failed"):
            to_worker(ident, "ack", {"job_id": body["job_id"], "attempt": 1, "of": command})
            if command != "checkpoint":
                answers[body["job_id"]] = (command, body)
    p.send_signal(signal.SIGTERM)
    p.wait(20)
    while from_worker(0.3) is not None:  # what it sent before exiting: not for the next worker
        pass
    good = answers.get("warmgood", ("", {}))
    src_strain = result_seen["result"]["strain"] if result_seen else 0
    check(good[0] == "result" and good[1]["result"]["strain"] > src_strain + 1.9,
          f"B. a warm-started job runs from the configuration it was sent: {good[0]}, "
          f"strain {good[1].get('result', {}).get('strain')} after {src_strain}")
    bad = answers.get("warmbad", ("", {}))
    check(bad[0] == "failed" and bad[1]["reason"].startswith("job.warm_start.configuration: ") and
          "the job has n = 64" in bad[1]["reason"],
          f"B. a warm start that does not fit the job is failed on receipt with the field named: {bad}")

    # A scheduler of another protocol version.
    p = spawn("cxx3")
    msg = from_worker(10)
    check(msg is not None and msg[1] == "hello", "B. the worker says hello")
    if msg:
        to_worker(msg[0], "nack", {"of": "hello", "reason": "hello.version: this scheduler speaks protocol 7 (got 1)",
                                   "versions": [7]})
    try:
        p.wait(10)
    except subprocess.TimeoutExpired:
        pass
    check(p.returncode == 3, f"B. the worker exits 3 on a version refusal (rc {p.returncode})")
    log3 = open(os.path.join(tmp, "cxx3.log"), "rb").read()
    check(b"protocol version" in log3 and b"speaks 7" in log3, "B. and logs the versions the scheduler speaks")
    for command in ("hello", "ready", "heartbeat", "checkpoint", "result", "released", "failed"):
        check(seen.get("worker:" + command, 0) > 0, f"B. the worker's {command} was seen and validated")
    for command in ("job", "ack", "nack", "cancel", "heartbeat"):
        check(seen.get("scheduler:" + command, 0) > 0, f"A. the scheduler's {command} was seen and validated")
finally:
    for ch in children:
        if ch.poll() is None:
            ch.kill()
            ch.wait()
    if failures:
        print(f"--- serve log ({tmp}/serve.log) ---")
        try:
            sys.stdout.write(open(os.path.join(tmp, "serve.log"), errors="replace").read()[-4000:])
        except OSError:
            pass
    else:
        subprocess.run(["rm", "-rf", tmp])

print(f"{len(failures)} failures; messages validated: {sum(seen.values())}")
sys.exit(1 if failures else 0)
