//! Joint-angle helpers: fitting an angle, known modulo 2 pi, into a joint's
//! limits.

/// Slack allowed when fitting into limits, radians (well below the 1e-6
/// degree output tolerance).
pub(crate) const LIMIT_EPS: f64 = 1e-12;

/// The representative of `theta + 2 pi k` within `[lo, hi]` nearest to
/// `prefer`, if any. Values within [`LIMIT_EPS`] outside the limits are
/// clamped onto them.
#[inline]
pub(crate) fn fit_angle(theta: f64, lo: f64, hi: f64, prefer: f64) -> Option<f64> {
    fit_angle_eps(theta, lo, hi, prefer, LIMIT_EPS)
}

/// As [`fit_angle`], with `eps` in place of [`LIMIT_EPS`]
/// ([`planar_geometry::fit_angle`]).
#[inline]
pub(crate) fn fit_angle_eps(theta: f64, lo: f64, hi: f64, prefer: f64, eps: f64) -> Option<f64> {
    planar_geometry::fit_angle(theta, lo, hi, prefer, eps)
}

/// Whether an angle known modulo 2 pi lies in the arc `[lo, hi]` (possibly
/// wider than 2 pi).
#[inline]
pub(crate) fn angle_fits(theta: f64, lo: f64, hi: f64) -> bool {
    fit_angle(theta, lo, hi, lo).is_some()
}

/// As [`angle_fits`], with slack `eps`.
#[inline]
pub(crate) fn angle_fits_eps(theta: f64, lo: f64, hi: f64, eps: f64) -> bool {
    fit_angle_eps(theta, lo, hi, lo, eps).is_some()
}

/// Slacks of one closed-form evaluation: how far outside a limit (radians,
/// or relative for strokes) and how far off an over-determined distance
/// (length units) still counts as met. The exact pass uses the tight
/// values; the loose pass, which decides `unreachable` where nothing is
/// free, uses slacks wider than the 1e-6 output tolerance so that a target
/// rounded in its last printed digit is never called out of reach (the
/// answer is then polished and verified like any other).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Tol {
    /// Angle slack, radians.
    pub(crate) angle: f64,
    /// Length slack, length units.
    pub(crate) length: f64,
}

impl Tol {
    /// The exact pass.
    pub(crate) const TIGHT: Tol = Tol {
        angle: LIMIT_EPS,
        length: 5e-7,
    };
    /// The loose pass.
    pub(crate) const LOOSE: Tol = Tol {
        angle: 1e-6,
        length: 1e-5,
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{PI, TAU};

    #[test]
    fn fits_into_limits_modulo_tau() {
        assert_eq!(fit_angle(0.5, -1.0, 1.0, 0.0), Some(0.5));
        let v = fit_angle(0.5 + TAU, -1.0, 1.0, 0.0).unwrap();
        assert!((v - 0.5).abs() < 1e-12);
        assert_eq!(fit_angle(2.0, -1.0, 1.0, 0.0), None);
        let v = fit_angle(-PI + 0.1, 0.0, 2.0 * PI, 0.0).unwrap();
        assert!((v - (PI + 0.1)).abs() < 1e-12);
        // Limits wider than a turn: nearest to the preference.
        let v = fit_angle(0.0, -2.0 * PI, 2.0 * PI, 5.0).unwrap();
        assert!((v - TAU).abs() < 1e-12);
        let v = fit_angle(0.0, -2.0 * PI, 2.0 * PI, -5.0).unwrap();
        assert!((v + TAU).abs() < 1e-12);
        // Just outside by rounding: clamped.
        assert_eq!(fit_angle(1.0 + 1e-14, -1.0, 1.0, 0.0), Some(1.0));
        assert_eq!(fit_angle(f64::NAN, -1.0, 1.0, 0.0), None);
    }
}
