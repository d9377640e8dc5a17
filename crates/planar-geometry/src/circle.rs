//! Circles and circle-circle intersection (the geometric core of two-link
//! inverse kinematics).
//!
//! # Tolerance
//!
//! Tangency and coincidence are decided with the absolute tolerance
//!
//! ```text
//! tol = TANGENT_EPS * (r1 + r2)  +  8 * f64::EPSILON * m
//! ```
//!
//! where `m` is the largest coordinate magnitude of the two centres. The
//! first term is relative to the scale of the radii ([`TANGENT_EPS`]); the
//! second is a few units of the resolution of the centre coordinates, so
//! that a tangency constructed by rounding arithmetic away from the origin
//! is still found. Circles whose centre distance `d` is within `tol` of
//! `r1 + r2` (or of `|r1 - r2|`) touch, and circles with `d <= tol` and
//! `|r1 - r2| <= tol` coincide. Two zero-radius circles (points) therefore
//! meet only when their centres agree to within a few ulps, and a point meets
//! a circle when it lies on it within `tol`.

use glam::DVec2;
use parry2d_f64::bounding_volume::Aabb;

/// Relative tolerance of tangency and coincidence tests, as a fraction of
/// the sum of the radii (see the [module documentation](self)).
pub const TANGENT_EPS: f64 = 1e-12;

/// Multiple of `f64::EPSILON` times the centres' coordinate magnitude added
/// to the tolerance, for rounding in the inputs themselves.
const ROUNDING_ULPS: f64 = 8.0;

/// A circle: the points at distance `radius` from `centre`.
///
/// A radius of zero is allowed (the circle is the single point `centre`).
/// Negative or NaN radii are invalid: such circles meet nothing.
#[derive(Copy, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Circle {
    /// Centre point.
    pub centre: DVec2,
    /// Radius, `>= 0`, in the same length unit as the centre.
    pub radius: f64,
}

/// How two circles meet; see [`Circle::intersect`].
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum CircleIntersection {
    /// No common point because they are too far apart (each lies outside the
    /// other). Also the answer for invalid input (non-finite centre, negative
    /// or non-finite radius).
    Disjoint,
    /// No common point because one lies strictly inside the other (including
    /// concentric circles of different radii).
    Contained,
    /// The circles touch in one point, externally or internally.
    Tangent(DVec2),
    /// Two crossing points. The first lies to the **left** of the directed
    /// line from the first circle's centre to the second's
    /// (counter-clockwise side), the second to the right.
    Two(DVec2, DVec2),
    /// The circles are the same (within tolerance): infinitely many common
    /// points.
    Coincident,
}

impl Circle {
    /// The circle with the given centre and radius.
    #[must_use]
    pub const fn new(centre: DVec2, radius: f64) -> Self {
        Self { centre, radius }
    }

    /// Whether the centre is finite and the radius finite and `>= 0`.
    #[must_use]
    pub fn is_valid(&self) -> bool {
        self.centre.is_finite() && self.radius.is_finite() && self.radius >= 0.0
    }

    /// The point of the circle at direction `angle` (radians,
    /// counter-clockwise from the positive x axis).
    #[must_use]
    pub fn point_at(&self, angle: f64) -> DVec2 {
        let (s, c) = angle.sin_cos();
        self.centre + self.radius * DVec2::new(c, s)
    }

    /// Whether `p` lies in the closed disc bounded by the circle (no
    /// tolerance).
    #[must_use]
    pub fn contains_point(&self, p: DVec2) -> bool {
        self.centre.distance(p) <= self.radius
    }

    /// The axis-aligned bounding box of the circle, as a parry [`Aabb`].
    #[must_use]
    pub fn aabb(&self) -> Aabb {
        let r = DVec2::splat(self.radius);
        Aabb::new(self.centre - r, self.centre + r)
    }

    /// How `self` and `other` meet; see [`CircleIntersection`] and the
    /// [module documentation](self) for the tolerance.
    ///
    /// The crossing points use the stable form
    /// `a = (d + (r1 - r2)(r1 + r2) / d) / 2` (distance from `self.centre`
    /// along the centre line) and `h = sqrt(max(r1^2 - a^2, 0))` (distance
    /// off it). A tangent point is placed on the centre line, splitting any
    /// gap within the tolerance evenly between the two circles.
    #[must_use]
    pub fn intersect(&self, other: &Circle) -> CircleIntersection {
        use CircleIntersection as I;

        if !self.is_valid() || !other.is_valid() {
            return I::Disjoint;
        }
        let (r1, r2) = (self.radius, other.radius);
        let delta = other.centre - self.centre;
        let d = delta.length();
        let m = self
            .centre
            .abs()
            .max_element()
            .max(other.centre.abs().max_element());
        let tol = TANGENT_EPS * (r1 + r2) + ROUNDING_ULPS * f64::EPSILON * m;
        let sum = r1 + r2;
        let diff = (r1 - r2).abs();

        if d <= tol && diff <= tol {
            return I::Coincident;
        }
        if d == 0.0 {
            // Concentric, distinct radii.
            return I::Contained;
        }
        if d > sum + tol || !d.is_finite() {
            return I::Disjoint;
        }
        if d < diff - tol {
            return I::Contained;
        }
        let u = delta / d;
        if (d - sum).abs() <= tol {
            // External tangency: split the gap `d - sum` evenly.
            return I::Tangent(self.centre + u * (r1 + 0.5 * (d - sum)));
        }
        if (d - diff).abs() <= tol {
            // Internal tangency, on the side of the smaller circle away from
            // the larger one's centre.
            let gap = d - diff;
            let along = if r1 >= r2 {
                r1 + 0.5 * gap
            } else {
                -r1 + 0.5 * gap
            };
            return I::Tangent(self.centre + u * along);
        }
        // Here diff + tol < d < sum - tol, so d > 0 and the circles cross.
        // (tol == 0 only for r1 = r2 = 0 at the origin, and then `sum - tol`
        // is 0, so this point is not reached.)
        let a = 0.5 * (d + (r1 - r2) * (r1 + r2) / d);
        let h = (r1 * r1 - a * a).max(0.0).sqrt();
        let foot = self.centre + u * a;
        let left = u.perp() * h;
        I::Two(foot + left, foot - left)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn c(x: f64, y: f64, r: f64) -> Circle {
        Circle::new(DVec2::new(x, y), r)
    }

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn two_points_ordered_left_first() {
        let a = c(0.0, 0.0, 5.0);
        let b = c(8.0, 0.0, 5.0);
        match a.intersect(&b) {
            CircleIntersection::Two(p, q) => {
                assert!(p.distance(v(4.0, 3.0)) < 1e-14, "{p}");
                assert!(q.distance(v(4.0, -3.0)) < 1e-14, "{q}");
            }
            other => panic!("expected two points, got {other:?}"),
        }
        // Swapping the circles swaps which side is left.
        match b.intersect(&a) {
            CircleIntersection::Two(p, q) => {
                assert!(p.distance(v(4.0, -3.0)) < 1e-14);
                assert!(q.distance(v(4.0, 3.0)) < 1e-14);
            }
            other => panic!("expected two points, got {other:?}"),
        }
    }

    #[test]
    fn tangents() {
        assert_eq!(
            c(0.0, 0.0, 2.0).intersect(&c(5.0, 0.0, 3.0)),
            CircleIntersection::Tangent(v(2.0, 0.0))
        );
        // Internal: small inside big.
        assert_eq!(
            c(0.0, 0.0, 5.0).intersect(&c(0.0, 3.0, 2.0)),
            CircleIntersection::Tangent(v(0.0, 5.0))
        );
        assert_eq!(
            c(0.0, 3.0, 2.0).intersect(&c(0.0, 0.0, 5.0)),
            CircleIntersection::Tangent(v(0.0, 5.0))
        );
        // Within tolerance.
        match c(0.0, 0.0, 1.0).intersect(&c(2.0 + 1e-13, 0.0, 1.0)) {
            CircleIntersection::Tangent(p) => assert!(p.distance(v(1.0, 0.0)) < 1e-12),
            other => panic!("expected tangent, got {other:?}"),
        }
        // Outside tolerance on either side.
        assert_eq!(
            c(0.0, 0.0, 1.0).intersect(&c(2.0 + 1e-9, 0.0, 1.0)),
            CircleIntersection::Disjoint
        );
        assert!(matches!(
            c(0.0, 0.0, 1.0).intersect(&c(2.0 - 1e-9, 0.0, 1.0)),
            CircleIntersection::Two(..)
        ));
    }

    #[test]
    fn disjoint_contained_concentric_coincident() {
        assert_eq!(
            c(0.0, 0.0, 1.0).intersect(&c(3.0, 0.0, 1.0)),
            CircleIntersection::Disjoint
        );
        assert_eq!(
            c(0.0, 0.0, 5.0).intersect(&c(1.0, 0.0, 1.0)),
            CircleIntersection::Contained
        );
        assert_eq!(
            c(1.0, 0.0, 1.0).intersect(&c(0.0, 0.0, 5.0)),
            CircleIntersection::Contained
        );
        assert_eq!(
            c(2.0, 2.0, 1.0).intersect(&c(2.0, 2.0, 3.0)),
            CircleIntersection::Contained
        );
        assert_eq!(
            c(2.0, 2.0, 3.0).intersect(&c(2.0, 2.0, 3.0)),
            CircleIntersection::Coincident
        );
        assert_eq!(
            c(2.0, 2.0, 3.0).intersect(&c(2.0, 2.0 + 1e-14, 3.0)),
            CircleIntersection::Coincident
        );
    }

    #[test]
    fn zero_radius() {
        let p = c(1.0, 1.0, 0.0);
        assert_eq!(p.intersect(&p), CircleIntersection::Coincident);
        assert_eq!(p.intersect(&c(1.0, 2.0, 0.0)), CircleIntersection::Disjoint);
        // A point on a circle.
        assert_eq!(
            p.intersect(&c(4.0, 5.0, 5.0)),
            CircleIntersection::Tangent(v(1.0, 1.0))
        );
        assert_eq!(
            c(4.0, 5.0, 5.0).intersect(&p),
            CircleIntersection::Tangent(v(1.0, 1.0))
        );
        // Inside and outside.
        assert_eq!(
            p.intersect(&c(2.0, 1.0, 3.0)),
            CircleIntersection::Contained
        );
        assert_eq!(p.intersect(&c(9.0, 1.0, 3.0)), CircleIntersection::Disjoint);
        // A point at the centre of a circle.
        assert_eq!(
            p.intersect(&c(1.0, 1.0, 3.0)),
            CircleIntersection::Contained
        );
    }

    #[test]
    fn invalid_input_does_not_panic() {
        let good = c(0.0, 0.0, 1.0);
        for bad in [
            c(f64::NAN, 0.0, 1.0),
            c(0.0, 0.0, f64::NAN),
            c(0.0, 0.0, -1.0),
            c(f64::INFINITY, 0.0, 1.0),
            c(0.0, 0.0, f64::INFINITY),
        ] {
            assert!(!bad.is_valid());
            assert_eq!(good.intersect(&bad), CircleIntersection::Disjoint);
            assert_eq!(bad.intersect(&good), CircleIntersection::Disjoint);
        }
        // Huge but finite: the distance overflows.
        let far = c(f64::MAX, f64::MAX, 1.0);
        assert_eq!(
            c(-f64::MAX, -f64::MAX, 1.0).intersect(&far),
            CircleIntersection::Disjoint
        );
    }

    #[test]
    fn helpers() {
        let k = c(1.0, 2.0, 2.0);
        assert!(k.point_at(0.0).distance(v(3.0, 2.0)) < 1e-15);
        assert!(k.contains_point(v(1.0, 4.0)));
        assert!(!k.contains_point(v(1.0, 4.1)));
        let b = k.aabb();
        assert_eq!(b.mins, v(-1.0, 0.0));
        assert_eq!(b.maxs, v(3.0, 4.0));
    }

    fn on_both(p: DVec2, a: &Circle, b: &Circle) -> bool {
        (p.distance(a.centre) - a.radius).abs() <= 1e-9
            && (p.distance(b.centre) - b.radius).abs() <= 1e-9
    }

    fn circle() -> impl Strategy<Value = Circle> {
        (
            -10.0f64..10.0,
            -10.0f64..10.0,
            prop_oneof![Just(0.0), 0.0f64..8.0],
        )
            .prop_map(|(x, y, r)| c(x, y, r))
    }

    proptest! {
        #[test]
        fn points_lie_on_both_circles(a in circle(), b in circle()) {
            let d = a.centre.distance(b.centre);
            let (r1, r2) = (a.radius, b.radius);
            match a.intersect(&b) {
                CircleIntersection::Two(p, q) => {
                    prop_assert!(on_both(p, &a, &b), "{:?}", p);
                    prop_assert!(on_both(q, &a, &b), "{:?}", q);
                    let dir = b.centre - a.centre;
                    prop_assert!(dir.perp_dot(p - a.centre) >= 0.0);
                    prop_assert!(dir.perp_dot(q - a.centre) <= 0.0);
                    prop_assert!(d < r1 + r2 && d > (r1 - r2).abs());
                }
                CircleIntersection::Tangent(p) => prop_assert!(on_both(p, &a, &b)),
                CircleIntersection::Disjoint => prop_assert!(d > r1 + r2),
                CircleIntersection::Contained => prop_assert!(d < (r1 - r2).abs()),
                CircleIntersection::Coincident => {
                    prop_assert!(d <= 1e-9 && (r1 - r2).abs() <= 1e-9);
                }
            }
        }

        #[test]
        fn constructed_tangents_are_found(
            a in circle(),
            r2 in 0.0f64..8.0,
            angle in -4.0f64..4.0,
            internal in any::<bool>(),
        ) {
            let d = if internal { (a.radius - r2).abs() } else { a.radius + r2 };
            prop_assume!(d > 1e-6);
            let b = Circle::new(a.centre + d * DVec2::new(angle.cos(), angle.sin()), r2);
            match a.intersect(&b) {
                CircleIntersection::Tangent(p) => prop_assert!(on_both(p, &a, &b)),
                other => prop_assert!(false, "expected tangent, got {:?}", other),
            }
        }

        #[test]
        fn constructed_crossings_are_found(
            cx in -10.0f64..10.0,
            cy in -10.0f64..10.0,
            r1 in 0.01f64..8.0,
            angle in -4.0f64..4.0,
            phi in 0.01f64..3.13,
            rho in 0.1f64..8.0,
        ) {
            // A point p on `a`, and a circle through p centred at distance rho
            // from p in a direction that is not along the radius.
            let a = c(cx, cy, r1);
            let p = a.point_at(angle);
            let dir = angle + core::f64::consts::PI + phi;
            let b = Circle::new(p + rho * DVec2::new(dir.cos(), dir.sin()), rho);
            match a.intersect(&b) {
                CircleIntersection::Two(x, y) => {
                    prop_assert!(on_both(x, &a, &b));
                    prop_assert!(on_both(y, &a, &b));
                    prop_assert!(x.distance(p) < 1e-8 || y.distance(p) < 1e-8);
                }
                CircleIntersection::Tangent(x) => prop_assert!(x.distance(p) < 1e-5),
                other => prop_assert!(false, "expected crossing, got {:?}", other),
            }
        }
    }
}
