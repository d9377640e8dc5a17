//! The time law of one section: TOPP-RA on a grid of the path parameter
//! (the backward pass of controllable sets, the forward pass of the
//! largest acceleration), its check against the limits, and the exact
//! closed form of a straight section (the fallback).

use super::TrajectoryOptions;
use super::path::{Piece, Section};

/// How much larger than the bound the acceleration limits give on x =
/// s_dot^2 TOPP-RA's clipping box may be (see [`topp`]): loose enough that
/// the box of an everyday scene is the speed bound as it always was, tight
/// enough that the clipping keeps 1e-6 of the polygon's size where the
/// acceleration limits are tiny.
const BOX_SLACK: f64 = 1e6;

/// The time law of one section: the TOPP-RA grid, x = s_dot^2 at each
/// point, u = s_ddot per interval, and the time at each point.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(super) struct Profile {
    pub(super) s: Vec<f64>,
    pub(super) x: Vec<f64>,
    pub(super) u: Vec<f64>,
    pub(super) t: Vec<f64>,
}

impl Profile {
    pub(super) fn duration(&self) -> f64 {
        self.t.last().copied().unwrap_or(0.0)
    }

    /// (s, s_dot, s_ddot) at time t in [0, duration].
    pub(super) fn at(&self, t: f64) -> (f64, f64, f64) {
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
pub(super) fn topp(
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
pub(super) fn line_profile(length: f64, delta: &[f64], vmax: &[f64], amax: &[f64]) -> Profile {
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
