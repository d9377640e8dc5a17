//! Reading what the user gives: robot files and joint-vector arguments,
//! mapped to one-line input errors (exit 2).

use std::path::Path;

use planar_kinematics::Robot;
use planar_kinematics::toml_util::clip;

use crate::Failure;
use crate::output::short;

/// Loads and validates a robot file.
pub(crate) fn load_robot(path: &Path) -> Result<Robot, Failure> {
    Robot::load(path).map_err(Failure::input)
}

/// A joint vector from the command line: the values as given (file units:
/// degrees for revolute joints), kept to echo them exactly, and the same in
/// internal units.
pub(crate) struct JointVector {
    /// The values as parsed from the text, file units.
    pub(crate) given: Vec<f64>,
    /// The same, internal units (radians for revolute joints).
    pub(crate) q: Vec<f64>,
}

/// Parses the joint-vector option `option` (`--q`, `--seed-q`): `text` is
/// `Q1,...,Qn` in file units, one finite number per joint of `robot`.
pub(crate) fn parse_q(robot: &Robot, option: &str, text: &str) -> Result<JointVector, Failure> {
    let given = text
        .split(',')
        .enumerate()
        .map(|(i, item)| {
            let item = item.trim();
            match item.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(Failure::input(format!(
                    "{option}: value {} (`{}`) is not a finite number",
                    i + 1,
                    clip(item)
                ))),
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    let q = robot.q_from_file_units(&given).map_err(|e| {
        Failure::input(format!(
            "{option}: robot `{}` has {} but {option} gives {}",
            clip(robot.name()),
            crate::count(e.expected, "joint"),
            crate::count(e.found, "value")
        ))
    })?;
    Ok(JointVector { given, q })
}

/// The first value of a joint vector outside its joint's limits.
pub(crate) struct OutsideLimits {
    /// `q4 = 500 is outside its limits [-100, 100]`: the joint numbered
    /// from 1, the value as given (file units, in full: a value a hair
    /// outside shows as such).
    pub(crate) text: String,
    /// The limit nearest the value, file units (what clamping gives).
    pub(crate) nearest: f64,
}

/// The first value of `q` outside its joint's limits, if any.
pub(crate) fn outside_limits(robot: &Robot, q: &JointVector) -> Option<OutsideLimits> {
    let v = robot.check_limits(&q.q, 0.0).err()?;
    let joint = &robot.joints()[v.index];
    let [lo, hi] = joint.file_limits();
    let value = q.given[v.index];
    Some(OutsideLimits {
        text: format!(
            "q{} = {} is outside its limits [{}, {}]",
            v.index + 1,
            clip(&value.to_string()),
            short(lo),
            short(hi)
        ),
        nearest: if value < lo { lo } else { hi },
    })
}
