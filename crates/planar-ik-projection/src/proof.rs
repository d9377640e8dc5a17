//! Proofs by branch and bound over the joint box: that no joint vector
//! within limits meets a target within the tolerance, and provable bounds
//! of the distance a chain spans.
//!
//! Both rest on one Lipschitz bound. Turning revolute joint i by delta
//! moves every later point of the chain along an arc of radius at most
//! L_i (the sum of the longest lengths of the units from i on), so by at
//! most L_i |delta|; sliding prismatic joint i by delta moves it by
//! |delta|. Changing the joints one after the other, from the centre of a
//! cell of the box to any point of it, moves the end by at most
//! sum_i L_i w_i (w_i the cell's half-widths), and the orientation, which
//! is linear in q, by at most the sum of the revolute half-widths. A cell
//! whose centre misses the target by more than that plus the tolerance
//! holds no answer; a cell whose centre meets it is an answer. Cells are
//! split along their widest dimension (scaled by the bound), best first.
//! The bounds hold for any chain and any limits, so the proofs are exact
//! up to the rounding of the FK at the cell centres (about 1e-16 of the
//! reach), which the caller's margins cover.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use planar_geometry::{DVec2, Transform2, wrap_angle};
use planar_kinematics::{Joint, JointKind};

use crate::tolerance::Tolerance;

/// What the search over the box found.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Verdict {
    /// A joint vector within limits meeting the target within the
    /// tolerance.
    Met(Vec<f64>),
    /// Proven: no joint vector within limits meets it.
    Impossible,
    /// The cell budget ran out first.
    Undecided,
}

/// A cell of the box and its priority: the lower bound of a span, or the
/// normalised error at its centre.
#[derive(Debug, Clone)]
struct Cell {
    lo: Vec<f64>,
    hi: Vec<f64>,
    bound: f64,
    /// The representative of the eliminated joint's angle (see
    /// [`search`]).
    k: f64,
    /// Whether the eliminated joint's angle reaches past its limits in
    /// the cell.
    straddles: bool,
}

impl PartialEq for Cell {
    fn eq(&self, other: &Cell) -> bool {
        self.bound.total_cmp(&other.bound) == Ordering::Equal
    }
}

impl Eq for Cell {}

impl PartialOrd for Cell {
    fn partial_cmp(&self, other: &Cell) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Cell {
    /// Reversed: the heap pops the smallest key first.
    fn cmp(&self, other: &Cell) -> Ordering {
        other.bound.total_cmp(&self.bound)
    }
}

/// The Lipschitz bound of each joint of `joints` on the position of the
/// chain's end: the longest lengths of its own and the later units for a
/// revolute joint, 1 for a prismatic one.
fn levers(joints: &[Joint]) -> Vec<f64> {
    let mut out = vec![0.0; joints.len()];
    let mut after = 0.0;
    for (i, joint) in joints.iter().enumerate().rev() {
        after += joint.max_h();
        out[i] = if joint.is_revolute() { after } else { 1.0 };
    }
    out
}

/// End pose of `joints` from `base` at `q`.
fn end(joints: &[Joint], base: Transform2, q: &[f64]) -> Transform2 {
    let mut c = base.angle;
    let mut p = base.translation;
    for (joint, &v) in joints.iter().zip(q) {
        c += joint.theta(v);
        p += joint.h(v) * DVec2::from_angle(c);
    }
    Transform2::new(c, p)
}

/// Splits `cell` in two along its widest dimension by `weight`; `None`
/// when it has no width left.
fn split(cell: &Cell, weight: &[f64]) -> Option<[(Vec<f64>, Vec<f64>); 2]> {
    let (k, w) = (0..cell.lo.len())
        .map(|i| (i, (cell.hi[i] - cell.lo[i]) * weight[i]))
        .max_by(|a, b| a.1.total_cmp(&b.1))?;
    if w <= 0.0 {
        return None;
    }
    let mid = 0.5 * (cell.lo[k] + cell.hi[k]);
    let mut left_hi = cell.hi.clone();
    left_hi[k] = mid;
    let mut right_lo = cell.lo.clone();
    right_lo[k] = mid;
    Some([(cell.lo.clone(), left_hi), (right_lo, cell.hi.clone())])
}

fn centre(lo: &[f64], hi: &[f64]) -> Vec<f64> {
    lo.iter().zip(hi).map(|(a, b)| 0.5 * (a + b)).collect()
}

/// Searches the joint box of `joints` (from `base`) for a joint vector
/// whose end is within `tol.position` of `position` and, when `phi` is
/// given, whose orientation is within `tol.orientation` of it; at most
/// `budget` cells. A centre within `accept` (a fraction <= 1) of the
/// tolerance is returned as met.
///
/// In pose mode the orientation, linear in q, eliminates the last movable
/// revolute joint o: a cell covers the other joints, and joint o takes
/// theta_o = phi + 2 pi k - S (S the turn of the others, k fixed per cell),
/// clamped into its limits. Clamping moves theta_o towards any value
/// within the limits, so a joint vector meeting the target is within
/// `L_o tol.orientation` of the cell's eliminated one: the position test
/// leaves that much more room. Without the elimination the cells would
/// have to resolve the orientation's thin slab along its whole length.
pub(crate) fn search(
    joints: &[Joint],
    base: Transform2,
    position: DVec2,
    phi: Option<f64>,
    tol: Tolerance,
    accept: f64,
    budget: usize,
) -> Verdict {
    let n = joints.len();
    let lever = levers(joints);
    let tp = tol.position.max(f64::MIN_POSITIVE);
    let to = tol.orientation.max(f64::MIN_POSITIVE);
    let movable = |j: &Joint| j.is_revolute() && j.min() < j.max();
    let o = phi.and_then(|_| joints.iter().rposition(movable));
    if let (Some(phi), None) = (phi, o) {
        // The orientation cannot change: it meets phi or nothing does.
        let mid: Vec<f64> = joints.iter().map(Joint::min).collect();
        if wrap_angle(end(joints, base, &mid).angle - phi).abs() > to {
            return Verdict::Impossible;
        }
    }
    // Effective levers of the searched joints: a revolute joint turns the
    // eliminated one back by as much.
    let lever_o = o.map_or(0.0, |o| lever[o]);
    let effective: Vec<f64> = (0..n)
        .map(|j| match o {
            Some(o) if j == o => 0.0,
            Some(_) if joints[j].is_revolute() => lever[j] + lever_o,
            _ => lever[j],
        })
        .collect();
    let fixed_turn: f64 = joints
        .iter()
        .filter_map(|jt| match jt.kind() {
            JointKind::Prismatic { angle } => Some(angle),
            JointKind::Revolute { .. } => None,
        })
        .sum();
    // The turn of the searched joints at q, and its half-width over a cell.
    let others_turn = |q: &[f64]| -> f64 {
        base.angle
            + fixed_turn
            + joints
                .iter()
                .zip(q)
                .enumerate()
                .filter(|&(j, (jt, _))| Some(j) != o && jt.is_revolute())
                .map(|(_, (_, v))| v)
                .sum::<f64>()
    };
    let turn_width = |lo: &[f64], hi: &[f64]| -> f64 {
        (0..n)
            .filter(|&j| Some(j) != o && joints[j].is_revolute())
            .map(|j| 0.5 * (hi[j] - lo[j]))
            .sum()
    };
    // Distance of an angle from joint o's limits.
    let outside = |u: f64| -> f64 {
        o.map_or(0.0, |o| {
            let (a, b) = (joints[o].min(), joints[o].max());
            (a - u).max(u - b).max(0.0)
        })
    };
    // Assessment of a cell (k: the representative of joint o's angle):
    // (lower bound of the normalised error, priority, whether the cell
    // straddles joint o's limits, the answer at its centre if met).
    let assess = |lo: &[f64], hi: &[f64], k: f64| -> (f64, f64, bool, Option<Vec<f64>>) {
        let mut q = centre(lo, hi);
        let mut ori_bound = f64::NEG_INFINITY;
        let mut straddles = false;
        let mut miss = 0.0;
        if let (Some(o), Some(phi)) = (o, phi) {
            let u = phi + k * std::f64::consts::TAU - others_turn(&q);
            let w = turn_width(lo, hi);
            miss = outside(u);
            ori_bound = (miss - w) / to;
            straddles = outside(u - w) > 0.0 || outside(u + w) > 0.0;
            q[o] = u.clamp(joints[o].min(), joints[o].max());
        }
        let e = end(joints, base, &q);
        let slack_p: f64 = (0..n).map(|j| 0.5 * (hi[j] - lo[j]) * effective[j]).sum();
        let pe = e.translation.distance(position);
        let oe = phi.map_or(0.0, |phi| wrap_angle(e.angle - phi).abs());
        let bound = ((pe - slack_p - lever_o * to) / tp).max(ori_bound);
        let bound = if o.is_none() {
            bound.max((oe - turn_width(lo, hi)) / to)
        } else {
            bound
        };
        let priority = (pe / tp).max(miss / to);
        let met = pe <= accept * tp && oe <= accept * to;
        (bound, priority, straddles, met.then_some(q))
    };
    // Cells: the whole box once per representative k of joint o's angle.
    let lo: Vec<f64> = (0..n)
        .map(|j| if Some(j) == o { 0.0 } else { joints[j].min() })
        .collect();
    let hi: Vec<f64> = (0..n)
        .map(|j| if Some(j) == o { 0.0 } else { joints[j].max() })
        .collect();
    let ks: Vec<f64> = match (o, phi) {
        (Some(o), Some(phi)) => {
            let s_mid = others_turn(&centre(&lo, &hi));
            let w = turn_width(&lo, &hi);
            let (a, b) = (joints[o].min() - to, joints[o].max() + to);
            // phi + 2 pi k - S within [a, b] for some S in s_mid +- w.
            let k_lo = ((a - phi + s_mid - w) / std::f64::consts::TAU).ceil();
            let k_hi = ((b - phi + s_mid + w) / std::f64::consts::TAU).floor();
            if !(k_lo.is_finite() && k_hi.is_finite()) || k_hi - k_lo > 64.0 {
                return Verdict::Undecided;
            }
            let mut ks = Vec::new();
            let mut k = k_lo;
            while k <= k_hi {
                ks.push(k);
                k += 1.0;
            }
            ks
        }
        _ => vec![0.0],
    };
    let mut heap = BinaryHeap::new();
    for &k in &ks {
        let (bound, priority, straddles, met) = assess(&lo, &hi, k);
        if let Some(q) = met {
            return Verdict::Met(q);
        }
        if bound.is_nan() {
            return Verdict::Undecided;
        }
        if bound <= 1.0 {
            heap.push(Cell {
                lo: lo.clone(),
                hi: hi.clone(),
                bound: priority,
                k,
                straddles,
            });
        }
    }
    let weight = |straddles: bool| -> Vec<f64> {
        (0..n)
            .map(|j| {
                let ori = if (straddles || o.is_none()) && phi.is_some() && joints[j].is_revolute()
                {
                    1.0 / to
                } else {
                    0.0
                };
                (effective[j] / tp).max(ori)
            })
            .collect()
    };
    let weights = [weight(false), weight(true)];
    let mut spent = 0;
    while let Some(cell) = heap.pop() {
        let Some(halves) = split(&cell, &weights[usize::from(cell.straddles)]) else {
            // A point that is not met: nothing more to learn from it.
            continue;
        };
        for (lo, hi) in halves {
            spent += 1;
            if spent > budget {
                return Verdict::Undecided;
            }
            let (bound, priority, straddles, met) = assess(&lo, &hi, cell.k);
            if let Some(q) = met {
                return Verdict::Met(q);
            }
            if bound <= 1.0 {
                heap.push(Cell {
                    lo,
                    hi,
                    bound: priority,
                    k: cell.k,
                    straddles,
                });
            }
        }
    }
    Verdict::Impossible
}

/// Provable bounds (lower, upper) of the distance from the start of
/// `joints` to their end over the joint box, to within `gap` (length
/// units) or what `budget` cells allow. Each is at least as tight as the
/// trivial bounds (0 or the longest length less the others; the sum of
/// the longest lengths). The first joint's own turn is ignored where it is
/// revolute (it turns the whole chain).
pub(crate) fn span_bounds(joints: &[Joint], gap: f64, budget: usize) -> (f64, f64) {
    let upper_trivial: f64 = joints.iter().map(Joint::max_h).sum();
    let lower_trivial = joints
        .iter()
        .map(|j| j.min_h() - (upper_trivial - j.max_h()))
        .fold(0.0f64, f64::max);
    if joints.is_empty() {
        return (0.0, 0.0);
    }
    let lever = levers(joints);
    let skip_first = joints[0].is_revolute();
    let distance = |q: &[f64]| end(joints, Transform2::IDENTITY, q).translation.length();
    let bounds = |lo: &[f64], hi: &[f64]| -> (f64, f64, f64) {
        let q = centre(lo, hi);
        let d = distance(&q);
        let slack: f64 = lo
            .iter()
            .zip(hi)
            .zip(&lever)
            .enumerate()
            .filter(|(i, _)| !(skip_first && *i == 0))
            .map(|(_, ((a, b), l))| 0.5 * (b - a) * l)
            .sum();
        (d, d - slack, d + slack)
    };
    let mut lo: Vec<f64> = joints.iter().map(Joint::min).collect();
    let mut hi: Vec<f64> = joints.iter().map(Joint::max).collect();
    if skip_first {
        lo[0] = 0.0;
        hi[0] = 0.0;
    }
    let weight: Vec<f64> = lever.clone();
    let extreme = |minimise: bool| -> f64 {
        let sign = if minimise { 1.0 } else { -1.0 };
        let (d, l, u) = bounds(&lo, &hi);
        // Work with f = sign * d: its lower bound per cell is `key`.
        let key = |l: f64, u: f64| if minimise { l } else { -u };
        let mut best = sign * d;
        let mut heap = BinaryHeap::new();
        heap.push(Cell {
            lo: lo.clone(),
            hi: hi.clone(),
            bound: key(l, u),
            k: 0.0,
            straddles: false,
        });
        let mut spent = 0;
        while let Some(cell) = heap.pop() {
            if cell.bound >= best - gap {
                // Every cell left is within the gap of the best found.
                return sign * cell.bound;
            }
            let Some(halves) = split(&cell, &weight) else {
                continue;
            };
            for (a, b) in halves {
                spent += 1;
                if spent > budget {
                    return sign * cell.bound;
                }
                let (d, l, u) = bounds(&a, &b);
                best = best.min(sign * d);
                heap.push(Cell {
                    lo: a,
                    hi: b,
                    bound: key(l, u),
                    k: 0.0,
                    straddles: false,
                });
            }
        }
        sign * best
    };
    let lower = extreme(true).max(lower_trivial).max(0.0);
    let upper = extreme(false).min(upper_trivial);
    (lower, upper.max(lower))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn r(link: f64, lo: f64, hi: f64) -> Joint {
        Joint::revolute_deg(link, [lo, hi]).unwrap()
    }

    #[test]
    fn span_bounds_of_a_limited_2r_arm() {
        // |e| = sqrt(a^2 + b^2 + 2ab cos theta2), theta2 in [30, 90] deg.
        let joints = [r(2.0, -180.0, 180.0), r(1.0, 30.0, 90.0)];
        let (lo, hi) = span_bounds(&joints, 1e-9, 100_000);
        let at = |deg: f64| (5.0 + 4.0 * deg.to_radians().cos()).sqrt();
        assert!(lo <= at(90.0) + 1e-12 && lo >= at(90.0) - 1e-8, "{lo}");
        assert!(hi >= at(30.0) - 1e-12 && hi <= at(30.0) + 1e-8, "{hi}");
    }

    #[test]
    fn search_proves_and_finds() {
        let joints = [r(1.0, -90.0, 90.0), r(1.0, 0.0, 90.0)];
        let tol = Tolerance::OUTPUT;
        // Reachable: theta = (10, 20) degrees.
        let q = [10f64.to_radians(), 20f64.to_radians()];
        let e = end(&joints, Transform2::IDENTITY, &q);
        let found = search(
            &joints,
            Transform2::IDENTITY,
            e.translation,
            Some(e.angle),
            tol,
            0.5,
            100_000,
        );
        let Verdict::Met(q) = found else {
            panic!("{found:?}")
        };
        let got = end(&joints, Transform2::IDENTITY, &q);
        assert!(got.translation.distance(e.translation) <= 0.5 * tol.position);
        // The elbow at -20 degrees, outside its limits: the pose fixes both
        // angles, so nothing within limits meets it.
        let q = [10f64.to_radians(), -20f64.to_radians()];
        let e = end(&joints, Transform2::IDENTITY, &q);
        let found = search(
            &joints,
            Transform2::IDENTITY,
            e.translation,
            Some(e.angle),
            tol,
            0.5,
            100_000,
        );
        assert_eq!(found, Verdict::Impossible);
        // In position mode the mirrored elbow (+20) meets it.
        let found = search(
            &joints,
            Transform2::IDENTITY,
            e.translation,
            None,
            tol,
            0.5,
            100_000,
        );
        assert!(matches!(found, Verdict::Met(_)), "{found:?}");
    }

    /// The ill-conditioned arm of the issue: links 100, 1e-3, 1e-3, each
    /// joint 1e-6 degrees inside a limit, the target rounded to 6 decimals.
    /// Only a joint vector near the corner of the box meets it, within the
    /// tolerance but not exactly.
    #[test]
    fn a_rounded_target_at_a_corner_of_an_ill_conditioned_arm_is_met() {
        let joints = [
            r(100.0, -170.0, 170.0),
            r(1e-3, -170.0, 170.0),
            r(1e-3, -170.0, 170.0),
        ];
        let position = DVec2::new(-98.480701, -17.364977);
        let phi = wrap_angle((-509.999997f64).to_radians());
        let found = search(
            &joints,
            Transform2::IDENTITY,
            position,
            Some(phi),
            Tolerance::OUTPUT,
            0.9,
            20_000,
        );
        let Verdict::Met(q) = found else {
            panic!("{found:?}")
        };
        let e = end(&joints, Transform2::IDENTITY, &q);
        assert!(e.translation.distance(position) <= 0.9e-6);
        assert!(wrap_angle(e.angle - phi).abs() <= 0.9 * Tolerance::OUTPUT.orientation);
        for (j, v) in joints.iter().zip(&q) {
            assert!(j.within_limits(*v, 0.0));
        }
    }
}
