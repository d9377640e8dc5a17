//! FK -> IK round trips on random robots (revolute and prismatic joints,
//! tight and asymmetric limits, offset bases, zero-length links): every
//! answer is re-checked by FK and the limits, and no reachable target is
//! called unreachable.

use planar_geometry::{DVec2, Transform2, wrap_angle};
use planar_ik_projection::{Outcome, Solver, Target};
use planar_kinematics::{Joint, Robot};
use proptest::prelude::*;

fn joint() -> impl Strategy<Value = Joint> {
    prop_oneof![
        4 => (prop_oneof![1 => Just(0.0), 6 => 0.5..60.0f64], -180.0..150.0f64, 5.0..300.0f64)
            .prop_map(|(link, lo, w)| Joint::revolute_deg(link, [lo, (lo + w).min(360.0)]).unwrap()),
        1 => (-90.0..90.0f64, 0.0..30.0f64, 0.5..30.0f64)
            .prop_map(|(a, lo, w)| Joint::prismatic_deg(a, [lo, lo + w]).unwrap()),
    ]
}

fn robot(max_joints: usize) -> impl Strategy<Value = Robot> {
    (
        prop::collection::vec(joint(), 2..=max_joints),
        (-50.0..50.0f64, -50.0..50.0f64, -180.0..180.0f64),
    )
        .prop_map(|(joints, (x, y, a))| {
            Robot::new(
                "random",
                Transform2::new(a.to_radians(), DVec2::new(x, y)),
                joints,
            )
            .unwrap()
        })
}

fn check(robot: &Robot, pose: bool, seed: u64, count: usize) -> Result<usize, TestCaseError> {
    let solver = Solver::new(robot);
    let mut failed = 0;
    for q in robot.sample_seeded(seed, count) {
        let end = robot.fk(&q);
        let target = if pose {
            Target::Pose {
                position: end.translation,
                phi: end.angle,
            }
        } else {
            Target::Position(end.translation)
        };
        match solver.solve(&target) {
            Outcome::Solved(s) => {
                prop_assert!(robot.within_limits(&s.q, 0.0), "limits: {:?}", s.q);
                let got = robot.fk(&s.q);
                prop_assert!(
                    got.translation.distance(end.translation) <= 1e-6,
                    "position"
                );
                if pose {
                    prop_assert!(wrap_angle(got.angle - end.angle).abs() <= 1e-6f64.to_radians());
                }
            }
            Outcome::Unreachable(r) => {
                return Err(TestCaseError::fail(format!(
                    "reachable target (from q = {q:?}) called unreachable: {r}"
                )));
            }
            Outcome::Failed => failed += 1,
        }
    }
    Ok(failed)
}

use planar_kinematics::proptest_cases as cases;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(64)))]

    #[test]
    fn pose_round_trip(robot in robot(8), seed in any::<u64>()) {
        let failed = check(&robot, true, seed, 50)?;
        prop_assert!(failed <= 1, "{failed} of 50 failed");
    }

    #[test]
    fn position_round_trip(robot in robot(8), seed in any::<u64>()) {
        let failed = check(&robot, false, seed, 50)?;
        prop_assert!(failed <= 1, "{failed} of 50 failed");
    }

    /// Chains of at most three joints are solved every time (closed form).
    #[test]
    fn small_chains_always_solve(robot in robot(3), seed in any::<u64>()) {
        prop_assert_eq!(check(&robot, true, seed, 50)?, 0);
        prop_assert_eq!(check(&robot, false, seed, 50)?, 0);
    }

    /// `solve_reusing` answers exactly as `solve` and `solve_seeded`,
    /// whatever the buffer it is handed (empty, too short, too long, left
    /// from the answer before).
    #[test]
    fn reusing_a_buffer_changes_no_answer(robot in robot(8), seed in any::<u64>()) {
        let solver = Solver::new(&robot);
        let mut buffer = vec![f64::NAN; 3];
        let samples = robot.sample_seeded(seed, 20);
        for (i, q) in samples.iter().enumerate() {
            let end = robot.fk(q);
            let target = if i % 2 == 0 {
                Target::Pose { position: end.translation, phi: end.angle }
            } else {
                Target::Position(end.translation + DVec2::new(0.0, 1e3 * (i % 4) as f64))
            };
            let seed_q = &samples[(i + 1) % samples.len()];
            let (outcome, expected) = if i % 3 == 0 {
                (solver.solve_reusing(&target, Some(seed_q), buffer), solver.solve_seeded(&target, seed_q))
            } else {
                (solver.solve_reusing(&target, None, buffer), solver.solve(&target))
            };
            prop_assert_eq!(&outcome, &expected);
            buffer = match outcome {
                Outcome::Solved(s) => s.q,
                _ => vec![1.0; 2 * robot.dof()],
            };
        }
    }

    /// Seeded mode returns the seed itself when the seed meets the target.
    #[test]
    fn seeded_mode_keeps_a_solving_seed(robot in robot(8), seed in any::<u64>()) {
        let solver = Solver::new(&robot);
        for q in robot.sample_seeded(seed, 10) {
            let end = robot.fk(&q);
            let target = Target::Pose { position: end.translation, phi: end.angle };
            let Outcome::Solved(s) = solver.solve_seeded(&target, &q) else { continue };
            let far: f64 = s.q.iter().zip(&q).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            prop_assert!(far < 1e-6, "seeded solution moved by {far}");
        }
    }
}

#[test]
fn every_config_robot_round_trips() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/robots");
    for entry in std::fs::read_dir(dir).unwrap() {
        let robot = Robot::load(entry.unwrap().path()).unwrap();
        for pose in [true, false] {
            let failed = check(&robot, pose, 7, 300).unwrap();
            assert_eq!(failed, 0, "{} pose={pose}", robot.name());
        }
    }
}

/// Two zero-length links at the tip (the end on both centres) with narrow
/// limits: a target in the gap left by the heading's tolerance once
/// panicked in the RR tail (an empty clamp range). Found by the workspace's
/// property tests; every answer is still re-checked.
#[test]
fn zero_length_rr_tail_never_panics() {
    use planar_geometry::{DVec2, Transform2};
    use planar_ik_projection::{Outcome, Solver, Target};
    use planar_kinematics::{Joint, Robot};
    let robot = Robot::new(
        "zero-tail",
        Transform2::IDENTITY,
        vec![
            Joint::revolute_deg(0.0, [0.0, 5.0]).unwrap(),
            Joint::revolute_deg(0.5, [0.0, 5.0]).unwrap(),
            Joint::revolute_deg(9.679744010001393, [119.72213317493211, 322.3741400816849])
                .unwrap(),
            Joint::revolute_deg(0.0, [-81.39800584948738, -76.39800584948738]).unwrap(),
            Joint::revolute_deg(0.0, [-101.11647518145786, -96.11647518145786]).unwrap(),
        ],
    )
    .unwrap();
    let solver = Solver::new(&robot);
    // The target and seed that panicked.
    let alpha = -3.1392418757030245f64;
    let target = Target::Position(9.179744665089533 * DVec2::new(alpha.cos(), alpha.sin()));
    let seed = [
        0.002350777886768185,
        0.0,
        std::f64::consts::PI,
        -1.4206632066311586,
        -1.7648154199275703,
    ];
    if let Outcome::Solved(s) = solver.solve_seeded(&target, &seed) {
        assert!(robot.within_limits(&s.q, 0.0));
        assert!(robot.fk(&s.q).translation.distance(target.position()) <= 1e-6);
    }
    for (k, q) in robot.sample_seeded(656, 400).into_iter().enumerate() {
        let end = robot.fk(&q);
        let nudge = DVec2::new((k as f64).sin(), (k as f64).cos()) * 1e-3 * (k % 3) as f64;
        for target in [
            Target::Position(end.translation + nudge),
            Target::Pose {
                position: end.translation,
                phi: end.angle,
            },
        ] {
            if let Outcome::Solved(s) = solver.solve(&target) {
                assert!(robot.within_limits(&s.q, 0.0));
                assert!(robot.fk(&s.q).translation.distance(target.position()) <= 1e-6);
            }
        }
    }
}
