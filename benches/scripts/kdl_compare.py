#!/usr/bin/env python3
"""`planar ik` against Orocos KDL's LMA solver, both on one core, one run.

Usage: python3 benches/scripts/kdl_compare.py [ROWS] [REPEATS]

Needs the Debian package `liborocos-kdl-dev` (`apt-get install
liborocos-kdl-dev`, which brings Eigen) and g++; builds
benches/peers/kdl_ik.cpp into target/kdl-peer/. For the paper robot, the
7-joint arm with tight asymmetric limits and the 12-joint snake
(configs/robots/: paper-5dof, redundant-7r, snake-12), writes ROWS (default
20,000) reachable pose targets (the targets of ik_throughput.py: FK of
uniform within-limit joint vectors, seed 1, six decimals) and times, pinned
to core 0 by `taskset`:
- `target/release/planar ik ROBOT --targets FILE --out OUT`, best of
  REPEATS (default 3) runs, the whole command (reading, checking, writing);
- kdl_ik on the same file: LMA from the limit midpoints, then up to 100
  random restarts, a result accepted within the limits and within planar
  ik's tolerance (1e-6 length, 1e-6 degrees) by KDL's own FK; its solving
  loop only.
Prints rows per second, the success rates and the ratio. Build first:
`cargo build --release -p planar-cli`.
"""

import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import tomllib

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import ik_throughput  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
PLANAR = ik_throughput.PLANAR
SOURCE = ROOT / "benches" / "peers" / "kdl_ik.cpp"
BINARY = ROOT / "target" / "kdl-peer" / "kdl_ik"


def build():
    if BINARY.exists() and BINARY.stat().st_mtime > SOURCE.stat().st_mtime:
        return
    BINARY.parent.mkdir(parents=True, exist_ok=True)
    flags = subprocess.run(["pkg-config", "--cflags", "--libs", "orocos-kdl"],
                           capture_output=True, text=True)
    if flags.returncode != 0:
        sys.exit("kdl_compare: orocos-kdl not found (apt-get install liborocos-kdl-dev)")
    subprocess.run(["g++", "-O2", "-march=native", "-o", str(BINARY), str(SOURCE)]
                   + flags.stdout.split(), check=True)


def describe(robot_file, out):
    robot = tomllib.loads(robot_file.read_text())
    bx, by, bdeg = robot.get("base", [0.0, 0.0, 0.0])
    lines = [f"base {bx!r} {by!r} {bdeg!r}"]
    for j in robot["joints"]:
        if j["type"] != "revolute":
            sys.exit(f"kdl_compare: {robot_file.name}: only revolute joints")
        lo, hi = j["limits_deg"]
        lines.append(f"revolute {j['link']!r} {lo!r} {hi!r}")
    out.write_text("\n".join(lines) + "\n")


def planar_rows_per_second(robot_file, target_file, out, rows, repeats):
    """Rows per second of `planar ik` on one core (ik_throughput's run) and
    how many rows it answered `ok`."""
    best = ik_throughput.best_time(robot_file, target_file, out, 1, repeats)
    text = out.read_text().splitlines()[1:]
    ok = sum(1 for row in text if row.startswith("ok,"))
    return rows / best, ok


def main():
    rows = int(sys.argv[1]) if len(sys.argv) > 1 else 20_000
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    build()
    print(f"{rows} reachable pose targets per robot, one core (taskset -c 0).\n")
    print("| robot | `planar ik` rows/s | solved | KDL LMA rows/s | solved | ratio |")
    print("|---|---:|---:|---:|---:|---:|")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        for name in ik_throughput.ROBOTS:
            robot_file = ROOT / "configs" / "robots" / f"{name}.toml"
            target_file = tmp / f"{name}.csv"
            ik_throughput.targets(robot_file, rows, target_file)
            description = tmp / f"{name}.kdl"
            describe(robot_file, description)
            ours, ok = planar_rows_per_second(robot_file, target_file, tmp / "out.csv", rows,
                                              repeats)
            command = [str(BINARY), str(description), str(target_file)]
            if shutil.which("taskset"):
                command = ["taskset", "-c", "0"] + command
            line = subprocess.run(command, check=True, capture_output=True, text=True).stdout
            m = re.match(r"solved (\d+) of (\d+), (\d+) targets/s", line)
            if not m:
                sys.exit(f"kdl_compare: unexpected kdl_ik output: {line!r}")
            kdl_ok, kdl_rate = int(m.group(1)), float(m.group(3))
            print(f"| {name} | {ours:,.0f} | {100 * ok / rows:.2f}% | {kdl_rate:,.0f} | "
                  f"{100 * kdl_ok / rows:.2f}% | {ours / kdl_rate:.0f}x |", flush=True)


if __name__ == "__main__":
    main()
