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
