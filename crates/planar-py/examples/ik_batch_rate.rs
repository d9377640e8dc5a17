//! The Rust library's own batch IK rate, the reference of the Python
//! binding's (`benches/scripts/python_rates.py`): the targets of a raw
//! little-endian float64 file of (N, 3) poses [x, y, phi] solved with
//! `Solver::solve_reusing` in chunks of 2048 rows over rayon's pool, the
//! joint vectors and status codes written into output arrays, as
//! `planar.IkSolver.solve` does, with the same build (this crate's release
//! profile).
//!
//! ```text
//! cargo run --release --example ik_batch_rate --manifest-path crates/planar-py/Cargo.toml -- ROBOT.toml TARGETS.f64 [REPEATS]
//! ```
//!
//! Prints the best of REPEATS (default 3) runs in targets per second of
//! wall time and per second of CPU time (the process's user and system
//! time, from /proc/self/stat on Linux: less sensitive to a loaded
//! machine), and the number solved.

use std::time::Instant;

use planar_geometry::DVec2;
use planar_ik_projection::{Outcome, Solver, Target};
use planar_kinematics::Robot;
use rayon::prelude::*;

const CHUNK: usize = 2048;

/// The process's CPU time (user + system), seconds, where /proc tells it.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command's closing parenthesis; utime and stime are
    // the 14th and 15th fields of the whole line, in clock ticks (100/s).
    let rest = stat.rsplit_once(')')?.1;
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = fields.get(11)?.parse::<f64>().ok()? + fields.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().collect();
    let [_, robot, targets, rest @ ..] = args.as_slice() else {
        return Err("usage: ik_batch_rate ROBOT.toml TARGETS.f64 [REPEATS]".into());
    };
    let robot = Robot::load(robot).map_err(|e| e.to_string())?;
    let bytes = std::fs::read(targets).map_err(|e| format!("{targets}: {e}"))?;
    let data: Vec<f64> = bytes
        .chunks_exact(8)
        .map(|b| f64::from_le_bytes(b.try_into().unwrap_or_default()))
        .collect();
    let repeats: usize = rest.first().and_then(|r| r.parse().ok()).unwrap_or(3);
    let rows = data.len() / 3;
    let n = robot.dof();
    let solver = Solver::new(&robot);
    let mut best = f64::INFINITY;
    let mut best_cpu = f64::INFINITY;
    let mut solved = 0;
    for _ in 0..repeats {
        let mut status = vec![0u8; rows];
        let mut q = vec![0.0f64; rows * n];
        let start = Instant::now();
        let cpu_start = cpu_seconds();
        status
            .par_chunks_mut(CHUNK)
            .zip(q.par_chunks_mut(CHUNK * n))
            .enumerate()
            .for_each(|(k, (status, q))| {
                let mut buffer = Vec::with_capacity(n);
                for (i, s) in status.iter_mut().enumerate() {
                    let row = k * CHUNK + i;
                    let t = &data[row * 3..row * 3 + 3];
                    let target = Target::Pose {
                        position: DVec2::new(t[0], t[1]),
                        phi: t[2],
                    };
                    let out = &mut q[i * n..(i + 1) * n];
                    match solver.solve_reusing(&target, None, std::mem::take(&mut buffer)) {
                        Outcome::Solved(sol) => {
                            out.copy_from_slice(&sol.q);
                            buffer = sol.q;
                            *s = 0;
                        }
                        Outcome::Unreachable(_) => {
                            out.fill(f64::NAN);
                            *s = 1;
                        }
                        Outcome::Failed => {
                            out.fill(f64::NAN);
                            *s = 2;
                        }
                    }
                }
            });
        best = best.min(start.elapsed().as_secs_f64());
        if let (Some(a), Some(b)) = (cpu_start, cpu_seconds()) {
            best_cpu = best_cpu.min(b - a);
        }
        solved = status.iter().filter(|&&s| s == 0).count();
    }
    println!(
        "rust batch: {rows} targets, {solved} solved, best of {repeats}: {:.4} s, {:.0} targets/s, {:.0} targets/cpu-s, {} threads",
        best,
        rows as f64 / best,
        rows as f64 / best_cpu,
        rayon::current_num_threads()
    );
    Ok(())
}
