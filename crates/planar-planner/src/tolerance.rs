//! How closely a configuration must meet a goal: the tolerances shared by
//! the goal analysis, the Delta compensation and the paper's method.

/// The position error a goal configuration may have, length units: well
/// inside the 1e-6 of `docs/formats.md` (`planar plan`), leaving room for
/// the degrees printed.
pub(crate) const POSITION_TOLERANCE: f64 = 1e-7;

/// The orientation error a goal configuration may have, radians (1e-7
/// degrees).
pub(crate) const ORIENTATION_TOLERANCE: f64 = 1e-7 * std::f64::consts::PI / 180.0;
