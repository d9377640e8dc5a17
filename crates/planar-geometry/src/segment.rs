//! Line segments: closest points, distances and intersection.
//!
//! # Robustness
//!
//! Orientation (which side of a line a point is on) is decided from the
//! cross product `cross(b - a, p - a)`, treated as zero when `p`'s distance
//! from the line through `a` and `b` is at most
//!
//! ```text
//! COLLINEAR_EPS * max(|b - a|, |p - a|)  +  8 * f64::EPSILON * m
//! ```
//!
//! where `m` is the largest coordinate magnitude among `a`, `b` and `p`. The
//! first term is relative to the geometry (a length tolerance near the
//! segment, an angle tolerance of [`COLLINEAR_EPS`] far from it), so results
//! do not change when every coordinate is scaled by the same factor; the
//! second is a few units of the resolution of the coordinates themselves,
//! so that rounding in points computed far from the origin does not turn
//! exact touching into a miss. Collinear pairs are then handled explicitly
//! by projecting onto the line, and a zero-length segment is treated as a
//! point.
//!
//! Touching counts as intersecting everywhere in this module: segments that
//! share only an endpoint intersect, and their distance is `0`.
//!
//! Inputs with NaN or infinite coordinates never panic: they never intersect
//! anything, and [`Segment::distance_to_segment`] gives NaN for them.

use glam::DVec2;
use parry2d_f64::bounding_volume::Aabb;

use crate::transform::Transform2;

/// Relative tolerance of the orientation tests in this crate (see the
/// [module documentation](self)): a point `p` is on the line through `a` and
/// `b` when its distance from that line is at most this times
/// `max(|b - a|, |p - a|)` (plus a few ulps of the coordinates).
pub const COLLINEAR_EPS: f64 = 1e-12;

/// Multiple of `f64::EPSILON` times the coordinate magnitude added to the
/// collinearity tolerance, for rounding in the inputs themselves.
const ROUNDING_ULPS: f64 = 8.0;

/// Largest absolute coordinate of the given points.
fn magnitude(points: &[DVec2]) -> f64 {
    points
        .iter()
        .fold(0.0, |m, p| m.max(p.x.abs()).max(p.y.abs()))
}

/// Distance within which `p` counts as on the line through `a` and `b`
/// (see the [module documentation](self)).
fn line_tolerance(a: DVec2, b: DVec2, p: DVec2) -> f64 {
    COLLINEAR_EPS * a.distance(b).max(a.distance(p))
        + ROUNDING_ULPS * f64::EPSILON * magnitude(&[a, b, p])
}

/// Side of the line from `a` through `b` on which `p` lies, with the
/// tolerance of the [module documentation](self): `1` to the left
/// (counter-clockwise), `-1` to the right, `0` on the line.
pub(crate) fn orientation(a: DVec2, b: DVec2, p: DVec2) -> i8 {
    let r = b - a;
    let cross = r.perp_dot(p - a);
    let tol = r.length() * line_tolerance(a, b, p);
    if cross > tol {
        1
    } else if cross < -tol {
        -1
    } else {
        0
    }
}

/// A line segment from `a` to `b` (closed: both endpoints belong to it).
///
/// Positions along it are described by a parameter `t` in `[0, 1]`, with
/// `point_at(0) == a` and `point_at(1) == b`.
#[derive(Copy, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Segment {
    /// Start point, at parameter `t = 0`.
    pub a: DVec2,
    /// End point, at parameter `t = 1`.
    pub b: DVec2,
}

/// How two segments meet; see [`Segment::intersect`].
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum SegmentIntersection {
    /// The segments have no point in common.
    None,
    /// The segments meet in exactly one point (crossing or touching).
    Point {
        /// The common point.
        point: DVec2,
        /// Parameter of `point` on the first segment (`self`), in `[0, 1]`.
        t: f64,
        /// Parameter of `point` on the second segment (`other`), in `[0, 1]`.
        u: f64,
    },
    /// The segments are collinear and share a stretch of positive length,
    /// from `self.point_at(t0)` to `self.point_at(t1)`.
    Overlap {
        /// Parameter on the first segment (`self`) where the shared part
        /// starts; `0 <= t0 < t1`.
        t0: f64,
        /// Parameter on the first segment (`self`) where the shared part
        /// ends; `t0 < t1 <= 1`.
        t1: f64,
    },
}

impl SegmentIntersection {
    /// Whether the segments have at least one point in common.
    #[must_use]
    pub fn is_some(&self) -> bool {
        !matches!(self, Self::None)
    }
}

impl Segment {
    /// The segment from `a` to `b`.
    #[must_use]
    pub const fn new(a: DVec2, b: DVec2) -> Self {
        Self { a, b }
    }

    /// Euclidean length `|b - a|`.
    #[must_use]
    pub fn length(&self) -> f64 {
        self.a.distance(self.b)
    }

    /// The vector `b - a` (not normalised; its length is the segment's).
    #[must_use]
    pub fn direction(&self) -> DVec2 {
        self.b - self.a
    }

    /// The unit vector from `a` towards `b`, or `None` for a zero-length or
    /// non-finite segment.
    #[must_use]
    pub fn unit_direction(&self) -> Option<DVec2> {
        self.direction().try_normalize()
    }

    /// Whether the segment is no longer than `eps` (a length, `>= 0`).
    /// A NaN segment is not degenerate.
    #[must_use]
    pub fn is_degenerate(&self, eps: f64) -> bool {
        self.length() <= eps
    }

    /// Whether both endpoints have finite coordinates.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.a.is_finite() && self.b.is_finite()
    }

    /// The point at parameter `t`: `(1 - t) a + t b`.
    ///
    /// Exact at both ends: `point_at(0.0) == a` and `point_at(1.0) == b`.
    /// `t` outside `[0, 1]` extrapolates along the line.
    #[must_use]
    pub fn point_at(&self, t: f64) -> DVec2 {
        if t == 1.0 {
            // (1 - t) a + t b is exact here too, except for 0 * inf.
            return self.b;
        }
        (1.0 - t) * self.a + t * self.b
    }

    /// The midpoint `(a + b) / 2`.
    #[must_use]
    pub fn midpoint(&self) -> DVec2 {
        self.point_at(0.5)
    }

    /// The same segment traversed from `b` to `a`.
    #[must_use]
    pub fn reversed(&self) -> Self {
        Self::new(self.b, self.a)
    }

    /// The segment with both endpoints mapped by `t`.
    #[must_use]
    pub fn transformed(&self, t: &Transform2) -> Self {
        Self::new(t.transform_point(self.a), t.transform_point(self.b))
    }

    /// Whether the segment has zero length in floating point (`|b - a|^2`
    /// is zero), so that it is handled as the single point `a`.
    fn is_point(&self) -> bool {
        self.direction().length_squared() == 0.0
    }

    /// The parameter in `[0, 1]` of the point of the segment closest to `p`.
    ///
    /// A zero-length segment gives `0`. NaN coordinates give NaN.
    #[must_use]
    pub fn closest_param(&self, p: DVec2) -> f64 {
        let r = self.direction();
        let rr = r.length_squared();
        if rr == 0.0 {
            return 0.0;
        }
        // `clamp` keeps a NaN as NaN.
        ((p - self.a).dot(r) / rr).clamp(0.0, 1.0)
    }

    /// The point of the segment closest to `p`.
    #[must_use]
    pub fn closest_point(&self, p: DVec2) -> DVec2 {
        self.point_at(self.closest_param(p))
    }

    /// Euclidean distance from `p` to the nearest point of the segment.
    #[must_use]
    pub fn distance_to_point(&self, p: DVec2) -> f64 {
        self.closest_point(p).distance(p)
    }

    /// Whether `p` lies on the segment, up to the collinearity tolerance
    /// (endpoints included): `p` is on the line in the sense of the
    /// [module documentation](self), and its projection onto the line misses
    /// the segment by no more than that same tolerance.
    ///
    /// For a zero-length segment this is exact equality with `a`.
    #[must_use]
    pub fn contains_point(&self, p: DVec2) -> bool {
        if self.is_point() {
            return p == self.a;
        }
        if orientation(self.a, self.b, p) != 0 {
            return false;
        }
        let r = self.direction();
        let rr = r.length_squared();
        let slack = r.length() * line_tolerance(self.a, self.b, p);
        let along = (p - self.a).dot(r);
        along >= -slack && along <= rr + slack
    }

    /// Distance between the closest points of two segments; `0` when they
    /// intersect or touch (as decided by [`intersects`](Self::intersects)).
    ///
    /// For segments that do not meet, the closest pair always involves an
    /// endpoint, so this is the smallest of the four endpoint-to-segment
    /// distances; it is therefore exact (up to rounding) for parallel,
    /// collinear and zero-length segments too.
    #[must_use]
    pub fn distance_to_segment(&self, other: &Segment) -> f64 {
        if !self.is_finite() || !other.is_finite() {
            // `f64::min` would hide a NaN.
            return f64::NAN;
        }
        if self.intersects(other) {
            return 0.0;
        }
        self.distance_to_point(other.a)
            .min(self.distance_to_point(other.b))
            .min(other.distance_to_point(self.a))
            .min(other.distance_to_point(self.b))
    }

    /// Whether the two segments have a point in common (touching endpoints
    /// included). Same as `self.intersect(other).is_some()`.
    #[must_use]
    pub fn intersects(&self, other: &Segment) -> bool {
        self.intersect(other).is_some()
    }

    /// How `self` and `other` meet.
    ///
    /// * Non-parallel segments meet in at most one [`Point`]; its parameters
    ///   `t` (on `self`) and `u` (on `other`) are clamped to `[0, 1]`, and
    ///   when one segment ends on the other within tolerance the reported
    ///   point is that endpoint exactly.
    /// * Collinear segments (see the [module documentation](self)) that share
    ///   a stretch of positive length give an [`Overlap`], described by
    ///   parameters on `self`; if they share only one point, a [`Point`].
    /// * A zero-length segment is a point: it meets the other segment when it
    ///   lies on it ([`contains_point`](Self::contains_point)); two
    ///   zero-length segments meet when their points are equal.
    ///
    /// Non-finite coordinates give [`None`].
    ///
    /// [`Point`]: SegmentIntersection::Point
    /// [`Overlap`]: SegmentIntersection::Overlap
    /// [`None`]: SegmentIntersection::None
    #[must_use]
    pub fn intersect(&self, other: &Segment) -> SegmentIntersection {
        use SegmentIntersection as I;

        if !self.is_finite() || !other.is_finite() {
            return I::None;
        }
        match (self.is_point(), other.is_point()) {
            (true, true) => {
                return if self.a == other.a {
                    I::Point {
                        point: self.a,
                        t: 0.0,
                        u: 0.0,
                    }
                } else {
                    I::None
                };
            }
            (true, false) => {
                return if other.contains_point(self.a) {
                    I::Point {
                        point: self.a,
                        t: 0.0,
                        u: other.closest_param(self.a),
                    }
                } else {
                    I::None
                };
            }
            (false, true) => {
                return if self.contains_point(other.a) {
                    I::Point {
                        point: other.a,
                        t: self.closest_param(other.a),
                        u: 0.0,
                    }
                } else {
                    I::None
                };
            }
            (false, false) => {}
        }

        let (a, b, c, d) = (self.a, self.b, other.a, other.b);
        let r = b - a;
        let s = d - c;
        // Sides of c and d relative to line ab, and of a and b relative to cd.
        let o1 = orientation(a, b, c);
        let o2 = orientation(a, b, d);
        let o3 = orientation(c, d, a);
        let o4 = orientation(c, d, b);

        if (o1 == 0 && o2 == 0) || (o3 == 0 && o4 == 0) {
            return self.intersect_collinear(other);
        }
        if o1 * o2 > 0 || o3 * o4 > 0 {
            return I::None;
        }

        // An endpoint on the other segment's line: since the lines are not
        // parallel, that endpoint is the only candidate, and it must lie
        // within the other segment (nearly parallel lines could otherwise
        // pass the sign tests with two far-apart endpoints on each other's
        // lines).
        if o1 == 0 || o2 == 0 || o3 == 0 || o4 == 0 {
            let candidates = [
                (o1, c, false, 0.0),
                (o2, d, false, 1.0),
                (o3, a, true, 0.0),
                (o4, b, true, 1.0),
            ];
            for (o, point, on_self, param) in candidates {
                if o != 0 {
                    continue;
                }
                if on_self && other.contains_point(point) {
                    let u = other.closest_param(point);
                    return I::Point { point, t: param, u };
                }
                if !on_self && self.contains_point(point) {
                    let t = self.closest_param(point);
                    return I::Point { point, t, u: param };
                }
            }
            return I::None;
        }

        // A proper crossing: each segment strictly straddles the other's
        // line. The signed areas are linear along each segment, so the
        // parameters follow from where they vanish; the denominators are
        // non-zero because the two values have strictly opposite signs.
        let c1 = r.perp_dot(c - a);
        let c2 = r.perp_dot(d - a);
        let c3 = s.perp_dot(a - c);
        let c4 = s.perp_dot(b - c);
        let t = (c3 / (c3 - c4)).clamp(0.0, 1.0);
        let u = (c1 / (c1 - c2)).clamp(0.0, 1.0);
        I::Point {
            point: self.point_at(t),
            t,
            u,
        }
    }

    /// Intersection of two segments of positive length known to be
    /// collinear.
    ///
    /// Both are projected onto the direction of the longer one (the better
    /// conditioned axis), the projected intervals are intersected, and the
    /// result is mapped back to parameters on `self`, exactly for `self`'s
    /// own endpoints.
    fn intersect_collinear(&self, other: &Segment) -> SegmentIntersection {
        let r = self.direction();
        let s = other.direction();
        let axis = if s.length_squared() > r.length_squared() {
            s
        } else {
            r
        };
        // Coordinates along `axis`, relative to `self.a`.
        let pb = r.dot(axis);
        let pc = (other.a - self.a).dot(axis);
        let pd = (other.b - self.a).dot(axis);
        let lo = 0.0f64.min(pb).max(pc.min(pd));
        let mut hi = 0.0f64.max(pb).min(pc.max(pd));
        // Ends that miss each other by rounding still touch.
        let axis_len = axis.length();
        let slack = axis_len
            * (COLLINEAR_EPS * axis_len
                + ROUNDING_ULPS * f64::EPSILON * magnitude(&[self.a, self.b, other.a, other.b]));
        if lo > hi + slack || lo.is_nan() || hi.is_nan() {
            return SegmentIntersection::None;
        }
        hi = hi.max(lo);
        if pb == 0.0 {
            // `self` is perpendicular to the (much longer) `other` and within
            // tolerance of its line: it touches `other` at about `a`.
            return SegmentIntersection::Point {
                point: self.a,
                t: 0.0,
                u: other.closest_param(self.a),
            };
        }
        // x / pb is exact for x == 0 and x == pb.
        let ta = (lo / pb).clamp(0.0, 1.0);
        let tb = (hi / pb).clamp(0.0, 1.0);
        let (t0, t1) = if ta <= tb { (ta, tb) } else { (tb, ta) };
        if t0 < t1 {
            return SegmentIntersection::Overlap { t0, t1 };
        }
        // A single common point, an endpoint of one of the two: report it
        // exactly.
        let point = if t0 == 0.0 {
            self.a
        } else if t0 == 1.0 {
            self.b
        } else if lo == pc {
            other.a
        } else if lo == pd {
            other.b
        } else {
            self.point_at(t0)
        };
        SegmentIntersection::Point {
            point,
            t: t0,
            u: other.closest_param(point),
        }
    }

    /// The axis-aligned bounding box of the segment, as a parry [`Aabb`].
    #[must_use]
    pub fn aabb(&self) -> Aabb {
        Aabb::new(self.a.min(self.b), self.a.max(self.b))
    }

    /// The same segment as a parry shape, for parry's queries.
    #[must_use]
    pub fn to_parry(&self) -> parry2d_f64::shape::Segment {
        parry2d_f64::shape::Segment::new(self.a, self.b)
    }
}

impl From<Segment> for parry2d_f64::shape::Segment {
    fn from(s: Segment) -> Self {
        s.to_parry()
    }
}

impl From<parry2d_f64::shape::Segment> for Segment {
    fn from(s: parry2d_f64::shape::Segment) -> Self {
        Segment::new(s.a, s.b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn seg(ax: f64, ay: f64, bx: f64, by: f64) -> Segment {
        Segment::new(DVec2::new(ax, ay), DVec2::new(bx, by))
    }

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn basics() {
        let s = seg(0.0, 0.0, 3.0, 4.0);
        assert_eq!(s.length(), 5.0);
        assert_eq!(s.direction(), v(3.0, 4.0));
        let unit = s.unit_direction().unwrap_or_default();
        assert!(unit.distance(v(0.6, 0.8)) < 1e-15, "{unit}");
        assert_eq!(s.point_at(0.0), s.a);
        assert_eq!(s.point_at(1.0), s.b);
        assert_eq!(s.midpoint(), v(1.5, 2.0));
        assert!(!s.is_degenerate(1.0));
        assert!(s.is_degenerate(5.0));
        assert_eq!(seg(1.0, 1.0, 1.0, 1.0).unit_direction(), None);
        let aabb = seg(2.0, -1.0, -3.0, 4.0).aabb();
        assert_eq!(aabb.mins, v(-3.0, -1.0));
        assert_eq!(aabb.maxs, v(2.0, 4.0));
    }

    #[test]
    fn closest() {
        let s = seg(0.0, 0.0, 2.0, 0.0);
        assert_eq!(s.closest_param(v(1.0, 5.0)), 0.5);
        assert_eq!(s.closest_param(v(-1.0, 5.0)), 0.0);
        assert_eq!(s.closest_param(v(9.0, 5.0)), 1.0);
        assert_eq!(s.closest_point(v(1.5, -2.0)), v(1.5, 0.0));
        assert_eq!(s.distance_to_point(v(1.5, -2.0)), 2.0);
        assert_eq!(s.distance_to_point(v(5.0, 4.0)), 5.0);
        let p = seg(1.0, 1.0, 1.0, 1.0);
        assert_eq!(p.closest_param(v(3.0, 3.0)), 0.0);
        assert_eq!(p.distance_to_point(v(4.0, 5.0)), 5.0);
        assert!(s.closest_param(v(f64::NAN, 0.0)).is_nan());
    }

    #[test]
    fn crossing() {
        let s = seg(0.0, 0.0, 2.0, 2.0);
        let o = seg(0.0, 2.0, 2.0, 0.0);
        match s.intersect(&o) {
            SegmentIntersection::Point { point, t, u } => {
                assert!(point.distance(v(1.0, 1.0)) < 1e-15);
                assert!((t - 0.5).abs() < 1e-15);
                assert!((u - 0.5).abs() < 1e-15);
            }
            other => panic!("expected a point, got {other:?}"),
        }
        assert_eq!(s.distance_to_segment(&o), 0.0);
    }

    #[test]
    fn t_touching_at_endpoint() {
        let s = seg(0.0, 0.0, 2.0, 0.0);
        let o = seg(1.0, 0.0, 1.0, 3.0);
        assert_eq!(
            s.intersect(&o),
            SegmentIntersection::Point {
                point: v(1.0, 0.0),
                t: 0.5,
                u: 0.0
            }
        );
        assert_eq!(
            o.intersect(&s),
            SegmentIntersection::Point {
                point: v(1.0, 0.0),
                t: 0.0,
                u: 0.5
            }
        );
        // Touching at endpoints of both (an L shape).
        let l = seg(2.0, 0.0, 2.0, 5.0);
        assert_eq!(
            s.intersect(&l),
            SegmentIntersection::Point {
                point: v(2.0, 0.0),
                t: 1.0,
                u: 0.0
            }
        );
        assert_eq!(s.distance_to_segment(&l), 0.0);
        // Just short of touching.
        let near = seg(1.0, 1e-9, 1.0, 3.0);
        assert!(!s.intersects(&near));
        assert!((s.distance_to_segment(&near) - 1e-9).abs() < 1e-20);
    }

    #[test]
    fn touching_with_awkward_numbers() {
        // The endpoint of `o` is computed to lie on `s`; rounding must not
        // make it miss.
        let s = seg(0.1, 0.3, 0.7, 1.9);
        for k in 1..50 {
            let t = f64::from(k) / 50.0;
            let p = s.point_at(t);
            let o = Segment::new(p, p + v(0.37, -0.91));
            assert!(s.intersects(&o), "t = {t}");
            assert!(o.intersects(&s), "t = {t}");
            assert_eq!(s.distance_to_segment(&o), 0.0);
        }
    }

    #[test]
    fn parallel_disjoint() {
        let s = seg(0.0, 0.0, 2.0, 0.0);
        let o = seg(0.0, 1.0, 2.0, 1.0);
        assert_eq!(s.intersect(&o), SegmentIntersection::None);
        assert_eq!(s.distance_to_segment(&o), 1.0);
        let shifted = seg(3.0, 1.0, 5.0, 1.0);
        assert!((s.distance_to_segment(&shifted) - 2f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn collinear_overlapping() {
        let s = seg(0.0, 0.0, 4.0, 0.0);
        let o = seg(3.0, 0.0, 1.0, 0.0);
        assert_eq!(
            s.intersect(&o),
            SegmentIntersection::Overlap { t0: 0.25, t1: 0.75 }
        );
        let o = seg(-1.0, 0.0, 2.0, 0.0);
        assert_eq!(
            s.intersect(&o),
            SegmentIntersection::Overlap { t0: 0.0, t1: 0.5 }
        );
        // Contains the whole of `s`.
        let o = seg(5.0, 0.0, -5.0, 0.0);
        assert_eq!(
            s.intersect(&o),
            SegmentIntersection::Overlap { t0: 0.0, t1: 1.0 }
        );
        assert_eq!(s.distance_to_segment(&o), 0.0);
        // Diagonal.
        let d = seg(0.0, 0.0, 3.0, 3.0);
        let e = seg(1.0, 1.0, 5.0, 5.0);
        match d.intersect(&e) {
            SegmentIntersection::Overlap { t0, t1 } => {
                assert!((t0 - 1.0 / 3.0).abs() < 1e-15);
                assert_eq!(t1, 1.0);
            }
            other => panic!("expected overlap, got {other:?}"),
        }
    }

    #[test]
    fn collinear_disjoint() {
        let s = seg(0.0, 0.0, 1.0, 1.0);
        let o = seg(2.0, 2.0, 3.0, 3.0);
        assert_eq!(s.intersect(&o), SegmentIntersection::None);
        assert!((s.distance_to_segment(&o) - 2f64.sqrt()).abs() < 1e-15);
        assert!((o.distance_to_segment(&s) - 2f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn collinear_touching_at_one_point() {
        let s = seg(0.0, 0.0, 1.0, 0.0);
        let o = seg(3.0, 0.0, 1.0, 0.0);
        assert_eq!(
            s.intersect(&o),
            SegmentIntersection::Point {
                point: v(1.0, 0.0),
                t: 1.0,
                u: 1.0
            }
        );
        assert_eq!(
            o.intersect(&s),
            SegmentIntersection::Point {
                point: v(1.0, 0.0),
                t: 1.0,
                u: 1.0
            }
        );
        let back = seg(-2.0, 0.0, 0.0, 0.0);
        assert_eq!(
            s.intersect(&back),
            SegmentIntersection::Point {
                point: v(0.0, 0.0),
                t: 0.0,
                u: 1.0
            }
        );
        assert_eq!(s.distance_to_segment(&back), 0.0);
    }

    #[test]
    fn zero_length_segments() {
        let s = seg(0.0, 0.0, 4.0, 0.0);
        let on = seg(1.0, 0.0, 1.0, 0.0);
        let off = seg(1.0, 0.5, 1.0, 0.5);
        let beyond = seg(5.0, 0.0, 5.0, 0.0);
        assert_eq!(
            on.intersect(&s),
            SegmentIntersection::Point {
                point: v(1.0, 0.0),
                t: 0.0,
                u: 0.25
            }
        );
        assert_eq!(
            s.intersect(&on),
            SegmentIntersection::Point {
                point: v(1.0, 0.0),
                t: 0.25,
                u: 0.0
            }
        );
        assert_eq!(off.intersect(&s), SegmentIntersection::None);
        assert_eq!(s.intersect(&beyond), SegmentIntersection::None);
        assert_eq!(off.distance_to_segment(&s), 0.5);
        assert_eq!(s.distance_to_segment(&beyond), 1.0);
        // At an endpoint.
        let end = seg(4.0, 0.0, 4.0, 0.0);
        assert!(s.intersects(&end));
        // Both zero-length.
        assert!(on.intersects(&on));
        assert!(!on.intersects(&off));
        assert_eq!(on.distance_to_segment(&off), 0.5);
        assert_eq!(on.distance_to_segment(&on), 0.0);
    }

    #[test]
    fn non_finite_does_not_panic() {
        let s = seg(0.0, 0.0, 1.0, 1.0);
        let n = seg(f64::NAN, 0.0, 1.0, 0.0);
        let i = seg(f64::INFINITY, 0.0, 1.0, 0.0);
        assert!(!s.intersects(&n));
        assert!(!n.intersects(&s));
        assert!(!s.intersects(&i));
        assert!(s.distance_to_segment(&n).is_nan());
        assert!(n.distance_to_segment(&n).is_nan());
        assert!(!s.contains_point(v(f64::NAN, 0.5)));
        let _ = n.aabb();
        let _ = i.closest_point(v(0.0, 0.0));
    }

    #[test]
    fn scale_invariance_of_collinearity() {
        for scale in [1e-9, 1e-3, 1.0, 1e3, 1e9] {
            let s = seg(0.0, 0.0, 3.0 * scale, 3.0 * scale);
            let o = seg(1.0 * scale, 1.0 * scale, 5.0 * scale, 5.0 * scale);
            assert!(matches!(
                s.intersect(&o),
                SegmentIntersection::Overlap { .. }
            ));
            let off = seg(scale, 1.001 * scale, 5.0 * scale, 5.0 * scale);
            assert!(!matches!(
                s.intersect(&off),
                SegmentIntersection::Overlap { .. }
            ));
        }
    }

    fn coord() -> impl Strategy<Value = f64> {
        // Small integer grids make exact touching and collinearity common.
        prop_oneof![-10.0f64..10.0, (-4i32..=4).prop_map(f64::from),]
    }

    fn segment() -> impl Strategy<Value = Segment> {
        (coord(), coord(), coord(), coord()).prop_map(|(ax, ay, bx, by)| seg(ax, ay, bx, by))
    }

    /// Upper bound of the distance by dense sampling of `s` against the
    /// exact point-segment distance to `o`.
    fn sampled_distance(s: &Segment, o: &Segment, n: u32) -> f64 {
        (0..=n)
            .map(|k| o.distance_to_point(s.point_at(f64::from(k) / f64::from(n))))
            .fold(f64::INFINITY, f64::min)
    }

    /// Minimum over `t` of `dist(s.point_at(t), o)`, a convex function, by
    /// ternary search.
    fn convex_distance(s: &Segment, o: &Segment) -> f64 {
        let f = |t: f64| o.distance_to_point(s.point_at(t));
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for _ in 0..200 {
            let m1 = lo + (hi - lo) / 3.0;
            let m2 = hi - (hi - lo) / 3.0;
            if f(m1) <= f(m2) {
                hi = m2;
            } else {
                lo = m1;
            }
        }
        f(0.5 * (lo + hi)).min(f(0.0)).min(f(1.0))
    }

    fn parry_distance(s: &Segment, o: &Segment) -> f64 {
        let id = parry2d_f64::math::Pose::IDENTITY;
        match parry2d_f64::query::distance(&id, &s.to_parry(), &id, &o.to_parry()) {
            Ok(d) => d.distance,
            Err(_) => f64::NAN,
        }
    }

    proptest! {
        #[test]
        fn distance_matches_references(s in segment(), o in segment()) {
            let d = s.distance_to_segment(&o);
            prop_assert!(d >= 0.0);
            prop_assert_eq!(d, o.distance_to_segment(&s));
            // Sampling gives an upper bound that converges from above.
            let n = 2000;
            let sampled = sampled_distance(&s, &o, n).min(sampled_distance(&o, &s, n));
            let step = s.length().max(o.length()) / f64::from(n);
            prop_assert!(d <= sampled + 1e-12, "{} > sampled {}", d, sampled);
            prop_assert!(sampled <= d + step + 1e-12, "sampled {} vs {}", sampled, d);
            let exact = convex_distance(&s, &o);
            prop_assert!((exact - d).abs() <= 1e-10, "reference {} vs {}", exact, d);
            // parry measures an actual pair of points, so it is never below
            // the true distance; it can overestimate for nearly parallel
            // segments, but agrees on these (grid-heavy) random ones.
            let p = parry_distance(&s, &o);
            prop_assert!((p - d).abs() <= 1e-9, "parry {} vs {}", p, d);
        }

        #[test]
        fn intersection_points_lie_on_both(s in segment(), o in segment()) {
            match s.intersect(&o) {
                SegmentIntersection::None => {
                    prop_assert!(s.distance_to_segment(&o) > 0.0);
                }
                SegmentIntersection::Point { point, t, u } => {
                    prop_assert!((0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u));
                    let tol = 1e-9;
                    prop_assert!(s.distance_to_point(point) <= tol);
                    prop_assert!(o.distance_to_point(point) <= tol);
                    prop_assert!(s.point_at(t).distance(point) <= tol);
                    prop_assert!(o.point_at(u).distance(point) <= tol);
                }
                SegmentIntersection::Overlap { t0, t1 } => {
                    prop_assert!(0.0 <= t0 && t0 < t1 && t1 <= 1.0);
                    for t in [t0, 0.5 * (t0 + t1), t1] {
                        prop_assert!(o.distance_to_point(s.point_at(t)) <= 1e-9);
                    }
                }
            }
            // Symmetric in whether they meet.
            prop_assert_eq!(s.intersects(&o), o.intersects(&s));
        }

        #[test]
        fn endpoint_on_segment_always_intersects(s in segment(), t in 0.0f64..=1.0, dx in -5.0f64..5.0, dy in -5.0f64..5.0) {
            let p = s.point_at(t);
            let o = Segment::new(p, p + DVec2::new(dx, dy));
            prop_assert!(s.intersects(&o));
            prop_assert!(o.intersects(&s));
        }
    }
}
