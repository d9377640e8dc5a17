"""Batches past one machine: IK on many targets and plans over seeds, on Dask.

One process solves a million targets in about a second on two cores, so
Dask pays only where a batch outgrows one machine (tens of millions of
targets, hundreds of plans, workspaces over thousands of designs). The
robot and the scene travel to the workers as pickles (their JSON model, the
robot embedded in the scene: no file is read on a worker), and each task
runs with the GIL released on all of its worker's cores.

    python examples/dask_batch.py                      # a LocalCluster, 2 processes
    python examples/dask_batch.py tcp://scheduler:8786 # a real cluster

The repository's configs/ must be next to this file's crate (run it from a
clone), or give the robot and scene files with --robot and --scene.
"""

import argparse
import pathlib
import time

import numpy as np

import planar

ROOT = pathlib.Path(__file__).resolve().parents[3]


def ik_chunk(robot, targets):
    """Solves one chunk on a worker: (status, q)."""
    result = planar.IkSolver(robot).solve(targets)
    return result.status, result.q


def plan_seed(scene, seed, timeout):
    """One plan on a worker: (seed, duration or None, reason)."""
    try:
        p = planar.plan(scene, seed=seed, timeout=timeout)
        return seed, p.duration, ""
    except planar.NoPathError as e:
        return seed, None, str(e)


def run_ik(client, robot, rows, chunk):
    """FK-made targets, solved in chunks on the cluster, in input order."""
    lim = robot.limits
    q = np.random.default_rng(7).uniform(lim[:, 0], lim[:, 1], size=(rows, robot.n_joints))
    targets = robot.fk(q)
    shared = client.scatter(robot, broadcast=True)
    futures = [client.submit(ik_chunk, shared, targets[i : i + chunk]) for i in range(0, rows, chunk)]
    parts = client.gather(futures)
    status = np.concatenate([s for s, _ in parts])
    solved = np.concatenate([q for _, q in parts])
    return targets, status, solved


def run_plans(client, scene, seeds, timeout):
    shared = client.scatter(scene, broadcast=True)
    return client.gather([client.submit(plan_seed, shared, s, timeout) for s in seeds])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scheduler", nargs="?", help="a Dask scheduler address (default: a LocalCluster)")
    parser.add_argument("--robot", default=ROOT / "configs/robots/paper-5dof.toml")
    parser.add_argument("--scene", default=ROOT / "configs/scenes/paper.toml")
    parser.add_argument("--rows", type=int, default=1_000_000)
    parser.add_argument("--chunk", type=int, default=100_000)
    parser.add_argument("--plans", type=int, default=8)
    args = parser.parse_args()

    from dask.distributed import Client, LocalCluster

    if args.scheduler:
        client = Client(args.scheduler)
    else:
        client = Client(LocalCluster(n_workers=2, threads_per_worker=1, processes=True))
    with client:
        robot = planar.Robot.load(args.robot)
        start = time.perf_counter()
        targets, status, q = run_ik(client, robot, args.rows, args.chunk)
        took = time.perf_counter() - start
        ok = status == planar.OK
        err = np.abs(robot.fk(q[ok])[:, :2] - targets[ok, :2]).max() if ok.any() else float("nan")
        print(f"ik: {ok.sum()} of {len(status)} solved in {took:.2f} s ({len(status) / took:,.0f} targets/s), worst position error {err:.2e}")
        scene = planar.Scene.load(args.scene)
        for seed, duration, reason in run_plans(client, scene, range(1, args.plans + 1), 10.0):
            print(f"plan seed {seed}: " + (f"{duration:.3f} s" if duration is not None else f"no path: {reason}"))


if __name__ == "__main__":
    main()
