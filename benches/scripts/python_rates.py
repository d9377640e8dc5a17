#!/usr/bin/env python3
"""The Python package's targets (issue 23), measured.

    python benches/scripts/python_rates.py [--rows 1000000] [--wheel DIST_OR_WHEEL]

Run with the interpreter of a virtual environment where `planar` is
installed (README, "Python"). Prints, with the machine's load (`uptime`):

- `IkSolver.solve` on ROWS FK-made paper-5dof pose targets (uniform joint
  vectors within the limits, seed 1), NumPy in and out, all cores: best of
  3, targets per second; then the Rust library's own batch rate on the
  same targets (crates/planar-py/examples/ik_batch_rate.rs, the same
  chunked rayon loop over `Solver::solve_reusing`, the same release
  profile), and the ratio (target: >= 2,000,000/s on 2 cores, within 10%);
- `Robot.fk` on (ROWS, 5), one core (it runs on the calling thread): best
  of 5, rows per second (target: >= 20,000,000);
- `import planar`: best of 10 fresh interpreters, the import's own time
  from `-X importtime` (target: < 100 ms);
- the wheel's size, if given (target: < 5 MB).

Not a test: the figures depend on the machine and its load.
"""

import argparse
import os
import pathlib
import re
import subprocess
import sys
import tempfile
import time

import numpy as np

import planar

ROOT = pathlib.Path(__file__).resolve().parents[2]
CRATE = ROOT / "crates" / "planar-py"


def best(f, repeats):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def import_ms():
    """The import of `planar` (cumulative, microseconds) in a fresh process."""
    out = subprocess.run(
        [sys.executable, "-X", "importtime", "-c", "import planar"], capture_output=True, text=True, check=True
    ).stderr
    for line in out.splitlines():
        m = re.match(r"import time:\s+\d+ \|\s+(\d+) \|\s+planar$", line)
        if m:
            return int(m.group(1)) / 1000.0
    raise RuntimeError(out)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, default=1_000_000)
    parser.add_argument("--wheel", default=None, help="a wheel, or a folder of wheels")
    parser.add_argument("--no-rust", action="store_true", help="skip the Rust reference")
    args = parser.parse_args()
    print(f"load: {os.getloadavg()} on {os.cpu_count()} cores")
    robot = planar.Robot.load(ROOT / "configs/robots/paper-5dof.toml")
    lim = robot.limits
    q = np.random.default_rng(1).uniform(lim[:, 0], lim[:, 1], size=(args.rows, 5))
    targets = robot.fk(q)
    solver = planar.IkSolver(robot)

    result = solver.solve(targets)
    ok = int((result.status == planar.OK).sum())
    t = best(lambda: solver.solve(targets), 3)
    py_rate = args.rows / t
    print(f"IkSolver.solve: {args.rows} targets, {ok} solved, best of 3: {t:.4f} s, {py_rate:,.0f} targets/s")

    if not args.no_rust:
        with tempfile.TemporaryDirectory() as tmp:
            raw = pathlib.Path(tmp) / "targets.f64"
            targets.astype("<f8").tofile(raw)
            env = dict(os.environ, CARGO_TARGET_DIR=os.environ.get("CARGO_TARGET_DIR", str(ROOT / "target" / "py")))
            done = subprocess.run(
                [
                    "cargo", "run", "-q", "--release", "--example", "ik_batch_rate",
                    "--manifest-path", str(CRATE / "Cargo.toml"), "--",
                    str(ROOT / "configs/robots/paper-5dof.toml"), str(raw), "3",
                ],
                capture_output=True, text=True, env=env,
            )
            if done.returncode != 0:
                print(done.stderr)
            else:
                line = done.stdout.strip()
                print(line)
                rust_rate = float(re.search(r"([\d.]+) targets/s", line).group(1))
                print(f"python / rust: {py_rate / rust_rate:.3f}")

    t = best(lambda: robot.fk(q), 5)
    print(f"Robot.fk: ({args.rows}, 5), one core, best of 5: {t:.4f} s, {args.rows / t:,.0f} rows/s")

    times = [import_ms() for _ in range(10)]
    print(f"import planar: best {min(times):.1f} ms, median {sorted(times)[5]:.1f} ms (-X importtime, cumulative)")
    if args.wheel:
        path = pathlib.Path(args.wheel)
        wheels = sorted(path.glob("planar-*.whl")) if path.is_dir() else [path]
        for w in wheels:
            print(f"wheel {w.name}: {w.stat().st_size / 1e6:.2f} MB")
    print(f"load after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
