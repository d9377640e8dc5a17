//! Continuous joints (issue 20 item 3): every planner moves them the short
//! way round, and a `goal.q` value of a continuous joint is met modulo
//! 2 pi; goals in self-collision are refused.

use std::f64::consts::{PI, TAU};

use planar_collision::{Goal, Scene, Violation};
use planar_geometry::{DVec2, Polygon, Transform2, wrap_angle};
use planar_kinematics::{Joint, Robot, Target, seeded_rng};
use planar_planner::{Method, Plan, PlanError, Planner, PlannerOptions};
use proptest::prelude::*;
use rand::RngExt;

use crate::recheck::recheck;

use planar_kinematics::proptest_cases as cases;

/// A three-link arm of continuous joints (links 1, 0.8, 0.5).
fn arm() -> Robot {
    let joints = [1.0, 0.8, 0.5]
        .into_iter()
        .map(|l| Joint::continuous(l).unwrap())
        .collect();
    Robot::new("cont-3r", Transform2::IDENTITY, joints).unwrap()
}

/// A block below the base: the arm's first link cannot swing through
/// -90 degrees, so from 170 to -170 degrees only the short way (across
/// +-180) is open.
fn block() -> Polygon {
    Polygon::new(vec![
        DVec2::new(-0.3, -0.3),
        DVec2::new(0.3, -0.3),
        DVec2::new(0.3, -2.5),
        DVec2::new(-0.3, -2.5),
    ])
    .unwrap()
}

fn deg(v: [f64; 3]) -> Vec<f64> {
    v.iter().map(|x| x.to_radians()).collect()
}

/// The largest change of a continuous joint over one motion of the plan's
/// path and of its waypoints, and the total turn of joint `joint` along
/// the path as written.
fn turns(plan: &Plan, robot: &Robot, joint: usize) -> (f64, f64) {
    let mut most = 0.0_f64;
    let waypoints: Vec<Vec<f64>> = plan.waypoints.iter().map(|w| w.q.clone()).collect();
    for path in [&plan.path, &waypoints] {
        for w in path.windows(2) {
            for (i, j) in robot.joints().iter().enumerate() {
                if j.is_continuous() {
                    most = most.max((w[1][i] - w[0][i]).abs());
                }
            }
        }
    }
    let travel = plan
        .path
        .windows(2)
        .map(|w| (w[1][joint] - w[0][joint]).abs())
        .sum();
    (most, travel)
}

/// Every straight motion of the path and of the waypoints certified free
/// (self-collision included) by the exact checker.
fn certified(scene: &Scene, plan: &Plan) {
    let checker = scene.checker();
    let waypoints: Vec<Vec<f64>> = plan.waypoints.iter().map(|w| w.q.clone()).collect();
    for path in [&plan.path, &waypoints] {
        for w in path.windows(2) {
            assert!(
                checker.check_motion(&w[0], &w[1]).is_free(),
                "motion {:?} -> {:?}",
                w[0],
                w[1]
            );
        }
    }
}

fn plan(scene: &Scene, method: Method) -> Plan {
    let options = PlannerOptions {
        method,
        ..PlannerOptions::default()
    };
    let plan = Planner::new(scene.clone(), options)
        .plan()
        .unwrap_or_else(|e| panic!("{}: {e}", method.name()));
    recheck(scene, &plan);
    certified(scene, &plan);
    plan
}

/// Start 170 degrees, goal -170 (or 190): the planned motion turns the
/// first joint about 20 degrees across +-180, never 340 the long way
/// (which the block closes), with every method; the last configuration is
/// the goal modulo 360.
#[test]
fn the_short_way_across_pi_with_every_method() {
    for goal in [-170.0, 190.0] {
        let scene = Scene::new(
            arm(),
            vec![block()],
            0.05,
            deg([170.0, 10.0, 0.0]),
            Goal::Q(deg([goal, 10.0, 0.0])),
        )
        .unwrap();
        for method in [Method::Full, Method::Rrt, Method::AStar] {
            let plan = plan(&scene, method);
            let (most, travel) = turns(&plan, scene.robot(), 0);
            assert!(most <= PI, "{}: a motion turns {most} rad", method.name());
            assert!(
                travel < 40f64.to_radians(),
                "{} goal {goal}: the first joint travels {} degrees",
                method.name(),
                travel.to_degrees()
            );
            let end = plan.path.last().unwrap();
            assert!(wrap_angle(end[0] - goal.to_radians()).abs() < 1e-9);
            // The end is the goal, written in the start's turn: 190.
            assert!((end[0] - 190f64.to_radians()).abs() < 1e-9, "{end:?}");
        }
    }
}

/// Without obstacles the paper's method plans a pose goal across +-180:
/// the IK's answers in [-180, 180] are unwrapped towards the previous
/// configuration, so no step spins a joint by a full turn.
#[test]
fn the_papers_method_unwraps_its_ik_solutions() {
    let robot = arm();
    let end = robot.fk(&deg([-160.0, 20.0, -10.0]));
    let scene = Scene::new(
        robot,
        vec![],
        0.0,
        deg([165.0, 10.0, 0.0]),
        Goal::Target(Target::Pose {
            position: end.translation,
            phi: end.angle,
        }),
    )
    .unwrap();
    for method in [Method::Paper, Method::Full] {
        let plan = plan(&scene, method);
        let (most, travel) = turns(&plan, scene.robot(), 0);
        assert!(most <= PI, "{}: a motion turns {most} rad", method.name());
        assert!(
            travel < 120f64.to_radians(),
            "{}: the first joint travels {} degrees",
            method.name(),
            travel.to_degrees()
        );
    }
}

/// A goal configuration in self-collision is refused, naming the links.
#[test]
fn a_goal_in_self_collision_names_the_links() {
    let robot = arm().with_self_collision(0.0).unwrap();
    let scene = Scene::new(
        robot,
        vec![],
        0.0,
        vec![0.0; 3],
        Goal::Q(deg([0.0, 170.0, 170.0])),
    )
    .unwrap();
    match Planner::new(scene, PlannerOptions::default()).plan() {
        Err(PlanError::GoalInCollision(Violation::SelfCollision(pair))) => {
            assert_eq!((pair.first, pair.second), (0, 2));
        }
        other => panic!("expected a goal in self-collision, got {other:?}"),
    }
}

/// A random arm of 2 to 4 joints, each continuous with probability 3/4, some
/// with self-collision, an obstacle or none, and a free start and goal
/// (a joint vector, or the pose of one); `None` for a draw that is not
/// valid.
fn random_scene(seed: u64) -> Option<(Scene, bool)> {
    let mut rng = seeded_rng(seed);
    let n = rng.random_range(2..=4usize);
    let joints: Vec<Joint> = (0..n)
        .map(|_| {
            let link = rng.random_range(0.3..1.2);
            if rng.random::<f64>() < 0.75 {
                Joint::continuous(link).unwrap()
            } else {
                Joint::revolute_deg(link, [-170.0, 170.0]).unwrap()
            }
        })
        .collect();
    let mut robot = Robot::new("random", Transform2::IDENTITY, joints).unwrap();
    if rng.random::<f64>() < 0.5 {
        robot = robot.with_self_collision(0.0).unwrap();
    }
    let reach = robot.max_reach();
    let mut obstacles = Vec::new();
    if rng.random::<f64>() < 0.6 {
        let c = reach * rng.random_range(0.5..0.9) * DVec2::from_angle(rng.random_range(0.0..TAU));
        let s = 0.1 * reach;
        obstacles.push(
            Polygon::new(vec![
                c + DVec2::new(-s, -s),
                c + DVec2::new(s, -s),
                c + DVec2::new(s, s),
                c + DVec2::new(-s, s),
            ])
            .ok()?,
        );
    }
    let free = |q: &[f64], obstacles: &[Polygon]| {
        Scene::new(
            robot.clone(),
            obstacles.to_vec(),
            0.0,
            q.to_vec(),
            Goal::Q(q.to_vec()),
        )
        .is_ok()
    };
    let start = robot.sample(&mut rng);
    let goal = robot.sample(&mut rng);
    if !free(&start, &obstacles) || !free(&goal, &obstacles) {
        return None;
    }
    let by_pose = rng.random::<f64>() < 0.3;
    let goal = if by_pose {
        let end = robot.fk(&goal);
        Goal::Target(Target::Pose {
            position: end.translation,
            phi: end.angle,
        })
    } else {
        Goal::Q(goal)
    };
    Scene::new(robot, obstacles, 0.0, start, goal)
        .ok()
        .map(|s| (s, by_pose))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(16), ..ProptestConfig::default() })]

    /// Every plan on a random continuous arm moves each continuous joint by
    /// at most pi per motion, ends at the goal (modulo 2 pi on continuous
    /// joints), and every motion is certified free.
    #[test]
    fn continuous_arms_go_the_short_way(seed in 0u64..1_000_000) {
        let Some((scene, _)) = random_scene(seed) else {
            return Ok(());
        };
        let options = PlannerOptions {
            timeout: std::time::Duration::from_secs(20),
            seed,
            ..PlannerOptions::default()
        };
        match Planner::new(scene.clone(), options).plan() {
            Ok(plan) => {
                recheck(&scene, &plan);
                certified(&scene, &plan);
                let (most, _) = turns(&plan, scene.robot(), 0);
                prop_assert!(most <= PI + 1e-12, "a motion turns {most} rad");
            }
            // A random draw may have no path; it must say why.
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
    }
}
