#![allow(missing_docs, clippy::unwrap_used)]
//! Debug one ray of a robot file: candidates, gaps and membership.
//! `cargo run --release -p planar-workspace --example debug_ray ROBOT ALPHA_DEG`.

use planar_geometry::DVec2;
use planar_ik_projection::{Outcome, Solver, Target};
use planar_kinematics::Robot;
use planar_workspace::{BoundaryCurves, Workspace, WorkspaceOptions, monte_carlo_radii};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let robot = Robot::load(&args[1]).unwrap();
    let base = robot.base().translation;
    let alpha: f64 = match args.get(2) {
        Some(a) => a.parse::<f64>().unwrap().to_radians(),
        None => {
            let ws = Workspace::new(&robot, None, WorkspaceOptions::default());
            monte_carlo_radii(
                &robot,
                40,
                std::env::var("SEED")
                    .ok()
                    .and_then(|s| s.parse().ok())
                    .unwrap_or(12),
            )
            .into_iter()
            .find(|&(a, r)| {
                !ws.ray(a)
                    .iter()
                    .any(|i| r >= i.r[0] - 1e-6 && r <= i.r[1] + 1e-6)
            })
            .map(|(a, r)| {
                println!("miss: alpha {a} r {r}");
                a
            })
            .unwrap_or(0.0)
        }
    };
    let u = DVec2::new(alpha.cos(), alpha.sin());
    let curves = BoundaryCurves::new(&robot);
    let mut c = curves.on_ray(&robot, base, u);
    c.sort_by(|a, b| a.r.total_cmp(&b.r));
    println!(
        "{} families, complete {}",
        curves.len(),
        curves.is_complete()
    );
    for x in &c {
        println!("cand r = {:.9} q = {:?}", x.r, robot.q_to_file_units(&x.q));
    }
    let solver = Solver::new(&robot);
    for w in c.windows(2) {
        let mid = 0.5 * (w[0].r + w[1].r);
        let out = solver.solve(&Target::Position(base + mid * u));
        println!("gap mid {mid:.6}: {}", matches!(out, Outcome::Solved(_)));
    }
    if let Ok(r0) = std::env::var("WALK") {
        let r0: f64 = r0.parse().unwrap();
        walk(&robot, alpha, r0, 1.0);
        walk(&robot, alpha, r0, -1.0);
    }
    let ws = Workspace::new(&robot, None, WorkspaceOptions::default());
    println!(
        "{:?}",
        ws.ray(alpha).iter().map(|i| i.r).collect::<Vec<_>>()
    );
    // MC samples near the ray.
    let mut near: Vec<f64> = monte_carlo_radii(&robot, 2_000_000, 1)
        .into_iter()
        .filter(|(a, _)| planar_geometry::angle_diff(*a, alpha).abs() < 2e-4)
        .map(|(_, r)| r)
        .collect();
    near.sort_by(f64::total_cmp);
    println!(
        "MC radii near the ray: {} from {:?} to {:?}",
        near.len(),
        near.first(),
        near.last()
    );
    let mut last = f64::NAN;
    for r in near {
        if r - last > 1.0 {
            println!("  MC jump {last:.3} -> {r:.3}");
        }
        last = r;
    }
}

/// Walks outward along the ray from radius `r0` by seeded IK and prints the
/// last configuration reached.
#[allow(dead_code)]
pub fn walk(robot: &Robot, alpha: f64, r0: f64, step: f64) {
    let base = robot.base().translation;
    let u = DVec2::new(alpha.cos(), alpha.sin());
    let solver = Solver::new(robot);
    let Outcome::Solved(mut s) = solver.solve(&Target::Position(base + r0 * u)) else {
        println!("walk: start unreachable");
        return;
    };
    let mut r = r0;
    let mut step = step;
    while step.abs() > 1e-9 {
        match solver.solve_seeded(&Target::Position(base + (r + step) * u), &s.q) {
            Outcome::Solved(n) => {
                s = n;
                r += step;
            }
            _ => step /= 2.0,
        }
    }
    println!(
        "walk from {r0} by {step}: boundary near r = {r:.9}, q = {:?}",
        robot.q_to_file_units(&s.q)
    );
}
