#!/usr/bin/env bash
# `rheosweep report` on a real, tiny sweep (docs/report.md): `rheosweep run`
# of small jobs with every observable group, snapshots included, at two N and
# with a mu = 0 reference, some converged and some not; then the report.
# Checks: every figure kind of the paper is there; every PNG the index shows
# is valid (signature, CRCs, IDAT that decodes) with series colours in the
# plot area, every SVG well formed; the figure CSVs have a row per result and
# flag unconverged points exactly as the results say; series are split by N
# and mu and labelled; the caption names N, mu and the job counts; the
# snapshot pictures are in data/ and in the index; the report drawn again
# from its data/ folder alone (--from-results) has identical tables; and
# index.html opened in headless Chromium loads every image.
# Args: $1 source dir, $2 build dir. RHEO_REPORT_KEEP=DIR keeps the report.
set -euo pipefail
src=$(cd "${1:?source dir}" && pwd)
build=$(cd "${2:?build dir}" && pwd)
rheosweep=$build/scheduler/rheosweep
[[ -x $rheosweep ]] || { echo "FAIL: $rheosweep not built" >&2; exit 1; }
chromium=$(command -v chromium || command -v chromium-browser || true)
[[ -n $chromium ]] || { echo "FAIL: chromium not installed (deploy/install-deps.sh)" >&2; exit 1; }
base=$(mktemp -d /tmp/rheo-report.XXXXXX)
trap 'rm -rf "$base"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

db=$base/sweep.db
groups=flow,contacts,dissipation,velocities,correlations,connectivity,loops,snapshot
run() {
  timeout 180 "$rheosweep" run --db "$db" --sweep tiny --workers 2 \
    --variant --set run.strain_transient_min=0.2 --set observables=$groups "$@" >>"$base/run.log" 2>&1 ||
    { tail -n 20 "$base/run.log" >&2; fail "rheosweep run $* failed"; }
}
# N = 64 at two phi and two rates, strain 1: budget exhausted (open symbols).
run --phi 0.79,0.80 --rate 1e-2,2e-2 --set n=64 --set run.strain_max=1.0
# N = 256 at phi 0.80, long enough to converge at a loose target (at strain 28).
run --phi 0.80 --rate 2e-2 --set n=256 --set run.strain_max=40 --set run.rel_error=0.2
# N = 256 at phi 0.84, rate 1e-3: dense and slow enough for a fit of xi_v (0.5 d).
run --phi 0.84 --rate 1e-3 --set n=256 --set run.strain_max=2
# A frictionless reference at phi 0.80.
run --phi 0.80 --rate 2e-2 --set n=64 --set model.mu=0 --set run.strain_max=1.0

out=${RHEO_REPORT_KEEP:-$base/report}
timeout 120 "$rheosweep" report --db "$db" --sweep tiny --out "$out" >"$base/report.log" 2>&1 ||
  { cat "$base/report.log" >&2; fail "rheosweep report failed"; }
grep -q "7 finished results, 7 snapshot pictures" "$base/report.log" ||
  { cat "$base/report.log" >&2; fail "report did not use 7 results with 7 snapshots"; }

# Bad input: one-line errors, exit 2, nothing drawn.
expect_error() {
  local what=$1; shift
  local rc=0
  "$rheosweep" report "$@" >/dev/null 2>"$base/err" || rc=$?
  [[ $rc -eq 2 ]] || { cat "$base/err" >&2; fail "$what: exit $rc, expected 2"; }
  [[ $(wc -l <"$base/err") -eq 1 ]] || { cat "$base/err" >&2; fail "$what: error is not one line"; }
  echo "$what: $(cat "$base/err")"
}
expect_error "report of an unknown sweep" --db "$db" --sweep nosuch --out "$base/nosuch"
expect_error "report from a missing file" --from-results "$base/nosuch.json" --out "$base/nosuch"
echo '{"phi": 0.8}' >"$base/flat.json"
expect_error "report from a file that is not a result" --from-results "$base/flat.json" --out "$base/nosuch"
echo file >"$base/a-file"
expect_error "report into an --out that cannot be a directory" --db "$db" --sweep tiny --out "$base/a-file/report"
[[ ! -e $base/nosuch ]] || fail "a refused report wrote $base/nosuch"

# Again from the report's own data/ folder, without the store.
again=$base/again
timeout 120 "$rheosweep" report --from-results "$out/data" --sweep tiny --out "$again" >"$base/again.log" 2>&1 ||
  { cat "$base/again.log" >&2; fail "rheosweep report --from-results failed"; }

/usr/bin/python3 - "$out" "$again" <<'EOF'
import json, re, struct, sys, zlib, xml.etree.ElementTree as ET
from pathlib import Path

out, again = Path(sys.argv[1]), Path(sys.argv[2])

def png_pixels(path, enough=None):
    """Decodes an 8-bit RGB/RGBA non-interlaced PNG (what pngcairo writes),
    row by row; stops early once enough(pixels, width) says so."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path.name}: no PNG signature"
    pos, idat, ihdr = 8, b"", None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        crc = struct.unpack(">I", data[pos + 8 + n:pos + 12 + n])[0]
        assert zlib.crc32(kind + body) == crc, f"{path.name}: bad CRC in {kind}"
        if kind == b"IHDR": ihdr = struct.unpack(">IIBBBBB", body)
        if kind == b"IDAT": idat += body
        pos += 12 + n
    w, h, depth, ctype, _, _, interlace = ihdr
    assert depth == 8 and ctype in (2, 6) and interlace == 0, f"{path.name}: unexpected format {ihdr}"
    bpp = 3 if ctype == 2 else 4
    raw, stride, prev, px = zlib.decompress(idat), w * bpp, bytearray(w * bpp), []
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c; pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        px.extend(tuple(line[i:i + 3]) for i in range(0, stride, bpp))
        prev = line
        if enough and enough(px, w):
            break
    return w, h, px

def saturated(px, w):
    """Pixels of a series colour inside the plot area: the left 60 % of the
    image (the key, with its colour samples, sits outside on the right).
    Axes, grid, text and background are grey; series colours are saturated."""
    return sum(1 for k, (r, g, b) in enumerate(px) if k % w < 0.6 * w and max(r, g, b) - min(r, g, b) > 60)

index = (out / "index.html").read_text()
figures = re.findall(r'<img src="([^"/]+)\.png"', index)
for kind in ("flow_curve", "gamma_fric", "dv_xi", "dissipation_xi", "z_sigma", "dv_domega", "c_absomega",
             "c_omega", "loops_sigma"):
    assert kind in figures, f"{kind} missing from the report: every result has its data"
assert any(f.startswith("p_q_phi0.8") for f in figures), "no P(q) figure at phi 0.8"
for name in figures:
    w, h, px = png_pixels(out / f"{name}.png", lambda px, w: len(px) % (16 * w) == 0 and saturated(px, w) > 50)
    colours, series_px = set(px), saturated(px, w)
    assert len(colours) > 1, f"{name}.png is blank (one colour)"
    assert series_px > 50, f"{name}.png has no data drawn ({series_px} series-colour pixels in the plot area)"
    svg = ET.parse(out / f"{name}.svg").getroot()
    assert svg.tag.endswith("svg"), f"{name}.svg: root is {svg.tag}"
    paths = sum(1 for e in svg.iter() if e.tag.split("}")[-1] in ("path", "polyline", "line"))
    assert paths > 10, f"{name}.svg draws only {paths} paths"
    assert f'href="{name}.svg"' in index, f"index.html does not link {name}.svg"
    print(f"{name}: png {w}x{h}, svg {paths} paths")
skipped = re.findall(r'Skipped: ([^<]+)', index)
print(f"{len(figures)} figures, {len(skipped)} skipped: {skipped}")

# The results as stored (the report's data/ copies them): status per job, N and mu.
statuses = {}
for f in (out / "data").glob("*.json"):
    r = json.loads(f.read_text())
    statuses[(r["job"]["phi"], r["job"]["rate"], r["job"]["n"], r["job"]["model"]["mu"])] = r["status"]
assert len(statuses) == 7, statuses
assert "converged" in statuses.values() and "budget_exhausted" in statuses.values(), statuses

rows = (out / "results.csv").read_text().strip().splitlines()
assert len(rows) == 1 + 7, f"results.csv has {len(rows) - 1} rows, expected 7"
lines = (out / "flow_curve.csv").read_text().strip().splitlines()
assert lines[0] == "series,job_id,sigma,sigma_err,eta,eta_err,converged", lines[0]
assert len(lines) == 1 + 7, f"flow_curve.csv has {len(lines) - 1} rows, expected 7"
for line in lines[1:]:
    key, job, *_, converged = line.split(",")
    phi, n, mu = (float(v.split("=")[1]) for v in key.split(";"))
    rate = next(float(r.split(",")[2]) for r in rows[1:] if r.split(",")[0] == job)
    want = statuses[(phi, rate, int(n), mu)]
    assert converged == ("1" if want == "converged" else "0"), f"{line}: result says {want}"
series = {l.split(",")[0] for l in lines[1:]}
assert series == {"phi=0.79;n=64;mu=1", "phi=0.8;n=64;mu=1", "phi=0.8;n=256;mu=1", "phi=0.8;n=64;mu=0",
                  "phi=0.84;n=256;mu=1"}, series

# Legends and caption: N and mu named, phi with three decimals, units, the legend entry of open symbols.
gp = (out / "gnuplot" / "flow_curve.gp").read_text()
for text in ("φ = 0.800, N = 256, μ = 1", "φ = 0.790, N = 64, μ = 1", "φ = 0.800, N = 64, μ = 0",
             "open: not converged", "N = 64, 256;  μ = 0, 1", "budget exhausted", "(k_n t_0)", "σ (k_n)"):
    assert text in gp, f"flow_curve.gp lacks {text!r}"
assert "N = 64, 256" in index and "budget exhausted" in index, "index.html caption lacks N or the counts"

# Snapshots: one per job, copied to data/, shown in the index.
snaps = re.findall(r'<img src="(data/[0-9a-f]{64}\.snapshot\.png)"', index)
assert len(snaps) == 7, f"index shows {len(snaps)} snapshots, expected 7"
for s in snaps:
    w, h, px = png_pixels(out / s, lambda px, w: len(px) > 50 * w)
    assert w >= 600, f"{s}: {w} px wide"
    assert (out / s).with_suffix(".svg").exists(), f"{s}: no SVG beside it"
assert len(list((out / "data").glob("*.json"))) == 7, "data/ does not hold the 7 results"

# The report from data/ alone: the same tables, byte for byte, and the same figures and snapshots.
for csv in sorted(out.glob("*.csv")):
    assert (again / csv.name).read_bytes() == csv.read_bytes(), f"--from-results: {csv.name} differs"
again_index = (again / "index.html").read_text()
assert re.findall(r'<img src="([^"]+)"', again_index) == re.findall(r'<img src="([^"]+)"', index), \
    "--from-results: index shows other images"
print("results.csv, figure tables and images identical from --from-results data/")
EOF

# index.html in a real browser: a copy of the page records, once everything
# has loaded, the natural width of every image; --dump-dom prints the result.
cp "$out/index.html" "$out/browser_check.html"
cat >>"$out/browser_check.html" <<'EOF'
<script>
window.addEventListener("load", () => {
  const rows = Array.from(document.images).map(i => i.naturalWidth + " " + i.getAttribute("src"));
  const pre = document.createElement("pre");
  pre.id = "image-check";
  pre.textContent = "IMAGES " + rows.length + "\n" + rows.join("\n") + "\nEND";
  document.body.appendChild(pre);
});
</script>
EOF
profile=$base/chromium-profile
mkdir -p "$profile"
timeout 120 "$chromium" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync --user-data-dir="$profile" \
  --virtual-time-budget=10000 --dump-dom "file://$out/browser_check.html" >"$base/dom.html" 2>"$base/chromium.log" ||
  { tail -n 20 "$base/chromium.log" >&2; fail "chromium failed"; }
/usr/bin/python3 - "$base/dom.html" <<'EOF'
import html, re, sys
dom = open(sys.argv[1]).read()
m = re.search(r"IMAGES (\d+)\n(.*?)\nEND", html.unescape(dom), re.S)
assert m, "chromium's DOM has no image check (the page's script did not run)"
count, rows = int(m.group(1)), m.group(2).splitlines()
assert count == len(rows) and count >= 10, f"{count} images in the page"
broken = [r for r in rows if r.split(" ", 1)[0] == "0"]
assert not broken, f"images that did not load in chromium: {broken}"
print(f"chromium: all {count} images loaded, e.g. {rows[0]}")
EOF
if [[ -n ${RHEO_REPORT_KEEP:-} ]]; then
  timeout 120 "$chromium" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync --user-data-dir="$profile" \
    --window-size=1100,4000 --screenshot="$out/index_screenshot.png" "file://$out/index.html" 2>/dev/null || true
fi
rm -f "$out/browser_check.html"
echo "PASS: report rendered from a real sweep, redrawn from its data, every image loaded in chromium"
