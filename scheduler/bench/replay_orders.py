#!/usr/bin/env python3
"""Replays two finished runs of one grid (scheduler/bench/sweep_cost.sh: one in
rate order, one in lpt order) on K workers with the job times each run
measured, in both orders: the makespan each order gives at equal job times,
which a loaded machine's run-to-run speed changes hide in the raw wall times.

    replay_orders.py RATE.db LPT.db [K]

Greedy list scheduling as the broker does it (a free worker takes the next
job); the rate order is the queue index's (rate high to low, then phi), the
lpt order is the lease order the lpt run's broker followed (its events).
"""
import sqlite3
import sys


def job_times(db):
    c = sqlite3.connect(db)
    return {(p, r): w for p, r, w in c.execute("SELECT j.phi, j.rate, r.wall_s FROM jobs j JOIN results r ON r.job_id = j.id")}


def lease_order(db):
    c = sqlite3.connect(db)
    return [(p, r) for p, r in c.execute(
        "SELECT j.phi, j.rate FROM events e JOIN jobs j ON j.id = e.job_id WHERE e.kind = 'lease' ORDER BY e.seq")]


def play(order, times, workers):
    free = [0.0] * workers
    for k in order:
        w = free.index(min(free))
        free[w] += times[k]
    return max(free)


rate_db, lpt_db = sys.argv[1], sys.argv[2]
k = int(sys.argv[3]) if len(sys.argv) > 3 else 2
a, b = job_times(rate_db), job_times(lpt_db)
mean = {key: 0.5 * (a[key] + b[key]) for key in a}
rate_order = sorted(a, key=lambda key: (-key[1], key[0]))
lpt_order = lease_order(lpt_db)
print("sum of job wall times: rate run %.1f s, lpt run %.1f s" % (sum(a.values()), sum(b.values())))
for name, t in (("rate run's job times", a), ("lpt run's job times", b), ("their mean", mean)):
    r, l = play(rate_order, t, k), play(lpt_order, t, k)
    print("%s: rate order %.1f s, lpt order %.1f s, rate / lpt %.2f" % (name, r, l, r / l))
