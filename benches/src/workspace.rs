//! The polar workspace benchmarks: 360 rays per robot by the exact method,
//! the sampled search and the paper's method alone, beside the Monte Carlo
//! baseline (FK of uniform samples binned by ray angle) given the same
//! time, and the boundary error of each against the exact intervals.

use std::fmt::Write as _;
use std::time::{Duration, Instant};

use planar_kinematics::Robot;
use planar_workspace::{Interval, Workspace, WorkspaceMethod, WorkspaceOptions, monte_carlo_radii};

/// Rays per benchmark run.
pub const RAYS: usize = 360;

/// The workspace of `robot` by `method` (position workspace, defaults).
pub fn workspace(robot: &Robot, method: WorkspaceMethod) -> Workspace {
    Workspace::new(
        robot,
        None,
        WorkspaceOptions {
            method,
            ..WorkspaceOptions::default()
        },
    )
}

/// The intervals on `RAYS` equally spaced rays, one after another.
pub fn rays(ws: &Workspace) -> Vec<Vec<Interval>> {
    (0..RAYS)
        .map(|k| ws.ray(std::f64::consts::TAU * k as f64 / RAYS as f64))
        .collect()
}

/// The Monte Carlo baseline's estimate of each ray's outermost and
/// innermost reachable radius: the largest and smallest radius among the
/// `count` samples whose polar angle falls in the ray's bin (width
/// 360 / RAYS degrees); `None` for an empty bin.
pub fn monte_carlo_bounds(robot: &Robot, count: usize) -> Vec<Option<[f64; 2]>> {
    let mut bins: Vec<Option<[f64; 2]>> = vec![None; RAYS];
    let width = std::f64::consts::TAU / RAYS as f64;
    for (alpha, r) in monte_carlo_radii(robot, count, 7) {
        let k = ((alpha / width).round() as i64).rem_euclid(RAYS as i64) as usize;
        let bin = bins[k].get_or_insert([r, r]);
        bin[0] = bin[0].min(r);
        bin[1] = bin[1].max(r);
    }
    bins
}

/// Mean and maximum distance of estimated (inner, outer) bounds from the
/// exact ones, over the rays where both exist.
pub fn bound_error(exact: &[Vec<Interval>], estimate: &[Option<[f64; 2]>]) -> (f64, f64) {
    let mut errors = Vec::new();
    for (intervals, est) in exact.iter().zip(estimate) {
        let (Some(first), Some(last), Some(est)) = (intervals.first(), intervals.last(), est)
        else {
            continue;
        };
        errors.push((first.r[0] - est[0]).abs());
        errors.push((last.r[1] - est[1]).abs());
    }
    if errors.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let mean = errors.iter().sum::<f64>() / errors.len() as f64;
    (mean, errors.iter().copied().fold(0.0, f64::max))
}

/// The same error for a method's own intervals (innermost and outermost
/// endpoint per ray) against the exact ones.
pub fn interval_error(exact: &[Vec<Interval>], other: &[Vec<Interval>]) -> (f64, f64) {
    let estimate: Vec<Option<[f64; 2]>> = other
        .iter()
        .map(|i| Some([i.first()?.r[0], i.last()?.r[1]]))
        .collect();
    bound_error(exact, &estimate)
}

/// The largest distance between an endpoint's witness end point and the
/// point it stands for: how exactly the endpoints are attained.
pub fn witness_residual(robot: &Robot, rays: &[Vec<Interval>]) -> f64 {
    let base = robot.base().translation;
    let mut worst: f64 = 0.0;
    for (k, intervals) in rays.iter().enumerate() {
        let alpha = std::f64::consts::TAU * k as f64 / RAYS as f64;
        let u = planar_geometry::DVec2::new(alpha.cos(), alpha.sin());
        for i in intervals {
            for (r, q) in i.r.iter().zip(&i.witness) {
                worst = worst.max(robot.fk(q).translation.distance(base + *r * u));
            }
        }
    }
    worst
}

/// Median wall time of `runs` calls of `f`.
fn time<T>(runs: usize, mut f: impl FnMut() -> T) -> (Duration, T) {
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..runs {
        let t = Instant::now();
        last = Some(f());
        times.push(t.elapsed());
    }
    times.sort();
    let Some(value) = last else {
        unreachable!("runs >= 1")
    };
    (times[times.len() / 2], value)
}

/// Appends the workspace section of `docs/benchmarks.md`.
pub fn workspace_report(out: &mut String) {
    let _ = writeln!(
        out,
        "\n## Polar workspace\n\n\
         {RAYS} rays per robot at the default tolerance (1e-6), one core, one ray\n\
         after another (the CLI runs rays in parallel). `exact` is the\n\
         boundary-curve method, `sampled` the coarse search in [0, R_max] with\n\
         Monte Carlo crossings and bisection, `paper` the paper's method alone\n\
         (its l_min / l_max, coarse search and bisection). The Monte Carlo\n\
         baseline gets the exact method's time: as many FK samples as fit in\n\
         it, binned by ray angle; its bounds per ray are the smallest and\n\
         largest sample radius in the bin. Errors are the mean and worst\n\
         distance of a method's innermost and outermost radius per ray from\n\
         the exact one; the exact method's own error is bounded by its witness\n\
         residual (each endpoint is attained to within it, and lies on a\n\
         boundary curve by construction). Misses of the paper's method are in\n\
         the `check` example (`cargo run --release -p planar-workspace --example check`).\n"
    );
    let _ = writeln!(
        out,
        "| robot | exact ms | sampled ms | paper ms | MC samples in exact's time | MC error mean / max | sampled error mean / max | paper error mean / max | exact witness residual | MC error / exact residual |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    for robot in crate::all_robots() {
        let exact_ws = workspace(&robot, WorkspaceMethod::Exact);
        let (t_exact, exact) = time(5, || rays(&exact_ws));
        let sampled_ws = workspace(&robot, WorkspaceMethod::Sampled);
        let (t_sampled, sampled) = time(1, || rays(&sampled_ws));
        let paper_ws = workspace(&robot, WorkspaceMethod::Paper);
        let (t_paper, paper) = time(1, || rays(&paper_ws));
        // Samples per second of the baseline, then its equal-time budget.
        let probe = 200_000;
        let (t_probe, _) = time(3, || monte_carlo_bounds(&robot, probe));
        let count = ((probe as f64) * t_exact.as_secs_f64() / t_probe.as_secs_f64()) as usize;
        let mc = monte_carlo_bounds(&robot, count.max(1));
        let (mc_mean, mc_max) = bound_error(&exact, &mc);
        let (s_mean, s_max) = interval_error(&exact, &sampled);
        let (p_mean, p_max) = interval_error(&exact, &paper);
        let residual = witness_residual(&robot, &exact).max(f64::EPSILON);
        let ms = |d: Duration| d.as_secs_f64() * 1e3;
        let _ = writeln!(
            out,
            "| {} | {:.1} | {:.0} | {:.0} | {count} | {mc_mean:.3} / {mc_max:.3} | {s_mean:.1e} / {s_max:.1e} | {p_mean:.2} / {p_max:.2} | {residual:.1e} | {:.1e} |",
            robot.name(),
            ms(t_exact),
            ms(t_sampled),
            ms(t_paper),
            mc_mean / residual,
        );
        eprintln!("bench-report: workspace {}", robot.name());
    }
}
