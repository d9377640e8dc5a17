//! The analytic tail: two consecutive joints A, B that bring the end of B's
//! unit onto a point, in closed form (the paper's Section 2.3 step 3, "Round
//! 1" and "Round 2", generalised to prismatic joints).
//!
//! Given the centre `C` of joint A, the heading `c` of the link before it and
//! the point `T` that the end of joint B's unit must reach:
//!
//! - **RR** (two revolute joints, links h_A, h_B): the elbow lies on both the
//!   circle (C, h_A) and the circle (T, h_B); up to two solutions.
//! - **RP** (revolute A, prismatic B at fixed angle beta): |T - C|^2 =
//!   h_A^2 + 2 h_A s cos(beta) + s^2, a quadratic in the stroke s.
//! - **PR** (prismatic A, revolute B): the elbow C + s u lies at distance h_B
//!   from T: a line-circle intersection.
//! - **PP**: a 2 x 2 linear system (a line of solutions when both slide
//!   along the same line).
//!
//! Degenerate families (a zero-length link, coincident circles, parallel
//! slides) have a free parameter; it is chosen inside the joint limits and
//! the optional heading interval, nearest the preferred values. Only
//! solutions within the joint limits are returned.

use std::f64::consts::{PI, TAU};

use planar_geometry::DVec2;
use planar_kinematics::{Joint, JointKind};

use crate::angles::{Tol, angle_fits_eps, fit_angle_eps};

/// One solution of the tail: the two joint values and the heading after B.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TailSolution {
    pub(crate) qa: f64,
    pub(crate) qb: f64,
    pub(crate) heading: f64,
}

/// Up to four tail solutions, without allocation.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct TailSolutions {
    items: [Option<TailSolution>; 4],
    len: usize,
}

impl TailSolutions {
    fn push(&mut self, s: TailSolution) {
        if self.len < self.items.len() {
            self.items[self.len] = Some(s);
            self.len += 1;
        }
    }

    /// The solutions found.
    pub(crate) fn iter(&self) -> impl Iterator<Item = TailSolution> + '_ {
        self.items[..self.len].iter().flatten().copied()
    }
}

/// An optional interval constraint on the heading after B (radians, modulo
/// 2 pi).
pub(crate) type Heading = Option<(f64, f64)>;

fn heading_ok(heading: f64, constraint: Heading, tol: Tol) -> bool {
    constraint.is_none_or(|(lo, hi)| angle_fits_eps(heading, lo, hi, tol.angle))
}

/// A point `x` of `[lo1, hi1]` with `x + offset` congruent (mod 2 pi) to a
/// point of `[lo2, hi2]`, nearest `prefer`.
pub(crate) fn intersect_mod(
    lo1: f64,
    hi1: f64,
    lo2: f64,
    hi2: f64,
    offset: f64,
    prefer: f64,
    eps: f64,
) -> Option<f64> {
    // x + offset + 2 pi k in [lo2, hi2]  <=>  x in [lo2 - offset - 2 pi k, hi2 - offset - 2 pi k].
    let (a, b) = (lo2 - offset, hi2 - offset);
    let k_min = ((a - hi1) / TAU).floor() as i64 - 1;
    let k_max = ((b - lo1) / TAU).ceil() as i64 + 1;
    let mut best: Option<f64> = None;
    for k in k_min..=k_max {
        let shift = k as f64 * TAU;
        let lo = lo1.max(a - shift);
        let hi = hi1.min(b - shift);
        if lo <= hi + eps {
            let x = prefer.clamp(lo.min(hi), hi.max(lo));
            if best.is_none_or(|bx| (x - prefer).abs() < (bx - prefer).abs()) {
                best = Some(x);
            }
        }
    }
    best
}

/// A value in `[lo, hi]` that only turns the heading (a free angle of a
/// degenerate family): nearest `prefer`, and with `offset + value` inside
/// `heading` (modulo 2 pi) when there is one.
pub(crate) fn turn_for_heading(
    lo: f64,
    hi: f64,
    heading: Heading,
    offset: f64,
    prefer: f64,
    tol: Tol,
) -> Option<f64> {
    match heading {
        None => Some(prefer.clamp(lo, hi)),
        Some((h_lo, h_hi)) => intersect_mod(lo, hi, h_lo, h_hi, offset, prefer, tol.angle),
    }
}

/// How far outside its limits a stroke may be and still count (then clamped).
fn stroke_slack(s: f64, tol: Tol) -> f64 {
    (1e-12 * (1.0 + s.abs())).max(if tol.length > Tol::TIGHT.length {
        tol.length
    } else {
        0.0
    })
}

/// Solves the tail; `prefer` holds the preferred values of A and B (a seed
/// or the limit midpoints), used to pick representatives and free
/// parameters.
#[allow(clippy::too_many_arguments)]
pub(crate) fn solve(
    ja: &Joint,
    jb: &Joint,
    centre: DVec2,
    c: f64,
    target: DVec2,
    heading: Heading,
    prefer: [f64; 2],
    tol: Tol,
) -> TailSolutions {
    let mut out = TailSolutions::default();
    match (ja.kind(), jb.kind()) {
        (JointKind::Revolute { link: ra }, JointKind::Revolute { link: rb }) => rr(
            ja, jb, ra, rb, centre, c, target, heading, prefer, tol, &mut out,
        ),
        (JointKind::Revolute { link: ra }, JointKind::Prismatic { angle: beta }) => rp(
            ja, jb, ra, beta, centre, c, target, heading, prefer, tol, &mut out,
        ),
        (JointKind::Prismatic { angle: alpha }, JointKind::Revolute { link: rb }) => pr(
            ja, jb, alpha, rb, centre, c, target, heading, prefer, tol, &mut out,
        ),
        (JointKind::Prismatic { angle: alpha }, JointKind::Prismatic { angle: beta }) => pp(
            ja, jb, alpha, beta, centre, c, target, heading, prefer, tol, &mut out,
        ),
    }
    out
}

#[allow(clippy::too_many_arguments)]
fn rr(
    ja: &Joint,
    jb: &Joint,
    ra: f64,
    rb: f64,
    centre: DVec2,
    c: f64,
    target: DVec2,
    heading: Heading,
    prefer: [f64; 2],
    tol: Tol,
    out: &mut TailSolutions,
) {
    let w = target - centre;
    let d = w.length();
    let scale = 1.0 + ra + rb + d;
    let zero = (1e-12 * scale).max(1e-15);
    let (a_lo, a_hi, b_lo, b_hi) = (ja.min(), ja.max(), jb.min(), jb.max());
    let mut emit = |theta_a: f64, theta_b: f64| {
        let (Some(qa), Some(qb)) = (
            fit_angle_eps(theta_a, a_lo, a_hi, prefer[0], tol.angle),
            fit_angle_eps(theta_b, b_lo, b_hi, prefer[1], tol.angle),
        ) else {
            return;
        };
        let h = c + qa + qb;
        if heading_ok(h, heading, tol) {
            out.push(TailSolution { qa, qb, heading: h });
        }
    };
    if ra <= zero {
        // The elbow is the centre: only |T - C| = h_B is reachable, and only
        // theta_A + theta_B matters.
        if (d - rb).abs() > tol.length {
            return;
        }
        if rb > zero && d > zero {
            let sum = w.y.atan2(w.x) - c;
            // theta_B = sum - theta_A in B's limits <=> theta_A in sum - [b_lo, b_hi].
            if let Some(qa) = intersect_mod(
                a_lo,
                a_hi,
                sum - b_hi,
                sum - b_lo,
                0.0,
                prefer[0],
                tol.angle,
            ) {
                emit(qa, sum - qa);
            }
        } else {
            // Both links vanish (the target is the centre): the sum only
            // turns the heading.
            let (s_lo, s_hi) = (a_lo + b_lo, a_hi + b_hi);
            let want = prefer[0] + prefer[1];
            let sum = turn_for_heading(s_lo, s_hi, heading, c, want, tol);
            if let Some(sum) = sum {
                // The heading's tolerance may put `sum` a rounding outside
                // [s_lo, s_hi], which would leave the split an empty range.
                let sum = sum.clamp(s_lo, s_hi);
                let (lo, hi) = (a_lo.max(sum - b_hi), a_hi.min(sum - b_lo));
                let qa = if lo <= hi {
                    prefer[0].clamp(lo, hi)
                } else {
                    0.5 * (lo + hi)
                };
                emit(qa, sum - qa);
            }
        }
        return;
    }
    if rb <= zero {
        // The end is the elbow: |T - C| = h_A, theta_B only turns the heading.
        if (d - ra).abs() > tol.length {
            return;
        }
        let theta_a = w.y.atan2(w.x) - c;
        let Some(qa) = fit_angle_eps(theta_a, a_lo, a_hi, prefer[0], tol.angle) else {
            return;
        };
        let qb = turn_for_heading(b_lo, b_hi, heading, c + qa, prefer[1], tol);
        if let Some(qb) = qb {
            emit(qa, qb);
        }
        return;
    }
    if d <= zero {
        // Target at the centre: needs h_A = h_B, elbow anywhere, theta_B = pi.
        if (ra - rb).abs() > tol.length {
            return;
        }
        let Some(qb) = fit_angle_eps(PI, b_lo, b_hi, prefer[1], tol.angle) else {
            return;
        };
        let qa = turn_for_heading(a_lo, a_hi, heading, c + qb, prefer[0], tol);
        if let Some(qa) = qa {
            emit(qa, qb);
        }
        return;
    }
    // General case: circle (C, ra) meets circle (T, rb). The elbow lies
    // `along` the centre line and `h` across it.
    let Some((along, h)) = elbow(ra, rb, d, tol) else {
        return;
    };
    let dir = w.y.atan2(w.x);
    let spread = h.atan2(along);
    let u = w / d;
    let across = DVec2::new(-u.y, u.x);
    for sign in [1.0, -1.0] {
        let elbow_angle = dir + sign * spread;
        // The elbow from the construction itself (no trigonometry): along
        // the centre line, then across it.
        let m = along * u + sign * h * across;
        let e = target - (centre + m);
        let theta_b = m.perp_dot(e).atan2(m.dot(e));
        emit(elbow_angle - c, theta_b);
        if h == 0.0 {
            break;
        }
    }
}

/// Where the circles (C, `ra`) and (T, `rb`), `d` apart, meet: how far
/// along the line C -> T and how far across it, or `None` when they do not
/// (beyond the rounding allowed by `tol`: a stretched or folded arm).
///
/// With links of similar lengths the textbook construction,
/// along = (d^2 + ra^2 - rb^2) / 2d and h = sqrt(ra^2 - along^2), is
/// kept (the answers of such arms stay bit for bit what they were). Where
/// one link is over 100 times the other it cancels: with links 1e6 and 1,
/// ra^2 - along^2 is ~1 out of 1e12 and keeps no digit. There both come
/// from differences of the lengths, never of their squares (Heron's
/// formula in factors, each within rounding of its true value).
fn elbow(ra: f64, rb: f64, d: f64, tol: Tol) -> Option<(f64, f64)> {
    if ra.min(rb) >= 1e-2 * ra.max(rb) {
        let along = (d * d + ra * ra - rb * rb) / (2.0 * d);
        let h2 = ra * ra - along * along;
        if h2 < 0.0 {
            let gap = if d > ra + rb {
                d - (ra + rb)
            } else {
                (ra - rb).abs() - d
            };
            if gap > tol.length {
                return None;
            }
        }
        return Some((along, h2.max(0.0).sqrt()));
    }
    let along = ((d - rb) * (d + rb) + ra * ra) / (2.0 * d);
    let (f1, f2, f3, f4) = (d + ra + rb, (d - rb) + ra, (d - ra) + rb, (ra - d) + rb);
    let gap = -(f2.min(f3).min(f4));
    if gap > tol.length {
        return None;
    }
    let h = if gap > 0.0 {
        0.0
    } else {
        (f1 * f2).sqrt() * (f3 * f4).sqrt() / (2.0 * d)
    };
    Some((along, h))
}

#[allow(clippy::too_many_arguments)]
fn rp(
    ja: &Joint,
    jb: &Joint,
    ra: f64,
    beta: f64,
    centre: DVec2,
    c: f64,
    target: DVec2,
    heading: Heading,
    prefer: [f64; 2],
    tol: Tol,
    out: &mut TailSolutions,
) {
    // T - C = Rot(c + theta_A) (ra + s cos beta, s sin beta).
    let w = target - centre;
    let d2 = w.length_squared();
    let cb = beta.cos();
    let disc = ra * ra * cb * cb - ra * ra + d2;
    let disc = if disc < 0.0 && disc > -2.0 * tol.length * (1.0 + ra + d2.sqrt()) {
        0.0
    } else {
        disc
    };
    if disc < 0.0 {
        return;
    }
    let root = disc.sqrt();
    let mut roots = [-ra * cb + root, -ra * cb - root];
    if root == 0.0 {
        roots[1] = f64::NAN;
    }
    for s in roots {
        if !(s >= jb.min() - stroke_slack(s, tol) && s <= jb.max() + stroke_slack(s, tol)) {
            continue;
        }
        let s = s.clamp(jb.min(), jb.max());
        let local = DVec2::new(ra + s * cb, s * beta.sin());
        // With T = C and a zero-length arm, theta_A only sets the heading.
        let free = local.length_squared() == 0.0 || d2 == 0.0;
        let qa = if free {
            turn_for_heading(ja.min(), ja.max(), heading, c + beta, prefer[0], tol)
        } else {
            fit_angle_eps(
                w.y.atan2(w.x) - local.y.atan2(local.x) - c,
                ja.min(),
                ja.max(),
                prefer[0],
                tol.angle,
            )
        };
        let Some(qa) = qa else { continue };
        let h = c + qa + beta;
        if heading_ok(h, heading, tol) {
            out.push(TailSolution {
                qa,
                qb: s,
                heading: h,
            });
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn pr(
    ja: &Joint,
    jb: &Joint,
    alpha: f64,
    rb: f64,
    centre: DVec2,
    c: f64,
    target: DVec2,
    heading: Heading,
    prefer: [f64; 2],
    tol: Tol,
    out: &mut TailSolutions,
) {
    // Elbow M = C + s e, |T - M| = rb.
    let w = target - centre;
    let dir = c + alpha;
    let e = DVec2::new(dir.cos(), dir.sin());
    let along = w.dot(e);
    // From the cross product, not |w|^2 - along^2 (which cancels).
    let perp = w.perp_dot(e);
    let perp2 = perp * perp;
    let mut disc = rb * rb - perp2;
    if disc < 0.0 {
        let gap = perp.abs() - rb;
        if gap > tol.length {
            return;
        }
        disc = 0.0;
    }
    let root = disc.sqrt();
    let roots = [
        along + root,
        if root > 0.0 { along - root } else { f64::NAN },
    ];
    for s in roots {
        if !(s >= ja.min() - stroke_slack(s, tol) && s <= ja.max() + stroke_slack(s, tol)) {
            continue;
        }
        let s = s.clamp(ja.min(), ja.max());
        let m = centre + s * e;
        let v = target - m;
        let qb = if rb > 0.0 && v.length_squared() > 0.0 {
            fit_angle_eps(
                v.y.atan2(v.x) - dir,
                jb.min(),
                jb.max(),
                prefer[1],
                tol.angle,
            )
        } else {
            // Zero-length last link: theta_B only sets the heading.
            turn_for_heading(jb.min(), jb.max(), heading, dir, prefer[1], tol)
        };
        let Some(qb) = qb else { continue };
        let h = dir + qb;
        if heading_ok(h, heading, tol) {
            out.push(TailSolution {
                qa: s,
                qb,
                heading: h,
            });
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn pp(
    ja: &Joint,
    jb: &Joint,
    alpha: f64,
    beta: f64,
    centre: DVec2,
    c: f64,
    target: DVec2,
    heading: Heading,
    prefer: [f64; 2],
    tol: Tol,
    out: &mut TailSolutions,
) {
    let h = c + alpha + beta;
    if !heading_ok(h, heading, tol) {
        return;
    }
    let w = target - centre;
    let e1 = DVec2::new((c + alpha).cos(), (c + alpha).sin());
    let e2 = DVec2::new(h.cos(), h.sin());
    let det = e1.perp_dot(e2);
    let in_a =
        |s: f64| s >= ja.min() - stroke_slack(s, tol) && s <= ja.max() + stroke_slack(s, tol);
    let in_b =
        |s: f64| s >= jb.min() - stroke_slack(s, tol) && s <= jb.max() + stroke_slack(s, tol);
    if det.abs() > 1e-9 {
        let s1 = w.perp_dot(e2) / det;
        let s2 = e1.perp_dot(w) / det;
        if in_a(s1) && in_b(s2) {
            out.push(TailSolution {
                qa: s1.clamp(ja.min(), ja.max()),
                qb: s2.clamp(jb.min(), jb.max()),
                heading: h,
            });
        }
        return;
    }
    // Both slide along one line: the target must lie on it.
    if w.perp_dot(e1).abs() > tol.length {
        return;
    }
    let along = w.dot(e1);
    let sign = e1.dot(e2).signum();
    // s1 + sign s2 = along, s1 in A's limits, s2 in B's.
    let (lo, hi) = if sign > 0.0 {
        (
            ja.min().max(along - jb.max()),
            ja.max().min(along - jb.min()),
        )
    } else {
        (
            ja.min().max(along + jb.min()),
            ja.max().min(along + jb.max()),
        )
    };
    if lo > hi + 1e-12 {
        return;
    }
    let s1 = prefer[0].clamp(lo.min(hi), hi.max(lo));
    let s2 = ((along - s1) * sign).clamp(jb.min(), jb.max());
    out.push(TailSolution {
        qa: s1,
        qb: s2,
        heading: h,
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use planar_geometry::Transform2;
    use planar_kinematics::{Joint, Robot};

    fn check(robot: &Robot, q: &[f64]) {
        let n = robot.dof();
        let centres = robot.joint_centres(q);
        let c_before = robot.base().angle
            + robot.joints()[..n - 2]
                .iter()
                .zip(q)
                .map(|(j, &v)| j.theta(v))
                .sum::<f64>();
        let end = robot.fk(q);
        let sols = solve(
            &robot.joints()[n - 2],
            &robot.joints()[n - 1],
            centres[n - 2],
            c_before,
            end.translation,
            None,
            [q[n - 2], q[n - 1]],
            Tol::TIGHT,
        );
        assert!(sols.iter().next().is_some(), "no tail solution for {q:?}");
        let mut best = f64::INFINITY;
        for s in sols.iter() {
            let mut q2 = q.to_vec();
            q2[n - 2] = s.qa;
            q2[n - 1] = s.qb;
            assert!(robot.within_limits(&q2, 1e-12));
            let e = robot.fk(&q2);
            assert!(
                e.translation.distance(end.translation) < 1e-9,
                "{q:?} -> {q2:?}"
            );
            assert!((e.angle - s.heading).abs() < 1e-12);
            best = best.min((q2[n - 2] - q[n - 2]).abs() + (q2[n - 1] - q[n - 1]).abs());
        }
        assert!(
            best < 1e-6,
            "the generating solution is among the tail's: {best}"
        );
    }

    #[test]
    fn every_pair_type_recovers_its_configuration() {
        let r = |l: f64| Joint::revolute_deg(l, [-170.0, 170.0]).unwrap();
        let p = |a: f64| Joint::prismatic_deg(a, [1.0, 5.0]).unwrap();
        let pairs = [
            vec![r(2.0), r(3.0), r(1.5)],
            vec![r(2.0), r(3.0), p(30.0)],
            vec![r(2.0), p(40.0), r(1.0)],
            vec![r(2.0), p(40.0), p(-70.0)],
            vec![r(2.0), r(0.0), r(1.5)],
            vec![r(2.0), r(1.5), r(0.0)],
        ];
        for joints in pairs {
            let robot = Robot::new("t", Transform2::IDENTITY, joints).unwrap();
            for q in robot.sample_seeded(3, 200) {
                check(&robot, &q);
            }
        }
    }
}
