//! The paper's case: Eq. (5) is solved within the Table 1 limits to 1e-9,
//! and the paper's own Table 2 angles do not meet it.

use planar_geometry::{DVec2, wrap_angle};
use planar_ik_projection::{IkOptions, IkStage, Outcome, Solver, Target};
use planar_kinematics::paper_robot;

fn eq5() -> Target {
    Target::Pose {
        position: DVec2::new(81.2017, 88.6496),
        phi: (-30.0f64).to_radians(),
    }
}

#[test]
fn eq5_is_solved_within_limits_to_1e9() {
    let robot = paper_robot();
    let Outcome::Solved(s) = Solver::new(&robot).solve(&eq5()) else {
        panic!("Eq. (5) must be solved");
    };
    assert!(robot.within_limits(&s.q, 0.0));
    let end = robot.fk(&s.q);
    assert!(end.translation.distance(DVec2::new(81.2017, 88.6496)) < 1e-9);
    assert!(wrap_angle(end.angle + 30f64.to_radians()).abs() < 1e-9);
}

#[test]
fn eq5_by_the_paper_method_alone() {
    // The pure method (stretched sub-chains, no search) on the paper's own
    // example: it closes the chain or says it failed, never a wrong answer.
    let robot = paper_robot();
    match Solver::with_options(&robot, IkOptions::paper()).solve(&eq5()) {
        Outcome::Solved(s) => {
            let end = robot.fk(&s.q);
            assert!(end.translation.distance(DVec2::new(81.2017, 88.6496)) < 1e-9);
            assert!(robot.within_limits(&s.q, 0.0));
        }
        Outcome::Failed => {}
        Outcome::Unreachable(r) => panic!("Eq. (5) is reachable, not {r}"),
    }
}

#[test]
fn table2_does_not_meet_eq5() {
    let robot = paper_robot();
    let q = robot
        .q_from_file_units(&[47.51, 23.56, -46.29, -72.82, -1.97])
        .unwrap();
    let end = robot.fk(&q);
    assert!((end.translation.x - 83.89).abs() < 0.01);
    assert!((end.translation.y - 76.01).abs() < 0.01);
    assert!((end.angle.to_degrees() + 50.01).abs() < 1e-9);
    let solver = Solver::new(&robot);
    let errors = solver.errors(&eq5(), &q);
    let (pe, oe) = (errors.position, errors.orientation);
    assert!(pe > 12.9 && oe.to_degrees() > 20.0);
}

#[test]
fn far_targets_are_proven_unreachable() {
    let robot = paper_robot();
    let solver = Solver::new(&robot);
    for target in [
        Target::Position(DVec2::new(135.001, 0.0)),
        Target::Pose {
            position: DVec2::new(0.0, 140.0),
            phi: 0.0,
        },
    ] {
        assert!(matches!(solver.solve(&target), Outcome::Unreachable(_)));
    }
    // Orientation beyond the summed limits (+-410 degrees covers a turn, so
    // use a robot with tight limits).
    let tight = planar_kinematics::Robot::from_toml_str(
        "name = \"t\"\n[[joints]]\ntype = \"revolute\"\nlink = 1.0\nlimits_deg = [-10.0, 10.0]\n\
         [[joints]]\ntype = \"revolute\"\nlink = 1.0\nlimits_deg = [-10.0, 10.0]\n\
         [[joints]]\ntype = \"revolute\"\nlink = 1.0\nlimits_deg = [-10.0, 10.0]\n",
    )
    .unwrap();
    let target = Target::Pose {
        position: DVec2::new(2.9, 0.0),
        phi: 90f64.to_radians(),
    };
    assert!(matches!(
        Solver::new(&tight).solve(&target),
        Outcome::Unreachable(_)
    ));
}

/// The projection stage answers nearly every pose target of the paper
/// robot (98.6% of 20,000 in the benchmark; 94.8% before the peeled first
/// attempts): at most 2% go on to the search and the repair.
#[test]
fn projection_answers_nearly_every_paper_pose_target() {
    let robot = paper_robot();
    let solver = Solver::new(&robot);
    let samples = robot.sample_seeded(42, 4000);
    let mut projection = 0;
    for q in &samples {
        let end = robot.fk(q);
        let target = Target::Pose {
            position: end.translation,
            phi: end.angle,
        };
        match solver.solve(&target) {
            Outcome::Solved(s) => projection += usize::from(s.stage == IkStage::Projection),
            other => panic!("{q:?}: {other:?}"),
        }
    }
    assert!(
        projection * 100 >= 98 * samples.len(),
        "{projection} of {} by the projection",
        samples.len()
    );
}

/// `Outcome::into_result`: the solution for `?`, or why there is none with
/// the proof as its source.
#[test]
fn outcomes_convert_into_results() {
    use planar_ik_projection::NotSolved;
    use std::error::Error;
    let solver = Solver::new(&paper_robot());
    let solved = solver.solve(&eq5());
    let q = solved.solution().map(|s| s.q.clone());
    let solution = solved.into_result().expect("Eq. (5) is solved");
    assert_eq!(Some(solution.q), q);
    let far = Target::Pose {
        position: DVec2::new(500.0, 0.0),
        phi: 0.0,
    };
    let err = solver.solve(&far).into_result().unwrap_err();
    assert!(matches!(err, NotSolved::Unreachable(_)), "{err:?}");
    assert!(
        err.to_string().starts_with("the target is out of reach: "),
        "{err}"
    );
    assert!(err.source().is_some());
    assert_eq!(
        Outcome::Failed.into_result().unwrap_err(),
        NotSolved::Failed
    );
}

/// `Solver::solve_batch` answers every target as `solve` does, in input
/// order, on any number of threads.
#[test]
fn batches_answer_in_order_as_single_solves_do() {
    let robot = paper_robot();
    let solver = Solver::new(&robot);
    let mut rng = planar_kinematics::seeded_rng(7);
    let targets: Vec<Target> = (0..97)
        .map(|k| {
            use rand::RngExt;
            let x: f64 = rng.random_range(-140.0..140.0);
            let y: f64 = rng.random_range(-140.0..140.0);
            if k % 3 == 0 {
                Target::Position(DVec2::new(x, y))
            } else {
                Target::Pose {
                    position: DVec2::new(x, y),
                    phi: rng.random_range(-3.0..3.0),
                }
            }
        })
        .collect();
    let single: Vec<Outcome> = targets.iter().map(|t| solver.solve(t)).collect();
    assert!(single.iter().any(|o| o.solution().is_some()));
    for threads in [0, 1, 2, 5, 200] {
        assert_eq!(
            solver.solve_batch(&targets, threads),
            single,
            "{threads} threads"
        );
    }
    assert!(solver.solve_batch(&[], 3).is_empty());
}
