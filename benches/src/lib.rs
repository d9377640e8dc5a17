//! Shared set-up for the criterion benchmarks in `benches/benches/` (the
//! robot files of `configs/robots/`, the seeded target sets, the solvers
//! compared side by side) and the report that `cargo xtask bench` writes to
//! `docs/benchmarks.md`.
//!
//! # Example
//! ```
//! // The seeded targets every solver gets: FK of uniform joint vectors.
//! let robot = planar_benches::robot("paper-5dof");
//! let targets = planar_benches::targets(&robot, true, 10);
//! assert_eq!(targets.len(), 10);
//! assert_eq!(targets, planar_benches::targets(&robot, true, 10));
//! ```

pub mod box_targets;
pub mod collision;
pub mod ik_stages;
pub mod planner;

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use planar_ik_projection::ccd::{CcdOptions, ccd_solve};
use planar_ik_projection::{DlsOptions, IkOptions, Outcome, Solver, Target, dls_solve};
use planar_kinematics::Robot;

pub mod k_peer;
pub mod workspace;

use k_peer::KPeer;

/// The workspace's `configs/` directory.
pub fn configs_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("configs")
}

/// Loads `configs/robots/NAME.toml`.
///
/// # Panics
/// If the file is missing or invalid: the benchmarks run on the project's
/// own, tested configs.
pub fn robot(name: &str) -> Robot {
    let path = configs_dir().join("robots").join(format!("{name}.toml"));
    match Robot::load(&path) {
        Ok(robot) => robot,
        Err(e) => panic!("benchmark robot: {e}"),
    }
}

/// The `.toml` files of `configs/<kind>/` (`robots` or `scenes`), sorted.
pub fn config_files(kind: &str) -> Vec<PathBuf> {
    let dir = configs_dir().join(kind);
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map(|entries| entries.flatten().map(|e| e.path()).collect())
        .unwrap_or_default();
    paths.retain(|p| p.extension().is_some_and(|e| e == "toml"));
    paths.sort();
    paths
}

/// Every robot in `configs/robots/`, sorted by file name.
pub fn all_robots() -> Vec<Robot> {
    config_files("robots")
        .iter()
        .map(|p| match Robot::load(p) {
            Ok(r) => r,
            Err(e) => panic!("benchmark robot: {e}"),
        })
        .collect()
}

/// The seeded target set of a robot: FK of `count` uniform within-limit
/// joint vectors (seed 42), as pose or position targets.
pub fn targets(robot: &Robot, pose: bool, count: usize) -> Vec<Target> {
    robot
        .sample_seeded(42, count)
        .iter()
        .map(|q| {
            let end = robot.fk(q);
            if pose {
                Target::Pose {
                    position: end.translation,
                    phi: end.angle,
                }
            } else {
                Target::Position(end.translation)
            }
        })
        .collect()
}

/// The solvers compared side by side.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Peer {
    /// The full projection solver (paper method, search, fallback).
    Ours,
    /// The paper's method alone (one projection attempt).
    Paper,
    /// Damped least squares with limits and random restarts (the baseline).
    Dls,
    /// Cyclic coordinate descent with limits and restarts.
    Ccd,
    /// The `k` crate's (openrr) Jacobian IK solver with random restarts.
    K,
}

impl Peer {
    /// All peers, in table order.
    pub const ALL: [Peer; 5] = [Peer::Ours, Peer::Paper, Peer::Dls, Peer::Ccd, Peer::K];

    /// Short name for tables and benchmark ids.
    pub fn name(self) -> &'static str {
        match self {
            Peer::Ours => "ours",
            Peer::Paper => "paper-only",
            Peer::Dls => "dls",
            Peer::Ccd => "ccd",
            Peer::K => "k",
        }
    }
}

/// A prepared solver of one kind for one robot.
pub struct Prepared {
    robot: Robot,
    peer: Peer,
    solver: Solver,
    k: Option<KPeer>,
}

impl Prepared {
    /// Prepares `peer` for `robot` (builds the projection solver once).
    pub fn new(robot: &Robot, peer: Peer) -> Prepared {
        let options = if peer == Peer::Paper {
            IkOptions::paper()
        } else {
            IkOptions::default()
        };
        Prepared {
            robot: robot.clone(),
            peer,
            solver: Solver::with_options(robot, options),
            k: (peer == Peer::K).then(|| KPeer::new(robot)),
        }
    }

    /// Solves one target; the joint vector if solved.
    pub fn solve(&self, target: &Target) -> Option<Vec<f64>> {
        match self.peer {
            Peer::Ours | Peer::Paper => match self.solver.solve(target) {
                Outcome::Solved(s) => Some(s.q),
                _ => None,
            },
            Peer::Dls => dls_solve(&self.robot, target, None, &DlsOptions::default()),
            Peer::Ccd => ccd_solve(&self.robot, target, &CcdOptions::default()),
            Peer::K => self
                .k
                .as_ref()
                .and_then(|k| k.solve(target, |q| self.verify(target, q))),
        }
    }

    /// Whether `q` meets `target` (1e-6 in position and 1e-6 degrees) within
    /// the limits: the check every peer's answers pass.
    pub fn verify(&self, target: &Target, q: &[f64]) -> bool {
        let errors = self.solver.errors(target, q);
        let (pe, oe) = (errors.position, errors.orientation);
        self.robot.within_limits(q, 1e-12) && pe <= 1e-6 && oe <= 1e-6f64.to_radians()
    }
}

/// One row of the IK table.
struct Row {
    success: f64,
    median_us: f64,
    mean_us: f64,
}

fn measure(prepared: &Prepared, targets: &[Target]) -> Row {
    let mut times = Vec::with_capacity(targets.len());
    let mut solved = 0usize;
    let started = Instant::now();
    for t in targets {
        let t0 = Instant::now();
        let answer = prepared.solve(t);
        times.push(t0.elapsed().as_secs_f64() * 1e6);
        if let Some(q) = answer {
            assert!(
                prepared.verify(t, &q),
                "{} returned a wrong answer",
                prepared.peer.name()
            );
            solved += 1;
        }
    }
    let total = started.elapsed().as_secs_f64() * 1e6;
    times.sort_by(f64::total_cmp);
    Row {
        success: 100.0 * solved as f64 / targets.len() as f64,
        median_us: times[times.len() / 2],
        mean_us: total / targets.len() as f64,
    }
}

/// Targets per robot and mode in the report.
pub const REPORT_TARGETS: usize = 2000;

/// The markdown report: success rate and time per solve for every robot x
/// mode x solver on the same seeded targets, with ratios to DLS.
pub fn report() -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# Benchmarks\n\n\
         Regenerated by `cargo xtask bench` (criterion benches, then\n\
         `cargo run --release -p planar-benches --bin bench-report`). One run, one\n\
         core, the same seeded targets for every solver; wall-clock numbers on a\n\
         shared machine are noisy, so read the ratios. Every answer of every solver\n\
         is re-checked by FK and the limits before it counts.\n\n\
         ## Inverse kinematics\n\n\
         {REPORT_TARGETS} targets per robot and mode: FK of uniform within-limit joint\n\
         vectors (seed 42). `ours` is the full solver, `paper-only` the paper's\n\
         method alone (one projection attempt), `dls` damped least squares with\n\
         limits and up to 100 random restarts (the baseline), `ccd` cyclic\n\
         coordinate descent with limits and up to 20 restarts, `k` the Jacobian\n\
         solver of the `k` crate (openrr) on the equivalent 3D chain, 30 Newton\n\
         steps from the limit midpoint and from each of up to 100 random\n\
         restarts. Speed-up = DLS mean time / solver mean time (throughput ratio).\n"
    );
    let _ = writeln!(
        out,
        "| robot | mode | solver | success % | median us | mean us | speed-up vs DLS |\n\
         |---|---|---|---:|---:|---:|---:|"
    );
    for robot in all_robots() {
        for pose in [true, false] {
            let targets = targets(&robot, pose, REPORT_TARGETS);
            let rows: Vec<(Peer, Row)> = Peer::ALL
                .iter()
                .map(|&peer| (peer, measure(&Prepared::new(&robot, peer), &targets)))
                .collect();
            let dls_mean = rows
                .iter()
                .find(|(p, _)| *p == Peer::Dls)
                .map_or(f64::NAN, |(_, r)| r.mean_us);
            for (peer, row) in &rows {
                let ratio = dls_mean / row.mean_us;
                // Two decimals below 1, so a slower solver does not read 0.0x.
                let digits = if ratio < 1.0 { 2 } else { 1 };
                let _ = writeln!(
                    out,
                    "| {} | {} | {} | {:.2} | {:.2} | {:.2} | {ratio:.digits$}x |",
                    robot.name(),
                    if pose { "pose" } else { "position" },
                    peer.name(),
                    row.success,
                    row.median_us,
                    row.mean_us,
                );
            }
            eprintln!(
                "bench-report: {} {}",
                robot.name(),
                if pose { "pose" } else { "position" }
            );
        }
    }
    out.push_str(&ik_stages::report());
    out.push_str(&box_targets::report());
    collision_report(&mut out);
    workspace::workspace_report(&mut out);
    out.push_str(&planner::report());
    out
}

/// Median over 7 runs of the time per item (microseconds) of `f` run over
/// `n` items, each run at least 20 ms long.
fn time_per_item(n: usize, mut f: impl FnMut()) -> f64 {
    let mut runs = Vec::with_capacity(7);
    for _ in 0..7 {
        let started = Instant::now();
        let mut reps = 0usize;
        while started.elapsed().as_secs_f64() < 0.02 || reps == 0 {
            f();
            reps += 1;
        }
        runs.push(started.elapsed().as_secs_f64() * 1e6 / (reps * n.max(1)) as f64);
    }
    runs.sort_by(f64::total_cmp);
    runs[runs.len() / 2]
}

/// The collision table: configuration and motion checks, the broad phase
/// beside brute force (after checking they agree).
fn collision_report(out: &mut String) {
    use planar_collision::{BroadPhase, CollisionChecker};
    use std::hint::black_box;
    let _ = writeln!(
        out,
        "\n## Collision checks\n\n\
         Configuration checks (`is_free`) on 256 seeded joint vectors and\n\
         certified motion checks (`check_motion`) on 32 short free motions, time\n\
         per check, with the BVH broad phase and with brute force over every\n\
         edge (the two agree on every answer first). The paper robot's\n\
         1-obstacle scene is `configs/scenes/paper.toml`; the others are\n\
         generated star polygons (`planar_benches::collision`), k = 1. Targets:\n\
         under 1 us per configuration check on the paper scene, the broad phase\n\
         at least 10x brute force at 100 obstacles.\n\n\
         | robot | obstacles x edges | config bvh us | config brute us | speed-up | motion bvh us | motion brute us | speed-up |\n\
         |---|---|---:|---:|---:|---:|---:|---:|"
    );
    for name in ["paper-5dof", "snake-12"] {
        for count in collision::COUNTS {
            let bvh = collision::checker(name, count);
            let brute = bvh.clone().with_broad_phase(BroadPhase::BruteForce);
            let (qs, pairs) = collision::samples(&bvh);
            for q in &qs {
                assert_eq!(bvh.check(q), brute.check(q), "the broad phase agrees");
            }
            for (qa, qb) in &pairs {
                assert_eq!(bvh.check_motion(qa, qb), brute.check_motion(qa, qb));
            }
            let config = |ch: &CollisionChecker| {
                time_per_item(qs.len(), || {
                    for q in &qs {
                        black_box(ch.is_free(black_box(q)));
                    }
                })
            };
            let motion = |ch: &CollisionChecker| {
                time_per_item(pairs.len(), || {
                    for (qa, qb) in &pairs {
                        black_box(ch.check_motion(black_box(qa), black_box(qb)));
                    }
                })
            };
            let (cb, cf) = (config(&bvh), config(&brute));
            let (mb, mf) = (motion(&bvh), motion(&brute));
            let _ = writeln!(
                out,
                "| {name} | {count} x {} | {cb:.3} | {cf:.3} | {:.1}x | {mb:.2} | {mf:.2} | {:.1}x |",
                bvh.edge_count(),
                cf / cb,
                mf / mb
            );
            eprintln!("bench-report: collision {name} {count}");
        }
    }
}
