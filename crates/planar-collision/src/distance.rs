//! The exact per-pair predicates on the hot path: segment-to-segment and
//! segment-to-polygon distances, and whether a segment enters a polygon's
//! interior (the `safety_distance = 0` rule).
//!
//! "Exact" means exact up to floating-point rounding: the closest pair of two
//! segments that do not cross always involves an endpoint, so their distance
//! is the smallest of four point-to-segment distances; a proper crossing is
//! decided by the signs of four cross products. This is the same
//! characterisation as [`planar_geometry::Segment::distance_to_segment`],
//! computed without its collinearity tolerances (which cost a square root per
//! orientation test): the two agree to within rounding, and the test suite
//! holds them to 1e-9.

use planar_geometry::parry::bounding_volume::Aabb;
use planar_geometry::{DVec2, Polygon, Segment, SegmentIntersection};

/// Squared distance from `p` to the segment from `a` to `b` (a point when
/// `a == b`).
#[inline]
pub(crate) fn point_segment_dist2(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let ap = p - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        (ap.dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (ap - t * ab).length_squared()
}

/// Distance between the segments `a`-`b` and `c`-`d`: `0` when they cross,
/// otherwise the smallest endpoint-to-segment distance. Zero-length segments
/// are points. The coordinates must be finite (callers check the arm's
/// segments; obstacle edges are finite by construction).
#[inline]
pub(crate) fn segment_distance(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> f64 {
    let r = b - a;
    let s = d - c;
    let o1 = r.perp_dot(c - a);
    let o2 = r.perp_dot(d - a);
    let o3 = s.perp_dot(a - c);
    let o4 = s.perp_dot(b - c);
    if ((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0))
        && ((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0))
    {
        return 0.0;
    }
    let d2 = point_segment_dist2(c, a, b)
        .min(point_segment_dist2(d, a, b))
        .min(point_segment_dist2(a, c, d))
        .min(point_segment_dist2(b, c, d));
    d2.sqrt()
}

/// Distance from the segment to the polygon (the closed region): `0` when the
/// segment touches or crosses the boundary or lies inside, otherwise the
/// smallest segment-to-edge distance.
pub(crate) fn polygon_distance(s: &Segment, polygon: &Polygon) -> f64 {
    let d = polygon
        .edges()
        .map(|e| segment_distance(s.a, s.b, e.a, e.b))
        .fold(f64::INFINITY, f64::min);
    if d > 0.0 && polygon.contains_point(s.a) {
        0.0
    } else {
        d
    }
}

/// Whether `p` is in the polygon's interior: inside, and not on the boundary
/// (within the geometry crate's collinearity tolerance).
fn strictly_inside(polygon: &Polygon, p: DVec2) -> bool {
    polygon.contains_point(p) && !polygon.edges().any(|e| e.contains_point(p))
}

/// Whether the segment has a point in the polygon's interior (touching the
/// boundary, or running along it, does not count).
///
/// The segment is split at every parameter where it meets the boundary
/// (crossings, touching points, both ends of an overlap along an edge);
/// between two consecutive splits it does not meet the boundary, so it lies
/// wholly inside or wholly outside, and its midpoint decides. The boundary
/// intersections use the geometry crate's tolerant segment intersection.
pub(crate) fn penetrates(s: &Segment, polygon: &Polygon) -> bool {
    if !s.is_finite() {
        return false;
    }
    if s.a == s.b {
        return strictly_inside(polygon, s.a);
    }
    let mut splits = vec![0.0, 1.0];
    for e in polygon.edges() {
        match s.intersect(&e) {
            SegmentIntersection::None => {}
            SegmentIntersection::Point { t, .. } => splits.push(t),
            SegmentIntersection::Overlap { t0, t1 } => {
                splits.push(t0);
                splits.push(t1);
            }
        }
    }
    splits.sort_by(f64::total_cmp);
    splits
        .windows(2)
        .filter(|w| w[1] > w[0])
        .any(|w| strictly_inside(polygon, s.point_at(0.5 * (w[0] + w[1]))))
}

/// Squared Euclidean gap between two boxes (0 when they overlap or touch): a
/// lower bound on the squared distance between anything inside them.
#[inline]
pub(crate) fn aabb_gap2(a: &Aabb, b: &Aabb) -> f64 {
    let dx = (a.mins.x - b.maxs.x).max(b.mins.x - a.maxs.x).max(0.0);
    let dy = (a.mins.y - b.maxs.y).max(b.mins.y - a.maxs.y).max(0.0);
    dx * dx + dy * dy
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    fn square() -> Polygon {
        match Polygon::new(vec![v(0.0, 0.0), v(2.0, 0.0), v(2.0, 2.0), v(0.0, 2.0)]) {
            Ok(p) => p,
            Err(e) => panic!("{e}"),
        }
    }

    #[test]
    fn segment_distances() {
        // Crossing.
        assert_eq!(
            segment_distance(v(0.0, 0.0), v(2.0, 2.0), v(0.0, 2.0), v(2.0, 0.0)),
            0.0
        );
        // T-touching.
        assert_eq!(
            segment_distance(v(0.0, 0.0), v(2.0, 0.0), v(1.0, 0.0), v(1.0, 3.0)),
            0.0
        );
        // Parallel.
        assert_eq!(
            segment_distance(v(0.0, 0.0), v(2.0, 0.0), v(0.0, 3.0), v(2.0, 3.0)),
            3.0
        );
        // Collinear, apart.
        assert_eq!(
            segment_distance(v(0.0, 0.0), v(2.0, 0.0), v(5.0, 0.0), v(7.0, 0.0)),
            3.0
        );
        // Collinear, overlapping.
        assert_eq!(
            segment_distance(v(0.0, 0.0), v(2.0, 0.0), v(1.0, 0.0), v(7.0, 0.0)),
            0.0
        );
        // A point.
        assert_eq!(
            segment_distance(v(1.0, 4.0), v(1.0, 4.0), v(0.0, 0.0), v(2.0, 0.0)),
            4.0
        );
    }

    #[test]
    fn penetration() {
        let sq = square();
        let s = |ax, ay, bx, by| Segment::new(v(ax, ay), v(bx, by));
        // Along an edge, touching a corner, outside: no.
        assert!(!penetrates(&s(0.0, 0.0, 2.0, 0.0), &sq));
        assert!(!penetrates(&s(-1.0, 0.0, 3.0, 0.0), &sq));
        assert!(!penetrates(&s(2.0, 2.0, 3.0, 3.0), &sq));
        assert!(!penetrates(&s(3.0, 0.0, 3.0, 2.0), &sq));
        assert!(!penetrates(&s(2.0, 2.0, 2.0, 2.0), &sq));
        // Through the corner diagonally, inside, crossing: yes.
        assert!(penetrates(&s(-1.0, -1.0, 3.0, 3.0), &sq));
        assert!(penetrates(&s(0.5, 0.5, 1.5, 1.5), &sq));
        assert!(penetrates(&s(1.0, 1.0, 1.0, 1.0), &sq));
        assert!(penetrates(&s(1.0, -1.0, 1.0, 0.5), &sq));
        // From a corner inwards.
        assert!(penetrates(&s(0.0, 0.0, 0.1, 0.1), &sq));
    }
}
