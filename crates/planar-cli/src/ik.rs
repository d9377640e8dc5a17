//! `planar ik ROBOT --targets FILE [--position-only]`: batch inverse
//! kinematics, streamed.
//!
//! One pass over the target file checks every row (a malformed row is
//! exit 2 before any output) and feeds the rows, chunk by chunk, to the
//! worker threads (rayon), which solve and format them, each a run of
//! consecutive rows into one string. An `--out` file gets the chunks at
//! once (it is a temporary file until the command succeeds); for standard
//! output they wait in memory until the pass has checked the last row (at
//! most 64 MiB: a file whose output is larger is checked to its end first,
//! and a second pass solves the rows that were not fed). Chunks are written in input order: memory
//! stays bounded however long the file, and the output is the same
//! whatever the thread count. Output: `status,q1,...,qn` with full
//! precision; degrees for revolute joints.

use std::fs::File;
use std::io::{BufWriter, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::mpsc::SyncSender;

use indicatif::{ProgressBar, ProgressStyle};
use planar_geometry::DVec2;
use planar_ik_projection::{Outcome, Solver, Target};
use planar_kinematics::Robot;
use rayon::prelude::*;

use planar_kinematics::toml_util::{clip, size_text};

use crate::input::{load_robot, parse_q};
use crate::output::{Sink, Temporary};
use crate::{Failure, Outcome as CommandOutcome};

/// Targets solved per parallel chunk.
const CHUNK: usize = 8192;

/// Consecutive targets one worker solves and formats into one string.
const RUN: usize = 256;

/// Formatted output held back while the validation runs, bytes.
const BUFFER: usize = 64 << 20;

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

impl Args {
    /// The files read: the robot and the targets.
    pub(crate) fn inputs(&self) -> Vec<&Path> {
        vec![&self.robot, &self.targets]
    }
}

/// The longest line of a target file, in bytes (a row is three numbers; 4
/// KiB leaves room for any spacing). A longer line (a 20 MB field, or
/// `/dev/zero`, which never ends a line) is refused naming its line.
pub(crate) const MAX_LINE: usize = 4 << 10;

/// The most that is spooled from a pipe, in bytes (1 GiB, some 15 million
/// targets, hours of solving). A regular file is read in place, twice, with
/// no limit but the line length.
pub(crate) const SPOOL_LIMIT: u64 = 1 << 30;

/// A line longer than [`MAX_LINE`], found by [`LineLimit`].
#[derive(Debug)]
struct LineTooLong {
    line: u64,
}

impl std::fmt::Display for LineTooLong {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "line {}: longer than {}, the limit of a target line",
            self.line,
            size_text(MAX_LINE as u64)
        )
    }
}

impl std::error::Error for LineTooLong {}

/// A reader that fails (with [`LineTooLong`]) on a line longer than
/// [`MAX_LINE`] bytes, so that no line is buffered whole beyond it.
struct LineLimit<R> {
    inner: R,
    run: usize,
    line: u64,
}

impl<R> LineLimit<R> {
    fn new(inner: R) -> LineLimit<R> {
        LineLimit {
            inner,
            run: 0,
            line: 1,
        }
    }
}

impl<R: Read> Read for LineLimit<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        for &b in &buf[..n] {
            if b == b'\n' {
                self.line += 1;
                self.run = 0;
            } else {
                self.run += 1;
                if self.run > MAX_LINE {
                    return Err(std::io::Error::new(
                        std::io::ErrorKind::InvalidData,
                        LineTooLong { line: self.line },
                    ));
                }
            }
        }
        Ok(n)
    }
}

/// The line-length error inside an I/O error, if that is what it is.
fn line_too_long(e: &std::io::Error) -> Option<&LineTooLong> {
    e.get_ref()
        .and_then(|inner| inner.downcast_ref::<LineTooLong>())
}

/// Why spooling stopped.
#[derive(Debug)]
enum SpoolError {
    Read(std::io::Error),
    Write(std::io::Error),
    TooLarge,
}

/// Copies `source` to `sink` through [`LineLimit`], at most `limit` bytes.
fn spool(source: impl Read, sink: &mut impl Write, limit: u64) -> Result<(), SpoolError> {
    let mut source = LineLimit::new(source);
    let mut buf = vec![0u8; 1 << 16];
    let mut total = 0u64;
    loop {
        let n = match source.read(&mut buf) {
            Ok(0) => break,
            Ok(n) => n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(SpoolError::Read(e)),
        };
        total += n as u64;
        if total > limit {
            return Err(SpoolError::TooLarge);
        }
        sink.write_all(&buf[..n]).map_err(SpoolError::Write)?;
    }
    sink.flush().map_err(SpoolError::Write)
}

/// The target file as a path that can be read twice: the file itself, or,
/// for a pipe (`--targets /dev/stdin`, `<(...)`), a temporary copy of at
/// most [`SPOOL_LIMIT`] bytes in the temporary directory (removed on drop
/// and on SIGINT/SIGTERM), so that memory stays bounded either way.
struct Replayable {
    path: PathBuf,
    _spool: Option<Temporary>,
}

impl Replayable {
    fn new(path: &Path) -> Result<Replayable, Failure> {
        let shown = path.display();
        let meta = std::fs::metadata(path)
            .map_err(|e| Failure::input(format!("{shown}: cannot read file: {e}")))?;
        if meta.is_file() {
            return Ok(Replayable {
                path: path.to_path_buf(),
                _spool: None,
            });
        }
        if meta.is_dir() {
            return Err(Failure::input(format!(
                "{shown}: is a directory, not a CSV file"
            )));
        }
        let source = File::open(path)
            .map_err(|e| Failure::input(format!("{shown}: cannot read file: {e}")))?;
        let name = Temporary::name_in(&std::env::temp_dir(), "planar-ik-targets");
        let (temporary, file) = Temporary::create(name).map_err(|e| {
            Failure::io(format!(
                "{}: cannot spool the targets: {e}",
                std::env::temp_dir().display()
            ))
        })?;
        let mut sink = BufWriter::new(file);
        match spool(source, &mut sink, SPOOL_LIMIT) {
            Ok(()) => {}
            Err(SpoolError::Read(e)) => {
                return Err(Failure::input(match line_too_long(&e) {
                    Some(t) => format!("{shown}: {t}"),
                    None => format!("{shown}: cannot read file: {e}"),
                }));
            }
            Err(SpoolError::Write(e)) => {
                return Err(Failure::io(format!(
                    "{}: cannot spool the targets: {e}",
                    temporary.path().display()
                )));
            }
            Err(SpoolError::TooLarge) => {
                return Err(Failure::input(format!(
                    "{shown}: more than {} of targets from a pipe, the limit of what is spooled (give a regular file instead)",
                    size_text(SPOOL_LIMIT)
                )));
            }
        }
        Ok(Replayable {
            path: temporary.path().to_path_buf(),
            _spool: Some(temporary),
        })
    }
}

/// Opens the target file as a CSV reader, lines limited to [`MAX_LINE`],
/// without a header row (the first non-blank record is the header).
fn reader(path: &Path) -> Result<csv::Reader<LineLimit<File>>, Failure> {
    let file = File::open(path)
        .map_err(|e| Failure::input(format!("{}: cannot read file: {e}", path.display())))?;
    // Fields are trimmed in `parse_row`, not by the reader: a trimmed record
    // loses its position, which the error messages need.
    Ok(csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(LineLimit::new(file)))
}

/// Whether a record is a blank line: a line of spaces or tabs (the csv
/// reader itself skips empty lines), a lone BOM included.
fn is_blank(record: &csv::StringRecord) -> bool {
    record.len() == 1 && record[0].trim_start_matches('\u{feff}').trim().is_empty()
}

/// Reads the next record that is not blank; `false` at the end.
fn next_record(
    rdr: &mut csv::Reader<LineLimit<File>>,
    record: &mut csv::StringRecord,
) -> Result<bool, csv::Error> {
    loop {
        if !rdr.read_record(record)? {
            return Ok(false);
        }
        if !is_blank(record) {
            return Ok(true);
        }
    }
}

/// The message for a reading error of the csv reader.
fn read_failure(shown: &Path, e: &csv::Error, line: impl FnOnce() -> u64) -> Failure {
    if let csv::ErrorKind::Io(io) = e.kind()
        && let Some(t) = line_too_long(io)
    {
        return Failure::input(format!("{}: {t}", shown.display()));
    }
    Failure::input(format!("{}: line {}: {e}", shown.display(), line()))
}

/// The 1-based line of the record that starts reading at byte `offset` of
/// `path`. The csv reader's positions point where it started reading, before
/// any blank lines it skipped, and its line count skips blank lines: count
/// them here (only on an error, so the extra read does not matter).
fn line_of(path: &Path, offset: u64) -> u64 {
    use std::io::{BufRead, BufReader};
    let Ok(file) = File::open(path) else {
        return 0;
    };
    let mut reader = BufReader::new(file);
    // Count the newlines before `offset`, a buffer at a time.
    let mut line = 1u64;
    let mut left = offset;
    while left > 0 {
        let Ok(buf) = reader.fill_buf() else { break };
        if buf.is_empty() {
            break;
        }
        let take = buf.len().min(usize::try_from(left).unwrap_or(usize::MAX));
        line += buf[..take].iter().filter(|&&b| b == b'\n').count() as u64;
        reader.consume(take);
        left -= take as u64;
    }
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

/// Where the checking pass sends the rows it has parsed: the conversion
/// to a target and the channel to the solvers.
type Feed<'a> = (&'a dyn Fn([f64; 3]) -> Target, SyncSender<Vec<Target>>);

/// Checks the header and every row; returns the number of rows. With a
/// `feed`, also sends the rows as targets, chunk by chunk, until the
/// receiver hangs up (then it only checks the rest).
fn validate(
    path: &Path,
    shown_as: &Path,
    columns: &[&str],
    mut feed: Option<Feed<'_>>,
) -> Result<u64, Failure> {
    let shown = shown_as.display();
    let mut rdr = reader(path)?;
    let mut record = csv::StringRecord::new();
    let line_at = |record: &csv::StringRecord, fallback: u64| {
        record
            .position()
            .map_or(fallback, |p| line_of(path, p.byte()))
    };
    let has_header = next_record(&mut rdr, &mut record).map_err(|e| {
        read_failure(shown_as, &e, || {
            e.position().map_or(1, |p| line_of(path, p.byte()))
        })
    })?;
    let got: Vec<&str> = if has_header {
        record
            .iter()
            .map(|h| h.trim().trim_start_matches('\u{feff}'))
            .collect()
    } else {
        Vec::new()
    };
    if got != columns {
        return Err(Failure::input(format!(
            "{shown}: line {}: expected the header `{}`, found `{}`",
            if has_header { line_at(&record, 1) } else { 1 },
            columns.join(","),
            clip(&got.join(","))
        )));
    }
    let mut rows = 0u64;
    let mut chunk: Vec<Target> = Vec::new();
    loop {
        match next_record(&mut rdr, &mut record) {
            Ok(false) => break,
            Ok(true) => {}
            Err(e) => {
                return Err(read_failure(shown_as, &e, || {
                    e.position().map_or(rows + 2, |p| line_of(path, p.byte()))
                }));
            }
        }
        let v = parse_row(&record, columns).map_err(|(col, msg)| {
            // Only on error: find the line of the record's first byte.
            let line = line_at(&record, rows + 2);
            Failure::input(format!("{shown}: line {line}, column {col}: {msg}"))
        })?;
        rows += 1;
        if let Some((to_target, sender)) = &feed {
            chunk.push(to_target(v));
            if chunk.len() == CHUNK {
                if sender.send(std::mem::take(&mut chunk)).is_err() {
                    feed = None;
                }
                chunk.reserve(CHUNK);
            }
        }
    }
    if let Some((_, sender)) = &feed
        && !chunk.is_empty()
    {
        let _ = sender.send(chunk);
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
                    format!("`{name}` = `{}` is not a finite number", clip(field)),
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
    let solver = Solver::new(&robot);
    let mut header = String::from("status");
    for i in 1..=robot.dof() {
        header.push_str(&format!(",q{i}"));
    }
    header.push('\n');
    let progress_for = |total: u64| {
        if total >= PROGRESS_FROM {
            let bar = ProgressBar::new(total);
            if let Ok(style) =
                ProgressStyle::with_template("{bar:40} {pos}/{len} targets ({per_sec}, {eta} left)")
            {
                bar.set_style(style);
            }
            bar
        } else {
            ProgressBar::hidden()
        }
    };

    let to_target = |v: [f64; 3]| {
        let position = DVec2::new(v[0], v[1]);
        if args.position_only {
            Target::Position(position)
        } else {
            // Reduced modulo 360 exactly, in degrees, before the
            // conversion: a huge angle (1e16) keeps its true residue.
            Target::Pose {
                position,
                phi: (v[2] % 360.0).to_radians(),
            }
        }
    };
    // One pass checks every row (a malformed one is exit 2 before any
    // output) and feeds the rows, chunk by chunk (at most two ahead), to
    // the worker threads, which solve and format them, each worker a run of
    // consecutive rows into one string. Until the pass has checked the last
    // row, the formatted chunks wait in memory; past BUFFER bytes of them
    // the pass goes on checking alone, and once it is done a second pass
    // solves the rows that were not fed. Chunks are written in input order.
    let solve_chunk = |chunk: &[Target], previous: &mut Option<Vec<f64>>| -> String {
        let mut text = String::new();
        if args.continuous {
            for t in chunk {
                let outcome = match &*previous {
                    Some(q) => solver.solve_seeded(t, q),
                    None => solver.solve(t),
                };
                if let Outcome::Solved(s) = &outcome {
                    *previous = Some(s.q.clone());
                }
                format_row(&robot, &outcome, &mut text);
            }
        } else {
            let parts: Vec<String> = chunk
                .par_chunks(RUN)
                .map(|run| {
                    let mut part = String::with_capacity(run.len() * 96);
                    for t in run {
                        let outcome = match &seed {
                            Some(q) => solver.solve_seeded(t, q),
                            None => solver.solve(t),
                        };
                        format_row(&robot, &outcome, &mut part);
                    }
                    part
                })
                .collect();
            for part in &parts {
                text.push_str(part);
            }
        }
        text
    };
    let mut previous = seed.clone();
    let mut waiting: Vec<String> = Vec::new();
    let mut fed = 0u64;
    // The destination's temporary file exists from the start (nothing is
    // written to it, or to standard output, before the input is valid).
    let mut sink = Sink::open(args.out.out.as_deref())?;
    // A temporary file is seen by nobody before it is renamed into place:
    // chunks go into it at once. Standard output (or a device) only gets
    // them once the input is known to be valid.
    let private = sink.is_private();
    if private {
        sink.put(header.as_bytes())?;
    }
    let total = std::thread::scope(|scope| -> Result<u64, Failure> {
        let (sender, chunks) = std::sync::mpsc::sync_channel::<Vec<Target>>(2);
        let pass = scope.spawn(|| {
            validate(
                &replayable.path,
                &args.targets,
                columns,
                Some((&to_target, sender)),
            )
        });
        let mut waiting_bytes = 0usize;
        for chunk in chunks.iter() {
            let text = solve_chunk(&chunk, &mut previous);
            fed += chunk.len() as u64;
            if private {
                sink.put(text.as_bytes())?;
                continue;
            }
            waiting_bytes += text.len();
            waiting.push(text);
            if waiting_bytes > BUFFER {
                // Hang up: the pass checks the rest alone.
                break;
            }
        }
        drop(chunks);
        pass.join()
            .unwrap_or_else(|_| Err(Failure::io("the check of the targets stopped")))
    })?;
    // The input is valid: write what waited, then solve the rows the
    // first pass did not feed.
    if !private {
        sink.put(header.as_bytes())?;
        for text in &waiting {
            sink.put(text.as_bytes())?;
        }
    }
    let progress = progress_for(total);
    progress.inc(fed);
    if fed < total {
        let mut rdr = reader(&replayable.path)?;
        let mut record = csv::StringRecord::new();
        let shown = args.targets.display();
        // The header and the rows already solved.
        for _ in 0..=fed {
            next_record(&mut rdr, &mut record)
                .map_err(|e| Failure::input(format!("{shown}: {e}")))?;
        }
        let mut chunk = Vec::with_capacity(CHUNK);
        loop {
            chunk.clear();
            while chunk.len() < CHUNK
                && next_record(&mut rdr, &mut record)
                    .map_err(|e| Failure::input(format!("{shown}: {e}")))?
            {
                let v = parse_row(&record, columns).map_err(|(_, msg)| Failure::input(msg))?;
                chunk.push(to_target(v));
            }
            if chunk.is_empty() {
                break;
            }
            let text = solve_chunk(&chunk, &mut previous);
            sink.put(text.as_bytes())?;
            progress.inc(chunk.len() as u64);
        }
    }
    sink.finish()?;
    progress.finish_and_clear();
    // Everything is written already.
    Ok(CommandOutcome::written())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spool_stops_at_its_limit() {
        let rows = "1,2,3\n".repeat(2000);
        let mut sink = Vec::new();
        assert!(matches!(
            spool(rows.as_bytes(), &mut sink, 1024),
            Err(SpoolError::TooLarge)
        ));
        assert!(sink.len() <= 1024);
        let mut sink = Vec::new();
        assert!(spool(rows.as_bytes(), &mut sink, 1 << 20).is_ok());
        assert_eq!(sink, rows.as_bytes());
    }

    #[test]
    fn spool_stops_at_a_long_line() {
        let text = format!("x,y,phi_deg\n1,2,3\n{}\n", "9".repeat(MAX_LINE + 1));
        let mut sink = Vec::new();
        match spool(text.as_bytes(), &mut sink, 1 << 20) {
            Err(SpoolError::Read(e)) => {
                assert_eq!(line_too_long(&e).map(|t| t.line), Some(3));
            }
            other => panic!("{other:?}"),
        }
        // A line of exactly the limit passes.
        let text = format!("{}\n", "9".repeat(MAX_LINE));
        assert!(spool(text.as_bytes(), &mut Vec::new(), 1 << 20).is_ok());
    }
}
