#!/usr/bin/env python3
"""The paper's quantitative claims, measured on a folder of result JSON files.

    examples/paper/claims.py docs/paper/data [--markdown]

Reads every result file (docs/result.md) that `rheosweep report` wrote into
its data/ folder, and prints, claim by claim, the numbers docs/paper.md sets
beside the paper's: each with its standard error and the conditions (N, phi,
rate) it comes from. It computes; it does not judge: the verdicts are in
docs/paper.md. Points that did not meet their error target count, and are
marked with '*' where a single point is quoted.
"""
import glob
import json
import math
import os
import sys
from collections import defaultdict


def load(folder):
    points = []
    for path in sorted(glob.glob(os.path.join(folder, "*.json"))):
        with open(path) as f:
            r = json.load(f)
        if "job" not in r or "observables" not in r:
            continue
        j = r["job"]
        points.append({
            "phi": j["phi"], "rate": j["rate"], "n": j.get("n", 10000),
            "mu": j.get("model", {}).get("mu", 1.0), "status": r.get("status"),
            "ok": bool(r.get("target_met")), "strain": r.get("strain"),
            "steady": r.get("steady_state_strain"),
            "obs": r["observables"], "fn": r.get("functions", {}), "notes": r.get("notes", {}),
        })
    return points


def val(p, k):
    e = p["obs"].get(k)
    if e is None or e.get("mean") is None or not math.isfinite(e["mean"]):
        return None
    return e["mean"], e.get("stderr", 0.0)


def fmt(x, err=None, digits=3):
    if x is None:
        return "-"
    s = f"{x:.{digits}g}"
    return s if err is None else f"{s} ± {err:.2g}"


def where(p):
    return f"N {p['n']}, φ {p['phi']}, γ̇ {p['rate']:g}" + ("" if p["ok"] else "*")


def slope(xs, ys):
    """Least-squares slope of log y on log x, with its standard error."""
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    n = len(lx)
    if n < 3:
        return None
    mx, my = sum(lx) / n, sum(ly) / n
    sxx = sum((a - mx) ** 2 for a in lx)
    if sxx == 0:
        return None
    b = sum((a - mx) * (c - my) for a, c in zip(lx, ly)) / sxx
    res = sum((c - my - b * (a - mx)) ** 2 for a, c in zip(lx, ly))
    return b, math.sqrt(res / (n - 2) / sxx)


def groups(points, mu=1.0):
    """(phi, N) -> points sorted by rate, friction mu only."""
    g = defaultdict(list)
    for p in points:
        if p["mu"] == mu:
            g[(p["phi"], p["n"])].append(p)
    for v in g.values():
        v.sort(key=lambda p: p["rate"])
    return dict(sorted(g.items()))


def claims(points):
    rows = []
    fr = groups(points, 1.0)
    f0 = groups(points, 0.0)

    # Flow curves: along increasing sigma, the longest run over which eta
    # rises by more than twice the combined error at each step (thickening),
    # and eta at the lowest and highest rate.
    def rising_run(ps):
        e = sorted((val(p, "sigma")[0], val(p, "eta"), p) for p in ps if val(p, "eta") and val(p, "sigma"))
        best, start = None, 0
        for k in range(1, len(e) + 1):
            up = k < len(e) and e[k][1][0] - e[k - 1][1][0] > 2 * math.hypot(e[k][1][1], e[k - 1][1][1])
            if not up:
                if k - 1 > start and (best is None or e[k - 1][1][0] / e[start][1][0] > best[2]):
                    best = (e[start], e[k - 1], e[k - 1][1][0] / e[start][1][0])
                start = k
        return e, best

    # The largest rise of eta between any two points in order of sigma, in
    # combined errors: a rise that the step-by-step run misses when the
    # points between have large errors.
    def largest_rise(e):
        best = None
        for i in range(len(e)):
            for j in range(i + 1, len(e)):
                d = e[j][1][0] - e[i][1][0]
                k = d / math.hypot(e[j][1][1], e[i][1][1])
                if d > 0 and (best is None or k > best[2]):
                    best = (e[i], e[j], k)
        return best

    for label, grp in (("flow curve", fr), ("flow curve, μ = 0", f0)):
        for (phi, n), ps in grp.items():
            e, run = rising_run(ps)
            if len(e) < 2:
                continue
            rise = largest_rise(e)
            lo = min(e, key=lambda t: t[2]["rate"])
            hi = max(e, key=lambda t: t[2]["rate"])
            text = f"η {fmt(*lo[1])} at γ̇ {lo[2]['rate']:g}, {fmt(*hi[1])} at γ̇ {hi[2]['rate']:g}; "
            if run:
                text += (f"η rises with σ from {fmt(run[0][0])} to {fmt(run[1][0])} "
                         f"(×{run[2]:.2f}, γ̇ {run[0][2]['rate']:g} to {run[1][2]['rate']:g})")
            else:
                text += "η nowhere rises with σ beyond 2 standard errors at each step"
            if rise is not None and rise[2] > 3:
                a, b, k = rise
                text += (f"; largest rise between two points: η {fmt(*a[1])} at σ {fmt(a[0])} (γ̇ {a[2]['rate']:g}) "
                         f"to {fmt(*b[1])} at σ {fmt(b[0])} (γ̇ {b[2]['rate']:g}), ×{b[1][0] / a[1][0]:.2f}, "
                         f"{k:.1f} combined errors")
            rows.append((label, f"N {n}, φ {phi}", text))

    # Finite size: eta at N = 1000 against N = 2500 where both ran (same phi,
    # rate, mu), apart in combined errors.
    by_point = defaultdict(dict)
    for p in points:
        if val(p, "eta"):
            by_point[(p["phi"], p["rate"], p["mu"])][p["n"]] = p
    for (phi, rate, mu), ns in sorted(by_point.items()):
        if 1000 in ns and 2500 in ns:
            a, b = val(ns[2500], "eta"), val(ns[1000], "eta")
            k = abs(a[0] - b[0]) / math.hypot(a[1], b[1]) if a[1] or b[1] else float("inf")
            rows.append(("finite size", f"φ {phi}, γ̇ {rate:g}, μ {mu:g}",
                         f"η {fmt(*a)} (N 2500{'' if ns[2500]['ok'] else '*'}), {fmt(*b)} "
                         f"(N 1000{'' if ns[1000]['ok'] else '*'}), {k:.1f} combined errors apart"))

    # Yield stress: sigma at the two lowest rates of the densest phi.
    if fr:
        (phi, n), ps = max(fr.items(), key=lambda kv: (kv[0][0], kv[0][1]))
        s = [(p, val(p, "sigma")) for p in ps if val(p, "sigma")][:3]
        rows.append(("yield stress", f"N {n}, φ {phi}",
                     "; ".join(f"σ {fmt(*v)} at γ̇ {p['rate']:g}" for p, v in s)))

    # mu_m over all frictional points, and over rates <= 1e-4.
    for label, keep in (("all rates", lambda p: True), ("γ̇ ≤ 1e-4", lambda p: p["rate"] <= 1e-4)):
        m = [(p, val(p, "mu_m")) for ps in fr.values() for p in ps if keep(p) and val(p, "mu_m")]
        if m:
            a = min(m, key=lambda t: t[1][0])
            b = max(m, key=lambda t: t[1][0])
            rows.append(("μ_m = σ/p", label, f"{fmt(*a[1])} ({where(a[0])}) to {fmt(*b[1])} ({where(b[0])}), "
                         f"{len(m)} points"))

    # Gamma_fric / Gamma against rate, per group.
    for (phi, n), ps in fr.items():
        r = [(p["rate"], val(p, "gamma_fric")[0] / val(p, "gamma_total")[0])
             for p in ps if val(p, "gamma_fric") and val(p, "gamma_total")]
        if len(r) >= 2:
            rows.append(("Γ_fric/Γ", f"N {n}, φ {phi}",
                         ", ".join(f"{v:.3f} at {x:g}" for x, v in r)))

    # delta_v against xi_v gdot; Gamma_i/(N gdot^2) against xi_v.
    dv, gv, gf = [], [], []
    for ps in fr.values():
        for p in ps:
            xi, d = val(p, "xi_v"), val(p, "delta_v")
            if not xi or xi[0] <= 0:
                continue
            if d:
                dv.append((p, d[0] / (xi[0] * p["rate"])))
            g = val(p, "gamma_visc")
            if g and g[0] > 0:
                gv.append((xi[0], g[0] / (p["n"] * p["rate"] ** 2), p["n"]))
            g = val(p, "gamma_fric")
            if g and g[0] > 0:
                gf.append((xi[0], g[0] / (p["n"] * p["rate"] ** 2), p["n"]))
    if dv:
        r = sorted(v for _, v in dv)
        rows.append(("δv/(ξ_v γ̇)", f"{len(dv)} points with a ξ_v fit",
                     f"median {r[len(r) // 2]:.2f}, range {r[0]:.2f} to {r[-1]:.2f}"))
    else:
        rows.append(("δv/(ξ_v γ̇)", "-", "no result has a ξ_v fit"))
    for name, pts in (("Γ_visc/(N γ̇²) ∝ ξ_v^a", gv), ("Γ_fric/(N γ̇²) ∝ ξ_v^a", gf)):
        for label, keep in (("all N", lambda n: True), ("N 2500", lambda n: n == 2500), ("N 1000", lambda n: n == 1000)):
            sel = [(x, y) for x, y, n in pts if keep(n)]
            s = slope([x for x, _ in sel], [y for _, y in sel]) if len(sel) >= 3 else None
            rows.append((name, f"{label}, {len(sel)} points", f"a = {s[0]:.2f} ± {s[1]:.2f}" if s else "fewer than 3 points"))

    # z at small stress and at the densest, slowest point; z spread across phi.
    zs = [(p, val(p, "z"), val(p, "sigma")) for ps in fr.values() for p in ps if val(p, "z") and val(p, "sigma")]
    if zs:
        a = min(zs, key=lambda t: t[2][0])
        b = max(zs, key=lambda t: t[1][0])
        rows.append(("z", "smallest σ / largest z",
                     f"z {fmt(*a[1])} at σ {fmt(a[2][0])} ({where(a[0])}); largest z {fmt(*b[1])} "
                     f"at σ {fmt(b[2][0])} ({where(b[0])})"))

    # z(sigma) across phi: per N, z of each phi interpolated (linear in log
    # sigma, between its own points, never extrapolated) at stresses that at
    # least two phi cover, and the spread of those z.
    for n in sorted({n for (_, n) in fr}):
        curves = {}
        for (phi, m), ps in fr.items():
            if m != n:
                continue
            pts = sorted((math.log10(val(p, "sigma")[0]), val(p, "z")[0]) for p in ps if val(p, "z") and val(p, "sigma"))
            if len(pts) >= 2:
                curves[phi] = pts

        def z_at(pts, ls):
            for (a, za), (b, zb) in zip(pts, pts[1:]):
                if a <= ls <= b and b > a:
                    return za + (zb - za) * (ls - a) / (b - a)
            return None

        parts = []
        for ls in (-6, -5.5, -5, -4.5, -4, -3.5, -3):
            zs = {phi: z_at(pts, ls) for phi, pts in curves.items()}
            zs = {phi: z for phi, z in zs.items() if z is not None}
            if len(zs) >= 2:
                parts.append(f"σ 1e{ls:g}: " + ", ".join(f"{z:.2f} (φ {phi})" for phi, z in sorted(zs.items()))
                             + f", spread {max(zs.values()) - min(zs.values()):.2f}")
        if parts:
            rows.append(("z(σ) across φ", f"N {n}", "; ".join(parts)))

    # P(q) at phi 0.7935: weight above q = 3 and the position of the peak, per rate.
    for (phi, n), ps in fr.items():
        if abs(phi - 0.7935) > 1e-9:
            continue
        parts = []
        for p in ps:
            f = p["fn"].get("P_q")
            if not f or not f.get("x"):
                continue
            x, y = f["x"], f["value"]
            w = sum(y) or 1.0
            peak = x[max(range(len(y)), key=lambda i: y[i])]
            above = sum(v for q, v in zip(x, y) if q >= 3.0) / w
            parts.append(f"γ̇ {p['rate']:g}: peak at q {peak:.1f}, weight at q ≥ 3 {above:.3f}")
        if parts:
            rows.append(("P(q)", f"N {n}, φ {phi}", "; ".join(parts)))

    # delta_v / delta_omega.
    r = [(p, val(p, "dv_over_domega")) for ps in fr.values() for p in ps if val(p, "dv_over_domega")]
    if r:
        v = sorted(x[1][0] for x in r)
        low = [x[1][0] for x in r if x[0]["rate"] <= 1e-4]
        rows.append(("δv/δω", f"{len(r)} points",
                     f"median {v[len(v) // 2]:.3f} d, range {v[0]:.3f} to {v[-1]:.3f}"
                     + (f"; at γ̇ ≤ 1e-4: {min(low):.3f} to {max(low):.3f}" if low else "")))

    # xi_omega / xi_v.
    r = [val(p, "xi_omega")[0] / val(p, "xi_v")[0] for ps in fr.values() for p in ps
         if val(p, "xi_omega") and val(p, "xi_v") and val(p, "xi_v")[0] > 0]
    rows.append(("ξ_ω/ξ_v", f"{len(r)} points with both fits",
                 f"median {sorted(r)[len(r) // 2]:.2f}, range {min(r):.2f} to {max(r):.2f}" if r else "no fits"))

    # C_omega at the contact distances 1.0, 1.2, 1.4.
    c = []
    for ps in fr.values():
        for p in ps:
            f = p["fn"].get("C_omega")
            if f and f.get("x"):
                near = [(v, e) for x, v, e in zip(f["x"], f["value"], f["err"]) if 0.9 < x < 1.5]
                if near:
                    c.append((p, min(near)))
    if c:
        a = min(c, key=lambda t: t[1][0])
        b = max(c, key=lambda t: t[1][0])
        rows.append(("C_ω(r) at contact", f"{len(c)} points",
                     f"most negative bin in r 0.9-1.5: {fmt(*a[1])} ({where(a[0])}) to {fmt(*b[1])} ({where(b[0])})"))

    # n_3/n_l across stress, per group; n_l against z/2 - 1.
    for (phi, n), ps in fr.items():
        r = [(val(p, "sigma")[0], val(p, "n3_over_nl")) for p in ps if val(p, "n3_over_nl") and val(p, "sigma")]
        if len(r) >= 2:
            lo, hi = min(r, key=lambda t: t[1][0]), max(r, key=lambda t: t[1][0])
            rows.append(("n_3/n_l", f"N {n}, φ {phi}",
                         f"{fmt(*lo[1])} at σ {fmt(lo[0])} to {fmt(*hi[1])} at σ {fmt(hi[0])} (×{hi[1][0] / lo[1][0]:.2f})"))
    d = []
    for ps in fr.values():
        for p in ps:
            nl, z = val(p, "n_loops"), val(p, "z")
            if nl and z:
                d.append((p, nl[0], z[0] / 2 - 1))
    if d:
        diff = sorted(a - b for _, a, b in d)
        rows.append(("n_l vs z/2 - 1", f"{len(d)} points",
                     f"n_l - (z/2 - 1) from {diff[0]:.3f} to {diff[-1]:.3f}, median {diff[len(diff) // 2]:.3f}"))
    return rows


def main():
    if len(sys.argv) < 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    points = load(sys.argv[1])
    if not points:
        print(f"claims.py: no result files in {sys.argv[1]}", file=sys.stderr)
        return 2
    md = "--markdown" in sys.argv
    if md:
        print("| quantity | conditions | measured |\n| --- | --- | --- |")
    for q, cond, text in claims(points):
        print(f"| {q} | {cond} | {text} |" if md else f"{q:24} {cond:28} {text}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
