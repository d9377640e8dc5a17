//! Damped least squares (Levenberg–Marquardt) with joint limits: the final
//! Newton polish of the projection solver, its last-resort fallback, and the
//! numeric baseline it is compared with (random restarts until a budget, in
//! the style of KDL's NR_JL and TRAC-IK).
//!
//! Each step solves (J J^T + mu I) y = e and moves q by J^T y, then clamps q
//! into its limits; mu shrinks after a step that lowers the error and grows
//! after one that does not (which is undone). The orientation error is
//! weighted by a characteristic length (the maximum reach) so that radians
//! and lengths are commensurate.

use std::time::{Duration, Instant};

use planar_geometry::wrap_angle;
use planar_kinematics::{Robot, seeded_rng};

use crate::Target;
use crate::outcome::{SeedError, check_seed};

/// The characteristic length of `robot`: its maximum reach, or 1 for an
/// arm without length. Strokes are measured in it (so that a prismatic
/// joint moves as readily as a revolute one whatever the scale) and the
/// damping is relative to its square.
pub(crate) fn length_scale(robot: &Robot) -> f64 {
    let r = robot.max_reach();
    if r > 0.0 && r.is_finite() { r } else { 1.0 }
}

/// Residual of `q` against `target`: (dx, dy, weighted dphi), and the
/// unweighted (position, orientation) errors.
fn residual(robot: &Robot, target: &Target, q: &[f64], weight: f64) -> ([f64; 3], f64, f64) {
    let end = robot.fk(q);
    let (p, phi) = match *target {
        Target::Pose { position, phi } => (position, Some(phi)),
        Target::Position(position) => (position, None),
    };
    let d = p - end.translation;
    let dphi = phi.map_or(0.0, |phi| wrap_angle(phi - end.angle));
    ([d.x, d.y, weight * dphi], d.length(), dphi.abs())
}

/// Solves the 3 x 3 (or, with `rows = 2`, 2 x 2) symmetric positive
/// definite system `a y = e` by Cholesky.
#[allow(clippy::needless_range_loop)] // index-heavy Cholesky reads best with indices
fn solve_spd(a: [[f64; 3]; 3], e: [f64; 3], rows: usize) -> Option<[f64; 3]> {
    let mut l = [[0.0; 3]; 3];
    for i in 0..rows {
        for j in 0..=i {
            let mut s = a[i][j];
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            if i == j {
                if s <= 0.0 || !s.is_finite() {
                    return None;
                }
                l[i][i] = s.sqrt();
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    let mut y = [0.0; 3];
    for i in 0..rows {
        let mut s = e[i];
        for k in 0..i {
            s -= l[i][k] * y[k];
        }
        y[i] = s / l[i][i];
    }
    for i in (0..rows).rev() {
        let mut s = y[i];
        for k in i + 1..rows {
            s -= l[k][i] * y[k];
        }
        y[i] = s / l[i][i];
    }
    Some(y)
}

/// Runs limit-clamped Levenberg–Marquardt from `q` (modified in place) for
/// at most `iterations` steps. Returns whether `q` meets `target` within
/// `pos_tol` (length) and `ori_tol` (radians).
pub(crate) fn refine(
    robot: &Robot,
    target: &Target,
    q: &mut [f64],
    iterations: usize,
    pos_tol: f64,
    ori_tol: f64,
) -> bool {
    refine_weighted(
        robot,
        target,
        q,
        iterations,
        pos_tol,
        ori_tol,
        length_scale(robot),
    )
}

/// As [`refine`], with the orientation error weighted by `weight` (length
/// units per radian).
pub(crate) fn refine_weighted(
    robot: &Robot,
    target: &Target,
    q: &mut [f64],
    iterations: usize,
    pos_tol: f64,
    ori_tol: f64,
    weight: f64,
) -> bool {
    let rows = match target {
        Target::Pose { .. } => 3,
        Target::Position(_) => 2,
    };
    let (mut e, mut pe, mut oe) = residual(robot, target, q, weight);
    // A stroke is solved for in units of the arm's length: its column
    // (a unit vector) is scaled by it, as a revolute column is by its
    // lever arm; the damping is relative to that length squared.
    let scale = length_scale(robot);
    let unit: Vec<f64> = robot
        .joints()
        .iter()
        .map(|j| if j.is_revolute() { 1.0 } else { scale })
        .collect();
    let mut mu = 1e-6 * scale * scale;
    let mut trial = q.to_vec();
    let mut free = vec![true; q.len()];
    for _ in 0..iterations {
        if pe <= pos_tol && oe <= ori_tol {
            return true;
        }
        let jac = robot.jacobian(q);
        // Active set: a joint at a limit that the step would push further
        // out is held, and the step is solved again without it (clamping
        // alone stalls on tight limits).
        free.iter_mut().for_each(|f| *f = true);
        let mut y = None;
        for _ in 0..4 {
            let mut a = [[0.0; 3]; 3];
            for ((col, _), u) in jac
                .columns()
                .iter()
                .zip(&free)
                .zip(&unit)
                .filter(|((_, f), _)| **f)
            {
                let w = [u * col[0], u * col[1], weight * col[2]];
                for i in 0..rows {
                    for j in 0..rows {
                        a[i][j] += w[i] * w[j];
                    }
                }
            }
            for (i, row) in a.iter_mut().enumerate().take(rows) {
                row[i] += mu;
            }
            y = solve_spd(a, e, rows);
            let Some(y) = y else { break };
            let mut changed = false;
            for (((f, col), (joint, &qi)), u) in free
                .iter_mut()
                .zip(jac.columns())
                .zip(robot.joints().iter().zip(q.iter()))
                .zip(&unit)
            {
                if !*f {
                    continue;
                }
                let step = u * (u * col[0] * y[0] + u * col[1] * y[1] + weight * col[2] * y[2]);
                let eps = 1e-12 * (1.0 + qi.abs());
                if (qi <= joint.min() + eps && step < 0.0)
                    || (qi >= joint.max() - eps && step > 0.0)
                {
                    *f = false;
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        let Some(y) = y else {
            mu *= 10.0;
            continue;
        };
        for (((((t, &qi), col), joint), &f), u) in trial
            .iter_mut()
            .zip(q.iter())
            .zip(jac.columns())
            .zip(robot.joints())
            .zip(&free)
            .zip(&unit)
        {
            let step = if f {
                u * (u * col[0] * y[0] + u * col[1] * y[1] + weight * col[2] * y[2])
            } else {
                0.0
            };
            *t = (qi + step).clamp(joint.min(), joint.max());
        }
        let (mut e2, mut pe2, mut oe2) = residual(robot, target, &trial, weight);
        let norm = |v: &[f64; 3]| v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        // Past a fold of the workspace (a target on its boundary, where the
        // answer is singular) the full step overshoots: try shorter steps
        // along it before damping, which turns the step away from the
        // direction that closes the error.
        let mut fraction = 1.0;
        while norm(&e2) >= norm(&e) && fraction > 0.2 {
            fraction *= 0.5;
            for ((t, &qi), joint) in trial.iter_mut().zip(q.iter()).zip(robot.joints()) {
                *t = (qi + 0.5 * (*t - qi)).clamp(joint.min(), joint.max());
            }
            (e2, pe2, oe2) = residual(robot, target, &trial, weight);
        }
        if norm(&e2) < norm(&e) {
            q.copy_from_slice(&trial);
            (e, pe, oe) = (e2, pe2, oe2);
            if fraction == 1.0 {
                mu = (mu * 0.3).max(1e-14 * scale * scale);
            }
        } else {
            mu *= 4.0;
            if mu > 1e6 * scale * scale {
                break;
            }
        }
    }
    pe <= pos_tol && oe <= ori_tol
}

/// Budget of the DLS baseline: random restarts until one succeeds, the
/// restart count is spent, or the time budget runs out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DlsOptions {
    /// Most restarts (the first start is the limit midpoint or the seed).
    pub restarts: usize,
    /// Levenberg–Marquardt iterations per start.
    pub iterations: usize,
    /// Wall-clock budget per solve; `None` for no time limit (deterministic).
    pub time_budget: Option<Duration>,
    /// Seed of the restart generator.
    pub seed: u64,
}

impl Default for DlsOptions {
    fn default() -> DlsOptions {
        DlsOptions {
            restarts: 100,
            iterations: 60,
            time_budget: None,
            seed: 0x00d1_5ba5,
        }
    }
}

/// The numeric baseline: damped least squares with joint limits and random
/// restarts. Returns a joint vector meeting `target` to 1e-9 (position,
/// scaled by the reach, 1e-7 at most) and 1e-9 rad, or `None` when the
/// budget is spent.
///
/// The first start is `start` (clamped to the limits) or, without one, the
/// limit midpoint. A `start` that is not one finite value per joint (the
/// wrong length, a NaN or an infinite value) is not used: the answer is
/// exactly that for `None`. [`try_dls_solve`] refuses such a start with a
/// [`SeedError`] instead.
pub fn dls_solve(
    robot: &Robot,
    target: &Target,
    start: Option<&[f64]>,
    options: &DlsOptions,
) -> Option<Vec<f64>> {
    let start = start.filter(|s| check_seed(robot, s).is_ok());
    let pos_tol = crate::tolerance::tight_position_tolerance(robot);
    let (q, met) = dls_best(robot, target, start, options, pos_tol, 1e-9);
    met.then_some(q)
}

/// As [`dls_solve`], with `start` checked.
///
/// # Errors
/// [`SeedError::Length`] when `start` does not have one value per joint,
/// [`SeedError::NonFinite`] when a value is NaN or infinite.
pub fn try_dls_solve(
    robot: &Robot,
    target: &Target,
    start: Option<&[f64]>,
    options: &DlsOptions,
) -> Result<Option<Vec<f64>>, SeedError> {
    if let Some(s) = start {
        check_seed(robot, s)?;
    }
    Ok(dls_solve(robot, target, start, options))
}

/// As [`dls_solve`] to `pos_tol` and `ori_tol`, returning the best joint
/// vector found (by the larger of its errors relative to the tolerances)
/// and whether it meets them: a target whose answer is singular (on the
/// workspace's boundary) converges only linearly, and the best start may
/// still be polished within a looser tolerance.
pub(crate) fn dls_best(
    robot: &Robot,
    target: &Target,
    start: Option<&[f64]>,
    options: &DlsOptions,
    pos_tol: f64,
    ori_tol: f64,
) -> (Vec<f64>, bool) {
    let started = Instant::now();
    let mut rng = seeded_rng(options.seed);
    let mut q = match start {
        Some(s) if s.len() == robot.dof() => robot.clamp(s),
        _ => robot.mid_configuration(),
    };
    let weight = length_scale(robot);
    let score = |q: &[f64]| {
        let (_, pe, oe) = residual(robot, target, q, weight);
        (pe / pos_tol).max(oe / ori_tol)
    };
    let mut best = (f64::INFINITY, q.clone());
    for attempt in 0..=options.restarts {
        if attempt > 0 {
            q = robot.sample(&mut rng);
        }
        if refine(robot, target, &mut q, options.iterations, pos_tol, ori_tol) {
            return (q, true);
        }
        let s = score(&q);
        if s < best.0 {
            best = (s, q.clone());
        }
        if options.time_budget.is_some_and(|b| started.elapsed() > b) {
            break;
        }
    }
    (best.1, false)
}
