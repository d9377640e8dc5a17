//! Arms whose links differ by orders of magnitude: the closed form keeps
//! its digits (no squares of lengths subtracted where the lengths differ
//! by orders of magnitude).

use planar_geometry::{DVec2, Transform2};
use planar_ik_projection::{Outcome, Solver, Target};
use planar_kinematics::{Joint, Robot};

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
