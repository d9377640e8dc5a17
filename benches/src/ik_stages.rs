//! Where the IK's time goes, per robot and mode: how many targets each
//! stage of the solver answered (the paper's projection first, then a few
//! searched attempts, the repair, the rest of the search, the DLS fallback
//! and the exhaustive search), and
//! the mean, median and 99th percentile time per solve, one core. The
//! targets are FK of uniform within-limit joint vectors (seed 42), every
//! answer checked by FK.

use std::fmt::Write as _;
use std::time::Instant;

use planar_ik_projection::{IkStage, Outcome, Solver};

use crate::{all_robots, targets};

/// Targets per robot and mode.
pub const STAGE_TARGETS: usize = 20_000;

const STAGES: [IkStage; 5] = [
    IkStage::Projection,
    IkStage::Repair,
    IkStage::Search,
    IkStage::Fallback,
    IkStage::Exhaustive,
];

fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

/// The markdown table.
pub fn report() -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "\n## Inverse kinematics by stage\n\n\
         {STAGE_TARGETS} reachable targets per robot and mode (FK of uniform within-limit\n\
         joint vectors, seed 42), one core, every answer verified by FK. The stage\n\
         columns count the targets each stage answered (the projection's first\n\
         attempts include, for pose targets, three with the second peel); a\n\
         target the projection misses goes to eight searched attempts, the\n\
         repair, the rest of the\n\
         search (both counted as search), the DLS fallback and, where the chain\n\
         has no free choice, the exhaustive search. Times per solve in\n\
         microseconds (`cargo run --release -p planar-benches --bin bench-report --\n\
         --ik-stages`).\n\n\
         | robot | mode | projection | repair | search | fallback | exhaustive | not solved | mean us | median us | p99 us |\n\
         |---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    for robot in all_robots() {
        let solver = Solver::new(&robot);
        for pose in [true, false] {
            let set = targets(&robot, pose, STAGE_TARGETS);
            let mut counts = [0usize; STAGES.len()];
            let mut missed = 0usize;
            let mut times = Vec::with_capacity(set.len());
            let started = Instant::now();
            for t in &set {
                let t0 = Instant::now();
                let outcome = solver.solve(t);
                times.push(t0.elapsed().as_secs_f64() * 1e6);
                match outcome {
                    Outcome::Solved(s) => {
                        let errors = solver.errors(t, &s.q);
                        assert!(
                            errors.position <= 1e-6 && errors.orientation <= 1e-6f64.to_radians(),
                            "{}: a wrong answer",
                            robot.name()
                        );
                        if let Some(i) = STAGES.iter().position(|&st| st == s.stage) {
                            counts[i] += 1;
                        }
                    }
                    _ => missed += 1,
                }
            }
            let mean = started.elapsed().as_secs_f64() * 1e6 / set.len() as f64;
            times.sort_by(f64::total_cmp);
            let _ = write!(
                out,
                "| {} | {} |",
                robot.name(),
                if pose { "pose" } else { "position" }
            );
            for c in counts {
                let _ = write!(out, " {c} |");
            }
            let _ = writeln!(
                out,
                " {missed} | {mean:.2} | {:.2} | {:.2} |",
                quantile(&times, 0.5),
                quantile(&times, 0.99)
            );
        }
    }
    out
}
