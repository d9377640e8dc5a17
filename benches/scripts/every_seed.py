#!/usr/bin/env python3
"""Issue 20's "every seed" target: how many seeds `planar plan` solves.

Usage: python3 benches/scripts/every_seed.py [SEEDS] [SCENE...]

Runs `target/release/planar plan configs/scenes/SCENE.toml --seed S` for
S = 0..SEEDS (default 20) at its default budget (5 s), one plan at a time,
on the self-collision chains of issue 20 (or the scenes named), and prints
a Markdown table: solved (exit 0 with "status": "ok"), the median and the
slowest wall time of the solved plans, the median CPU time (user + system)
of all plans, and the seeds that failed with their status. Build `planar`
first: `cargo build --release -p planar-cli`. Wall times depend on the
machine's load; a plan's answer does not (its budgets count work, the
clock only cancels), except a plan that the 5 s clock cancels.
"""

import json
import os
import pathlib
import resource
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
PLANAR = pathlib.Path(os.environ.get("PLANAR_BIN", ROOT / "target" / "release" / "planar"))
SCENES = ["horn-10-self", "horn-15-self", "horn-20-self", "horn-25-self", "horn-30-self",
          "horn-20-continuous", "horn-30-continuous", "corridor-10-self", "corridor-20-self",
          "constricted-10-self", "constricted-20-self"]


def plan(scene, seed, out):
    """(status, wall s, CPU s) of one `planar plan`."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    done = subprocess.run([str(PLANAR), "plan", str(scene), "--seed", str(seed), "--out", str(out)],
                          capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    status = f"exit {done.returncode}"
    if out.exists():
        try:
            status = json.loads(out.read_text()).get("status", status)
        except ValueError:
            pass
        out.unlink()
    return status, wall, cpu


def main():
    args = sys.argv[1:]
    seeds = int(args.pop(0)) if args and args[0].isdigit() else 20
    names = args or SCENES
    if not PLANAR.exists():
        sys.exit(f"every_seed: {PLANAR} missing (cargo build --release -p planar-cli)")
    print(f"`planar plan SCENE --seed S`, S = 0..{seeds}, default budget, one plan at a time "
          f"({os.cpu_count()} cores, 1-minute load average {os.getloadavg()[0]:.1f} at the start)")
    print()
    print("| scene | solved | median wall s | slowest wall s | median CPU s | failed seeds |")
    print("|---|---:|---:|---:|---:|---|")
    with tempfile.TemporaryDirectory() as tmp:
        out = pathlib.Path(tmp) / "plan.json"
        for name in names:
            scene = ROOT / "configs" / "scenes" / f"{name}.toml"
            if not scene.exists():
                sys.exit(f"every_seed: {scene} missing")
            runs = [plan(scene, s, out) for s in range(seeds)]
            ok = [wall for status, wall, _ in runs if status == "ok"]
            failed = ", ".join(f"{s} ({status})" for s, (status, _, _) in enumerate(runs)
                               if status != "ok") or "-"
            median = f"{statistics.median(ok):.2f}" if ok else "-"
            slowest = f"{max(ok):.2f}" if ok else "-"
            cpu = statistics.median(c for _, _, c in runs)
            print(f"| {name} | {len(ok)}/{seeds} | {median} | {slowest} | {cpu:.2f} | {failed} |",
                  flush=True)


if __name__ == "__main__":
    main()
