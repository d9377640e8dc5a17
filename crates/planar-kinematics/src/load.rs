//! Loading robots from the TOML robot file of `docs/formats.md`.
//!
//! The file is parsed into a TOML table and then walked by hand, so that
//! every problem is reported with the key, the joint and the field at fault
//! (serde's derive would stop at the first unknown field without saying which
//! joint it belongs to). Integers are accepted wherever a number is expected.

use std::path::Path;

use planar_geometry::{DVec2, Transform2};
use toml::{Table, Value};

use crate::error::{JointError, LoadError, RobotError};
use crate::joint::Joint;
use crate::robot::Robot;
use crate::toml_util::{ReadError, as_number, number_text, type_name};

const ROBOT_KEYS: &str = "name, length_unit, base, joints, self_collision, self_distance";

/// The top-level keys, which a joint's table may not hold.
const TOP_LEVEL: [&str; 6] = [
    "name",
    "length_unit",
    "base",
    "joints",
    "self_collision",
    "self_distance",
];

/// The fields of one joint type, and the other type's fields with their
/// counterparts (for a helpful "did you mean").
struct KindSpec {
    name: &'static str,
    fields: &'static [&'static str],
    expected: &'static str,
    other_kind: &'static [(&'static str, &'static str)],
}

const REVOLUTE: KindSpec = KindSpec {
    name: "revolute",
    fields: &[
        "type",
        "link",
        "limits_deg",
        "max_velocity",
        "max_acceleration",
        "max_jerk",
        "width",
        "continuous",
    ],
    expected: "type, link, limits_deg, max_velocity, max_acceleration, max_jerk, width, continuous",
    other_kind: &[("angle_deg", "link"), ("limits", "limits_deg")],
};

const PRISMATIC: KindSpec = KindSpec {
    name: "prismatic",
    fields: &[
        "type",
        "angle_deg",
        "limits",
        "max_velocity",
        "max_acceleration",
        "max_jerk",
        "width",
    ],
    expected: "type, angle_deg, limits, max_velocity, max_acceleration, max_jerk, width",
    other_kind: &[("link", "angle_deg"), ("limits_deg", "limits")],
};

fn parse_table(text: &str) -> Result<Table, RobotError> {
    crate::toml_util::parse_table(text).map_err(|e| RobotError::Syntax {
        line: e.line,
        column: e.column,
        message: e.message,
    })
}

impl Robot {
    /// Parses and validates a robot from the text of a robot file.
    ///
    /// # Errors
    /// [`RobotError`] naming the key, joint and field at fault.
    pub fn from_toml_str(text: &str) -> Result<Robot, RobotError> {
        let table = parse_table(text)?;
        Robot::from_toml_table(&table)
    }

    /// Validates a robot from an already parsed TOML table.
    ///
    /// # Errors
    /// [`RobotError`] naming the key, joint and field at fault.
    pub fn from_toml_table(table: &Table) -> Result<Robot, RobotError> {
        for key in table.keys() {
            if !TOP_LEVEL.contains(&key.as_str()) {
                return Err(RobotError::UnknownKey {
                    key: key.clone(),
                    expected: ROBOT_KEYS,
                });
            }
        }
        let length_unit = match table.get("length_unit") {
            None => None,
            Some(Value::String(s)) => Some(s.clone()),
            Some(other) => {
                return Err(RobotError::WrongType {
                    key: "length_unit",
                    expected: "a string",
                    found: type_name(other),
                });
            }
        };
        let base = match table.get("base") {
            None => Transform2::IDENTITY,
            Some(value) => parse_base(value)?,
        };
        let joints = match table.get("joints") {
            None => return Err(RobotError::MissingKey { key: "joints" }),
            Some(Value::Array(items)) => items
                .iter()
                .enumerate()
                .map(|(i, item)| {
                    parse_joint(item).map_err(|error| RobotError::Joint {
                        joint: i + 1,
                        error,
                    })
                })
                .collect::<Result<Vec<_>, _>>()?,
            Some(other) => {
                return Err(RobotError::WrongType {
                    key: "joints",
                    expected: "an array of tables ([[joints]])",
                    found: type_name(other),
                });
            }
        };
        // The name last: a `name` misplaced into a joint's table is reported
        // there, with a hint, rather than as missing.
        let name = match table.get("name") {
            None => return Err(RobotError::MissingKey { key: "name" }),
            Some(Value::String(s)) => s.clone(),
            Some(other) => {
                return Err(RobotError::WrongType {
                    key: "name",
                    expected: "a string",
                    found: type_name(other),
                });
            }
        };
        let self_collision = match table.get("self_collision") {
            None => false,
            Some(Value::Boolean(b)) => *b,
            Some(other) => {
                return Err(RobotError::WrongType {
                    key: "self_collision",
                    expected: "a boolean (true or false)",
                    found: type_name(other),
                });
            }
        };
        let self_distance = match table.get("self_distance") {
            None => 0.0,
            Some(value) => as_number(value).ok_or_else(|| RobotError::WrongType {
                key: "self_distance",
                expected: "a number",
                found: type_name(value),
            })?,
        };
        // Validated either way; without `self_collision = true` it has no
        // effect.
        let mut robot = Robot::new(name, base, joints)?.with_self_collision(self_distance)?;
        if !self_collision {
            robot = robot.without_self_collision();
        }
        Ok(match length_unit {
            Some(unit) => robot.with_length_unit(unit),
            None => robot,
        })
    }

    /// Reads, parses and validates a robot file, of at most
    /// [`ROBOT_FILE_LIMIT`](crate::ROBOT_FILE_LIMIT) bytes.
    ///
    /// # Errors
    /// [`LoadError`] naming the file, and inside it the key, joint and field;
    /// [`LoadError::TooLarge`] for a larger file (read no further).
    pub fn load(path: impl AsRef<Path>) -> Result<Robot, LoadError> {
        let path = path.as_ref();
        let text = crate::toml_util::read_to_string_capped(path, crate::ROBOT_FILE_LIMIT).map_err(
            |e| match e {
                ReadError::TooLarge { limit } => LoadError::TooLarge {
                    path: path.to_path_buf(),
                    limit,
                },
                ReadError::Io(source) => LoadError::Io {
                    path: path.to_path_buf(),
                    source,
                },
            },
        )?;
        Robot::from_toml_str(&text).map_err(|source| LoadError::Invalid {
            path: path.to_path_buf(),
            source,
        })
    }
}

fn parse_base(value: &Value) -> Result<Transform2, RobotError> {
    let bad = |problem: String| RobotError::BadBase { problem };
    let Value::Array(items) = value else {
        return Err(bad(format!("found {}", type_name(value))));
    };
    if items.len() != 3 {
        return Err(bad(format!("found {} values", items.len())));
    }
    let mut v = [0.0; 3];
    for (slot, (item, label)) in v.iter_mut().zip(items.iter().zip(["x", "y", "angle_deg"])) {
        let number = as_number(item)
            .ok_or_else(|| bad(format!("{label} is {}, not a number", type_name(item))))?;
        if !number.is_finite() {
            return Err(bad(format!("{label} = {number} is not finite")));
        }
        if label != "angle_deg" && number.abs() > crate::MAX_LENGTH {
            return Err(bad(format!(
                "{label} = {} is beyond ±{}, the largest coordinate a robot file may give",
                number_text(number),
                number_text(crate::MAX_LENGTH)
            )));
        }
        *slot = number;
    }
    Ok(Transform2::new(v[2].to_radians(), DVec2::new(v[0], v[1])))
}

fn number_field(table: &Table, field: &'static str) -> Result<Option<f64>, JointError> {
    match table.get(field) {
        None => Ok(None),
        Some(value) => as_number(value)
            .map(Some)
            .ok_or_else(|| JointError::WrongType {
                field,
                expected: "a number",
                found: type_name(value),
            }),
    }
}

fn required_number(table: &Table, field: &'static str) -> Result<f64, JointError> {
    number_field(table, field)?.ok_or(JointError::MissingField { field })
}

fn required_pair(table: &Table, field: &'static str) -> Result<[f64; 2], JointError> {
    let value = table.get(field).ok_or(JointError::MissingField { field })?;
    let wrong = || JointError::WrongType {
        field,
        expected: "an array of two numbers [min, max]",
        found: type_name(value),
    };
    let Value::Array(items) = value else {
        return Err(wrong());
    };
    match items.as_slice() {
        [a, b] => match (as_number(a), as_number(b)) {
            (Some(a), Some(b)) => Ok([a, b]),
            _ => {
                let bad = if as_number(a).is_none() { a } else { b };
                Err(JointError::WrongType {
                    field,
                    expected: "an array of two numbers [min, max]",
                    found: match bad {
                        Value::String(_) => "a string in the array",
                        Value::Boolean(_) => "a boolean in the array",
                        Value::Array(_) => "a nested array",
                        Value::Table(_) => "a table in the array",
                        _ => "a non-number in the array",
                    },
                })
            }
        },
        _ => Err(JointError::WrongType {
            field,
            expected: "an array of two numbers [min, max]",
            found: if items.len() < 2 {
                "too few values"
            } else {
                "too many values"
            },
        }),
    }
}

fn parse_joint(item: &Value) -> Result<Joint, JointError> {
    let Value::Table(table) = item else {
        return Err(JointError::WrongType {
            field: "joints",
            expected: "a table",
            found: type_name(item),
        });
    };
    let kind = match table.get("type") {
        None => return Err(JointError::MissingField { field: "type" }),
        Some(Value::String(s)) => s.as_str(),
        Some(other) => {
            return Err(JointError::WrongType {
                field: "type",
                expected: "a string",
                found: type_name(other),
            });
        }
    };
    let spec = match kind {
        "revolute" => &REVOLUTE,
        "prismatic" => &PRISMATIC,
        other => {
            return Err(JointError::UnknownType {
                found: other.to_string(),
            });
        }
    };
    for key in table.keys() {
        if spec.fields.contains(&key.as_str()) {
            continue;
        }
        if key == "continuous" {
            return Err(JointError::ContinuousPrismatic);
        }
        if let Some(&(_, instead)) = spec.other_kind.iter().find(|(f, _)| f == key) {
            return Err(JointError::WrongKindField {
                field: key.clone(),
                kind: spec.name,
                instead,
            });
        }
        if TOP_LEVEL.contains(&key.as_str()) {
            return Err(JointError::TopLevelKey { field: key.clone() });
        }
        return Err(JointError::UnknownField {
            field: key.clone(),
            kind: spec.name,
            expected: spec.expected,
        });
    }
    let continuous = match table.get("continuous") {
        None => false,
        Some(Value::Boolean(b)) => *b,
        Some(other) => {
            return Err(JointError::WrongType {
                field: "continuous",
                expected: "a boolean (true or false)",
                found: type_name(other),
            });
        }
    };
    let mut joint = if spec.name == "revolute" && continuous {
        if table.contains_key("limits_deg") {
            return Err(JointError::ContinuousWithLimits);
        }
        Joint::continuous(required_number(table, "link")?)?
    } else if spec.name == "revolute" {
        Joint::revolute_deg(
            required_number(table, "link")?,
            required_pair(table, "limits_deg")?,
        )?
    } else {
        Joint::prismatic_deg(
            required_number(table, "angle_deg")?,
            required_pair(table, "limits")?,
        )?
    };
    if let Some(v) = number_field(table, "max_velocity")? {
        joint = joint.with_max_velocity_deg(v)?;
    }
    if let Some(a) = number_field(table, "max_acceleration")? {
        joint = joint.with_max_acceleration_deg(a)?;
    }
    if let Some(j) = number_field(table, "max_jerk")? {
        joint = joint.with_max_jerk_deg(j)?;
    }
    if let Some(w) = number_field(table, "width")? {
        joint = joint.with_width(w)?;
    }
    Ok(joint)
}
