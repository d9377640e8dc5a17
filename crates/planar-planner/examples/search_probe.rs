//! Plans scenes with one method over several seeds and prints how many
//! were solved, the median and the slowest planning time and the median
//! motion duration:
//! `cargo run --release -p planar-planner --example search_probe -- METHOD SEEDS SCENE...`
//! (METHOD: full, paper, rrt, astar or kpiece). The environment overrides
//! [`planar_planner::KpieceOptions`] for tuning: KP_RANGE, KP_CELL,
//! KP_MINF (min_valid_fraction), KP_CMINF (continuous_min_valid_fraction),
//! KP_BIAS, KP_UNI (1: one tree),
//! KP_RANDOM (1: random projection), KP_WIDE, KP_RES, KP_MAX,
//! KP_RESTART, KP_RNODES and KP_BORDER; GOALS the goal configurations;
//! PROBE_SEEDS (e.g. 1,6,8) the seeds. Each plan has 60 s, or PROBE_MS
//! milliseconds. PROBE_VERBOSE=1 prints each seed's time and outcome.
#![allow(clippy::unwrap_used)]

use planar_collision::Scene;
use planar_planner::{Method, Planner, PlannerOptions};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let method = match args.first().map(String::as_str) {
        Some("kpiece") => Method::Kpiece,
        Some(name) => Method::ALL.into_iter().find(|m| m.name() == name).unwrap(),
        None => Method::Full,
    };
    let seeds: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(5);
    for path in &args[2.min(args.len())..] {
        let scene = Scene::load(path).unwrap();
        let mut times = Vec::new();
        let mut durations = Vec::new();
        let mut stages = std::collections::BTreeMap::new();
        let mut failed = 0;
        // PROBE_SEEDS=1,6,8 plans those seeds instead of 0..SEEDS.
        let list: Vec<u64> = match std::env::var("PROBE_SEEDS") {
            Ok(v) => v.split(',').filter_map(|x| x.trim().parse().ok()).collect(),
            Err(_) => (0..seeds).collect(),
        };
        let seeds = list.len() as u64;
        for &seed in &list {
            let mut options = PlannerOptions {
                method,
                seed,
                timeout: std::time::Duration::from_millis(
                    std::env::var("PROBE_MS")
                        .ok()
                        .and_then(|v| v.parse().ok())
                        .unwrap_or(60_000),
                ),
                ..PlannerOptions::default()
            };
            let env = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<f64>().ok());
            if let Some(v) = env("KP_RANGE") {
                options.kpiece.range = v;
            }
            if let Some(v) = env("KP_CELL") {
                options.kpiece.cell_size = v;
            }
            if let Some(v) = env("KP_MINF") {
                options.kpiece.min_valid_fraction = v;
            }
            if let Some(v) = env("KP_CMINF") {
                options.kpiece.continuous_min_valid_fraction = v;
            }
            if let Some(v) = env("KP_BIAS") {
                options.kpiece.goal_bias = v;
            }
            if let Some(v) = env("KP_UNI") {
                options.kpiece.bidirectional = v == 0.0;
            }
            if let Some(v) = env("KP_RANDOM") {
                options.kpiece.random_projection = v != 0.0;
            }
            if let Some(v) = env("KP_WIDE") {
                options.kpiece.wide = v != 0.0;
            }
            if let Some(v) = env("KP_RES") {
                options.kpiece.resolution = v;
            }
            if let Some(v) = env("KP_MAX") {
                options.kpiece.max_expansions = v as usize;
            }
            if let Some(v) = env("KP_RESTART") {
                options.kpiece.restart_expansions = v as usize;
            }
            if let Some(v) = env("KP_RNODES") {
                options.kpiece.restart_nodes = v as usize;
            }
            if let Some(v) = env("KP_LOCAL") {
                options.kpiece.local_fraction = v;
            }
            if let Some(v) = env("KP_LRANGE") {
                options.kpiece.local_range = v;
            }
            if let Some(v) = env("GOALS") {
                options.goal_configurations = v as usize;
            }
            if let Some(v) = env("KP_BORDER") {
                options.kpiece.border_fraction = v;
            }
            let t = std::time::Instant::now();
            let result = Planner::new(scene.clone(), options).plan();
            times.push(t.elapsed().as_secs_f64() * 1e3);
            // PROBE_VERBOSE=1: each seed's time and outcome on stderr.
            if std::env::var_os("PROBE_VERBOSE").is_some() {
                eprintln!(
                    "seed {seed}: {:.0} ms {}",
                    times[times.len() - 1],
                    if result.is_ok() { "solved" } else { "failed" }
                );
            }
            match result {
                Ok(p) => {
                    durations.push(p.waypoints.last().unwrap().t);
                    *stages.entry(p.stage.name()).or_insert(0) += 1;
                }
                Err(e) => {
                    failed += 1;
                    eprintln!("{path} seed {seed}: {e}");
                }
            }
        }
        times.sort_by(f64::total_cmp);
        durations.sort_by(f64::total_cmp);
        println!(
            "{path}: {}/{seeds} solved {stages:?}, median {:.1} ms, max {:.1} ms, median duration {:.2} s",
            seeds - failed,
            times[times.len() / 2],
            times[times.len() - 1],
            durations
                .get(durations.len() / 2)
                .copied()
                .unwrap_or(f64::NAN)
        );
    }
}
