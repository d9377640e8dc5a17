//! `planar workspace ROBOT (--rays N | --angles FILE) [--orientation-deg PHI]
//! [--tolerance T]`: the polar workspace of Section 3 as JSON, rays in
//! parallel, in order.

use std::io::BufRead;
use std::path::{Path, PathBuf};

use indicatif::ProgressBar;
use planar_workspace::{Interval, Options, Workspace, area};
use rayon::prelude::*;
use serde::Serialize;

use crate::input::load_robot;
use crate::{Failure, Outcome};

/// Arguments of `planar workspace`.
#[derive(Debug, clap::Args)]
#[command(group(clap::ArgGroup::new("which").required(true).args(["rays", "angles"])))]
pub(crate) struct Args {
    /// Robot file (TOML).
    robot: PathBuf,
    /// N rays at 360 k / N degrees, k = 0..N-1.
    #[arg(long, value_name = "N")]
    rays: Option<usize>,
    /// A file with one ray angle (degrees) per line.
    #[arg(long, value_name = "FILE")]
    angles: Option<PathBuf>,
    /// The constant-orientation workspace: end orientation fixed (degrees).
    #[arg(long, value_name = "PHI", allow_hyphen_values = true)]
    orientation_deg: Option<f64>,
    /// Accuracy of the interval endpoints (length units).
    #[arg(long, value_name = "T", default_value_t = 1e-6)]
    tolerance: f64,
    #[command(flatten)]
    pub(crate) out: crate::OutArg,
}

#[derive(Serialize)]
struct Report<'a> {
    robot: &'a str,
    orientation_deg: Option<f64>,
    /// Area of the workspace (length units squared), from the intervals,
    /// when the rays are the equally spaced `--rays N`.
    area: Option<f64>,
    rays: Vec<Ray>,
}

#[derive(Serialize)]
struct Ray {
    angle_deg: f64,
    intervals: Vec<IntervalOut>,
}

#[derive(Serialize)]
struct IntervalOut {
    r: [f64; 2],
    witness: [Vec<f64>; 2],
}

fn read_angles(path: &Path) -> Result<Vec<f64>, Failure> {
    let shown = path.display();
    let file = std::fs::File::open(path)
        .map_err(|e| Failure::input(format!("{shown}: cannot read file: {e}")))?;
    let mut angles = Vec::new();
    for (i, line) in std::io::BufReader::new(file).lines().enumerate() {
        let line = line.map_err(|e| Failure::input(format!("{shown}: line {}: {e}", i + 1)))?;
        let text = line.trim().trim_start_matches('\u{feff}');
        if text.is_empty() {
            continue;
        }
        match text.parse::<f64>() {
            Ok(a) if a.is_finite() => angles.push(a),
            _ => {
                return Err(Failure::input(format!(
                    "{shown}: line {}: `{text}` is not a finite angle in degrees",
                    i + 1
                )));
            }
        }
    }
    Ok(angles)
}

pub(crate) fn run(args: &Args) -> Result<Outcome, Failure> {
    let robot = load_robot(&args.robot)?;
    if !(args.tolerance.is_finite() && args.tolerance > 0.0) {
        return Err(Failure::input(format!(
            "--tolerance: {} must be a positive number",
            args.tolerance
        )));
    }
    if args.orientation_deg.is_some_and(|p| !p.is_finite()) {
        return Err(Failure::input("--orientation-deg: must be a finite number"));
    }
    let angles: Vec<f64> = match (args.rays, &args.angles) {
        (Some(0), _) => return Err(Failure::input("--rays: must be at least 1")),
        (Some(n), _) => (0..n).map(|k| 360.0 * k as f64 / n as f64).collect(),
        (None, Some(path)) => read_angles(path)?,
        (None, None) => return Err(Failure::input("give --rays N or --angles FILE")),
    };
    let options = Options {
        tolerance: Some(args.tolerance),
        ..Options::default()
    };
    let ws = Workspace::new(&robot, args.orientation_deg.map(f64::to_radians), options);
    let progress = if angles.len() >= 64 {
        ProgressBar::new(angles.len() as u64)
    } else {
        ProgressBar::hidden()
    };
    let rays: Vec<Vec<Interval>> = angles
        .par_iter()
        .map(|a| {
            let intervals = ws.ray(a.to_radians());
            progress.inc(1);
            intervals
        })
        .collect();
    progress.finish_and_clear();
    let report = Report {
        robot: robot.name(),
        orientation_deg: args.orientation_deg,
        area: args.rays.map(|_| area(&rays)),
        rays: angles
            .iter()
            .zip(&rays)
            .map(|(&angle_deg, intervals)| Ray {
                angle_deg,
                intervals: intervals
                    .iter()
                    .map(|i| IntervalOut {
                        r: i.r,
                        witness: [
                            robot.q_to_file_units(&i.witness[0]),
                            robot.q_to_file_units(&i.witness[1]),
                        ],
                    })
                    .collect(),
            })
            .collect(),
    };
    let mut text = serde_json::to_string(&report)
        .map_err(|e| Failure::io(format!("cannot encode JSON: {e}")))?;
    text.push('\n');
    Ok(Outcome::ok(text))
}
