//! `unreachable` is a proof: targets within the tolerance of the workspace
//! are never called out of reach, however ill-conditioned the arm, and
//! targets that are out of reach are proven so where a proof exists.

use planar_geometry::{DVec2, Transform2};
use planar_ik_projection::{Outcome, Solver, Target, Unreachable};
use planar_kinematics::{Joint, Robot, paper_robot, seeded_rng};
use rand::RngExt;

fn ill_conditioned() -> Robot {
    let joint = |link| Joint::revolute_deg(link, [-170.0, 170.0]).unwrap();
    Robot::new(
        "ill",
        Transform2::IDENTITY,
        vec![joint(100.0), joint(1e-3), joint(1e-3)],
    )
    .unwrap()
}

/// Pose targets of joint vectors near the corners of the box: each joint
/// at a limit less 1e-6 degrees, or anywhere, the target exact or rounded
/// to 6 decimals (within the 1e-6 output tolerance of the exact one).
fn corner_targets(robot: &Robot, count: usize, round: bool) -> Vec<Target> {
    let mut rng = seeded_rng(15);
    let lim = (170.0f64 - 1e-6).to_radians();
    let r6 = |v: f64| if round { (v * 1e6).round() / 1e6 } else { v };
    (0..count)
        .map(|_| {
            let q: Vec<f64> = (0..robot.dof())
                .map(|_| {
                    if rng.random::<f64>() < 0.7 {
                        if rng.random::<bool>() { lim } else { -lim }
                    } else {
                        rng.random_range(-lim..lim)
                    }
                })
                .collect();
            let end = robot.fk(&q);
            let phi_deg = r6(end.angle.to_degrees());
            Target::Pose {
                position: DVec2::new(r6(end.translation.x), r6(end.translation.y)),
                phi: phi_deg.to_radians(),
            }
        })
        .collect()
}

#[test]
fn corner_targets_of_an_ill_conditioned_arm_are_never_unreachable() {
    let robot = ill_conditioned();
    let solver = Solver::new(&robot);
    for round in [false, true] {
        let (mut ok, mut unreachable) = (0, 0);
        let targets = corner_targets(&robot, 500, round);
        for target in &targets {
            match solver.solve(target) {
                Outcome::Solved(s) => {
                    assert!(robot.within_limits(&s.q, 0.0));
                    let errors = solver.errors(target, &s.q);
                    let (pe, oe) = (errors.position, errors.orientation);
                    assert!(pe <= 1e-6 && oe <= 1e-6f64.to_radians());
                    ok += 1;
                }
                Outcome::Unreachable(why) => {
                    eprintln!("{target:?}: {why}");
                    unreachable += 1;
                }
                Outcome::Failed => {}
            }
        }
        assert_eq!(unreachable, 0, "rounded: {round}");
        // The exact targets are all met; a rounded one may need more than
        // 95% of the tolerance and stay undecided.
        let least = if round { 490 } else { 500 };
        assert!(ok >= least, "rounded: {round}: {ok} of 500 met");
    }
}

#[test]
fn out_of_reach_targets_of_a_three_link_arm_are_proven() {
    let robot = ill_conditioned();
    let solver = Solver::new(&robot);
    // The elbow and wrist folded past their limits: theta = (0, 175, 175).
    let q = [0.0, 175f64.to_radians(), 175f64.to_radians()];
    let end = robot.fk(&q);
    let target = Target::Pose {
        position: end.translation,
        phi: end.angle,
    };
    assert_eq!(
        solver.solve(&target),
        Outcome::Unreachable(Unreachable::Exhaustive)
    );
}

#[test]
fn the_base_point_of_the_paper_robot_is_proven_out_of_reach() {
    // Its workspace starts 45 cm from the base (docs/workspace.md).
    let robot = paper_robot();
    let solver = Solver::new(&robot);
    for target in [
        Target::Position(DVec2::ZERO),
        Target::Position(DVec2::new(20.0, 30.0)),
        Target::Pose {
            position: DVec2::ZERO,
            phi: 0.3,
        },
    ] {
        assert!(
            matches!(
                solver.solve(&target),
                Outcome::Unreachable(Unreachable::TooClose { .. })
            ),
            "{target:?}"
        );
    }
}

#[test]
fn orientations_of_many_turns_are_solved_like_their_reduction() {
    let robot = paper_robot();
    let solver = Solver::new(&robot);
    let position = DVec2::new(81.2017, 88.6496);
    let base = Target::Pose {
        position,
        phi: (-30f64).to_radians(),
    };
    assert!(matches!(solver.solve(&base), Outcome::Solved(_)));
    // The same orientation a million turns on (radians; a caller with
    // degrees reduces them modulo 360 first, exactly).
    let target = Target::Pose {
        position,
        phi: (-30f64).to_radians() + 1e6 * std::f64::consts::TAU,
    };
    let Outcome::Solved(s) = solver.solve(&target) else {
        panic!("a million turns on");
    };
    let errors = solver.errors(&target, &s.q);
    let (pe, oe) = (errors.position, errors.orientation);
    assert!(pe <= 1e-9 && oe <= 1e-8, "{pe} {oe}");
}

#[test]
fn non_finite_targets_fail_at_once() {
    let robot = paper_robot();
    let solver = Solver::new(&robot);
    for target in [
        Target::Position(DVec2::new(f64::NAN, 0.0)),
        Target::Pose {
            position: DVec2::new(80.0, 80.0),
            phi: f64::NAN,
        },
        Target::Pose {
            position: DVec2::new(f64::INFINITY, 80.0),
            phi: 0.0,
        },
    ] {
        assert_eq!(solver.solve(&target), Outcome::Failed, "{target:?}");
    }
}
