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

use crate::output::short;
use crate::{Failure, Outcome};
use planar_collision::SCENE_FILE_LIMIT;
use planar_kinematics::ROBOT_FILE_LIMIT;
use planar_kinematics::Target;
use planar_kinematics::toml_util::{ReadError, read_to_string_capped, size_text};

/// Arguments of `planar check`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    /// Robot file or scene file (TOML) to validate.
    file: PathBuf,
    #[command(flatten)]
    pub(crate) out: crate::OutArg,
}

impl Args {
    /// The file checked.
    pub(crate) fn file(&self) -> &Path {
        &self.file
    }
}

/// What a TOML file describes, told from its text (see the module
/// documentation).
fn is_scene(text: &str) -> bool {
    const SCENE_KEYS: [&str; 5] = ["robot", "obstacles", "start", "goal", "safety_distance"];
    let Ok(table) = text.parse::<toml::Table>() else {
        return false;
    };
    !table.contains_key("joints") && SCENE_KEYS.iter().any(|k| table.contains_key(*k))
}

/// A robot file or a scene file, loaded.
pub(crate) enum Model {
    Robot(Robot),
    Scene(Box<Scene>),
}

/// Reads a robot or scene file once, within the limit of scene files (a
/// robot file within its own), and loads it as what its keys say it is.
pub(crate) fn load_robot_or_scene(path: &Path) -> Result<Model, Failure> {
    let shown = path.display();
    let text = match read_to_string_capped(path, SCENE_FILE_LIMIT.max(ROBOT_FILE_LIMIT)) {
        Ok(text) => text,
        Err(ReadError::TooLarge { limit }) => {
            return Err(Failure::input(format!(
                "{shown}: the file is larger than {}, the limit of scene files (of robot files: {})",
                size_text(limit),
                size_text(ROBOT_FILE_LIMIT)
            )));
        }
        Err(e) => return Err(Failure::input(format!("{shown}: {e}"))),
    };
    if is_scene(&text) {
        let dir = path.parent().unwrap_or_else(|| Path::new(""));
        return Scene::from_toml_str(&text, dir)
            .map(|s| Model::Scene(Box::new(s)))
            .map_err(|e| Failure::input(format!("{shown}: {e}")));
    }
    if text.len() as u64 > ROBOT_FILE_LIMIT {
        return Err(Failure::input(format!(
            "{shown}: the file is larger than {}, the limit of robot files",
            size_text(ROBOT_FILE_LIMIT)
        )));
    }
    Robot::from_toml_str(&text)
        .map(Model::Robot)
        .map_err(|e| Failure::input(format!("{shown}: {e}")))
}

/// Loads and validates a scene file.
pub(crate) fn load_scene(path: &Path) -> Result<Scene, Failure> {
    Scene::load(path).map_err(Failure::input)
}

pub(crate) fn run(args: &Args) -> Result<Outcome, Failure> {
    match load_robot_or_scene(&args.file)? {
        Model::Robot(robot) => check_robot(&robot),
        Model::Scene(scene) => {
            refuse_overwriting_robot(args.out.out.as_deref(), &scene)?;
            check_scene(&args.file, &scene)
        }
    }
}

/// Refuses an output file that is the scene's robot file.
pub(crate) fn refuse_overwriting_robot(out: Option<&Path>, scene: &Scene) -> Result<(), Failure> {
    match scene.robot_path() {
        Some(robot) => crate::output::refuse_overwriting_inputs(out, &[robot]),
        None => Ok(()),
    }
}

fn unit_suffix(robot: &Robot) -> String {
    robot
        .length_unit()
        .map(|u| format!(" {u}"))
        .unwrap_or_default()
}

fn check_robot(robot: &Robot) -> Result<Outcome, Failure> {
    let revolute = robot.joints().iter().filter(|j| j.is_revolute()).count();
    let unit = unit_suffix(robot);
    let mut text = String::new();
    let _ = writeln!(
        text,
        "ok: robot `{}`: {} ({} revolute, {} prismatic), maximum reach {}{}{}",
        robot.name(),
        crate::count(robot.dof(), "joint"),
        revolute,
        robot.dof() - revolute,
        short(robot.max_reach()),
        unit,
        if robot.self_collision() {
            format!(
                ", self-collision on (self distance {}{unit})",
                short(robot.self_distance())
            )
        } else {
            String::new()
        }
    );
    for (i, joint) in robot.joints().iter().enumerate() {
        let (what, unit) = match joint.kind() {
            JointKind::Revolute { link } => (format!("revolute, link {}", short(link)), "deg"),
            JointKind::Prismatic { angle } => (
                format!("prismatic, angle {} deg", short(angle.to_degrees())),
                "",
            ),
        };
        let limits = if joint.is_continuous() {
            "continuous".to_string()
        } else {
            format!(
                "limits [{}, {}]{}",
                short(joint.value_to_file_units(joint.min())),
                short(joint.value_to_file_units(joint.max())),
                if unit.is_empty() {
                    String::new()
                } else {
                    format!(" {unit}")
                }
            )
        };
        let width = if joint.width() > 0.0 {
            format!(", width {}", short(joint.width()))
        } else {
            String::new()
        };
        let _ = writeln!(text, "  joint {}: {what}, {limits}{width}", i + 1);
    }
    if robot.self_collision() {
        // No obstacles: only the pairs matter here.
        if let Ok(checker) = planar_collision::CollisionChecker::new(robot.clone(), Vec::new(), 0.0)
            && let Some(p) = checker.always_colliding_pair()
        {
            let _ = writeln!(text, "  note: {}", always_text(robot, &p));
        }
    }
    Ok(Outcome::ok(text))
}

/// Why a pair of links collides at every configuration, for people.
fn always_text(robot: &Robot, p: &planar_collision::LinkPair) -> String {
    let unit = unit_suffix(robot);
    format!(
        "links {} and {} are in self-collision at every configuration: the links between them are only {}{unit} long, and they must be more than {}{unit} apart (no configuration is free)",
        p.first + 1,
        p.second + 1,
        short(p.distance),
        short(p.required)
    )
}

/// `[a, b, c]` in file units, shortest form.
pub(crate) fn q_text(robot: &Robot, q: &[f64]) -> String {
    let values: Vec<String> = robot.q_to_file_units(q).into_iter().map(short).collect();
    format!("[{}]", values.join(", "))
}

fn plural(n: usize, word: &str) -> String {
    format!("{n} {word}{}", if n == 1 { "" } else { "s" })
}

fn check_scene(path: &Path, scene: &Scene) -> Result<Outcome, Failure> {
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
            let width = if clearance.nearest_half_width > 0.0 {
                format!(
                    " plus half the link's width {}{unit}",
                    short(clearance.nearest_half_width)
                )
            } else {
                String::new()
            };
            let _ = writeln!(
                text,
                "  start clearance: {}{unit} (link {} is {}{unit} from obstacle {}; safety distance {}{unit}{width})",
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
    if robot.self_collision() {
        match clearance.nearest_pair {
            Some(p) => {
                let _ = writeln!(
                    text,
                    "  start self-clearance: {}{unit} (links {} and {} are {}{unit} apart; they must be more than {}{unit} apart)",
                    short(p.margin()),
                    p.first + 1,
                    p.second + 1,
                    short(p.distance),
                    short(p.required)
                );
            }
            None => {
                let _ = writeln!(
                    text,
                    "  start self-clearance: unbounded (no pair of non-adjacent links)"
                );
            }
        }
    }
    let goal_line = match scene.goal() {
        Goal::Target(Target::Pose { position, phi }) => format!(
            "pose x = {}, y = {}, phi = {} deg",
            short(position.x),
            short(position.y),
            short(phi.to_degrees())
        ),
        Goal::Target(Target::Position(p)) => format!(
            "position x = {}, y = {} (any orientation)",
            short(p.x),
            short(p.y)
        ),
        Goal::Q(q) => format!("q = {}", q_text(robot, q)),
    };
    let _ = writeln!(text, "  goal: {goal_line}");
    // Notes on goals that cannot be met, which the planner will report.
    let goal_point = match scene.goal() {
        Goal::Target(Target::Pose { position, .. } | Target::Position(position)) => Some(*position),
        Goal::Q(_) => None,
    };
    if let Some(point) = goal_point {
        // The planner's rule (a point on the zone's edge is left to it).
        if let Some((i, d)) = scene.zone_holding(point) {
            let _ = writeln!(
                text,
                "  note: the goal point is {} obstacle {} (distance {}{unit}): no free configuration reaches it",
                if k > 0.0 {
                    "inside the safety zone of"
                } else {
                    "inside"
                },
                i + 1,
                short(d)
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
        } else if let Goal::Target(target) = scene.goal()
            && let planar_ik_projection::Outcome::Unreachable(proof) =
                planar_ik_projection::Solver::new(robot).solve(target)
        {
            // Out of reach for another reason: the planner's explanation
            // (a pose whose wrist is out of reach, an orientation beyond
            // the limits, a point closer than the arm folds).
            let _ = writeln!(
                text,
                "  note: {}",
                planar_planner::UnreachableGoal::new(robot, *target, proof)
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
