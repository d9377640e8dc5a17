#![allow(clippy::unwrap_used, missing_docs)]
use planar_collision::Scene;
use planar_planner::{Method, Planner, PlannerOptions};
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let name = &a[1];
    let step: f64 = a[2].parse().unwrap();
    let goals: usize = a[3].parse().unwrap();
    let seeds: u64 = a[4].parse().unwrap();
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/scenes");
    let scene = Scene::load(format!("{dir}/{name}.toml")).unwrap();
    let mut times = vec![];
    let mut fails = 0;
    for seed in 0..seeds {
        let mut o = PlannerOptions {
            method: Method::Rrt,
            seed,
            timeout: std::time::Duration::from_secs(
                std::env::var("SECS")
                    .ok()
                    .and_then(|s| s.parse().ok())
                    .unwrap_or(5),
            ),
            ..PlannerOptions::default()
        };
        o.rrt.step = step;
        o.goal_configurations = goals;
        let t = std::time::Instant::now();
        match Planner::new(&scene, o).plan() {
            Ok(_) => times.push(t.elapsed().as_secs_f64() * 1e3),
            Err(_) => fails += 1,
        }
    }
    times.sort_by(f64::total_cmp);
    println!(
        "{name} step {step} goals {goals}: fails {fails}, median {:.1} ms, max {:.1}",
        times.get(times.len() / 2).copied().unwrap_or(f64::NAN),
        times.last().copied().unwrap_or(f64::NAN)
    );
}
