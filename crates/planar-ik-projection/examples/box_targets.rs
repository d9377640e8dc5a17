#![allow(missing_docs, clippy::unwrap_used)]
//! Box targets: N targets uniform in the square [-reach, reach]^2 around the
//! base (phi uniform in pose mode) for every robot in `configs/robots/`,
//! with the count and the mean, median and 99th percentile time of each
//! outcome: `cargo run --release -p planar-ik-projection --example
//! box_targets [N [ROBOT]]`.

use std::time::Instant;

use planar_geometry::DVec2;
use planar_ik_projection::{Outcome, Solver, Target};
use planar_kinematics::Robot;
use rand::RngExt;

fn stats(times: &mut [f64]) -> String {
    if times.is_empty() {
        return "-".into();
    }
    times.sort_by(f64::total_cmp);
    let mean = times.iter().sum::<f64>() / times.len() as f64;
    let at = |p: f64| times[((times.len() - 1) as f64 * p).round() as usize];
    format!("{:.2}/{:.2}/{:.1}", mean, at(0.5), at(0.99))
}

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(3_000);
    let only: Option<String> = std::env::args().nth(2);
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/robots");
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    paths.sort();
    println!(
        "robot mode: ok unreachable failed | mean/median/p99 us of ok, unreachable, failed | mean us all | set-up ms"
    );
    for path in paths {
        let robot = Robot::load(&path).unwrap();
        if only.as_deref().is_some_and(|o| o != robot.name()) {
            continue;
        }
        for pose in [true, false] {
            let started = Instant::now();
            let solver = Solver::new(&robot);
            solver.prepare_proofs();
            let setup = started.elapsed().as_secs_f64() * 1e3;
            let reach = robot.max_reach();
            let base = robot.base().translation;
            let mut rng = planar_kinematics::seeded_rng(21);
            let targets: Vec<Target> = (0..n)
                .map(|_| {
                    let p = base
                        + DVec2::new(
                            rng.random_range(-reach..reach),
                            rng.random_range(-reach..reach),
                        );
                    if pose {
                        Target::Pose {
                            position: p,
                            phi: rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
                        }
                    } else {
                        Target::Position(p)
                    }
                })
                .collect();
            let mut times = [Vec::new(), Vec::new(), Vec::new()];
            let all = Instant::now();
            for t in &targets {
                let t0 = Instant::now();
                let out = solver.solve(t);
                let us = t0.elapsed().as_secs_f64() * 1e6;
                let k = match out {
                    Outcome::Solved(_) => 0,
                    Outcome::Unreachable(_) => 1,
                    Outcome::Failed => {
                        if std::env::var_os("BOX_SHOW_FAILED").is_some() {
                            eprintln!("failed: {t:?}");
                        }
                        2
                    }
                };
                times[k].push(us);
            }
            let mean = all.elapsed().as_secs_f64() * 1e6 / n as f64;
            let counts = [times[0].len(), times[1].len(), times[2].len()];
            let [a, b, c] = &mut times;
            println!(
                "{:<26} {:<8} {:>6} {:>6} {:>6} | {} , {} , {} | {:.2} | {:.1}",
                robot.name(),
                if pose { "pose" } else { "position" },
                counts[0],
                counts[1],
                counts[2],
                stats(a),
                stats(b),
                stats(c),
                mean,
                setup
            );
        }
    }
}
