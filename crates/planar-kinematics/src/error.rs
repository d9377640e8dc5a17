//! Typed errors for building and loading robots.
//!
//! Every error names what is at fault: the key, the joint (numbered from 1,
//! base to tip, as in the paper) and the field, and the offending value in
//! the units of the robot file (degrees for revolute angles).

use std::path::PathBuf;

use crate::toml_util::{clip, number_text, size_text};

/// A problem with one joint of a robot; wrapped in [`RobotError::Joint`],
/// which adds the joint number.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum JointError {
    /// A required field is absent.
    #[error("missing field `{field}`")]
    MissingField {
        /// The absent field.
        field: &'static str,
    },
    /// A field that no joint has (a typo, say).
    #[error("unknown field `{}` (a {kind} joint has: {expected})", clip(.field))]
    UnknownField {
        /// The field as written.
        field: String,
        /// `revolute` or `prismatic`.
        kind: &'static str,
        /// The fields this kind of joint accepts.
        expected: &'static str,
    },
    /// A field of the other joint type, e.g. `limits` on a revolute joint.
    #[error(
        "field `{}` does not apply to a {kind} joint (did you mean `{instead}`?)",
        clip(.field)
    )]
    WrongKindField {
        /// The field as written.
        field: String,
        /// `revolute` or `prismatic`.
        kind: &'static str,
        /// The field this kind uses instead.
        instead: &'static str,
    },
    /// A top-level key (e.g. `name`) written after a `[[joints]]` header,
    /// where TOML puts it into that joint's table.
    #[error(
        "field `{}` is a top-level key: move it above the first [[joints]] table (TOML puts keys written after a table header into that table)",
        clip(.field)
    )]
    TopLevelKey {
        /// The key as written.
        field: String,
    },
    /// `type` is neither `revolute` nor `prismatic`.
    #[error(
        "unknown joint type `{}` (expected \"revolute\" or \"prismatic\")",
        clip(.found)
    )]
    UnknownType {
        /// The type as written.
        found: String,
    },
    /// A field has the wrong TOML type (a string where a number belongs...).
    #[error("field `{field}` must be {expected}, found {found}")]
    WrongType {
        /// The field.
        field: &'static str,
        /// What was expected, e.g. `a number`.
        expected: &'static str,
        /// The TOML type found, e.g. `string`.
        found: &'static str,
    },
    /// A value is NaN or infinite.
    #[error("field `{field}` = {value} is not a finite number")]
    NotFinite {
        /// The field.
        field: &'static str,
        /// The value as given.
        value: f64,
    },
    /// A length (a revolute `link`, a prismatic limit, a `width`) is below
    /// zero.
    #[error("field `{field}` = {value} is negative (lengths must be >= 0)")]
    NegativeLength {
        /// The field.
        field: &'static str,
        /// The value as given.
        value: f64,
    },
    /// A limit pair with `min > max`.
    #[error("field `{field}`: lower limit {min} exceeds upper limit {max}")]
    MinAboveMax {
        /// The field.
        field: &'static str,
        /// The lower limit as given.
        min: f64,
        /// The upper limit as given.
        max: f64,
    },
    /// A revolute limit outside a whole turn each way: [-360, 360]
    /// degrees for `limits_deg` (robot files, [`Joint::revolute_deg`]),
    /// [-2 pi, 2 pi] radians for `limits` ([`Joint::revolute`]). The
    /// message is in the unit of the field.
    ///
    /// [`Joint::revolute_deg`]: crate::Joint::revolute_deg
    /// [`Joint::revolute`]: crate::Joint::revolute
    #[error("{}", angle_out_of_range(field, *value))]
    AngleOutOfRange {
        /// The field: `limits_deg` (degrees) or `limits` (radians).
        field: &'static str,
        /// The value as given, in the field's unit.
        value: f64,
    },
    /// A length (a revolute `link`, a prismatic upper limit, a `width`) beyond
    /// [`MAX_LENGTH`](crate::MAX_LENGTH).
    #[error(
        "field `{field}` = {} is larger than {}, the largest length a robot file may give",
        number_text(*.value),
        number_text(*.limit)
    )]
    TooLarge {
        /// The field.
        field: &'static str,
        /// The value as given.
        value: f64,
        /// The limit, [`MAX_LENGTH`](crate::MAX_LENGTH).
        limit: f64,
    },
    /// `continuous = true` together with `limits_deg`: a continuous joint
    /// has no limits.
    #[error(
        "field `limits_deg` does not apply to a continuous joint (`continuous = true` turns without end; remove one of them)"
    )]
    ContinuousWithLimits,
    /// `continuous` on a prismatic joint: only a revolute joint turns.
    #[error(
        "field `continuous` does not apply to a prismatic joint (only a revolute joint turns without end)"
    )]
    ContinuousPrismatic,
    /// `max_velocity`, `max_acceleration` or `max_jerk` is not strictly
    /// positive.
    #[error("field `{field}` = {value} must be > 0")]
    NotPositive {
        /// The field.
        field: &'static str,
        /// The value as given.
        value: f64,
    },
}

/// Why a robot description is invalid.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RobotError {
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
    /// A required top-level key is absent.
    #[error("missing required key `{key}`")]
    MissingKey {
        /// The key.
        key: &'static str,
    },
    /// A top-level key that robot files do not have.
    #[error("unknown key `{}` (a robot file has: {expected})", clip(.key))]
    UnknownKey {
        /// The key as written.
        key: String,
        /// The accepted keys.
        expected: &'static str,
    },
    /// A top-level key has the wrong TOML type.
    #[error("key `{key}` must be {expected}, found {found}")]
    WrongType {
        /// The key.
        key: &'static str,
        /// What was expected.
        expected: &'static str,
        /// The TOML type found.
        found: &'static str,
    },
    /// `base` is not three finite numbers.
    #[error("key `base` must be [x, y, angle_deg] of finite numbers: {problem}")]
    BadBase {
        /// What is wrong.
        problem: String,
    },
    /// The maximum reach (the sum of every joint's largest h_i, from the
    /// base) passes [`MAX_LENGTH`](crate::MAX_LENGTH) at this joint.
    #[error(
        "joint {joint}: the maximum reach up to this joint, {}, is larger than {}, the largest a robot may have",
        number_text(*.reach),
        number_text(*.limit)
    )]
    ReachTooLarge {
        /// Joint number, 1-based, where the sum passes the limit.
        joint: usize,
        /// The sum of the largest h_i up to that joint.
        reach: f64,
        /// The limit, [`MAX_LENGTH`](crate::MAX_LENGTH).
        limit: f64,
    },
    /// The robot has no joints.
    #[error("`joints` is empty: a robot needs at least one joint")]
    NoJoints,
    /// A top-level number (`self_distance`) is NaN or infinite.
    #[error("key `{key}` = {value} is not a finite number")]
    NotFinite {
        /// The key.
        key: &'static str,
        /// The value as given.
        value: f64,
    },
    /// A top-level length (`self_distance`) is below zero.
    #[error("key `{key}` = {} is negative (it must be >= 0)", number_text(*.value))]
    Negative {
        /// The key.
        key: &'static str,
        /// The value as given.
        value: f64,
    },
    /// A top-level length (`self_distance`) beyond
    /// [`MAX_LENGTH`](crate::MAX_LENGTH).
    #[error(
        "key `{key}` = {} is larger than {}, the largest length a robot file may give",
        number_text(*.value),
        number_text(*.limit)
    )]
    TooLarge {
        /// The key.
        key: &'static str,
        /// The value as given.
        value: f64,
        /// The limit, [`MAX_LENGTH`](crate::MAX_LENGTH).
        limit: f64,
    },
    /// A problem with one joint.
    #[error("joint {joint}: {error}")]
    Joint {
        /// Joint number, 1-based, base to tip.
        joint: usize,
        /// What is wrong with it.
        error: JointError,
    },
}

/// A robot file could not be read or is invalid; names the file.
#[non_exhaustive]
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file could not be read.
    #[error("{}: cannot read file: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is larger than the limit of robot files,
    /// [`ROBOT_FILE_LIMIT`](crate::ROBOT_FILE_LIMIT) (or never ends).
    #[error("{}: the file is larger than {}, the limit of robot files", path.display(), size_text(*limit))]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The limit, bytes.
        limit: u64,
    },
    /// The file was read but is not a valid robot.
    #[error("{}: {source}", path.display())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        source: RobotError,
    },
}

impl LoadError {
    /// The validation error, when the file was readable.
    pub fn robot_error(&self) -> Option<&RobotError> {
        match self {
            LoadError::Invalid { source, .. } => Some(source),
            LoadError::Io { .. } | LoadError::TooLarge { .. } => None,
        }
    }
}

/// The message of [`JointError::AngleOutOfRange`], in the field's unit.
fn angle_out_of_range(field: &str, value: f64) -> String {
    if field == "limits" {
        format!(
            "field `{field}` = {value} is outside [-2 pi, 2 pi] radians (limits in degrees go to `Joint::revolute_deg`)"
        )
    } else {
        format!("field `{field}` = {value} is outside [-360, 360] degrees")
    }
}
