//! Collision benchmark set-up shared by `benches/collision.rs` and the
//! report: the paper robot and the 12-joint snake against scenes of 1, 10
//! and 100 obstacles (up to 1,000 edges). The 1-obstacle scene of the paper
//! robot is `configs/scenes/paper.toml`; the others are generated,
//! deterministically: ten-vertex star polygons of radius 2 to 4 scattered
//! over the robot's reach, k = 1.

use planar_collision::{CollisionChecker, Scene};
use planar_geometry::{DVec2, Polygon};
use planar_kinematics::{Robot, seeded_rng};
use rand::RngExt;

use crate::{configs_dir, robot};

/// Obstacle counts of the scenes.
pub const COUNTS: [usize; 3] = [1, 10, 100];

/// `count` ten-vertex obstacles around `robot`'s base, none within 8 of it.
pub fn obstacles(robot: &Robot, count: usize, seed: u64) -> Vec<Polygon> {
    let mut rng = seeded_rng(seed);
    let base = robot.base().translation;
    let reach = robot.max_reach();
    let mut out = Vec::with_capacity(count);
    while out.len() < count {
        let r = reach * rng.random_range(0.15f64..0.95).sqrt();
        let a = rng.random_range(0.0..core::f64::consts::TAU);
        let centre = base + r * DVec2::from_angle(a);
        let size = rng.random_range(2.0..4.0);
        let spin = rng.random_range(0.0..1.0);
        let vertices = (0..10)
            .map(|i| {
                let t = spin + core::f64::consts::TAU * i as f64 / 10.0;
                let radius = size * rng.random_range(0.6..1.0);
                centre + radius * DVec2::from_angle(t)
            })
            .collect();
        if let Ok(p) = Polygon::new(vertices)
            && p.distance_to_point(base) > 8.0
        {
            out.push(p);
        }
    }
    out
}

/// The checker of robot `name` against `count` obstacles.
///
/// # Panics
/// If the project's own configs are invalid.
pub fn checker(name: &str, count: usize) -> CollisionChecker {
    if name == "paper-5dof" && count == 1 {
        let scene = Scene::load(configs_dir().join("scenes/paper.toml")).expect("paper scene");
        return scene.checker().clone();
    }
    let robot = robot(name);
    let obstacles = obstacles(&robot, count, 42 + count as u64);
    CollisionChecker::new(robot, obstacles, 1.0).expect("valid checker")
}

/// A straight joint-space motion, from and to.
pub type Motion = (Vec<f64>, Vec<f64>);

/// Seeded configurations, and pairs of free configurations a short step
/// apart (as a planner's local steps are).
pub fn samples(checker: &CollisionChecker) -> (Vec<Vec<f64>>, Vec<Motion>) {
    let robot = checker.robot();
    let qs = robot.sample_seeded(7, 256);
    let mut rng = seeded_rng(9);
    let mut pairs = Vec::new();
    for _ in 0..20_000 {
        if pairs.len() == 32 {
            break;
        }
        let qa = robot.sample(&mut rng);
        if !checker.is_free(&qa) {
            continue;
        }
        let qb: Vec<f64> = robot
            .joints()
            .iter()
            .zip(&qa)
            .map(|(j, &v)| {
                (v + 0.1 * (j.max() - j.min()) * rng.random_range(-1.0..1.0))
                    .clamp(j.min(), j.max())
            })
            .collect();
        if checker.is_free(&qb) {
            pairs.push((qa, qb));
        }
    }
    (qs, pairs)
}
