//! `planar ik ROBOT --targets FILE [--position-only]`: batch inverse
//! kinematics, streamed.
//!
//! The target file is read in chunks of whole raw lines ([`chunks`]): each
//! worker thread checks, solves and formats the rows of one chunk, and the
//! text is written in input order, so that memory stays bounded however
//! long the file and the output is the same whatever the thread count. A
//! malformed row is exit 2 naming its line and column before any output:
//! an `--out` file is a temporary file until the command succeeds; for
//! standard output the text waits in memory until the last row is checked
//! (at most 64 MiB: a file whose output is larger is checked to its end
//! first, and a second pass solves the rest).
//!
//! A file the chunks do not read (a quoted field, a lone carriage return,
//! bytes that are not UTF-8) and `--continuous` (one row after the other)
//! take the csv reader ([`serial`]) instead, with the same messages and the
//! same output. Output: `status,q1,...,qn` with full precision; degrees for
//! revolute joints.

mod chunks;
mod serial;
mod spool;

use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};
use planar_geometry::DVec2;
use planar_ik_projection::{Outcome, Solver, Target};
use planar_kinematics::Robot;
use planar_kinematics::toml_util::clip;

use crate::input::{load_robot, outside_limits, parse_q};
use crate::output::{Sink, short};
use crate::{Failure, Outcome as CommandOutcome};

/// Formatted output held back while the validation runs, bytes.
const BUFFER: usize = 64 << 20;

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

/// One `planar ik` run: what every row is solved and formatted with.
struct Job<'a> {
    robot: Robot,
    solver: Solver,
    /// `--seed-q`, internal units.
    seed: Option<Vec<f64>>,
    /// The header columns, `x,y[,phi_deg]`.
    columns: &'static [&'static str],
    /// The output's header line, newline included.
    header: String,
    /// The target file as the user named it (for messages).
    shown: &'a Path,
    /// Where the result goes (`None`: standard output).
    out: Option<&'a Path>,
}

impl Job<'_> {
    /// The target of a parsed row (`x, y[, phi_deg]`).
    fn target(&self, v: [f64; 3]) -> Target {
        let position = DVec2::new(v[0], v[1]);
        if self.columns.len() == 2 {
            Target::Position(position)
        } else {
            // Reduced modulo 360 exactly, in degrees, before the
            // conversion: a huge angle (1e16) keeps its true residue.
            Target::Pose {
                position,
                phi: (v[2] % 360.0).to_radians(),
            }
        }
    }

    /// Solves one target (seeded by `seed` if given) and appends its row;
    /// `true` if solved. The answer's joint vector is left in `buffer`
    /// (empty if none), whose allocation the next solve reuses.
    fn solve_into(
        &self,
        target: &Target,
        seed: Option<&[f64]>,
        buffer: &mut Vec<f64>,
        out: &mut String,
    ) -> bool {
        let outcome = self
            .solver
            .solve_reusing(target, seed, std::mem::take(buffer));
        format_row(&self.robot, &outcome, out);
        match outcome {
            Outcome::Solved(s) => {
                *buffer = s.q;
                true
            }
            Outcome::Unreachable(_) | Outcome::Failed => false,
        }
    }

    /// The message for row line `line` with a flaw at 1-based `column`.
    fn bad_row(&self, line: u64, column: usize, message: &str) -> Failure {
        Failure::input(format!(
            "{}: line {line}, column {column}: {message}",
            self.shown.display()
        ))
    }

    /// The message for a header that is not [`Job::columns`] (`got`: the
    /// header's fields, trimmed; empty for a file without one).
    fn bad_header(&self, line: u64, got: &[&str]) -> Failure {
        Failure::input(format!(
            "{}: line {line}: expected the header `{}`, found `{}`",
            self.shown.display(),
            self.columns.join(","),
            clip(&got.join(","))
        ))
    }

    /// A progress bar over `bytes` bytes of targets, drawn (on a terminal)
    /// from a megabyte on (some 30,000 rows).
    fn progress(&self, bytes: u64) -> ProgressBar {
        if bytes < 1 << 20 {
            return ProgressBar::hidden();
        }
        let bar = ProgressBar::new(bytes);
        if let Ok(style) = ProgressStyle::with_template(
            "{bar:40} {bytes}/{total_bytes} of targets ({bytes_per_sec}, {eta} left)",
        ) {
            bar.set_style(style);
        }
        bar
    }
}

/// A header field as compared: trimmed, a byte-order mark dropped.
fn header_field(field: &str) -> &str {
    field.trim().trim_start_matches('\u{feff}')
}

/// Whether a line of one field is blank: spaces or tabs, a lone BOM
/// included (empty lines never reach this).
fn is_blank_field(field: &str) -> bool {
    field.trim_start_matches('\u{feff}').trim().is_empty()
}

/// Parses the `count` fields of a row: the numbers of `columns`, or
/// (1-based column, message).
fn parse_fields<'f>(
    count: usize,
    fields: impl Iterator<Item = &'f str>,
    columns: &[&str],
) -> Result<[f64; 3], (usize, String)> {
    if count != columns.len() {
        return Err((
            count.min(columns.len()) + 1,
            format!("expected {} fields, found {count}", columns.len()),
        ));
    }
    let mut v = [0.0; 3];
    for (i, (field, name)) in fields.zip(columns).enumerate() {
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

/// Appends the output row of `outcome`: `ok,q1,...` in file units (full
/// precision, no `-0`), or `unreachable,,...` / `failed,,...`.
fn format_row(robot: &Robot, outcome: &Outcome, out: &mut String) {
    let n = robot.dof();
    match outcome {
        Outcome::Solved(s) => {
            out.push_str("ok");
            for (joint, &q) in robot.joints().iter().zip(&s.q) {
                let v = joint.value_to_file_units(q);
                // No "-0".
                let v = if v == 0.0 { 0.0 } else { v };
                out.push(',');
                push_display(out, v);
            }
        }
        Outcome::Unreachable(_) => {
            out.push_str("unreachable");
            out.extend(std::iter::repeat_n(',', n));
        }
        Outcome::Failed => {
            out.push_str("failed");
            out.extend(std::iter::repeat_n(',', n));
        }
    }
    out.push('\n');
}

/// Appends `v` exactly as `format!("{v}")` writes it (the shortest digits
/// that read back as `v`, in plain decimal notation, no `.0`), some three
/// times faster: the digits from ryu, laid out here.
///
/// ryu and the standard library choose the same shortest, closest digits
/// but for an exact tie between two of them (ryu takes the even one): a
/// value exactly halfway, whose exact decimal expansion is one digit longer
/// than the shortest, so at most 18 significant digits. Such a value is
/// written by the standard library ([`tie_possible`]).
fn push_display(out: &mut String, v: f64) {
    if !v.is_finite() || tie_possible(v) {
        use std::fmt::Write as _;
        let _ = write!(out, "{v}");
        return;
    }
    let mut buf = ryu::Buffer::new();
    let text = buf.format_finite(v);
    let (mantissa, exp) = match text.split_once('e') {
        Some((m, e)) => (m, e.parse::<i64>().unwrap_or(0)),
        None => match text.strip_suffix(".0") {
            Some(whole) => {
                out.push_str(whole);
                return;
            }
            None => {
                out.push_str(text);
                return;
            }
        },
    };
    let (sign, mantissa) = match mantissa.strip_prefix('-') {
        Some(m) => ("-", m),
        None => ("", mantissa),
    };
    let (int, frac) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    // ryu writes one nonzero digit before the point in this notation.
    let frac = frac.trim_end_matches('0');
    let digits_len = (int.len() + frac.len()) as i64;
    // The decimal point sits after `point` digits.
    let point = int.len() as i64 + exp;
    out.push_str(sign);
    let digit = |i: i64| -> char {
        let i = i as usize;
        if i < int.len() {
            char::from(int.as_bytes()[i])
        } else {
            char::from(frac.as_bytes()[i - int.len()])
        }
    };
    if point <= 0 {
        out.push_str("0.");
        out.extend(std::iter::repeat_n('0', (-point) as usize));
        out.extend((0..digits_len).map(digit));
    } else if point >= digits_len {
        out.extend((0..digits_len).map(digit));
        out.extend(std::iter::repeat_n('0', (point - digits_len) as usize));
    } else {
        out.extend((0..point).map(digit));
        out.push('.');
        out.extend((point..digits_len).map(digit));
    }
}

/// Whether the exact decimal expansion of `v` may have 18 significant
/// digits or fewer while its shortest form is shorter (where ryu and `{}`
/// can break a tie differently). With `v = m 2^e`, `m` odd: for `e < 0` the
/// expansion is `m 5^-e` over a power of ten, at least `5^27 > 10^18` past
/// `-e = 26`; for `e >= 0` it is an integer, written in full (its shortest
/// form is itself) below `2^53`. Kept wide: `-e <= 30` or `|v| >= 1e15`
/// (zero included), rare for joint values.
fn tie_possible(v: f64) -> bool {
    let bits = v.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i64;
    let fraction = bits & ((1 << 52) - 1);
    let (m, e) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1 << 52), biased - 1075)
    };
    if m == 0 {
        return true;
    }
    let e = e + i64::from(m.trailing_zeros());
    if e >= 0 { v.abs() >= 1e15 } else { -e <= 30 }
}

pub(crate) fn run(args: &Args) -> Result<CommandOutcome, Failure> {
    let robot = load_robot(&args.robot)?;
    let seed = args
        .seed_q
        .as_deref()
        .map(|text| parse_q(&robot, "--seed-q", text))
        .transpose()?;
    if let Some(given) = &seed
        && let Some(outside) = outside_limits(&robot, given)
    {
        // The solver clamps the seed into the limits.
        eprintln!(
            "warning: --seed-q: {}; it is clamped to {}",
            outside.text,
            short(outside.nearest)
        );
    }
    let seed = seed.map(|given| given.q);
    let columns: &'static [&'static str] = if args.position_only {
        &["x", "y"]
    } else {
        &["x", "y", "phi_deg"]
    };
    let replayable = spool::Replayable::new(&args.targets)?;
    let mut header = String::from("status");
    for i in 1..=robot.dof() {
        header.push_str(&format!(",q{i}"));
    }
    header.push('\n');
    // Seeded rows (`--seed-q`, `--continuous`) get the nearest solution
    // found (`SeedPolicy::Nearest`, docs/formats.md); unseeded rows are
    // solved as by `Solver::new`.
    let options = planar_ik_projection::IkOptions {
        seed_policy: planar_ik_projection::SeedPolicy::Nearest,
        ..planar_ik_projection::IkOptions::default()
    };
    let job = Job {
        solver: Solver::with_options(&robot, options),
        robot,
        seed,
        columns,
        header,
        shown: &args.targets,
        out: args.out.out.as_deref(),
    };
    let path = &replayable.path;
    if args.continuous || !chunks::run(&job, path, Sink::open(job.out)?, chunks::Sizes::default())?
    {
        serial::run(&job, path, args.continuous, Sink::open(job.out)?)?;
    }
    // Everything is written already.
    Ok(CommandOutcome::written())
}

#[cfg(test)]
mod tests;
