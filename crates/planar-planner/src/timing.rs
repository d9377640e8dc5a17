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

use planar_kinematics::Robot;

/// Default velocity limit of a revolute joint, rad/s.
pub const DEFAULT_REVOLUTE_VELOCITY: f64 = 1.0;
/// Default acceleration limit of a revolute joint, rad/s^2.
pub const DEFAULT_REVOLUTE_ACCELERATION: f64 = 2.0;

/// The most samples per segment.
pub const MAX_STEPS: usize = 20_000;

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
    /// A vertex without one value per joint.
    #[error("path vertex {vertex} has {found} values; the robot has {expected} joints")]
    WrongLength {
        /// 0-based vertex.
        vertex: usize,
        /// The robot's joints.
        expected: usize,
        /// The vertex's values.
        found: usize,
    },
    /// A NaN or infinite joint value.
    #[error("path vertex {vertex}, joint {joint}: {value} is not a finite number")]
    NotFinite {
        /// 0-based vertex.
        vertex: usize,
        /// 1-based joint.
        joint: usize,
        /// The value.
        value: f64,
    },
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
                expected: robot.dof(),
                found: q.len(),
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
    let safety = if timing.safety > 0.0 && timing.safety <= 1.0 {
        timing.safety
    } else {
        0.98
    };
    let dt_max = if timing.dt > 0.0 { timing.dt } else { 0.01 };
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
