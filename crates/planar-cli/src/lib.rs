//! `planar`: the command line of the planar workspace, as a library: the
//! binary's [`run`], and the pictures it draws ([`pictures`]) for other
//! front ends (the Python package) to share.
//!
//! Every subcommand reads the files it is given, writes its result to
//! standard output (or `--out FILE`) and diagnostics to standard error. Exit
//! codes follow `docs/formats.md`: 0 on success, 2 on invalid input (one line
//! on stderr naming the file and the field at fault, no partial output), 3
//! when the input is valid but the job has no answer.

mod check;
mod demo;
mod demo_plans;
mod figures;
mod fk;
mod ik;
mod input;
mod output;
pub mod pictures;
mod plan;
mod render;
mod render_animate;
mod render_plan;
mod render_workspace;
mod svg;
mod workspace;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Command-line interface of the planar manipulator toolkit.
#[derive(Debug, Parser)]
#[command(name = "planar", version, about, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Forward kinematics: the end pose and every joint centre at `--q`.
    Fk(fk::Args),
    /// Inverse kinematics of a batch of targets (CSV), streamed.
    Ik(ik::Args),
    /// The polar workspace (Section 3): reachable radius intervals on rays,
    /// with witnesses, as JSON.
    Workspace(workspace::Args),
    /// Validate a robot file or a scene file and summarise it (for a
    /// scene: the start's clearance).
    Check(check::Args),
    /// Draw a robot or a scene (obstacles, safety zones, the arm) as SVG.
    Render(render::Args),
    /// Plan an obstacle-avoiding, timed motion from a scene's start to its
    /// goal (Section 4), as JSON; exit 3 when there is no path.
    Plan(plan::Args),
    /// The paper reproduced on the embedded paper robot: Eq. (5) and Fig. 3,
    /// the workspace of Fig. 4, the plans of Figs. 8-11, as SVGs and a
    /// summary.md in `--out DIR` (default `out/`).
    Demo(demo::Args),
}

/// Why a command stopped: the exit code and the one line for stderr.
#[derive(Debug)]
pub(crate) struct Failure {
    code: u8,
    pub(crate) message: String,
}

impl Failure {
    /// Invalid input (exit 2).
    pub(crate) fn input(message: impl std::fmt::Display) -> Failure {
        Failure {
            code: 2,
            message: one_line(&message.to_string()),
        }
    }

    /// Stop without a message, successfully (the reader of a pipe closed it).
    pub(crate) fn quiet() -> Failure {
        Failure {
            code: 0,
            message: String::new(),
        }
    }

    /// An internal error (a bug: e.g. the planner's final certification
    /// refused its own motion): exit 1, outside the contract's 0, 2 and 3,
    /// so that no checker takes it for an answer.
    pub(crate) fn internal(message: impl std::fmt::Display) -> Failure {
        Failure {
            code: 1,
            message: one_line(&message.to_string()),
        }
    }

    /// An output that cannot be written (an unwritable `--out` path, a full
    /// disk): exit 2 like other bad input, since `docs/formats.md` knows only
    /// 0, 2 and 3.
    pub(crate) fn io(message: impl std::fmt::Display) -> Failure {
        Failure {
            code: 2,
            message: one_line(&message.to_string()),
        }
    }
}

/// `n` and the noun, plural unless n is 1: `1 joint`, `3 joints`.
pub(crate) fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

fn one_line(message: &str) -> String {
    message.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The `--out FILE` option every subcommand that prints a result takes.
#[derive(Debug, clap::Args)]
pub(crate) struct OutArg {
    /// Write the result to FILE instead of standard output.
    #[arg(long, value_name = "FILE")]
    pub(crate) out: Option<PathBuf>,
}

/// What a successful command hands back: its output (unless it streamed
/// it already) and exit code.
pub(crate) struct Outcome {
    pub(crate) text: Option<String>,
    pub(crate) code: u8,
}

impl Outcome {
    /// Success with `text` to write.
    pub(crate) fn ok(text: String) -> Outcome {
        Outcome {
            text: Some(text),
            code: 0,
        }
    }

    /// Success; the command wrote its output itself.
    pub(crate) fn written() -> Outcome {
        Outcome {
            text: None,
            code: 0,
        }
    }
}

impl Command {
    /// Where the command writes its result (`None`: standard output) and
    /// the files it reads that the command line names.
    fn destination(&self) -> (Option<&Path>, Vec<&Path>) {
        match self {
            Command::Fk(a) => (a.out.out.as_deref(), vec![a.robot()]),
            Command::Ik(a) => (a.out.out.as_deref(), a.inputs()),
            Command::Workspace(a) => (a.out.out.as_deref(), a.inputs()),
            Command::Check(a) => (a.out.out.as_deref(), vec![a.file()]),
            Command::Render(a) => (a.output(), a.inputs()),
            Command::Plan(a) => (a.out.out.as_deref(), vec![a.scene()]),
            Command::Demo(_) => (None, Vec::new()),
        }
    }
}

/// Before anything is read: refuses an output file that is an input, and a
/// closed standard output the result would go to.
fn guard_destination(command: &Command) -> Result<(), Failure> {
    let (out, inputs) = command.destination();
    output::refuse_overwriting_inputs(out, &inputs)?;
    if out.is_none() && !matches!(command, Command::Demo(_)) {
        output::check_stdout()?;
    }
    Ok(())
}

/// The `planar` command: parses the process's arguments, runs the
/// subcommand and returns its exit code (`docs/formats.md`). The binary's
/// `main` is this; it prints to standard output and standard error.
pub fn run() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                eprintln!("error: a subcommand is required (see `planar --help`)");
                return ExitCode::from(2);
            }
            // clap's message runs until the first blank line (then usage):
            // keep that part, on one line.
            let rendered = e.to_string();
            let message: Vec<&str> = rendered
                .lines()
                .take_while(|line| !line.trim().is_empty())
                .map(str::trim)
                .collect();
            eprintln!("{} (see `planar --help`)", message.join(" "));
            return ExitCode::from(2);
        }
    };
    // Every command stops at once on SIGINT and SIGTERM, removing its
    // temporary files, even where they were inherited ignored.
    output::install_signal_cleanup();
    if let Err(failure) = guard_destination(&cli.command) {
        eprintln!("error: {}", failure.message);
        return ExitCode::from(failure.code);
    }
    let (result, out) = match &cli.command {
        Command::Fk(args) => (fk::run(args), args.out.out.as_deref()),
        Command::Check(args) => (check::run(args), args.out.out.as_deref()),
        Command::Ik(args) => (ik::run(args), args.out.out.as_deref()),
        Command::Workspace(args) => (workspace::run(args), args.out.out.as_deref()),
        Command::Demo(args) => (demo::run(args), None),
        Command::Render(args) => (render::run(args), args.output()),
        Command::Plan(args) => (plan::run(args), args.out.out.as_deref()),
    };
    match result.and_then(|outcome| output::emit(out, outcome)) {
        Ok(code) => ExitCode::from(code),
        Err(failure) => {
            if !failure.message.is_empty() {
                eprintln!("error: {}", failure.message);
            }
            ExitCode::from(failure.code)
        }
    }
}
