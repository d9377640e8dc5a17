#!/usr/bin/env python3
"""TOPP-RA along our smoothed paths, beside our own time law.

Usage: python3 benches/scripts/toppra_compare.py [SEEDS]
       python3 benches/scripts/toppra_compare.py [SEEDS] --kpiece

Installs the `toppra` package into its own virtual environment
(`target/toppra-venv`, made on first use; `cargo test` needs none of it),
runs `trajectory-export` (planar-benches), which plans every scene of
`configs/scenes/` with seeds 0..SEEDS and writes, per plan, the smoothed
geometric path as exact piecewise polynomials in s, the joint limits the
planner used, our duration, the rest-to-rest duration along the shortcut
path (the time law before smoothing) and the interior stops. Then, for each
plan, TOPP-RA (toppra's `TOPPRA` with joint velocity and acceleration
constraints, a grid with every breakpoint and `--per-piece` points per
piece, rest at both ends) times the same path. Prints the markdown table of
docs/benchmarks.md's "Trajectories" section.

With --kpiece (issue 20's motion-quality target): OMPL KPIECE1's
simplified paths on the self-collision horns, written by
benches/scripts/ompl_chain_compare.py to
target/ompl-peer/paths/horn-N-self-kpiece.csv (per solved run, its states
in degrees, straight joint-space motions between consecutive rows; run
`ompl_chain_compare.py SEEDS --planners kpiece --only horn` first), timed
under the limits our planner uses for the same scene (those
`trajectory-export` reports), rest at both ends, beside our duration on
seeds 0..SEEDS. A polyline has corners, so two timings:
- "corners": each straight motion at the limits from rest to rest (the
  path exactly as OMPL checked it; time-optimal per segment in closed form,
  bang-coast-bang along the line, the slowest joint setting the pace);
- "spline": TOPP-RA along a cubic spline through the states (toppra's
  `SplineInterpolator` over the cumulative joint-space chord length), what
  an OMPL user typically does; the spline leaves the checked polyline
  between states, so that motion is not proven free.
Our motions are certified; the target is ours <= 0.8x theirs, against
the faster of the two (a cross marks a miss).
"""

import json
import os
import pathlib
import statistics
import subprocess
import sys
import venv

ROOT = pathlib.Path(__file__).resolve().parents[2]
VENV = ROOT / "target" / "toppra-venv"


def ensure_venv():
    """Re-runs this script inside a virtual environment that has toppra."""
    python = VENV / "bin" / "python"
    if pathlib.Path(sys.prefix).resolve() == VENV.resolve():
        return
    if not python.exists():
        print(f"toppra_compare: making {VENV}", file=sys.stderr)
        venv.create(VENV, with_pip=True)
        subprocess.check_call(
            [str(python), "-m", "pip", "install", "--quiet", "toppra", "numpy"]
        )
    os.execv(str(python), [str(python), __file__, *sys.argv[1:]])


ensure_venv()

import numpy as np  # noqa: E402
import toppra as ta  # noqa: E402
import toppra.algorithm as algo  # noqa: E402
import toppra.constraint as constraint  # noqa: E402

ta.setup_logging("WARNING")


class PiecewiseQuadratic(ta.interpolator.AbstractGeometricPath):
    """q(s) = c0 + c1 (s - s_k) + c2 (s - s_k)^2 on [s_k, s_k+1]."""

    def __init__(self, breakpoints, coefficients):
        self.s = np.asarray(breakpoints, dtype=float)
        self.c = np.asarray(coefficients, dtype=float)  # (pieces, 3, dof)

    def __call__(self, path_positions, order=0):
        ss = np.atleast_1d(np.asarray(path_positions, dtype=float))
        k = np.clip(np.searchsorted(self.s, ss, side="right") - 1, 0, len(self.c) - 1)
        h = (ss - self.s[k])[:, None]
        c0, c1, c2 = self.c[k, 0], self.c[k, 1], self.c[k, 2]
        if order == 0:
            out = c0 + c1 * h + c2 * h * h
        elif order == 1:
            out = c1 + 2.0 * c2 * h
        elif order == 2:
            out = 2.0 * c2 + 0.0 * h
        else:
            out = 0.0 * c0
        return out if np.ndim(path_positions) else out[0]

    @property
    def dof(self):
        return self.c.shape[2]

    @property
    def path_interval(self):
        return np.array([self.s[0], self.s[-1]])

    @property
    def waypoints(self):
        return None


def toppra_duration(section, vmax, amax, per_piece):
    path = PiecewiseQuadratic(section["breakpoints"], section["coefficients"])
    grid = []
    for a, b in zip(section["breakpoints"][:-1], section["breakpoints"][1:]):
        grid.extend(np.linspace(a, b, per_piece, endpoint=False))
    grid.append(section["breakpoints"][-1])
    grid = np.unique(np.asarray(grid))
    return topp(path, grid, vmax, amax)


def topp(path, grid, vmax, amax):
    """TOPP-RA's duration along `path` on `grid`, at the joint velocity and
    acceleration limits, rest at both ends (NaN where it finds none)."""
    vlim = np.stack([-np.asarray(vmax), np.asarray(vmax)], axis=1)
    alim = np.stack([-np.asarray(amax), np.asarray(amax)], axis=1)
    constraints = [
        constraint.JointVelocityConstraint(vlim),
        constraint.JointAccelerationConstraint(
            alim, discretization_scheme=constraint.DiscretizationType.Interpolation
        ),
    ]
    instance = algo.TOPPRA(constraints, path, gridpoints=grid, parametrizer="ParametrizeConstAccel")
    trajectory = instance.compute_trajectory(0, 0)
    return float("nan") if trajectory is None else trajectory.duration


def corner_duration(states, vmax, amax):
    """Rest to rest along each straight motion of `states` (radians), at
    the limits: along a line joint i moves d_i s, so the path speed is at
    most V = min v_i / |d_i| and its acceleration A = min a_i / |d_i|."""
    total = 0.0
    for a, b in zip(states[:-1], states[1:]):
        d = np.abs(np.asarray(b) - np.asarray(a))
        moving = d > 0
        if not moving.any():
            continue
        v = np.min(np.asarray(vmax)[moving] / d[moving])
        acc = np.min(np.asarray(amax)[moving] / d[moving])
        if v * v / acc >= 1.0:
            total += 2.0 * np.sqrt(1.0 / acc)
        else:
            total += 1.0 / v + v / acc
    return total


def spline_duration(states, vmax, amax, grid_points=400):
    """TOPP-RA along a cubic spline through `states` (radians)."""
    q = np.asarray(states)
    chord = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(q, axis=0), axis=1))])
    keep = np.concatenate([[True], np.diff(chord) > 1e-12])
    q, chord = q[keep], chord[keep]
    if len(q) < 2:
        return 0.0
    path = ta.SplineInterpolator(chord / chord[-1], q)
    grid = np.unique(np.concatenate([np.linspace(0, 1, grid_points), chord / chord[-1]]))
    return topp(path, grid, vmax, amax)


def kpiece(seeds):
    """The --kpiece table: ours against KPIECE1's paths timed two ways."""
    import csv

    rows = []
    for n in (10, 15, 20, 25, 30):
        scene = f"horn-{n}-self"
        paths = ROOT / "target" / "ompl-peer" / "paths" / f"horn-{n}-self-kpiece.csv"
        if not paths.exists():
            print(f"toppra_compare: no {paths}; skipping {scene}", file=sys.stderr)
            continue
        exported = subprocess.run(
            ["cargo", "run", "--release", "--quiet", "-p", "planar-benches",
             "--bin", "trajectory-export", "--", seeds, f"{scene}.toml"],
            cwd=ROOT, check=True, capture_output=True, text=True,
        ).stdout
        plans = [json.loads(line) for line in exported.splitlines()]
        if not plans:
            print(f"toppra_compare: {scene}: no plan of ours", file=sys.stderr)
            continue
        vmax, amax = plans[0]["max_velocity"], plans[0]["max_acceleration"]
        runs = {}
        with open(paths) as f:
            for row in csv.DictReader(f):
                q = [np.radians(float(row[k])) for k in row if k.startswith("q")]
                runs.setdefault(int(row["run"]), []).append(q)
        corners = [corner_duration(r, vmax, amax) for r in runs.values()]
        splines = [spline_duration(r, vmax, amax) for r in runs.values()]
        ours = [p["duration"] for p in plans]
        print(f"toppra_compare: {scene}: ours {statistics.median(ours):.3f} s, "
              f"KPIECE1 corners {statistics.median(corners):.3f} s, "
              f"spline {statistics.median(splines):.3f} s", file=sys.stderr)
        rows.append((scene, len(ours), statistics.median(ours), len(runs),
                     statistics.median(corners), statistics.median(splines)))
    from importlib.metadata import version

    print(f"toppra {version('toppra')}; ours on seeds 0..{seeds}, KPIECE1's simplified paths "
          "of benches/scripts/ompl_chain_compare.py; medians.\n")
    print("| scene | our plans | ours s | KPIECE1 paths | KPIECE1, rest at corners s | "
          "KPIECE1, TOPP-RA on a spline s | ours / corners | ours / spline | target |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for scene, n_ours, ours, n_theirs, corners, spline in rows:
        # Against the faster of KPIECE1's two timings.
        mark = "" if ours <= 0.8 * min(corners, spline) else " ✗"
        print(f"| {scene} | {n_ours} | {ours:.3f} | {n_theirs} | {corners:.3f} | {spline:.3f} | "
              f"{ours / corners:.3f} | {ours / spline:.3f}{mark} | ≤ 0.8 |")


def main():
    seeds = sys.argv[1] if len(sys.argv) > 1 and not sys.argv[1].startswith("-") else "5"
    if "--kpiece" in sys.argv:
        kpiece(seeds)
        return
    per_piece = 40
    print("toppra_compare: planning and exporting", file=sys.stderr)
    exported = subprocess.run(
        ["cargo", "run", "--release", "--quiet", "-p", "planar-benches",
         "--bin", "trajectory-export", "--", seeds],
        cwd=ROOT, check=True, capture_output=True, text=True,
    ).stdout
    rows = {}
    for line in exported.splitlines():
        plan = json.loads(line)
        ours = plan["duration"]
        theirs = sum(
            toppra_duration(s, plan["max_velocity"], plan["max_acceleration"], per_piece)
            for s in plan["sections"]
        ) + plan["dwell"]
        print(f"toppra_compare: {plan['scene']} seed {plan['seed']}: ours {ours:.3f} s, "
              f"toppra {theirs:.3f} s", file=sys.stderr)
        rows.setdefault(plan["scene"], []).append(
            (plan["rest_to_rest"], ours, theirs, plan["stops"])
        )
    from importlib.metadata import version

    print(f"toppra {version('toppra')}, seeds 0..{seeds}, {per_piece} grid points per piece.\n")
    print("| scene | plans | rest-to-rest s | ours s | TOPP-RA s | ours / TOPP-RA | ours / rest-to-rest | interior stops |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    total_rest = total_ours = 0.0
    for scene, r in rows.items():
        rest = statistics.median(x[0] for x in r)
        ours = statistics.median(x[1] for x in r)
        theirs = statistics.median(x[2] for x in r)
        worst = max(x[1] / x[2] for x in r)
        total_rest += sum(x[0] for x in r)
        total_ours += sum(x[1] for x in r)
        stops = max(x[3] for x in r)
        print(f"| {scene} | {len(r)} | {rest:.3f} | {ours:.3f} | {theirs:.3f} | "
              f"{ours / theirs:.3f} (worst {worst:.3f}) | {ours / rest:.2f} | {stops} |")
    print(f"\nTotal motion time over all plans: {total_ours:.2f} s against "
          f"{total_rest:.2f} s rest-to-rest ({total_ours / total_rest:.2f}x).")


if __name__ == "__main__":
    main()
