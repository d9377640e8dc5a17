//! The certified motion check never calls a colliding motion free: against
//! very dense sampling on random straight motions and random quadratic
//! Bezier curves (the planner's blends), and on a thin obstacle that a
//! coarse sampler misses; the motion bound holds; limits are respected.

use planar_collision::{Blocking, CollisionChecker, MotionCheck, MotionOptions};
use proptest::prelude::*;

use crate::common::cases;
use crate::common::{
    Bezier, lerp, poly, q_from_fractions, reference_free, revolute_robot, scene_strategy, segments,
};

/// The first sample (of `n + 1`, evenly spaced) that the brute-force
/// reference calls not free, if any.
fn first_sampled_collision(
    checker: &CollisionChecker,
    qa: &[f64],
    qb: &[f64],
    n: usize,
) -> Option<f64> {
    (0..=n)
        .map(|i| i as f64 / n as f64)
        .find(|&t| reference_free(checker, &lerp(qa, qb, t), 1e-9) == Some(false))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(64)))]

    #[test]
    fn never_calls_a_colliding_motion_free(
        checker in scene_strategy(),
        fa in proptest::collection::vec(0.0f64..=1.0, 6),
        fb in proptest::collection::vec(0.0f64..=1.0, 6),
        shrink in 0.02f64..1.0,
    ) {
        let qa = q_from_fractions(checker.robot(), &fa);
        let far = q_from_fractions(checker.robot(), &fb);
        // Short and long motions.
        let qb = lerp(&qa, &far, shrink);
        let verdict = checker.check_motion(&qa, &qb);
        let sampled = first_sampled_collision(&checker, &qa, &qb, 2000);
        match verdict {
            MotionCheck::Free { .. } => {
                prop_assert!(sampled.is_none(), "free, but collides at t = {:?}", sampled);
            }
            MotionCheck::Blocked { t, cause, .. } => {
                prop_assert!((0.0..=1.0).contains(&t));
                // Everything before t is free: so is every sample before it.
                if let Some(ts) = sampled {
                    prop_assert!(ts >= t - 1e-9, "collides at {} before the reported {}", ts, t);
                }
                if let Blocking::Obstacle(p) = cause {
                    prop_assert!(p.distance <= checker.safety_distance() + 2.0 * checker.touch_tolerance());
                }
            }
        }
    }

    #[test]
    fn never_calls_a_colliding_curve_free(
        checker in scene_strategy(),
        fa in proptest::collection::vec(0.0f64..=1.0, 6),
        fc in proptest::collection::vec(0.0f64..=1.0, 6),
        fb in proptest::collection::vec(0.0f64..=1.0, 6),
        shrink in 0.02f64..1.0,
    ) {
        // A quadratic Bezier curve whose control points are within the
        // limits (so is the curve), with the bounds the planner's blends use.
        let curve = Bezier::from_fractions(checker.robot(), &fa, &fc, &fb, shrink);
        let verdict = curve.check(&checker);
        let sampled = curve.first_sampled_collision(&checker, 2000);
        match verdict {
            MotionCheck::Free { .. } => {
                prop_assert!(sampled.is_none(), "free, but collides at t = {:?}", sampled);
            }
            MotionCheck::Blocked { t, .. } => {
                prop_assert!((0.0..=1.0).contains(&t));
                if let Some(ts) = sampled {
                    prop_assert!(ts >= t - 1e-9, "collides at {} before the reported {}", ts, t);
                }
            }
        }
    }

    #[test]
    fn motion_bound_holds(
        checker in scene_strategy(),
        fa in proptest::collection::vec(0.0f64..=1.0, 6),
        fb in proptest::collection::vec(0.0f64..=1.0, 6),
    ) {
        // Every point of every link moves no faster than B_l per unit t.
        let qa = q_from_fractions(checker.robot(), &fa);
        let qb = q_from_fractions(checker.robot(), &fb);
        let bounds = checker.motion_bounds(&qa, &qb);
        let steps = 400;
        let dt = 1.0 / steps as f64;
        let mut prev = segments(checker.robot(), &qa);
        for i in 1..=steps {
            let now = segments(checker.robot(), &lerp(&qa, &qb, i as f64 * dt));
            for (l, (a, b)) in prev.iter().zip(&now).enumerate() {
                for s in [0.0, 0.25, 0.5, 0.75, 1.0] {
                    let moved = a.point_at(s).distance(b.point_at(s));
                    prop_assert!(moved <= bounds[l] * dt * (1.0 + 1e-9) + 1e-12,
                        "link {} moved {} > {}", l, moved, bounds[l] * dt);
                }
            }
            prev = now;
        }
    }
}

/// A long arm sweeping past a thin sliver: a sampler with a coarse step
/// jumps over it; the certified check does not.
#[test]
fn thin_obstacle_that_coarse_sampling_misses() {
    let robot = revolute_robot(&[100.0]);
    // A sliver 0.05 wide at x in [50, 90], around the ray at 30 degrees.
    let a = 30f64.to_radians();
    let dir = crate::common::v(a.cos(), a.sin());
    let normal = crate::common::v(-a.sin(), a.cos());
    let p0 = 50.0 * dir;
    let p1 = 90.0 * dir;
    let w = 0.025 * normal;
    let sliver = planar_geometry::Polygon::new(vec![p0 - w, p1 - w, p1 + w, p0 + w]).unwrap();
    let checker = CollisionChecker::new(robot, vec![sliver], 0.0).unwrap();
    let (qa, qb) = ([0.0], [61f64.to_radians()]);
    assert!(checker.is_free(&qa) && checker.is_free(&qb));
    // 100 samples, 0.61 degrees apart (none at 30 degrees): the sliver
    // spans less than 0.06 degrees.
    let coarse_hits = (0..=100)
        .map(|i| lerp(&qa, &qb, i as f64 / 100.0))
        .filter(|q| !checker.is_free(q))
        .count();
    assert_eq!(coarse_hits, 0, "the coarse sampler should miss the sliver");
    match checker.check_motion(&qa, &qb) {
        MotionCheck::Blocked {
            t,
            cause: Blocking::Obstacle(p),
            ..
        } => {
            assert_eq!(p.obstacle, 0);
            // The sliver's near side is at 30 - atan(0.025 / 50) degrees.
            let contact = (30.0 - (0.025f64 / 50.0).atan().to_degrees()) / 61.0;
            assert!(
                t <= contact + 1e-12 && t > contact - 1e-4,
                "t = {t}, contact {contact}"
            );
        }
        other => panic!("the sweep hits the sliver: {other:?}"),
    }
    // Stopping short of the sliver is free.
    assert!(checker.check_motion(&qa, &[25f64.to_radians()]).is_free());
}

#[test]
fn limits_along_the_motion() {
    let robot = planar_kinematics::Robot::new(
        "limited",
        planar_geometry::Transform2::IDENTITY,
        vec![
            planar_kinematics::Joint::revolute_deg(1.0, [-90.0, 90.0]).unwrap(),
            planar_kinematics::Joint::prismatic_deg(0.0, [1.0, 3.0]).unwrap(),
        ],
    )
    .unwrap();
    let checker = CollisionChecker::new(robot, vec![], 0.0).unwrap();
    let inside = [0.0, 2.0];
    assert!(checker.check_motion(&inside, &[1.0, 3.0]).is_free());
    // The prismatic joint leaves [1, 3] at t = 0.5 on the way to 4.
    match checker.check_motion(&inside, &[0.0, 4.0]) {
        MotionCheck::Blocked {
            t,
            cause: Blocking::Limits { joint: 1 },
            ..
        } => assert_eq!(t, 0.5),
        other => panic!("{other:?}"),
    }
    // Starting outside: blocked at once.
    match checker.check_motion(&[2.0, 2.0], &inside) {
        MotionCheck::Blocked {
            t,
            cause: Blocking::Limits { joint: 0 },
            ..
        } => assert_eq!(t, 0.0),
        other => panic!("{other:?}"),
    }
    match checker.check_motion(&[f64::NAN, 2.0], &inside) {
        MotionCheck::Blocked {
            cause: Blocking::NonFinite { link: 0 },
            ..
        } => {}
        other => panic!("{other:?}"),
    }
}

#[test]
fn zero_motion_and_step_limit() {
    let block = poly(&[(2.0, 2.0), (8.0, 2.0), (8.0, 4.0), (2.0, 4.0)]);
    let checker = CollisionChecker::new(revolute_robot(&[10.0]), vec![block], 1.0).unwrap();
    assert_eq!(
        checker.check_motion(&[0.0], &[0.0]),
        MotionCheck::Free { steps: 1 }
    );
    // A prismatic link sliding along, 1e-6 clear of the zone the whole way:
    // its clearance never changes, but the bound cannot know that, so the
    // steps are tiny and the budget runs out (conservative, not free).
    let robot = planar_kinematics::Robot::new(
        "slider",
        planar_geometry::Transform2::IDENTITY,
        vec![planar_kinematics::Joint::prismatic_deg(0.0, [1.0, 9.0]).unwrap()],
    )
    .unwrap();
    let lid = poly(&[(0.0, 1.000001), (10.0, 1.000001), (10.0, 3.0), (0.0, 3.0)]);
    let checker = CollisionChecker::new(robot, vec![lid], 1.0).unwrap();
    let options = MotionOptions {
        tolerance: None,
        max_steps: 50,
    };
    match checker.check_motion_with(&[1.0], &[9.0], &options) {
        MotionCheck::Blocked {
            t,
            cause: Blocking::StepLimit,
            steps,
        } => {
            assert_eq!(steps, 50);
            assert!(t > 0.0 && t < 1e-3, "{t}");
        }
        other => panic!("{other:?}"),
    }
}

/// The start of a blocked motion is a lower bound on the first contact, and
/// a tight one: just past it the reference finds the collision.
#[test]
fn first_contact_parameter_is_tight() {
    let block = poly(&[(40.0, 20.0), (60.0, 20.0), (60.0, 40.0), (40.0, 40.0)]);
    let checker = CollisionChecker::new(revolute_robot(&[50.0, 40.0]), vec![block], 2.0).unwrap();
    let (qa, qb) = ([0.0, 0.0], [1.2, 0.0]);
    let MotionCheck::Blocked {
        t,
        cause: Blocking::Obstacle(p),
        ..
    } = checker.check_motion(&qa, &qb)
    else {
        panic!("blocked");
    };
    assert!(checker.is_free(&lerp(&qa, &qb, t)));
    assert!(p.distance >= 2.0 && p.distance <= 2.0 + 2.0 * checker.touch_tolerance());
    assert!(!checker.is_free(&lerp(&qa, &qb, t + 1e-6)));
}

/// Joint vectors from outside: a wrong length is an error, not a panic;
/// a NaN value is a blocked motion.
#[test]
fn checked_motion_and_fk_refuse_wrong_lengths() {
    let robot = revolute_robot(&[1.0, 1.0]);
    let checker = CollisionChecker::new(robot.clone(), vec![], 0.0).unwrap();
    let err = checker.try_check_motion(&[0.0], &[0.0, 0.0]).unwrap_err();
    assert_eq!((err.expected, err.found), (2, 1));
    assert!(
        checker
            .try_check_motion(&[0.0, 0.0], &[0.0, 0.0, 0.0])
            .is_err()
    );
    let nan = checker
        .try_check_motion(&[0.0, 0.0], &[f64::NAN, 0.0])
        .unwrap();
    assert!(!nan.is_free());
    assert!(
        checker
            .try_check_motion(&[0.0, 0.0], &[0.5, 0.5])
            .unwrap()
            .is_free()
    );
    assert!(robot.try_fk(&[0.0; 3]).is_err());
    assert!(robot.try_fk(&[0.0; 2]).is_ok());
}

/// The configuration checks' `try_` twins: a wrong length is the shared
/// length error, never a panic; otherwise the same answers as the checks.
#[test]
fn checked_configuration_checks_refuse_wrong_lengths() {
    let robot = revolute_robot(&[1.0, 1.0]);
    let block = planar_geometry::Polygon::new(vec![
        planar_geometry::DVec2::new(1.5, -0.5),
        planar_geometry::DVec2::new(2.5, -0.5),
        planar_geometry::DVec2::new(2.5, 0.5),
        planar_geometry::DVec2::new(1.5, 0.5),
    ])
    .unwrap();
    let checker = CollisionChecker::new(robot, vec![block], 0.0).unwrap();
    for bad in [&[0.0][..], &[0.0; 3][..], &[][..]] {
        let e = checker.try_check(bad).unwrap_err();
        assert_eq!((e.expected, e.found), (2, bad.len()));
        assert_eq!(checker.try_is_free(bad).unwrap_err(), e);
        assert_eq!(checker.try_clearance(bad).unwrap_err(), e);
    }
    // Straight out the arm reaches into the block; folded up it is free.
    let (into, clear) = ([0.0, 0.0], [1.5, 0.0]);
    assert!(!checker.is_free(&into) && checker.is_free(&clear));
    assert_eq!(
        checker.try_check(&into).unwrap(),
        checker.check(&into).err()
    );
    assert_eq!(checker.try_check(&clear).unwrap(), None);
    assert_eq!(checker.try_is_free(&into), Ok(false));
    assert_eq!(checker.try_is_free(&clear), Ok(true));
    assert_eq!(
        checker.try_clearance(&clear).unwrap(),
        checker.clearance(&clear)
    );
}
