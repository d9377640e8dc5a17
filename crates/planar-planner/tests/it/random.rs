//! Random scenes: random robots of `configs/robots/`, convex and concave
//! obstacles, random free starts and goals of every kind; every plan is
//! re-checked independently, every no-path answer must come with a reason
//! and within the budget.

use std::path::PathBuf;
use std::time::Duration;

use planar_collision::{Goal, Scene};
use planar_geometry::{DVec2, Polygon};
use planar_kinematics::{Robot, seeded_rng};
use planar_planner::{PlanError, Planner, PlannerOptions};
use proptest::prelude::*;
use rand::RngExt;

use crate::recheck::recheck;
use planar_kinematics::Target;

fn robot(name: &str) -> Robot {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../../configs/robots/{name}.toml"));
    Robot::load(path).unwrap()
}

/// A convex square or triangle, or a concave L, of size `s` at `c`.
fn obstacle(kind: u8, c: DVec2, s: f64, turn: f64) -> Polygon {
    let local: Vec<DVec2> = match kind % 3 {
        0 => vec![(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)],
        1 => vec![(-1.0, -1.0), (1.0, -1.0), (0.0, 1.0)],
        _ => vec![
            (-1.0, -1.0),
            (1.0, -1.0),
            (1.0, -0.4),
            (-0.4, -0.4),
            (-0.4, 1.0),
            (-1.0, 1.0),
        ],
    }
    .into_iter()
    .map(|(x, y)| c + s * DVec2::from_angle(turn).rotate(DVec2::new(x, y)))
    .collect();
    Polygon::new(local).unwrap()
}

/// A random valid scene, or `None` when the draw gives an invalid one.
fn random_scene(seed: u64) -> Option<Scene> {
    let mut rng = seeded_rng(seed);
    let names = ["paper-5dof", "planar-3r", "mixed-rprpr", "redundant-7r"];
    let robot = robot(names[rng.random_range(0..names.len())]);
    let reach = robot.max_reach();
    let base = robot.base().translation;
    let k = [0.0, 0.01 * reach, 0.02 * reach][rng.random_range(0..3usize)];
    let count = rng.random_range(1..7usize);
    let mut obstacles = Vec::new();
    for _ in 0..count {
        let r = reach * rng.random_range(0.35f64..0.9);
        let c = base + r * DVec2::from_angle(rng.random_range(0.0..std::f64::consts::TAU));
        let p = obstacle(
            rng.random_range(0..3u8),
            c,
            reach * rng.random_range(0.06..0.18),
            rng.random_range(0.0..std::f64::consts::TAU),
        );
        if p.distance_to_point(base) > k + 1.0 {
            obstacles.push(p);
        }
    }
    let checker =
        planar_collision::CollisionChecker::new(robot.clone(), obstacles.clone(), k).ok()?;
    let mut free = || {
        (0..100)
            .map(|_| robot.sample(&mut rng))
            .find(|q| checker.is_free(q))
    };
    let start = free()?;
    let goal_q = free()?;
    let end = robot.fk(&goal_q);
    let goal = match seed % 3 {
        0 => Goal::Q(goal_q),
        1 => Goal::Target(Target::Position(end.translation)),
        _ => Goal::Target(Target::Pose {
            position: end.translation,
            phi: end.angle,
        }),
    };
    Scene::new(robot, obstacles, k, start, goal).ok()
}

use planar_kinematics::proptest_cases as cases;

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(40), ..ProptestConfig::default() })]

    #[test]
    fn random_scenes_plans_are_rechecked(seed in 0u64..1_000_000) {
        let Some(scene) = random_scene(seed) else { return Ok(()); };
        let options = PlannerOptions {
            seed,
            timeout: Duration::from_millis(1000),
            ..PlannerOptions::default()
        };
        let started = std::time::Instant::now();
        match Planner::new(scene.clone(), options).plan() {
            Ok(plan) => {
                eprintln!("random {seed}: {:?}", plan.stage);
                recheck(&scene, &plan);
            }
            Err(e) => {
                eprintln!("random {seed}: {e}");
                prop_assert!(!e.to_string().is_empty());
                prop_assert!(started.elapsed() < Duration::from_millis(2500), "{e}");
                if let PlanError::PaperFailed(reason) = &e {
                    prop_assert!(false, "the full planner does not stop at the paper's method: {reason}");
                }
            }
        }
    }
}
