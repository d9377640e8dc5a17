//! `planar workspace ROBOT (--rays N | --angles FILE) [--orientation-deg PHI]
//! [--tolerance T]`: the polar workspace of Section 3 as JSON, rays in
//! parallel, in order, streamed.
//!
//! Rays are computed in parallel in chunks of [`CHUNK`] (fewer for long
//! chains, [`chunk_rays`]), in order, and each chunk's JSON is written as it
//! completes, so memory stays bounded however many rays and joints. With `--rays N` the object's `area` comes before the
//! rays, but is known only after the last one: the rays' JSON is held in
//! memory up to [`IN_MEMORY`] bytes, beyond that in a temporary file beside
//! the output (removed on exit and on SIGINT/SIGTERM), and the area is
//! summed as the rays come, in the order and with the terms of
//! [`planar_workspace::area`], so the output is byte for byte what one
//! serialisation of the whole report gives. With `--angles` (no area) the
//! rays go straight to the output.

use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufRead, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

use indicatif::ProgressBar;
use planar_kinematics::Robot;
use planar_kinematics::toml_util::clip;
use planar_workspace::{Interval, Workspace, WorkspaceOptions};
use rayon::prelude::*;
use serde::Serialize;

use crate::input::load_robot;
use crate::output::{Sink, Temporary};
use crate::{Failure, Outcome};

/// Rays computed in parallel, then written, at a time (at most).
const CHUNK: usize = 4096;

/// The joint values a chunk's witnesses may hold: 2^21, some 16 MB as
/// numbers and 50 MB as JSON, for two intervals a ray.
const CHUNK_VALUES: usize = 1 << 21;

/// Rays per chunk for a robot of `dof` joints: [`CHUNK`] up to 128 joints,
/// fewer beyond (each interval holds two witnesses of `dof` values), and
/// at least 16 so that the threads have work.
fn chunk_rays(dof: usize) -> usize {
    (CHUNK_VALUES / (4 * dof.max(1))).clamp(16, CHUNK)
}

/// The most rays one run computes (`--rays`, or lines of `--angles`):
/// 100 million, some 17 GB of JSON and hours of computing; the angles of
/// an `--angles` file are held in memory (8 bytes each).
pub(crate) const MAX_RAYS: usize = 100_000_000;

/// The longest line of an `--angles` file, in bytes.
pub(crate) const MAX_LINE: usize = 4 << 10;

/// The rays' JSON held in memory before it spills to a temporary file.
const IN_MEMORY: usize = 64 << 20;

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
    /// Accuracy of the interval endpoints (length units; default 1e-6, or
    /// 1e-8 of the robot's reach where that is smaller).
    #[arg(long, value_name = "T")]
    tolerance: Option<f64>,
    #[command(flatten)]
    pub(crate) out: crate::OutArg,
}

impl Args {
    /// The files read: the robot and the angles file.
    pub(crate) fn inputs(&self) -> Vec<&Path> {
        let mut files = vec![self.robot.as_path()];
        files.extend(self.angles.as_deref());
        files
    }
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

/// Reads one angle (degrees) per line; blank lines are skipped.
fn read_angles(path: &Path) -> Result<Vec<f64>, Failure> {
    let shown = path.display();
    let file =
        File::open(path).map_err(|e| Failure::input(format!("{shown}: cannot read file: {e}")))?;
    let mut reader = std::io::BufReader::new(file);
    let mut angles = Vec::new();
    let mut line = Vec::new();
    for number in 1.. {
        line.clear();
        let limit = (MAX_LINE + 2) as u64;
        (&mut reader)
            .take(limit)
            .read_until(b'\n', &mut line)
            .map_err(|e| Failure::input(format!("{shown}: line {number}: {e}")))?;
        if line.is_empty() {
            break;
        }
        let body = line.strip_suffix(b"\n").unwrap_or(&line);
        let body = body.strip_suffix(b"\r").unwrap_or(body);
        if body.len() > MAX_LINE {
            return Err(Failure::input(format!(
                "{shown}: line {number}: longer than {}, the limit of a line of angles",
                planar_kinematics::toml_util::size_text(MAX_LINE as u64)
            )));
        }
        let text = String::from_utf8_lossy(body);
        let text = text.trim().trim_start_matches('\u{feff}').trim();
        if text.is_empty() {
            continue;
        }
        match text.parse::<f64>() {
            Ok(a) if a.is_finite() => angles.push(a),
            _ => {
                return Err(Failure::input(format!(
                    "{shown}: line {number}: `{}` is not a finite angle in degrees",
                    clip(text)
                )));
            }
        }
        if angles.len() > MAX_RAYS {
            return Err(Failure::input(format!(
                "{shown}: more than {MAX_RAYS} angles, the limit of one run"
            )));
        }
    }
    Ok(angles)
}

/// The rays asked for: `--rays N` or the angles of a file.
enum Angles {
    Even(usize),
    List(Vec<f64>),
}

impl Angles {
    fn len(&self) -> usize {
        match self {
            Angles::Even(n) => *n,
            Angles::List(a) => a.len(),
        }
    }

    /// Ray `k`'s angle, degrees, as the output echoes it.
    fn get(&self, k: usize) -> f64 {
        match self {
            Angles::Even(n) => 360.0 * k as f64 / *n as f64,
            Angles::List(a) => a[k],
        }
    }
}

/// The rays' JSON, in memory up to [`IN_MEMORY`] bytes, then in a temporary
/// file in `dir`.
struct Spill {
    memory: Vec<u8>,
    file: Option<(Temporary, BufWriter<File>)>,
    dir: PathBuf,
}

impl Spill {
    fn write(&mut self, bytes: &[u8]) -> Result<(), Failure> {
        if self.file.is_none() && self.memory.len() + bytes.len() > IN_MEMORY {
            let name = Temporary::name_in(&self.dir, "planar-workspace-rays");
            let (temporary, file) = Temporary::create(name).map_err(|e| {
                Failure::io(format!(
                    "{}: cannot hold the rays in a temporary file: {e}",
                    self.dir.display()
                ))
            })?;
            self.file = Some((temporary, BufWriter::with_capacity(1 << 16, file)));
            let held = std::mem::take(&mut self.memory);
            return self.write(&held).and_then(|()| self.write(bytes));
        }
        match &mut self.file {
            None => {
                self.memory.extend_from_slice(bytes);
                Ok(())
            }
            Some((temporary, writer)) => writer.write_all(bytes).map_err(|e| {
                Failure::io(format!(
                    "{}: cannot hold the rays: {e}",
                    temporary.path().display()
                ))
            }),
        }
    }

    /// Writes everything held to `sink`.
    fn drain_into(self, sink: &mut Sink) -> Result<(), Failure> {
        match self.file {
            None => sink.put(&self.memory),
            Some((temporary, mut writer)) => {
                let shown = temporary.path().display().to_string();
                let spool_err = |e: std::io::Error| {
                    Failure::io(format!("{shown}: cannot read the rays back: {e}"))
                };
                writer.flush().map_err(spool_err)?;
                drop(writer);
                let mut file = File::open(temporary.path()).map_err(spool_err)?;
                let mut buf = vec![0u8; 1 << 16];
                loop {
                    let n = file.read(&mut buf).map_err(spool_err)?;
                    if n == 0 {
                        break;
                    }
                    sink.put(&buf[..n])?;
                }
                Ok(())
            }
        }
    }
}

/// One ray's JSON, as serde_json writes it inside the whole report.
fn ray_json(robot: &Robot, angle_deg: f64, intervals: &[Interval], out: &mut Vec<u8>) {
    let ray = Ray {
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
    };
    // Writing into a Vec cannot fail, and every number is finite or null.
    let _ = serde_json::to_writer(out, &ray);
}

fn json<T: Serialize>(value: &T) -> String {
    serde_json::to_string(value).unwrap_or_else(|_| "null".to_string())
}

pub(crate) fn run(args: &Args) -> Result<Outcome, Failure> {
    let robot = load_robot(&args.robot)?;
    if let Some(t) = args.tolerance
        && !(t.is_finite() && t > 0.0)
    {
        return Err(Failure::input(format!(
            "--tolerance: {t} must be a positive number"
        )));
    }
    if args.orientation_deg.is_some_and(|p| !p.is_finite()) {
        return Err(Failure::input("--orientation-deg: must be a finite number"));
    }
    let angles = match (args.rays, &args.angles) {
        (Some(0), _) => return Err(Failure::input("--rays: must be at least 1")),
        (Some(n), _) if n > MAX_RAYS => {
            return Err(Failure::input(format!(
                "--rays: {n} is more than {MAX_RAYS}, the limit of one run"
            )));
        }
        (Some(n), _) => Angles::Even(n),
        (None, Some(path)) => Angles::List(read_angles(path)?),
        (None, None) => return Err(Failure::input("give --rays N or --angles FILE")),
    };
    let options = WorkspaceOptions {
        tolerance: args.tolerance,
        ..WorkspaceOptions::default()
    };
    // Degrees reduced modulo 360 exactly before the conversion, so that a
    // huge angle (1e16) keeps its true residue; the output echoes the
    // angles as given.
    let ws = Workspace::new(
        &robot,
        args.orientation_deg.map(|p| (p % 360.0).to_radians()),
        options,
    );
    let total = angles.len();
    let progress = if total >= 64 {
        ProgressBar::new(total as u64)
    } else {
        ProgressBar::hidden()
    };

    let out = args.out.out.as_deref();
    let mut sink = Sink::open(out)?;
    let mut prefix = String::new();
    let _ = write!(
        prefix,
        "{{\"robot\":{},\"orientation_deg\":{},\"area\":",
        json(&robot.name()),
        json(&args.orientation_deg)
    );
    let with_area = matches!(angles, Angles::Even(_));
    let mut spill = with_area.then(|| Spill {
        memory: Vec::new(),
        file: None,
        dir: match out.and_then(Path::parent) {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            Some(_) => PathBuf::from("."),
            None => std::env::temp_dir(),
        },
    });
    if !with_area {
        prefix.push_str("null,\"rays\":[");
        sink.put(prefix.as_bytes())?;
    }
    // planar_workspace::area, term by term in the same order: the same sum.
    let wedge = std::f64::consts::TAU / total as f64;
    let mut area: f64 = std::iter::empty::<f64>().sum();
    let mut text = Vec::new();
    let chunk = chunk_rays(robot.dof());
    for start in (0..total).step_by(chunk) {
        let end = (start + chunk).min(total);
        let rays: Vec<Vec<Interval>> = (start..end)
            .into_par_iter()
            .map(|k| {
                let intervals = ws.ray((angles.get(k) % 360.0).to_radians());
                progress.inc(1);
                intervals
            })
            .collect();
        text.clear();
        for (k, intervals) in (start..end).zip(&rays) {
            if k > 0 {
                text.push(b',');
            }
            ray_json(&robot, angles.get(k), intervals, &mut text);
            for i in intervals {
                area += 0.5 * wedge * (i.r[1] * i.r[1] - i.r[0] * i.r[0]);
            }
        }
        match &mut spill {
            Some(spill) => spill.write(&text)?,
            None => sink.put(&text)?,
        }
    }
    progress.finish_and_clear();
    if let Some(spill) = spill {
        let _ = write!(prefix, "{},\"rays\":[", json(&Some(area)));
        sink.put(prefix.as_bytes())?;
        spill.drain_into(&mut sink)?;
    }
    sink.put(b"]}\n")?;
    sink.finish()?;
    Ok(Outcome::written())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A chunk's witnesses stay within CHUNK_VALUES (two intervals a ray,
    /// two witnesses each) whatever the robot's length, up to the 15,000
    /// joints a robot file can hold, with threads kept busy: a chain of
    /// 15,000 joints held 4,096 rays of 60,000 values, 2 GB, at a time.
    #[test]
    fn chunks_hold_a_bounded_number_of_joint_values() {
        for dof in [1, 5, 255, 256, 1000, 15_000, 100_000] {
            let rays = chunk_rays(dof);
            assert!((16..=CHUNK).contains(&rays), "{dof}: {rays}");
            assert!(
                rays * 4 * dof <= CHUNK_VALUES.max(16 * 4 * dof),
                "{dof}: {rays}"
            );
        }
        assert_eq!(chunk_rays(12), CHUNK);
        assert!(chunk_rays(15_000) * 4 * 15_000 <= CHUNK_VALUES);
    }
}
