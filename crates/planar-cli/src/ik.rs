//! `planar ik ROBOT --targets FILE [--position-only]`: batch inverse
//! kinematics, streamed.
//!
//! The target file is read twice: a first pass validates every row (a
//! malformed row is exit 2 before any output), a second pass solves it in
//! chunks, in parallel over the targets of a chunk (rayon, results kept in
//! input order), writing each chunk before reading the next, so memory stays
//! bounded however long the file. Output: `status,q1,...,qn` with full
//! precision; degrees for revolute joints.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};
use planar_geometry::DVec2;
use planar_ik_projection::{Outcome, Solver, Target};
use planar_kinematics::Robot;
use rayon::prelude::*;

use crate::input::{load_robot, parse_q};
use crate::{Failure, Outcome as CommandOutcome};

/// Targets solved per parallel chunk.
const CHUNK: usize = 8192;

/// Rows from which a progress bar is shown (on a terminal).
const PROGRESS_FROM: u64 = 20_000;

/// Arguments of `planar ik`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    /// Robot file (TOML).
    robot: PathBuf,
    /// Targets, CSV with header `x,y,phi_deg` (or `x,y` with
    /// `--position-only`).
    #[arg(long, value_name = "FILE")]
    targets: PathBuf,
    /// Position targets (`x,y`); the orientation is free.
    #[arg(long)]
    position_only: bool,
    /// Seeded mode: prefer the solution nearest this joint vector
    /// (degrees for revolute joints, lengths for prismatic ones).
    #[arg(long, value_name = "Q1,...,Qn", allow_hyphen_values = true)]
    seed_q: Option<String>,
    /// Seed each target with the previous row's solution (continuity along a
    /// path; sequential). The first row uses `--seed-q` if given.
    #[arg(long)]
    continuous: bool,
    #[command(flatten)]
    pub(crate) out: crate::OutArg,
}

/// The target file as a path that can be read twice: the file itself, or,
/// for a pipe (`--targets /dev/stdin`, `<(...)`), a temporary copy (removed
/// on drop), so that memory stays bounded either way.
struct Replayable {
    path: PathBuf,
    temporary: bool,
}

impl Replayable {
    fn new(path: &Path) -> Result<Replayable, Failure> {
        let shown = path.display();
        let meta = std::fs::metadata(path)
            .map_err(|e| Failure::input(format!("{shown}: cannot read file: {e}")))?;
        if meta.is_file() {
            return Ok(Replayable {
                path: path.to_path_buf(),
                temporary: false,
            });
        }
        if meta.is_dir() {
            return Err(Failure::input(format!(
                "{shown}: is a directory, not a CSV file"
            )));
        }
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos());
        let copy =
            std::env::temp_dir().join(format!("planar-ik-{}-{nanos}.csv", std::process::id()));
        let mut source = File::open(path)
            .map_err(|e| Failure::input(format!("{shown}: cannot read file: {e}")))?;
        let mut sink = File::create(&copy).map_err(|e| {
            Failure::io(format!("{}: cannot spool the targets: {e}", copy.display()))
        })?;
        let spooled = Replayable {
            path: copy,
            temporary: true,
        };
        std::io::copy(&mut source, &mut sink)
            .map_err(|e| Failure::input(format!("{shown}: cannot read file: {e}")))?;
        Ok(spooled)
    }
}

impl Drop for Replayable {
    fn drop(&mut self) {
        if self.temporary {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

/// Opens the target file as a CSV reader.
fn reader(path: &Path) -> Result<csv::Reader<File>, Failure> {
    let file = File::open(path)
        .map_err(|e| Failure::input(format!("{}: cannot read file: {e}", path.display())))?;
    // Fields are trimmed in `parse_row`, not by the reader: a trimmed record
    // loses its position, which the error messages need.
    Ok(csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .from_reader(file))
}

/// The 1-based line of the record that starts reading at byte `offset` of
/// `path`. The csv reader's positions point where it started reading, before
/// any blank lines it skipped, and its line count skips blank lines: count
/// them here (only on an error, so the extra read does not matter).
fn line_of(path: &Path, offset: u64) -> u64 {
    use std::io::{BufRead, BufReader, Read};
    let Ok(file) = File::open(path) else {
        return 0;
    };
    let mut reader = BufReader::new(file);
    let mut prefix = Vec::new();
    let _ = (&mut reader).take(offset).read_to_end(&mut prefix);
    let mut line = 1 + prefix.iter().filter(|&&b| b == b'\n').count() as u64;
    // Skip the blank lines before the record.
    while let Ok(buf) = reader.fill_buf() {
        let Some(&b) = buf.first() else { break };
        match b {
            b'\n' => line += 1,
            b'\r' => {}
            _ => break,
        }
        reader.consume(1);
    }
    line
}

/// Checks the header and every row; returns the number of rows.
fn validate(path: &Path, shown_as: &Path, columns: &[&str]) -> Result<u64, Failure> {
    let shown = shown_as.display();
    let mut rdr = reader(path)?;
    let header = rdr
        .headers()
        .map_err(|e| Failure::input(format!("{shown}: line 1: {e}")))?
        .clone();
    let got: Vec<&str> = header
        .iter()
        .map(|h| h.trim().trim_start_matches('\u{feff}'))
        .collect();
    if got != columns {
        return Err(Failure::input(format!(
            "{shown}: line 1: expected the header `{}`, found `{}`",
            columns.join(","),
            got.join(",")
        )));
    }
    let mut rows = 0u64;
    let mut record = csv::StringRecord::new();
    loop {
        match rdr.read_record(&mut record) {
            Ok(false) => break,
            Ok(true) => {}
            Err(e) => {
                let line = e.position().map_or(rows + 2, |p| line_of(path, p.byte()));
                return Err(Failure::input(format!("{shown}: line {line}: {e}")));
            }
        }
        parse_row(&record, columns).map_err(|(col, msg)| {
            // Only on error: find the line of the record's first byte.
            let line = record
                .position()
                .map_or(rows + 2, |p| line_of(path, p.byte()));
            Failure::input(format!("{shown}: line {line}, column {col}: {msg}"))
        })?;
        rows += 1;
    }
    Ok(rows)
}

/// Parses one row: the numbers of `columns`, or (1-based column, message).
fn parse_row(record: &csv::StringRecord, columns: &[&str]) -> Result<[f64; 3], (usize, String)> {
    if record.len() != columns.len() {
        return Err((
            record.len().min(columns.len()) + 1,
            format!("expected {} fields, found {}", columns.len(), record.len()),
        ));
    }
    let mut v = [0.0; 3];
    for (i, (field, name)) in record.iter().zip(columns).enumerate() {
        match field.trim().parse::<f64>() {
            Ok(x) if x.is_finite() => v[i] = x,
            _ => {
                return Err((
                    i + 1,
                    format!("`{name}` = `{field}` is not a finite number"),
                ));
            }
        }
    }
    Ok(v)
}

fn format_row(robot: &Robot, outcome: &Outcome, out: &mut String) {
    use std::fmt::Write as _;
    let n = robot.dof();
    match outcome {
        Outcome::Solved(s) => {
            out.push_str("ok");
            for v in robot.q_to_file_units(&s.q) {
                // No "-0".
                let v = if v == 0.0 { 0.0 } else { v };
                let _ = write!(out, ",{v}");
            }
        }
        Outcome::Unreachable(_) => {
            out.push_str("unreachable");
            out.push_str(&",".repeat(n));
        }
        Outcome::Failed => {
            out.push_str("failed");
            out.push_str(&",".repeat(n));
        }
    }
    out.push('\n');
}

pub(crate) fn run(args: &Args) -> Result<CommandOutcome, Failure> {
    let robot = load_robot(&args.robot)?;
    let seed = args
        .seed_q
        .as_deref()
        .map(|text| {
            parse_q(&robot, text).map_err(|f| Failure::input(f.message.replace("--q", "--seed-q")))
        })
        .transpose()?;
    if let Some(q) = &seed
        && let Err(v) = robot.check_limits(q, 0.0)
    {
        eprintln!(
            "warning: --seed-q value {} is outside its joint's limits; it is clamped",
            v.index + 1
        );
    }
    let columns: &[&str] = if args.position_only {
        &["x", "y"]
    } else {
        &["x", "y", "phi_deg"]
    };
    let replayable = Replayable::new(&args.targets)?;
    let total = validate(&replayable.path, &args.targets, columns)?;
    let solver = Solver::new(&robot);

    // Open the destination only now that the input is known to be valid.
    let mut sink: Box<dyn Write> = match &args.out.out {
        Some(path) => Box::new(BufWriter::new(File::create(path).map_err(|e| {
            Failure::io(format!("{}: cannot write output: {e}", path.display()))
        })?)),
        None => Box::new(BufWriter::new(std::io::stdout().lock())),
    };
    let io_err = |e: std::io::Error| -> Failure {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            Failure::quiet()
        } else {
            Failure::io(format!("cannot write output: {e}"))
        }
    };
    let mut header = String::from("status");
    for i in 1..=robot.dof() {
        header.push_str(&format!(",q{i}"));
    }
    header.push('\n');
    sink.write_all(header.as_bytes()).map_err(io_err)?;

    let progress = if total >= PROGRESS_FROM {
        let bar = ProgressBar::new(total);
        if let Ok(style) =
            ProgressStyle::with_template("{bar:40} {pos}/{len} targets ({per_sec}, {eta} left)")
        {
            bar.set_style(style);
        }
        bar
    } else {
        ProgressBar::hidden()
    };

    let to_target = |v: [f64; 3]| {
        let position = DVec2::new(v[0], v[1]);
        if args.position_only {
            Target::Position(position)
        } else {
            Target::Pose {
                position,
                phi: v[2].to_radians(),
            }
        }
    };
    let mut rdr = reader(&replayable.path)?;
    let mut record = csv::StringRecord::new();
    let mut chunk: Vec<Target> = Vec::with_capacity(CHUNK);
    let mut previous = seed.clone();
    let mut text = String::new();
    loop {
        chunk.clear();
        while chunk.len() < CHUNK
            && rdr
                .read_record(&mut record)
                .map_err(|e| Failure::input(format!("{}: {e}", args.targets.display())))?
        {
            let v = parse_row(&record, columns).map_err(|(_, msg)| Failure::input(msg))?;
            chunk.push(to_target(v));
        }
        if chunk.is_empty() {
            break;
        }
        let outcomes: Vec<Outcome> = if args.continuous {
            chunk
                .iter()
                .map(|t| {
                    let outcome = match &previous {
                        Some(q) => solver.solve_seeded(t, q),
                        None => solver.solve(t),
                    };
                    if let Outcome::Solved(s) = &outcome {
                        previous = Some(s.q.clone());
                    }
                    outcome
                })
                .collect()
        } else {
            chunk
                .par_iter()
                .map(|t| match &seed {
                    Some(q) => solver.solve_seeded(t, q),
                    None => solver.solve(t),
                })
                .collect()
        };
        text.clear();
        for outcome in &outcomes {
            format_row(&robot, outcome, &mut text);
        }
        sink.write_all(text.as_bytes()).map_err(io_err)?;
        progress.inc(chunk.len() as u64);
    }
    sink.flush().map_err(io_err)?;
    progress.finish_and_clear();
    // Everything is written already.
    Ok(CommandOutcome::written())
}
