//! Per-joint helpers of a projection attempt: [`steer`] sets one free
//! joint by the projection constraint (Eqs. (3)–(4), Fig. 2), and
//! [`single`] closes a chain of a single joint.

use planar_geometry::{DVec2, wrap_angle};
use planar_kinematics::{Joint, JointKind};

use crate::angles::{Tol, fit_angle, fit_angle_eps};
use crate::tail::{self, Heading};

/// A chain of one joint reaching `target`; sets `q` and returns the heading.
#[allow(clippy::too_many_arguments)]
pub(super) fn single(
    joint: &Joint,
    centre: DVec2,
    c: f64,
    target: DVec2,
    heading: Heading,
    prefer: f64,
    tol: Tol,
    q: &mut f64,
) -> Option<f64> {
    let w = target - centre;
    let fits =
        |h: f64| heading.is_none_or(|(lo, hi)| crate::angles::angle_fits_eps(h, lo, hi, tol.angle));
    match joint.kind() {
        JointKind::Revolute { link } => {
            if (w.length() - link).abs() > tol.length {
                return None;
            }
            let v = if link > 0.0 && w.length() > 0.0 {
                fit_angle_eps(
                    w.y.atan2(w.x) - c,
                    joint.min(),
                    joint.max(),
                    prefer,
                    tol.angle,
                )?
            } else {
                // theta only turns the heading: meet the interval.
                tail::turn_for_heading(joint.min(), joint.max(), heading, c, prefer, tol)?
            };
            *q = v;
            let h = c + v;
            fits(h).then_some(h)
        }
        JointKind::Prismatic { angle } => {
            let h = c + angle;
            let e = DVec2::new(h.cos(), h.sin());
            let s = w.dot(e);
            if w.perp_dot(e).abs() > tol.length
                || s < joint.min() - tol.length
                || s > joint.max() + tol.length
            {
                return None;
            }
            *q = s.clamp(joint.min(), joint.max());
            fits(h).then_some(h)
        }
    }
}

/// Chooses a free joint's value so that the remaining distance |T - C_{i+1}|
/// is as near `want` as its limits allow (Fig. 2: between the maximum
/// projection point and the maximum inverse projection point). `flip` takes
/// the other of the two symmetric solutions. With `aim` (the direction, relative
/// to the new heading, in which the rest of the chain reaches most
/// comfortably: its angle and its unit vector), the side is chosen to face the target that way, and a
/// zero-length link is turned to aim the rest of the chain at the target.
#[allow(clippy::too_many_arguments)]
pub(super) fn steer(
    joint: &Joint,
    centre: DVec2,
    c: f64,
    target: DVec2,
    want: f64,
    range: (f64, f64),
    aim: Option<(f64, DVec2)>,
    aim_first: bool,
    flip: bool,
    prefer: f64,
) -> f64 {
    let v = target - centre;
    let dist = v.length();
    let (lo, hi) = (joint.min(), joint.max());
    match joint.kind() {
        JointKind::Revolute { link } => {
            if dist <= 0.0 {
                return prefer.clamp(lo, hi);
            }
            let toward = v.y.atan2(v.x) - c;
            if link <= 0.0 {
                // The distance does not depend on theta: aim the rest.
                return match aim {
                    Some((psi, _)) => {
                        fit_angle(toward - psi, lo, hi, prefer).unwrap_or_else(|| {
                            let miss = |t: f64| wrap_angle(toward - psi - t).abs();
                            if miss(lo) <= miss(hi) { lo } else { hi }
                        })
                    }
                    None => prefer.clamp(lo, hi),
                };
            }
            if let (Some((_, unit)), true) = (aim, aim_first) {
                // Present the target to the rest of the chain in its
                // comfortable direction, if the distance that leaves is one
                // it can span: |v|^2 = h^2 + 2 h r cos(psi) + r^2.
                let (cos_psi, sin_psi) = (unit.x, unit.y);
                let disc = dist * dist - link * link * sin_psi.powi(2);
                if disc >= 0.0 {
                    let r = -link * cos_psi + disc.sqrt();
                    if r >= range.0 && r <= range.1 {
                        let theta = toward - (r * sin_psi).atan2(link + r * cos_psi);
                        if let Some(t) = fit_angle(theta, lo, hi, prefer) {
                            return t;
                        }
                    }
                }
            }
            let (delta, cos, sin) = triangle_angle(dist, link, want);
            let a = fit_angle(toward + delta, lo, hi, prefer);
            let b = fit_angle(toward - delta, lo, hi, prefer);
            // How far the target, seen from C_{i+1} and relative to the new
            // heading, is from the comfortable direction (or the preference).
            // The link's direction for toward +- delta is the direction to
            // the target turned by +-delta: no trigonometry needed.
            let u = v / dist;
            let aim_unit = aim.map(|(_, unit)| unit);
            let score = |t: f64, side: f64| match aim_unit {
                Some(w) => {
                    let d = DVec2::new(u.x * cos - side * u.y * sin, u.y * cos + side * u.x * sin);
                    let r = v - link * d;
                    // -cos of the angle between r and the comfortable
                    // direction d rotated by psi.
                    let comfy = DVec2::new(d.x * w.x - d.y * w.y, d.x * w.y + d.y * w.x);
                    -r.dot(comfy) / r.length().max(f64::MIN_POSITIVE)
                }
                None => (t - prefer).abs(),
            };
            let pick = |x: f64, y: f64| {
                let near_x = score(x, 1.0) <= score(y, -1.0);
                if near_x != flip { x } else { y }
            };
            match (a, b) {
                (Some(x), Some(y)) => pick(x, y),
                (Some(x), None) | (None, Some(x)) => x,
                (None, None) => {
                    // Neither fits: the limit whose remaining distance is
                    // nearest `want`.
                    let miss = |t: f64| {
                        let p = centre + link * DVec2::new((c + t).cos(), (c + t).sin());
                        ((target - p).length() - want).abs()
                    };
                    if miss(lo) <= miss(hi) { lo } else { hi }
                }
            }
        }
        JointKind::Prismatic { angle } => {
            let h = c + angle;
            let e = DVec2::new(h.cos(), h.sin());
            let along = v.dot(e);
            let perp = v.perp_dot(e).abs();
            let root = (want * want - perp * perp).max(0.0).sqrt();
            let (x, y) = (along + root, along - root);
            let miss = |s: f64| ((target - (centre + s * e)).length() - want).abs();
            let (x, y) = (x.clamp(lo, hi), y.clamp(lo, hi));
            let (mx, my) = (miss(x), miss(y));
            let tie = (mx - my).abs() <= 1e-12 * (1.0 + want);
            if tie {
                let near_x = (x - prefer).abs() <= (y - prefer).abs();
                if near_x != flip { x } else { y }
            } else if mx < my {
                x
            } else {
                y
            }
        }
    }
}

/// The angle, radians in [0, pi], at the vertex between the sides `a` and
/// `b` (> 0) of a triangle whose third side is `c` (clamped into what `a`
/// and `b` allow), with its cosine and sine.
///
/// The law of cosines, (a^2 + b^2 - c^2) / 2ab, cancels catastrophically
/// when c is much shorter than a or b: steering a link of 1e6 so that the
/// rest of the chain (links 1 and 1e-6) spans ~1 rounds c^2 = 1 against
/// 1e12, to about 1e-4, and the sub-chain's range of 2e-6 is lost. There
/// the half-angle form (Kahan's), tan^2(delta / 2) =
/// (c - (a - b)) (c + (a - b)) / ((a + b - c) (a + b + c)), which only
/// subtracts lengths, keeps full relative accuracy. Where c^2 is at least
/// 1e-4 of a^2 + b^2 the law of cosines loses at most a few units in the
/// last place and is kept, so that the answers of arms without such
/// ratios stay bit for bit what they were.
pub(super) fn triangle_angle(a: f64, b: f64, c: f64) -> (f64, f64, f64) {
    if c * c >= 1e-4 * (a * a + b * b) {
        let cos = ((a * a + b * b - c * c) / (2.0 * a * b)).clamp(-1.0, 1.0);
        return (cos.acos(), cos, (1.0 - cos * cos).max(0.0).sqrt());
    }
    let diff = (a - b).abs();
    let c = c.clamp(diff, a + b);
    let num = ((c - diff) * (c + diff)).max(0.0);
    let den = ((a + b - c) * (a + b + c)).max(0.0);
    let delta = 2.0 * num.sqrt().atan2(den.sqrt());
    let (sin, cos) = delta.sin_cos();
    (delta, cos, sin)
}
