//! The constant-orientation workspace of arms with prismatic joints, and
//! degenerate workspaces: dense samples inside the intervals of their rays
//! (no miss), points inside the intervals solved by the IK (no false
//! claim), workspaces that are a point or a segment.

use planar_geometry::{DVec2, Transform2};
use planar_ik_projection::{Outcome, Solver, Target};
use planar_kinematics::{Joint, Robot, seeded_rng};
use planar_workspace::{Workspace, WorkspaceOptions};
use rand::RngExt;

use super::{check_witnesses, config_robot};

/// End points at orientation `phi` as (polar angle, radius): uniform
/// joints, then one revolute joint chosen at random turned to meet `phi`
/// where its limits allow.
pub(crate) fn oriented_samples(
    robot: &Robot,
    phi: f64,
    count: usize,
    seed: u64,
) -> Vec<(f64, f64)> {
    let revolute: Vec<usize> = (0..robot.dof())
        .filter(|&j| robot.joints()[j].is_revolute())
        .collect();
    if revolute.is_empty() {
        return Vec::new();
    }
    let base = robot.base().translation;
    let mut rng = seeded_rng(seed ^ 0x0e1e);
    robot
        .sample_seeded(seed, count)
        .into_iter()
        .filter_map(|mut q| {
            let j = revolute[rng.random_range(0..revolute.len())];
            let joint = robot.joints()[j];
            let want = q[j] + phi - robot.fk(&q).angle;
            let k = ((joint.min() - want) / std::f64::consts::TAU).ceil();
            let theta = want + k * std::f64::consts::TAU;
            (theta <= joint.max()).then(|| {
                q[j] = theta;
                let v = robot.fk(&q).translation - base;
                (v.y.atan2(v.x), v.length())
            })
        })
        .collect()
}

/// Misses of `count` samples, and the interior points of the claimed
/// intervals (at a quarter, half and three quarters) the IK proves out of
/// reach or cannot solve.
fn dense_check(robot: &Robot, phi: f64, count: usize, seed: u64) -> (usize, usize, usize) {
    let ws = Workspace::new(robot, Some(phi), WorkspaceOptions::default());
    assert!(ws.is_exact(), "{} at {phi}", robot.name());
    let solver = Solver::new(robot);
    let base = robot.base().translation;
    let (mut misses, mut false_claims, mut undecided) = (0, 0, 0);
    for (alpha, r) in oriented_samples(robot, phi, count, seed) {
        let intervals = ws.ray(alpha);
        check_witnesses(robot, alpha, &intervals, Some(phi));
        if !intervals
            .iter()
            .any(|i| r >= i.r[0] - 1e-6 && r <= i.r[1] + 1e-6)
        {
            misses += 1;
        }
        let u = DVec2::from_angle(alpha);
        for i in &intervals {
            for f in [0.25, 0.5, 0.75] {
                let position = base + (i.r[0] + f * (i.r[1] - i.r[0])) * u;
                match solver.solve(&Target::Pose { position, phi }) {
                    Outcome::Solved(_) => {}
                    Outcome::Unreachable(_) => false_claims += 1,
                    Outcome::Failed => undecided += 1,
                }
            }
        }
    }
    (misses, false_claims, undecided)
}

const ORIENTATIONS: [f64; 6] = [0.0, 30.0, 90.0, -60.0, 170.0, -135.0];

fn joint_r(link: f64, lo: f64, hi: f64) -> Joint {
    Joint::revolute_deg(link, [lo, hi]).unwrap()
}

fn joint_p(angle: f64, lo: f64, hi: f64) -> Joint {
    Joint::prismatic_deg(angle, [lo, hi]).unwrap()
}

/// Arms with prismatic joints before, between and after the revolute ones.
fn prismatic_arms() -> Vec<Robot> {
    let base = Transform2::new(0.3, DVec2::new(2.0, -1.0));
    let mut arms = vec![config_robot("mixed-rprpr")];
    for (name, joints) in [
        (
            "prr",
            vec![
                joint_p(30.0, 5.0, 25.0),
                joint_r(20.0, -120.0, 100.0),
                joint_r(10.0, -90.0, 150.0),
            ],
        ),
        (
            "rrp",
            vec![
                joint_r(20.0, -150.0, 150.0),
                joint_r(15.0, -100.0, 120.0),
                joint_p(-40.0, 0.0, 12.0),
            ],
        ),
        (
            "rprp",
            vec![
                joint_r(5.0, -170.0, 60.0),
                joint_p(0.0, 10.0, 30.0),
                joint_r(12.0, -135.0, 135.0),
                joint_p(90.0, 2.0, 9.0),
            ],
        ),
    ] {
        arms.push(Robot::new(name, base, joints).unwrap());
    }
    arms
}

#[test]
fn arms_with_prismatic_joints_at_six_orientations() {
    for robot in prismatic_arms() {
        for phi_deg in ORIENTATIONS {
            let (misses, false_claims, undecided) =
                dense_check(&robot, phi_deg.to_radians(), 300, 31);
            assert_eq!(
                (misses, false_claims, undecided),
                (0, 0, 0),
                "{} at phi = {phi_deg}: (misses, false claims, undecided)",
                robot.name()
            );
        }
    }
}

/// The ray of the issue: mixed-rprpr at phi = 30 on the ray at 78 degrees
/// reaches from r = 27.48 (the IK solves 27.5 and 40), where the sampled
/// search reported [48.9, 103.9].
#[test]
fn mixed_rprpr_ray_78_reaches_from_27_48() {
    let robot = config_robot("mixed-rprpr");
    let phi = 30f64.to_radians();
    let alpha = 78f64.to_radians();
    let ws = Workspace::new(&robot, Some(phi), WorkspaceOptions::default());
    assert!(ws.is_exact());
    let intervals = ws.ray(alpha);
    let solver = Solver::new(&robot);
    for r in [27.5, 40.0] {
        let position = robot.base().translation + r * DVec2::from_angle(alpha);
        assert!(matches!(
            solver.solve(&Target::Pose { position, phi }),
            Outcome::Solved(_)
        ));
        assert!(
            intervals.iter().any(|i| i.r[0] <= r && r <= i.r[1]),
            "r = {r} outside {:?}",
            intervals.iter().map(|i| i.r).collect::<Vec<_>>()
        );
    }
}

fn radii(ws: &Workspace, alpha: f64) -> Vec<[f64; 2]> {
    ws.ray(alpha).iter().map(|i| i.r).collect()
}

#[test]
fn a_fixed_slide_and_a_link_at_one_orientation_are_a_point() {
    let robot = Robot::new(
        "point",
        Transform2::IDENTITY,
        vec![joint_p(0.0, 0.0, 0.0), joint_r(5.0, -90.0, 90.0)],
    )
    .unwrap();
    let ws = Workspace::new(&robot, Some(0.0), WorkspaceOptions::default());
    assert!(ws.is_exact());
    let got = radii(&ws, 0.0);
    assert_eq!(got.len(), 1, "{got:?}");
    assert!((got[0][0] - 5.0).abs() < 1e-12 && (got[0][1] - 5.0).abs() < 1e-12);
    assert!(radii(&ws, 0.1).is_empty());
}

#[test]
fn a_slide_and_a_link_at_one_orientation_are_a_segment() {
    let robot = Robot::new(
        "segment",
        Transform2::IDENTITY,
        vec![joint_p(0.0, 0.0, 10.0), joint_r(5.0, -90.0, 90.0)],
    )
    .unwrap();
    let ws = Workspace::new(&robot, Some(0.0), WorkspaceOptions::default());
    assert!(ws.is_exact());
    let got = radii(&ws, 0.0);
    assert_eq!(got.len(), 1, "{got:?}");
    assert!((got[0][0] - 5.0).abs() < 1e-12 && (got[0][1] - 15.0).abs() < 1e-12);
    // Across the segment: a slanted slide, met by each ray at one point.
    let slanted = Robot::new(
        "slanted",
        Transform2::new(0.0, DVec2::new(0.0, -5.0)),
        vec![joint_p(90.0, 0.0, 10.0), joint_r(5.0, -180.0, 0.0)],
    )
    .unwrap();
    // phi = 0: theta2 = -90, the end at (5, -5 + h): the segment x = 5.
    let ws = Workspace::new(&slanted, Some(0.0), WorkspaceOptions::default());
    assert!(ws.is_exact());
    let got = radii(&ws, 45f64.to_radians());
    let want = 5.0 * 2f64.sqrt();
    assert_eq!(got.len(), 1, "{got:?}");
    assert!((got[0][0] - want).abs() < 1e-9 && (got[0][1] - want).abs() < 1e-9);
}

#[test]
fn a_robot_with_every_joint_fixed_reaches_one_point() {
    let robot = Robot::new(
        "fixed",
        Transform2::IDENTITY,
        vec![joint_r(3.0, 0.0, 0.0), joint_p(90.0, 4.0, 4.0)],
    )
    .unwrap();
    // The end at (3, 4): r = 5 on the ray at atan2(4, 3).
    let alpha = 4f64.atan2(3.0);
    for phi in [None, Some(90f64.to_radians())] {
        let ws = Workspace::new(&robot, phi, WorkspaceOptions::default());
        assert!(ws.is_exact());
        let got = radii(&ws, alpha);
        assert_eq!(got.len(), 1, "{phi:?}: {got:?}");
        assert!((got[0][0] - 5.0).abs() < 1e-12, "{got:?}");
    }
    // At another orientation it reaches nothing.
    let ws = Workspace::new(&robot, Some(0.0), WorkspaceOptions::default());
    assert!(radii(&ws, alpha).is_empty());
}

/// Position targets on the boundary of mixed-rprpr's workspace (the
/// interval endpoints, exact to their witnesses) are all solved: their
/// answers are singular, where the IK's Newton steps used to stall.
#[test]
fn boundary_targets_of_mixed_rprpr_are_solved() {
    let robot = config_robot("mixed-rprpr");
    let ws = Workspace::new(&robot, None, WorkspaceOptions::default());
    let solver = Solver::new(&robot);
    let base = robot.base().translation;
    let (mut solved, mut total) = (0, 0);
    for k in 0..150 {
        let alpha = 0.01 + 0.0419 * k as f64;
        for interval in ws.ray(alpha) {
            for r in interval.r {
                total += 1;
                let target = Target::Position(base + r * DVec2::from_angle(alpha));
                if matches!(solver.solve(&target), Outcome::Solved(_)) {
                    solved += 1;
                }
            }
        }
    }
    assert_eq!(solved, total);
    assert!(total >= 250, "{total}");
}

/// Forty joints, revolute and prismatic mixed, at a fixed orientation: the
/// enumeration stays within its budget (it used to take 2^(n-d-1) limit
/// vectors: 24 joints took 3 GB, 40 were killed for memory), the result
/// says which method answered, and every witness meets its radius and the
/// orientation by FK.
#[test]
fn forty_joints_at_a_fixed_orientation_stay_bounded() {
    let mut rng = seeded_rng(40);
    let joints: Vec<Joint> = (0..40)
        .map(|i| {
            if i % 5 == 4 {
                joint_p(
                    rng.random_range(-30.0..30.0),
                    0.0,
                    rng.random_range(0.1..0.5),
                )
            } else {
                let lo = rng.random_range(-120.0..-10.0);
                joint_r(
                    rng.random_range(0.2..1.0),
                    lo,
                    rng.random_range(10.0..120.0),
                )
            }
        })
        .collect();
    let robot = Robot::new("forty", Transform2::IDENTITY, joints).unwrap();
    let phi = 0.7;
    let ws = Workspace::new(&robot, Some(phi), WorkspaceOptions::default());
    eprintln!("forty joints: exact = {}", ws.is_exact());
    let mut reached = 0;
    for k in 0..8 {
        let alpha = k as f64 * std::f64::consts::TAU / 8.0;
        let intervals = ws.ray(alpha);
        check_witnesses(&robot, alpha, &intervals, Some(phi));
        reached += intervals.len();
    }
    assert!(reached > 0, "a forty-joint arm reaches some ray");
}
