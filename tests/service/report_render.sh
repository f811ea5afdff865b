#!/usr/bin/env bash
# `rheosweep report` on a real, tiny sweep: `rheosweep run` of a 2 x 2 grid
# of small jobs with every observable group, then the report. Checks that
# every figure the index lists exists as a valid PNG (signature, IHDR, IDAT
# that decodes) and SVG (well-formed XML, <svg> root), that no PNG is blank
# (a figure with data has pixels of the series colours, which are saturated;
# axes, text and background are grey), that the CSV tables have a row per
# point. (Skipping a figure without data is tested in unit/test_report_figures.)
# Args: $1 source dir, $2 build dir.
set -euo pipefail
src=$(cd "${1:?source dir}" && pwd)
build=$(cd "${2:?build dir}" && pwd)
rheosweep=$build/scheduler/rheosweep
[[ -x $rheosweep ]] || { echo "FAIL: $rheosweep not built" >&2; exit 1; }
base=$(mktemp -d /tmp/rheo-report.XXXXXX)
trap 'rm -rf "$base"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

db=$base/sweep.db
timeout 120 "$rheosweep" run --db "$db" --sweep tiny --phi 0.79,0.80 --rate 1e-2,2e-2 --workers 2 \
  --set n=64 --set run.strain_max=1.0 --set run.strain_transient_min=0.2 \
  --set observables=flow,contacts,dissipation,velocities,correlations,connectivity,loops \
  >"$base/run.log" 2>&1 || { tail -n 20 "$base/run.log" >&2; fail "rheosweep run failed"; }

out=${RHEO_REPORT_KEEP:-$base/report}
timeout 60 "$rheosweep" report --db "$db" --sweep tiny --out "$out" >"$base/report.log" 2>&1 ||
  { cat "$base/report.log" >&2; fail "rheosweep report failed"; }

# An unknown sweep is a one-line error, not an empty report.
if "$rheosweep" report --db "$db" --sweep nosuch --out "$base/nosuch" 2>"$base/nosuch.err"; then
  fail "report of an unknown sweep succeeded"
fi
[[ $(wc -l <"$base/nosuch.err") -eq 1 ]] || { cat "$base/nosuch.err" >&2; fail "error is not one line"; }

/usr/bin/python3 - "$out" <<'EOF'
import re, struct, sys, zlib, xml.etree.ElementTree as ET
from pathlib import Path

out = Path(sys.argv[1])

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
    """Pixels of a series colour inside the plot area: the left 70 % of the
    image (the key, with its colour samples, sits outside on the right).
    Axes, grid, text and background are grey; series colours are saturated."""
    return sum(1 for k, (r, g, b) in enumerate(px) if k % w < 0.7 * w and max(r, g, b) - min(r, g, b) > 60)

index = (out / "index.html").read_text()
figures = re.findall(r'<img src="([^"]+)\.png"', index)
assert figures, "index.html shows no figure"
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
    print(f"{name}: png {w}x{h}, {len(colours)} colours and {series_px} series pixels in the first {len(px) // w} rows; svg {paths} paths")

rows = (out / "results.csv").read_text().strip().splitlines()
assert len(rows) == 1 + 4, f"results.csv has {len(rows) - 1} rows, expected 4 points"
assert "sigma_err" in rows[0], "results.csv has no sigma_err column"
for fig in ("flow_curve", "z_sigma", "gamma_fric"):
    assert fig in figures, f"{fig} missing from the report: every result has its data"
    lines = (out / f"{fig}.csv").read_text().strip().splitlines()
    assert len(lines) == 1 + 4, f"{fig}.csv has {len(lines) - 1} rows, expected 4"
skipped = re.findall(r'Skipped: ([^<]+)', index)
print(f"{len(figures)} figures, {len(skipped)} skipped: {skipped}")
EOF
echo "PASS: report rendered from a real sweep"
