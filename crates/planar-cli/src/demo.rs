//! `planar demo [--out DIR]`: the paper's worked examples, end to end, on
//! the embedded paper robot.
//!
//! It solves Eq. (5) by vector projection and shows that the paper's own
//! Table 2 misses it (Fig. 3), computes the polar workspace (Fig. 4), and
//! plans the obstacle avoidance of Figs. 8-11. Each result is written to
//! DIR (default `out/`) as an SVG picture, with `summary.md` holding the
//! numbers; the summary also goes to standard output and progress to
//! standard error.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use planar_geometry::{DVec2, wrap_angle};
use planar_ik_projection::{IkOptions, Outcome as IkOutcome, Solver, Target};
use planar_kinematics::{Robot, paper_robot};
use planar_workspace::{Interval, Workspace, WorkspaceOptions, area};

use crate::output::fixed;
use crate::{Failure, Outcome};

/// Arguments of `planar demo`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    /// Directory for the pictures and `summary.md` (created if missing).
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub(crate) out: PathBuf,
}

/// The target pose of Eq. (5): x, y (cm), phi (degrees). The matrix's
/// rotation block [[0.866, 0.5], [-0.5, 0.866]] is a rotation by -30 degrees.
pub(crate) const EQ5_TARGET: [f64; 3] = [81.2017, 88.6496, -30.0];

/// The paper's Table 2 solution, degrees.
pub(crate) const TABLE2_DEG: [f64; 5] = [47.51, 23.56, -46.29, -72.82, -1.97];

/// Writes `text` to `dir/name`, naming the file on failure.
fn write(dir: &Path, name: &str, text: &str) -> Result<(), Failure> {
    crate::output::write_file(&dir.join(name), text)
}

/// Progress on standard error.
fn step(start: Instant, what: &str) {
    eprintln!("demo: [{:5.2} s] {what}", start.elapsed().as_secs_f64());
}

fn degrees(robot: &Robot, q: &[f64]) -> String {
    robot
        .q_to_file_units(q)
        .iter()
        .map(|v| fixed(*v, 4))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Section 2: Eq. (5), Table 2 and Fig. 3.
fn inverse_kinematics(robot: &Robot, dir: &Path, md: &mut String) -> Result<(), Failure> {
    let [tx, ty, tphi] = EQ5_TARGET;
    let position = DVec2::new(tx, ty);
    let phi = tphi.to_radians();
    let target = Target::Pose { position, phi };
    let _ = writeln!(md, "## Inverse kinematics, Eq. (5) (Section 2, Fig. 3)\n");
    let _ = writeln!(
        md,
        "Robot `{}` (Table 1): links {} cm; limits {} deg.\n",
        robot.name(),
        robot
            .joints()
            .iter()
            .map(|j| fixed(j.max_h(), 0))
            .collect::<Vec<_>>()
            .join(", "),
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
    let _ = writeln!(
        md,
        "Target, Eq. (5): x = {tx}, y = {ty}, phi = {tphi} deg.\n"
    );
    let table2 = robot
        .q_from_file_units(&TABLE2_DEG)
        .map_err(|e| Failure::io(format!("embedded Table 2 angles: {e}")))?;
    let end = robot.fk(&table2);
    let table2_phi = wrap_angle(end.angle).to_degrees();
    let _ = writeln!(
        md,
        "- Table 2 angles (deg): {}",
        TABLE2_DEG.map(|v| v.to_string()).join(", ")
    );
    let _ = writeln!(
        md,
        "- FK of Table 2: x = {}, y = {}, phi = {} deg",
        fixed(end.translation.x, 4),
        fixed(end.translation.y, 4),
        fixed(table2_phi, 4)
    );
    let _ = writeln!(
        md,
        "- Table 2 misses Eq. (5) by {} cm in position and {} deg in orientation: \
         the paper's printed solution does not reach its own target.",
        fixed(end.translation.distance(position), 4),
        fixed((table2_phi - tphi).abs(), 4)
    );
    let paper = Solver::with_options(robot, IkOptions::paper());
    match paper.solve(&target) {
        IkOutcome::Solved(s) => {
            let _ = writeln!(
                md,
                "- The paper's method alone solves it: q = [{}] deg, error {:.1e} cm.",
                degrees(robot, &s.q),
                s.position_error
            );
        }
        IkOutcome::Unreachable(why) => {
            let _ = writeln!(md, "- The paper's method alone: unreachable ({why}).");
        }
        IkOutcome::Failed => {
            let _ = writeln!(
                md,
                "- The paper's method alone, with its literal choices (lambda = 1, the \
                 stretched sub-chain, one attempt), does not solve it."
            );
        }
    }
    let solved = match Solver::new(robot).solve(&target) {
        IkOutcome::Solved(s) => s,
        other => {
            return Err(Failure::io(format!(
                "the embedded Eq. (5) target was not solved: {other:?}"
            )));
        }
    };
    let got = robot.fk(&solved.q);
    let _ = writeln!(
        md,
        "- Our solver (stage {:?}; `Projection` is the paper's projection, first \
         attempt, with our default lambda = 0.6): q = [{}] deg; FK gives x = {}, y = {}, phi = {} deg \
         (position error {:.1e} cm, orientation error {:.1e} deg).",
        solved.stage,
        degrees(robot, &solved.q),
        fixed(got.translation.x, 6),
        fixed(got.translation.y, 6),
        fixed(wrap_angle(got.angle).to_degrees(), 6),
        solved.position_error,
        solved.orientation_error.to_degrees()
    );
    let _ = writeln!(md, "\n![Fig. 3](fig3-ik.svg)\n");
    let svg = crate::figures::ik_process(robot, &solved.q, &table2, (position, phi));
    write(dir, "fig3-ik.svg", &svg)
}

/// Section 3: the polar workspace of Fig. 4.
fn workspace(robot: &Robot, dir: &Path, md: &mut String) -> Result<(), Failure> {
    let ws = Workspace::new(robot, None, WorkspaceOptions::default());
    let rays = 360;
    let t = Instant::now();
    let intervals: Vec<Vec<Interval>> = (0..rays)
        .map(|k| ws.ray(std::f64::consts::TAU * k as f64 / rays as f64))
        .collect();
    let took = t.elapsed();
    let _ = writeln!(md, "## Polar workspace (Section 3, Fig. 4)\n");
    let _ = writeln!(
        md,
        "{rays} rays by the exact method in {:.1} ms (one core); area {} cm^2.\n",
        took.as_secs_f64() * 1e3,
        fixed(area(&intervals), 1)
    );
    let _ = writeln!(md, "| ray (deg) | reachable radii (cm) |\n|---:|---|");
    for k in (0..rays).step_by(30) {
        let list: Vec<String> = intervals[k]
            .iter()
            .map(|i| format!("[{}, {}]", fixed(i.r[0], 6), fixed(i.r[1], 6)))
            .collect();
        let shown = if list.is_empty() {
            "none".to_string()
        } else {
            list.join(" U ")
        };
        let _ = writeln!(md, "| {k} | {shown} |");
    }
    let _ = writeln!(md, "\n![Fig. 4](fig4-workspace.svg)\n");
    let svg = crate::render::robot_workspace_svg(
        robot,
        &robot.mid_configuration(),
        720,
        "Fig. 4 redrawn: polar workspace of the paper robot",
    );
    write(dir, "fig4-workspace.svg", &svg)
}

pub(crate) fn run(args: &Args) -> Result<Outcome, Failure> {
    let start = Instant::now();
    let dir = args.out.as_path();
    std::fs::create_dir_all(dir)
        .map_err(|e| Failure::io(format!("{}: cannot create directory: {e}", dir.display())))?;
    let robot = paper_robot();
    let mut md = String::new();
    let _ = writeln!(md, "# planar demo: the paper, reproduced\n");
    step(start, "inverse kinematics of Eq. (5)");
    inverse_kinematics(&robot, dir, &mut md)?;
    step(start, "polar workspace");
    workspace(&robot, dir, &mut md)?;
    step(start, "obstacle avoidance");
    crate::demo_plans::plans(&robot, dir, &mut md)?;
    let _ = writeln!(
        md,
        "Finished in {:.2} s. Pictures in `{}`.",
        start.elapsed().as_secs_f64(),
        dir.display()
    );
    write(dir, "summary.md", &md)?;
    step(start, "done");
    Ok(Outcome::ok(md))
}
