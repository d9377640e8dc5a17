#!/usr/bin/env python3
"""Writes the scenes rebuilt from OMPL's planar-chain benchmarks into
configs/ (robots and scenes), from their public descriptions:

- horn-N (N = 10, 15, 20, 25, 30): OMPL's demos/KinematicChainBenchmark.cpp
  and demos/KinematicChain.h, createHornEnvironment(N, log(N) / N). A chain
  of N links of length 1/N from the origin, joints in [-180, 180] degrees
  (OMPL's SO(2) joints wrap; ours stop at +-180, which the start and goal
  never need to cross). The horn is two polylines of N - 1 segments each,
  from (1/N, -eps) and (1/N, eps), turning by 180/N degrees per segment,
  of lengths (1 +- pi eps) / N: each becomes a thin polygon (the polyline
  and its offset by eps/5 away from the channel). Start: theta = (0, 180/N,
  ..., 180/N), the chain curled inside the horn; goal: q = (180 - 0.001 rad
  in degrees, 0, ..., 0), stretched out of it to the left. OMPL also forbids
  the chain to cross itself; links here move in parallel planes
  (docs/formats.md), so only the walls count.
- corridor-20: OMPL's demos/PlanarManipulator/PlanarManipulatorPolyWorld.h,
  createCorridorProblem(20): a unit-length chain of 20 links based at
  (0, gap/2) in the box [0, 1.25]^2, two blocks [0, w] x [gap, 1.25 - gap]
  and [w + gap, 1.25] x [gap, 1.25 - gap] with gap = (1.1 pi + ln 20 / 20)
  / 20 and w = 0.625 - gap, the box's sides as walls (the left one 0.002
  behind the base); start stretched along the lower corridor; the goal the
  position ((w + gap) 0.95, min(4 gap, 0.5)), up in the gap between the
  blocks, where most configurations that reach it collide.

- horn-N-self (N = 10, 15, 20, 25, 30): the same horn as OMPL runs it, the
  chain forbidden to cross itself (robots chain-N-self: `self_collision =
  true`, links of width 0, joints +-180); horn-20-continuous and
  horn-30-continuous: the same with OMPL's wrapping joints (robots
  chain-N-continuous: `continuous = true` on every joint).
- corridor-N-self (N = 10, 20): the corridor with self-collision (robots
  corridor-chain-N-self).
- constricted-N-self (N = 10, 20): OMPL's
  demos/PlanarManipulator/PlanarManipulatorPolyWorld.h,
  createConstrictedProblem(N), with the self-collision of its
  PlanarManipulatorCollisionChecker: a unit-length chain of N links based
  at (0, 0.5) in the box [0, 1.25]^2; a corridor of half-width 1/N along
  the first half of the chain, between [0, 0.5] x [0, 0.5 - 1/N] and
  [0, 0.5] x [0.5 + 1/N, 1.25]; a block [0.5 + gap, 1] x [0.5 + gap/2,
  0.5 + gap] with gap = 2 log10(N) / N over the chain's free half; the
  box's sides as walls (the left one 0.002 behind the base). Start
  stretched along y = 0.5 (OMPL's 1e-7 rad per joint, here 0); goal the
  position (0.75, 0.5 + 1.5 gap), above the block (robots
  constricted-chain-N-self).
- wide-arm: one arm with link widths among obstacles (not OMPL's): six
  revolute links 40 to 10 cm long and 8 to 2 cm wide, self-collision with
  self_distance 0.5, k = 1, between a table, a shelf and a post; start
  and goal joint vectors on either side of the post.

Run from the repository root: python3 benches/scripts/ompl_scenes.py
"""

import math
import os

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")


def num(v):
    return repr(float(v))


def chain_robot(n, name, comment, self_collision=False, continuous=False, base=None):
    lines = [f"# {comment}", f'name = "{name}"', 'length_unit = "m"']
    if base is not None:
        lines.append(f"base = [{num(base[0])}, {num(base[1])}, 0.0]")
    if self_collision:
        lines.append("self_collision = true")
    lines.append("")
    for _ in range(n):
        lines += ["[[joints]]", 'type = "revolute"', f"link = {num(1.0 / n)}"]
        lines.append("continuous = true" if continuous else "limits_deg = [-180.0, 180.0]")
        lines.append("")
    return "\n".join(lines)


def polygon(points):
    body = ", ".join(f"[{num(x)}, {num(y)}]" for x, y in points)
    return f"[[obstacles]]\npolygon = [{body}]\n"


def offset_strip(points, t, side):
    """The polyline and its offset by t to one side (+1 left, -1 right),
    as one simple polygon."""
    out = []
    n = len(points)
    for i, (x, y) in enumerate(points):
        # Normal from the neighbouring segments' directions.
        a = points[max(i - 1, 0)]
        b = points[min(i + 1, n - 1)]
        dx, dy = b[0] - a[0], b[1] - a[1]
        length = math.hypot(dx, dy)
        nx, ny = -dy / length * side, dx / length * side
        out.append((x + t * nx, y + t * ny))
    return list(points) + list(reversed(out))


def horn(n, robot=None, note=None):
    eps = math.log(n) / n
    w = 1.0 / n
    walls = []
    for y0, scale, side in [(-eps, w * (1 + math.pi * eps), -1), (eps, w * (1 - math.pi * eps), 1)]:
        x, y, theta = w, y0, 0.0
        pts = [(x, y)]
        for _ in range(n - 1):
            theta += math.pi / n
            x, y = x + math.cos(theta) * scale, y + math.sin(theta) * scale
            pts.append((x, y))
        walls.append(offset_strip(pts, eps / 5, side))
    start = [0.0] + [180.0 / n] * (n - 1)
    goal = [math.degrees(math.pi - 0.001)] + [0.0] * (n - 1)
    text = [
        f"# OMPL's kinematic-chain horn with {n} links (KinematicChainBenchmark.cpp,",
        f"# createHornEnvironment({n}, ln({n})/{n})): the chain starts curled in a",
        "# narrowing, curved channel and must slide out to lie straight to the",
    ]
    if note:
        text += ["# left.", f"# {note}", "# Generated by benches/scripts/ompl_scenes.py, which says how."]
    else:
        text.append("# left. Generated by benches/scripts/ompl_scenes.py, which says how.")
    text += [
        f'robot = "../robots/{robot or f"chain-{n}"}.toml"',
        "safety_distance = 0.0",
        "",
    ]
    for wall in walls:
        text.append(polygon(wall))
    text.append("[start]\nq = [" + ", ".join(num(v) for v in start) + "]\n")
    text.append("[goal]\nq = [" + ", ".join(num(v) for v in goal) + "]\n")
    return "\n".join(text)


def corridor(n, robot=None, note=None):
    size = 1.25
    gap = (1.1 * math.pi + math.log(n) / n) / n
    w = size * 0.5 - gap
    h1, h2 = gap, size - gap
    blocks = [
        [(0, h1), (w, h1), (w, h2), (0, h2)],
        [(w + gap, h1), (size, h1), (size, h2), (w + gap, h2)],
    ]
    t = 0.05
    left = -0.002
    walls = [
        [(left - t, -t), (size + t, -t), (size + t, 0), (left - t, 0)],
        [(left - t, size), (size + t, size), (size + t, size + t), (left - t, size + t)],
        [(left - t, 0), (left, 0), (left, size), (left - t, size)],
        [(size, 0), (size + t, 0), (size + t, size), (size, size)],
    ]
    goal = ((w + gap) * 0.95, min(4 * gap, 0.5))
    text = [
        f"# OMPL's planar-manipulator corridor with {n} links",
        f"# (PlanarManipulatorPolyWorld.h, createCorridorProblem({n})): two blocks",
        "# leave a lower corridor and a narrow vertical gap; the position goal",
        "# is up in the gap, where most configurations that reach it collide.",
    ]
    if note:
        text.append(f"# {note}")
    text += [
        "# Generated by benches/scripts/ompl_scenes.py, which says how.",
        f'robot = "../robots/{robot or f"corridor-chain-{n}"}.toml"',
        "safety_distance = 0.0",
        "",
    ]
    for p in blocks + walls:
        text.append(polygon(p))
    text.append("[start]\nq = [" + ", ".join("0.0" for _ in range(n)) + "]\n")
    text.append(f"[goal]\nposition = [{num(goal[0])}, {num(goal[1])}]\n")
    return "\n".join(text), gap


def box_walls(size, left):
    """The sides of the box [0, size]^2 as walls 0.05 thick, the left one
    at x = left."""
    t = 0.05
    return [
        [(left - t, -t), (size + t, -t), (size + t, 0), (left - t, 0)],
        [(left - t, size), (size + t, size), (size + t, size + t), (left - t, size + t)],
        [(left - t, 0), (left, 0), (left, size), (left - t, size)],
        [(size, 0), (size + t, 0), (size + t, size), (size, size)],
    ]


def constricted(n):
    size = 1.25
    gap = 2.0 * math.log10(n) / n
    inner = 1.0 / n
    y = 0.5
    obstacles = [
        [(0, 0), (0.5, 0), (0.5, y - inner), (0, y - inner)],
        [(0, y + inner), (0.5, y + inner), (0.5, size), (0, size)],
        [(0.5 + gap, y + gap / 2), (1.0, y + gap / 2), (1.0, y + gap), (0.5 + gap, y + gap)],
    ] + box_walls(size, -0.002)
    goal = (0.75, y + 1.5 * gap)
    text = [
        f"# OMPL's planar-manipulator 'constricted' problem with {n} links",
        f"# (PlanarManipulatorPolyWorld.h, createConstrictedProblem({n})), with",
        "# self-collision as OMPL's PlanarManipulatorCollisionChecker: the first",
        "# half of the chain lies in a corridor too narrow to double back in,",
        "# the goal point is above the block over the second half.",
        "# Generated by benches/scripts/ompl_scenes.py, which says how.",
        f'robot = "../robots/constricted-chain-{n}-self.toml"',
        "safety_distance = 0.0",
        "",
    ]
    for p in obstacles:
        text.append(polygon(p))
    text.append("[start]\nq = [" + ", ".join("0.0" for _ in range(n)) + "]\n")
    text.append(f"[goal]\nposition = [{num(goal[0])}, {num(goal[1])}]\n")
    return "\n".join(text)


WIDE_ARM_ROBOT = """# A six-link arm whose links have widths (capsules 8 to 2 cm wide) and may
# not touch each other. Generated by benches/scripts/ompl_scenes.py.
name = "wide-arm"
length_unit = "cm"
self_collision = true
self_distance = 0.5
"""

WIDE_ARM_JOINTS = [
    (40.0, 150.0, 8.0),
    (35.0, 150.0, 6.0),
    (30.0, 150.0, 5.0),
    (20.0, 160.0, 4.0),
    (15.0, 160.0, 3.0),
    (10.0, 160.0, 2.0),
]


def wide_arm():
    lines = [WIDE_ARM_ROBOT]
    for link, limit, width in WIDE_ARM_JOINTS:
        lines += [
            "[[joints]]",
            'type = "revolute"',
            f"link = {num(link)}",
            f"limits_deg = [{num(-limit)}, {num(limit)}]",
            f"width = {num(width)}",
            "max_velocity = 90.0",
            "max_acceleration = 180.0",
            "",
        ]
    robot = "\n".join(lines)
    obstacles = [
        # A table under the arm's reach, a shelf up right, a post between
        # the start and the goal.
        [(-120.0, -30.0), (120.0, -30.0), (120.0, -20.0), (-120.0, -20.0)],
        [(60.0, 70.0), (110.0, 70.0), (110.0, 78.0), (60.0, 78.0)],
        [(-8.0, 95.0), (8.0, 95.0), (8.0, 150.0), (-8.0, 150.0)],
    ]
    text = [
        "# An arm with link widths among obstacles: the capsules keep",
        "# safety_distance + width/2 from the table, the shelf and the post, and",
        "# the links may not touch each other. Generated by",
        "# benches/scripts/ompl_scenes.py.",
        'robot = "../robots/wide-arm.toml"',
        "safety_distance = 1.0",
        "",
    ]
    for p in obstacles:
        text.append(polygon(p))
    text.append("[start]\nq = [10.0, 20.0, 20.0, -30.0, -20.0, 0.0]\n")
    text.append("[goal]\nq = [150.0, -20.0, -30.0, -20.0, -10.0, 0.0]\n")
    return robot, "\n".join(text)


def main():
    robots = os.path.join(ROOT, "configs", "robots")
    scenes = os.path.join(ROOT, "configs", "scenes")
    for n in [10, 15, 20, 25, 30]:
        with open(os.path.join(robots, f"chain-{n}.toml"), "w") as f:
            f.write(chain_robot(n, f"chain-{n}", f"A unit-length chain of {n} equal links (OMPL's kinematic-chain benchmark)."))
        with open(os.path.join(scenes, f"horn-{n}.toml"), "w") as f:
            f.write(horn(n))
    n = 20
    text, gap = corridor(n)
    robot = chain_robot(n, f"corridor-chain-{n}", f"A unit-length chain of {n} links based at (0, gap/2) (OMPL's corridor).")
    robot = robot.replace('length_unit = "m"\n', f'length_unit = "m"\nbase = [0.0, {num(gap / 2)}, 0.0]\n')
    with open(os.path.join(robots, f"corridor-chain-{n}.toml"), "w") as f:
        f.write(robot)
    with open(os.path.join(scenes, f"corridor-{n}.toml"), "w") as f:
        f.write(text)

    # Self-collision, as OMPL's benchmarks run these problems.
    for n in [10, 15, 20, 25, 30]:
        name = f"chain-{n}-self"
        with open(os.path.join(robots, f"{name}.toml"), "w") as f:
            f.write(chain_robot(n, name, f"A unit-length chain of {n} equal links that may not cross itself (OMPL's kinematic-chain benchmark).", self_collision=True))
        with open(os.path.join(scenes, f"horn-{n}-self.toml"), "w") as f:
            f.write(horn(n, name, "The chain may not cross itself (self_collision = true), as in OMPL."))
    for n in [20, 30]:
        name = f"chain-{n}-continuous"
        with open(os.path.join(robots, f"{name}.toml"), "w") as f:
            f.write(chain_robot(n, name, f"A unit-length chain of {n} equal links that may not cross itself, with joints that turn without end (OMPL's SO(2) joints).", self_collision=True, continuous=True))
        with open(os.path.join(scenes, f"horn-{n}-continuous.toml"), "w") as f:
            f.write(horn(n, name, "The chain may not cross itself and its joints turn without end, as in OMPL."))
    for n in [10, 20]:
        gap = (1.1 * math.pi + math.log(n) / n) / n
        name = f"corridor-chain-{n}-self"
        with open(os.path.join(robots, f"{name}.toml"), "w") as f:
            f.write(chain_robot(n, name, f"A unit-length chain of {n} links based at (0, gap/2) that may not cross itself (OMPL's corridor).", self_collision=True, base=(0.0, gap / 2)))
        text, _ = corridor(n, name, "The chain may not cross itself (self_collision = true), as in OMPL.")
        with open(os.path.join(scenes, f"corridor-{n}-self.toml"), "w") as f:
            f.write(text)
        name = f"constricted-chain-{n}-self"
        with open(os.path.join(robots, f"{name}.toml"), "w") as f:
            f.write(chain_robot(n, name, f"A unit-length chain of {n} links based at (0, 0.5) that may not cross itself (OMPL's constricted problem).", self_collision=True, base=(0.0, 0.5)))
        with open(os.path.join(scenes, f"constricted-{n}-self.toml"), "w") as f:
            f.write(constricted(n))
    robot, scene = wide_arm()
    with open(os.path.join(robots, "wide-arm.toml"), "w") as f:
        f.write(robot)
    with open(os.path.join(scenes, "wide-arm.toml"), "w") as f:
        f.write(scene)


if __name__ == "__main__":
    main()
