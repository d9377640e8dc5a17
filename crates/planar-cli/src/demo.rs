//! `planar demo`: the paper's worked example on the embedded paper robot.
//!
//! For now: the robot of Table 1, forward kinematics of the Table 2 angles,
//! and the fact that they do not reach the paper's own target, Eq. (5).

use std::fmt::Write as _;

use planar_geometry::{DVec2, wrap_angle};
use planar_kinematics::paper_robot;

use crate::output::fixed;
use crate::{Failure, Outcome};

/// Arguments of `planar demo`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    #[command(flatten)]
    pub(crate) out: crate::OutArg,
}

/// The target pose of Eq. (5): x, y (cm), phi (degrees). The matrix's
/// rotation block [[0.866, 0.5], [-0.5, 0.866]] is a rotation by -30 degrees.
pub(crate) const EQ5_TARGET: [f64; 3] = [81.2017, 88.6496, -30.0];

/// The paper's Table 2 solution, degrees.
pub(crate) const TABLE2_DEG: [f64; 5] = [47.51, 23.56, -46.29, -72.82, -1.97];

pub(crate) fn run(_args: &Args) -> Result<Outcome, Failure> {
    let robot = paper_robot();
    let mut text = String::new();
    let _ = writeln!(text, "# planar demo: the paper's worked example\n");
    let _ = writeln!(
        text,
        "Robot `{}` (Table 1): links {} cm",
        robot.name(),
        robot
            .joints()
            .iter()
            .map(|j| fixed(j.max_h(), 0))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(
        text,
        "Limits (deg): {}",
        robot
            .joints()
            .iter()
            .map(|j| format!(
                "[{}, {}]",
                fixed(j.min().to_degrees(), 0),
                fixed(j.max().to_degrees(), 0)
            ))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let [tx, ty, tphi] = EQ5_TARGET;
    let _ = writeln!(
        text,
        "\nTarget, Eq. (5): x = {tx}, y = {ty}, phi = {tphi} deg"
    );
    let q = robot
        .q_from_file_units(&TABLE2_DEG)
        .map_err(|e| Failure::io(format!("embedded Table 2 angles: {e}")))?;
    let end = robot.fk(&q);
    let phi = wrap_angle(end.angle).to_degrees();
    let miss = end.translation.distance(DVec2::new(tx, ty));
    let _ = writeln!(
        text,
        "Table 2 angles (deg): {}",
        TABLE2_DEG.map(|v| v.to_string()).join(", ")
    );
    let _ = writeln!(
        text,
        "FK of Table 2: x = {}, y = {}, phi = {} deg",
        fixed(end.translation.x, 4),
        fixed(end.translation.y, 4),
        fixed(phi, 4)
    );
    let _ = writeln!(
        text,
        "Table 2 misses Eq. (5) by {} cm in position and {} deg in orientation:",
        fixed(miss, 4),
        fixed((phi - tphi).abs(), 4)
    );
    let _ = writeln!(
        text,
        "the paper's printed solution does not reach its own target."
    );
    Ok(Outcome::ok(text))
}
