#![allow(missing_docs, clippy::unwrap_used)]
//! Seeded IK cost: FK-made pose and position targets of a robot, each
//! seeded (a) near its own configuration (every joint moved by up to
//! 0.05 rad or 0.05 of its stroke range: the planner's steps) and (b) at
//! an independent sample; microseconds per solve (wall clock), unseeded and with
//! each `SeedPolicy`, and how far the answers are from their seeds:
//! `cargo run --release -p planar-ik-projection --example seeded_cost
//! [N [ROBOT...]]`.

use planar_ik_projection::{IkOptions, Outcome, SeedPolicy, Solver, Target};
use planar_kinematics::Robot;
use rand::RngExt;

/// Nanoseconds since the first call (wall clock: run it on an idle core,
/// and take the best of a few runs).
fn cpu_ns() -> u64 {
    static START: std::sync::OnceLock<std::time::Instant> = std::sync::OnceLock::new();
    START
        .get_or_init(std::time::Instant::now)
        .elapsed()
        .as_nanos() as u64
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let n: usize = args.first().and_then(|a| a.parse().ok()).unwrap_or(5000);
    let names: Vec<&str> = if args.len() > 1 {
        args[1..].iter().map(String::as_str).collect()
    } else {
        vec!["planar-3r", "paper-5dof", "redundant-7r", "snake-12"]
    };
    println!("robot mode seeds: us/solve unseeded, held, nearest; mean distance held, nearest");
    for name in names {
        let path = format!(
            "{}/../../configs/robots/{name}.toml",
            env!("CARGO_MANIFEST_DIR")
        );
        let robot = Robot::load(path).unwrap();
        let held = Solver::new(&robot);
        let nearest = Solver::with_options(
            &robot,
            IkOptions {
                seed_policy: SeedPolicy::Nearest,
                ..IkOptions::default()
            },
        );
        // The curves and span proofs, built on first need, are not a
        // solve's cost.
        held.prepare_proofs();
        nearest.prepare_proofs();
        let qs = robot.sample_seeded(7, n);
        let far = robot.sample_seeded(8, n);
        let mut rng = planar_kinematics::seeded_rng(9);
        let near: Vec<Vec<f64>> = qs
            .iter()
            .map(|q| {
                q.iter()
                    .zip(robot.joints())
                    .map(|(v, j)| {
                        let step = if j.is_revolute() {
                            0.05
                        } else {
                            0.05 * (j.max() - j.min())
                        };
                        j.clamp(v + step * (2.0 * rng.random::<f64>() - 1.0))
                    })
                    .collect()
            })
            .collect();
        for pose in [true, false] {
            let targets: Vec<Target> = qs
                .iter()
                .map(|q| {
                    let e = robot.fk(q);
                    if pose {
                        Target::Pose {
                            position: e.translation,
                            phi: e.angle,
                        }
                    } else {
                        Target::Position(e.translation)
                    }
                })
                .collect();
            for (label, seeds) in [("near", &near), ("random", &far)] {
                let t0 = cpu_ns();
                for t in &targets {
                    std::hint::black_box(held.solve(t));
                }
                let unseeded = (cpu_ns() - t0) as f64 / 1e3 / n as f64;
                let mut row = Vec::new();
                for solver in [&held, &nearest] {
                    let t0 = cpu_ns();
                    let mut total = 0.0;
                    for (t, s) in targets.iter().zip(seeds.iter()) {
                        if let Outcome::Solved(x) = solver.solve_seeded(t, s) {
                            total += dist(&x.q, s);
                        }
                    }
                    let us = (cpu_ns() - t0) as f64 / 1e3 / n as f64;
                    row.push((us, total / n as f64));
                }
                println!(
                    "{name} {} {label}: {unseeded:.2} {:.2} {:.2}; {:.3} {:.3}",
                    if pose { "pose" } else { "position" },
                    row[0].0,
                    row[1].0,
                    row[0].1,
                    row[1].1
                );
            }
        }
    }
}
