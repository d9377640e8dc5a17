//! The solver does not depend on the scale: arms whose links differ by up
//! to six orders of magnitude, at overall scales from 1e-6 to 1e6, solve
//! every FK-made target (pose and position) with an FK-verified answer
//! within their tolerance, and call none of them unreachable.
//!
//! Two tolerances are checked. The output tolerance of `planar ik`
//! ([`Tolerance::output_for`]: 1e-6 length units, or 1e-13 of the arm's
//! scale where f64 cannot resolve 1e-6), which the default solver holds;
//! and a tolerance relative to the reach (1e-8 of it, floored at the same
//! resolution), with which the whole problem is scale-free. Default runs
//! are cheap; `PROPTEST_CASES=2000` runs deep.

use planar_geometry::{DVec2, Transform2};
use planar_ik_projection::{IkOptions, Outcome, Solver, Target, Tolerance};
use planar_kinematics::{Joint, Robot};
use proptest::prelude::*;

use planar_kinematics::proptest_cases as cases;

/// One joint of an arm of overall scale `scale`: its length `scale` x
/// 10^(0..6) (`decades`), revolute (+-170 degrees, or random limits) or
/// prismatic with a stroke of that length.
fn joint(scale: f64) -> impl Strategy<Value = Joint> {
    (
        0.0..6.0f64,
        prop_oneof![3 => Just(None), 1 => (0.0..1.0f64, -1.5..1.5f64).prop_map(Some)],
        prop_oneof![Just(None), (-180.0..150.0f64, 5.0..300.0f64).prop_map(Some)],
    )
        .prop_map(move |(decades, prismatic, limits)| {
            let length = scale * 10f64.powf(decades);
            match (prismatic, limits) {
                (Some((from, angle)), _) => {
                    let lo = from * length;
                    Joint::prismatic(angle, [lo, lo + length]).unwrap()
                }
                (None, None) => Joint::revolute_deg(length, [-170.0, 170.0]).unwrap(),
                (None, Some((lo, width))) => {
                    Joint::revolute_deg(length, [lo, (lo + width).min(360.0)]).unwrap()
                }
            }
        })
}

/// An arm of 2 to `max_joints` joints at a scale of 1e-6 to 1e6, its base
/// anywhere within a reach of the origin, turned anyhow.
fn arm(max_joints: usize) -> impl Strategy<Value = Robot> {
    (-6.0..6.0f64)
        .prop_flat_map(move |e| {
            (
                prop::collection::vec(joint(10f64.powf(e)), 2..=max_joints),
                (-3.0..3.0f64, -1.0..1.0f64, -1.0..1.0f64),
            )
        })
        .prop_map(|(joints, (angle, x, y))| {
            let reach: f64 = joints.iter().map(Joint::max_h).sum();
            let base = Transform2::new(angle, reach * DVec2::new(x, y));
            Robot::new("scaled", base, joints).unwrap()
        })
}

/// Solves `count` FK targets of `robot` in both modes with `solver`: every
/// one must be solved, within the limits, to the solver's tolerance.
fn round_trips(
    robot: &Robot,
    solver: &Solver,
    seed: u64,
    count: usize,
) -> Result<(), TestCaseError> {
    let tol = solver.options().tolerance;
    for q in robot.sample_seeded(seed, count) {
        let end = robot.fk(&q);
        for target in [
            Target::Pose {
                position: end.translation,
                phi: end.angle,
            },
            Target::Position(end.translation),
        ] {
            match solver.solve(&target) {
                Outcome::Solved(s) => {
                    prop_assert!(robot.within_limits(&s.q, 0.0), "limits: {:?}", s.q);
                    // Verified here by FK, not by the solver's own report.
                    let errors = solver.errors(&target, &s.q);
                    prop_assert!(
                        tol.admits(errors),
                        "{target:?} from q = {q:?}: {errors:?} beyond {tol:?}"
                    );
                }
                Outcome::Unreachable(why) => {
                    return Err(TestCaseError::fail(format!(
                        "{target:?}, made from q = {q:?}, called unreachable: {why}"
                    )));
                }
                Outcome::Failed => {
                    return Err(TestCaseError::fail(format!(
                        "{target:?}, made from q = {q:?}, failed"
                    )));
                }
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(64)))]

    /// The default solver (what `planar ik` runs) meets the output
    /// tolerance on every FK target of arms of any ratio and scale.
    #[test]
    fn ratio_arms_at_any_scale_meet_the_output_tolerance(robot in arm(4), seed in any::<u64>()) {
        let solver = Solver::new(&robot);
        prop_assert_eq!(solver.options().tolerance, Tolerance::output_for(&robot));
        round_trips(&robot, &solver, seed, 12)?;
    }

    /// With a tolerance relative to the reach the problem is scale-free:
    /// the same arms meet 1e-8 of their reach (or the resolution of f64).
    #[test]
    fn ratio_arms_at_any_scale_meet_a_relative_tolerance(robot in arm(4), seed in any::<u64>()) {
        let options = IkOptions {
            tolerance: Tolerance::OUTPUT.relative_to(&robot, 1e-8),
            ..IkOptions::default()
        };
        let solver = Solver::with_options(&robot, options);
        let expected = (1e-6f64).min(1e-8 * robot.max_reach()).max(Tolerance::resolution(&robot));
        prop_assert_eq!(solver.options().tolerance.position, expected);
        round_trips(&robot, &solver, seed, 12)?;
    }
}

/// The ratio arm of issue 24 item 6: links 1e6, 1 and 1e-6, +-170 degrees.
fn ratio_arm() -> Robot {
    let joint = |link| Joint::revolute_deg(link, [-170.0, 170.0]).unwrap();
    Robot::new(
        "ratio",
        Transform2::IDENTITY,
        vec![joint(1e6), joint(1.0), joint(1e-6)],
    )
    .unwrap()
}

/// Steering joint 1 by the law of cosines, (d^2 + h^2 - r^2) / 2 d h with
/// d ~ 1e6 and r ~ 1, lost the sub-chain's span of 2e-6 in the rounding of
/// 1e12: 5 of 1,000 position targets `failed`, the rest met to 4.7e-7.
#[test]
fn the_ratio_arm_meets_every_position_target() {
    let robot = ratio_arm();
    let solver = Solver::new(&robot);
    let issue = DVec2::new(-634805.3415136717, -772673.3969433695);
    let known = [-129.4055010592398f64, -0.3754338223684495, 82.9679999588552].map(f64::to_radians);
    assert!(robot.fk(&known).translation.distance(issue) < 2e-8);
    let mut targets = vec![issue];
    targets.extend(
        robot
            .sample_seeded(1, 1000)
            .iter()
            .map(|q| robot.fk(q).translation),
    );
    let mut worst: f64 = 0.0;
    for target in targets {
        let target = Target::Position(target);
        let Outcome::Solved(s) = solver.solve(&target) else {
            panic!("{target:?}: {:?}", solver.solve(&target));
        };
        assert!(robot.within_limits(&s.q, 0.0));
        worst = worst.max(solver.errors(&target, &s.q).position);
    }
    // The arithmetic resolves 2.2e-16 x 1e6: answers are polished to 1e-7.
    assert!(worst <= 1e-7, "worst position error {worst}");
}

/// In pose mode the wrist is met by the circle construction of joints 1
/// and 2 (links 1e6 and 1), whose elbow height sqrt(ra^2 - along^2) lost
/// everything to the rounding of 1e12: 854 of 1,000 targets needed the
/// search. Now the closed form answers all of them.
#[test]
fn the_ratio_arm_meets_pose_targets_in_closed_form() {
    let robot = ratio_arm();
    let solver = Solver::new(&robot);
    for q in robot.sample_seeded(2, 1000) {
        let end = robot.fk(&q);
        let target = Target::Pose {
            position: end.translation,
            phi: end.angle,
        };
        let Outcome::Solved(s) = solver.solve(&target) else {
            panic!("{target:?}: {:?}", solver.solve(&target));
        };
        assert_eq!(s.stage, planar_ik_projection::IkStage::Projection, "{q:?}");
        assert!(solver.errors(&target, &s.q).position <= 1e-7);
    }
}

/// An arm whose coordinates reach 1e12 cannot be resolved to 1e-6 (f64
/// spaces them 1.2e-4 apart there): the tolerance is 1e-13 of its scale,
/// documented in docs/formats.md, and every target is met to it.
#[test]
fn huge_arms_are_held_to_the_resolution_of_their_coordinates() {
    let joint = |link| Joint::revolute_deg(link, [-170.0, 170.0]).unwrap();
    let robot = Robot::new(
        "huge",
        Transform2::new(0.3, DVec2::new(4e11, -3e11)),
        vec![joint(7e11), joint(2e11), joint(1e11)],
    )
    .unwrap();
    let tol = Tolerance::output_for(&robot);
    assert!((tol.position - 0.15).abs() < 1e-12, "{tol:?}");
    assert_eq!(tol.orientation, Tolerance::OUTPUT.orientation);
    let solver = Solver::new(&robot);
    assert_eq!(solver.options().tolerance, tol);
    round_trips(&robot, &solver, 3, 200).unwrap();
    // Below 1e7 nothing changes: 1e-6 stands.
    assert_eq!(
        Tolerance::output_for(&planar_kinematics::paper_robot()),
        Tolerance::OUTPUT
    );
}

/// A stroke moved by damped least squares as a unit vector's column: past
/// a reach of 1e8 it barely moved against the revolute columns (of the
/// order of the reach), so an arm R, R, P solved no pose target at scale
/// 1e6 and most at scale 1. Strokes are now solved for in units of the
/// reach.
#[test]
fn strokes_are_solved_for_at_any_scale() {
    for scale in [1e-3, 1.0, 1e3, 1e6] {
        let robot = Robot::new(
            "rrp",
            Transform2::IDENTITY,
            vec![
                Joint::revolute_deg(7.6 * scale, [-170.0, 170.0]).unwrap(),
                Joint::revolute_deg(0.22 * scale, [-170.0, 170.0]).unwrap(),
                Joint::prismatic_deg(20.0, [160.0 * scale, 410.0 * scale]).unwrap(),
            ],
        )
        .unwrap();
        let solver = Solver::new(&robot);
        round_trips(&robot, &solver, 1, 50).unwrap_or_else(|e| panic!("scale {scale}: {e}"));
    }
}
