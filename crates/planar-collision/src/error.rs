//! Typed errors for building and loading scenes.
//!
//! Every error names what is at fault: the key (`safety_distance`,
//! `start.q`, ...), the obstacle, vertex, edge, joint and link, each numbered
//! from 1 as a user counts them in the file (obstacle 1 is the first
//! `[[obstacles]]` table; link j joins joint j's centre to joint j + 1's, the
//! last one ending at the end point), and the offending value in the units of
//! the file (degrees for revolute angles).

use std::path::PathBuf;

use planar_kinematics::toml_util::{clip, number_text, size_text};
use planar_kinematics::{QLengthError, RobotError};

/// Formats a number for a message: rounded to 1e-9, shortest form, no `-0`.
pub(crate) fn num(value: f64) -> String {
    if !value.is_finite() {
        return format!("{value}");
    }
    let rounded = (value * 1e9).round() / 1e9;
    if rounded == 0.0 {
        "0".to_string()
    } else {
        format!("{rounded}")
    }
}

/// A problem with one obstacle; wrapped in [`SceneError::Obstacle`], which
/// adds the obstacle's number. Vertices and edges are numbered from 1; edge
/// i joins vertex i to vertex i + 1, and the last edge joins the last vertex
/// back to vertex 1.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ObstacleError {
    /// The `[[obstacles]]` entry is not a table.
    #[error("must be a table with a `polygon`, found {found}")]
    NotATable {
        /// The TOML type found.
        found: &'static str,
    },
    /// `polygon` is absent.
    #[error("missing field `polygon`")]
    MissingPolygon,
    /// A field that obstacles do not have.
    #[error("unknown field `{}` (an obstacle has: polygon)", clip(.field))]
    UnknownField {
        /// The field as written.
        field: String,
    },
    /// `polygon` is not an array of `[x, y]` pairs.
    #[error("field `polygon` must be an array of [x, y] points, found {found}")]
    NotAnArray {
        /// The TOML type found.
        found: &'static str,
    },
    /// One vertex is not two numbers.
    #[error("field `polygon`: vertex {vertex} must be [x, y] of two numbers, found {found}")]
    BadVertex {
        /// Vertex number, from 1.
        vertex: usize,
        /// What was found instead.
        found: String,
    },
    /// A vertex coordinate beyond
    /// [`MAX_LENGTH`](planar_kinematics::MAX_LENGTH) in absolute value.
    #[error(
        "field `polygon`: vertex {vertex} has the coordinate {}, beyond ±{}, the largest a scene file may give",
        number_text(*.value),
        number_text(*.limit)
    )]
    CoordinateTooLarge {
        /// Vertex number, from 1.
        vertex: usize,
        /// The coordinate.
        value: f64,
        /// The limit.
        limit: f64,
    },
    /// Fewer than three vertices.
    #[error("field `polygon` has {count} vertices; a polygon needs at least 3")]
    TooFewVertices {
        /// The number of vertices given.
        count: usize,
    },
    /// A vertex has a NaN or infinite coordinate.
    #[error("field `polygon`: vertex {vertex} has a non-finite coordinate")]
    NonFinite {
        /// Vertex number, from 1.
        vertex: usize,
    },
    /// Two vertices are equal (a closed list, last = first, included).
    #[error(
        "field `polygon`: vertex {vertex} repeats vertex {first} (vertices must be distinct; do not repeat the first vertex at the end)"
    )]
    RepeatedVertex {
        /// The later vertex's number, from 1.
        vertex: usize,
        /// The earlier vertex it repeats, from 1.
        first: usize,
    },
    /// All vertices lie on one line.
    #[error("field `polygon`: all vertices are collinear, so the polygon has zero area")]
    ZeroArea,
    /// Two edges cross or touch (other than consecutive edges at their
    /// shared vertex), or consecutive edges fold back onto each other.
    #[error(
        "field `polygon` is self-intersecting: edge {edge_a} (vertex {edge_a} to {}) and edge {edge_b} (vertex {edge_b} to {}) meet",
        edge_end(*.edge_a, *.vertices),
        edge_end(*.edge_b, *.vertices)
    )]
    SelfIntersecting {
        /// The lower-numbered edge, from 1.
        edge_a: usize,
        /// The higher-numbered edge, from 1.
        edge_b: usize,
        /// The number of vertices (to name each edge's end vertex).
        vertices: usize,
    },
    /// Another problem the geometry crate found with the polygon.
    #[error("field `polygon`: {message}")]
    Polygon {
        /// The geometry crate's message.
        message: String,
    },
}

/// The vertex number an edge ends at (edge i runs from vertex i to i + 1,
/// the last back to vertex 1).
fn edge_end(edge: usize, vertices: usize) -> usize {
    if edge >= vertices { 1 } else { edge + 1 }
}

/// Why a scene description is invalid.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SceneError {
    /// The text is not valid TOML.
    #[error("TOML syntax error at line {line}, column {column}: {message}")]
    Syntax {
        /// 1-based line of the error.
        line: usize,
        /// 1-based column of the error.
        column: usize,
        /// The parser's message (one line).
        message: String,
    },
    /// A required key is absent.
    #[error("missing required key `{key}`")]
    MissingKey {
        /// The key, e.g. `robot` or `start.q`.
        key: &'static str,
    },
    /// A key that scene files do not have (a typo, say).
    #[error("unknown key `{}` in {table} (expected: {expected})", clip(.key))]
    UnknownKey {
        /// The key as written.
        key: String,
        /// Where: `the scene`, `[start]` or `[goal]`.
        table: &'static str,
        /// The keys accepted there.
        expected: &'static str,
    },
    /// A key has the wrong TOML type.
    #[error("key `{key}` must be {expected}, found {found}")]
    WrongType {
        /// The key, e.g. `safety_distance` or `goal.pose`.
        key: &'static str,
        /// What was expected.
        expected: &'static str,
        /// What was found.
        found: String,
    },
    /// A number is NaN or infinite.
    #[error("key `{key}`{}: {} is not a finite number", position(*.index), num(*.value))]
    NotFinite {
        /// The key.
        key: &'static str,
        /// For an array, the value's position, from 1.
        index: Option<usize>,
        /// The value.
        value: f64,
    },
    /// A length or coordinate beyond
    /// [`MAX_LENGTH`](planar_kinematics::MAX_LENGTH) in absolute value.
    #[error(
        "key `{key}`{}: {} is beyond ±{}, the largest length a scene file may give",
        position(*.index),
        number_text(*.value),
        number_text(*.limit)
    )]
    TooLarge {
        /// The key, e.g. `safety_distance` or `goal.position`.
        key: &'static str,
        /// For an array, the value's position, from 1.
        index: Option<usize>,
        /// The value.
        value: f64,
        /// The limit.
        limit: f64,
    },
    /// `safety_distance` is below zero.
    #[error("key `safety_distance` = {} is negative (it must be >= 0)", num(*.value))]
    NegativeSafetyDistance {
        /// The value.
        value: f64,
    },
    /// A joint vector (`start.q`, `goal.q`, or the start and goal given to
    /// [`Scene::new`](crate::Scene::new)) without one value per joint: the
    /// joint-vector length error every crate shares ([`QLengthError`]),
    /// with the key and the robot.
    #[error(
        "key `{key}` has {} values, expected {} (one per joint of robot `{robot}`)",
        .length.found,
        .length.expected
    )]
    QLength {
        /// The key, `start.q` or `goal.q`.
        key: &'static str,
        /// The robot's name (clipped for the message).
        robot: String,
        /// The robot's joints and the values given.
        #[source]
        length: QLengthError,
    },
    /// An array that is not a joint vector (`goal.pose`, `goal.position`)
    /// has the wrong number of values; joint vectors give
    /// [`SceneError::QLength`].
    #[error("key `{key}` has {found} values, expected {expected} ({what})")]
    WrongLength {
        /// The key, e.g. `goal.pose`.
        key: &'static str,
        /// The number expected.
        expected: usize,
        /// The number given.
        found: usize,
        /// Why that many, e.g. `one per joint of robot `paper-5dof``.
        what: String,
    },
    /// `[goal]` gives none, or more than one, of `pose`, `position`, `q`.
    #[error(
        "`[goal]` must give exactly one of `pose`, `position`, `q`; it gives {}",
        forms(.found)
    )]
    GoalForms {
        /// The forms given, in file order of the keys `pose`, `position`,
        /// `q`.
        found: Vec<&'static str>,
    },
    /// The robot file could not be read.
    #[error("key `robot`: {}: cannot read file: {message}", .path.display())]
    RobotUnreadable {
        /// The robot file, resolved against the scene file's folder.
        path: PathBuf,
        /// The I/O error.
        message: String,
    },
    /// The robot file is larger than
    /// [`ROBOT_FILE_LIMIT`](planar_kinematics::ROBOT_FILE_LIMIT) (or never
    /// ends).
    #[error(
        "key `robot`: {}: the file is larger than {}, the limit of robot files",
        .path.display(),
        size_text(*.limit)
    )]
    RobotTooLarge {
        /// The robot file, resolved against the scene file's folder.
        path: PathBuf,
        /// The limit, bytes.
        limit: u64,
    },
    /// The robot file is invalid.
    #[error("key `robot`: {}: {source}", .path.display())]
    RobotInvalid {
        /// The robot file, resolved against the scene file's folder.
        path: PathBuf,
        /// What is wrong with it.
        source: RobotError,
    },
    /// A problem with one obstacle.
    #[error("obstacle {obstacle}: {error}")]
    Obstacle {
        /// Obstacle number, from 1, in file order.
        obstacle: usize,
        /// What is wrong with it.
        error: ObstacleError,
    },
    /// A joint of `start.q` is outside its limits.
    #[error(
        "key `start.q`: q{joint} = {} is outside the limits [{}, {}]{unit} of joint {joint}",
        num(*.value),
        num(*.min),
        num(*.max)
    )]
    StartOutsideLimits {
        /// Joint number, from 1.
        joint: usize,
        /// The value, in the caller's units: file units (degrees) for a
        /// scene file, internal units (radians) for [`Scene::new`].
        ///
        /// [`Scene::new`]: crate::Scene::new
        value: f64,
        /// Lower limit, the same units.
        min: f64,
        /// Upper limit, the same units.
        max: f64,
        /// ` deg` or ` rad` for a revolute joint (file or internal units),
        /// empty for a prismatic one.
        unit: &'static str,
    },
    /// The robot's base lies in an obstacle's safety zone, so no
    /// configuration is free.
    #[error(
        "the robot's base at ({}, {}) is {} obstacle {obstacle} (distance {}, safety distance {})",
        num(.base[0]),
        num(.base[1]),
        if *.safety_distance > 0.0 { "inside the safety zone of" } else { "inside" },
        num(*.distance),
        num(*.safety_distance)
    )]
    BaseInZone {
        /// Obstacle number, from 1.
        obstacle: usize,
        /// The base position.
        base: [f64; 2],
        /// Distance from the base to the obstacle (0 inside it).
        distance: f64,
        /// The scene's safety distance k.
        safety_distance: f64,
    },
    /// The start configuration is not collision-free.
    #[error(
        "key `start.q`: link {link} {} obstacle {obstacle} (distance {}, safety distance {}{}, clearance {})",
        if *.safety_distance + *.half_width > 0.0 { "is inside the safety zone of" } else { "enters" },
        num(*.distance),
        num(*.safety_distance),
        if *.half_width > 0.0 { format!(" plus half the link's width {}", num(*.half_width)) } else { String::new() },
        num(*.distance - *.safety_distance - *.half_width)
    )]
    StartInCollision {
        /// Link number, from 1 (link j joins joint j's centre to the next).
        link: usize,
        /// Obstacle number, from 1.
        obstacle: usize,
        /// Distance from the link to the obstacle (0 when they touch or the
        /// link is inside).
        distance: f64,
        /// The scene's safety distance k.
        safety_distance: f64,
        /// Half the link's width: it keeps k plus this from obstacles.
        half_width: f64,
    },
    /// The start configuration has two non-adjacent links in
    /// self-collision (the robot's `self_collision` is on).
    #[error(
        "key `start.q`: links {first} and {second} are in self-collision (distance {}, they must be more than {} apart{})",
        num(*.distance),
        num(*.required),
        always_text(*.always)
    )]
    StartInSelfCollision {
        /// The link nearer the base, from 1.
        first: usize,
        /// The other link, from 1.
        second: usize,
        /// Distance between their segments.
        distance: f64,
        /// The distance they must exceed: half their widths' sum plus
        /// `self_distance`.
        required: f64,
        /// When they collide at every configuration: the length of the
        /// links between them (each at its longest).
        always: Option<f64>,
    },
}

/// The tail of a self-collision message: why it holds at every
/// configuration, when it does.
fn always_text(always: Option<f64>) -> String {
    match always {
        Some(between) => format!(
            "; the links between them are only {} long, so they collide at every configuration (make the links narrower or longer)",
            num(between)
        ),
        None => String::new(),
    }
}

fn position(index: Option<usize>) -> String {
    index.map(|i| format!(" value {i}")).unwrap_or_default()
}

fn forms(found: &[&str]) -> String {
    match found {
        [] => "none".to_string(),
        _ => found
            .iter()
            .map(|f| format!("`{f}`"))
            .collect::<Vec<_>>()
            .join(" and "),
    }
}

/// A scene file could not be read or is invalid; names the file.
#[non_exhaustive]
#[derive(Debug, thiserror::Error)]
pub enum SceneLoadError {
    /// The scene file could not be read.
    #[error("{}: cannot read file: {source}", .path.display())]
    Io {
        /// The scene file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The scene file is larger than
    /// [`SCENE_FILE_LIMIT`](crate::SCENE_FILE_LIMIT) (or never ends).
    #[error(
        "{}: the file is larger than {}, the limit of scene files",
        .path.display(),
        size_text(*.limit)
    )]
    TooLarge {
        /// The scene file.
        path: PathBuf,
        /// The limit, bytes.
        limit: u64,
    },
    /// The file was read but is not a valid scene.
    #[error("{}: {source}", .path.display())]
    Invalid {
        /// The scene file.
        path: PathBuf,
        /// What is wrong.
        source: SceneError,
    },
}

impl SceneLoadError {
    /// The validation error, when the file was readable.
    pub fn scene_error(&self) -> Option<&SceneError> {
        match self {
            SceneLoadError::Invalid { source, .. } => Some(source),
            SceneLoadError::Io { .. } | SceneLoadError::TooLarge { .. } => None,
        }
    }
}
