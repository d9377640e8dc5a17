//! Reading what the user gives: robot files and joint-vector arguments,
//! mapped to one-line input errors (exit 2).

use std::path::Path;

use planar_kinematics::Robot;
use planar_kinematics::toml_util::clip;

use crate::Failure;

/// Loads and validates a robot file.
pub(crate) fn load_robot(path: &Path) -> Result<Robot, Failure> {
    Robot::load(path).map_err(Failure::input)
}

/// Parses `--q Q1,...,Qn` (file units: degrees for revolute joints) into an
/// internal joint vector for `robot`.
pub(crate) fn parse_q(robot: &Robot, text: &str) -> Result<Vec<f64>, Failure> {
    let values = text
        .split(',')
        .enumerate()
        .map(|(i, item)| {
            let item = item.trim();
            match item.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(Failure::input(format!(
                    "--q: value {} (`{}`) is not a finite number",
                    i + 1,
                    clip(item)
                ))),
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    robot.q_from_file_units(&values).map_err(|e| {
        Failure::input(format!(
            "--q: robot `{}` has {} joints but --q gives {} values",
            clip(robot.name()),
            e.expected,
            e.found
        ))
    })
}
