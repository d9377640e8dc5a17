//! Loading scenes from the TOML scene file of `docs/formats.md`:
//! [`Scene::load`], [`Scene::from_toml_str`] and [`check_scene`]. The
//! module builds on `scene` (a scene from its parts); `scene` does not use
//! it.
//!
//! As for robot files, the text is parsed into a TOML table and walked by
//! hand, so that every problem names its key, obstacle and vertex. Integers
//! are accepted wherever a number is expected. Angles in the file are
//! degrees and are converted here (`start.q`, `goal.q`, `goal.pose`; the
//! orientation of `goal.pose` is first reduced modulo 360, exactly).
//! Lengths and coordinates are at most
//! [`MAX_LENGTH`](planar_kinematics::MAX_LENGTH) in absolute value.

use std::path::Path;

use planar_geometry::{DVec2, Polygon, PolygonError};
use planar_kinematics::toml_util::clip;
use planar_kinematics::toml_util::{ReadError, as_number, read_to_string_capped, type_name};
use planar_kinematics::{LoadError, MAX_LENGTH, Robot};
use toml::{Table, Value};

use crate::error::{ObstacleError, SceneError, SceneLoadError};
use crate::report::Clearance;
use crate::scene::{Goal, Scene, Units};
use planar_kinematics::Target;

const SCENE_KEYS: &str = "robot, safety_distance, obstacles, start, goal";

fn parse_table(text: &str) -> Result<Table, SceneError> {
    planar_kinematics::toml_util::parse_table(text).map_err(|e| SceneError::Syntax {
        line: e.line,
        column: e.column,
        message: e.message,
    })
}

fn numbers(
    value: &Value,
    key: &'static str,
    expected: &'static str,
) -> Result<Vec<f64>, SceneError> {
    let Value::Array(items) = value else {
        return Err(SceneError::WrongType {
            key,
            expected,
            found: type_name(value).to_string(),
        });
    };
    items
        .iter()
        .enumerate()
        .map(|(i, item)| {
            let v = as_number(item).ok_or_else(|| SceneError::WrongType {
                key,
                expected,
                found: format!("{} as value {}", type_name(item), i + 1),
            })?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(SceneError::NotFinite {
                    key,
                    index: Some(i + 1),
                    value: v,
                })
            }
        })
        .collect()
}

/// A table under `key` that may hold only `allowed`.
fn sub_table<'a>(
    value: &'a Value,
    key: &'static str,
    label: &'static str,
    allowed: &'static [&'static str],
    expected: &'static str,
) -> Result<&'a Table, SceneError> {
    let Value::Table(table) = value else {
        return Err(SceneError::WrongType {
            key,
            expected: "a table",
            found: type_name(value).to_string(),
        });
    };
    if let Some(bad) = table.keys().find(|k| !allowed.contains(&k.as_str())) {
        return Err(SceneError::UnknownKey {
            key: bad.clone(),
            table: label,
            expected,
        });
    }
    Ok(table)
}

/// Coordinates (x, y of `key`) within [`MAX_LENGTH`].
fn within_bounds(key: &'static str, values: &[f64]) -> Result<(), SceneError> {
    match values.iter().position(|v| v.abs() > MAX_LENGTH) {
        None => Ok(()),
        Some(i) => Err(SceneError::TooLarge {
            key,
            index: Some(i + 1),
            value: values[i],
            limit: MAX_LENGTH,
        }),
    }
}

fn joint_vector(robot: &Robot, values: &[f64], key: &'static str) -> Result<Vec<f64>, SceneError> {
    robot
        .q_from_file_units(values)
        .map_err(|length| SceneError::QLength {
            key,
            robot: clip(robot.name()),
            length,
        })
}

pub(crate) fn scene_from_str(text: &str, dir: &Path) -> Result<Scene, SceneError> {
    let table = parse_table(text)?;
    if let Some(bad) = table
        .keys()
        .find(|k| !SCENE_KEYS.split(", ").any(|known| known == k.as_str()))
    {
        return Err(SceneError::UnknownKey {
            key: bad.clone(),
            table: "the scene",
            expected: SCENE_KEYS,
        });
    }

    // robot
    let robot_file = match table.get("robot") {
        None => return Err(SceneError::MissingKey { key: "robot" }),
        Some(Value::String(s)) => s.clone(),
        Some(other) => {
            return Err(SceneError::WrongType {
                key: "robot",
                expected: "a string (a path relative to the scene file)",
                found: type_name(other).to_string(),
            });
        }
    };
    let robot_path = dir.join(&robot_file);
    let robot = Robot::load(&robot_path).map_err(|e| match e {
        LoadError::Invalid { source, .. } => SceneError::RobotInvalid {
            path: robot_path.clone(),
            source,
        },
        LoadError::Io { source, .. } => SceneError::RobotUnreadable {
            path: robot_path.clone(),
            message: source.to_string(),
        },
        LoadError::TooLarge { limit, .. } => SceneError::RobotTooLarge {
            path: robot_path.clone(),
            limit,
        },
        other => SceneError::RobotUnreadable {
            path: robot_path.clone(),
            message: other.to_string(),
        },
    })?;

    // safety_distance
    let safety_distance = match table.get("safety_distance") {
        None => 0.0,
        Some(value) => {
            let k = as_number(value).ok_or_else(|| SceneError::WrongType {
                key: "safety_distance",
                expected: "a number",
                found: type_name(value).to_string(),
            })?;
            if !k.is_finite() {
                return Err(SceneError::NotFinite {
                    key: "safety_distance",
                    index: None,
                    value: k,
                });
            }
            if k < 0.0 {
                return Err(SceneError::NegativeSafetyDistance { value: k });
            }
            if k > MAX_LENGTH {
                return Err(SceneError::TooLarge {
                    key: "safety_distance",
                    index: None,
                    value: k,
                    limit: MAX_LENGTH,
                });
            }
            k
        }
    };

    // obstacles
    let obstacles = match table.get("obstacles") {
        None => Vec::new(),
        Some(Value::Array(items)) => items
            .iter()
            .enumerate()
            .map(|(i, item)| {
                parse_obstacle(item).map_err(|error| SceneError::Obstacle {
                    obstacle: i + 1,
                    error,
                })
            })
            .collect::<Result<Vec<_>, _>>()?,
        Some(other) => {
            return Err(SceneError::WrongType {
                key: "obstacles",
                expected: "an array of tables ([[obstacles]])",
                found: type_name(other).to_string(),
            });
        }
    };

    // start
    let start_table = match table.get("start") {
        None => return Err(SceneError::MissingKey { key: "start" }),
        Some(value) => sub_table(value, "start", "[start]", &["q"], "q")?,
    };
    let start = match start_table.get("q") {
        None => return Err(SceneError::MissingKey { key: "start.q" }),
        Some(value) => {
            let values = numbers(value, "start.q", "an array of joint values")?;
            joint_vector(&robot, &values, "start.q")?
        }
    };

    // goal
    let goal_table = match table.get("goal") {
        None => return Err(SceneError::MissingKey { key: "goal" }),
        Some(value) => sub_table(
            value,
            "goal",
            "[goal]",
            &["pose", "position", "q"],
            "exactly one of pose, position, q",
        )?,
    };
    let found: Vec<&'static str> = ["pose", "position", "q"]
        .into_iter()
        .filter(|k| goal_table.contains_key(*k))
        .collect();
    let goal = match (found.as_slice(), goal_table) {
        (["pose"], t) => {
            let v = numbers(&t["pose"], "goal.pose", "an array [x, y, phi_deg]")?;
            let [x, y, phi] = v[..] else {
                return Err(SceneError::WrongLength {
                    key: "goal.pose",
                    expected: 3,
                    found: v.len(),
                    what: "x, y, phi_deg".to_string(),
                });
            };
            within_bounds("goal.pose", &[x, y])?;
            // Reduced modulo 360 exactly, in degrees, before the conversion:
            // a huge angle (1e16) keeps its true residue.
            Goal::Target(Target::Pose {
                position: DVec2::new(x, y),
                phi: (phi % 360.0).to_radians(),
            })
        }
        (["position"], t) => {
            let v = numbers(&t["position"], "goal.position", "an array [x, y]")?;
            let [x, y] = v[..] else {
                return Err(SceneError::WrongLength {
                    key: "goal.position",
                    expected: 2,
                    found: v.len(),
                    what: "x, y".to_string(),
                });
            };
            within_bounds("goal.position", &[x, y])?;
            Goal::Target(Target::Position(DVec2::new(x, y)))
        }
        (["q"], t) => {
            let values = numbers(&t["q"], "goal.q", "an array of joint values")?;
            Goal::Q(joint_vector(&robot, &values, "goal.q")?)
        }
        _ => return Err(SceneError::GoalForms { found }),
    };

    // Errors in the file's units (degrees), as the file gave the values.
    let scene = Scene::build(robot, obstacles, safety_distance, start, goal, Units::File)?;
    Ok(scene.with_robot_path(robot_path))
}

fn parse_obstacle(item: &Value) -> Result<Polygon, ObstacleError> {
    let Value::Table(table) = item else {
        return Err(ObstacleError::NotATable {
            found: type_name(item),
        });
    };
    if let Some(bad) = table.keys().find(|k| k.as_str() != "polygon") {
        return Err(ObstacleError::UnknownField { field: bad.clone() });
    }
    let Some(value) = table.get("polygon") else {
        return Err(ObstacleError::MissingPolygon);
    };
    let Value::Array(points) = value else {
        return Err(ObstacleError::NotAnArray {
            found: type_name(value),
        });
    };
    let vertices = points
        .iter()
        .enumerate()
        .map(|(i, point)| {
            let bad = |found: String| ObstacleError::BadVertex {
                vertex: i + 1,
                found,
            };
            let Value::Array(xy) = point else {
                return Err(bad(type_name(point).to_string()));
            };
            match xy.as_slice() {
                [x, y] => match (as_number(x), as_number(y)) {
                    (Some(x), Some(y)) => Ok(DVec2::new(x, y)),
                    _ => Err(bad(format!("{} and {}", type_name(x), type_name(y)))),
                },
                other => Err(bad(format!("{} values", other.len()))),
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    if let Some((vertex, value)) = crate::checker::too_far(&vertices) {
        return Err(ObstacleError::CoordinateTooLarge {
            vertex,
            value,
            limit: MAX_LENGTH,
        });
    }
    let count = vertices.len();
    Polygon::new(vertices).map_err(|e| polygon_error(e, count))
}

/// The geometry crate's polygon error, renumbered from 1.
fn polygon_error(e: PolygonError, vertices: usize) -> ObstacleError {
    match e {
        PolygonError::TooFewVertices { count } => ObstacleError::TooFewVertices { count },
        PolygonError::NonFinite { index } => ObstacleError::NonFinite { vertex: index + 1 },
        PolygonError::RepeatedVertex { index, first } => ObstacleError::RepeatedVertex {
            vertex: index + 1,
            first: first + 1,
        },
        PolygonError::SelfIntersecting { edge_a, edge_b } => ObstacleError::SelfIntersecting {
            edge_a: edge_a + 1,
            edge_b: edge_b + 1,
            vertices,
        },
        PolygonError::ZeroArea => ObstacleError::ZeroArea,
        // Any kind the geometry crate adds later.
        other => ObstacleError::Polygon {
            message: other.to_string(),
        },
    }
}

impl Scene {
    /// Reads, parses and validates a scene file of at most
    /// [`SCENE_FILE_LIMIT`](crate::SCENE_FILE_LIMIT) bytes; the robot path
    /// in it is relative to the scene file's folder.
    ///
    /// # Errors
    /// [`SceneLoadError`] naming the file, and inside it the key, obstacle,
    /// vertex, joint or link at fault.
    pub fn load(path: impl AsRef<Path>) -> Result<Scene, SceneLoadError> {
        let path = path.as_ref();
        let text = read_to_string_capped(path, crate::SCENE_FILE_LIMIT).map_err(|e| match e {
            ReadError::TooLarge { limit } => SceneLoadError::TooLarge {
                path: path.to_path_buf(),
                limit,
            },
            ReadError::Io(source) => SceneLoadError::Io {
                path: path.to_path_buf(),
                source,
            },
            other => SceneLoadError::Io {
                path: path.to_path_buf(),
                source: std::io::Error::other(other.to_string()),
            },
        })?;
        let dir = path.parent().unwrap_or_else(|| Path::new(""));
        Scene::from_toml_str(&text, dir).map_err(|source| SceneLoadError::Invalid {
            path: path.to_path_buf(),
            source,
        })
    }

    /// Parses and validates a scene from the text of a scene file, resolving
    /// its robot path against `dir`.
    ///
    /// # Errors
    /// [`SceneError`] naming the key, obstacle, vertex, joint or link at
    /// fault.
    pub fn from_toml_str(text: &str, dir: &Path) -> Result<Scene, SceneError> {
        scene_from_str(text, dir)
    }
}

/// Loads and validates a scene file and measures its start: the scene and
/// the start's [`Clearance`] (the nearest link-obstacle pair).
///
/// # Errors
/// [`SceneLoadError`] naming the file and the field at fault.
///
/// # Example
/// ```
/// // A scene file beside its robot file, in a directory of its own.
/// let dir = std::env::temp_dir().join(format!("planar-doc-{}", std::process::id()));
/// std::fs::create_dir_all(&dir)?;
/// std::fs::write(dir.join("robot.toml"), planar_kinematics::PAPER_5DOF_TOML)?;
/// std::fs::write(
///     dir.join("scene.toml"),
///     r#"
///     robot = "robot.toml"
///     safety_distance = 2.0
///     [[obstacles]]
///     polygon = [[60.0, 20.0], [80.0, 20.0], [80.0, 40.0], [60.0, 40.0]]
///     [start]
///     q = [0.0, 0.0, 0.0, 0.0, 0.0]
///     [goal]
///     position = [81.2, 88.6]
///     "#,
/// )?;
/// let (scene, clearance) = planar_collision::check_scene(dir.join("scene.toml"))?;
/// assert_eq!(scene.robot().name(), "paper-5dof");
/// assert_eq!(clearance.margin(), 18.0);
/// # std::fs::remove_dir_all(&dir)?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn check_scene(path: impl AsRef<Path>) -> Result<(Scene, Clearance), SceneLoadError> {
    let scene = Scene::load(path)?;
    let clearance = scene.start_clearance();
    Ok((scene, clearance))
}
