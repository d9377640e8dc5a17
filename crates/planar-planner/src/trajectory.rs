//! Smooth, time-optimal trajectories along a certified path: corners
//! replaced by certified blends, then TOPP-RA along the result, then
//! samples whose straight motions are certified too.
//!
//! # The path
//!
//! Each interior vertex v of the piecewise-linear path gets a blend: the
//! quadratic Bezier curve from p0 = v - d u_in to p1 = v + d u_out with
//! control point v (u_in, u_out the unit directions of the segments, d up
//! to [`TrajectoryOptions::blend`] of the shorter one). It is tangent to
//! both segments, so the path is C1 and can be passed without stopping.
//! Each blend is certified by [`CollisionChecker::check_curve`]: along it
//! joint i moves at most 2 max(|v_i - p0_i|, |p1_i - v_i|) per unit of the
//! curve's parameter, and it stays within the joint limits because its
//! control points do (a Bezier curve lies in their convex hull). A blend
//! that cannot be certified is halved, up to [`MAX_HALVINGS`] times; then
//! the vertex stays a corner, where the arm stops. The straight parts lie
//! on the path's certified segments.
//!
//! # The time law: TOPP-RA
//!
//! Along the path q(s), a joint's velocity is q'(s) s_dot and its
//! acceleration q'(s) s_ddot + q''(s) s_dot^2. TOPP-RA (Pham and Pham,
//! 2018) grids s, takes x = s_dot^2 and u = s_ddot constant per interval
//! (so x_{k+1} = x_k + 2 ds u_k), computes backwards the set of x from
//! which the end can still be reached at rest (each an interval: the
//! projection of a convex polygon in (x, u), clipped half-plane by
//! half-plane), then forwards takes the largest u that stays in those
//! sets. On a line q'' = 0; on a blend q'' is constant and q' linear in s,
//! so within an interval every joint's acceleration is linear in s and its
//! speed largest at an end: the constraints are imposed at both ends of
//! every interval, with the speed bound taken from the larger |q'| of the
//! two, and the continuous trajectory keeps every limit everywhere, not
//! only at grid points. Limits are the robot file's or the documented
//! defaults ([`limits`]), scaled by [`Timing::safety`].
//!
//! # The samples
//!
//! The waypoints sample the trajectory at equal steps of at most
//! [`Timing::dt`] (per section between stops; at a stop the arm rests for
//! the longer neighbouring step, as the rest-to-rest law did), the first
//! at the path's start and the last at its end, exactly. Equal steps
//! make every finite difference a checker computes an average of the
//! continuous velocity or acceleration, hence within the limits; the first
//! and last intervals start and end at rest. Each straight motion between
//! two waypoints that does not lie on one straight part of the path is
//! certified by [`CollisionChecker::check_motion`]; where one fails, the
//! blends it crosses are halved and everything is done again.
//!
//! The step is never stretched: a motion that needs more than
//! [`max_waypoints`] waypoints (100,000, or 1,000,000 joint values, at
//! 10 ms: 1000 s) is [`PathError::TooLong`], and a moving joint whose
//! limits are too small for steps of [`Timing::dt`] to show above the
//! rounding of its values is [`PathError::LimitTooFine`]
//! ([`check_resolution`]).
//!
//! # Scale
//!
//! Nothing depends on an absolute size: a path 1e-300 radians long is
//! timed as one a radian long (its distances computed without squares that
//! underflow), and TOPP-RA's clipping box follows the acceleration limits
//! where they bound s_dot^2 far below the speed bound (`BOX_SLACK`).
//! Every profile is checked against the limits at its grid points
//! (`keeps_limits`) and the waypoints as a checker computes them
//! ([`check_waypoints`]); where either fails (not expected), every vertex
//! becomes a corner and every straight section is timed by the exact
//! closed form (accelerate, coast, decelerate), or else the path is
//! [`PathError::Untimed`], never a trajectory that breaks a limit.
//!
//! # Jerk
//!
//! Where the robot file gives `max_jerk`, the finite-difference jerk of the
//! waypoints is held to it by slowing the whole motion down uniformly
//! (acceleration, and with it the jerk of the steps, falls with the square
//! of the slow-down). That meets the limit, but it is not jerk-optimal:
//! TOPP-RA is time-optimal under velocity and acceleration limits only.
//! The jerk is that of four waypoints at equal steps (to 1e-9 relative); a
//! motion of fewer than three steps has none.

use planar_collision::{CollisionChecker, MotionOptions};
use planar_kinematics::Robot;

use crate::timing::{
    PathError, Timing, Waypoint, check_path, check_resolution, check_waypoints, equal_steps,
    limits, max_waypoints, pacing, third_difference,
};

#[cfg(feature = "serde")]
mod serde_repr;

/// How often a blend (or the blends a failed sample motion crosses) may be
/// halved before its vertex becomes a stop.
pub const MAX_HALVINGS: usize = 8;

/// How much larger than the bound the acceleration limits give on x =
/// s_dot^2 TOPP-RA's clipping box may be (see [`topp`]): loose enough that
/// the box of an everyday scene is the speed bound as it always was, tight
/// enough that the clipping keeps 1e-6 of the polygon's size where the
/// acceleration limits are tiny.
const BOX_SLACK: f64 = 1e6;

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

/// One piece of the path, over its own parameter u in [0, 1].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
enum Piece {
    /// The straight motion from `a` to `b`.
    Line { a: Vec<f64>, b: Vec<f64> },
    /// The quadratic Bezier curve from `p0` to `p1` with control point `c`.
    Blend {
        p0: Vec<f64>,
        c: Vec<f64>,
        p1: Vec<f64>,
    },
}

/// The Euclidean distance of two joint vectors, exact in scale: where
/// the squares underflow (differences below about 1e-154) it is computed
/// from the differences divided by the largest, so distinct vectors are
/// never at distance 0.
fn distance(a: &[f64], b: &[f64]) -> f64 {
    let sum = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>();
    if sum.is_normal() {
        return sum.sqrt();
    }
    let largest = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    if largest == 0.0 || !largest.is_finite() {
        return largest;
    }
    let scaled = a
        .iter()
        .zip(b)
        .map(|(x, y)| ((x - y) / largest).powi(2))
        .sum::<f64>();
    largest * scaled.sqrt()
}

impl Piece {
    /// The length the global parameter s spends on the piece.
    fn length(&self) -> f64 {
        match self {
            Piece::Line { a, b } => distance(a, b),
            Piece::Blend { p0, c, p1 } => distance(p0, c) + distance(c, p1),
        }
    }

    /// q, dq/du and d2q/du2 at u.
    fn eval(&self, u: f64, q: &mut [f64], d1: &mut [f64], d2: &mut [f64]) {
        match self {
            Piece::Line { a, b } => {
                for i in 0..a.len() {
                    q[i] = a[i] + u * (b[i] - a[i]);
                    d1[i] = b[i] - a[i];
                    d2[i] = 0.0;
                }
            }
            Piece::Blend { p0, c, p1 } => {
                let w = 1.0 - u;
                for i in 0..p0.len() {
                    // A joint that stays still stays exactly still (the
                    // weights sum to 1 only up to rounding).
                    q[i] = if p0[i] == c[i] && c[i] == p1[i] {
                        c[i]
                    } else {
                        w * w * p0[i] + 2.0 * u * w * c[i] + u * u * p1[i]
                    };
                    d1[i] = 2.0 * w * (c[i] - p0[i]) + 2.0 * u * (p1[i] - c[i]);
                    d2[i] = 2.0 * (p0[i] - 2.0 * c[i] + p1[i]);
                }
            }
        }
    }
}

/// A section of the path between two stops: pieces joined with continuous
/// tangents, and where each starts in s.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
struct Section {
    pieces: Vec<Piece>,
    /// s at the start of each piece, and the total at the end.
    starts: Vec<f64>,
}

impl Section {
    fn new(pieces: Vec<Piece>) -> Section {
        let mut starts = vec![0.0];
        for p in &pieces {
            let last = starts.last().copied().unwrap_or(0.0);
            starts.push(last + p.length());
        }
        Section { pieces, starts }
    }

    /// The section's first configuration, exactly.
    fn start(&self) -> Option<&[f64]> {
        match self.pieces.first()? {
            Piece::Line { a, .. } => Some(a),
            Piece::Blend { p0, .. } => Some(p0),
        }
    }

    /// The section's last configuration, exactly.
    fn end(&self) -> Option<&[f64]> {
        match self.pieces.last()? {
            Piece::Line { b, .. } => Some(b),
            Piece::Blend { p1, .. } => Some(p1),
        }
    }

    /// The piece holding s (the last one at the very end) and its u.
    fn locate(&self, s: f64) -> (usize, f64) {
        let k = self
            .starts
            .partition_point(|&x| x <= s)
            .saturating_sub(1)
            .min(self.pieces.len() - 1);
        let len = self.starts[k + 1] - self.starts[k];
        let u = if len > 0.0 {
            ((s - self.starts[k]) / len).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (k, u)
    }

    /// q(s), q'(s), q''(s) of piece `k` at its parameter `u`.
    fn eval_at(&self, k: usize, u: f64, q: &mut [f64], d1: &mut [f64], d2: &mut [f64]) {
        self.pieces[k].eval(u, q, d1, d2);
        let len = self.starts[k + 1] - self.starts[k];
        if len > 0.0 {
            d1.iter_mut().for_each(|x| *x /= len);
            let len2 = len * len;
            if len2.is_normal() {
                d2.iter_mut().for_each(|x| *x /= len2);
            } else {
                // A piece shorter than about 1e-154: its square underflows.
                d2.iter_mut().for_each(|x| *x = *x / len / len);
            }
        }
    }
}

/// The time law of one section: the TOPP-RA grid, x = s_dot^2 at each
/// point, u = s_ddot per interval, and the time at each point.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
struct Profile {
    s: Vec<f64>,
    x: Vec<f64>,
    u: Vec<f64>,
    t: Vec<f64>,
}

impl Profile {
    fn duration(&self) -> f64 {
        self.t.last().copied().unwrap_or(0.0)
    }

    /// (s, s_dot, s_ddot) at time t in [0, duration].
    fn at(&self, t: f64) -> (f64, f64, f64) {
        let n = self.t.len();
        if n < 2 {
            return (self.s.first().copied().unwrap_or(0.0), 0.0, 0.0);
        }
        let k = self
            .t
            .partition_point(|&x| x <= t)
            .saturating_sub(1)
            .min(n - 2);
        let tau = (t - self.t[k]).clamp(0.0, self.t[k + 1] - self.t[k]);
        let v0 = self.x[k].max(0.0).sqrt();
        let u = self.u[k];
        let s = (self.s[k] + v0 * tau + 0.5 * u * tau * tau).clamp(self.s[k], self.s[k + 1]);
        (s, (v0 + u * tau).max(0.0), u)
    }
}

/// A half-plane a x + b u <= c.
type HalfPlane = (f64, f64, f64);

/// The x-extent of the convex polygon {(x, u) in the box} cut by
/// `planes`, or `None` when empty.
fn x_extent(x_max: f64, u_max: f64, planes: &[HalfPlane]) -> Option<(f64, f64)> {
    let mut poly: Vec<(f64, f64)> =
        vec![(0.0, -u_max), (x_max, -u_max), (x_max, u_max), (0.0, u_max)];
    let mut next = Vec::with_capacity(16);
    for &(a, b, c) in planes {
        next.clear();
        let n = poly.len();
        // A point this close to the line counts as on it: the polygon can
        // be a segment (x + 2 ds u = 0 at the end, at rest).
        let eps = 1e-12 * (c.abs() + a.abs() * x_max + b.abs() * u_max);
        for i in 0..n {
            let p = poly[i];
            let q = poly[(i + 1) % n];
            let fp = a * p.0 + b * p.1 - c;
            let fq = a * q.0 + b * q.1 - c;
            if fp <= eps {
                next.push(p);
            }
            if (fp < -eps && fq > eps) || (fp > eps && fq < -eps) {
                let r = fp / (fp - fq);
                next.push((p.0 + r * (q.0 - p.0), p.1 + r * (q.1 - p.1)));
            }
        }
        std::mem::swap(&mut poly, &mut next);
        if poly.is_empty() {
            return None;
        }
    }
    let lo = poly.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let hi = poly.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
    Some((lo.max(0.0), hi.max(0.0)))
}

/// TOPP-RA along `section` under velocity limits `vmax` and acceleration
/// limits `amax` (internal units, safety included), from rest to rest;
/// `None` where the profile found does not keep the limits
/// ([`keeps_limits`]), so that the caller falls back instead of emitting it.
fn topp(
    section: &Section,
    vmax: &[f64],
    amax: &[f64],
    options: &TrajectoryOptions,
) -> Option<Profile> {
    let n = vmax.len();
    // The grid: piece boundaries, and equal steps within each piece.
    let total_line: f64 = section
        .pieces
        .iter()
        .filter(|p| matches!(p, Piece::Line { .. }))
        .map(Piece::length)
        .sum();
    let mut grid: Vec<(usize, f64)> = Vec::new();
    for (k, piece) in section.pieces.iter().enumerate() {
        let m = match piece {
            Piece::Blend { .. } => options.blend_intervals.max(2),
            Piece::Line { .. } => {
                let share = if total_line > 0.0 {
                    piece.length() / total_line
                } else {
                    0.0
                };
                ((share * options.line_intervals as f64).ceil() as usize).max(1)
            }
        };
        for j in 0..m {
            grid.push((k, j as f64 / m as f64));
        }
    }
    grid.push((section.pieces.len() - 1, 1.0));
    let points = grid.len();
    let (mut q, mut d1, mut d2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let s: Vec<f64> = grid
        .iter()
        .map(|&(k, u)| section.starts[k] + u * (section.starts[k + 1] - section.starts[k]))
        .collect();
    // Per interval: the derivatives at both ends, evaluated on the
    // interval's own piece.
    let mut ends: Vec<[(Vec<f64>, Vec<f64>); 2]> = Vec::with_capacity(points - 1);
    for i in 0..points - 1 {
        let k = grid[i].0;
        let u1 = if grid[i + 1].0 == k {
            grid[i + 1].1
        } else {
            1.0
        };
        let mut pair: [(Vec<f64>, Vec<f64>); 2] = Default::default();
        for (slot, u) in pair.iter_mut().zip([grid[i].1, u1]) {
            section.eval_at(k, u, &mut q, &mut d1, &mut d2);
            *slot = (d1.clone(), d2.clone());
        }
        ends.push(pair);
    }
    // The speed bound of each interval, from the larger |q'| of its ends.
    let x_cap: Vec<f64> = ends
        .iter()
        .map(|pair| {
            (0..n)
                .map(|i| {
                    let d = pair[0].0[i].abs().max(pair[1].0[i].abs());
                    if d > 0.0 {
                        (vmax[i] / d).powi(2)
                    } else {
                        f64::INFINITY
                    }
                })
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    // The constraints of interval i on (x_i, u_i).
    let planes_of = |i: usize, ds: f64| -> Vec<HalfPlane> {
        let mut out = Vec::with_capacity(4 * n + 2);
        for (j, &a_max) in amax.iter().enumerate() {
            let (a0, b0) = (ends[i][0].0[j], ends[i][0].1[j]);
            let (a1, b1) = (ends[i][1].0[j], ends[i][1].1[j]);
            // At the start: a0 u + b0 x; at the end: a1 u + b1 (x + 2 ds u).
            for (cx, cu) in [(b0, a0), (b1, a1 + 2.0 * ds * b1)] {
                out.push((cx, cu, a_max));
                out.push((-cx, -cu, a_max));
            }
        }
        // The end of the interval within the speed bound, and not negative.
        out.push((1.0, 2.0 * ds, x_cap[i]));
        out.push((-1.0, -2.0 * ds, 0.0));
        out
    };
    // A box around each interval's feasible polygon, as tight as the
    // constraints make it: the clipping counts a point within 1e-12 of the
    // box's size from a line as on it, so a box much larger than the
    // polygon loses it (tiny acceleration limits: reachable x far below
    // the speed bound). x is bounded by the speed bound, and by what the
    // acceleration allows from the next set: at the interval's start
    // |q'_j u| <= a_j + |q''_j| x for every joint, and x = x_next - 2 ds u,
    // so x (1 - r_j) <= hi + 2 ds a_j / |q'_j| with r_j = 2 ds |q''_j| /
    // |q'_j|. The box is at most BOX_SLACK times that bound, never below.
    let x_big = |i: usize, ds: f64, hi: f64| {
        let by_speed = if x_cap[i].is_finite() { x_cap[i] } else { 1e12 };
        let by_acceleration = (0..n)
            .filter_map(|j| {
                let (d1, d2) = (ends[i][0].0[j].abs(), ends[i][0].1[j].abs());
                if d1 <= 1e-12 {
                    return None;
                }
                let r = 2.0 * ds * d2 / d1;
                (r < 0.5).then(|| (hi + 2.0 * ds * amax[j] / d1) / (1.0 - r))
            })
            .fold(f64::INFINITY, f64::min);
        by_speed.min(BOX_SLACK * by_acceleration)
    };
    // Any joint that moves bounds u through its acceleration limit.
    let u_big = |i: usize, ds: f64, x: f64| {
        let by_joint = (0..n)
            .filter(|&j| ends[i][0].0[j].abs() > 1e-12)
            .map(|j| (amax[j] + ends[i][0].1[j].abs() * x) / ends[i][0].0[j].abs())
            .fold(f64::INFINITY, f64::min);
        let by_speed = if ds > 0.0 {
            x / (2.0 * ds)
        } else {
            f64::INFINITY
        };
        let u = by_joint.min(by_speed);
        if u.is_finite() {
            1.01 * u + 1e-300
        } else {
            1e12
        }
    };
    // Backward: the controllable sets.
    let mut reach: Vec<(f64, f64)> = vec![(0.0, 0.0); points];
    for i in (0..points - 1).rev() {
        let ds = s[i + 1] - s[i];
        let mut planes = planes_of(i, ds);
        let (lo, hi) = reach[i + 1];
        planes.push((1.0, 2.0 * ds, hi));
        planes.push((-1.0, -2.0 * ds, -lo));
        let x = x_big(i, ds, hi);
        reach[i] = x_extent(x, u_big(i, ds, x), &planes).unwrap_or((0.0, 0.0));
    }
    // Forward: the largest u that stays controllable.
    let mut x = vec![0.0; points];
    let mut u = vec![0.0; points - 1];
    for i in 0..points - 1 {
        let ds = s[i + 1] - s[i];
        let xi = x[i];
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        let mut bound = |cu: f64, rhs: f64| {
            // cu u <= rhs
            if cu > 0.0 {
                hi = hi.min(rhs / cu);
            } else if cu < 0.0 {
                lo = lo.max(rhs / cu);
            }
        };
        for (a, b, c) in planes_of(i, ds) {
            bound(b, c - a * xi);
        }
        let (rlo, rhi) = reach[i + 1];
        bound(2.0 * ds, rhi - xi);
        bound(-2.0 * ds, xi - rlo);
        let pick = if hi >= lo { hi } else { 0.5 * (lo + hi) };
        let pick = if pick.is_finite() { pick } else { 0.0 };
        u[i] = pick;
        x[i + 1] = (xi + 2.0 * ds * pick)
            .clamp(rlo.min(rhi), rhi.max(rlo))
            .max(0.0);
        if ds > 0.0 {
            u[i] = (x[i + 1] - xi) / (2.0 * ds);
        }
    }
    x[points - 1] = 0.0;
    if points >= 2 {
        let ds = s[points - 1] - s[points - 2];
        if ds > 0.0 {
            u[points - 2] = (x[points - 1] - x[points - 2]) / (2.0 * ds);
        }
    }
    let mut t = vec![0.0; points];
    for i in 0..points - 1 {
        let ds = s[i + 1] - s[i];
        let v = x[i].sqrt() + x[i + 1].sqrt();
        t[i + 1] = t[i] + if v > 0.0 { 2.0 * ds / v } else { 0.0 };
    }
    let profile = Profile { s, x, u, t };
    keeps_limits(&profile, &ends, vmax, amax).then_some(profile)
}

/// Whether a TOPP-RA profile is a motion within the limits: finite, every
/// interval of positive length passed at a positive speed (not in no
/// time), and at both ends of every interval each joint's speed and
/// acceleration within its limit (to 1e-3 of it, well inside the safety
/// factor; and the rounding of the terms).
fn keeps_limits(
    profile: &Profile,
    ends: &[[(Vec<f64>, Vec<f64>); 2]],
    vmax: &[f64],
    amax: &[f64],
) -> bool {
    let Profile { s, x, u, t } = profile;
    if !(x.iter().chain(u).chain(t).all(|v| v.is_finite()) && x.iter().all(|&v| v >= 0.0)) {
        return false;
    }
    ends.iter().enumerate().all(|(i, pair)| {
        if s[i + 1] > s[i] && x[i] + x[i + 1] <= 0.0 {
            return false;
        }
        pair.iter().zip([x[i], x[i + 1]]).all(|((d1, d2), xe)| {
            (0..vmax.len()).all(|j| {
                let speed = d1[j].abs() * xe.sqrt();
                let (a, b) = (d1[j] * u[i], d2[j] * xe);
                let slack = 1e-9 * (a.abs() + b.abs());
                speed <= vmax[j] * (1.0 + 1e-3) && (a + b).abs() <= amax[j] * (1.0 + 1e-3) + slack
            })
        })
    })
}

/// The exact time-optimal law along a section that is one straight line
/// of length `length` whose joints move by `delta` (the line's end minus
/// its start), from rest to rest: accelerate at the largest s_ddot all
/// joints allow, coast at the largest s_dot, decelerate. A closed form,
/// exact at every scale: what the planner falls back to where TOPP-RA's
/// grid fails.
fn line_profile(length: f64, delta: &[f64], vmax: &[f64], amax: &[f64]) -> Profile {
    // Per unit of s the joints move by delta / length (a unit vector).
    let (mut accel, mut speed) = (f64::INFINITY, f64::INFINITY);
    for (j, &d) in delta.iter().enumerate() {
        let rate = (d / length).abs();
        if rate > 0.0 {
            accel = accel.min(amax[j] / rate);
            speed = speed.min(vmax[j] / rate);
        }
    }
    let interval = |s: Vec<f64>, x: Vec<f64>, u: Vec<f64>| {
        let mut t = vec![0.0; s.len()];
        for i in 0..s.len() - 1 {
            let v = x[i].sqrt() + x[i + 1].sqrt();
            t[i + 1] = t[i]
                + if v > 0.0 {
                    2.0 * (s[i + 1] - s[i]) / v
                } else {
                    0.0
                };
        }
        Profile { s, x, u, t }
    };
    if !(accel.is_finite() && speed.is_finite() && length > 0.0) {
        return interval(vec![0.0, length], vec![0.0, 0.0], vec![0.0]);
    }
    // Accelerating to the top speed covers speed^2 / (2 accel) of s.
    let ramp = 0.5 * (speed / accel) * speed;
    if 2.0 * ramp >= length {
        let half = 0.5 * length;
        interval(
            vec![0.0, half, length],
            vec![0.0, 2.0 * accel * half, 0.0],
            vec![accel, -accel],
        )
    } else {
        let x = speed * speed;
        interval(
            vec![0.0, ramp, length - ramp, length],
            vec![0.0, x, x, 0.0],
            vec![accel, 0.0, -accel],
        )
    }
}

/// A continuous, time-optimal trajectory along a smoothed path: position,
/// velocity and acceleration at any time (internal units, seconds).
///
/// With the `serde` feature it serialises as its internal representation
/// (the blended path's pieces, the time law's grids, the sampling), and
/// deserialises only when that representation has the shape a planner
/// produces (else an error, never a trajectory whose methods panic).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "serde_repr::TrajectoryRepr")
)]
pub struct Trajectory {
    sections: Vec<(Section, Profile)>,
    /// Uniform slow-down applied for a jerk limit (1: none).
    scale: f64,
    dof: usize,
    /// The sampling step of each section and the rest at each stop
    /// between sections (the longer neighbouring step), seconds.
    steps: Vec<(usize, f64)>,
    dwells: Vec<f64>,
}

/// A configuration of a trajectory with its derivatives.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TrajectoryState {
    /// Joint values, internal units.
    pub q: Vec<f64>,
    /// Joint velocities, internal units per second.
    pub qd: Vec<f64>,
    /// Joint accelerations, internal units per second squared.
    pub qdd: Vec<f64>,
}

impl Trajectory {
    /// The motion's duration, seconds.
    pub fn duration(&self) -> f64 {
        let sections: f64 = self.sections.iter().map(|(_, p)| p.duration()).sum();
        self.scale * sections + self.dwells.iter().sum::<f64>()
    }

    /// How many times the arm stops between the start and the end.
    pub fn stops(&self) -> usize {
        self.sections.len().saturating_sub(1)
    }

    /// The state at time `t` (clamped to [0, duration]).
    pub fn at(&self, t: f64) -> TrajectoryState {
        let mut rest = t.max(0.0);
        let n = self.dof;
        let (mut q, mut d1, mut d2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for (i, (section, profile)) in self.sections.iter().enumerate() {
            let length = self.scale * profile.duration();
            let last = i + 1 == self.sections.len();
            if rest <= length || last {
                let (s, sd, sdd) = profile.at((rest / self.scale).min(profile.duration()));
                let (k, u) = section.locate(s);
                section.eval_at(k, u, &mut q, &mut d1, &mut d2);
                let (sd, sdd) = (sd / self.scale, sdd / (self.scale * self.scale));
                let qd = d1.iter().map(|d| d * sd).collect();
                let qdd = d1
                    .iter()
                    .zip(&d2)
                    .map(|(a, b)| a * sdd + b * sd * sd)
                    .collect();
                return TrajectoryState { q, qd, qdd };
            }
            rest -= length;
            let dwell = self.dwells.get(i).copied().unwrap_or(0.0);
            if rest <= dwell {
                let (k, u) = (section.pieces.len() - 1, 1.0);
                section.eval_at(k, u, &mut q, &mut d1, &mut d2);
                return TrajectoryState {
                    q,
                    qd: vec![0.0; n],
                    qdd: vec![0.0; n],
                };
            }
            rest -= dwell;
        }
        TrajectoryState {
            q,
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
        }
    }
}

/// One piece of a trajectory's geometric path in the power basis of the
/// path parameter s: q(s) = c0 + c1 (s - start) + c2 (s - start)^2 on
/// [start, end] (internal units; s is the parameter the time law follows,
/// the joint-space length along straight pieces).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PathPiece {
    /// s where the piece starts.
    pub start: f64,
    /// s where it ends.
    pub end: f64,
    /// c0, c1 and c2, one value per joint each.
    pub coefficients: [Vec<f64>; 3],
}

impl Trajectory {
    /// The smoothed geometric path the time law follows, one list of pieces
    /// per section between stops (a single section unless a corner could
    /// not be blended), s starting at 0 in each: what another time law
    /// (TOPP-RA's reference implementation, say) can be given to time the
    /// same path.
    pub fn path_sections(&self) -> Vec<Vec<PathPiece>> {
        self.sections
            .iter()
            .map(|(section, _)| {
                section
                    .pieces
                    .iter()
                    .zip(section.starts.windows(2))
                    .map(|(piece, s)| {
                        let len = s[1] - s[0];
                        let inv = if len > 0.0 { 1.0 / len } else { 0.0 };
                        let coefficients = match piece {
                            Piece::Line { a, b } => [
                                a.clone(),
                                a.iter().zip(b).map(|(x, y)| (y - x) * inv).collect(),
                                vec![0.0; a.len()],
                            ],
                            Piece::Blend { p0, c, p1 } => [
                                p0.clone(),
                                p0.iter().zip(c).map(|(x, y)| 2.0 * (y - x) * inv).collect(),
                                p0.iter()
                                    .zip(c)
                                    .zip(p1)
                                    .map(|((x, y), z)| (x - 2.0 * y + z) * inv * inv)
                                    .collect(),
                            ],
                        };
                        PathPiece {
                            start: s[0],
                            end: s[1],
                            coefficients,
                        }
                    })
                    .collect()
            })
            .collect()
    }

    /// How long the arm rests at each stop between sections, seconds.
    pub fn dwells(&self) -> &[f64] {
        &self.dwells
    }

    /// The uniform slow-down applied for a jerk limit (1: none): the
    /// sections take this many times their time-optimal durations.
    pub fn slow_down(&self) -> f64 {
        self.scale
    }
}

/// The blended path of `vertices` with blend sizes `d` (one per interior
/// vertex, 0 for a corner), as sections between the corners, each with the
/// interior vertex (0-based) of each of its blends.
fn sections_of(vertices: &[Vec<f64>], d: &[f64]) -> Vec<(Section, Vec<Option<usize>>)> {
    let mut sections = Vec::new();
    let mut pieces: Vec<Piece> = Vec::new();
    let mut owners: Vec<Option<usize>> = Vec::new();
    let mut from = vertices[0].clone();
    for k in 1..vertices.len() {
        let v = &vertices[k];
        if k + 1 == vertices.len() {
            if distance(&from, v) > 0.0 {
                pieces.push(Piece::Line {
                    a: from.clone(),
                    b: v.clone(),
                });
                owners.push(None);
            }
            break;
        }
        let prev = &vertices[k - 1];
        let next = &vertices[k + 1];
        let dk = d[k - 1];
        if dk <= 0.0 {
            if distance(&from, v) > 0.0 {
                pieces.push(Piece::Line {
                    a: from.clone(),
                    b: v.clone(),
                });
                owners.push(None);
            }
            if !pieces.is_empty() {
                sections.push((
                    Section::new(std::mem::take(&mut pieces)),
                    std::mem::take(&mut owners),
                ));
            }
            from = v.clone();
            continue;
        }
        let (li, lo) = (distance(prev, v), distance(v, next));
        let p0: Vec<f64> = v
            .iter()
            .zip(prev)
            .map(|(a, b)| a + (b - a) * dk / li)
            .collect();
        let p1: Vec<f64> = v
            .iter()
            .zip(next)
            .map(|(a, b)| a + (b - a) * dk / lo)
            .collect();
        if distance(&from, &p0) > 0.0 {
            pieces.push(Piece::Line {
                a: from.clone(),
                b: p0.clone(),
            });
            owners.push(None);
        }
        pieces.push(Piece::Blend {
            p0,
            c: v.clone(),
            p1: p1.clone(),
        });
        owners.push(Some(k - 1));
        from = p1;
    }
    if !pieces.is_empty() {
        sections.push((Section::new(pieces), owners));
    }
    sections
}

/// Whether the blend at an interior vertex is certified free.
fn blend_free(checker: &CollisionChecker, p0: &[f64], c: &[f64], p1: &[f64]) -> bool {
    let speed: Vec<f64> = (0..c.len())
        .map(|i| 2.0 * (c[i] - p0[i]).abs().max((p1[i] - c[i]).abs()))
        .collect();
    let largest: Vec<f64> = (0..c.len())
        .map(|i| p0[i].abs().max(c[i].abs()).max(p1[i].abs()))
        .collect();
    let piece = Piece::Blend {
        p0: p0.to_vec(),
        c: c.to_vec(),
        p1: p1.to_vec(),
    };
    let n = c.len();
    let at = |u: f64, q: &mut [f64]| {
        let (mut d1, mut d2) = (vec![0.0; n], vec![0.0; n]);
        piece.eval(u, q, &mut d1, &mut d2);
    };
    checker
        .check_curve(&at, &speed, &largest, &MotionOptions::default())
        .is_free()
}

/// The blend point of vertex k (interior, 1-based index into vertices)
/// with size `dk`: (p0, p1).
fn blend_ends(vertices: &[Vec<f64>], k: usize, dk: f64) -> (Vec<f64>, Vec<f64>) {
    let (prev, v, next) = (&vertices[k - 1], &vertices[k], &vertices[k + 1]);
    let (li, lo) = (distance(prev, v), distance(v, next));
    let p0 = v
        .iter()
        .zip(prev)
        .map(|(a, b)| a + (b - a) * dk / li)
        .collect();
    let p1 = v
        .iter()
        .zip(next)
        .map(|(a, b)| a + (b - a) * dk / lo)
        .collect();
    (p0, p1)
}

impl Trajectory {
    fn new(sections: Vec<(Section, Profile)>, dof: usize) -> Trajectory {
        Trajectory {
            sections,
            scale: 1.0,
            dof,
            steps: Vec::new(),
            dwells: Vec::new(),
        }
    }

    /// Fixes the sampling: equal steps of at most `dt_max` per section, and
    /// at each stop a rest as long as the longer neighbouring step. `false`,
    /// with nothing changed, where that takes more waypoints than a plan
    /// may have ([`max_waypoints`]).
    fn set_sampling(&mut self, dt_max: f64) -> bool {
        let limit = max_waypoints(self.dof) as f64;
        let mut total = 0.0;
        let mut steps = Vec::with_capacity(self.sections.len());
        for (_, p) in &self.sections {
            let duration = self.scale * p.duration();
            let count = (duration / dt_max).ceil().max(1.0);
            // A section's samples: its start, then one per step.
            total += count + 1.0;
            if crate::timing::exceeds(total, limit) {
                return false;
            }
            steps.push((count as usize, duration / count));
        }
        self.steps = steps;
        self.dwells = self.steps.windows(2).map(|w| w[0].1.max(w[1].1)).collect();
        true
    }
}

/// The samples of `trajectory` (see [`Trajectory::set_sampling`]), each with
/// the section and piece it lies on.
fn sample(trajectory: &Trajectory) -> Vec<(Waypoint, usize, usize)> {
    let mut out = Vec::new();
    let mut t0 = 0.0;
    let n = trajectory.dof;
    let (mut q, mut d1, mut d2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for (si, ((section, profile), &(count, dt))) in trajectory
        .sections
        .iter()
        .zip(&trajectory.steps)
        .enumerate()
    {
        if si > 0 {
            t0 += trajectory.dwells[si - 1];
        }
        for k in 0..=count {
            let t = k as f64 * dt;
            let (s, sd, _) = profile.at((t / trajectory.scale).min(profile.duration()));
            let (piece, u) = section.locate(s);
            section.eval_at(piece, u, &mut q, &mut d1, &mut d2);
            let exact = match k {
                // The section's start exactly (the start, or a stop).
                0 => section.start(),
                // The section's end exactly (the goal, or a stop).
                _ if k == count => section.end(),
                _ => None,
            };
            if let Some(exact) = exact {
                q.copy_from_slice(exact);
            }
            let qd = if k == 0 || k == count {
                vec![0.0; n]
            } else {
                d1.iter().map(|d| d * sd / trajectory.scale).collect()
            };
            out.push((
                Waypoint {
                    t: t0 + t,
                    q: q.clone(),
                    qd,
                },
                si,
                piece,
            ));
        }
        t0 += count as f64 * dt;
    }
    out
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
    let safety = if timing.safety > 0.0 && timing.safety <= 1.0 {
        timing.safety
    } else {
        0.98
    };
    // Limits beyond RATE_CAP (file limits may be any finite number) are
    // taken as RATE_CAP: a lower limit is kept too, and the squares of
    // the time law stay finite.
    let vmax: Vec<f64> = vmax.iter().map(|v| (safety * v).min(RATE_CAP)).collect();
    let amax: Vec<f64> = amax.iter().map(|a| (safety * a).min(RATE_CAP)).collect();
    let dt_max = if timing.dt > 0.0 { timing.dt } else { 0.01 };
    // Consecutive duplicates removed.
    let mut vertices: Vec<Vec<f64>> = Vec::with_capacity(path.len());
    for q in path {
        if vertices.last().is_none_or(|p| p != q) {
            vertices.push(q.clone());
        }
    }
    if vertices.len() < 2 {
        let q = vertices.first().cloned().unwrap_or_else(|| vec![0.0; n]);
        let trajectory = Trajectory::new(Vec::new(), n);
        let only = Waypoint {
            t: 0.0,
            q,
            qd: vec![0.0; n],
        };
        return Ok((trajectory, vec![only]));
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
        let samples = sample(&trajectory);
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

/// How many times [`jerk_scale`] slows a trajectory down before it gives up.
const JERK_ROUNDS: usize = 64;

/// Why [`jerk_scale`] could not meet the jerk limits.
enum JerkFailure {
    /// Slowed down, the motion needs more waypoints than a plan may have.
    TooLong,
    /// Still over a limit after [`JERK_ROUNDS`] slow-downs.
    NotMet,
}

/// Slows `trajectory` down uniformly until the finite-difference jerk of
/// its samples (over four waypoints at equal steps) meets every joint's
/// `max_jerk` (scaled by `safety`).
fn jerk_scale(
    robot: &Robot,
    trajectory: &mut Trajectory,
    dt_max: f64,
    safety: f64,
) -> Result<(), JerkFailure> {
    let jerk: Vec<(usize, f64)> = robot
        .joints()
        .iter()
        .enumerate()
        .filter_map(|(i, j)| j.max_jerk().map(|l| (i, safety * l)))
        .collect();
    if jerk.is_empty() {
        return Ok(());
    }
    for round in 0..JERK_ROUNDS {
        if !trajectory.set_sampling(dt_max) {
            return Err(JerkFailure::TooLong);
        }
        let samples: Vec<Waypoint> = sample(trajectory).into_iter().map(|s| s.0).collect();
        let mut worst: f64 = 0.0;
        for w in samples.windows(4) {
            let Some(dt) = equal_steps(w) else { continue };
            for &(i, limit) in &jerk {
                let j = third_difference(w, i) / (dt * dt * dt);
                worst = worst.max(j.abs() / limit);
            }
        }
        if worst <= 1.0 {
            return Ok(());
        }
        // Jerk of the steps falls with the square of the slow-down (the
        // acceleration jumps shrink, the steps stay near dt_max); after a
        // few rounds, as fast as it may fall (with the first power).
        let factor = if round < 8 { worst.sqrt() } else { worst };
        trajectory.scale *= factor * 1.01;
    }
    Err(JerkFailure::NotMet)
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
