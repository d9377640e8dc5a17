#![allow(missing_docs, clippy::unwrap_used)]
//! Box targets: N targets uniform in the square [-reach, reach]^2 around the
//! base (phi uniform in pose mode) for every robot in `configs/robots/`,
//! with the count and the mean, median and 99th percentile time of each
//! outcome: `cargo run --release -p planar-ik-projection --example
//! box_targets [N [ROBOT]]`.

use std::time::Instant;

use planar_geometry::DVec2;
use planar_ik_projection::{Outcome, Solver, Target};
use planar_kinematics::Robot;
use rand::RngExt;

fn stats(times: &mut [f64]) -> String {
    if times.is_empty() {
        return "-".into();
    }
    times.sort_by(f64::total_cmp);
    let mean = times.iter().sum::<f64>() / times.len() as f64;
    let at = |p: f64| times[((times.len() - 1) as f64 * p).round() as usize];
    format!("{:.2}/{:.2}/{:.1}", mean, at(0.5), at(0.99))
}

/// CPU time of this thread so far, ns (Linux; 0 elsewhere): the means are
/// taken from it, so a loaded machine does not inflate them.
fn cpu_ns() -> u64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse().ok())
        .unwrap_or(0)
}

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(3_000);
    let only: Option<String> = std::env::args().nth(2);
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/robots");
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    paths.sort();
    println!(
        "robot mode: ok unreachable failed | mean/median/p99 us of ok, unreachable, failed | mean us all | set-up ms"
    );
    for path in paths {
        let robot = Robot::load(&path).unwrap();
        if only.as_deref().is_some_and(|o| o != robot.name()) {
            continue;
        }
        for pose in [true, false] {
            let mode = std::env::var("BOX_MODE").unwrap_or_default();
            if (mode == "pose" && !pose) || (mode == "position" && pose) {
                continue;
            }
            let started = Instant::now();
            let solver = Solver::new(&robot);
            solver.prepare_proofs();
            let setup = started.elapsed().as_secs_f64() * 1e3;
            let reach = robot.max_reach();
            let base = robot.base().translation;
            let mut rng = planar_kinematics::seeded_rng(21);
            let targets: Vec<Target> = (0..n)
                .map(|_| {
                    let p = base
                        + DVec2::new(
                            rng.random_range(-reach..reach),
                            rng.random_range(-reach..reach),
                        );
                    if pose {
                        Target::Pose {
                            position: p,
                            phi: rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
                        }
                    } else {
                        Target::Position(p)
                    }
                })
                .collect();
            let mut times = [Vec::new(), Vec::new(), Vec::new()];
            let mut groups: std::collections::BTreeMap<String, (usize, f64)> = Default::default();
            let all = Instant::now();
            for t in &targets {
                let t0 = Instant::now();
                let out = solver.solve(t);
                let us = t0.elapsed().as_secs_f64() * 1e6;
                let key = match &out {
                    Outcome::Solved(s) => format!("ok {:?}", s.stage),
                    Outcome::Unreachable(u) => format!(
                        "unreachable {}",
                        format!("{u:?}").split(' ').next().unwrap_or("")
                    ),
                    Outcome::Failed => "failed".into(),
                };
                if us > 2000.0 && std::env::var_os("BOX_SHOW_SLOW").is_some() {
                    eprintln!("slow {us:.0} us {key}: {t:?}");
                }
                let g = groups.entry(key).or_default();
                g.0 += 1;
                g.1 += us;
                let k = match out {
                    Outcome::Solved(_) => 0,
                    Outcome::Unreachable(_) => 1,
                    Outcome::Failed => {
                        if std::env::var_os("BOX_SHOW_FAILED").is_some() {
                            eprintln!("failed: {t:?}");
                        }
                        2
                    }
                };
                times[k].push(us);
            }
            let mean = all.elapsed().as_secs_f64() * 1e6 / n as f64;
            let counts = [times[0].len(), times[1].len(), times[2].len()];
            let [a, b, c] = &mut times;
            println!(
                "{:<26} {:<8} {:>6} {:>6} {:>6} | {} , {} , {} | {:.2} | {:.1}",
                robot.name(),
                if pose { "pose" } else { "position" },
                counts[0],
                counts[1],
                counts[2],
                stats(a),
                stats(b),
                stats(c),
                mean,
                setup
            );
            // CPU means per class: each class's targets solved again in
            // one batch.
            let mut cpu = Vec::new();
            for class in 0..3 {
                let batch: Vec<&Target> = targets
                    .iter()
                    .filter(|t| {
                        class
                            == match solver.solve(t) {
                                Outcome::Solved(_) => 0,
                                Outcome::Unreachable(_) => 1,
                                Outcome::Failed => 2,
                            }
                    })
                    .collect();
                let c0 = cpu_ns();
                for t in &batch {
                    std::hint::black_box(solver.solve(t));
                }
                let spent = (cpu_ns() - c0) as f64 * 1e-3;
                cpu.push((batch.len(), spent));
            }
            let total: f64 = cpu.iter().map(|c| c.1).sum();
            println!(
                "    cpu means us: ok {:.2}, unreachable {:.2}, failed {:.2}, all {:.2}",
                cpu[0].1 / cpu[0].0.max(1) as f64,
                cpu[1].1 / cpu[1].0.max(1) as f64,
                cpu[2].1 / cpu[2].0.max(1) as f64,
                total / n as f64
            );
            if std::env::var_os("BOX_GROUPS").is_some() {
                for (k, (c, t)) in &groups {
                    println!(
                        "    {k:<28} {c:>6}  mean {:.2} us  share of all {:.2} us",
                        t / *c as f64,
                        t / n as f64
                    );
                }
            }
        }
    }
}
