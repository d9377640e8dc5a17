"""The Python package `planar` against the Rust answers (the `planar`
binary's, and closed forms), its shapes and dtypes, its errors, pickles and
pictures."""

import io
import json
import pickle

import numpy as np
import pytest

import planar


@pytest.fixture
def paper(robots):
    return planar.Robot.load(robots / "paper-5dof.toml")


def random_q(robot, rows, seed=1):
    lim = robot.limits
    return np.random.default_rng(seed).uniform(lim[:, 0], lim[:, 1], size=(rows, robot.n_joints))


def fk_closed_form(robot_links, q):
    """FK of an all-revolute chain with its base at the origin: angles add."""
    angles = np.cumsum(q, axis=-1)
    x = (robot_links * np.cos(angles)).sum(axis=-1)
    y = (robot_links * np.sin(angles)).sum(axis=-1)
    phi = np.angle(np.exp(1j * angles[..., -1]))
    return np.stack([x, y, phi], axis=-1)


# ---------------------------------------------------------------- robots and FK


def test_load_and_properties(paper):
    assert paper.n_joints == 5
    assert paper.name == "paper-5dof"
    assert paper.limits.shape == (5, 2)
    assert paper.limits.dtype == np.float64
    assert paper.revolute.all()
    assert paper.max_reach == pytest.approx(135.0)
    assert repr(paper) == 'Robot("paper-5dof", n_joints=5)'


def test_fk_matches_the_closed_form_and_shapes(paper):
    links = np.array([50.0, 40.0, 30.0, 10.0, 5.0])
    q = random_q(paper, 1000)
    got = paper.fk(q)
    assert got.shape == (1000, 3) and got.dtype == np.float64
    np.testing.assert_allclose(got, fk_closed_form(links, q), rtol=0, atol=1e-12)
    one = paper.fk(q[7])
    assert one.shape == (3,)
    np.testing.assert_allclose(one, got[7], rtol=0, atol=1e-12)


@pytest.mark.parametrize("name", ["paper-5dof", "mixed-rprpr", "planar-2r", "snake-12", "redundant-7r"])
def test_batch_fk_is_the_one_row_fk(robots, name):
    # A batch goes through the chain several rows at a time with its own
    # sine and cosine; each row must be what the one-row FK (Robot::fk)
    # gives, also for angles beyond the fast reduction (1e5 rad) and NaN.
    robot = planar.Robot.load(robots / f"{name}.toml")
    q = random_q(robot, 203, seed=2)
    q[5] *= 1e6
    q[17, 0] = np.nan
    q[40:48] += 3e4  # a whole block past the fast reduction
    q[64:72] += 1e4  # within it, far from zero
    batch = robot.fk(q)
    rows = np.array([robot.fk(row) for row in q])
    scale = robot.max_reach
    ok = ~np.isnan(rows).any(axis=1)
    assert np.isnan(batch[~ok]).all()
    np.testing.assert_allclose(batch[ok, :2], rows[ok, :2], rtol=0, atol=1e-12 * scale)
    dphi = np.angle(np.exp(1j * (batch[ok, 2] - rows[ok, 2])))
    assert np.abs(dphi).max() < 1e-12


def test_fk_matches_the_cli(paper, robots, cli):
    q_deg = [10.0, 20.0, 30.0, 40.0, 50.0]
    code, out, err = cli("fk", robots / "paper-5dof.toml", "--q", ",".join(map(str, q_deg)), "--json")
    assert code == 0, err
    end = json.loads(out)["end"]
    got = paper.fk(np.radians(q_deg))
    np.testing.assert_allclose(got[:2], [end["x"], end["y"]], rtol=0, atol=1e-12)
    assert np.degrees(got[2]) == pytest.approx(end["phi_wrapped_deg"], abs=1e-10)


def test_fk_converts_ints_lists_and_strided_arrays(paper):
    q = random_q(paper, 64)
    expected = paper.fk(q)
    # A Fortran-ordered copy and a strided view give the same answers.
    np.testing.assert_array_equal(paper.fk(np.asfortranarray(q)), expected)
    wide = np.zeros((64, 10))
    wide[:, ::2] = q
    np.testing.assert_array_equal(paper.fk(wide[:, ::2]), expected)
    np.testing.assert_array_equal(paper.fk(q[::-1])[::-1], expected)
    # A misaligned buffer (as unpickled arrays may have) is copied.
    raw = bytearray(q.nbytes + 1)
    odd = np.frombuffer(raw, dtype=np.float64, offset=1, count=q.size).reshape(q.shape)
    odd[...] = q
    assert not odd.flags.aligned
    np.testing.assert_array_equal(paper.fk(odd), expected)
    np.testing.assert_array_equal(planar.IkSolver(paper).solve(paper.fk(odd)).q, planar.IkSolver(paper).solve(expected).q)
    # Ints and lists are converted.
    np.testing.assert_array_equal(paper.fk(np.zeros(5, dtype=np.int32)), paper.fk(np.zeros(5)))
    np.testing.assert_array_equal(paper.fk([0, 0, 0, 0, 0]), [135.0, 0.0, 0.0])
    # An empty batch is an empty answer.
    assert paper.fk(np.zeros((0, 5))).shape == (0, 3)


@pytest.mark.parametrize(
    "q, message",
    [
        (np.zeros(4), "q: has 4 values, robot `paper-5dof` has 5 joints"),
        (np.zeros((3, 6)), "q: each row: has 6 values, robot `paper-5dof` has 5 joints"),
        (np.zeros((2, 2, 5)), "q: must have shape (n,) or (N, n)"),
        (np.float64(1.0), "q: must have shape (n,) or (N, n)"),
    ],
)
def test_fk_refuses_wrong_shapes(paper, q, message):
    with pytest.raises(planar.InvalidInputError, match=message.replace("(", r"\(").replace(")", r"\)")):
        paper.fk(q)
    assert issubclass(planar.InvalidInputError, ValueError)


@pytest.mark.parametrize(
    "q",
    [
        np.array([1.0, 2.0, 3.0, 4.0, 5.0], dtype=object),
        np.array(["1"] * 5),
        ["a", "b", "c", "d", "e"],
        np.zeros(5, dtype=complex),
        [object()] * 5,
    ],
)
def test_fk_refuses_objects_strings_and_complex(paper, q):
    with pytest.raises(TypeError, match="q: "):
        paper.fk(q)


def test_loader_messages_are_the_clis(tmp_path, cli):
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "x"\n[[joints]]\ntype = "revolute"\nlink = -1.0\nlimits_deg = [-90, 90]\n')
    with pytest.raises(planar.InvalidInputError) as caught:
        planar.Robot.load(bad)
    code, _, err = cli("fk", bad, "--q", "0")
    assert code == 2
    assert err.strip() == f"error: {caught.value}"
    missing = tmp_path / "missing.toml"
    with pytest.raises(planar.InvalidInputError) as caught:
        planar.Robot.load(missing)
    code, _, err = cli("fk", missing, "--q", "0")
    assert err.strip() == f"error: {caught.value}"


def test_scene_loader_messages_are_the_clis(tmp_path, scenes, cli):
    text = (scenes / "paper.toml").read_text().replace("[start]", "[start]\nextra = 1")
    bad = tmp_path / "scene.toml"
    bad.write_text(text.replace('"../robots/', f'"{scenes.parent}/robots/'))
    with pytest.raises(planar.InvalidInputError) as caught:
        planar.Scene.load(bad)
    code, _, err = cli("plan", bad)
    assert code == 2
    assert err.strip() == f"error: {caught.value}"


def test_from_toml(robots):
    text = (robots / "planar-2r.toml").read_text()
    robot = planar.Robot.from_toml(text)
    assert robot.n_joints == 2
    with pytest.raises(planar.InvalidInputError, match="joints"):
        planar.Robot.from_toml('name = "x"\n')


# ---------------------------------------------------------------- IK


def test_ik_round_trip_on_fk_made_pose_targets(paper):
    solver = planar.IkSolver(paper)
    targets = paper.fk(random_q(paper, 5000, seed=3))
    result = solver.solve(targets)
    assert result.status.shape == (5000,) and result.status.dtype == np.uint8
    assert result.q.shape == (5000, 5) and result.q.dtype == np.float64
    assert (result.status == planar.OK).all()
    assert result.ok.all()
    back = paper.fk(result.q)
    np.testing.assert_allclose(back[:, :2], targets[:, :2], rtol=0, atol=1e-6)
    dphi = np.angle(np.exp(1j * (back[:, 2] - targets[:, 2])))
    assert np.abs(dphi).max() < 1e-6
    lim = paper.limits
    assert ((result.q >= lim[:, 0] - 1e-12) & (result.q <= lim[:, 1] + 1e-12)).all()


def test_ik_matches_the_cli(paper, robots, cli, tmp_path):
    targets = paper.fk(random_q(paper, 200, seed=5))
    targets[::7, 0] += 200.0  # out of reach
    csv = tmp_path / "targets.csv"
    rows = ["x,y,phi_deg"] + [f"{float(x)!r},{float(y)!r},{float(np.degrees(p))!r}" for x, y, p in targets]
    csv.write_text("\n".join(rows) + "\n")
    code, out, err = cli("ik", robots / "paper-5dof.toml", "--targets", csv)
    assert code == 0, err
    lines = out.strip().splitlines()[1:]
    # The CLI reads phi in degrees: solve the same radians it solves.
    same = targets.copy()
    same[:, 2] = np.radians([float(r.split(",")[2]) for r in rows[1:]])
    result = planar.IkSolver(paper).solve(same)
    names = {planar.OK: "ok", planar.UNREACHABLE: "unreachable", planar.FAILED: "failed"}
    for line, status, q in zip(lines, result.status, result.q):
        fields = line.split(",")
        assert fields[0] == names[int(status)]
        if status == planar.OK:
            np.testing.assert_allclose(np.radians([float(v) for v in fields[1:]]), q, rtol=0, atol=1e-12)
    assert (result.status == planar.UNREACHABLE).sum() == len(targets[::7])


def test_ik_position_targets_and_single_targets(paper):
    solver = planar.IkSolver(paper)
    targets = paper.fk(random_q(paper, 100))
    pos = solver.solve(targets[:, :2])
    assert (pos.status == planar.OK).all()
    np.testing.assert_allclose(paper.fk(pos.q)[:, :2], targets[:, :2], atol=1e-6)
    only = solver.solve(targets, position_only=True)
    np.testing.assert_array_equal(only.q, pos.q)
    one = solver.solve(targets[0])
    assert one.status.shape == () and one.q.shape == (5,)
    assert int(one.status) == planar.OK


def test_ik_nan_targets_fail_at_once_and_ints_convert(paper):
    solver = planar.IkSolver(paper)
    targets = np.array([[np.nan, 0, 0], [0, np.inf, 0], [80, 80, np.nan], [81.2017, 88.6496, -0.5236]])
    result = solver.solve(targets)
    assert list(result.status) == [planar.FAILED] * 3 + [planar.OK]
    assert np.isnan(result.q[:3]).all() and np.isfinite(result.q[3]).all()
    ints = solver.solve(np.array([[100, 20, 0]], dtype=np.int64))
    np.testing.assert_array_equal(ints.q, solver.solve(np.array([[100.0, 20.0, 0.0]])).q)


def test_ik_is_in_input_order_whatever_the_batch(paper):
    solver = planar.IkSolver(paper)
    targets = paper.fk(random_q(paper, 3000, seed=9))
    whole = solver.solve(targets)
    parts = [solver.solve(targets[i : i + 1]).q for i in range(0, 3000, 499)]
    np.testing.assert_array_equal(np.concatenate(parts), whole.q[::499])
    reversed_ = solver.solve(targets[::-1])
    np.testing.assert_array_equal(reversed_.q[::-1], whole.q)


def test_ik_seeds(paper):
    solver = planar.IkSolver(paper)
    q0 = random_q(paper, 50, seed=11)
    targets = paper.fk(q0)
    seeded = solver.solve(targets, seed=q0)
    assert (seeded.status == planar.OK).all()
    # Seeded with the answer's own configuration, the answer is near it.
    assert np.abs(seeded.q - q0).max() < 1e-3
    solver.solve(targets, seed=q0[0])
    with pytest.raises(planar.InvalidInputError, match=r"seed: must have shape \(5,\) or \(50, 5\)"):
        solver.solve(targets, seed=np.zeros(4))
    with pytest.raises(planar.InvalidInputError, match="seed: NaN is not a finite number"):
        solver.solve(targets, seed=np.full(5, np.nan))


@pytest.mark.parametrize("shape", [(10, 4), (10,), (3, 3, 3), (10, 1)])
def test_ik_refuses_wrong_shapes(paper, shape):
    with pytest.raises(planar.InvalidInputError, match="targets: must have shape"):
        planar.IkSolver(paper).solve(np.zeros(shape))


def test_ik_refuses_objects(paper):
    with pytest.raises(TypeError, match="targets"):
        planar.IkSolver(paper).solve(np.zeros((2, 3), dtype=object))


# ---------------------------------------------------------------- workspace


def test_workspace(robots):
    robot = planar.Robot.load(robots / "planar-2r.toml")
    ws = planar.workspace(robot, rays=72)
    assert ws.alpha.shape == (72,)
    assert len(ws.intervals) == 72 and len(ws.witnesses) == 72
    for r, w in zip(ws.intervals, ws.witnesses):
        assert r.ndim == 2 and r.shape[1] == 2
        assert w.shape == (r.shape[0], 2, 2)
    # The witnesses reach the interval ends along the ray.
    k = next(i for i, r in enumerate(ws.intervals) if len(r))
    # Rays start at the base (0.5, -0.25) and run at alpha.
    ends = robot.fk(ws.witnesses[k][0])[:, :2] - [0.5, -0.25]
    np.testing.assert_allclose(np.hypot(ends[:, 0], ends[:, 1]), ws.intervals[k][0], atol=1e-6)
    np.testing.assert_allclose(np.arctan2(ends[:, 1], ends[:, 0]) % (2 * np.pi), ws.alpha[k], atol=1e-6)
    area = sum((2 * np.pi / 72) * (r[:, 1] ** 2 - r[:, 0] ** 2).sum() / 2 for r in ws.intervals)
    assert ws.area == pytest.approx(area, rel=1e-12)
    fixed = planar.workspace(robot, rays=8, orientation=0.5)
    assert fixed.orientation == 0.5
    with pytest.raises(planar.InvalidInputError, match="rays: must be at least 1"):
        planar.workspace(robot, rays=0)
    with pytest.raises(planar.InvalidInputError, match="orientation"):
        planar.workspace(robot, rays=4, orientation=float("nan"))


def test_workspace_area_matches_the_cli(robots, cli):
    robot = planar.Robot.load(robots / "planar-2r.toml")
    code, out, err = cli("workspace", robots / "planar-2r.toml", "--rays", "36")
    assert code == 0, err
    assert planar.workspace(robot, rays=36).area == pytest.approx(json.loads(out)["area"], rel=1e-9)


# ---------------------------------------------------------------- scenes and plans


@pytest.fixture
def paper_scene(scenes):
    return planar.Scene.load(scenes / "paper.toml")


def test_scene(paper_scene):
    assert paper_scene.robot.n_joints == 5
    assert paper_scene.start.shape == (5,)
    kind, values = paper_scene.goal
    assert kind in ("pose", "position", "q")
    assert all(o.shape[1] == 2 for o in paper_scene.obstacles)


def test_plan(paper_scene):
    plan = planar.plan(paper_scene, seed=1, timeout=30.0)
    n = len(plan)
    assert plan.t.shape == (n,) and plan.q.shape == (n, 5) and plan.qd.shape == (n, 5)
    assert plan.t[0] == 0.0 and plan.duration == plan.t[-1] > 0
    np.testing.assert_array_equal(plan.q[0], paper_scene.start)
    assert (np.diff(plan.t) >= 0).all()
    t, q, qd, qdd = plan.sample(0.05)
    assert t[0] == 0.0 and t[-1] == pytest.approx(plan.duration, abs=1e-9)
    assert q.shape == qd.shape == qdd.shape == (len(t), 5)
    np.testing.assert_allclose(q[0], paper_scene.start, atol=1e-12)
    # The samples are the waypoints' motion: velocities integrate to q.
    np.testing.assert_allclose(np.trapezoid(qd, t, axis=0) if hasattr(np, "trapezoid") else np.trapz(qd, t, axis=0),
                               q[-1] - q[0], atol=5e-2)
    # The same seed, the same plan.
    again = planar.plan(paper_scene, seed=1, timeout=30.0)
    np.testing.assert_array_equal(again.q, plan.q)
    with pytest.raises(planar.InvalidInputError, match="dt"):
        plan.sample(0.0)
    with pytest.raises(planar.InvalidInputError, match="dt"):
        plan.sample(1e-12)


def test_plan_json_is_the_clis(paper_scene, scenes, cli, tmp_path):
    plan = planar.plan(paper_scene, seed=1, timeout=30.0)
    code, out, err = cli("plan", scenes / "paper.toml", "--seed", "1", "--timeout-ms", "30000")
    assert code == 0, err
    assert json.loads(plan.to_json()) == json.loads(out)


def test_no_path_and_bad_arguments(scenes, paper_scene):
    scene = planar.Scene.load(scenes / "goal-in-zone.toml")
    with pytest.raises(planar.NoPathError, match="safety zone"):
        planar.plan(scene)
    with pytest.raises(planar.InvalidInputError, match="timeout"):
        planar.plan(paper_scene, timeout=-1)
    with pytest.raises(planar.InvalidInputError, match="method"):
        planar.plan(paper_scene, method="magic")


# ---------------------------------------------------------------- pickles


def test_robots_scenes_and_solvers_pickle(paper, paper_scene):
    r = pickle.loads(pickle.dumps(paper))
    q = random_q(paper, 100)
    np.testing.assert_array_equal(r.fk(q), paper.fk(q))
    np.testing.assert_array_equal(r.limits, paper.limits)
    assert r._repr_svg_() == paper._repr_svg_()
    s = pickle.loads(pickle.dumps(paper_scene))
    np.testing.assert_array_equal(s.start, paper_scene.start)
    assert s.svg() == paper_scene.svg()
    solver = pickle.loads(pickle.dumps(planar.IkSolver(paper)))
    targets = paper.fk(q)
    np.testing.assert_array_equal(solver.solve(targets).q, planar.IkSolver(paper).solve(targets).q)


# ---------------------------------------------------------------- pictures


def test_pictures_are_the_clis(paper, paper_scene, robots, scenes, cli, tmp_path):
    code, out, err = cli("render", robots / "paper-5dof.toml", "--svg", "-")
    assert code == 0, err
    assert paper._repr_svg_() == out
    code, out, err = cli("render", scenes / "paper.toml", "--svg", "-")
    assert paper_scene._repr_svg_() == out
    plan = planar.plan(paper_scene, seed=1, timeout=30.0)
    plan_file = tmp_path / "plan.json"
    plan_file.write_text(plan.to_json())
    code, out, err = cli("render", scenes / "paper.toml", "--plan", plan_file, "--svg", "-")
    assert code == 0, err
    assert plan._repr_svg_() == out
    code, out, err = cli("render", scenes / "paper.toml", "--plan", plan_file, "--animate", "--svg", "-")
    assert code == 0, err
    assert plan.animate() == out


def test_animation(paper_scene, tmp_path):
    plan = planar.plan(paper_scene, seed=1, timeout=30.0)
    path = tmp_path / "a.svg"
    svg = plan.animate(path)
    assert path.read_text() == svg
    assert svg.startswith("<svg") and svg.rstrip().endswith("</svg>")
    assert svg.count("<animate ") == 4 * 5 + 2 * 5
    import xml.etree.ElementTree as ET

    root = ET.parse(io.StringIO(svg)).getroot()
    ns = "{http://www.w3.org/2000/svg}"
    anim = root.find(f".//{ns}line[@id='link-5']/{ns}animate[@attributeName='x2']")
    values = [float(v) for v in anim.get("values").split(";")]
    assert values[0] != values[-1]
    assert float(anim.get("dur").rstrip("s")) == pytest.approx(plan.duration, abs=1e-3)
    # The end point's x at the last frame is the plan's last waypoint's.
    assert values[-1] == pytest.approx(paper_scene.robot.fk(plan.q[-1])[0], abs=1e-3)


def test_svg_at_a_q(paper):
    assert "arm at q =" in paper.svg(np.zeros(5))
    with pytest.raises(planar.InvalidInputError):
        paper.svg(np.zeros(3))
    with pytest.raises(planar.InvalidInputError):
        paper.svg(np.full(5, np.nan))


def test_help_reads_well():
    doc = planar.IkSolver.solve.__doc__
    assert "planar.UNREACHABLE" in doc and "GIL" in planar.IkSolver.__doc__
    assert "radians" in planar.Robot.fk.__doc__
