//! Plans every scene of configs/scenes with every method and prints the
//! outcome and time: `cargo run --release -p planar-planner --example probe [SEEDS]`.
#![allow(clippy::unwrap_used)]

use planar_collision::Scene;
use planar_planner::{Method, Planner, PlannerOptions};

fn main() {
    let seeds: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(3);
    let only = std::env::args().nth(2);
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/scenes");
    let mut names: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    names.sort();
    for path in names {
        let scene = Scene::load(&path).unwrap();
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        if only.as_ref().is_some_and(|o| !name.contains(o.as_str())) {
            continue;
        }
        for method in Method::ALL {
            for seed in 0..seeds {
                let options = PlannerOptions {
                    method,
                    seed,
                    ..PlannerOptions::default()
                };
                let t = std::time::Instant::now();
                let result = Planner::new(scene.clone(), options).plan();
                let ms = t.elapsed().as_secs_f64() * 1e3;
                match result {
                    Ok(p) => println!(
                        "{name} {} seed {seed}: ok {:?} {} vertices {} waypoints {:.1} ms, {:.2} s",
                        method.name(),
                        p.stage,
                        p.path.len(),
                        p.waypoints.len(),
                        ms,
                        p.waypoints.last().unwrap().t
                    ),
                    Err(e) => println!(
                        "{name} {} seed {seed}: no path {:.1} ms: {e}",
                        method.name(),
                        ms
                    ),
                }
            }
        }
    }
}
