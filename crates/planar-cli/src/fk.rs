//! `planar fk ROBOT --q Q1,...,Qn`: the end pose and every joint centre.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use planar_geometry::wrap_angle;
use serde::Serialize;

use crate::input::{load_robot, outside_limits, parse_q};
use crate::output::fixed;
use crate::{Failure, Outcome};

/// Arguments of `planar fk`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    /// Robot file (TOML).
    robot: PathBuf,
    /// Joint vector, base to tip: degrees for revolute joints, lengths for
    /// prismatic ones, comma-separated.
    #[arg(long, value_name = "Q1,...,Qn", allow_hyphen_values = true)]
    q: String,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    pub(crate) out: crate::OutArg,
}

impl Args {
    /// The robot file.
    pub(crate) fn robot(&self) -> &Path {
        &self.robot
    }
}

#[derive(Serialize)]
struct Report<'a> {
    robot: &'a str,
    q: Vec<f64>,
    end: EndPose,
    joint_centres: Vec<[f64; 2]>,
}

#[derive(Serialize)]
struct EndPose {
    x: f64,
    y: f64,
    /// The end orientation c_n of `docs/formats.md` (Conventions), degrees,
    /// not wrapped.
    phi_deg: f64,
    /// The same, wrapped into (-180, 180].
    phi_wrapped_deg: f64,
}

pub(crate) fn run(args: &Args) -> Result<Outcome, Failure> {
    let robot = load_robot(&args.robot)?;
    let given = parse_q(&robot, "--q", &args.q)?;
    if let Some(warning) = outside_limits(&robot, &given) {
        eprintln!("warning: {}", warning.text);
    }
    let q = &given.q;
    let end = robot.fk(q);
    let centres = robot.joint_centres(q);
    let report = Report {
        robot: robot.name(),
        // Echoed as given: -30 stays -30, not -29.999999999999996 after
        // the round trip through radians.
        q: given.given.clone(),
        end: EndPose {
            x: end.translation.x,
            y: end.translation.y,
            phi_deg: end.angle.to_degrees(),
            phi_wrapped_deg: wrap_angle(end.angle).to_degrees(),
        },
        joint_centres: centres.iter().map(|p| [p.x, p.y]).collect(),
    };
    if args.json {
        let mut text = serde_json::to_string_pretty(&report)
            .map_err(|e| Failure::io(format!("cannot encode JSON: {e}")))?;
        text.push('\n');
        return Ok(Outcome::ok(text));
    }
    let mut text = String::new();
    let _ = writeln!(
        text,
        "robot: {} ({})",
        report.robot,
        crate::count(robot.dof(), "joint")
    );
    let _ = writeln!(
        text,
        "end: x = {}, y = {}, phi = {} deg",
        fixed(report.end.x, 6),
        fixed(report.end.y, 6),
        fixed(report.end.phi_deg, 6)
    );
    if (report.end.phi_deg - report.end.phi_wrapped_deg).abs() > 1e-9 {
        let _ = writeln!(
            text,
            "     (phi wrapped: {} deg)",
            fixed(report.end.phi_wrapped_deg, 6)
        );
    }
    let _ = writeln!(text, "joint centres (x, y):");
    for (i, p) in report.joint_centres.iter().enumerate() {
        let label = if i + 1 == report.joint_centres.len() {
            "end".to_string()
        } else {
            format!("j{}", i + 1)
        };
        let _ = writeln!(text, "  {label:>4}  {}  {}", fixed(p[0], 6), fixed(p[1], 6));
    }
    Ok(Outcome::ok(text))
}
