#!/usr/bin/env python3
"""What the reproduction cost, against its plan, per phi and per rate.

    for g in examples/paper/[0-9]_*.json; do
      build/scheduler/rheosweep plan --grid $g --warm-start --workers 2 --format json > plan-$(basename $g)
    done
    examples/paper/cost.py docs/paper/data plan-*.json [--markdown]

Reads the result files of the data folder and the plans (`rheosweep plan
--format json`, the built-in prior: what was predicted before anything
ran), matches them by job id, and prints per (phi, rate) and in total: the
planned and the spent particle-steps (each result's steps x N), their ratio,
and the results' own wall time. Particle-steps are the machine-independent
measure of the work; wall times depend on what else the machine ran (a
worker sharing its core counts the whole wall time), so they bound the CPU
time from above.
"""
import glob
import json
import os
import sys
from collections import defaultdict


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    markdown = "--markdown" in sys.argv
    if len(args) < 2:
        sys.exit(__doc__.strip().split("\n\n")[1])
    folder, plans = args[0], args[1:]
    planned = {}
    for path in plans:
        with open(path) as f:
            for j in json.load(f)["jobs"]:
                planned[j["job_id"]] = j
    cells = defaultdict(lambda: {"plan": 0.0, "spent": 0.0, "wall": 0.0, "jobs": 0, "unplanned": 0})
    for path in sorted(glob.glob(os.path.join(folder, "*.json"))):
        with open(path) as f:
            r = json.load(f)
        if "job" not in r:
            continue
        job_id = os.path.splitext(os.path.basename(path))[0]
        j = r["job"]
        key = (j["phi"], j["rate"])
        c = cells[key]
        c["jobs"] += 1
        c["spent"] += r["steps"] * j["n"]
        c["wall"] += r.get("wall_s", 0.0)
        if job_id in planned:
            c["plan"] += planned[job_id]["particle_steps"]
        else:
            c["unplanned"] += 1

    def line(label, c):
        ratio = c["spent"] / c["plan"] if c["plan"] else float("nan")
        cols = [label, str(c["jobs"]), f"{c['plan']:.3g}", f"{c['spent']:.3g}", f"{ratio:.2f}", f"{c['wall'] / 3600:.2f}"]
        if c["unplanned"]:
            cols[1] += f" ({c['unplanned']} not in the plans)"
        return "| " + " | ".join(cols) + " |" if markdown else "  ".join(f"{x:>14}" for x in cols)

    def total(keys):
        t = {"plan": 0.0, "spent": 0.0, "wall": 0.0, "jobs": 0, "unplanned": 0}
        for k in keys:
            for f in t:
                t[f] += cells[k][f]
        return t

    head = ["", "jobs", "planned p-steps", "spent p-steps", "spent / plan", "wall h"]
    for title, groups in (("per phi", sorted({k[0] for k in cells})), ("per rate", sorted({k[1] for k in cells}, reverse=True))):
        print(f"\n{title}\n")
        if markdown:
            print("| " + " | ".join([title.split()[1]] + head[1:]) + " |")
            print("|" + " --- |" * len(head))
        else:
            print("  ".join(f"{x:>14}" for x in [title.split()[1]] + head[1:]))
        for g in groups:
            keys = [k for k in cells if (k[0] if title == "per phi" else k[1]) == g]
            print(line(f"{g:g}", total(keys)))
        print(line("all", total(list(cells))))


if __name__ == "__main__":
    main()
