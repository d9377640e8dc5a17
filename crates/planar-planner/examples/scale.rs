//! The full planner on scene files, several seeds each: successes, median
//! and 90th-percentile time, the stage that answered.
//! `cargo run --release -p planar-planner --example scale -- SEEDS SCENE...`
//! (`RESOLUTION` and `RANGE` override the RRT options, `TIMEOUT_MS` the
//! budget).
#![allow(clippy::unwrap_used)]

use std::time::Duration;

use planar_collision::Scene;
use planar_planner::{Planner, PlannerOptions, RrtOptions};

fn env(name: &str) -> Option<f64> {
    std::env::var(name).ok().and_then(|s| s.parse().ok())
}

fn main() {
    let mut args = std::env::args().skip(1);
    let seeds: u64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(10);
    let defaults = RrtOptions::default();
    let rrt = RrtOptions {
        resolution: env("RESOLUTION").unwrap_or(defaults.resolution),
        range: env("RANGE").unwrap_or(defaults.range),
        ..defaults
    };
    let timeout = Duration::from_millis(env("TIMEOUT_MS").unwrap_or(5000.0) as u64);
    for path in args {
        let scene = Scene::load(&path).unwrap();
        let mut times = Vec::new();
        let mut ok = 0;
        let mut stages = std::collections::BTreeMap::new();
        for seed in 0..seeds {
            let options = PlannerOptions {
                seed,
                timeout,
                rrt,
                ..PlannerOptions::default()
            };
            let started = std::time::Instant::now();
            let result = Planner::new(scene.clone(), options).plan();
            let t = started.elapsed().as_secs_f64();
            times.push(t);
            match result {
                Ok(plan) => {
                    ok += 1;
                    *stages.entry(format!("{:?}", plan.stage)).or_insert(0) += 1;
                }
                Err(e) => {
                    *stages
                        .entry(e.to_string().chars().take(30).collect::<String>())
                        .or_insert(0) += 1;
                }
            }
        }
        times.sort_by(f64::total_cmp);
        let q = |f: f64| times[((times.len() - 1) as f64 * f).round() as usize];
        println!(
            "{path}: {ok}/{seeds} median {:.3} s p90 {:.3} s {stages:?}",
            q(0.5),
            q(0.9)
        );
    }
}
