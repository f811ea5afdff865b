#!/usr/bin/env python3
"""Pools sets of runs of one point, each the same way, on the seeds the first set has
(docs/accuracy.md, "the planned rule in a sweep"): the mean of the run means with the
scatter over its square root, chi^2 of the runs about that mean with their own errors,
each run against the mean of the others with both errors (<z^2>, coverage, as in
tests/validation/test_error_calibration.cpp), and the maximum-likelihood spread L of the
run means beyond their own errors (m_i ~ N(mu, e_i^2 + (L mu)^2), 68 % profile interval).

    cd docs/figures
    python3 pool_seed_sets.py phi079_rate1e-5_replicas_planned phi079_rate1e-5_replicas \\
        phi079_rate1e-5_replicas_fixed

Each argument is a folder of result JSON files (a report's data/ folder)."""
import glob
import json
import math
import statistics as st
import sys


def load(folder):
    runs = {}
    for path in glob.glob(folder + "/*.json"):
        r = json.load(open(path))
        if "sigma" in r.get("observables", {}):
            runs[r["job"]["seed"]] = r
    return runs


def level(m, e):
    mbar = sum(m) / len(m)

    def nll(L):
        w = [1.0 / (ei * ei + (L * mbar) ** 2) for ei in e]
        mu = sum(wi * mi for wi, mi in zip(w, m)) / sum(w)
        return 0.5 * sum(wi * (mi - mu) ** 2 - math.log(wi) for wi, mi in zip(w, m))

    grid = [i * 0.001 for i in range(400)]
    vals = [nll(L) for L in grid]
    k = min(range(len(grid)), key=lambda i: vals[i])
    inside = [grid[i] for i in range(len(grid)) if vals[i] - vals[k] <= 0.5]
    return grid[k], min(inside), max(inside)


def summary(name, runs, seeds):
    m = [runs[s]["observables"]["sigma"]["mean"] for s in seeds]
    e = [runs[s]["observables"]["sigma"]["stderr"] for s in seeds]
    k = len(m)
    mean, sd = sum(m) / k, st.stdev(m)
    chi2 = sum(((mi - mean) / ei) ** 2 for mi, ei in zip(m, e))
    se2 = sum(x * x for x in e)
    z2 = cov = 0.0
    for mi, ei in zip(m, e):
        others = (sum(m) - mi) / (k - 1)
        sdd = math.sqrt(ei * ei + (se2 - ei * ei) / (k - 1) ** 2)
        z2 += ((mi - others) / sdd) ** 2
        cov += abs(mi - others) <= sdd
    steady = st.mean(runs[s]["strain"] - runs[s]["steady_state_strain"] for s in seeds)
    statuses = {}
    for s in seeds:
        statuses[runs[s]["status"]] = statuses.get(runs[s]["status"], 0) + 1
    L = level(m, e)
    print(f"{name}: {k} runs {statuses}, steady strain {steady:.2f} each")
    print(f"  pooled sigma {mean:.4g} +- {sd / math.sqrt(k) / mean * 100:.1f} %, scatter {sd / mean * 100:.1f} %, "
          f"own error (median) {st.median(ei / mi for ei, mi in zip(e, m)) * 100:.1f} %")
    print(f"  chi^2 {chi2:.1f} on {k - 1}; each against the others: <z^2> {z2 / k:.2f}, coverage {cov / k:.2f}; "
          f"level L {L[0] * 100:.0f} % ({L[1] * 100:.0f} - {L[2] * 100:.0f})")


def main():
    sets = [(folder, load(folder)) for folder in sys.argv[1:]]
    if not sets:
        sys.exit(__doc__)
    first = sets[0][1]
    seeds = sorted(s for s in first if all(s in runs for _, runs in sets))
    for name, runs in sets:
        summary(name, runs, seeds)
    for name, runs in sets[1:]:
        ref = st.mean(runs[s]["observables"]["sigma"]["mean"] for s in seeds)
        d = [(first[s]["observables"]["sigma"]["mean"] - runs[s]["observables"]["sigma"]["mean"]) / ref for s in seeds]
        print(f"{sets[0][0]} - {name}, paired by seed: {st.mean(d) * 100:+.1f} +- "
              f"{st.stdev(d) / math.sqrt(len(d)) * 100:.1f} %")


if __name__ == "__main__":
    main()
