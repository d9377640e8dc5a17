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
    rounds = 1 if args.no_rust else 3
    py_wall, py_cpu, rust_lines = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        raw = pathlib.Path(tmp) / "targets.f64"
        targets.astype("<f8").tofile(raw)
        # Interleaved rounds, the best of each side: the load moves.
        for _ in range(rounds):
            for _ in range(3):
                w, c = time.perf_counter(), time.process_time()
                solver.solve(targets)
                py_wall.append(time.perf_counter() - w)
                py_cpu.append(time.process_time() - c)
            if not args.no_rust:
                rust_lines.append(rust_rate(raw))
    py_rate = args.rows / min(py_wall)
    print(
        f"IkSolver.solve: {args.rows} targets, {ok} solved, best of {len(py_wall)}: {min(py_wall):.4f} s, "
        f"{py_rate:,.0f} targets/s, {args.rows / min(py_cpu):,.0f} targets/cpu-s"
    )
    if rust_lines and all(rust_lines):
        wall = max(float(re.search(r"([\d.]+) targets/s", l).group(1)) for l in rust_lines)
        cpu = max(float(re.search(r"([\d.]+) targets/cpu-s", l).group(1)) for l in rust_lines)
        print(f"rust batch (best of {len(rust_lines)} rounds of 3): {wall:,.0f} targets/s, {cpu:,.0f} targets/cpu-s")
        print(f"python / rust: {py_rate / wall:.3f} (wall), {args.rows / min(py_cpu) / cpu:.3f} (cpu)")

    t = best(lambda: robot.fk(q), 5)
    print(f"Robot.fk: ({args.rows}, 5), one core, best of 5: {t:.4f} s, {args.rows / t:,.0f} rows/s")
    c = time.process_time()
    robot.fk(q)
    print(f"Robot.fk: {args.rows / (time.process_time() - c):,.0f} rows/cpu-s")

    times = [import_ms() for _ in range(10)]
    print(f"import planar: best {min(times):.1f} ms, median {sorted(times)[5]:.1f} ms (-X importtime, cumulative)")
    with_numpy = [import_with_numpy_ms() for _ in range(10)]
    print(f"import numpy, then planar: best {min(with_numpy):.1f} ms (wall, both, in a fresh interpreter)")
    if args.wheel:
        path = pathlib.Path(args.wheel)
        wheels = sorted(path.glob("planar-*.whl")) if path.is_dir() else [path]
        for w in wheels:
            print(f"wheel {w.name}: {w.stat().st_size / 1e6:.2f} MB")
    print(f"load after: {os.getloadavg()}")


def rust_rate(raw):
    """One run (best of 3) of the Rust reference on the targets file."""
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
        return None
    print(done.stdout.strip())
    return done.stdout


def import_with_numpy_ms():
    code = "import time; t = time.perf_counter(); import numpy, planar; print(time.perf_counter() - t)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    return float(out) * 1000.0


if __name__ == "__main__":
    main()
