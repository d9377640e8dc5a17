//! Time parameterisation of a piecewise-linear joint-space path: the
//! time-optimal profile along the path under per-joint velocity and
//! acceleration limits, sampled so that the finite differences a checker
//! computes respect the limits too.
//!
//! # The profile
//!
//! A corner of a piecewise-linear path (two segments in different
//! directions) can only be passed at rest with bounded acceleration, so
//! the time-optimal motion along the path (what TOPP-RA computes) stops at
//! every vertex and, on each segment q(s) = q_a + s (q_b - q_a), follows
//! the bang-coast-bang profile in s with
//!
//! ```text
//! s_dot  <= v_s = min_i  v_i / |dq_i|,      s_ddot <= a_s = min_i  a_i / |dq_i|
//! ```
//!
//! (v_i, a_i the limits of joint i scaled by [`Timing::safety`]): a
//! trapezoid, or a triangle when the segment is too short to reach v_s.
//! The planner keeps vertices few (shortcutting), so few stops are made.
//!
//! # What a checker sees
//!
//! The waypoints are the path's vertices and samples of the profile at
//! equal time steps `dt <= Timing::dt` (longer for a segment that would need
//! more than [`MAX_STEPS`] samples) within each segment, every sample on
//! the segment (so each motion between waypoints stays inside a certified
//! straight motion). At every vertex the arm rests for a dwell of
//! `max(dt before, dt after)` (two waypoints with the same q). Then, for
//! every joint:
//!
//! * the velocity of each interval, `(q_{k+1} - q_k) / (t_{k+1} - t_k)`, is
//!   an average of the profile's velocity, so at most `v_i`;
//! * the difference of consecutive interval velocities, divided by the
//!   later interval, the earlier one or their mean, is at most `a_i`
//!   (equal steps inside a segment; at a vertex the velocity next to the
//!   rest is at most `a dt / 2` and the dwell is at least as long as its
//!   neighbours);
//! * the first and last intervals start and end at rest: the velocity of
//!   the first interval divided by its length is at most `a_i / 2`.
//!
//! The safety factor (0.98 by default) keeps rounding of the printed
//! degrees away from the limits.
//!
//! # Defaults
//!
//! A joint without `max_velocity` in the robot file moves at most 1 rad/s
//! (revolute) or one full stroke per second (prismatic); without
//! `max_acceleration`, 2 rad/s^2 or two strokes per second squared.

use planar_kinematics::{QLengthError, Robot};

/// Default velocity limit of a revolute joint, rad/s.
pub const DEFAULT_REVOLUTE_VELOCITY: f64 = 1.0;
/// Default acceleration limit of a revolute joint, rad/s^2.
pub const DEFAULT_REVOLUTE_ACCELERATION: f64 = 2.0;

/// The most samples per segment of the rest-to-rest law
/// ([`parameterise`]), which takes longer (still equal) steps beyond it.
/// The planner's waypoints keep their step and are bounded by
/// [`MAX_WAYPOINTS`] and [`MAX_JOINT_VALUES`] instead.
pub const MAX_STEPS: usize = 20_000;

/// The most waypoints a plan has (docs/formats.md, `planar plan`): at the
/// 10 ms step, 1000 s of motion. A motion that needs more is
/// [`PathError::TooLong`].
pub const MAX_WAYPOINTS: usize = 100_000;

/// The most joint values a plan's waypoints hold in all (waypoints x
/// joints), so that a plan of a long arm stays readable (`planar render
/// --plan` reads plan files of up to 64 MiB): with 10 joints or fewer
/// [`MAX_WAYPOINTS`] binds first.
pub const MAX_JOINT_VALUES: usize = 1_000_000;

/// How far above the rounding of the waypoints' values every limit of a
/// moving joint must be: a joint whose values reach m (file units) moves
/// in steps of the f64 spacing there, at most `f64::EPSILON * m`, and the
/// finite differences a checker computes carry that rounding, over dt,
/// dt^2 and dt^3. [`check_resolution`] refuses a velocity, acceleration or
/// jerk limit below `RESOLUTION * f64::EPSILON * m` over dt, dt^2 or dt^3:
/// then the rounding is at most 0.3% of the limit, inside the safety
/// factor, even at steps of half of dt.
pub const RESOLUTION: f64 = 1e4;

/// The most waypoints a plan of a robot with `dof` joints has: the smaller
/// of [`MAX_WAYPOINTS`] and [`MAX_JOINT_VALUES`] / `dof` (at least 1).
pub fn max_waypoints(dof: usize) -> usize {
    MAX_WAYPOINTS.min(MAX_JOINT_VALUES / dof.max(1)).max(1)
}

/// Options of the time parameterisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// The largest time step between samples inside a segment, seconds.
    pub dt: f64,
    /// The fraction of every limit the profile uses, in (0, 1].
    pub safety: f64,
}

impl Default for Timing {
    fn default() -> Timing {
        Timing {
            dt: 0.01,
            safety: 0.98,
        }
    }
}

impl Timing {
    /// `safety` where it is in (0, 1], else the default 0.98.
    pub(crate) fn used_safety(&self) -> f64 {
        if self.safety > 0.0 && self.safety <= 1.0 {
            self.safety
        } else {
            0.98
        }
    }

    /// `dt` where it is positive, else the default 0.01 s.
    pub(crate) fn used_dt(&self) -> f64 {
        if self.dt > 0.0 { self.dt } else { 0.01 }
    }
}

/// A configuration at a time, with its velocity.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Waypoint {
    /// Seconds from the start.
    pub t: f64,
    /// Joint vector, internal units.
    pub q: Vec<f64>,
    /// Joint velocities at `t`, internal units per second.
    pub qd: Vec<f64>,
}

/// The velocity and acceleration limits of every joint, internal units
/// (rad/s and rad/s^2, or length/s and length/s^2).
#[derive(Debug, Clone, PartialEq)]
pub struct JointRates {
    /// Largest speed of each joint.
    pub velocity: Vec<f64>,
    /// Largest acceleration of each joint.
    pub acceleration: Vec<f64>,
}

/// The velocity and acceleration limits of every joint in internal units
/// (the robot file's where given, else the documented defaults).
pub fn limits(robot: &Robot) -> JointRates {
    let (velocity, acceleration) = robot
        .joints()
        .iter()
        .map(|j| {
            let stroke = (j.max() - j.min()).max(f64::MIN_POSITIVE);
            let (v, a) = if j.is_revolute() {
                (DEFAULT_REVOLUTE_VELOCITY, DEFAULT_REVOLUTE_ACCELERATION)
            } else {
                (stroke, 2.0 * stroke)
            };
            (
                j.max_velocity().unwrap_or(v),
                j.max_acceleration().unwrap_or(a),
            )
        })
        .unzip();
    JointRates {
        velocity,
        acceleration,
    }
}

/// The profile of one segment: its duration and the position s(t).
#[derive(Debug, Clone, Copy)]
struct Profile {
    /// Peak s_dot.
    v: f64,
    /// s_ddot.
    a: f64,
    /// Time spent accelerating (and decelerating).
    t_acc: f64,
    /// Time spent coasting.
    t_coast: f64,
}

impl Profile {
    fn new(v_s: f64, a_s: f64) -> Profile {
        // Accelerating to v_s covers v_s^2 / (2 a_s) of s; both ramps cover
        // v_s^2 / a_s. A triangle when that exceeds 1.
        if v_s * v_s / a_s >= 1.0 {
            let t_acc = (1.0 / a_s).sqrt();
            Profile {
                v: a_s * t_acc,
                a: a_s,
                t_acc,
                t_coast: 0.0,
            }
        } else {
            let t_acc = v_s / a_s;
            Profile {
                v: v_s,
                a: a_s,
                t_acc,
                t_coast: (1.0 - v_s * t_acc) / v_s,
            }
        }
    }

    fn duration(&self) -> f64 {
        2.0 * self.t_acc + self.t_coast
    }

    /// s_dot at time t in [0, duration].
    fn s_dot(&self, t: f64) -> f64 {
        let total = self.duration();
        if t <= self.t_acc {
            self.a * t
        } else if t <= self.t_acc + self.t_coast {
            self.v
        } else {
            self.a * (total - t).max(0.0)
        }
    }

    /// s at time t in [0, duration].
    fn s(&self, t: f64) -> f64 {
        let total = self.duration();
        let s = if t <= self.t_acc {
            0.5 * self.a * t * t
        } else if t <= self.t_acc + self.t_coast {
            0.5 * self.a * self.t_acc * self.t_acc + self.v * (t - self.t_acc)
        } else {
            let r = (total - t).max(0.0);
            1.0 - 0.5 * self.a * r * r
        };
        s.clamp(0.0, 1.0)
    }
}

/// A joint-space path that cannot be timed for a robot.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PathError {
    /// A vertex without one value per joint: the joint-vector length
    /// error every crate shares ([`QLengthError`]), with the vertex.
    #[error("path vertex {vertex} (an index, from 0): {length}")]
    WrongLength {
        /// The vertex's index in the path, from 0.
        vertex: usize,
        /// The robot's joints and the vertex's values.
        #[source]
        length: QLengthError,
    },
    /// A NaN or infinite joint value.
    #[error(
        "path vertex {vertex} (an index, from 0), joint {joint} (from 1): {value} is not a finite number"
    )]
    NotFinite {
        /// 0-based vertex.
        vertex: usize,
        /// 1-based joint.
        joint: usize,
        /// The value.
        value: f64,
    },
    /// The motion at the joints' limits lasts longer than its waypoints,
    /// one every [`Timing::dt`] at most, may cover ([`max_waypoints`]).
    #[error(
        "the motion takes at least {} s at the joints' limits, longer than a plan may last ({} s: at most {waypoints} waypoints, {dt} s apart); joint {joint}'s {field} sets the pace",
        seconds_text(.duration),
        seconds_text(.longest)
    )]
    TooLong {
        /// The motion's duration at the limits, seconds (at least: where a
        /// jerk limit slows it down, as far as it was slowed when it passed
        /// the bound).
        duration: f64,
        /// The longest motion the waypoints cover, seconds.
        longest: f64,
        /// The most waypoints ([`max_waypoints`] of the robot).
        waypoints: usize,
        /// The step between waypoints, seconds.
        dt: f64,
        /// The 1-based joint whose limits make the motion slowest
        /// ([`pacing`]).
        joint: usize,
        /// Its limit that does: `max_velocity`, `max_acceleration` or
        /// `max_jerk`.
        field: &'static str,
    },
    /// A limit of a joint that moves is too small for waypoints `dt` apart
    /// to show: the rounding of the joint's values would pass it
    /// ([`check_resolution`]).
    #[error(
        "joint {joint}'s {field}, {} {unit}, is too small for waypoints {dt} s apart to show: at its values (up to {} {value_unit}) the rounding of a double alone comes near it; give at least {} {unit}",
        significant(.limit),
        significant(.largest),
        significant(.least)
    )]
    LimitTooFine {
        /// The 1-based joint.
        joint: usize,
        /// The robot file's field: `max_velocity`, `max_acceleration` or
        /// `max_jerk`.
        field: &'static str,
        /// The limit, file units (deg/s, deg/s^2, deg/s^3 for a revolute
        /// joint; length units per second ... for a prismatic one).
        limit: f64,
        /// The least limit the waypoints can show, file units.
        least: f64,
        /// The limit's unit, as `deg/s^2` or `/s^2` (length units per
        /// second squared).
        unit: &'static str,
        /// The largest |value| of the joint along the path, file units.
        largest: f64,
        /// `deg` or `length units`.
        value_unit: &'static str,
        /// The step between waypoints, seconds.
        dt: f64,
    },
    /// The time law could not be made to keep the limits (a bug, reported
    /// rather than emitted as a trajectory that breaks them).
    #[error("the time law could not keep the joint limits: {0}")]
    Untimed(String),
}

/// Checks that every joint that moves along `path` (internal units) has
/// limits the waypoints, `dt` seconds apart, can show (see
/// [`RESOLUTION`]): each of its velocity, acceleration and jerk limits (the
/// defaults of [`limits`] where the file gives none) at least
/// `RESOLUTION * f64::EPSILON * m` over dt, dt^2 and dt^3, m the largest
/// |value| of the joint on the path.
///
/// # Errors
/// [`PathError::LimitTooFine`] for the first joint and limit below that.
pub fn check_resolution(robot: &Robot, path: &[Vec<f64>], dt: f64) -> Result<(), PathError> {
    let JointRates {
        velocity,
        acceleration,
    } = limits(robot);
    let Some(first) = path.first() else {
        return Ok(());
    };
    for (i, joint) in robot.joints().iter().enumerate() {
        if path.iter().all(|q| q[i] == first[i]) {
            continue;
        }
        let largest = path.iter().map(|q| q[i].abs()).fold(0.0, f64::max);
        let rounding = RESOLUTION * f64::EPSILON * largest;
        let limits = [
            ("max_velocity", Some(velocity[i]), 1),
            ("max_acceleration", Some(acceleration[i]), 2),
            ("max_jerk", joint.max_jerk(), 3),
        ];
        for (field, limit, power) in limits {
            let Some(limit) = limit else { continue };
            let least = rounding / dt.powi(power);
            if limit < least {
                let revolute = joint.is_revolute();
                let file = |v: f64| if revolute { v.to_degrees() } else { v };
                return Err(PathError::LimitTooFine {
                    joint: i + 1,
                    field,
                    limit: file(limit),
                    least: file(least),
                    unit: match (revolute, power) {
                        (true, 1) => "deg/s",
                        (true, 2) => "deg/s^2",
                        (true, _) => "deg/s^3",
                        (false, 1) => "/s",
                        (false, 2) => "/s^2",
                        (false, _) => "/s^3",
                    },
                    largest: file(largest),
                    value_unit: if revolute { "deg" } else { "length units" },
                    dt,
                });
            }
        }
    }
    Ok(())
}

/// A number for a message, to four significant digits, in its shortest
/// form, with an exponent below 1e-3 and from 1e15 on (`170`, `0.25`,
/// `3.801e-6`).
pub(crate) fn significant(value: &f64) -> String {
    let rounded: f64 = format!("{value:.3e}").parse().unwrap_or(*value);
    if rounded != 0.0 && !(1e-3..1e15).contains(&rounded.abs()) {
        format!("{rounded:e}")
    } else {
        format!("{rounded}")
    }
}

/// A duration for a message: to 0.1 s below a million seconds, else to
/// four significant digits (`2.900e10`).
pub(crate) fn seconds_text(seconds: &f64) -> String {
    if seconds.abs() < 1e6 {
        format!("{seconds:.1}")
    } else {
        format!("{seconds:.3e}")
    }
}

/// The joint whose own travel along `path` (internal units) takes longest
/// at its limits, and the limit that makes it so: each joint's total
/// variation d over the path, timed by its velocity limit alone (d / v), its
/// acceleration limit alone (2 sqrt(d / a), from rest to rest) and, where
/// given, its jerk limit alone ((32 d / j)^(1/3)); the largest of these
/// over all joints. (1-based joint, the robot file's field.)
pub fn pacing(robot: &Robot, path: &[Vec<f64>]) -> (usize, &'static str) {
    let JointRates {
        velocity,
        acceleration,
    } = limits(robot);
    let mut slowest = (1, "max_velocity");
    let mut longest = f64::NEG_INFINITY;
    for (i, joint) in robot.joints().iter().enumerate() {
        let d: f64 = path.windows(2).map(|w| (w[1][i] - w[0][i]).abs()).sum();
        let mut times = vec![
            (d / velocity[i], "max_velocity"),
            (2.0 * (d / acceleration[i]).sqrt(), "max_acceleration"),
        ];
        if let Some(j) = joint.max_jerk() {
            times.push(((32.0 * d / j).cbrt(), "max_jerk"));
        }
        for (t, field) in times {
            if t > longest {
                longest = t;
                slowest = (i + 1, field);
            }
        }
    }
    slowest
}

/// Checks timed waypoints (internal units) as docs/formats.md tells a
/// checker to, against the robot's limits ([`limits`], and `max_jerk`
/// where given), with no tolerance: `t` from 0, finite and non-decreasing
/// (equal only where q is), the velocity of each interval, the difference
/// of consecutive interval velocities over the earlier, the later and the
/// mean interval, the first and last intervals from and to rest (at most
/// half the acceleration limit), and the third difference over four
/// waypoints at equal steps (to 1e-9 relative).
///
/// # Errors
/// A sentence naming the first waypoint and joint at fault, both counted
/// from 1 (intervals of nonzero length too), values in internal units.
pub fn check_waypoints(robot: &Robot, waypoints: &[Waypoint]) -> Result<(), String> {
    let JointRates {
        velocity: vmax,
        acceleration: amax,
    } = limits(robot);
    let n = robot.dof();
    if waypoints.first().is_some_and(|w| w.t != 0.0) {
        return Err("the first waypoint is not at t = 0".into());
    }
    let mut intervals: Vec<(f64, Vec<f64>)> = Vec::with_capacity(waypoints.len());
    for (k, p) in waypoints.windows(2).enumerate() {
        let dt = p[1].t - p[0].t;
        if !(p[1].t.is_finite() && dt >= 0.0) {
            return Err(format!(
                "t goes from {} to {} at waypoint {}",
                p[0].t,
                p[1].t,
                k + 2
            ));
        }
        if dt == 0.0 {
            if p[0].q != p[1].q {
                return Err(format!("waypoint {} moves in no time", k + 1));
            }
            continue;
        }
        let v: Vec<f64> = (0..n).map(|i| (p[1].q[i] - p[0].q[i]) / dt).collect();
        if let Some(i) = (0..n).find(|&i| exceeds(v[i].abs(), vmax[i])) {
            return Err(format!(
                "joint {}: velocity {} over {} from waypoint {} to {}",
                i + 1,
                v[i],
                vmax[i],
                k + 1,
                k + 2
            ));
        }
        intervals.push((dt, v));
    }
    for (dt, v) in [intervals.first(), intervals.last()].into_iter().flatten() {
        if let Some(i) = (0..n).find(|&i| exceeds(v[i].abs() / dt, 0.5 * amax[i])) {
            return Err(format!(
                "joint {}: {} from or to rest, over half of {}",
                i + 1,
                v[i].abs() / dt,
                amax[i]
            ));
        }
    }
    for (k, p) in intervals.windows(2).enumerate() {
        let ((dt0, v0), (dt1, v1)) = (&p[0], &p[1]);
        let shortest = dt0.min(*dt1);
        if let Some(i) = (0..n).find(|&i| exceeds((v1[i] - v0[i]).abs() / shortest, amax[i])) {
            return Err(format!(
                "joint {}: acceleration {} over {} between timed intervals {} and {}",
                i + 1,
                (v1[i] - v0[i]).abs() / shortest,
                amax[i],
                k + 1,
                k + 2
            ));
        }
    }
    let jerk: Vec<(usize, f64)> = robot
        .joints()
        .iter()
        .enumerate()
        .filter_map(|(i, j)| j.max_jerk().map(|l| (i, l)))
        .collect();
    if !jerk.is_empty() {
        for (k, p) in waypoints.windows(4).enumerate() {
            let Some(dt) = equal_steps(p) else { continue };
            for &(i, limit) in &jerk {
                let j = third_difference(p, i) / (dt * dt * dt);
                if exceeds(j.abs(), limit) {
                    return Err(format!(
                        "joint {}: jerk {j} over {limit} over waypoints {} to {}",
                        i + 1,
                        k + 1,
                        k + 4
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Whether `value` passes `limit`, or is not a number.
pub(crate) fn exceeds(value: f64, limit: f64) -> bool {
    value.is_nan() || value > limit
}

/// The step of four waypoints when their three steps are equal (to 1e-9
/// relative) and positive.
pub(crate) fn equal_steps(p: &[Waypoint]) -> Option<f64> {
    let dt = p[1].t - p[0].t;
    let equal = |a: f64| (a - dt).abs() <= 1e-9 * dt;
    (dt > 0.0 && equal(p[2].t - p[1].t) && equal(p[3].t - p[2].t)).then_some(dt)
}

/// q3 - 3 q2 + 3 q1 - q0 of joint `i` over four waypoints.
pub(crate) fn third_difference(p: &[Waypoint], i: usize) -> f64 {
    p[3].q[i] - 3.0 * p[2].q[i] + 3.0 * p[1].q[i] - p[0].q[i]
}

/// Checks that every vertex of `path` has one finite value per joint of
/// `robot`.
///
/// # Errors
/// The first vertex at fault.
pub fn check_path(robot: &Robot, path: &[Vec<f64>]) -> Result<(), PathError> {
    for (vertex, q) in path.iter().enumerate() {
        if q.len() != robot.dof() {
            return Err(PathError::WrongLength {
                vertex,
                length: QLengthError {
                    expected: robot.dof(),
                    found: q.len(),
                },
            });
        }
        if let Some((i, &value)) = q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(PathError::NotFinite {
                vertex,
                joint: i + 1,
                value,
            });
        }
    }
    Ok(())
}

/// Times the path (internal units, consecutive vertices distinct) and
/// samples it; see the [module documentation](self). A path of one vertex
/// gives one waypoint at t = 0.
///
/// # Errors
/// [`PathError`] for a vertex without one finite value per joint.
pub fn parameterise(
    robot: &Robot,
    path: &[Vec<f64>],
    timing: &Timing,
) -> Result<Vec<Waypoint>, PathError> {
    check_path(robot, path)?;
    let JointRates {
        velocity: vmax,
        acceleration: amax,
    } = limits(robot);
    let safety = timing.used_safety();
    let dt_max = timing.used_dt();
    let Some(first) = path.first() else {
        return Ok(Vec::new());
    };
    let zero = vec![0.0; first.len()];
    let mut out = vec![Waypoint {
        t: 0.0,
        q: first.clone(),
        qd: zero.clone(),
    }];
    let mut t0 = 0.0;
    let mut prev_dt: Option<f64> = None;
    for w in path.windows(2) {
        let (qa, qb) = (&w[0], &w[1]);
        let mut v_s = f64::INFINITY;
        let mut a_s = f64::INFINITY;
        for i in 0..qa.len() {
            let d = (qb[i] - qa[i]).abs();
            if d > 0.0 {
                v_s = v_s.min(safety * vmax[i] / d);
                a_s = a_s.min(safety * amax[i] / d);
            }
        }
        if !(v_s.is_finite() && a_s.is_finite()) {
            continue; // a repeated vertex
        }
        let profile = Profile::new(v_s, a_s);
        let duration = profile.duration();
        // At most MAX_STEPS samples per segment: a very slow joint gets
        // longer (still equal) steps, which keeps every bound above.
        let steps = ((duration / dt_max).ceil().min(MAX_STEPS as f64) as usize).max(2);
        let dt = duration / steps as f64;
        // Rest at the vertex before this segment, as long as the longer of
        // the neighbouring steps.
        if let Some(p) = prev_dt {
            t0 += p.max(dt);
            out.push(Waypoint {
                t: t0,
                q: qa.clone(),
                qd: zero.clone(),
            });
        }
        for k in 1..=steps {
            let t = k as f64 * dt;
            let (q, qd) = if k == steps {
                (qb.clone(), zero.clone())
            } else {
                let s = profile.s(t);
                let sd = profile.s_dot(t);
                (
                    qa.iter().zip(qb).map(|(a, b)| a + s * (b - a)).collect(),
                    qa.iter().zip(qb).map(|(a, b)| sd * (b - a)).collect(),
                )
            };
            out.push(Waypoint { t: t0 + t, q, qd });
        }
        t0 += duration;
        prev_dt = Some(dt);
    }
    Ok(out)
}
