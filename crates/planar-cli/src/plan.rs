//! `planar plan SCENE [--seed N] [--timeout-ms T] [--method M]`: an
//! obstacle-avoiding, timed motion from the scene's start to its goal, as
//! JSON (`docs/formats.md`, `planar plan`).
//!
//! Output: `{"status": "ok", "robot": NAME, "waypoints": [{"t": .., "q":
//! [..], "qd": [..]}, ..]}` with q in file units (degrees for revolute
//! joints) and qd in file units per second, or
//! `{"status": "no_path", "reason": ".."}` with exit 3. The first
//! waypoint's q is `start.q` exactly as written in the scene file (and the
//! last one's `goal.q`, for a joint-vector goal). Numbers are printed in
//! their shortest exact form, so the same seed gives byte-identical output.

use std::path::{Path, PathBuf};
use std::time::Duration;

use planar_collision::{Goal, Scene};
use planar_planner::{
    DEFAULT_SEED, DEFAULT_TIMEOUT_MS, Method, PlanError, PlanErrorKind, Planner, PlannerOptions,
};
use serde::Serialize;

use crate::check::load_scene;
use crate::{Failure, Outcome};

/// Arguments of `planar plan`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    /// Scene file (TOML): robot, obstacles, safety distance, start, goal.
    scene: PathBuf,
    /// Seed of the planner's random choices (same seed, same plan).
    #[arg(long, default_value_t = DEFAULT_SEED)]
    seed: u64,
    /// Planning budget in milliseconds; past it the answer is no_path.
    #[arg(long, value_name = "T", default_value_t = DEFAULT_TIMEOUT_MS)]
    timeout_ms: u64,
    /// Planner: `full` (the paper's method, then RRT-Connect), `paper`
    /// (the paper's method alone), `rrt`, or `astar` (grid A*).
    #[arg(long, value_name = "M", default_value = "full", value_parser = parse_method)]
    method: Method,
    #[command(flatten)]
    pub(crate) out: crate::OutArg,
}

impl Args {
    /// The scene file.
    pub(crate) fn scene(&self) -> &Path {
        &self.scene
    }
}

fn parse_method(text: &str) -> Result<Method, String> {
    Method::ALL
        .into_iter()
        .find(|m| m.name() == text)
        .ok_or_else(|| format!("unknown method `{text}` (expected full, paper, rrt or astar)"))
}

#[derive(Serialize)]
struct OkPlan<'a> {
    status: &'static str,
    robot: &'a str,
    waypoints: Vec<WaypointOut>,
}

#[derive(Serialize)]
struct WaypointOut {
    t: f64,
    q: Vec<f64>,
    /// Joint velocities, file units per second.
    qd: Vec<f64>,
}

#[derive(Serialize)]
struct NoPlan {
    status: &'static str,
    reason: String,
}

/// The `[start] q` (and `[goal] q`) arrays exactly as written, if the file
/// can be read again (it was just loaded).
fn file_vectors(path: &Path) -> (Option<Vec<f64>>, Option<Vec<f64>>) {
    let Ok(text) = planar_kinematics::toml_util::read_to_string_capped(
        path,
        planar_collision::SCENE_FILE_LIMIT,
    ) else {
        return (None, None);
    };
    let text = text.trim_start_matches('\u{feff}');
    let Ok(table) = text.parse::<toml::Table>() else {
        return (None, None);
    };
    let read = |key: &str| -> Option<Vec<f64>> {
        let array = table.get(key)?.as_table()?.get("q")?.as_array()?;
        array
            .iter()
            .map(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
            .collect()
    };
    (read("start"), read("goal"))
}

/// `file` if it converts to exactly `internal`, else `internal` converted.
fn exact_or(scene: &Scene, file: Option<&Vec<f64>>, internal: &[f64]) -> Vec<f64> {
    let robot = scene.robot();
    match file {
        Some(f) if robot.q_from_file_units(f).is_ok_and(|q| q == internal) => f.clone(),
        _ => robot.q_to_file_units(internal),
    }
}

pub(crate) fn run(args: &Args) -> Result<Outcome, Failure> {
    let scene = load_scene(&args.scene)?;
    crate::check::refuse_overwriting_robot(args.out.out.as_deref(), &scene)?;
    let options = PlannerOptions {
        seed: args.seed,
        timeout: Duration::from_millis(args.timeout_ms),
        method: args.method,
        ..PlannerOptions::default()
    };
    let planner = Planner::new(scene.clone(), options);
    let text = match planner.plan() {
        Ok(plan) => {
            let robot = scene.robot();
            let (start_file, goal_file) = file_vectors(&args.scene);
            let last = plan.waypoints.len().saturating_sub(1);
            let waypoints = plan
                .waypoints
                .iter()
                .enumerate()
                .map(|(i, w)| {
                    let q = if w.q.as_slice() == scene.start() {
                        exact_or(&scene, start_file.as_ref(), &w.q)
                    } else if let (true, Goal::Q(g)) = (i == last, scene.goal()) {
                        goal_as_written(&scene, goal_file.as_ref(), g, &w.q)
                    } else {
                        robot.q_to_file_units(&w.q)
                    };
                    WaypointOut {
                        t: w.t,
                        q: q.into_iter().map(no_negative_zero).collect(),
                        qd: robot
                            .q_to_file_units(&w.qd)
                            .into_iter()
                            .map(no_negative_zero)
                            .collect(),
                    }
                })
                .collect();
            let out = OkPlan {
                status: "ok",
                robot: robot.name(),
                waypoints,
            };
            let json = serde_json::to_string(&out)
                .map_err(|e| Failure::io(format!("cannot format the plan: {e}")))?;
            return Ok(Outcome::ok(json + "\n"));
        }
        // Not "no path": the caller's options or task are invalid (exit 2),
        // or the planner refused its own motion (a bug, exit 1).
        Err(e) if e.kind() == PlanErrorKind::InvalidInput => return Err(Failure::input(e)),
        Err(e) if e.kind() == PlanErrorKind::Internal => return Err(Failure::internal(e)),
        Err(PlanError::GoalInCollision(planar_collision::Violation::SelfCollision(pair))) => {
            // A goal configuration in self-collision is invalid input, as a
            // start in self-collision is (issue 20).
            return Err(Failure::input(format!(
                "{}: key `goal.q`: links {} and {} are in self-collision (distance {}, they must be more than {} apart)",
                args.scene.display(),
                pair.first + 1,
                pair.second + 1,
                pair.distance,
                pair.required
            )));
        }
        Err(reason) => serde_json::to_string(&NoPlan {
            status: "no_path",
            reason: with_hint(&reason),
        })
        .map_err(|e| Failure::io(format!("cannot format the answer: {e}")))?,
    };
    Ok(Outcome {
        text: Some(text + "\n"),
        code: 3,
    })
}

/// The last waypoint of a joint-vector goal: `goal.q` as written where the
/// plan ends at it exactly; where it ends at the goal plus whole turns of
/// continuous joints (the goal is met modulo 360 there, docs/formats.md),
/// those joints as written plus the turns in degrees.
fn goal_as_written(scene: &Scene, file: Option<&Vec<f64>>, goal: &[f64], end: &[f64]) -> Vec<f64> {
    if end == goal {
        return exact_or(scene, file, goal);
    }
    let written = exact_or(scene, file, goal);
    let converted = scene.robot().q_to_file_units(end);
    scene
        .robot()
        .joints()
        .iter()
        .enumerate()
        .map(|(i, joint)| {
            let turns = ((end[i] - goal[i]) / std::f64::consts::TAU).round();
            if end[i] == goal[i] {
                written[i]
            } else if joint.is_continuous()
                && (end[i] - goal[i] - turns * std::f64::consts::TAU).abs()
                    <= 1e-12 * (1.0 + end[i].abs().max(goal[i].abs()))
            {
                written[i] + 360.0 * turns
            } else {
                converted[i]
            }
        })
        .collect()
}

fn no_negative_zero(v: f64) -> f64 {
    if v == 0.0 { 0.0 } else { v }
}

/// The reason of a `no_path` answer: the library's message, with what the
/// command line offers to try next where the search, not the scene, gave
/// out (the library knows nothing of flags).
pub(crate) fn with_hint(reason: &PlanError) -> String {
    match reason {
        PlanError::Timeout { .. } => {
            format!("{reason}; try a larger --timeout-ms or another --seed")
        }
        PlanError::SearchExhausted { .. } => format!("{reason}; try another --seed"),
        _ => reason.to_string(),
    }
}
