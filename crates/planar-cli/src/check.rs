//! `planar check FILE`: validates a robot file and summarises it.

use std::fmt::Write as _;
use std::path::PathBuf;

use planar_kinematics::JointKind;

use crate::input::load_robot;
use crate::output::short;
use crate::{Failure, Outcome};

/// Arguments of `planar check`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    /// Robot file (TOML) to validate.
    file: PathBuf,
    #[command(flatten)]
    pub(crate) out: crate::OutArg,
}

pub(crate) fn run(args: &Args) -> Result<Outcome, Failure> {
    let robot = load_robot(&args.file)?;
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
        robot
            .length_unit()
            .map(|u| format!(" {u}"))
            .unwrap_or_default()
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
