//! Box targets, as a new user gives them: positions uniform in the square
//! [-reach, reach]^2 about the base and orientations uniform. Every one is
//! decided (issue 21: 24% of paper-5dof's pose targets were `failed`), every
//! answer is verified by FK, and every `unreachable` is checked by an
//! independent dense search: the best of seeded samples of the joint box
//! (the last revolute joint meeting the orientation), each polished by
//! bounded least squares, and restarts of its own; none may come within
//! the tolerance. Cheap by default; `PROPTEST_CASES=2000` runs deep.

use std::sync::OnceLock;

use planar_geometry::{DVec2, wrap_angle};
use planar_ik_projection::{DlsOptions, Outcome, Solver, Target, dls_solve};
use planar_kinematics::{Robot, seeded_rng};
use proptest::prelude::*;
use rand::RngExt;

const ROBOTS: [&str; 4] = ["paper-5dof", "mixed-rprpr", "redundant-7r", "snake-12"];

use planar_kinematics::proptest_cases as cases;

/// One solver per robot, built once for the whole test binary.
fn solvers() -> &'static [Solver] {
    static SOLVERS: OnceLock<Vec<Solver>> = OnceLock::new();
    SOLVERS.get_or_init(|| {
        ROBOTS
            .iter()
            .map(|name| {
                let path = format!(
                    "{}/../../configs/robots/{name}.toml",
                    env!("CARGO_MANIFEST_DIR")
                );
                Solver::new(&Robot::load(path).unwrap())
            })
            .collect()
    })
}

/// The target at fractions (fx, fy) of the box and orientation phi.
fn box_target(robot: &Robot, fx: f64, fy: f64, phi: Option<f64>) -> Target {
    let reach = robot.max_reach();
    let position = robot.base().translation + DVec2::new(fx * reach, fy * reach);
    match phi {
        Some(phi) => Target::Pose { position, phi },
        None => Target::Position(position),
    }
}

/// The independent check of an `unreachable`: the nearest a dense search
/// comes to the target (position error; orientation within the
/// tolerance where asked).
fn dense_nearest(solver: &Solver, target: &Target) -> f64 {
    let robot = solver.robot();
    let mut rng = seeded_rng(0xb0c5);
    let o = robot.joints().iter().rposition(|j| j.is_revolute());
    let mut samples: Vec<(f64, Vec<f64>)> = robot
        .sample_seeded(0x5a3, 400)
        .into_iter()
        .filter_map(|mut q| {
            if let (Target::Pose { phi, .. }, Some(o)) = (target, o) {
                // The last revolute joint meets the orientation.
                let turn = wrap_angle(phi - robot.fk(&q).angle);
                let joint = robot.joints()[o];
                let v = q[o] + turn;
                let v = [v, v - std::f64::consts::TAU, v + std::f64::consts::TAU]
                    .into_iter()
                    .find(|v| *v >= joint.min() && *v <= joint.max())?;
                q[o] = v;
            }
            Some((solver.errors(target, &q).position, q))
        })
        .collect();
    samples.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut best = samples.first().map_or(f64::INFINITY, |s| s.0);
    let options = DlsOptions {
        restarts: 8,
        seed: rng.random(),
        ..DlsOptions::default()
    };
    for (_, q) in samples.iter().take(4) {
        if let Some(q) = dls_solve(robot, target, Some(q), &options) {
            let errors = solver.errors(target, &q);
            if errors.orientation <= 1e-6f64.to_radians() {
                best = best.min(errors.position);
            }
        }
    }
    best
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(48)))]

    #[test]
    fn every_box_target_is_decided_and_every_decision_holds(
        robot in 0..ROBOTS.len(),
        fx in -1.0f64..1.0,
        fy in -1.0f64..1.0,
        phi in -std::f64::consts::PI..std::f64::consts::PI,
        pose in any::<bool>(),
    ) {
        let solver = &solvers()[robot];
        let target = box_target(solver.robot(), fx, fy, pose.then_some(phi));
        let tol = solver.options().tolerance;
        match solver.solve(&target) {
            Outcome::Solved(s) => {
                prop_assert!(solver.robot().within_limits(&s.q, 0.0));
                prop_assert!(tol.admits(solver.errors(&target, &s.q)));
            }
            Outcome::Unreachable(why) => {
                let nearest = dense_nearest(solver, &target);
                prop_assert!(
                    nearest > tol.position,
                    "{} {target:?} ({why}) is met to {nearest}",
                    ROBOTS[robot]
                );
            }
            Outcome::Failed => prop_assert!(false, "{} {target:?} failed", ROBOTS[robot]),
        }
    }
}

/// The last `failed` box target (issue 21; 20,000 pose targets of seed 21
/// on snake-12): its ray at its orientation meets no curve, but some arc's
/// whole circle passed within twice the tolerance of it, so the proof was
/// not taken, and the joint box (11 dimensions) is too large to search.
/// The nearest curve piece is between 4e-6 and 6.2e-6 away: out of reach
/// by more than the tolerance, proven by the arcs' ranges and the exact
/// margin (`decide.rs`), and checked here by the dense search.
#[test]
fn the_snake_target_near_a_curve_is_proven_unreachable() {
    let solver = &solvers()[3];
    assert_eq!(solver.robot().name(), "snake-12");
    let target = Target::Pose {
        position: DVec2::new(-88.6077976960094, -20.57562900392908),
        phi: -0.39560286422699686,
    };
    let outcome = solver.solve(&target);
    let Outcome::Unreachable(_) = outcome else {
        panic!("{target:?}: {outcome:?}");
    };
    let nearest = dense_nearest(solver, &target);
    assert!(
        nearest > solver.options().tolerance.position,
        "met to {nearest}"
    );
}
