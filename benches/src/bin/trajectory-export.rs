//! Plans every scene of `configs/scenes/` with seeds 0..N (default 5) and
//! writes one JSON object per plan and line: the smoothed geometric path
//! ([`planar_planner::Trajectory::path_sections`]), the joint limits the
//! time law used, our duration, the rest-to-rest duration along the same
//! shortcut path and the interior stops. `benches/scripts/toppra_compare.py`
//! reads it and times the same paths with TOPP-RA:
//! `cargo run --release -p planar-benches --bin trajectory-export -- 5`.
//! A second argument keeps only the scenes whose file name contains it
//! (`-- 5 horn-20-self`).

use planar_benches::planner::{options, scene, scene_paths};
use planar_planner::{Method, Planner, Timing, timing};
use serde_json::json;

fn main() {
    let seeds: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    let only = std::env::args().nth(2).unwrap_or_default();
    for path in scene_paths() {
        if !path.to_string_lossy().contains(&only) {
            continue;
        }
        let scene = scene(&path);
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let timing::JointRates {
            velocity: vmax,
            acceleration: amax,
        } = timing::limits(scene.robot());
        let safety = Timing::default().safety;
        for seed in 0..seeds {
            eprintln!("trajectory-export: {name} seed {seed}");
            let Ok(plan) = Planner::new(scene.clone(), options(Method::Full, seed)).plan() else {
                continue;
            };
            if plan.path.len() < 2 {
                continue;
            }
            let Ok(rest) = timing::parameterise(scene.robot(), &plan.path, &Timing::default())
            else {
                continue;
            };
            let sections: Vec<_> = plan
                .trajectory
                .path_sections()
                .iter()
                .map(|pieces| {
                    let mut breakpoints: Vec<f64> = pieces.iter().map(|p| p.start).collect();
                    breakpoints.extend(pieces.last().map(|p| p.end));
                    let coefficients: Vec<_> =
                        pieces.iter().map(|p| p.coefficients.to_vec()).collect();
                    json!({"breakpoints": breakpoints, "coefficients": coefficients})
                })
                .collect();
            let scaled = |v: &[f64]| v.iter().map(|x| x * safety).collect::<Vec<f64>>();
            let line = json!({
                "scene": name,
                "seed": seed,
                "max_velocity": scaled(&vmax),
                "max_acceleration": scaled(&amax),
                "slow_down": plan.trajectory.slow_down(),
                "duration": plan.trajectory.duration(),
                "dwell": plan.trajectory.dwells().iter().sum::<f64>(),
                "rest_to_rest": rest.last().map_or(0.0, |w| w.t),
                "stops": plan.trajectory.stops(),
                "sections": sections,
            });
            println!("{line}");
        }
    }
}
