//! Seeds that cannot be used (the wrong length, NaN, infinite) are a typed
//! error from the checked entry points, and exactly "no seed" for the
//! others; valid seeds behave the same through both.

use planar_geometry::DVec2;
use planar_ik_projection::{
    DlsOptions, Outcome, SeedError, Solver, Target, dls_solve, try_dls_solve,
};
use planar_kinematics::paper_robot;

/// The paper's target, Eq. (5), as a pose and as a position.
fn targets() -> [Target; 2] {
    let position = DVec2::new(81.2017, 88.6496);
    [
        Target::Pose {
            position,
            phi: (-30.0f64).to_radians(),
        },
        Target::Position(position),
    ]
}

#[test]
fn a_seed_of_the_wrong_length_is_refused_or_not_used() {
    let robot = paper_robot();
    let solver = Solver::new(&robot);
    assert_eq!(robot.dof(), 5);
    for target in targets() {
        let unseeded = solver.solve(&target);
        assert!(matches!(unseeded, Outcome::Solved(_)));
        for found in [0, 2, 4, 6, 9] {
            let seed = vec![0.1; found];
            assert_eq!(
                solver.try_solve_seeded(&target, &seed),
                Err(SeedError::Length { expected: 5, found })
            );
            assert_eq!(solver.solve_seeded(&target, &seed), unseeded);
        }
    }
    // Refused before the target is looked at: a target that is not a point
    // of the plane still reports the seed.
    let nowhere = Target::Position(DVec2::new(f64::NAN, 0.0));
    assert_eq!(
        solver.try_solve_seeded(&nowhere, &[0.0; 3]),
        Err(SeedError::Length {
            expected: 5,
            found: 3
        })
    );
}

#[test]
fn a_non_finite_seed_is_refused_or_not_used() {
    let robot = paper_robot();
    let solver = Solver::new(&robot);
    for target in targets() {
        let unseeded = solver.solve(&target);
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for index in 0..robot.dof() {
                let mut seed = robot.mid_configuration();
                seed[index] = bad;
                assert_eq!(
                    solver.try_solve_seeded(&target, &seed),
                    Err(SeedError::NonFinite { index })
                );
                assert_eq!(solver.solve_seeded(&target, &seed), unseeded);
            }
        }
        // The first non-finite value is the one reported.
        let seed = vec![f64::NAN; robot.dof()];
        assert_eq!(
            solver.try_solve_seeded(&target, &seed),
            Err(SeedError::NonFinite { index: 0 })
        );
    }
}

#[test]
fn a_valid_seed_is_used_by_both_entry_points() {
    let robot = paper_robot();
    let solver = Solver::new(&robot);
    // Within the limits, and outside them (clamped, not refused).
    let mut outside = robot.mid_configuration();
    outside[0] = 1e3;
    for seed in [robot.mid_configuration(), outside] {
        for target in targets() {
            let checked = solver.try_solve_seeded(&target, &seed).unwrap();
            assert_eq!(checked, solver.solve_seeded(&target, &seed));
            assert!(matches!(checked, Outcome::Solved(_)));
        }
    }
}

#[test]
fn the_dls_baseline_treats_a_bad_start_the_same_way() {
    let robot = paper_robot();
    let options = DlsOptions::default();
    let [target, _] = targets();
    let unseeded = dls_solve(&robot, &target, None, &options);
    assert!(unseeded.is_some());
    let short = [0.1; 2];
    let mut nan = robot.mid_configuration();
    nan[3] = f64::NAN;
    assert_eq!(
        try_dls_solve(&robot, &target, Some(&short), &options),
        Err(SeedError::Length {
            expected: 5,
            found: 2
        })
    );
    assert_eq!(
        try_dls_solve(&robot, &target, Some(&nan), &options),
        Err(SeedError::NonFinite { index: 3 })
    );
    for start in [&short[..], &nan[..]] {
        assert_eq!(dls_solve(&robot, &target, Some(start), &options), unseeded);
    }
    let mid = robot.mid_configuration();
    assert_eq!(
        try_dls_solve(&robot, &target, Some(&mid), &options),
        Ok(dls_solve(&robot, &target, Some(&mid), &options))
    );
    assert_eq!(try_dls_solve(&robot, &target, None, &options), Ok(unseeded));
}

#[test]
fn seed_errors_say_what_is_wrong() {
    assert_eq!(
        SeedError::Length {
            expected: 5,
            found: 2
        }
        .to_string(),
        "seed has 2 values, the robot has 5 joints"
    );
    assert_eq!(
        SeedError::NonFinite { index: 3 }.to_string(),
        "seed value 3 (from 0) is not finite"
    );
}

/// The two elbow branches of a 3R arm's pose target within the limits,
/// in closed form (independent of the solver): the wrist at
/// x - h3 u(phi), the 2R law of cosines, joint 3 taking up phi.
fn branches_3r(robot: &planar_kinematics::Robot, x: DVec2, phi: f64) -> Vec<Vec<f64>> {
    use planar_kinematics::JointKind;
    let links: Vec<f64> = robot
        .joints()
        .iter()
        .map(|j| match j.kind() {
            JointKind::Revolute { link } => link,
            JointKind::Prismatic { .. } => unreachable!("a 3R arm"),
        })
        .collect();
    let base = robot.base();
    let w = x - links[2] * DVec2::from_angle(phi) - base.translation;
    let (a, b) = (links[0], links[1]);
    let c2 = ((w.length_squared() - a * a - b * b) / (2.0 * a * b)).clamp(-1.0, 1.0);
    let mut out = Vec::new();
    for sign in [1.0, -1.0] {
        let t2 = sign * c2.acos();
        let t1 = w.y.atan2(w.x) - (b * t2.sin()).atan2(a + b * t2.cos()) - base.angle;
        let t3 = phi - base.angle - t1 - t2;
        let q: Option<Vec<f64>> = [t1, t2, t3]
            .iter()
            .zip(robot.joints())
            .map(|(&t, j)| {
                [t, t - std::f64::consts::TAU, t + std::f64::consts::TAU]
                    .into_iter()
                    .map(planar_geometry::wrap_angle)
                    .chain([t, t - std::f64::consts::TAU, t + std::f64::consts::TAU])
                    .find(|v| *v >= j.min() - 1e-9 && *v <= j.max() + 1e-9)
            })
            .collect();
        if let Some(q) = q
            && robot.fk(&q).translation.distance(x) < 1e-6
        {
            out.push(q);
        }
    }
    out
}

/// Issue 21, item 3, not met yet: the seeded tail picks the branch
/// nearest the seed in its own two joints (L1), ignoring the joint that
/// then takes up the orientation, so on planar-3r 528 of 635 targets with
/// two branches get the nearest (Euclidean, all joints). Run with
/// `--ignored`.
#[test]
#[ignore = "issue 21 item 3: the seeded tail ignores the last joint (528 of 635 nearest)"]
fn seeded_3r_pose_answers_are_the_nearest_branch() {
    use planar_kinematics::Robot;
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../configs/robots/planar-3r.toml"
    );
    let robot = Robot::load(path).unwrap();
    let solver = Solver::new(&robot);
    let dist = |a: &[f64], b: &[f64]| -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let (mut checked, mut nearest) = (0, 0);
    for (q, seed) in robot
        .sample_seeded(11, 1000)
        .into_iter()
        .zip(robot.sample_seeded(12, 1000))
    {
        let end = robot.fk(&q);
        let target = Target::Pose {
            position: end.translation,
            phi: end.angle,
        };
        let Outcome::Solved(s) = solver.solve_seeded(&target, &seed) else {
            panic!("{target:?} not met");
        };
        let branches = branches_3r(&robot, end.translation, end.angle);
        if branches.len() < 2 {
            continue;
        }
        checked += 1;
        let best = branches
            .iter()
            .map(|b| dist(b, &seed))
            .fold(f64::INFINITY, f64::min);
        if dist(&s.q, &seed) <= best + 1e-6 {
            nearest += 1;
        }
    }
    assert!(checked > 500, "{checked}");
    assert_eq!(nearest, checked, "{nearest} of {checked} nearest");
}
