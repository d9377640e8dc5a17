#!/usr/bin/env python3
"""`planar ik` throughput on one core and on all cores.

Usage: python3 benches/scripts/ik_throughput.py [ROWS] [REPEATS]

For the paper robot, the 7-joint arm with tight asymmetric limits and the
12-joint snake (configs/robots/: paper-5dof, redundant-7r, snake-12), writes
ROWS (default 200,000) reachable pose targets (FK of uniform within-limit
joint vectors, seed 1, six decimals), runs the release binary
`target/release/planar ik ROBOT --targets FILE --out OUT` on one core
(the whole process pinned to core 0 by `taskset`, RAYON_NUM_THREADS=1) and
on every core, best of REPEATS (default 3) runs each, checks that both
outputs are byte-identical, and prints rows per second and the ratio. With
taskset and two cores or more it also runs two one-core runs at once, each
pinned to its own core, and prints their combined rate over one run's: what
the machine gives two independent workers, the ceiling of the ratio.
Build first: `cargo build --release -p planar-cli`. PLANAR_BIN=PATH times
another binary (an older build) instead.
"""

import math
import os
import pathlib
import random
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib

ROOT = pathlib.Path(__file__).resolve().parents[2]
PLANAR = pathlib.Path(os.environ.get("PLANAR_BIN", ROOT / "target" / "release" / "planar"))
TASKSET = shutil.which("taskset")
ROBOTS = ["paper-5dof", "redundant-7r", "snake-12"]


def targets(robot_file, rows, out):
    robot = tomllib.loads(robot_file.read_text())
    bx, by, bdeg = robot.get("base", [0.0, 0.0, 0.0])
    joints = robot["joints"]
    rng = random.Random(1)
    with open(out, "w") as f:
        f.write("x,y,phi_deg\n")
        for _ in range(rows):
            c, x, y = math.radians(bdeg), bx, by
            for j in joints:
                lo, hi = j["limits_deg"]
                c += math.radians(rng.uniform(lo, hi))
                x += j["link"] * math.cos(c)
                y += j["link"] * math.sin(c)
            f.write(f"{x:.6f},{y:.6f},{math.degrees(c):.6f}\n")


def best_time(robot_file, target_file, out, threads, repeats):
    env = dict(os.environ)
    if threads:
        env["RAYON_NUM_THREADS"] = str(threads)
    else:
        env.pop("RAYON_NUM_THREADS", None)
    command = [str(PLANAR), "ik", str(robot_file), "--targets", str(target_file), "--out", str(out)]
    if threads == 1 and TASKSET:
        command = [TASKSET, "-c", "0"] + command
    best = math.inf
    for _ in range(repeats):
        started = time.perf_counter()
        subprocess.run(command, check=True, env=env)
        best = min(best, time.perf_counter() - started)
    return best


def best_pair_time(robot_file, target_file, tmp, repeats):
    """Best wall time of two one-core runs at once, each pinned to its own
    core (0 and 1): what the machine gives two independent workers."""
    env = dict(os.environ, RAYON_NUM_THREADS="1")
    best = math.inf
    for _ in range(repeats):
        started = time.perf_counter()
        runs = [
            subprocess.Popen([TASKSET, "-c", str(core), str(PLANAR), "ik", str(robot_file),
                              "--targets", str(target_file), "--out", str(tmp / f"pair{core}.csv")],
                             env=env)
            for core in (0, 1)
        ]
        if any(run.wait() != 0 for run in runs):
            sys.exit("a paired run failed")
        best = min(best, time.perf_counter() - started)
    return best


def main():
    rows = int(sys.argv[1]) if len(sys.argv) > 1 else 200_000
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    cores = os.cpu_count()
    pinned = "pinned by taskset" if TASKSET else "RAYON_NUM_THREADS=1, not pinned (no taskset)"
    print(f"{rows} pose targets, best of {repeats}, {cores} cores; one core: {pinned}.\n")
    pair = TASKSET is not None and cores >= 2
    if pair:
        print("| robot | one core, rows/s | all cores, rows/s | ratio | two one-core runs at once |")
        print("|---|---:|---:|---:|---:|")
    else:
        print("| robot | one core, rows/s | all cores, rows/s | ratio |")
        print("|---|---:|---:|---:|")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        for name in ROBOTS:
            robot_file = ROOT / "configs" / "robots" / f"{name}.toml"
            target_file = tmp / f"{name}.csv"
            targets(robot_file, rows, target_file)
            one = best_time(robot_file, target_file, tmp / "one.csv", 1, repeats)
            every = best_time(robot_file, target_file, tmp / "all.csv", 0, repeats)
            if (tmp / "one.csv").read_bytes() != (tmp / "all.csv").read_bytes():
                sys.exit(f"{name}: the outputs differ between thread counts")
            row = f"| {name} | {rows / one:,.0f} | {rows / every:,.0f} | {one / every:.2f}x |"
            if pair:
                # Rows per second of both together over one alone: the
                # machine's own ceiling for two workers.
                both = best_pair_time(robot_file, target_file, tmp, repeats)
                row += f" {2 * one / both:.2f}x |"
            print(row, flush=True)


if __name__ == "__main__":
    main()
