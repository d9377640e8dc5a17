//! Integration tests of planar-workspace: witnesses re-checked by FK, and
//! Monte Carlo samples (independent seeds) inside the intervals of their own
//! rays.
#![allow(clippy::unwrap_used, missing_docs, unreachable_pub)]

mod closed_form;
mod oriented;
mod scale;
mod serde;
mod snapshots;
mod validation;

use planar_geometry::{DVec2, wrap_angle};
use planar_kinematics::Robot;
use planar_workspace::{Interval, Workspace, WorkspaceOptions, area, monte_carlo_radii};

fn config_robot(name: &str) -> Robot {
    Robot::load(format!(
        "{}/../../configs/robots/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn check_witnesses(robot: &Robot, alpha: f64, intervals: &[Interval], phi: Option<f64>) {
    let base = robot.base().translation;
    let mut previous = f64::NEG_INFINITY;
    for interval in intervals {
        assert!(interval.r[0] <= interval.r[1]);
        assert!(interval.r[0] > previous, "sorted and separated");
        previous = interval.r[1];
        for (r, q) in interval.r.iter().zip(&interval.witness) {
            assert!(robot.within_limits(q, 0.0));
            let end = robot.fk(q);
            let point = base + *r * DVec2::new(alpha.cos(), alpha.sin());
            assert!(
                end.translation.distance(point) <= 1e-6,
                "witness misses r = {r}"
            );
            if let Some(phi) = phi {
                assert!(wrap_angle(end.angle - phi).abs() <= 1e-6f64.to_radians());
            }
        }
    }
}

#[test]
fn samples_fall_inside_the_intervals_of_their_rays() {
    for name in ["paper-5dof", "planar-3r", "mixed-rprpr"] {
        let robot = config_robot(name);
        let ws = Workspace::new(&robot, None, WorkspaceOptions::default());
        let mut misses = 0;
        let samples = monte_carlo_radii(&robot, 60, 777);
        for &(alpha, r) in &samples {
            let intervals = ws.ray(alpha);
            check_witnesses(&robot, alpha, &intervals, None);
            let inside = intervals
                .iter()
                .any(|i| r >= i.r[0] - 1e-6 && r <= i.r[1] + 1e-6);
            if !inside {
                misses += 1;
            }
        }
        assert_eq!(misses, 0, "{name}: samples outside every interval");
    }
}

#[test]
fn every_configs_robot_gets_the_exact_method() {
    for name in [
        "paper-5dof",
        "planar-2r",
        "planar-3r",
        "redundant-7r",
        "mixed-rprpr",
        "snake-12",
    ] {
        let ws = Workspace::new(&config_robot(name), None, WorkspaceOptions::default());
        assert!(ws.is_exact(), "{name}");
    }
}

#[test]
fn stretched_arm_and_area() {
    let robot = config_robot("paper-5dof");
    let ws = Workspace::new(&robot, None, WorkspaceOptions::default());
    let rays: Vec<Vec<Interval>> = (0..36)
        .map(|k| ws.ray((k as f64 * 10.0).to_radians()))
        .collect();
    // Straight ahead the arm reaches its full 135 cm.
    assert!((rays[0].last().unwrap().r[1] - 135.0).abs() < 1e-6);
    // Joint 1 turns +-70 and the rest fold back: behind the base nothing.
    assert!(rays[18].is_empty() || rays[18][0].r[1] < 135.0);
    let a = area(&rays);
    assert!(a > 0.0 && a < std::f64::consts::PI * 135.0 * 135.0);
    // `Workspace::rays` is the same 36 rays (at the CLI's angles) and area.
    let map = ws.rays(36);
    assert_eq!(map.alpha.len(), 36);
    for (k, (&alpha, intervals)) in map.alpha.iter().zip(&map.intervals).enumerate() {
        assert_eq!(alpha, (k as f64 * 10.0).to_radians());
        assert_eq!(intervals, &rays[k]);
    }
    assert_eq!(map.area(), a);
    assert_eq!(ws.rays(0).area(), 0.0);
}

#[test]
fn constant_orientation_witnesses_hold_the_orientation() {
    let robot = config_robot("planar-3r");
    let phi = 30f64.to_radians();
    let ws = Workspace::new(&robot, Some(phi), WorkspaceOptions::default());
    for k in 0..12 {
        let alpha = (k as f64 * 30.0).to_radians();
        let intervals = ws.ray(alpha);
        check_witnesses(&robot, alpha, &intervals, Some(phi));
    }
}

/// A 2R arm whose elbow turns through 0.01 degrees only: its workspace is
/// an annulus 1.5e-4 wide. The coarse step (2/64) jumps over it; the
/// boundary curves do not.
#[test]
fn a_thin_annulus_is_found_exactly() {
    use planar_geometry::Transform2;
    use planar_kinematics::Joint;
    use planar_workspace::WorkspaceMethod;
    let robot = Robot::new(
        "thin",
        Transform2::IDENTITY,
        vec![
            Joint::revolute_deg(1.0, [-180.0, 180.0]).unwrap(),
            Joint::revolute_deg(1.0, [170.0, 170.01]).unwrap(),
        ],
    )
    .unwrap();
    // |e| = 2 cos(theta2 / 2) for equal links.
    let r_of = |deg: f64| 2.0 * (deg.to_radians() / 2.0).cos();
    let (lo, hi) = (r_of(170.01), r_of(170.0));
    let ws = Workspace::new(&robot, None, WorkspaceOptions::default());
    assert!(ws.is_exact());
    for k in 0..8 {
        let alpha = (k as f64 * 45.0).to_radians();
        let intervals = ws.ray(alpha);
        check_witnesses(&robot, alpha, &intervals, None);
        assert_eq!(intervals.len(), 1, "{intervals:?}");
        assert!((intervals[0].r[0] - lo).abs() < 1e-12);
        assert!((intervals[0].r[1] - hi).abs() < 1e-12);
    }
    // The paper's coarse search alone misses it on most rays.
    let coarse = Workspace::new(
        &robot,
        None,
        WorkspaceOptions {
            method: WorkspaceMethod::Sampled,
            samples: 0,
            ..WorkspaceOptions::default()
        },
    );
    assert!(coarse.ray(0.3).is_empty());
}

mod random_robots {
    use super::*;
    use planar_geometry::Transform2;
    use planar_kinematics::Joint;
    use proptest::prelude::*;

    fn joint() -> impl Strategy<Value = Joint> {
        prop_oneof![
            4 => (
                prop_oneof![1 => Just(0.0), 9 => 0.5f64..40.0],
                -180.0f64..150.0,
                5.0f64..300.0
            )
                .prop_map(|(link, lo, w)| Joint::revolute_deg(link, [lo, (lo + w).min(360.0)]).unwrap()),
            1 => (-90.0f64..90.0, 0.0f64..20.0, 0.5f64..30.0)
                .prop_map(|(a, lo, w)| Joint::prismatic_deg(a, [lo, lo + w]).unwrap()),
        ]
    }

    fn robot() -> impl Strategy<Value = Robot> {
        (
            prop::collection::vec(joint(), 2..=6),
            -3.0f64..3.0,
            -20.0f64..20.0,
            -20.0f64..20.0,
        )
            .prop_map(|(joints, a, x, y)| {
                Robot::new("random", Transform2::new(a, DVec2::new(x, y)), joints).unwrap()
            })
    }

    use planar_kinematics::proptest_cases as cases;

    proptest! {
        #![proptest_config(ProptestConfig { cases: cases(16), ..ProptestConfig::default() })]

        /// The same at a fixed orientation, exact by the reduction to the
        /// sub-chains, prismatic joints anywhere.
        #[test]
        fn constant_orientation_of_random_robots(robot in robot(), phi in -3.1f64..3.1, seed in 0u64..1000) {
            let ws = Workspace::new(&robot, Some(phi), WorkspaceOptions::default());
            prop_assert!(ws.is_exact());
            for (alpha, r) in super::oriented::oriented_samples(&robot, phi, 30, seed) {
                let intervals = ws.ray(alpha);
                check_witnesses(&robot, alpha, &intervals, Some(phi));
                prop_assert!(
                    intervals.iter().any(|i| r >= i.r[0] - 1e-6 && r <= i.r[1] + 1e-6),
                    "r = {r} outside {:?}", intervals.iter().map(|i| i.r).collect::<Vec<_>>()
                );
                prop_assert_eq!(super::false_claims(&robot, alpha, &intervals, Some(phi)), 0);
            }
        }

        /// The outside checkers' test on random robots: uniform samples of
        /// the arm fall inside the intervals of their own rays, and every
        /// witness meets its radius.
        #[test]
        fn samples_of_random_robots_are_inside(robot in robot(), seed in 0u64..1000) {
            let ws = Workspace::new(&robot, None, WorkspaceOptions::default());
            for (alpha, r) in monte_carlo_radii(&robot, 40, seed) {
                let intervals = ws.ray(alpha);
                check_witnesses(&robot, alpha, &intervals, None);
                prop_assert!(
                    intervals.iter().any(|i| r >= i.r[0] - 1e-6 && r <= i.r[1] + 1e-6),
                    "r = {r} outside {:?}", intervals.iter().map(|i| i.r).collect::<Vec<_>>()
                );
                prop_assert_eq!(super::false_claims(&robot, alpha, &intervals, None), 0);
            }
        }
    }
}

/// Points inside the claimed intervals (the middles) that the IK proves
/// out of reach: each would be a radius claimed that cannot be reached.
fn false_claims(robot: &Robot, alpha: f64, intervals: &[Interval], phi: Option<f64>) -> usize {
    use planar_ik_projection::{Outcome, Solver, Target};
    let solver = Solver::new(robot);
    let base = robot.base().translation;
    intervals
        .iter()
        .filter(|i| {
            let position = base + 0.5 * (i.r[0] + i.r[1]) * DVec2::from_angle(alpha);
            let target = match phi {
                Some(phi) => Target::Pose { position, phi },
                None => Target::Position(position),
            };
            matches!(solver.solve(&target), Outcome::Unreachable(_))
        })
        .count()
}

#[test]
fn constant_orientation_samples_fall_inside() {
    for name in [
        "paper-5dof",
        "planar-3r",
        "redundant-7r",
        "planar-2r",
        "mixed-rprpr",
    ] {
        let robot = config_robot(name);
        for phi_deg in [-30.0f64, 45.0, 150.0] {
            let phi = phi_deg.to_radians();
            let ws = Workspace::new(&robot, Some(phi), WorkspaceOptions::default());
            assert!(ws.is_exact(), "{name}");
            for (alpha, r) in oriented::oriented_samples(&robot, phi, 40, 5) {
                let intervals = ws.ray(alpha);
                check_witnesses(&robot, alpha, &intervals, Some(phi));
                assert!(
                    intervals
                        .iter()
                        .any(|i| r >= i.r[0] - 1e-6 && r <= i.r[1] + 1e-6),
                    "{name} phi {phi_deg}: r = {r} outside {:?}",
                    intervals.iter().map(|i| i.r).collect::<Vec<_>>()
                );
            }
        }
    }
}

/// Tolerances relative to the robot's size: an arm of links 1e-6, 7e-7 and
/// 3e-7 has the workspace of the arm of links 10, 7, 3 scaled by 1e-7,
/// inner radius included, in both modes and with or without a tolerance.
#[test]
fn a_tiny_arm_has_the_workspace_of_a_large_one_scaled() {
    use planar_geometry::Transform2;
    use planar_kinematics::Joint;
    let arm = |scale: f64| {
        let joint = |link: f64| Joint::revolute_deg(link * scale, [-170.0, 170.0]).unwrap();
        Robot::new(
            "arm",
            Transform2::IDENTITY,
            vec![joint(10.0), joint(7.0), joint(3.0)],
        )
        .unwrap()
    };
    let (large, tiny) = (arm(1.0), arm(1e-7));
    for phi in [None, Some(30f64.to_radians())] {
        for tolerance in [None, Some(1e-12 * 1e-7)] {
            let options = WorkspaceOptions {
                tolerance,
                ..WorkspaceOptions::default()
            };
            let big = Workspace::new(&large, phi, WorkspaceOptions::default());
            let small = Workspace::new(&tiny, phi, options);
            for k in 0..12 {
                let alpha = (k as f64 * 30.0).to_radians();
                let want: Vec<[f64; 2]> = big.ray(alpha).iter().map(|i| i.r).collect();
                let got: Vec<[f64; 2]> = small.ray(alpha).iter().map(|i| i.r).collect();
                assert_eq!(want.len(), got.len(), "{phi:?} {alpha}: {want:?} {got:?}");
                for (w, g) in want.iter().zip(&got) {
                    for (a, b) in w.iter().zip(g) {
                        assert!((a * 1e-7 - b).abs() <= 1e-9 * 20.0 * 1e-7, "{w:?} {g:?}");
                    }
                }
            }
        }
    }
}
