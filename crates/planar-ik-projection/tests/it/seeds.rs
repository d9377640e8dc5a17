//! Seeds that cannot be used (the wrong length, NaN, infinite) are a typed
//! error from the checked entry points, and exactly "no seed" for the
//! others; valid seeds behave the same through both.

use planar_geometry::DVec2;
use planar_ik_projection::{
    DlsOptions, IkOptions, IkStage, Outcome, SeedError, SeedPolicy, Solver, Target, dls_solve,
    try_dls_solve,
};
use planar_kinematics::{QLengthError, paper_robot};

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
                Err(SeedError::Length(QLengthError { expected: 5, found }))
            );
            assert_eq!(solver.solve_seeded(&target, &seed), unseeded);
        }
    }
    // Refused before the target is looked at: a target that is not a point
    // of the plane still reports the seed.
    let nowhere = Target::Position(DVec2::new(f64::NAN, 0.0));
    assert_eq!(
        solver.try_solve_seeded(&nowhere, &[0.0; 3]),
        Err(SeedError::Length(QLengthError {
            expected: 5,
            found: 3
        }))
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
        Err(SeedError::Length(QLengthError {
            expected: 5,
            found: 2
        }))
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
        SeedError::Length(QLengthError {
            expected: 5,
            found: 2
        })
        .to_string(),
        "seed: expected 5 joint values, found 2"
    );
    assert_eq!(
        SeedError::NonFinite { index: 3 }.to_string(),
        "seed value 3 (from 0) is not finite"
    );
}

/// Every joint value congruent to `t` (mod 2 pi) within `[lo, hi]`
/// (1e-9 of slack).
fn representatives(t: f64, lo: f64, hi: f64) -> Vec<f64> {
    let tau = std::f64::consts::TAU;
    let w = planar_geometry::wrap_angle(t);
    (-3..=3)
        .map(|k| w + k as f64 * tau)
        .filter(|v| *v >= lo - 1e-9 && *v <= hi + 1e-9)
        .map(|v| v.clamp(lo, hi))
        .collect()
}

/// Every solution within the limits of an all-revolute arm of two joints
/// (position target) or three (pose target, the last joint taking up
/// phi), in closed form and independent of the solver: both elbows of the
/// law of cosines, every representative of every angle, FK-checked to
/// 1e-9 of the reach.
fn all_solutions(robot: &planar_kinematics::Robot, target: &Target) -> Vec<Vec<f64>> {
    use planar_kinematics::JointKind;
    let links: Vec<f64> = robot
        .joints()
        .iter()
        .map(|j| match j.kind() {
            JointKind::Revolute { link } => link,
            JointKind::Prismatic { .. } => unreachable!("an all-revolute arm"),
        })
        .collect();
    let base = robot.base();
    let (x, phi) = match *target {
        Target::Pose { position, phi } => {
            assert_eq!(links.len(), 3);
            (position, Some(phi))
        }
        Target::Position(position) => {
            assert_eq!(links.len(), 2);
            (position, None)
        }
    };
    let w = match phi {
        Some(phi) => x - links[2] * DVec2::from_angle(phi),
        None => x,
    } - base.translation;
    let (a, b) = (links[0], links[1]);
    let c2 = ((w.length_squared() - a * a - b * b) / (2.0 * a * b)).clamp(-1.0, 1.0);
    let joints = robot.joints();
    let mut out: Vec<Vec<f64>> = Vec::new();
    for sign in [1.0, -1.0] {
        let t2 = sign * c2.acos();
        let t1 = w.y.atan2(w.x) - (b * t2.sin()).atan2(a + b * t2.cos()) - base.angle;
        let mut angles = vec![t1, t2];
        if let Some(phi) = phi {
            angles.push(phi - base.angle - t1 - t2);
        }
        // The product of every joint's representatives.
        let mut qs: Vec<Vec<f64>> = vec![Vec::new()];
        for (t, j) in angles.iter().zip(joints) {
            qs = qs
                .into_iter()
                .flat_map(|q| {
                    representatives(*t, j.min(), j.max())
                        .into_iter()
                        .map(move |v| {
                            let mut q = q.clone();
                            q.push(v);
                            q
                        })
                })
                .collect();
        }
        for q in qs {
            let end = robot.fk(&q);
            let met = end.translation.distance(x) <= 1e-9 * robot.max_reach()
                && phi.is_none_or(|phi| planar_geometry::wrap_angle(end.angle - phi).abs() <= 1e-9);
            if met && !out.iter().any(|o| dist(o, &q) < 1e-9) {
                out.push(q);
            }
        }
    }
    out
}

/// Euclidean distance of two joint vectors (internal units).
fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// A solver whose seeded mode returns the nearest solution found.
fn nearest_solver(robot: &planar_kinematics::Robot) -> Solver {
    Solver::with_options(
        robot,
        IkOptions {
            seed_policy: SeedPolicy::Nearest,
            ..IkOptions::default()
        },
    )
}

/// FK-made targets of `robot` (pose or position), each with an
/// independent seed within the limits: how many had at least two
/// solutions, and how many of those the seeded answer was the nearest of
/// (within 1e-9 rad). Every answer is checked by FK to 1e-9 of the reach.
fn nearest_count(
    robot: &planar_kinematics::Robot,
    pose: bool,
    seed: u64,
    count: usize,
) -> (usize, usize) {
    let solver = nearest_solver(robot);
    let (mut checked, mut nearest) = (0, 0);
    for (q, start) in robot
        .sample_seeded(seed, count)
        .into_iter()
        .zip(robot.sample_seeded(seed + 1, count))
    {
        let end = robot.fk(&q);
        let target = if pose {
            Target::Pose {
                position: end.translation,
                phi: end.angle,
            }
        } else {
            Target::Position(end.translation)
        };
        let Outcome::Solved(s) = solver.solve_seeded(&target, &start) else {
            panic!("{target:?} not met");
        };
        let got = robot.fk(&s.q);
        assert!(got.translation.distance(end.translation) <= 1e-9 * robot.max_reach());
        if pose {
            assert!(planar_geometry::wrap_angle(got.angle - end.angle).abs() <= 1e-9);
        }
        let all = all_solutions(robot, &target);
        assert!(
            all.iter().any(|b| dist(b, &q) < 1e-6),
            "the reference misses the target's own q: {q:?} {all:?}"
        );
        if all.len() < 2 {
            continue;
        }
        checked += 1;
        let best = all
            .iter()
            .map(|b| dist(b, &start))
            .fold(f64::INFINITY, f64::min);
        if dist(&s.q, &start) <= best + 1e-9 {
            nearest += 1;
        }
    }
    (checked, nearest)
}

fn config_robot(name: &str) -> planar_kinematics::Robot {
    let path = format!(
        "{}/../../configs/robots/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    planar_kinematics::Robot::load(path).unwrap()
}

/// Issue 21, item 3: on planar-3r (pose: two elbows) the seeded answer
/// ([`SeedPolicy::Nearest`]) is the nearest of all solutions within the
/// limits, on 1,000 targets. The seeded tail used to pick the branch
/// nearest the seed in its own two joints (L1), ignoring the joint that
/// then takes up the orientation: 528 of 635 targets with two branches got
/// the nearest (as [`SeedPolicy::Held`] still does).
#[test]
fn seeded_3r_pose_answers_are_the_nearest_branch() {
    let (checked, nearest) = nearest_count(&config_robot("planar-3r"), true, 11, 1000);
    assert!(checked > 500, "{checked}");
    assert_eq!(nearest, checked, "{nearest} of {checked} nearest");
}

/// The same with limits of +-360 degrees, where every angle has two or
/// three representatives (up to 3^3 x 2 solutions), and for the 2R arm's
/// position targets (two elbows where its second joint allows, on about
/// a fifth of them; the tail was judged by L1 there too).
#[test]
fn seeded_answers_are_the_nearest_on_wrapped_and_2r_arms() {
    let (checked, nearest) = nearest_count(&config_robot("planar-3r-wrap"), true, 21, 500);
    assert!(checked > 400, "{checked}");
    assert_eq!(nearest, checked, "planar-3r-wrap: {nearest} of {checked}");
    let (checked, nearest) = nearest_count(&config_robot("planar-2r"), false, 31, 500);
    assert!(checked > 80, "{checked}");
    assert_eq!(nearest, checked, "planar-2r: {nearest} of {checked}");
}

/// A four-joint arm, pose targets, seeded with the first joint at its
/// target's value: the held attempt keeps joint 1 at the seed, and the
/// two elbows of joints 2-3 (joint 4 taking up phi) are the solutions with
/// that joint 1, in closed form. The answer is at least as near the seed
/// as the nearer of them (the arm answered 4.07 from the seed
/// where the mirrored elbow was 0.81 away); with joint 1 fixed by its
/// limits they are all the solutions, and the answer is the nearest.
#[test]
fn seeded_4r_pose_answers_are_at_least_the_nearer_elbow() {
    use planar_kinematics::{Joint, Robot};
    let limits = [[-170.0, 170.0], [-150.0, 150.0], [-120.0, 120.0]];
    for fixed in [false, true] {
        let first = if fixed {
            Joint::revolute(30.0, [0.4, 0.4]).unwrap()
        } else {
            Joint::revolute_deg(30.0, [-170.0, 170.0]).unwrap()
        };
        let mut joints = vec![first];
        for (link, l) in [25.0, 20.0, 10.0].into_iter().zip(limits) {
            joints.push(Joint::revolute_deg(link, l).unwrap());
        }
        let robot = Robot::new("4r", planar_geometry::Transform2::IDENTITY, joints).unwrap();
        let solver = nearest_solver(&robot);
        let (mut checked, mut nearest) = (0, 0);
        for (q, mut start) in robot
            .sample_seeded(41, 500)
            .into_iter()
            .zip(robot.sample_seeded(42, 500))
        {
            start[0] = q[0];
            let end = robot.fk(&q);
            let target = Target::Pose {
                position: end.translation,
                phi: end.angle,
            };
            let Outcome::Solved(s) = solver.solve_seeded(&target, &start) else {
                panic!("{target:?} not met");
            };
            let got = robot.fk(&s.q);
            assert!(got.translation.distance(end.translation) <= 1e-9 * robot.max_reach());
            assert!(planar_geometry::wrap_angle(got.angle - end.angle).abs() <= 1e-9);
            // The sub-arm after joint 1, based in the frame joint 1 leaves.
            let frame = Robot::new(
                "3r",
                planar_geometry::Transform2::unit(q[0], 30.0),
                robot.joints()[1..].to_vec(),
            )
            .unwrap();
            let sub = all_solutions(&frame, &target);
            if sub.len() < 2 {
                continue;
            }
            checked += 1;
            let best = sub
                .iter()
                .map(|b| {
                    let mut full = vec![q[0]];
                    full.extend_from_slice(b);
                    dist(&full, &start)
                })
                .fold(f64::INFINITY, f64::min);
            if dist(&s.q, &start) <= best + 1e-9 {
                nearest += 1;
            }
        }
        assert!(checked > 150, "{checked}");
        assert_eq!(nearest, checked, "fixed {fixed}: {nearest} of {checked}");
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(
        planar_kinematics::proptest_cases(24)
    ))]

    /// Random robots (2 to 8 joints, prismatic ones among them), both
    /// modes: with [`SeedPolicy::Nearest`] a seed that meets its target is
    /// returned as it is, and wherever the default policy's held attempt
    /// answered, the nearest policy's answer is at least as near the seed
    /// (it judges the same branches whole, and adds the continuation).
    #[test]
    fn nearest_policy_is_never_farther_than_the_held_attempt(seed in proptest::prelude::any::<u64>()) {
        let mut rng = planar_kinematics::seeded_rng(seed);
        let robot = planar_kinematics::random_robot(&mut rng, 2..=8).unwrap();
        let held = Solver::new(&robot);
        let nearest = nearest_solver(&robot);
        let qs = robot.sample_seeded(seed, 20);
        for (i, q) in qs.iter().enumerate() {
            let start = &qs[(i + 1) % qs.len()];
            let end = robot.fk(q);
            for target in [
                Target::Pose { position: end.translation, phi: end.angle },
                Target::Position(end.translation),
            ] {
                if let Outcome::Solved(s) = nearest.solve_seeded(&target, q) {
                    proptest::prop_assert!(dist(&s.q, q) < 1e-6, "moved by {}", dist(&s.q, q));
                }
                let Outcome::Solved(n) = nearest.solve_seeded(&target, start) else {
                    continue;
                };
                proptest::prop_assert!(nearest.options().tolerance.admits(nearest.errors(&target, &n.q)));
                if let Outcome::Solved(h) = held.solve_seeded(&target, start)
                    && h.stage == IkStage::Projection
                    && h.attempts == 1
                {
                    proptest::prop_assert!(
                        dist(&n.q, start) <= dist(&h.q, start) + 1e-9,
                        "nearest {} > held {}", dist(&n.q, start), dist(&h.q, start)
                    );
                }
            }
        }
    }
}
