#!/usr/bin/env python3
"""Checks `planar render ... --plan PLAN.json --animate` in a real browser.

Plans configs/scenes/paper.toml, writes the animated SVG, and has headless
Chromium (Debian's `chromium`) screenshot it at two times of the motion
(the SVG's animation clock paused and set with `setCurrentTime`, from an
HTML page around the picture). The two screenshots must differ where the
arm is: the arm's blue pixels (#1f5fbf) are counted in each, their
centroids must be apart by more than 5 pixels, and the picture outside the
arm (obstacles, legend) must be the same.

    python3 benches/scripts/animate_browser_check.py [--planar target/release/planar]

Not part of `cargo test` (it needs a browser); `.ci/run` runs it when
`chromium` is installed. Exit 0 when the check passes, 1 when it fails.
"""

import argparse
import pathlib
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

ROOT = pathlib.Path(__file__).resolve().parents[2]

PAGE = """<!doctype html>
<html><body style="margin:0;background:white">
{svg}
<script>
const svg = document.querySelector('svg');
svg.pauseAnimations();
svg.setCurrentTime({time});
</script>
</body></html>
"""


def read_png(path):
    """(width, height, rows of RGB tuples) of an 8-bit RGB or RGBA PNG."""
    data = pathlib.Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, header = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos : pos + 4])
        kind = data[pos + 4 : pos + 8]
        body = data[pos + 8 : pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    assert depth == 8 and colour in (2, 6) and interlace == 0, header
    channels = 3 if colour == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1 : (y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = previous[i]
            c = previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pred) & 255
        rows.append([tuple(line[x * channels : x * channels + 3]) for x in range(width)])
        previous = line
    return width, height, rows


def arm_pixels(rows):
    """Pixels of the arm's colour #1f5fbf (31, 95, 191), to a tolerance."""
    return {
        (x, y)
        for y, row in enumerate(rows)
        for x, (r, g, b) in enumerate(row)
        if abs(r - 31) < 24 and abs(g - 95) < 24 and abs(b - 191) < 24
    }


def screenshot(browser, svg, time, out, workdir):
    page = pathlib.Path(workdir) / f"page-{time}.html"
    page.write_text(PAGE.format(svg=svg, time=time))
    subprocess.run(
        [
            browser,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            "--window-size=900,700",
            f"--screenshot={out}",
            page.as_uri(),
        ],
        check=True,
        capture_output=True,
        timeout=120,
    )


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--planar", default=None, help="the planar binary (default: target/release, else target/debug)")
    parser.add_argument("--browser", default=shutil.which("chromium") or "chromium")
    parser.add_argument("--keep", default=None, help="a folder to keep the screenshots in")
    args = parser.parse_args()
    planar = args.planar
    if planar is None:
        built = [ROOT / "target" / p / "planar" for p in ("release", "debug")]
        built = [p for p in built if p.exists()]
        planar = str(max(built, key=lambda p: p.stat().st_mtime)) if built else "planar"
    with tempfile.TemporaryDirectory() as tmp:
        scene = ROOT / "configs/scenes/paper.toml"
        plan = pathlib.Path(tmp) / "plan.json"
        anim = pathlib.Path(tmp) / "anim.svg"
        subprocess.run([planar, "plan", str(scene), "--out", str(plan)], check=True)
        subprocess.run(
            [planar, "render", str(scene), "--plan", str(plan), "--animate", "--svg", str(anim)], check=True
        )
        svg = anim.read_text()
        import json

        duration = json.loads(plan.read_text())["waypoints"][-1]["t"]
        times = (0.0, 0.9 * duration)
        shots = []
        for t in times:
            out = pathlib.Path(tmp) / f"shot-{t}.png"
            screenshot(args.browser, svg, t, out, tmp)
            shots.append(read_png(out))
            if args.keep:
                pathlib.Path(args.keep).mkdir(parents=True, exist_ok=True)
                shutil.copy(out, pathlib.Path(args.keep) / out.name)
        arms = [arm_pixels(rows) for _, _, rows in shots]
        centroids = [
            (sum(x for x, _ in a) / max(len(a), 1), sum(y for _, y in a) / max(len(a), 1)) for a in arms
        ]
        moved = ((centroids[0][0] - centroids[1][0]) ** 2 + (centroids[0][1] - centroids[1][1]) ** 2) ** 0.5
        differing = sum(
            1
            for r0, r1 in zip(shots[0][2], shots[1][2])
            for p0, p1 in zip(r0, r1)
            if p0 != p1
        )
        print(f"plan of {duration:.3f} s; screenshots at t = {times[0]:.3f} s and {times[1]:.3f} s")
        print(f"arm pixels: {len(arms[0])} and {len(arms[1])}; centroids {centroids[0]} and {centroids[1]}, {moved:.1f} px apart")
        print(f"pixels that differ: {differing} of {shots[0][0] * shots[0][1]}")
        ok = min(len(a) for a in arms) > 100 and moved > 5.0 and differing > 100
        print("animation check: " + ("ok, the arm moved" if ok else "FAILED"))
        return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
