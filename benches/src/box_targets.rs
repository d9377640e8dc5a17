//! Box targets, as a new user gives them: positions uniform in the square
//! [-reach, reach]^2 about the base (reach: the robot's maximum reach),
//! orientations uniform in (-pi, pi] (seed 21). Most are out of reach, and
//! each must be decided: `ok` with an FK-verified answer or `unreachable`
//! with a proof (issue 21). The table counts each class and times it per
//! solve, one core, the solver prepared first (`Solver::prepare_proofs`:
//! the boundary curves and span proofs it would build on first need).

use std::fmt::Write as _;
use std::time::Instant;

use planar_geometry::DVec2;
use planar_ik_projection::{Outcome, Solver, Target};
use planar_kinematics::{Robot, seeded_rng};
use rand::RngExt;

use crate::all_robots;

/// Box targets per robot and mode in the report.
pub const BOX_TARGETS: usize = 20_000;

/// `count` box targets of `robot` (seed `seed`): positions uniform in the
/// square of half-side the maximum reach about the base, and for pose
/// targets orientations uniform in [-pi, pi).
pub fn box_targets(robot: &Robot, pose: bool, count: usize, seed: u64) -> Vec<Target> {
    let reach = robot.max_reach();
    let base = robot.base().translation;
    let mut rng = seeded_rng(seed);
    (0..count)
        .map(|_| {
            let x = rng.random_range(-reach..reach);
            let y = rng.random_range(-reach..reach);
            let position = base + DVec2::new(x, y);
            if pose {
                let phi = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
                Target::Pose { position, phi }
            } else {
                Target::Position(position)
            }
        })
        .collect()
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

/// One class's cell: mean / median / p99 microseconds, or a dash.
fn cell(times: &mut [f64]) -> String {
    if times.is_empty() {
        return "-".into();
    }
    times.sort_by(f64::total_cmp);
    let mean = times.iter().sum::<f64>() / times.len() as f64;
    format!(
        "{mean:.2} / {:.2} / {:.1}",
        quantile(times, 0.5),
        quantile(times, 0.99)
    )
}

/// The markdown table over every robot of `configs/robots/` and both modes,
/// `count` targets each.
pub fn report_with(count: usize) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "\n## Inverse kinematics on box targets\n\n\
         {count} targets per robot and mode: positions uniform in [-reach, reach]^2\n\
         about the base, orientations uniform (seed 21). Each is decided: `ok`\n\
         (verified by FK) or `unreachable` (a proof: the bounds, the exact\n\
         boundary curves of the workspace at the target's orientation, or the\n\
         exhaustive search of the joint box); `failed` only where a budget ran\n\
         out. Times per solve in microseconds, mean / median / 99th percentile\n\
         per class, one core, after `Solver::prepare_proofs`, whose one-time\n\
         cost is the last column (`cargo run --release -p planar-benches --bin\n\
         bench-report -- --box-targets`).\n\n\
         | robot | mode | ok | unreachable | failed | ok us | unreachable us | failed us | mean us | set-up ms |\n\
         |---|---|---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    for robot in all_robots() {
        for pose in [true, false] {
            let started = Instant::now();
            let solver = Solver::new(&robot);
            solver.prepare_proofs();
            let setup_ms = started.elapsed().as_secs_f64() * 1e3;
            let targets = box_targets(&robot, pose, count, 21);
            let mut times: [Vec<f64>; 3] = Default::default();
            let all = Instant::now();
            for target in &targets {
                let t0 = Instant::now();
                let outcome = solver.solve(target);
                let us = t0.elapsed().as_secs_f64() * 1e6;
                let class = match outcome {
                    Outcome::Solved(s) => {
                        assert!(
                            robot.within_limits(&s.q, 0.0)
                                && solver
                                    .options()
                                    .tolerance
                                    .admits(solver.errors(target, &s.q)),
                            "a wrong answer"
                        );
                        0
                    }
                    Outcome::Unreachable(_) => 1,
                    Outcome::Failed => 2,
                };
                times[class].push(us);
            }
            let mean = all.elapsed().as_secs_f64() * 1e6 / count.max(1) as f64;
            let counts = times.each_ref().map(Vec::len);
            let [ok, unreachable, failed] = &mut times;
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {mean:.2} | {setup_ms:.1} |",
                robot.name(),
                if pose { "pose" } else { "position" },
                counts[0],
                counts[1],
                counts[2],
                cell(ok),
                cell(unreachable),
                cell(failed),
            );
            eprintln!(
                "bench-report: box {} {}",
                robot.name(),
                if pose { "pose" } else { "position" }
            );
        }
    }
    out
}

/// The table with [`BOX_TARGETS`] targets per robot and mode.
pub fn report() -> String {
    report_with(BOX_TARGETS)
}
