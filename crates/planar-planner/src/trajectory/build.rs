//! Building a trajectory along a certified path: blend sizes certified
//! (halved where needed), the sections timed by TOPP-RA (or the closed
//! form), slowed for jerk limits, sampled, and the sample motions
//! certified; see the [module documentation](super).

use planar_collision::CollisionChecker;
use planar_kinematics::Robot;

use super::Trajectory;
use super::jerk::{JERK_ROUNDS, JerkFailure, jerk_scale};
use super::path::{Piece, Section, blend_ends, blend_free, distance, sections_of};
use super::samples::waypoint_samples;
use super::topp::{Profile, line_profile, topp};
use crate::timing::{
    PathError, Timing, Waypoint, check_path, check_resolution, check_waypoints, limits,
    max_waypoints, pacing,
};

/// How often a blend (or the blends a failed sample motion crosses) may be
/// halved before its vertex becomes a stop.
pub const MAX_HALVINGS: usize = 8;

/// The largest velocity or acceleration limit the time law uses (internal
/// units per second, or per second squared): a robot file's limit may be
/// any finite number, and beyond this one the squares of TOPP-RA
/// overflow. Motions are timed at most this fast (faster than any motion
/// a plan can show: 1e100 length units per second).
const RATE_CAP: f64 = 1e100;

/// Options of the smooth trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectoryOptions {
    /// The largest blend, as a fraction of the shorter of its two
    /// segments, in (0, 0.5].
    pub blend: f64,
    /// Grid intervals of TOPP-RA per blend.
    pub blend_intervals: usize,
    /// Grid intervals of TOPP-RA over the straight parts of a section, in
    /// all (spread by length, at least one per part).
    pub line_intervals: usize,
}

impl Default for TrajectoryOptions {
    fn default() -> TrajectoryOptions {
        TrajectoryOptions {
            blend: 0.45,
            blend_intervals: 24,
            line_intervals: 200,
        }
    }
}

/// Builds the smooth, time-optimal trajectory along `path` (vertices,
/// internal units, every straight motion certified by `checker`) and its
/// waypoints (see the module documentation). The first waypoint is
/// `path`'s first vertex exactly, the last its last vertex exactly; a path
/// of one configuration (or of copies of it) is one waypoint at t = 0.
///
/// # Errors
/// [`PathError::WrongLength`] and [`PathError::NotFinite`] for a vertex
/// without one finite value per joint; [`PathError::TooLong`] for a motion
/// that needs more waypoints than [`max_waypoints`] at the step
/// [`Timing::dt`]; [`PathError::LimitTooFine`] for a moving joint whose
/// limits are below what waypoints that far apart can show
/// ([`check_resolution`]); [`PathError::Untimed`] where no time law found
/// keeps the limits (not expected: a bug, reported rather than emitted).
pub fn smooth_trajectory(
    checker: &CollisionChecker,
    robot: &Robot,
    path: &[Vec<f64>],
    timing: &Timing,
    options: &TrajectoryOptions,
) -> Result<(Trajectory, Vec<Waypoint>), PathError> {
    check_path(robot, path)?;
    let n = robot.dof();
    let crate::timing::JointRates {
        velocity: vmax,
        acceleration: amax,
    } = limits(robot);
    let safety = timing.used_safety();
    // Limits beyond RATE_CAP (file limits may be any finite number) are
    // taken as RATE_CAP: a lower limit is kept too, and the squares of
    // the time law stay finite.
    let vmax: Vec<f64> = vmax.iter().map(|v| (safety * v).min(RATE_CAP)).collect();
    let amax: Vec<f64> = amax.iter().map(|a| (safety * a).min(RATE_CAP)).collect();
    let dt_max = timing.used_dt();
    // Consecutive duplicates removed.
    let mut vertices: Vec<Vec<f64>> = Vec::with_capacity(path.len());
    for q in path {
        if vertices.last().is_none_or(|p| p != q) {
            vertices.push(q.clone());
        }
    }
    if vertices.len() < 2 {
        // At rest where it starts: the trajectory too (`at(t)` is the
        // start at every t), not only its one waypoint.
        let q = vertices.first().cloned().unwrap_or_else(|| vec![0.0; n]);
        let trajectory = Trajectory::resting(q);
        let only = waypoint_samples(&trajectory)
            .into_iter()
            .map(|s| s.0)
            .collect();
        return Ok((trajectory, only));
    }
    let interior = vertices.len() - 2;
    let blend = options.blend.clamp(1e-6, 0.5);
    // Blend sizes: the largest certified, halved where needed.
    let mut d: Vec<f64> = (1..=interior)
        .map(|k| {
            let li = distance(&vertices[k - 1], &vertices[k]);
            let lo = distance(&vertices[k], &vertices[k + 1]);
            blend * li.min(lo)
        })
        .collect();
    for k in 1..=interior {
        let mut halvings = 0;
        loop {
            let (p0, p1) = blend_ends(&vertices, k, d[k - 1]);
            if blend_free(checker, &p0, &vertices[k], &p1) {
                break;
            }
            halvings += 1;
            if halvings > MAX_HALVINGS {
                d[k - 1] = 0.0;
                break;
            }
            d[k - 1] *= 0.5;
        }
    }
    let mut halved = vec![0usize; interior];
    let longest = max_waypoints(n);
    let too_long = |trajectory: &Trajectory| {
        let (joint, field) = pacing(robot, &vertices);
        PathError::TooLong {
            duration: trajectory.duration(),
            longest: (longest - 1) as f64 * dt_max,
            waypoints: longest,
            dt: dt_max,
            joint,
            field,
        }
    };
    // The fallback where TOPP-RA's grid or the samples fail the limits
    // (not expected): every vertex a corner, every section a line timed by
    // the exact closed form.
    let mut exact_lines = false;
    loop {
        let (sections, owners): (Vec<Section>, Vec<Vec<Option<usize>>>) =
            sections_of(&vertices, &d).into_iter().unzip();
        let profiles: Option<Vec<(Section, Profile)>> = sections
            .into_iter()
            .map(|s| {
                let p = match s.pieces.as_slice() {
                    [Piece::Line { a, b }] if exact_lines => {
                        let delta: Vec<f64> = a.iter().zip(b).map(|(x, y)| y - x).collect();
                        Some(line_profile(s.starts[1], &delta, &vmax, &amax))
                    }
                    _ => topp(&s, &vmax, &amax, options),
                };
                p.map(|p| (s, p))
            })
            .collect();
        let Some(profiles) = profiles else {
            if exact_lines {
                return Err(PathError::Untimed(
                    "TOPP-RA failed on a straight section".into(),
                ));
            }
            d.iter_mut().for_each(|x| *x = 0.0);
            exact_lines = true;
            continue;
        };
        let mut trajectory = Trajectory::new(profiles, n);
        // Too long at the limits, or limits too small for the steps to
        // show (after the duration: the more telling reason where both hold).
        if !trajectory.set_sampling(dt_max) {
            return Err(too_long(&trajectory));
        }
        check_resolution(robot, &vertices, dt_max)?;
        match jerk_scale(robot, &mut trajectory, dt_max, safety) {
            Ok(()) => {}
            Err(JerkFailure::TooLong) => return Err(too_long(&trajectory)),
            Err(JerkFailure::NotMet) => {
                return Err(PathError::Untimed(format!(
                    "the jerk limits are not met after {JERK_ROUNDS} slow-downs"
                )));
            }
        }
        if !trajectory.set_sampling(dt_max) {
            return Err(too_long(&trajectory));
        }
        let samples = waypoint_samples(&trajectory);
        // Certify the motions between samples that are not on one straight
        // part; halve the blends a failing one touches.
        let mut failed: Vec<usize> = Vec::new();
        let mut unexplained = false;
        for w in samples.windows(2) {
            let (a, sa, pa) = &w[0];
            let (b, sb, pb) = &w[1];
            let on_one_line = sa == sb
                && pa == pb
                && matches!(trajectory.sections[*sa].0.pieces[*pa], Piece::Line { .. });
            if on_one_line || a.q == b.q {
                continue;
            }
            if !checker.check_motion(&a.q, &b.q).is_free() {
                let before = failed.len();
                for (s, p) in [(*sa, *pa), (*sb, *pb)] {
                    if let Some(Some(k)) = owners.get(s).and_then(|o| o.get(p)) {
                        failed.push(*k);
                    }
                }
                unexplained |= failed.len() == before;
            }
        }
        if unexplained {
            // Not expected (a failing motion touches a blend); to be safe,
            // every vertex becomes a corner and each motion lies on a
            // segment.
            d.iter_mut().for_each(|x| *x = 0.0);
            continue;
        }
        failed.sort_unstable();
        failed.dedup();
        if failed.is_empty() {
            let timed: Vec<Waypoint> = samples.into_iter().map(|(s, ..)| s).collect();
            // What a checker computes, against the file's limits (the
            // profile keeps the safety factor away from them).
            match check_waypoints(robot, &timed) {
                Ok(()) => return Ok((trajectory, timed)),
                Err(e) if exact_lines => return Err(PathError::Untimed(e)),
                Err(_) => {
                    d.iter_mut().for_each(|x| *x = 0.0);
                    exact_lines = true;
                    continue;
                }
            }
        }
        for k in failed {
            halved[k] += 1;
            d[k] = if halved[k] > MAX_HALVINGS {
                0.0
            } else {
                0.5 * d[k]
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use planar_kinematics::paper_robot;

    /// Finite-difference velocities and accelerations of the waypoints,
    /// relative to the limits: (worst velocity ratio, worst acceleration
    /// ratio).
    pub(crate) fn worst(robot: &Robot, w: &[Waypoint]) -> (f64, f64) {
        let crate::timing::JointRates {
            velocity: vmax,
            acceleration: amax,
        } = limits(robot);
        let n = robot.dof();
        let mut v: Vec<(f64, Vec<f64>)> = Vec::new();
        let mut worst_v: f64 = 0.0;
        for p in w.windows(2) {
            let dt = p[1].t - p[0].t;
            if dt <= 0.0 {
                continue;
            }
            let vel: Vec<f64> = (0..n).map(|i| (p[1].q[i] - p[0].q[i]) / dt).collect();
            for i in 0..n {
                worst_v = worst_v.max(vel[i].abs() / vmax[i]);
            }
            v.push((dt, vel));
        }
        let mut worst_a: f64 = 0.0;
        for p in v.windows(2) {
            for (i, &a_max) in amax.iter().enumerate() {
                let dv = (p[1].1[i] - p[0].1[i]).abs();
                for dt in [p[0].0, p[1].0, 0.5 * (p[0].0 + p[1].0)] {
                    worst_a = worst_a.max(dv / dt / a_max);
                }
            }
        }
        (worst_v, worst_a)
    }

    #[test]
    fn a_corner_is_blended_and_the_limits_hold() {
        let robot = paper_robot();
        let checker = CollisionChecker::new(robot.clone(), vec![], 0.0).unwrap();
        let path = vec![
            vec![0.0; 5],
            vec![0.8, 0.3, -0.2, 0.1, 0.0],
            vec![0.2, 0.9, 0.4, -0.3, 0.2],
        ];
        let (trajectory, waypoints) = smooth_trajectory(
            &checker,
            &robot,
            &path,
            &Timing::default(),
            &TrajectoryOptions::default(),
        )
        .unwrap();
        assert_eq!(trajectory.stops(), 0);
        assert_eq!(waypoints[0].q, path[0]);
        // A vertex of the wrong length, or not finite, is an error.
        for bad in [vec![0.0; 4], vec![0.0, f64::NAN, 0.0, 0.0, 0.0]] {
            let path = vec![vec![0.0; 5], bad];
            let t = Timing::default();
            assert!(crate::timing::parameterise(&robot, &path, &t).is_err());
            let o = TrajectoryOptions::default();
            assert!(smooth_trajectory(&checker, &robot, &path, &t, &o).is_err());
        }
        assert_eq!(waypoints.last().unwrap().q, path[2]);
        let (v, a) = worst(&robot, &waypoints);
        eprintln!("duration {} v {v} a {a}", trajectory.duration());
        assert!(v <= 1.0 && a <= 1.0, "{v} {a}");
        let rest = crate::timing::parameterise(&robot, &path, &Timing::default()).unwrap();
        assert!(trajectory.duration() < rest.last().unwrap().t);
    }
}
