#![allow(missing_docs, clippy::unwrap_used)]
//! Success rates of the paper's method alone and of the full solver on
//! FK-made targets for every robot in `configs/robots/`, with the stage
//! that solved each target (projection, repair, search, fallback) and how
//! often the Newton polish was needed:
//! `cargo run --release -p planar-ik-projection --example rates [N [ROBOT]]`.

use std::time::Instant;

use planar_ik_projection::{IkOptions, IkStage, Outcome, Solver, Target};
use planar_kinematics::Robot;

fn main() {
    let only: Option<String> = std::env::args().nth(2);
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(10_000);
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/robots");
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    paths.sort();
    for path in paths {
        let robot = Robot::load(&path).unwrap();
        if only.as_deref().is_some_and(|o| o != robot.name()) {
            continue;
        }
        for (label, options) in [
            ("paper", IkOptions::paper()),
            ("full", IkOptions::default()),
        ] {
            let solver = Solver::with_options(&robot, options);
            for pose in [true, false] {
                let qs = robot.sample_seeded(42, n);
                let (mut ok, mut unreachable, mut failed, mut polished) = (0, 0, 0, 0);
                let mut max_correction = 0.0f64;
                let mut attempts = 0u64;
                let mut stages = [0usize; 5];
                let started = Instant::now();
                for q in &qs {
                    let end = robot.fk(q);
                    let target = if pose {
                        Target::Pose {
                            position: end.translation,
                            phi: end.angle,
                        }
                    } else {
                        Target::Position(end.translation)
                    };
                    match solver.solve(&target) {
                        Outcome::Solved(s) => {
                            ok += 1;
                            polished += s.polished as usize;
                            attempts += u64::from(s.attempts);
                            max_correction = f64::max(max_correction, s.correction);
                            stages[match s.stage {
                                IkStage::Projection => 0,
                                IkStage::Repair => 1,
                                IkStage::Search => 2,
                                IkStage::Fallback => 3,
                                IkStage::Exhaustive => 4,
                            }] += 1;
                        }
                        Outcome::Unreachable(_) => unreachable += 1,
                        Outcome::Failed => failed += 1,
                    }
                }
                let us = started.elapsed().as_secs_f64() * 1e6 / n as f64;
                println!(
                    "{:<14} {:<5} {:<8} ok {:>8.4}%  unreachable {:>5} failed {:>5}  stages {:?} polished {} (max correction {:.1e}) attempts {:.3}/target mean {:.2} us",
                    robot.name(),
                    label,
                    if pose { "pose" } else { "position" },
                    100.0 * ok as f64 / n as f64,
                    unreachable,
                    failed,
                    stages,
                    polished,
                    max_correction,
                    attempts as f64 / n as f64,
                    us
                );
            }
        }
    }
}
