//! Simple polygons (convex or concave, either winding), validated on
//! construction, with point containment and distance queries against points
//! and segments (e.g. workspace obstacles against robot links).
//!
//! A polygon is given by its vertices in order, **not closed**: the last
//! vertex is joined back to the first implicitly. Edge `i` joins vertex `i`
//! to vertex `i + 1` (and the last edge joins the last vertex to vertex 0).
//! The polygon is a closed region: its boundary counts as inside.
//!
//! Collinearity and touching use the tolerance of the [`segment`](crate::segment)
//! module.

use glam::DVec2;
use parry2d_f64::bounding_volume::Aabb;
use serde::{Deserialize, Serialize};

use crate::segment::{Segment, SegmentIntersection, orientation};

/// Why a list of vertices is not a valid [`Polygon`].
#[non_exhaustive]
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum PolygonError {
    /// Fewer than three vertices were given.
    #[error("a polygon needs at least 3 vertices, got {count}")]
    TooFewVertices {
        /// The number of vertices given.
        count: usize,
    },
    /// A vertex has a NaN or infinite coordinate.
    #[error("vertex {index} has a non-finite coordinate")]
    NonFinite {
        /// Index of the first offending vertex.
        index: usize,
    },
    /// Two vertices are equal. This includes an explicitly closed list
    /// (last vertex equal to the first), which is not accepted: the closing
    /// edge is implicit.
    #[error(
        "vertex {index} repeats vertex {first} (vertices must be distinct; do not repeat the first vertex at the end)"
    )]
    RepeatedVertex {
        /// Index of the later of the two equal vertices.
        index: usize,
        /// Index of the earlier vertex it repeats.
        first: usize,
    },
    /// Two edges cross or touch other than at the vertex that adjacent edges
    /// share (adjacent edges that fold back onto each other count too).
    #[error("edges {edge_a} and {edge_b} cross")]
    SelfIntersecting {
        /// The lower-numbered edge (edge `i` joins vertex `i` and `i + 1`).
        edge_a: usize,
        /// The higher-numbered edge.
        edge_b: usize,
    },
    /// All vertices lie on one line (within the collinearity tolerance).
    #[error("all vertices are collinear, so the polygon has zero area")]
    ZeroArea,
}

/// A simple polygon: at least three distinct finite vertices, not all
/// collinear, whose edges meet only where consecutive edges share a vertex.
///
/// Either winding is accepted and kept as given; see
/// [`is_ccw`](Self::is_ccw). Construct with [`Polygon::new`]. Serialises as
/// its list of vertices, and is validated again when deserialised.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Vec<DVec2>", into = "Vec<DVec2>")]
pub struct Polygon {
    vertices: Vec<DVec2>,
    /// Cached shoelace area, positive for counter-clockwise.
    signed_area: f64,
}

impl Polygon {
    /// Validates `vertices` (in order, not closed) as a simple polygon.
    ///
    /// The checks run in this order and the first failure is reported.
    ///
    /// # Errors
    ///
    /// * [`PolygonError::TooFewVertices`] for fewer than 3 vertices;
    /// * [`PolygonError::NonFinite`] for a NaN or infinite coordinate;
    /// * [`PolygonError::RepeatedVertex`] when two vertices are exactly
    ///   equal, including a closed list whose last vertex equals the first;
    /// * [`PolygonError::ZeroArea`] when all vertices are collinear;
    /// * [`PolygonError::SelfIntersecting`] when two non-adjacent edges
    ///   intersect or touch, or two adjacent edges overlap along a stretch
    ///   (the polygon folds back on itself). This check is `O(n^2)`.
    pub fn new(vertices: Vec<DVec2>) -> Result<Self, PolygonError> {
        let n = vertices.len();
        if n < 3 {
            return Err(PolygonError::TooFewVertices { count: n });
        }
        if let Some(index) = vertices.iter().position(|v| !v.is_finite()) {
            return Err(PolygonError::NonFinite { index });
        }
        for (index, v) in vertices.iter().enumerate() {
            if let Some(first) = vertices[..index].iter().position(|w| w == v) {
                return Err(PolygonError::RepeatedVertex { index, first });
            }
        }
        if all_collinear(&vertices) {
            return Err(PolygonError::ZeroArea);
        }
        if let Some((edge_a, edge_b)) = find_self_intersection(&vertices) {
            return Err(PolygonError::SelfIntersecting { edge_a, edge_b });
        }
        let signed_area = shoelace(&vertices);
        Ok(Self {
            vertices,
            signed_area,
        })
    }

    /// The vertices, in the order given (not closed).
    #[must_use]
    pub fn vertices(&self) -> &[DVec2] {
        &self.vertices
    }

    /// Consumes the polygon, returning its vertices.
    #[must_use]
    pub fn into_vertices(self) -> Vec<DVec2> {
        self.vertices
    }

    /// The number of vertices (equal to the number of edges), at least 3.
    #[must_use]
    pub fn len(&self) -> usize {
        self.vertices.len()
    }

    /// Always `false`: a valid polygon has at least three vertices.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.vertices.is_empty()
    }

    /// Edge `i`, from vertex `i` to vertex `(i + 1) % len`, or `None` when
    /// `i >= len`.
    #[must_use]
    pub fn edge(&self, i: usize) -> Option<Segment> {
        let n = self.vertices.len();
        if i >= n {
            return None;
        }
        Some(Segment::new(self.vertices[i], self.vertices[(i + 1) % n]))
    }

    /// The edges in order, edge `i` joining vertex `i` to vertex `i + 1`,
    /// the last one closing the loop.
    pub fn edges(&self) -> impl ExactSizeIterator<Item = Segment> + '_ {
        edges_of(&self.vertices)
    }

    /// The shoelace area: positive when the vertices run counter-clockwise,
    /// negative when clockwise (square length units).
    #[must_use]
    pub fn signed_area(&self) -> f64 {
        self.signed_area
    }

    /// The enclosed area, `|signed_area|` (square length units).
    #[must_use]
    pub fn area(&self) -> f64 {
        self.signed_area.abs()
    }

    /// Whether the vertices run counter-clockwise (positive signed area).
    #[must_use]
    pub fn is_ccw(&self) -> bool {
        self.signed_area > 0.0
    }

    /// The axis-aligned bounding box of the vertices, as a parry [`Aabb`].
    #[must_use]
    pub fn aabb(&self) -> Aabb {
        let first = self.vertices.first().copied().unwrap_or(DVec2::ZERO);
        let (mins, maxs) = self
            .vertices
            .iter()
            .fold((first, first), |(lo, hi), &v| (lo.min(v), hi.max(v)));
        Aabb::new(mins, maxs)
    }

    /// Whether `p` is inside the polygon or on its boundary.
    ///
    /// Points on an edge within the collinearity tolerance (see
    /// [`Segment::contains_point`]) count as inside; elsewhere the winding
    /// number decides, with exact orientation signs. NaN gives `false`.
    #[must_use]
    pub fn contains_point(&self, p: DVec2) -> bool {
        if !p.is_finite() {
            return false;
        }
        if self.edges().any(|e| e.contains_point(p)) {
            return true;
        }
        self.winding_number(p) != 0
    }

    /// Winding number of the boundary around `p` (which must not lie on it):
    /// `+1` or `-1` inside (by winding), `0` outside.
    fn winding_number(&self, p: DVec2) -> i32 {
        let mut winding = 0;
        for e in self.edges() {
            let side = (e.b - e.a).perp_dot(p - e.a);
            if e.a.y <= p.y {
                if e.b.y > p.y && side > 0.0 {
                    winding += 1;
                }
            } else if e.b.y <= p.y && side < 0.0 {
                winding -= 1;
            }
        }
        winding
    }

    /// Distance from `p` to the polygon: `0` inside or on the boundary,
    /// otherwise the distance to the nearest edge. NaN gives NaN.
    #[must_use]
    pub fn distance_to_point(&self, p: DVec2) -> f64 {
        if !p.is_finite() {
            return f64::NAN;
        }
        if self.contains_point(p) {
            return 0.0;
        }
        self.edges()
            .map(|e| e.distance_to_point(p))
            .fold(f64::INFINITY, f64::min)
    }

    /// Whether the segment meets the polygon (the closed region): it touches
    /// or crosses the boundary, or lies wholly inside.
    #[must_use]
    pub fn intersects_segment(&self, s: &Segment) -> bool {
        if !s.is_finite() {
            return false;
        }
        // A segment that misses the boundary is wholly inside or wholly
        // outside, so one endpoint decides.
        self.edges().any(|e| e.intersects(s)) || self.winding_number(s.a) != 0
    }

    /// Distance from the segment to the polygon: `0` when the segment
    /// touches or crosses the boundary or lies wholly inside, otherwise the
    /// smallest segment-to-edge distance. NaN coordinates give NaN.
    #[must_use]
    pub fn distance_to_segment(&self, s: &Segment) -> f64 {
        if !s.is_finite() {
            return f64::NAN;
        }
        if self.intersects_segment(s) {
            return 0.0;
        }
        self.edges()
            .map(|e| e.distance_to_segment(s))
            .fold(f64::INFINITY, f64::min)
    }
}

impl TryFrom<Vec<DVec2>> for Polygon {
    type Error = PolygonError;

    fn try_from(vertices: Vec<DVec2>) -> Result<Self, Self::Error> {
        Self::new(vertices)
    }
}

impl From<Polygon> for Vec<DVec2> {
    fn from(p: Polygon) -> Self {
        p.vertices
    }
}

fn edges_of(vertices: &[DVec2]) -> impl ExactSizeIterator<Item = Segment> + '_ {
    let n = vertices.len();
    (0..n).map(move |i| Segment::new(vertices[i], vertices[(i + 1) % n]))
}

/// Twice-halved shoelace sum relative to the first vertex (better conditioned
/// than about the origin when the polygon is far from it).
fn shoelace(vertices: &[DVec2]) -> f64 {
    let Some(&origin) = vertices.first() else {
        return 0.0;
    };
    let twice: f64 = vertices
        .windows(2)
        .map(|w| (w[0] - origin).perp_dot(w[1] - origin))
        .sum();
    0.5 * twice
}

/// Whether all vertices are collinear with the first and the vertex farthest
/// from it, by the tolerant orientation test.
fn all_collinear(vertices: &[DVec2]) -> bool {
    let Some(&origin) = vertices.first() else {
        return true;
    };
    let far = vertices.iter().copied().fold(origin, |best, v| {
        if v.distance_squared(origin) > best.distance_squared(origin) {
            v
        } else {
            best
        }
    });
    vertices.iter().all(|&v| orientation(origin, far, v) == 0)
}

/// The first pair of edges `(i, j)`, `i < j`, that intersect improperly:
/// non-adjacent edges that meet at all, or adjacent edges that overlap along
/// a stretch.
fn find_self_intersection(vertices: &[DVec2]) -> Option<(usize, usize)> {
    let n = vertices.len();
    let edges: Vec<Segment> = edges_of(vertices).collect();
    for i in 0..n {
        for j in (i + 1)..n {
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            let bad = match edges[i].intersect(&edges[j]) {
                SegmentIntersection::None => false,
                SegmentIntersection::Overlap { .. } => true,
                SegmentIntersection::Point { .. } => !adjacent,
            };
            if bad {
                return Some((i, j));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::TAU;
    use proptest::prelude::*;

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    fn poly(points: &[(f64, f64)]) -> Result<Polygon, PolygonError> {
        Polygon::new(points.iter().map(|&(x, y)| v(x, y)).collect())
    }

    /// A U shape, counter-clockwise: the notch is the open square
    /// (1, 3) x (1, 3).
    fn u_shape() -> Polygon {
        match poly(&[
            (0.0, 0.0),
            (4.0, 0.0),
            (4.0, 3.0),
            (3.0, 3.0),
            (3.0, 1.0),
            (1.0, 1.0),
            (1.0, 3.0),
            (0.0, 3.0),
        ]) {
            Ok(p) => p,
            Err(e) => panic!("U shape rejected: {e}"),
        }
    }

    #[test]
    fn too_few_vertices() {
        assert_eq!(poly(&[]), Err(PolygonError::TooFewVertices { count: 0 }));
        assert_eq!(
            poly(&[(0.0, 0.0), (1.0, 0.0)]),
            Err(PolygonError::TooFewVertices { count: 2 })
        );
    }

    #[test]
    fn non_finite() {
        assert_eq!(
            poly(&[(0.0, 0.0), (1.0, f64::NAN), (0.0, 1.0)]),
            Err(PolygonError::NonFinite { index: 1 })
        );
        assert_eq!(
            poly(&[(0.0, 0.0), (1.0, 0.0), (f64::INFINITY, 1.0)]),
            Err(PolygonError::NonFinite { index: 2 })
        );
        assert_eq!(
            poly(&[(f64::NEG_INFINITY, 0.0), (1.0, 0.0), (1.0, 1.0)]),
            Err(PolygonError::NonFinite { index: 0 })
        );
    }

    #[test]
    fn repeated_and_closed() {
        assert_eq!(
            poly(&[(0.0, 0.0), (1.0, 0.0), (1.0, 0.0), (0.0, 1.0)]),
            Err(PolygonError::RepeatedVertex { index: 2, first: 1 })
        );
        let closed = poly(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 0.0)]);
        assert_eq!(
            closed,
            Err(PolygonError::RepeatedVertex { index: 3, first: 0 })
        );
        let message = closed.err().map(|e| e.to_string()).unwrap_or_default();
        assert!(message.contains("vertex 3 repeats vertex 0"), "{message}");
    }

    #[test]
    fn bowtie_names_edges() {
        let err = poly(&[(0.0, 0.0), (2.0, 2.0), (2.0, 0.0), (0.0, 2.0)]);
        assert_eq!(
            err,
            Err(PolygonError::SelfIntersecting {
                edge_a: 0,
                edge_b: 2
            })
        );
        assert_eq!(
            err.err().map(|e| e.to_string()).unwrap_or_default(),
            "edges 0 and 2 cross"
        );
        // Crossing further along: edges 1 and 3 of a five-vertex loop.
        let err = poly(&[(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 2.0), (5.0, 3.0)]);
        assert_eq!(
            err.err().map(|e| e.to_string()).unwrap_or_default(),
            "edges 1 and 3 cross"
        );
    }

    #[test]
    fn touching_and_folding_rejected() {
        // Vertex 4 touches edge 1 from inside (a pinched polygon).
        let err = poly(&[
            (0.0, 0.0),
            (4.0, 0.0),
            (4.0, 4.0),
            (2.0, 4.0),
            (4.0, 2.0),
            (0.0, 4.0),
        ]);
        assert!(
            matches!(err, Err(PolygonError::SelfIntersecting { .. })),
            "{err:?}"
        );
        // Edges 1 and 2 fold back along each other.
        let err = poly(&[(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (4.0, 2.0), (0.0, 3.0)]);
        assert_eq!(
            err,
            Err(PolygonError::SelfIntersecting {
                edge_a: 1,
                edge_b: 2
            })
        );
        // The closing edge folds back onto edge 0.
        let err = poly(&[(0.0, 0.0), (4.0, 0.0), (2.0, 2.0), (2.0, 0.0)]);
        assert!(
            matches!(err, Err(PolygonError::SelfIntersecting { .. })),
            "{err:?}"
        );
    }

    #[test]
    fn collinear_rejected() {
        assert_eq!(
            poly(&[(0.0, 0.0), (1.0, 1.0), (2.0, 2.0)]),
            Err(PolygonError::ZeroArea)
        );
        assert_eq!(
            poly(&[(0.0, 0.0), (3.0, 0.0), (1.0, 0.0), (2.0, 0.0)]),
            Err(PolygonError::ZeroArea)
        );
        assert_eq!(
            poly(&[(0.1, 0.3), (0.2, 0.6), (0.7, 2.1)]),
            Err(PolygonError::ZeroArea)
        );
    }

    #[test]
    fn redundant_collinear_vertex_accepted() {
        let p = poly(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (2.0, 2.0)]);
        assert!(p.is_ok(), "{p:?}");
    }

    #[test]
    fn u_shape_accepted_and_measured() {
        let u = u_shape();
        assert_eq!(u.len(), 8);
        assert!(!u.is_empty());
        assert_eq!(u.area(), 8.0);
        assert!(u.is_ccw());
        assert_eq!(u.edges().len(), 8);
        assert_eq!(u.edge(7), Some(Segment::new(v(0.0, 3.0), v(0.0, 0.0))));
        assert_eq!(u.edge(8), None);
        let b = u.aabb();
        assert_eq!((b.mins, b.maxs), (v(0.0, 0.0), v(4.0, 3.0)));
    }

    #[test]
    fn both_windings_accepted() {
        let ccw = u_shape();
        let mut reversed = ccw.vertices().to_vec();
        reversed.reverse();
        let cw = match Polygon::new(reversed) {
            Ok(p) => p,
            Err(e) => panic!("clockwise rejected: {e}"),
        };
        assert!(!cw.is_ccw());
        assert_eq!(cw.signed_area(), -ccw.signed_area());
        assert_eq!(cw.area(), ccw.area());
        for p in [v(0.5, 2.0), v(2.0, 2.0), v(3.0, 2.0), v(2.0, 0.5)] {
            assert_eq!(cw.contains_point(p), ccw.contains_point(p));
        }
    }

    #[test]
    fn contains_point_concave() {
        let u = u_shape();
        // Vertices, including the reflex ones.
        for &p in u.vertices() {
            assert!(u.contains_point(p), "vertex {p}");
        }
        // On edges.
        for p in [
            v(2.0, 0.0),
            v(4.0, 1.5),
            v(2.0, 1.0),
            v(1.0, 2.0),
            v(0.5, 3.0),
        ] {
            assert!(u.contains_point(p), "edge point {p}");
        }
        // Inside: both arms and the base.
        for p in [v(0.5, 2.5), v(3.5, 2.5), v(2.0, 0.5)] {
            assert!(u.contains_point(p), "inside {p}");
        }
        // Outside: in the notch, beyond, and level with vertices (ray cases).
        for p in [
            v(2.0, 2.0),
            v(2.0, 3.0),
            v(-1.0, 1.0),
            v(-1.0, 3.0),
            v(5.0, 0.0),
            v(2.0, -0.1),
            v(2.0, 1.0 + 1e-9),
        ] {
            assert!(!u.contains_point(p), "outside {p}");
        }
        assert!(!u.contains_point(v(f64::NAN, 1.0)));
    }

    #[test]
    fn point_distance() {
        let u = u_shape();
        assert_eq!(u.distance_to_point(v(0.5, 0.5)), 0.0);
        assert_eq!(u.distance_to_point(v(2.0, 2.0)), 1.0);
        assert_eq!(u.distance_to_point(v(7.0, 7.0)), 5.0);
        assert!(u.distance_to_point(v(f64::NAN, 0.0)).is_nan());
    }

    #[test]
    fn segment_distance() {
        let u = u_shape();
        let s = |ax, ay, bx, by| Segment::new(v(ax, ay), v(bx, by));
        // Wholly inside the base.
        assert_eq!(u.distance_to_segment(&s(0.5, 0.5, 3.5, 0.5)), 0.0);
        assert!(u.intersects_segment(&s(0.5, 0.5, 3.5, 0.5)));
        // Crossing the boundary.
        assert_eq!(u.distance_to_segment(&s(-1.0, 2.0, 0.5, 2.0)), 0.0);
        // Spanning the notch from arm to arm.
        assert_eq!(u.distance_to_segment(&s(0.5, 2.5, 3.5, 2.5)), 0.0);
        // In the notch, not touching.
        assert!(!u.intersects_segment(&s(1.5, 2.0, 2.5, 2.0)));
        assert_eq!(u.distance_to_segment(&s(1.5, 2.0, 2.5, 2.0)), 0.5);
        assert_eq!(u.distance_to_segment(&s(2.0, 1.5, 2.0, 4.0)), 0.5);
        // Outside.
        assert_eq!(u.distance_to_segment(&s(6.0, -1.0, 6.0, 5.0)), 2.0);
        assert_eq!(u.distance_to_segment(&s(7.0, 7.0, 8.0, 8.0)), 5.0);
        // Touching a vertex exactly, from outside.
        assert_eq!(u.distance_to_segment(&s(4.0, 3.0, 6.0, 5.0)), 0.0);
        assert_eq!(u.distance_to_segment(&s(5.0, 4.0, 3.0, 2.0)), 0.0);
        // Touching the reflex vertex from within the notch.
        assert_eq!(u.distance_to_segment(&s(2.0, 2.0, 3.0, 1.0)), 0.0);
        // A zero-length segment is a point.
        assert_eq!(u.distance_to_segment(&s(2.0, 2.0, 2.0, 2.0)), 1.0);
        assert_eq!(u.distance_to_segment(&s(0.5, 0.5, 0.5, 0.5)), 0.0);
        // NaN.
        assert!(u.distance_to_segment(&s(f64::NAN, 0.0, 1.0, 1.0)).is_nan());
        assert!(!u.intersects_segment(&s(f64::NAN, 0.0, 1.0, 1.0)));
    }

    #[test]
    fn serde_round_trip_validates() {
        let u = u_shape();
        let text = serde_json::to_string(&u).unwrap_or_default();
        assert!(text.starts_with("[[0.0,0.0],[4.0,0.0]"), "{text}");
        let back: Result<Polygon, _> = serde_json::from_str(&text);
        assert_eq!(back.ok(), Some(u));
        let bad: Result<Polygon, _> = serde_json::from_str("[[0,0],[1,1],[0,0]]");
        let message = bad.err().map(|e| e.to_string()).unwrap_or_default();
        assert!(message.contains("vertex 2 repeats vertex 0"), "{message}");
        let vertices: Vec<DVec2> = u_shape().into();
        assert_eq!(Polygon::try_from(vertices).ok(), Some(u_shape()));
    }

    /// Reference point-in-polygon (PNPOLY crossing test, by division).
    fn pnpoly(vertices: &[DVec2], p: DVec2) -> bool {
        let n = vertices.len();
        let mut inside = false;
        let mut j = n - 1;
        for i in 0..n {
            let (vi, vj) = (vertices[i], vertices[j]);
            if (vi.y > p.y) != (vj.y > p.y)
                && p.x < (vj.x - vi.x) * (p.y - vi.y) / (vj.y - vi.y) + vi.x
            {
                inside = !inside;
            }
            j = i;
        }
        inside
    }

    fn parry_segment_distance(a: &Segment, b: &Segment) -> f64 {
        let id = parry2d_f64::math::Pose::IDENTITY;
        parry2d_f64::query::distance(&id, &a.to_parry(), &id, &b.to_parry())
            .map_or(f64::NAN, |d| d.distance)
    }

    /// A polygon star-shaped about a random centre: the angular gaps between
    /// consecutive vertices (including the closing one) are each less than
    /// pi, so the centre is in the kernel and the winding is
    /// counter-clockwise. Radii in [0.3, 3] make it concave in general; equal
    /// radii make it convex.
    fn star_polygon() -> impl Strategy<Value = Polygon> {
        (
            proptest::collection::vec((0.55f64..1.0, 0.3f64..3.0), 3..12),
            any::<bool>(),
            (-5.0f64..5.0, -5.0f64..5.0),
            0.0f64..TAU,
        )
            .prop_filter_map("degenerate polygon", |(steps, convex, (cx, cy), start)| {
                let total: f64 = steps.iter().map(|s| s.0).sum();
                let mut angle = start;
                let points = steps
                    .iter()
                    .map(|&(step, radius)| {
                        let r = if convex { 2.0 } else { radius };
                        let p = v(cx, cy) + r * v(angle.cos(), angle.sin());
                        angle += step / total * TAU;
                        p
                    })
                    .collect();
                Polygon::new(points).ok()
            })
    }

    fn segment() -> impl Strategy<Value = Segment> {
        (-8.0f64..8.0, -8.0f64..8.0, -8.0f64..8.0, -8.0f64..8.0)
            .prop_map(|(ax, ay, bx, by)| Segment::new(v(ax, ay), v(bx, by)))
    }

    proptest! {
        #[test]
        fn star_polygons_are_valid(poly in star_polygon()) {
            prop_assert!(poly.area() > 0.0);
            prop_assert!(poly.is_ccw());
        }

        #[test]
        fn contains_matches_pnpoly(poly in star_polygon(), x in -8.0f64..8.0, y in -8.0f64..8.0) {
            let p = v(x, y);
            // Skip points too close to the boundary for the references to agree.
            let boundary = poly.edges().map(|e| e.distance_to_point(p)).fold(f64::INFINITY, f64::min);
            prop_assume!(boundary > 1e-9);
            prop_assert_eq!(poly.contains_point(p), pnpoly(poly.vertices(), p));
        }

        #[test]
        fn segment_distance_matches_brute_force(poly in star_polygon(), s in segment()) {
            let d = poly.distance_to_segment(&s);
            let edge_min = poly
                .edges()
                .map(|e| parry_segment_distance(&e, &s))
                .fold(f64::INFINITY, f64::min);
            let inside = pnpoly(poly.vertices(), s.a) || pnpoly(poly.vertices(), s.b);
            let expected = if inside { 0.0 } else { edge_min };
            prop_assert!((d - expected).abs() <= 1e-9, "{} vs {}", d, expected);
            prop_assert_eq!(poly.intersects_segment(&s), d == 0.0);
        }

        #[test]
        fn touching_a_vertex_gives_zero(poly in star_polygon(), k in 0usize..12, dx in -5.0f64..5.0, dy in -5.0f64..5.0) {
            let vertex = poly.vertices()[k % poly.len()];
            let s = Segment::new(vertex, vertex + v(dx, dy));
            prop_assert_eq!(poly.distance_to_segment(&s), 0.0);
            prop_assert_eq!(poly.distance_to_segment(&s.reversed()), 0.0);
        }

        #[test]
        fn rotation_of_vertex_order_keeps_validity(poly in star_polygon(), k in 0usize..12) {
            let mut vs = poly.vertices().to_vec();
            let n = vs.len();
            vs.rotate_left(k % n);
            let rotated = Polygon::new(vs);
            prop_assert!(rotated.is_ok());
            if let Ok(r) = rotated {
                prop_assert!((r.signed_area() - poly.signed_area()).abs() <= 1e-9);
            }
        }
    }
}
