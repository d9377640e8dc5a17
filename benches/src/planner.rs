//! Planner benchmark set-up shared by `benches/planner.rs` and the report:
//! every scene of `configs/scenes/`, every method, 20 seeds, a 2 s budget
//! per plan. Each plan's motions are re-checked (certified motion check)
//! before it counts as a success.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Duration;

use planar_collision::Scene;
use planar_planner::space::{end_path_length, joint_path_length};
use planar_planner::{Method, Planner, PlannerOptions};

/// Seeds per scene and method.
pub const SEEDS: u64 = 20;

/// The budget of one plan in the benchmarks.
pub const TIMEOUT: Duration = Duration::from_millis(2000);

/// The methods compared: the paper's alone, the full planner, A*.
pub const METHODS: [Method; 3] = [Method::Paper, Method::Full, Method::AStar];

/// Every scene file in `configs/scenes/`, sorted.
pub fn scene_paths() -> Vec<PathBuf> {
    crate::config_files("scenes")
}

/// Loads a scene of `configs/scenes/`.
///
/// # Panics
/// If it is invalid: the benchmarks run on the project's own configs.
pub fn scene(path: &std::path::Path) -> Scene {
    match Scene::load(path) {
        Ok(s) => s,
        Err(e) => panic!("benchmark scene: {e}"),
    }
}

/// Options of one benchmark plan.
pub fn options(method: Method, seed: u64) -> PlannerOptions {
    PlannerOptions {
        method,
        seed,
        timeout: TIMEOUT,
        ..PlannerOptions::default()
    }
}

/// One scene x method over the seeds.
#[derive(Debug, Clone)]
pub struct Row {
    /// Successes out of [`SEEDS`].
    pub successes: usize,
    /// Median planning time of the successes, ms.
    pub median_ms: f64,
    /// Median joint-space length (radians and lengths as they are).
    pub joint_length: f64,
    /// Median end-point path length, length units.
    pub end_length: f64,
    /// Median duration of the timed motion, s.
    pub duration: f64,
    /// The first failure's reason.
    pub failure: Option<String>,
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Plans `scene` with `method` for every seed.
pub fn measure(scene: &Scene, method: Method) -> Row {
    let (mut times, mut joint, mut end, mut duration) = (vec![], vec![], vec![], vec![]);
    let mut failure = None;
    for seed in 0..SEEDS {
        let started = std::time::Instant::now();
        let result = Planner::new(scene, options(method, seed)).plan();
        let elapsed = started.elapsed();
        match result {
            Ok(plan) => {
                for w in plan.path.windows(2) {
                    assert!(
                        scene.checker().check_motion(&w[0], &w[1]).is_free(),
                        "a planned motion is blocked"
                    );
                }
                times.push(elapsed.as_secs_f64() * 1e3);
                joint.push(joint_path_length(&plan.path));
                end.push(end_path_length(scene.robot(), &plan.path, 32));
                duration.push(plan.waypoints.last().map_or(0.0, |w| w.t));
            }
            Err(e) => {
                failure.get_or_insert_with(|| e.to_string());
            }
        }
    }
    Row {
        successes: times.len(),
        median_ms: median(times),
        joint_length: median(joint),
        end_length: median(end),
        duration: median(duration),
        failure,
    }
}

fn cell(v: f64, digits: usize) -> String {
    if v.is_finite() {
        format!("{v:.digits$}")
    } else {
        "-".to_string()
    }
}

/// The planner section of `docs/benchmarks.md`.
pub fn report() -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "\n## Planner\n\n\
         Every scene of `configs/scenes/`, {SEEDS} seeds (0..{SEEDS}), a budget of\n\
         {} ms per plan, one core. `paper` is the paper's method alone (Section 4.2:\n\
         interpolation, seeded IK, improved IK), `full` the planner of `planar plan`\n\
         (the paper's method, then RRT-Connect with shortcuts), `astar` A* on a\n\
         4-degree joint grid (capped at 300,000 expansions). Every successful plan's\n\
         motions are re-checked by the certified motion check. Times are the median\n\
         over the successes, building the planner (its IK solvers) included;\n\
         lengths are the median joint-space length (radians) and end-point path\n\
         length (cm); duration is the timed motion's. A*/full is\n\
         the ratio of median times where both succeed. `goal-in-zone` is answered\n\
         no_path before any search.\n\n\
         | scene | method | success | median ms | joint length | end-point length | duration s | A*/full | first failure |\n\
         |---|---|---:|---:|---:|---:|---:|---:|---|",
        TIMEOUT.as_millis()
    );
    for path in scene_paths() {
        let scene = scene(&path);
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let rows: Vec<(Method, Row)> = METHODS
            .iter()
            .map(|&m| {
                eprintln!("bench-report: planner {name} {}", m.name());
                (m, measure(&scene, m))
            })
            .collect();
        let full = rows.iter().find(|(m, _)| *m == Method::Full).map(|r| &r.1);
        let astar = rows.iter().find(|(m, _)| *m == Method::AStar).map(|r| &r.1);
        let ratio = match (full, astar) {
            (Some(f), Some(a)) if f.successes > 0 && a.successes > 0 => {
                format!("{:.0}x", a.median_ms / f.median_ms)
            }
            _ => "-".to_string(),
        };
        for (method, row) in &rows {
            let failure = row
                .failure
                .as_deref()
                .map(|f| f.replace('|', "/"))
                .unwrap_or_default();
            let _ = writeln!(
                out,
                "| {name} | {} | {}/{SEEDS} | {} | {} | {} | {} | {} | {} |",
                method.name(),
                row.successes,
                cell(row.median_ms, 1),
                cell(row.joint_length, 2),
                cell(row.end_length, 1),
                cell(row.duration, 2),
                if *method == Method::Full {
                    ratio.as_str()
                } else {
                    ""
                },
                failure
            );
        }
    }
    out
}
