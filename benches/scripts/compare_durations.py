#!/usr/bin/env python3
"""Motion durations of two `planar` binaries over the configs scenes.

Usage: python3 benches/scripts/compare_durations.py OLD_PLANAR NEW_PLANAR [SEEDS]

Plans every scene of configs/scenes/ that has a path with seeds 0..SEEDS
(default 10) with both binaries (`planar plan SCENE --seed S`) and prints,
per scene, the median motion duration (the last waypoint's t) and median
wall time of each, then the total motion time over all plans and the
ratio NEW / OLD. To compare against an older commit:

    git worktree add ../planar-old e538146
    (cd ../planar-old && cargo build --release -p planar-cli)
    cargo build --release -p planar-cli
    python3 benches/scripts/compare_durations.py \\
        ../planar-old/target/release/planar target/release/planar 10
"""

import json
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]


def run(binary, scene, seed, out):
    started = time.perf_counter()
    done = subprocess.run(
        [binary, "plan", str(scene), "--seed", str(seed), "--out", out],
        capture_output=True,
    )
    elapsed = time.perf_counter() - started
    if done.returncode != 0:
        return None, elapsed
    return json.load(open(out))["waypoints"][-1]["t"], elapsed


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    old, new = sys.argv[1], sys.argv[2]
    seeds = int(sys.argv[3]) if len(sys.argv) > 3 else 10
    totals = {"old": 0.0, "new": 0.0}
    print("| scene | old duration s | new duration s | old ms | new ms |")
    print("|---|---:|---:|---:|---:|")
    with tempfile.TemporaryDirectory() as tmp:
        out = str(pathlib.Path(tmp) / "plan.json")
        for scene in sorted((ROOT / "configs" / "scenes").glob("*.toml")):
            cells = {}
            for name, binary in (("old", old), ("new", new)):
                runs = [run(binary, scene, seed, out) for seed in range(seeds)]
                durations = [d for d, _ in runs if d is not None]
                if len(durations) != seeds:
                    cells = None
                    break
                totals[name] += sum(durations)
                cells[name] = (
                    statistics.median(durations),
                    statistics.median(t for _, t in runs) * 1e3,
                )
            if cells is None:
                continue
            print(
                f"| {scene.stem} | {cells['old'][0]:.3f} | {cells['new'][0]:.3f} | "
                f"{cells['old'][1]:.0f} | {cells['new'][1]:.0f} |",
                flush=True,
            )
    print(
        f"\nTotal motion time over all plans: {totals['new']:.2f} s new against "
        f"{totals['old']:.2f} s old ({totals['new'] / totals['old']:.3f}x)."
    )


if __name__ == "__main__":
    main()
