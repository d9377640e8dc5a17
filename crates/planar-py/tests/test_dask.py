"""The Dask example on a small batch: a LocalCluster of two worker
processes solves IK chunks and plans over seeds; the answers are those of
one process, in input order."""

import importlib
import pathlib
import sys

import numpy as np
import pytest

import planar

distributed = pytest.importorskip("dask.distributed")

EXAMPLE = pathlib.Path(__file__).resolve().parents[1] / "examples" / "dask_batch.py"


def load_example():
    """The example as the module `dask_batch`, which the workers import too
    (the fixture uploads it to them)."""
    if str(EXAMPLE.parent) not in sys.path:
        sys.path.insert(0, str(EXAMPLE.parent))
    return importlib.import_module("dask_batch")


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    )
    with distributed.Client(cluster) as c:
        # The workers import the example's functions: ship its file.
        c.upload_file(str(EXAMPLE))
        yield c
    cluster.close()


def test_ik_chunks_on_two_worker_processes(client, robots):
    example = load_example()
    robot = planar.Robot.load(robots / "paper-5dof.toml")
    targets, status, q = example.run_ik(client, robot, rows=20_000, chunk=3_000)
    assert len(client.scheduler_info()["workers"]) == 2
    local = planar.IkSolver(robot).solve(targets)
    np.testing.assert_array_equal(status, local.status)
    np.testing.assert_array_equal(q, local.q)
    assert (status == planar.OK).all()


def test_plans_over_seeds_on_two_worker_processes(client, scenes):
    example = load_example()
    scene = planar.Scene.load(scenes / "paper.toml")
    answers = example.run_plans(client, scene, seeds=[1, 2, 3], timeout=30.0)
    assert [s for s, _, _ in answers] == [1, 2, 3]
    for seed, duration, reason in answers:
        assert duration is not None, reason
        assert duration == planar.plan(scene, seed=seed, timeout=30.0).duration
