//! The `serde` feature's validating proxies: [`Joint`] and [`Robot`]
//! serialise their fields as they are (internal units) and deserialise
//! through these plain structs, which the crate's constructors validate, so
//! that invalid data is a deserialisation error and never an invalid value.

use planar_geometry::Transform2;
use serde::Deserialize;

use crate::error::{JointError, RobotError};
use crate::joint::{Joint, JointKind};
use crate::robot::Robot;

/// A [`Joint`] as data: its kind, limits in internal units (radians or
/// lengths), the limits in file units, and rate limits in internal units.
#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename = "Joint")]
pub(crate) struct JointRepr {
    kind: JointKind,
    min: f64,
    max: f64,
    /// When absent, derived from `min` and `max` (degrees for a revolute
    /// joint).
    #[serde(default)]
    file_limits: Option<[f64; 2]>,
    #[serde(default)]
    max_velocity: Option<f64>,
    #[serde(default)]
    max_acceleration: Option<f64>,
    #[serde(default)]
    max_jerk: Option<f64>,
    /// The link's width; 0 when absent.
    #[serde(default)]
    width: f64,
    /// A continuous revolute joint (limits -pi, pi); false when absent.
    #[serde(default)]
    continuous: bool,
}

/// Why a [`JointRepr`] is not a valid joint.
#[derive(Debug, thiserror::Error)]
pub(crate) enum JointReprError {
    /// A constructor's error.
    #[error(transparent)]
    Joint(#[from] JointError),
    /// The limits in internal and in file units are not the same limits.
    #[error(
        "limits [{min}, {max}] (internal units) and file_limits [{}, {}] disagree",
        .file[0],
        .file[1]
    )]
    Disagree { min: f64, max: f64, file: [f64; 2] },
    /// A continuous joint with other limits than one turn, [-pi, pi].
    #[error("a continuous joint has the limits [-pi, pi] (one turn), not [{min}, {max}]")]
    ContinuousLimits { min: f64, max: f64 },
}

/// How far apart (radians) a revolute joint's `min` and `max` and its
/// `file_limits` converted to radians may be: the rounding of the
/// conversion and of a decimal format that reads floats back to within an
/// ulp, not a different limit.
const AGREEMENT: f64 = 1e-12;

impl TryFrom<JointRepr> for Joint {
    type Error = JointReprError;

    fn try_from(repr: JointRepr) -> Result<Joint, JointReprError> {
        let JointRepr {
            kind,
            min,
            max,
            file_limits,
            max_velocity,
            max_acceleration,
            max_jerk,
            width,
            continuous,
        } = repr;
        let disagree = |file| JointReprError::Disagree { min, max, file };
        let mut joint = match kind {
            JointKind::Revolute { link } if continuous => {
                let joint = Joint::continuous(link)?;
                if (joint.min() - min).abs() > AGREEMENT || (joint.max() - max).abs() > AGREEMENT {
                    return Err(JointReprError::ContinuousLimits { min, max });
                }
                match file_limits {
                    Some(file) if file != joint.file_limits() => return Err(disagree(file)),
                    _ => joint,
                }
            }
            JointKind::Prismatic { .. } if continuous => {
                return Err(JointError::ContinuousPrismatic.into());
            }
            JointKind::Revolute { link } => {
                let joint = Joint::revolute(link, [min, max])?;
                match file_limits {
                    None => joint,
                    Some(file) => {
                        // Valid limits in degrees, and the same limits.
                        let from_file = Joint::revolute_deg(link, file)?;
                        if (from_file.min() - min).abs() > AGREEMENT
                            || (from_file.max() - max).abs() > AGREEMENT
                        {
                            return Err(disagree(file));
                        }
                        joint.with_file_limits(file)
                    }
                }
            }
            JointKind::Prismatic { angle } => {
                let joint = Joint::prismatic(angle, [min, max])?;
                match file_limits {
                    Some(file) if file != [min, max] => return Err(disagree(file)),
                    _ => joint,
                }
            }
        };
        if let Some(value) = max_velocity {
            joint = joint.with_max_velocity(value)?;
        }
        if let Some(value) = max_acceleration {
            joint = joint.with_max_acceleration(value)?;
        }
        if let Some(value) = max_jerk {
            joint = joint.with_max_jerk(value)?;
        }
        joint = joint.with_width(width)?;
        Ok(joint)
    }
}

/// A [`Robot`] as data, validated by [`Robot::new`].
#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename = "Robot")]
pub(crate) struct RobotRepr {
    name: String,
    #[serde(default)]
    length_unit: Option<String>,
    /// The identity when absent.
    #[serde(default)]
    base: Transform2,
    joints: Vec<Joint>,
    /// False when absent.
    #[serde(default)]
    self_collision: bool,
    /// 0 when absent; validated either way.
    #[serde(default)]
    self_distance: f64,
}

impl TryFrom<RobotRepr> for Robot {
    type Error = RobotError;

    fn try_from(repr: RobotRepr) -> Result<Robot, RobotError> {
        let mut robot = Robot::new(repr.name, repr.base, repr.joints)?
            .with_self_collision(repr.self_distance)?;
        if !repr.self_collision {
            robot = robot.without_self_collision();
        }
        Ok(match repr.length_unit {
            Some(unit) => robot.with_length_unit(unit),
            None => robot,
        })
    }
}

/// `Deserialize` through the proxies: what `#[serde(try_from = ...)]` on
/// the types would generate, written here so that `robot` does not name
/// this module (one direction of use between the two).
macro_rules! deserialize_via {
    ($ty:ty, $repr:ty) => {
        impl<'de> Deserialize<'de> for $ty {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<$ty, D::Error> {
                <$ty>::try_from(<$repr>::deserialize(d)?).map_err(serde::de::Error::custom)
            }
        }
    };
}

deserialize_via!(Joint, JointRepr);
deserialize_via!(Robot, RobotRepr);
