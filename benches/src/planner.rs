//! Planner benchmark set-up shared by `benches/planner.rs` and the report:
//! every scene of `configs/scenes/`, every method, 20 seeds, the default
//! 5 s budget per plan. Each plan's motions are re-checked (certified
//! motion check) before it counts as a success. Beside our methods, the
//! in-ecosystem peer: openrr's `rrt` crate (dual RRT-Connect), given the
//! same collision checker.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Duration;

use planar_collision::Scene;
use planar_planner::space::{end_path_length, joint_path_length};
use planar_planner::{Method, Planner, PlannerOptions};

/// Seeds per scene and method.
pub const SEEDS: u64 = 20;

/// The budget of one plan in the benchmarks: `planar plan`'s default.
pub const TIMEOUT: Duration = Duration::from_millis(planar_planner::DEFAULT_TIMEOUT_MS);

/// A* runs on robots of at most this many joints: a 4-degree grid in more
/// dimensions only burns its budget.
pub const ASTAR_MAX_JOINTS: usize = 7;

/// The peer's extension length, radians (it checks the configurations it
/// adds, not the motions between them: short steps keep those mostly
/// free, and its path counts only when every motion is certified).
pub const PEER_EXTEND: f64 = 0.1;

/// The peer's most iterations.
pub const PEER_TRIES: usize = 100_000;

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
    /// 90th percentile of the planning time of the successes, ms.
    pub p90_ms: f64,
    /// Median joint-space length (radians and lengths as they are).
    pub joint_length: f64,
    /// Median end-point path length, length units.
    pub end_length: f64,
    /// Median duration of the timed motion, s.
    pub duration: f64,
    /// The first failure's reason.
    pub failure: Option<String>,
}

fn quantile(v: &[f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

fn median(v: Vec<f64>) -> f64 {
    quantile(&v, 0.5)
}

/// Whether every straight motion of `path` is certified free.
fn certified(scene: &Scene, path: &[Vec<f64>]) -> bool {
    path.windows(2)
        .all(|w| scene.checker().check_motion(&w[0], &w[1]).is_free())
}

/// The goal configuration the peer plans to: the scene's goal joint
/// vector, or the last configuration of our full planner's plan with seed
/// 0 (the peer has no inverse kinematics).
pub fn peer_goal(scene: &Scene) -> Option<Vec<f64>> {
    match scene.goal() {
        planar_collision::Goal::Q(q) => Some(q.clone()),
        _ => Planner::new(scene.clone(), options(Method::Full, 0))
            .plan()
            .ok()
            .and_then(|p| p.path.last().cloned()),
    }
}

/// openrr's `rrt::dual_rrt_connect` from the start to `goal`, sampling
/// uniformly within the limits (seeded) and judging configurations with
/// our collision checker, within [`TIMEOUT`]; the path when it is found
/// and every motion of it is certified.
pub fn peer_plan(scene: &Scene, goal: &[f64], seed: u64) -> Option<Vec<Vec<f64>>> {
    let checker = scene.checker();
    let robot = scene.robot();
    let rng = std::cell::RefCell::new(planar_kinematics::seeded_rng(seed));
    // It has no budget of its own: past ours every configuration counts as
    // blocked, which ends it soon.
    let started = std::time::Instant::now();
    let path = rrt::dual_rrt_connect(
        scene.start(),
        goal,
        |q: &[f64]| started.elapsed() < TIMEOUT && checker.is_free(q),
        || robot.sample(&mut *rng.borrow_mut()),
        PEER_EXTEND,
        PEER_TRIES,
    )
    .ok()?;
    certified(scene, &path).then_some(path)
}

/// The peer over the seeds (no time parameterisation: its duration is
/// left blank).
pub fn measure_peer(scene: &Scene) -> Row {
    let Some(goal) = peer_goal(scene) else {
        return Row {
            successes: 0,
            median_ms: f64::NAN,
            p90_ms: f64::NAN,
            joint_length: f64::NAN,
            end_length: f64::NAN,
            duration: f64::NAN,
            failure: Some("no goal configuration to give it".to_string()),
        };
    };
    let (mut times, mut joint, mut end) = (vec![], vec![], vec![]);
    let mut failure = None;
    for seed in 0..SEEDS {
        let started = std::time::Instant::now();
        let path = peer_plan(scene, &goal, seed);
        let elapsed = started.elapsed();
        match path {
            Some(path) if elapsed <= TIMEOUT => {
                times.push(elapsed.as_secs_f64() * 1e3);
                joint.push(joint_path_length(&path));
                end.push(end_path_length(scene.robot(), &path, 32));
            }
            Some(_) => {
                failure.get_or_insert_with(|| "over the budget".to_string());
            }
            None => {
                failure.get_or_insert_with(|| {
                    "no path, or a path whose motions are not all free".to_string()
                });
            }
        }
    }
    Row {
        successes: times.len(),
        median_ms: quantile(&times, 0.5),
        p90_ms: quantile(&times, 0.9),
        joint_length: median(joint),
        end_length: median(end),
        duration: f64::NAN,
        failure,
    }
}

/// Plans `scene` with `method` for every seed.
pub fn measure(scene: &Scene, method: Method) -> Row {
    let (mut times, mut joint, mut end, mut duration) = (vec![], vec![], vec![], vec![]);
    let mut failure = None;
    // Shared, so that building each planner (its IK solvers) is timed, not
    // a copy of the scene.
    let shared = std::sync::Arc::new(scene.clone());
    for seed in 0..SEEDS {
        let started = std::time::Instant::now();
        let result = Planner::new(std::sync::Arc::clone(&shared), options(method, seed)).plan();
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
        median_ms: quantile(&times, 0.5),
        p90_ms: quantile(&times, 0.9),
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
         {} ms per plan (`planar plan`'s default), one core. `paper` is the paper's\n\
         method alone (Section 4.2: interpolation, seeded IK, improved IK), `full`\n\
         the planner of `planar plan` (the paper's method, then RRT-Connect with\n\
         shortcuts), `astar` A* on a 4-degree joint grid (capped at 300,000\n\
         expansions; robots of at most {ASTAR_MAX_JOINTS} joints), `rrt-crate` openrr's\n\
         `rrt` 0.7 (dual RRT-Connect, extension {PEER_EXTEND} rad, at most {PEER_TRIES}\n\
         iterations and the same budget) given our collision checker and a goal configuration (the\n\
         scene's, or the last of our plan with seed 0): it checks the configurations\n\
         it adds, not the motions between them, so its path counts only when every\n\
         motion is certified. Every successful plan's motions are re-checked by the\n\
         certified motion check. Times are the median and 90th percentile over the\n\
         successes, building the planner (its IK solvers) included; lengths are the\n\
         median joint-space length (radians) and end-point path length (robot\n\
         units); duration is the timed motion's. A*/full is the ratio of median\n\
         times where both succeed. `goal-in-zone` is answered no_path before any\n\
         search. The horns and the corridor are OMPL's planar-chain problems\n\
         (`benches/scripts/ompl_scenes.py` says how they are built).\n\n\
         | scene | method | success | median ms | p90 ms | joint length | end-point length | duration s | A*/full | first failure |\n\
         |---|---|---:|---:|---:|---:|---:|---:|---:|---|",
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
            .filter(|&&m| m != Method::AStar || scene.robot().dof() <= ASTAR_MAX_JOINTS)
            .map(|&m| {
                eprintln!("bench-report: planner {name} {}", m.name());
                (m, measure(&scene, m))
            })
            .collect();
        eprintln!("bench-report: planner {name} rrt-crate");
        let peer = measure_peer(&scene);
        let full = rows.iter().find(|(m, _)| *m == Method::Full).map(|r| &r.1);
        let astar = rows.iter().find(|(m, _)| *m == Method::AStar).map(|r| &r.1);
        let ratio = match (full, astar) {
            (Some(f), Some(a)) if f.successes > 0 && a.successes > 0 => {
                format!("{:.0}x", a.median_ms / f.median_ms)
            }
            _ => "-".to_string(),
        };
        let named = rows
            .iter()
            .map(|(m, r)| (m.name(), r))
            .chain(std::iter::once(("rrt-crate", &peer)));
        for (method, row) in named {
            let failure = row
                .failure
                .as_deref()
                .map(|f| f.replace('|', "/"))
                .unwrap_or_default();
            let _ = writeln!(
                out,
                "| {name} | {method} | {}/{SEEDS} | {} | {} | {} | {} | {} | {} | {} |",
                row.successes,
                cell(row.median_ms, 1),
                cell(row.p90_ms, 1),
                cell(row.joint_length, 2),
                cell(row.end_length, 3),
                cell(row.duration, 2),
                if method == "full" { ratio.as_str() } else { "" },
                failure
            );
        }
    }
    out
}
