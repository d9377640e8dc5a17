//! Timing under tiny and huge limits: random small arms with velocity,
//! acceleration and jerk limits drawn over eighteen orders of magnitude
//! (1e-9..1e9 file units), random paths from everyday sizes down to
//! 1e-300; every timed output starts at the start exactly, ends at the
//! goal exactly, keeps t non-decreasing and every finite-difference limit
//! of docs/formats.md, or is a clear error (a motion longer than the
//! documented bound). `PROPTEST_CASES` raises the case count for a deep run.

use planar_collision::{CollisionChecker, Goal, Scene};
use planar_kinematics::{Joint, Robot, seeded_rng};
use planar_planner::timing::{self, MAX_JOINT_VALUES, MAX_WAYPOINTS, Timing};
use planar_planner::trajectory::{TrajectoryOptions, smooth_trajectory};
use planar_planner::{PathError, PlanError, Planner, PlannerOptions, Waypoint};
use proptest::prelude::*;
use rand::RngExt;

/// Relative tolerance of the limit checks (the planner keeps 2% away).
const TOL: f64 = 1e-9;

use planar_kinematics::proptest_cases as cases;

/// 10^x with x uniform in [lo, hi].
fn log_uniform(rng: &mut rand::rngs::Xoshiro256PlusPlus, lo: f64, hi: f64) -> f64 {
    10f64.powf(rng.random_range(lo..=hi))
}

/// A random arm of 1-3 joints with random limits (file units), and a random
/// path of 2-5 vertices within the joint limits, of a random size.
fn random_case(seed: u64) -> (Robot, Vec<Vec<f64>>) {
    let mut rng = seeded_rng(seed);
    let n = rng.random_range(1..=3usize);
    let joints: Vec<Joint> = (0..n)
        .map(|_| {
            let mut joint = if rng.random::<f64>() < 0.8 {
                Joint::revolute_deg(rng.random_range(0.5..2.0), [-170.0, 170.0]).unwrap()
            } else {
                Joint::prismatic_deg(0.0, [0.0, rng.random_range(0.1..100.0)]).unwrap()
            };
            if rng.random::<f64>() < 0.8 {
                joint = joint
                    .with_max_velocity_deg(log_uniform(&mut rng, -9.0, 9.0))
                    .unwrap();
            }
            if rng.random::<f64>() < 0.8 {
                joint = joint
                    .with_max_acceleration_deg(log_uniform(&mut rng, -9.0, 9.0))
                    .unwrap();
            }
            if rng.random::<f64>() < 0.3 {
                joint = joint
                    .with_max_jerk_deg(log_uniform(&mut rng, -9.0, 9.0))
                    .unwrap();
            }
            joint
        })
        .collect();
    let robot = Robot::new("random", Default::default(), joints).unwrap();
    // Everyday motions, and motions down to 1e-300 of the joint ranges.
    let scale = if rng.random::<f64>() < 0.5 {
        1.0
    } else {
        log_uniform(&mut rng, -300.0, 0.0)
    };
    let start = robot.sample(&mut rng);
    let vertices = rng.random_range(2..=5usize);
    let mut path = vec![start.clone()];
    for _ in 1..vertices {
        let far = robot.sample(&mut rng);
        let q: Vec<f64> = start
            .iter()
            .zip(&far)
            .map(|(a, b)| a + scale * (b - a))
            .collect();
        path.push(robot.clamp(&q));
    }
    (robot, path)
}

/// Checks timed waypoints as docs/formats.md tells a checker to: the start
/// and the end exactly, t from 0 and non-decreasing, finite-difference
/// velocity, acceleration (from rest and to rest at the ends) and, where
/// given, jerk within the robot's limits; at most the documented number of
/// waypoints.
fn check(robot: &Robot, start: &[f64], end: &[f64], w: &[Waypoint]) -> Result<(), String> {
    let n = robot.dof();
    let fail = |m: String| Err(m);
    if w.is_empty() {
        return fail("no waypoints".into());
    }
    if w.len() > MAX_WAYPOINTS || w.len() * n > MAX_JOINT_VALUES {
        return fail(format!("{} waypoints", w.len()));
    }
    if w[0].t != 0.0 || w[0].q != start {
        return fail(format!(
            "first waypoint {:?} is not the start {start:?} at 0",
            w[0]
        ));
    }
    let last = &w[w.len() - 1];
    if last.q != end {
        return fail(format!(
            "last waypoint {:?} is not the goal {end:?}",
            last.q
        ));
    }
    if start != end && w.len() < 2 {
        return fail("a motion in one waypoint".into());
    }
    let bound = lower_bound(robot, start, end);
    if last.t < bound * (1.0 - 1e-9) {
        return fail(format!(
            "{} s, faster than the limits allow ({bound} s): {w:?}",
            last.t
        ));
    }
    let timing::JointRates {
        velocity: vmax,
        acceleration: amax,
    } = timing::limits(robot);
    let mut intervals: Vec<(f64, Vec<f64>)> = Vec::new();
    for (k, p) in w.windows(2).enumerate() {
        let dt = p[1].t - p[0].t;
        if !(dt >= 0.0 && p[1].t.is_finite()) {
            return fail(format!("t goes from {} to {} at {k}", p[0].t, p[1].t));
        }
        if dt == 0.0 {
            if p[0].q != p[1].q {
                return fail(format!("a jump in zero time at waypoint {k}"));
            }
            continue;
        }
        let v: Vec<f64> = (0..n).map(|i| (p[1].q[i] - p[0].q[i]) / dt).collect();
        for i in 0..n {
            if v[i].abs() > vmax[i] * (1.0 + TOL) {
                return fail(format!(
                    "joint {i}: velocity {} > {} at waypoint {k} (dt {dt})",
                    v[i], vmax[i]
                ));
            }
        }
        intervals.push((dt, v));
    }
    // From rest and to rest at the ends: at most a / 2 over the interval.
    for (dt, v) in [intervals.first(), intervals.last()].into_iter().flatten() {
        for i in 0..n {
            if v[i].abs() / dt > 0.5 * amax[i] * (1.0 + TOL) {
                return fail(format!(
                    "joint {i}: {} from or to rest > a / 2 = {}",
                    v[i].abs() / dt,
                    0.5 * amax[i]
                ));
            }
        }
    }
    for (k, p) in intervals.windows(2).enumerate() {
        let ((dt0, v0), (dt1, v1)) = (&p[0], &p[1]);
        for i in 0..n {
            let dv = (v1[i] - v0[i]).abs();
            for dt in [*dt0, *dt1, 0.5 * (dt0 + dt1)] {
                if dv / dt > amax[i] * (1.0 + TOL) {
                    return fail(format!(
                        "joint {i}: acceleration {} > {} at interval {k}",
                        dv / dt,
                        amax[i]
                    ));
                }
            }
        }
    }
    // Jerk over four waypoints at equal steps.
    for (k, p) in w.windows(4).enumerate() {
        let dt = p[1].t - p[0].t;
        let equal = |a: f64| (a - dt).abs() <= 1e-9 * dt;
        if dt <= 0.0 || !equal(p[2].t - p[1].t) || !equal(p[3].t - p[2].t) {
            continue;
        }
        for (i, joint) in robot.joints().iter().enumerate() {
            let Some(limit) = joint.max_jerk() else {
                continue;
            };
            let j = (p[3].q[i] - 3.0 * p[2].q[i] + 3.0 * p[1].q[i] - p[0].q[i]) / (dt * dt * dt);
            if j.abs() > limit * (1.0 + TOL) {
                return fail(format!("joint {i}: jerk {j} > {limit} at waypoint {k}"));
            }
        }
    }
    Ok(())
}

/// The shortest time any joint needs for its own net motion from rest to
/// rest at its velocity and acceleration limits: no timing of the path can
/// be faster (seconds). (Not the jerk limit: the waypoints keep it as
/// finite differences over four equal steps, and a motion of one or two
/// steps has none.)
fn lower_bound(robot: &Robot, start: &[f64], end: &[f64]) -> f64 {
    let timing::JointRates {
        velocity,
        acceleration,
    } = timing::limits(robot);
    (0..robot.dof())
        .map(|i| {
            let d = (end[i] - start[i]).abs();
            let (v, a) = (velocity[i], acceleration[i]);
            if d * a <= v * v {
                2.0 * (d / a).sqrt()
            } else {
                d / v + v / a
            }
        })
        .fold(0.0, f64::max)
}

/// Whether joint `joint` (1-based) moves along `path` and has a limit
/// `field` below what waypoints 10 ms apart show at its values: the
/// documented rule, applied independently.
fn too_fine(robot: &Robot, path: &[Vec<f64>], joint: usize, field: &str) -> bool {
    let i = joint - 1;
    let moves = path.iter().any(|q| q[i] != path[0][i]);
    let largest = path.iter().map(|q| q[i].abs()).fold(0.0, f64::max);
    let rates = timing::limits(robot);
    let (limit, power) = match field {
        "max_velocity" => (Some(rates.velocity[i]), 1),
        "max_acceleration" => (Some(rates.acceleration[i]), 2),
        _ => (robot.joints()[i].max_jerk(), 3),
    };
    let least = timing::RESOLUTION * f64::EPSILON * largest / 0.01f64.powi(power);
    moves && limit.is_some_and(|l| l < least)
}

/// The shortest motion that may be refused as too long for `robot` at the
/// 10 ms step, along a path of `vertices` vertices: each of at most
/// `vertices - 1` sections between stops spends a waypoint on its start.
fn longest(robot: &Robot, vertices: usize) -> f64 {
    let waypoints = MAX_WAYPOINTS.min(MAX_JOINT_VALUES / robot.dof());
    (waypoints - vertices) as f64 * Timing::default().dt
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(64), ..ProptestConfig::default() })]

    /// The smooth trajectory (blends, TOPP-RA, sampling) along random
    /// paths, under random limits.
    #[test]
    fn tiny_and_huge_limits_keep_every_limit_or_say_why(seed in any::<u64>()) {
        let (robot, path) = random_case(seed);
        let checker = CollisionChecker::new(robot.clone(), vec![], 0.0).unwrap();
        let result = smooth_trajectory(
            &checker,
            &robot,
            &path,
            &Timing::default(),
            &TrajectoryOptions::default(),
        );
        let end = path.last().unwrap();
        match result {
            Ok((_, w)) => {
                if let Err(e) = check(&robot, &path[0], end, &w) {
                    prop_assert!(false, "seed {seed}: {e}\n{robot:?}\n{path:?}");
                }
            }
            Err(PathError::TooLong { duration, .. }) => {
                // Refused only when the motion is really longer than a
                // plan may be.
                prop_assert!(duration > longest(&robot, path.len()), "seed {seed}: {duration}");
            }
            Err(PathError::LimitTooFine { joint, field, .. }) => {
                prop_assert!(too_fine(&robot, &path, joint, field), "seed {seed}");
            }
            Err(e) => prop_assert!(false, "seed {seed}: {e}"),
        }
    }

    /// The planner on an empty scene from a start to a joint-vector goal
    /// near it or far from it: the same, through `Planner::plan`.
    #[test]
    fn plans_keep_every_limit_or_say_why(seed in any::<u64>()) {
        let (robot, path) = random_case(seed);
        let (start, goal) = (path[0].clone(), path[1].clone());
        let scene = Scene::new(robot.clone(), vec![], 0.0, start.clone(), Goal::Q(goal.clone()))
            .unwrap();
        match Planner::new(scene, PlannerOptions::default()).plan() {
            Ok(plan) => {
                if let Err(e) = check(&robot, &start, &goal, &plan.waypoints) {
                    prop_assert!(false, "seed {seed}: {e}\n{robot:?}\n{start:?} -> {goal:?}");
                }
            }
            Err(PlanError::MotionTooLong(PathError::TooLong { duration, .. })) => {
                prop_assert!(duration > longest(&robot, 2), "seed {seed}: {duration}");
            }
            Err(PlanError::LimitTooFine(PathError::LimitTooFine { joint, field, .. })) => {
                prop_assert!(too_fine(&robot, &[start, goal], joint, field), "seed {seed}");
            }
            Err(e) => prop_assert!(false, "seed {seed}: {e}"),
        }
    }
}

/// Plans `start` -> `goal` (internal units) on an empty scene.
fn plan(robot: &Robot, start: &[f64], goal: &[f64]) -> Result<planar_planner::Plan, PlanError> {
    let scene = Scene::new(
        robot.clone(),
        vec![],
        0.0,
        start.to_vec(),
        Goal::Q(goal.to_vec()),
    )
    .unwrap();
    Planner::new(scene, PlannerOptions::default()).plan()
}

#[test]
fn a_goal_a_hair_from_the_start_is_a_motion_from_the_start_to_the_goal() {
    // Issue 24, item 1: a goal 1e-300 degrees away gave no waypoints at
    // all, and 1e-100..2e-9 degrees away two waypoints at t = 0, the first
    // of them not the start.
    let robot = planar_kinematics::paper_robot();
    let start = vec![0.0; 5];
    for degrees in [1e-300, 1e-100, 1e-12, 2e-9, 2.5e-9, 1e-6] {
        let goal = robot
            .q_from_file_units(&[0.0, 0.0, 0.0, 0.0, degrees])
            .unwrap();
        let plan = plan(&robot, &start, &goal).unwrap();
        let w = &plan.waypoints;
        assert!(w.len() >= 2, "{degrees}: {w:?}");
        assert!(w[1].t > 0.0, "{degrees}: {w:?}");
        check(&robot, &start, &goal, w).unwrap_or_else(|e| panic!("{degrees}: {e}"));
    }
    // A start at the goal is one waypoint at t = 0.
    let plan = plan(&robot, &start, &start).unwrap();
    assert_eq!(plan.waypoints.len(), 1);
    assert_eq!((plan.waypoints[0].t, &plan.waypoints[0].q), (0.0, &start));
}

/// A revolute joint of `link` 1, limits +-170 degrees, with the given
/// limits in file units.
fn joint(velocity: Option<f64>, acceleration: Option<f64>) -> Joint {
    let mut j = Joint::revolute_deg(1.0, [-170.0, 170.0]).unwrap();
    if let Some(v) = velocity {
        j = j.with_max_velocity_deg(v).unwrap();
    }
    if let Some(a) = acceleration {
        j = j.with_max_acceleration_deg(a).unwrap();
    }
    j
}

#[test]
fn a_tiny_acceleration_limit_is_never_a_teleport() {
    // Issue 24, item 2: one joint, max_acceleration 1e-8 deg/s^2, 0 to 10
    // degrees gave [{t: 0, q: 9.95}, {t: 0, q: 10}]. At the limit the motion
    // takes 2 sqrt(10 / (0.98e-8)) = 63,888 s: longer than a plan may last.
    let robot = Robot::new("one", Default::default(), vec![joint(None, Some(1e-8))]).unwrap();
    let goal = robot.q_from_file_units(&[10.0]).unwrap();
    let err = plan(&robot, &[0.0], &goal).unwrap_err();
    let PlanError::MotionTooLong(PathError::TooLong {
        duration,
        joint: pacing,
        field,
        ..
    }) = err
    else {
        panic!("{err}");
    };
    assert_eq!((pacing, field), (1, "max_acceleration"));
    assert!((duration - 2.0 * (10.0 / 0.98e-8f64).sqrt()).abs() < 1e-3 * duration);
    // Three joints at 1e-4..1e-3 deg/s^2 over a few degrees: a motion of
    // some hundreds of seconds, every limit kept (it broke the acceleration
    // limits by orders of magnitude).
    let robot = Robot::new(
        "3r",
        Default::default(),
        vec![
            joint(Some(1.0), Some(1e-3)),
            joint(Some(1.0), Some(3e-4)),
            joint(None, Some(1e-4)),
        ],
    )
    .unwrap();
    let start = robot.q_from_file_units(&[1.0, -2.0, 3.0]).unwrap();
    let goal = robot.q_from_file_units(&[4.0, 2.0, 2.0]).unwrap();
    let plan = plan(&robot, &start, &goal).unwrap();
    let duration = plan.waypoints.last().unwrap().t;
    assert!(duration > 200.0 && duration < 1000.0, "{duration}");
    check(&robot, &start, &goal, &plan.waypoints).unwrap();
}

#[test]
fn blended_paths_under_tiny_and_huge_limits_keep_them() {
    // A corner blended and timed by TOPP-RA, with the acceleration limits
    // at 1e-6 and the velocity limits at 1e9 of their defaults (and the
    // other way round): the clipping box of TOPP-RA was the speed bound,
    // 1e12 times the reachable x = s_dot^2. And limits of 1e300 deg/s and
    // deg/s^2, whose squares overflow.
    let cases = [
        (1e9, 1e-3),
        (1e-2, 1e9),
        (1e9, 1e9),
        (1.0, 1e-2),
        (1e300, 1e300),
    ];
    for (velocity, acceleration) in cases {
        let joints = vec![joint(Some(velocity), Some(acceleration)); 3];
        let robot = Robot::new("3r", Default::default(), joints).unwrap();
        let path: Vec<Vec<f64>> = [[0.0, 0.0, 0.0], [2.0, 1.0, -1.0], [3.0, 3.0, 0.0]]
            .iter()
            .map(|q| robot.q_from_file_units(q).unwrap())
            .collect();
        let checker = CollisionChecker::new(robot.clone(), vec![], 0.0).unwrap();
        let (trajectory, w) = smooth_trajectory(
            &checker,
            &robot,
            &path,
            &Timing::default(),
            &TrajectoryOptions::default(),
        )
        .unwrap();
        assert_eq!(trajectory.stops(), 0, "{velocity} {acceleration}: blended");
        check(&robot, &path[0], &path[2], &w)
            .unwrap_or_else(|e| panic!("{velocity} {acceleration}: {e}"));
    }
}
