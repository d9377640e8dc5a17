//! Shared builders: robots, polygons and random scenes.

use core::f64::consts::TAU;
use std::path::{Path, PathBuf};

use planar_collision::CollisionChecker;
use planar_geometry::{DVec2, Polygon, Segment, Transform2};
use planar_kinematics::{Joint, Robot};
use proptest::prelude::*;

pub fn v(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

pub fn poly(points: &[(f64, f64)]) -> Polygon {
    Polygon::new(points.iter().map(|&(x, y)| v(x, y)).collect()).unwrap()
}

pub fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/scenes")
}

/// A chain of revolute joints with the given links, limits +-180 degrees,
/// base at the origin pointing along +x.
pub fn revolute_robot(links: &[f64]) -> Robot {
    let joints = links
        .iter()
        .map(|&l| Joint::revolute_deg(l, [-180.0, 180.0]).unwrap())
        .collect();
    Robot::new("chain", Transform2::IDENTITY, joints).unwrap()
}

/// A random robot: 1 to 6 joints, mostly revolute (links 0 to 4, some of
/// length zero), some prismatic (h in [0, 4]); base near the origin.
pub fn robot_strategy() -> impl Strategy<Value = Robot> {
    (
        proptest::collection::vec((0u8..10, 0.0f64..4.0), 1..7),
        (-1.0f64..1.0, -1.0f64..1.0, -180.0f64..180.0),
    )
        .prop_map(|(joints, (bx, by, b))| {
            let joints = joints
                .into_iter()
                .map(|(kind, len)| match kind {
                    0 => Joint::prismatic_deg(len * 90.0 - 180.0, [0.0, 4.0]).unwrap(),
                    1 => Joint::revolute_deg(0.0, [-180.0, 180.0]).unwrap(),
                    _ => Joint::revolute_deg(len, [-180.0, 180.0]).unwrap(),
                })
                .collect();
            Robot::new("random", Transform2::new(b.to_radians(), v(bx, by)), joints).unwrap()
        })
}

/// A polygon star-shaped about a centre (convex when `convex`), radii
/// scaled by `size`; either winding.
pub fn star_polygon(size: f64, spread: f64) -> impl Strategy<Value = Polygon> {
    (
        proptest::collection::vec((0.55f64..1.0, 0.3f64..1.0), 3..10),
        any::<bool>(),
        any::<bool>(),
        (-spread..spread, -spread..spread),
        0.0f64..TAU,
    )
        .prop_filter_map(
            "degenerate polygon",
            move |(steps, convex, cw, (cx, cy), start)| {
                let total: f64 = steps.iter().map(|s| s.0).sum();
                let mut angle = start;
                let mut points: Vec<DVec2> = steps
                    .iter()
                    .map(|&(step, radius)| {
                        let r = size * if convex { 1.0 } else { radius };
                        let p = v(cx, cy) + r * v(angle.cos(), angle.sin());
                        angle += step / total * TAU;
                        p
                    })
                    .collect();
                if cw {
                    points.reverse();
                }
                Polygon::new(points).ok()
            },
        )
}

/// A random scene: robot, 0 to 6 obstacles around it, k in [0, 1.5] (a
/// quarter of them exactly 0).
pub fn scene_strategy() -> impl Strategy<Value = CollisionChecker> {
    (
        robot_strategy(),
        proptest::collection::vec(star_polygon(2.0, 9.0), 0..7),
        prop_oneof![1 => Just(0.0), 3 => 0.0f64..1.5],
    )
        .prop_filter_map("base in an obstacle", |(robot, obstacles, k)| {
            CollisionChecker::new(robot, obstacles, k).ok()
        })
}

/// A joint vector within the robot's limits, from unit-interval fractions.
pub fn q_from_fractions(robot: &Robot, fractions: &[f64]) -> Vec<f64> {
    robot
        .joints()
        .iter()
        .zip(fractions.iter().cycle())
        .map(|(j, &f)| j.min() + f * (j.max() - j.min()))
        .collect()
}

/// The arm's segments at `q`, from the kinematics crate's joint centres.
pub fn segments(robot: &Robot, q: &[f64]) -> Vec<Segment> {
    robot
        .joint_centres(q)
        .windows(2)
        .map(|w| Segment::new(w[0], w[1]))
        .collect()
}

/// Whether `p` is in the polygon's interior by a margin: inside and more
/// than `eps` from the boundary.
pub fn deep_inside(polygon: &Polygon, p: DVec2, eps: f64) -> bool {
    polygon.contains_point(p)
        && polygon
            .edges()
            .map(|e| e.distance_to_point(p))
            .fold(f64::INFINITY, f64::min)
            > eps
}

pub use planar_kinematics::proptest_cases as cases;

/// A random robot whose links have widths and may not touch each other: 3
/// to 9 joints, mostly revolute (links 0 to 4, one in ten of length zero),
/// some prismatic (h in [0, 4] or [1, 4]), widths 0 to 0.6 (a third of
/// them 0), self_distance 0 to 0.3 (a third of them 0); base near the
/// origin.
pub fn wide_robot_strategy() -> impl Strategy<Value = Robot> {
    (
        proptest::collection::vec((0u8..10, 0.0f64..4.0, 0.0f64..0.6, 0u8..3), 3..10),
        (-1.0f64..1.0, -1.0f64..1.0, -180.0f64..180.0),
        prop_oneof![1 => Just(0.0), 2 => 0.0f64..0.3],
    )
        .prop_map(|(joints, (bx, by, b), gap)| {
            let joints = joints
                .into_iter()
                .map(|(kind, len, width, wide)| {
                    let joint = match kind {
                        0 => Joint::prismatic_deg(len * 90.0 - 180.0, [0.0, 4.0]).unwrap(),
                        1 => Joint::prismatic_deg(len * 90.0 - 180.0, [1.0, 4.0]).unwrap(),
                        2 => Joint::revolute_deg(0.0, [-180.0, 180.0]).unwrap(),
                        _ => Joint::revolute_deg(len.max(0.05), [-180.0, 180.0]).unwrap(),
                    };
                    joint
                        .with_width(if wide == 0 { 0.0 } else { width })
                        .unwrap()
                })
                .collect();
            Robot::new("wide", Transform2::new(b.to_radians(), v(bx, by)), joints)
                .unwrap()
                .with_self_collision(gap)
                .unwrap()
        })
}

/// A random scene for the wide robots: 0 to 4 obstacles around them, k in
/// [0, 1] (a third of them exactly 0).
pub fn wide_scene_strategy() -> impl Strategy<Value = CollisionChecker> {
    (
        wide_robot_strategy(),
        proptest::collection::vec(star_polygon(2.0, 9.0), 0..5),
        prop_oneof![1 => Just(0.0), 2 => 0.0f64..1.0],
    )
        .prop_filter_map("base in an obstacle", |(robot, obstacles, k)| {
            CollisionChecker::new(robot, obstacles, k).ok()
        })
}

/// The pairs of links a self-collision check must keep apart, found
/// independently of the crate: links that are not of length zero at every
/// configuration, ranked base to tip, two or more ranks apart.
pub fn non_adjacent_pairs(robot: &Robot) -> Vec<(usize, usize)> {
    let ranked: Vec<usize> = (0..robot.dof())
        .filter(|&i| robot.joints()[i].max_h() > 0.0)
        .collect();
    let mut out = Vec::new();
    for (rj, &j) in ranked.iter().enumerate() {
        for &i in ranked.iter().take(rj.saturating_sub(1)) {
            out.push((i, j));
        }
    }
    out
}

/// The distance links `i` and `j` must exceed with self-collision.
pub fn required(robot: &Robot, i: usize, j: usize) -> f64 {
    0.5 * (robot.joints()[i].width() + robot.joints()[j].width()) + robot.self_distance()
}

/// Reference verdict of one configuration by brute force with the geometry
/// crate's own distances: `Some(true)` free, `Some(false)` not free, `None`
/// too close to the boundary of the predicate to call (within `eps`). Each
/// link keeps k + w / 2 from obstacles and, with self-collision, more than
/// its required distance from every non-adjacent link.
pub fn reference_free(checker: &CollisionChecker, q: &[f64], eps: f64) -> Option<bool> {
    let robot = checker.robot();
    let mut undecided = false;
    let segs = segments(robot, q);
    for (l, s) in segs.iter().enumerate() {
        let k = checker.safety_distance() + 0.5 * robot.joints()[l].width();
        for p in checker.obstacles() {
            let d = p.distance_to_segment(s);
            if k > 0.0 {
                if d < k - eps {
                    return Some(false);
                }
                if d < k + eps {
                    undecided = true;
                }
            } else if d <= eps {
                // Touching or entering: sample the segment for interior points.
                let inside =
                    (0..=2000).any(|i| deep_inside(p, s.point_at(i as f64 / 2000.0), 1e-6));
                if inside {
                    return Some(false);
                }
                undecided = true;
            }
        }
    }
    if robot.self_collision() {
        for (i, j) in non_adjacent_pairs(robot) {
            let d = segs[i].distance_to_segment(&segs[j]);
            let r = required(robot, i, j);
            if d < r - eps {
                return Some(false);
            }
            if d <= r + eps {
                undecided = true;
            }
        }
    }
    if undecided { None } else { Some(true) }
}

/// The straight interpolation of two joint vectors at `t` in [0, 1].
pub fn lerp(qa: &[f64], qb: &[f64], t: f64) -> Vec<f64> {
    qa.iter().zip(qb).map(|(a, b)| a + t * (b - a)).collect()
}

/// A quadratic Bezier curve in joint space whose control points lie within
/// the limits (so does the curve), with the bounds the planner's blends
/// give [`CollisionChecker::check_curve`].
pub struct Bezier {
    p0: Vec<f64>,
    c: Vec<f64>,
    p1: Vec<f64>,
}

impl Bezier {
    /// The curve from the joint vector at fractions `fa` of the limits,
    /// with control point and end moved `shrink` of the way towards those
    /// at `fc` and `fb`.
    pub fn from_fractions(robot: &Robot, fa: &[f64], fc: &[f64], fb: &[f64], shrink: f64) -> Self {
        let p0 = q_from_fractions(robot, fa);
        let c = lerp(&p0, &q_from_fractions(robot, fc), shrink);
        let p1 = lerp(&p0, &q_from_fractions(robot, fb), shrink);
        Bezier { p0, c, p1 }
    }

    /// The joint vector at `t` in [0, 1].
    pub fn at(&self, t: f64) -> Vec<f64> {
        let w = 1.0 - t;
        (0..self.p0.len())
            .map(|i| w * w * self.p0[i] + 2.0 * t * w * self.c[i] + t * t * self.p1[i])
            .collect()
    }

    /// Bounds on |dq_i/dt| along the curve.
    pub fn speed(&self) -> Vec<f64> {
        (0..self.p0.len())
            .map(|i| {
                2.0 * (self.c[i] - self.p0[i])
                    .abs()
                    .max((self.p1[i] - self.c[i]).abs())
            })
            .collect()
    }

    /// Bounds on |q_i| along the curve.
    pub fn largest(&self) -> Vec<f64> {
        (0..self.p0.len())
            .map(|i| self.p0[i].abs().max(self.c[i].abs()).max(self.p1[i].abs()))
            .collect()
    }

    /// The first of `samples + 1` evenly spaced points of the curve that the
    /// brute-force reference calls not free, if any.
    pub fn first_sampled_collision(
        &self,
        checker: &CollisionChecker,
        samples: usize,
    ) -> Option<f64> {
        (0..=samples)
            .map(|k| k as f64 / samples as f64)
            .find(|&t| reference_free(checker, &self.at(t), 1e-9) == Some(false))
    }

    /// [`CollisionChecker::check_curve`] on this curve with default options.
    pub fn check(&self, checker: &CollisionChecker) -> planar_collision::MotionCheck {
        let at = |t: f64, q: &mut [f64]| q.copy_from_slice(&self.at(t));
        checker.check_curve(
            &at,
            &self.speed(),
            &self.largest(),
            &planar_collision::MotionOptions::default(),
        )
    }
}
