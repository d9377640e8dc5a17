//! Angle helpers: wrapping into a canonical range, differences, degree and
//! radian conversion, and tests for membership of a counter-clockwise arc.
//!
//! Every angle in this crate is in **radians**, measured counter-clockwise
//! from the positive x axis. Degrees appear only at the edges, through
//! [`deg`] and [`rad`].

use core::f64::consts::{PI, TAU};

use glam::DVec2;

/// Wraps an angle in radians into the half-open interval (-pi, pi].
///
/// Exactly `pi` stays `pi` and exactly `-pi` maps to `pi`. Values already in
/// range are returned unchanged (bit for bit). Huge values are reduced with an
/// exact floating-point remainder, so `wrap_angle(1e300)` is still in range.
/// NaN is returned unchanged, and an infinite angle (which has no direction)
/// gives NaN.
///
/// ```
/// use core::f64::consts::PI;
/// use planar_geometry::angle::wrap_angle;
///
/// assert_eq!(wrap_angle(PI), PI);
/// assert_eq!(wrap_angle(-PI), PI);
/// assert!((wrap_angle(2.5 * PI) - 0.5 * PI).abs() < 1e-12);
/// ```
#[must_use]
pub fn wrap_angle(a: f64) -> f64 {
    if a > -PI && a <= PI {
        return a;
    }
    if a.is_nan() {
        return a;
    }
    if a.is_infinite() {
        return f64::NAN;
    }
    // `rem_euclid` is an exact remainder in [0, TAU] (it may round up to TAU
    // for tiny negative inputs, which the branch below maps to 0).
    let r = a.rem_euclid(TAU);
    // For r in (pi, TAU] the subtraction is exact (Sterbenz), giving (-pi, 0].
    if r > PI { r - TAU } else { r }
}

/// The signed difference `a - b` of two angles in radians, wrapped into
/// (-pi, pi].
///
/// This is the smallest rotation (counter-clockwise positive) that takes
/// direction `b` to direction `a`.
#[must_use]
pub fn angle_diff(a: f64, b: f64) -> f64 {
    wrap_angle(a - b)
}

/// Converts radians to degrees.
#[must_use]
pub fn deg(radians: f64) -> f64 {
    radians.to_degrees()
}

/// Converts degrees to radians.
#[must_use]
pub fn rad(degrees: f64) -> f64 {
    degrees.to_radians()
}

/// The direction angle of a vector in radians, in [-pi, pi], from `atan2`.
///
/// The zero vector gives `0` (or `+-pi` / `-0` for signed zeros, following
/// `atan2`); NaN components give NaN.
#[must_use]
pub fn angle_of(v: DVec2) -> f64 {
    v.y.atan2(v.x)
}

/// Whether the direction `a` (radians, any value; it is wrapped) lies on the
/// closed arc that starts at `lo` and runs counter-clockwise to `hi`.
///
/// The arc is `[lo, hi]` in radians with `lo <= hi`; neither needs to be
/// wrapped, so `angle_in_range(0.0, 3.0, 4.0)` is false but
/// `angle_in_range(0.0, 6.0, 7.0)` is true (0 is the same direction as
/// 2 pi ≈ 6.28). Both ends are included. An arc at least `2 pi` wide
/// (`hi - lo >= 2 pi`) contains every direction. An arc with `hi < lo` is
/// empty, and any NaN input gives `false`.
///
/// The test is exact up to the rounding of `a - lo` and of its remainder by
/// `2 pi`; no tolerance is added.
#[must_use]
pub fn angle_in_range(a: f64, lo: f64, hi: f64) -> bool {
    let width = hi - lo;
    if width.is_nan() || width < 0.0 {
        return false;
    }
    if width >= TAU {
        return a.is_finite();
    }
    let offset = (a - lo).rem_euclid(TAU);
    // `rem_euclid` may round up to exactly TAU, which is the direction `lo`.
    offset <= width || offset >= TAU
}

/// The representative of `theta + 2 pi k` (radians) within `[lo, hi]`
/// nearest to `prefer`, if any: the one angle helper for joint limits, an
/// angle known modulo 2 pi fitted into a range that may be wider than
/// 2 pi. The range is widened by `eps` on both sides and the result
/// clamped onto `[lo, hi]`, so an angle a rounding error outside a limit
/// lands on it. `None` for a non-finite `theta` or when no representative
/// fits.
///
/// ```
/// use std::f64::consts::PI;
/// use planar_geometry::fit_angle;
///
/// // 350 degrees is -10 degrees, inside [-90, 90] degrees.
/// let t = fit_angle(350f64.to_radians(), -PI / 2.0, PI / 2.0, 0.0, 0.0).unwrap();
/// assert!((t - (-10f64).to_radians()).abs() < 1e-12);
/// // In a range of 540 degrees, the representative nearest `prefer`.
/// let t = fit_angle(0.0, -PI, 2.0 * PI, 1.9 * PI, 0.0).unwrap();
/// assert!((t - 2.0 * PI).abs() < 1e-12);
/// assert_eq!(fit_angle(PI, -0.1, 0.1, 0.0, 1e-12), None);
/// ```
#[inline]
pub fn fit_angle(theta: f64, lo: f64, hi: f64, prefer: f64, eps: f64) -> Option<f64> {
    use std::f64::consts::TAU;
    if !theta.is_finite() {
        return None;
    }
    // Smallest representative >= lo - eps.
    let k = ((lo - eps - theta) / TAU).ceil();
    let first = theta + k * TAU;
    if first > hi + eps {
        return None;
    }
    let mut best = first;
    if hi - lo >= TAU - 2.0 * eps {
        // Several representatives: take the one nearest `prefer`.
        let j = ((prefer - first) / TAU).round().max(0.0);
        let mut candidate = first + j * TAU;
        while candidate > hi + eps {
            candidate -= TAU;
        }
        best = candidate.max(first);
    }
    Some(best.clamp(lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
    }

    #[test]
    fn wrap_boundaries() {
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
        assert_eq!(wrap_angle(0.0), 0.0);
        assert_eq!(wrap_angle(TAU), 0.0);
        assert_eq!(wrap_angle(-TAU), 0.0);
        // 3 pi and -3 pi are the direction pi; rounding of `3.0 * PI` may put
        // them a hair either side of the cut.
        for a in [3.0 * PI, -3.0 * PI] {
            let w = wrap_angle(a);
            assert!(w > -PI && w <= PI);
            assert!((w.abs() - PI).abs() < 1e-12, "{a} -> {w}");
        }
        let below = PI - 1e-15;
        assert_eq!(wrap_angle(below), below);
        let above = PI + 1e-15;
        assert!(close(wrap_angle(above), above - TAU));
        assert!(wrap_angle(above) < 0.0);
        let just_above_neg = -PI + 1e-15;
        assert_eq!(wrap_angle(just_above_neg), just_above_neg);
        assert!(close(wrap_angle(-PI - 1e-15), PI - 1e-15));
        assert!(close(wrap_angle(0.5 * PI + 4.0 * TAU), 0.5 * PI));
        assert!(close(wrap_angle(-0.5 * PI - 7.0 * TAU), -0.5 * PI));
    }

    #[test]
    fn wrap_huge_and_non_finite() {
        let w = wrap_angle(1e6);
        assert!(w > -PI && w <= PI);
        // 1e6 rad = 159154 turns plus 1e6 - 159154 * 2 pi.
        let expected = 1e6 - 159_155.0 * TAU;
        assert!((w - expected).abs() < 1e-8, "{w} vs {expected}");
        for a in [1e300, -1e300, f64::MAX, f64::MIN, 1e20] {
            let w = wrap_angle(a);
            assert!(w > -PI && w <= PI, "{a} -> {w}");
        }
        assert!(wrap_angle(f64::NAN).is_nan());
        assert!(wrap_angle(f64::INFINITY).is_nan());
        assert!(wrap_angle(f64::NEG_INFINITY).is_nan());
    }

    #[test]
    fn diff_and_conversions() {
        assert!(close(angle_diff(0.1, TAU - 0.1), 0.2));
        assert!(close(angle_diff(TAU - 0.1, 0.1), -0.2));
        assert_eq!(angle_diff(PI, 0.0), PI);
        assert_eq!(angle_diff(0.0, PI), PI);
        assert!(close(deg(PI), 180.0));
        assert!(close(rad(90.0), 0.5 * PI));
        assert!(close(angle_of(DVec2::new(0.0, 2.0)), 0.5 * PI));
        assert!(close(angle_of(DVec2::new(-1.0, 0.0)), PI));
        assert_eq!(angle_of(DVec2::ZERO), 0.0);
        assert!(angle_of(DVec2::new(f64::NAN, 1.0)).is_nan());
    }

    #[test]
    fn arcs() {
        assert!(angle_in_range(0.0, -1.0, 1.0));
        assert!(angle_in_range(1.0, -1.0, 1.0));
        assert!(angle_in_range(-1.0, -1.0, 1.0));
        assert!(!angle_in_range(1.0 + 1e-9, -1.0, 1.0));
        assert!(!angle_in_range(PI, -1.0, 1.0));
        // Same direction, different representation.
        assert!(angle_in_range(TAU + 0.5, -1.0, 1.0));
        // Arc across the +-pi cut.
        assert!(angle_in_range(PI, 3.0, 3.5));
        assert!(angle_in_range(-PI + 0.2, 3.0, 3.5));
        assert!(!angle_in_range(0.0, 3.0, 3.5));
        assert!(angle_in_range(0.0, 6.0, 7.0));
        assert!(!angle_in_range(0.0, 3.0, 4.0));
        // Degenerate arc: a single direction.
        assert!(angle_in_range(0.3, 0.3, 0.3));
        assert!(angle_in_range(0.3 + TAU, 0.3, 0.3));
        // Full and wider arcs.
        assert!(angle_in_range(2.0, -PI, PI));
        assert!(angle_in_range(123.0, -10.0, 10.0));
        // Empty and NaN.
        assert!(!angle_in_range(0.0, 1.0, -1.0));
        assert!(!angle_in_range(f64::NAN, -10.0, 10.0));
        assert!(!angle_in_range(0.0, f64::NAN, 1.0));
        assert!(!angle_in_range(f64::INFINITY, -1.0, 1.0));
    }

    proptest! {
        #[test]
        fn wrap_in_range_and_same_direction(a in -1e9f64..1e9) {
            let w = wrap_angle(a);
            prop_assert!(w > -PI && w <= PI);
            // Same direction: cos and sin agree (to the precision of `a`).
            let tol = 1e-9 + a.abs() * 4.0 * f64::EPSILON;
            prop_assert!((w.cos() - a.cos()).abs() <= tol);
            prop_assert!((w.sin() - a.sin()).abs() <= tol);
        }

        #[test]
        fn wrap_any_finite_in_range(a in proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL | proptest::num::f64::ZERO) {
            let w = wrap_angle(a);
            prop_assert!(w > -PI && w <= PI, "{} -> {}", a, w);
        }

        #[test]
        fn wrap_idempotent(a in -100.0f64..100.0) {
            let w = wrap_angle(a);
            prop_assert_eq!(wrap_angle(w), w);
        }

        #[test]
        fn arc_matches_sampling(lo in -10.0f64..10.0, width in 0.0f64..7.0, a in -20.0f64..20.0) {
            let hi = lo + width;
            let inside = angle_in_range(a, lo, hi);
            // Reference: is some representation a + 2 pi k within [lo, hi]?
            let k = ((lo - a) / TAU).ceil();
            let rep = a + k * TAU;
            let expected = width >= TAU || rep <= hi;
            // Skip knife-edge cases where rounding decides.
            let margin = (rep - hi).abs().min((rep - lo).abs()).min((rep - TAU - lo).abs());
            prop_assume!(margin > 1e-9);
            prop_assert_eq!(inside, expected);
        }
    }
}
