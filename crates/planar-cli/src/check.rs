//! `planar check FILE`: validates a robot file or a scene file and
//! summarises it; for a scene, reports the start's clearance.
//!
//! The kind of file is told by its top-level keys: a robot file has
//! `joints`; a scene file has `robot`, `obstacles`, `start`, `goal` or
//! `safety_distance`. Anything else (including unreadable or malformed
//! TOML) is validated as a robot file, whose loader then names the problem.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use planar_collision::{Goal, Scene};
use planar_kinematics::{JointKind, Robot};

use crate::input::load_robot;
use crate::output::short;
use crate::{Failure, Outcome};

/// Arguments of `planar check`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    /// Robot file or scene file (TOML) to validate.
    file: PathBuf,
    #[command(flatten)]
    pub(crate) out: crate::OutArg,
}

/// What a TOML file describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum FileKind {
    Robot,
    Scene,
}

/// Tells a scene file from a robot file by its top-level keys (see the
/// module documentation).
pub(crate) fn file_kind(path: &Path) -> FileKind {
    const SCENE_KEYS: [&str; 5] = ["robot", "obstacles", "start", "goal", "safety_distance"];
    let Ok(text) = std::fs::read_to_string(path) else {
        return FileKind::Robot;
    };
    let Ok(table) = text.parse::<toml::Table>() else {
        return FileKind::Robot;
    };
    if !table.contains_key("joints") && SCENE_KEYS.iter().any(|k| table.contains_key(*k)) {
        FileKind::Scene
    } else {
        FileKind::Robot
    }
}

/// Loads and validates a scene file.
pub(crate) fn load_scene(path: &Path) -> Result<Scene, Failure> {
    Scene::load(path).map_err(Failure::input)
}

pub(crate) fn run(args: &Args) -> Result<Outcome, Failure> {
    match file_kind(&args.file) {
        FileKind::Robot => check_robot(&args.file),
        FileKind::Scene => check_scene(&args.file),
    }
}

fn unit_suffix(robot: &Robot) -> String {
    robot
        .length_unit()
        .map(|u| format!(" {u}"))
        .unwrap_or_default()
}

fn check_robot(path: &Path) -> Result<Outcome, Failure> {
    let robot = load_robot(path)?;
    let revolute = robot.joints().iter().filter(|j| j.is_revolute()).count();
    let mut text = String::new();
    let _ = writeln!(
        text,
        "ok: robot `{}`: {} joints ({} revolute, {} prismatic), maximum reach {}{}",
        robot.name(),
        robot.dof(),
        revolute,
        robot.dof() - revolute,
        short(robot.max_reach()),
        unit_suffix(&robot)
    );
    for (i, joint) in robot.joints().iter().enumerate() {
        let (what, unit) = match joint.kind() {
            JointKind::Revolute { link } => (format!("revolute, link {}", short(link)), "deg"),
            JointKind::Prismatic { angle } => (
                format!("prismatic, angle {} deg", short(angle.to_degrees())),
                "",
            ),
        };
        let _ = writeln!(
            text,
            "  joint {}: {what}, limits [{}, {}]{}",
            i + 1,
            short(joint.value_to_file_units(joint.min())),
            short(joint.value_to_file_units(joint.max())),
            if unit.is_empty() {
                String::new()
            } else {
                format!(" {unit}")
            }
        );
    }
    Ok(Outcome::ok(text))
}

/// `[a, b, c]` in file units, shortest form.
pub(crate) fn q_text(robot: &Robot, q: &[f64]) -> String {
    let values: Vec<String> = robot.q_to_file_units(q).into_iter().map(short).collect();
    format!("[{}]", values.join(", "))
}

fn plural(n: usize, word: &str) -> String {
    format!("{n} {word}{}", if n == 1 { "" } else { "s" })
}

fn check_scene(path: &Path) -> Result<Outcome, Failure> {
    let scene = load_scene(path)?;
    let robot = scene.robot();
    let checker = scene.checker();
    let unit = unit_suffix(robot);
    let k = scene.safety_distance();
    let name = path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    let mut text = String::new();
    let _ = writeln!(
        text,
        "ok: scene `{name}`: robot `{}` ({}), {} ({}), safety distance {}{unit}",
        robot.name(),
        plural(robot.dof(), "joint"),
        plural(scene.obstacles().len(), "obstacle"),
        plural(checker.edge_count(), "edge"),
        short(k),
    );
    let _ = writeln!(
        text,
        "  start: q = {} (within limits, collision-free)",
        q_text(robot, scene.start())
    );
    let clearance = scene.start_clearance();
    match clearance.nearest {
        Some(p) => {
            let _ = writeln!(
                text,
                "  start clearance: {}{unit} (link {} is {}{unit} from obstacle {}; safety distance {}{unit})",
                short(clearance.margin()),
                p.link + 1,
                short(p.distance),
                p.obstacle + 1,
                short(k)
            );
        }
        None => {
            let _ = writeln!(text, "  start clearance: unbounded (no obstacles)");
        }
    }
    let goal_line = match scene.goal() {
        Goal::Pose { position, phi } => format!(
            "pose x = {}, y = {}, phi = {} deg",
            short(position.x),
            short(position.y),
            short(phi.to_degrees())
        ),
        Goal::Position(p) => format!(
            "position x = {}, y = {} (any orientation)",
            short(p.x),
            short(p.y)
        ),
        Goal::Q(q) => format!("q = {}", q_text(robot, q)),
    };
    let _ = writeln!(text, "  goal: {goal_line}");
    // Notes on goals that cannot be met, which the planner will report.
    let goal_point = match scene.goal() {
        Goal::Pose { position, .. } | Goal::Position(position) => Some(*position),
        Goal::Q(_) => None,
    };
    if let Some(point) = goal_point {
        let zone = scene.obstacles().iter().enumerate().find(|(_, p)| {
            let d = p.distance_to_point(point);
            if k > 0.0 {
                d < k
            } else {
                d == 0.0 && !p.edges().any(|e| e.contains_point(point))
            }
        });
        if let Some((i, p)) = zone {
            let _ = writeln!(
                text,
                "  note: the goal point is {} obstacle {} (distance {}{unit}): no free configuration reaches it",
                if k > 0.0 {
                    "inside the safety zone of"
                } else {
                    "inside"
                },
                i + 1,
                short(p.distance_to_point(point))
            );
        }
        let reach = point.distance(robot.base().translation);
        if reach > robot.max_reach() {
            let _ = writeln!(
                text,
                "  note: the goal point is {}{unit} from the base, beyond the maximum reach {}{unit}",
                short(reach),
                short(robot.max_reach())
            );
        }
    }
    if let Goal::Q(q) = scene.goal() {
        if !robot.within_limits(q, 0.0) {
            let _ = writeln!(text, "  note: the goal q is outside the joint limits");
        } else if let Err(v) = checker.check(q) {
            let _ = writeln!(text, "  note: the goal q is not collision-free: {v}");
        }
    }
    Ok(Outcome::ok(text))
}
