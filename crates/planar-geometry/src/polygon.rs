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
/// [`is_ccw`](Self::is_ccw). Construct with [`Polygon::new`]. With the
/// `serde` feature it serialises as its list of vertices (`[[x, y], ..]`)
/// and deserialises through [`Polygon::new`], so invalid vertices are a
/// deserialisation error.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "Vec<DVec2>", into = "Vec<DVec2>")
)]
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
    ///   (the polygon folds back on itself).
    ///
    /// Validation takes about `O(n log n)` time for the polygons met in
    /// practice (100,000 vertices in some tens of milliseconds): repeated
    /// vertices are found by hashing, and the only edge pairs tested for
    /// intersection are those whose bounding boxes (widened by far more
    /// than the collinearity tolerance) overlap, found with a hierarchy of
    /// oriented boxes around runs of consecutive edges. The exact pairwise
    /// test then decides as it would if every pair were tested, and the
    /// pair reported is the first in the order `(i, j)`, `i < j`, as such
    /// a test reports it.
    pub fn new(vertices: Vec<DVec2>) -> Result<Self, PolygonError> {
        let n = vertices.len();
        if n < 3 {
            return Err(PolygonError::TooFewVertices { count: n });
        }
        if let Some(index) = vertices.iter().position(|v| !v.is_finite()) {
            return Err(PolygonError::NonFinite { index });
        }
        if let Some((index, first)) = find_repeated_vertex(&vertices) {
            return Err(PolygonError::RepeatedVertex { index, first });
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

    /// The length of the part of the segment inside the polygon (the open
    /// region: stretches along the boundary do not count). 0 for a segment
    /// outside or only touching it; NaN coordinates give NaN. A continuous
    /// measure of how deep a link reaches into an obstacle, where the
    /// distance is 0 throughout.
    #[must_use]
    pub fn length_inside(&self, s: &Segment) -> f64 {
        if !s.is_finite() {
            return f64::NAN;
        }
        let mut cuts = vec![0.0, 1.0];
        for e in self.edges() {
            match s.intersect(&e) {
                SegmentIntersection::Point { t, .. } => cuts.push(t),
                SegmentIntersection::Overlap { t0, t1 } => cuts.extend([t0, t1]),
                SegmentIntersection::None => {}
            }
        }
        cuts.sort_by(f64::total_cmp);
        let length = s.length();
        cuts.windows(2)
            .filter(|w| w[1] > w[0])
            .filter(|w| {
                let mid = s.point_at(0.5 * (w[0] + w[1]));
                self.contains_point(mid) && self.edges().all(|e| !e.contains_point(mid))
            })
            .map(|w| (w[1] - w[0]) * length)
            .sum()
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

/// The first vertex (by index) equal to an earlier one, with the earliest
/// vertex it repeats: `(index, first)`. Equality is that of `DVec2` (so
/// `-0.0` equals `0.0`); the vertices are finite.
fn find_repeated_vertex(vertices: &[DVec2]) -> Option<(usize, usize)> {
    use std::collections::HashMap;
    // -0.0 and 0.0 compare equal: give them one key.
    let key = |v: DVec2| {
        let bits = |x: f64| if x == 0.0 { 0u64 } else { x.to_bits() };
        (bits(v.x), bits(v.y))
    };
    let mut seen: HashMap<(u64, u64), usize> = HashMap::with_capacity(vertices.len());
    for (index, &v) in vertices.iter().enumerate() {
        if let Some(&first) = seen.get(&key(v)) {
            return Some((index, first));
        }
        seen.insert(key(v), index);
    }
    None
}

/// Whether edges `i < j` of an `n`-gon meet improperly: non-adjacent edges
/// that meet at all, or adjacent edges that overlap along a stretch.
fn improper(edges: &[Segment], i: usize, j: usize) -> bool {
    let n = edges.len();
    let adjacent = j == i + 1 || (i == 0 && j == n - 1);
    match edges[i].intersect(&edges[j]) {
        SegmentIntersection::None => false,
        SegmentIntersection::Overlap { .. } => true,
        SegmentIntersection::Point { .. } => !adjacent,
    }
}

/// The first pair of edges `(i, j)`, `i < j`, that intersect improperly
/// (see [`improper`]), in lexicographic order.
///
/// Broad phase: a pair of edges more than twice [`broad_phase_margin`]
/// apart is far beyond the tolerance of [`Segment::intersect`], which
/// therefore finds no intersection there. Edges are grouped into a binary
/// hierarchy of runs of consecutive edges ([`StripTree`]), each bounded by
/// an oriented box widened by the margin, so only the pairs whose boxes
/// overlap need the exact test; testing them in order gives the same answer
/// as testing every pair. Oriented boxes around runs of consecutive edges
/// stay thin where the boundary is dense (the spikes of a star, the teeth
/// of a comb at any angle), where axis-aligned boxes would overlap by the
/// thousand.
fn find_self_intersection(vertices: &[DVec2]) -> Option<(usize, usize)> {
    let edges: Vec<Segment> = edges_of(vertices).collect();
    let margin = broad_phase_margin(vertices);
    if !margin.is_finite() {
        // Coordinates near the f64 range: differences overflow, and so
        // would the boxes. Test every pair as the tolerance does.
        return (0..edges.len()).find_map(|i| {
            ((i + 1)..edges.len())
                .find(|&j| improper(&edges, i, j))
                .map(|j| (i, j))
        });
    }
    let tree = StripTree::new(vertices, margin);
    let mut candidates = Vec::new();
    for (i, e) in edges.iter().enumerate() {
        candidates.clear();
        let query = OrientedBox::of_segment(e, margin);
        tree.overlapping(&query, i + 1, &mut candidates);
        candidates.sort_unstable();
        if let Some(&j) = candidates.iter().find(|&&j| improper(&edges, i, j)) {
            return Some((i, j));
        }
    }
    None
}

/// How far each bounding box is widened for the broad phase: a thousand
/// times the largest distance at which [`Segment::intersect`]'s tolerance
/// lets two segments meet (`COLLINEAR_EPS` times a length within the
/// polygon plus a few ulps of its coordinates; a few such terms add up in
/// the collinear case), and far more than the rounding of the boxes.
fn broad_phase_margin(vertices: &[DVec2]) -> f64 {
    let Some(&first) = vertices.first() else {
        return 0.0;
    };
    let (lo, hi) = vertices
        .iter()
        .fold((first, first), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    let diameter = (hi - lo).length();
    let magnitude = lo.abs().max(hi.abs()).max_element();
    1e-9 * diameter + 1e-12 * magnitude
}

/// A closed rectangle at any orientation: `centre`, the unit axis `u` (and
/// `v = u.perp()`), and the half extents along `u` and `v`.
#[derive(Clone, Copy, Debug)]
struct OrientedBox {
    centre: DVec2,
    u: DVec2,
    half: DVec2,
}

impl OrientedBox {
    /// The box along `axis` (any non-zero vector; the x axis otherwise)
    /// around `points`, widened by `margin` on every side.
    fn around(points: impl Iterator<Item = DVec2> + Clone, axis: DVec2, margin: f64) -> Self {
        let u = axis.try_normalize().unwrap_or(DVec2::X);
        let v = u.perp();
        let origin = points.clone().next().unwrap_or(DVec2::ZERO);
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        for p in points {
            let d = p - origin;
            let local = DVec2::new(d.dot(u), d.dot(v));
            lo = lo.min(local);
            hi = hi.max(local);
        }
        let mid = 0.5 * (lo + hi);
        OrientedBox {
            centre: origin + mid.x * u + mid.y * v,
            u,
            half: 0.5 * (hi - lo) + DVec2::splat(margin),
        }
    }

    /// The box around one segment, widened by `margin`.
    fn of_segment(s: &Segment, margin: f64) -> Self {
        Self::around([s.a, s.b].into_iter(), s.b - s.a, margin)
    }

    /// Half the width of the box's shadow on the unit vector `axis`.
    fn radius_on(&self, axis: DVec2) -> f64 {
        self.half.x * self.u.dot(axis).abs() + self.half.y * self.u.perp().dot(axis).abs()
    }

    /// Whether the boxes overlap (no separating axis among the four).
    fn overlaps(&self, other: &OrientedBox) -> bool {
        let d = other.centre - self.centre;
        [self.u, self.u.perp(), other.u, other.u.perp()]
            .into_iter()
            .all(|axis| d.dot(axis).abs() <= self.radius_on(axis) + other.radius_on(axis))
    }
}

/// A binary hierarchy over runs of consecutive edges (after Ballard's strip
/// trees): the root holds every edge, each node's children the two halves
/// of its run, leaves at most [`StripTree::LEAF`] edges; each node is
/// bounded by the oriented box around its run's vertices along its chord.
struct StripTree {
    nodes: Vec<StripNode>,
}

#[derive(Clone, Copy, Debug)]
struct StripNode {
    bounds: OrientedBox,
    /// The run: edges `start..end`.
    start: usize,
    end: usize,
    /// Children (indices into `nodes`), for an inner node.
    children: Option<(usize, usize)>,
}

impl StripTree {
    const LEAF: usize = 4;

    fn new(vertices: &[DVec2], margin: f64) -> StripTree {
        let mut tree = StripTree {
            nodes: Vec::with_capacity(vertices.len() / 2 + 1),
        };
        if !vertices.is_empty() {
            tree.build(vertices, margin, 0, vertices.len());
        }
        tree
    }

    /// Builds the node over edges `start..end` (non-empty); returns its
    /// index.
    fn build(&mut self, vertices: &[DVec2], margin: f64, start: usize, end: usize) -> usize {
        let n = vertices.len();
        // Edges start..end run through vertices start..=end (the last one
        // wrapping to vertex 0).
        let run = (start..=end).map(|k| vertices[k % n]);
        let chord = vertices[end % n] - vertices[start];
        let bounds = OrientedBox::around(run, chord, margin);
        let at = self.nodes.len();
        self.nodes.push(StripNode {
            bounds,
            start,
            end,
            children: None,
        });
        if end - start > Self::LEAF {
            let mid = start + (end - start) / 2;
            let left = self.build(vertices, margin, start, mid);
            let right = self.build(vertices, margin, mid, end);
            self.nodes[at].children = Some((left, right));
        }
        at
    }

    /// Pushes onto `found` every edge `j >= from` in a leaf whose box
    /// overlaps `query`.
    fn overlapping(&self, query: &OrientedBox, from: usize, found: &mut Vec<usize>) {
        let mut stack = Vec::with_capacity(64);
        if !self.nodes.is_empty() {
            stack.push(0);
        }
        while let Some(at) = stack.pop() {
            let node = self.nodes[at];
            if node.end <= from || !node.bounds.overlaps(query) {
                continue;
            }
            match node.children {
                Some((left, right)) => {
                    stack.push(left);
                    stack.push(right);
                }
                None => found.extend(node.start.max(from)..node.end),
            }
        }
    }
}

/// The quadratic checks that [`find_repeated_vertex`] and
/// [`find_self_intersection`] replace, kept as references for the tests.
#[cfg(test)]
mod reference {
    use super::*;

    /// Every earlier vertex against every later one.
    pub(super) fn repeated_vertex(vertices: &[DVec2]) -> Option<(usize, usize)> {
        for (index, v) in vertices.iter().enumerate() {
            if let Some(first) = vertices[..index].iter().position(|w| w == v) {
                return Some((index, first));
            }
        }
        None
    }

    /// Every pair of edges, in order.
    pub(super) fn self_intersection(vertices: &[DVec2]) -> Option<(usize, usize)> {
        let n = vertices.len();
        let edges: Vec<Segment> = edges_of(vertices).collect();
        for i in 0..n {
            for j in (i + 1)..n {
                if improper(&edges, i, j) {
                    return Some((i, j));
                }
            }
        }
        None
    }

    /// `Polygon::new` as it was, with the quadratic checks.
    pub(super) fn validate(vertices: &[DVec2]) -> Result<(), PolygonError> {
        let n = vertices.len();
        if n < 3 {
            return Err(PolygonError::TooFewVertices { count: n });
        }
        if let Some(index) = vertices.iter().position(|v| !v.is_finite()) {
            return Err(PolygonError::NonFinite { index });
        }
        if let Some((index, first)) = repeated_vertex(vertices) {
            return Err(PolygonError::RepeatedVertex { index, first });
        }
        if all_collinear(vertices) {
            return Err(PolygonError::ZeroArea);
        }
        if let Some((edge_a, edge_b)) = self_intersection(vertices) {
            return Err(PolygonError::SelfIntersecting { edge_a, edge_b });
        }
        Ok(())
    }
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
    fn vertices_round_trip_validates() {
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

    /// A star of `n` vertices (n even), radii alternating 1 and 2: simple,
    /// concave at every other vertex.
    fn big_star(n: usize) -> Vec<DVec2> {
        (0..n)
            .map(|k| {
                let a = TAU * k as f64 / n as f64;
                let r = if k % 2 == 0 { 2.0 } else { 1.0 };
                r * v(a.cos(), a.sin())
            })
            .collect()
    }

    /// A comb of `teeth` teeth, each 1 wide and 100 tall with gaps of 1,
    /// on a base 1 high: 4 * teeth vertices.
    fn big_comb(teeth: usize) -> Vec<DVec2> {
        let mut points = Vec::with_capacity(4 * teeth);
        for t in 0..teeth {
            let x = 2.0 * t as f64;
            points.push(v(x, 101.0));
            points.push(v(x + 1.0, 101.0));
            points.push(v(x + 1.0, 1.0));
            points.push(v(x + 2.0, 1.0));
        }
        // Close along the bottom: the last gap's corner drops to the base.
        let last = points.len() - 1;
        points[last] = v(2.0 * teeth as f64 - 1.0, 0.0);
        points.push(v(0.0, 0.0));
        points
    }

    #[test]
    fn hundred_thousand_vertices_validate_fast() {
        let spiky: Vec<DVec2> = big_star(100_000)
            .into_iter()
            .enumerate()
            .map(|(k, p)| if k % 2 == 1 { p * 0.05 } else { p })
            .collect();
        for (what, points) in [
            ("star", big_star(100_000)),
            ("spiky star", spiky),
            ("comb", big_comb(25_000)),
        ] {
            let n = points.len();
            let start = std::time::Instant::now();
            let p = Polygon::new(points);
            let took = start.elapsed();
            assert!(p.is_ok(), "{what}: {p:?}");
            assert!(n >= 100_000, "{what}: {n}");
            assert!(
                took.as_secs_f64() < 1.0,
                "{what}: {n} vertices took {took:?}"
            );
        }
    }

    #[test]
    fn big_polygons_with_a_defect_name_the_same_pair() {
        // A spike pushed through a neighbouring edge, far into the loop.
        let mut star = big_star(2_000);
        star[1_500] = -star[1_500];
        let err = Polygon::new(star.clone());
        assert_eq!(
            err.as_ref().err(),
            reference::validate(&star).err().as_ref()
        );
        assert!(
            matches!(err, Err(PolygonError::SelfIntersecting { .. })),
            "{err:?}"
        );
        // A repeated vertex late in the list.
        let mut comb = big_comb(500);
        comb[1_900] = comb[7];
        assert_eq!(
            Polygon::new(comb),
            Err(PolygonError::RepeatedVertex {
                index: 1_900,
                first: 7
            })
        );
        // -0.0 repeats 0.0.
        assert_eq!(
            poly(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (-0.0, 0.0)]),
            Err(PolygonError::RepeatedVertex { index: 3, first: 0 })
        );
    }

    /// Small vertex lists full of degeneracies: points of a 4 x 4 grid
    /// (collinear and overlapping edges, vertices touching edges, repeated
    /// points), scaled and shifted, some nudged by about the collinearity
    /// tolerance.
    fn degenerate_vertices() -> impl Strategy<Value = Vec<DVec2>> {
        (
            proptest::collection::vec((0u8..4, 0u8..4, 0u8..4), 3..10),
            prop_oneof![Just(1.0), Just(1e-6), Just(3.7e5)],
            (-1e3f64..1e3, -1e3f64..1e3),
            prop_oneof![Just(0.0), Just(1e-13), Just(1e-11), Just(1e-9)],
        )
            .prop_map(|(points, scale, (dx, dy), nudge)| {
                points
                    .into_iter()
                    .map(|(x, y, k)| {
                        let wiggle = nudge * (f64::from(k) - 1.5);
                        v(
                            f64::from(x) * scale + dx + wiggle * scale,
                            f64::from(y) * scale + dy - wiggle * scale,
                        )
                    })
                    .collect()
            })
    }

    /// The case count of a property test: `default` (cheap, for `cargo test`),
    /// or `PROPTEST_CASES` from the environment for a deep run (`.ci/run`).
    fn cases(default: u32) -> u32 {
        std::env::var("PROPTEST_CASES")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(default)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(cases(2_000)))]

        #[test]
        fn broad_phase_check_matches_the_quadratic_one(points in degenerate_vertices()) {
            prop_assert_eq!(
                find_self_intersection(&points),
                reference::self_intersection(&points)
            );
            prop_assert_eq!(find_repeated_vertex(&points), reference::repeated_vertex(&points));
            prop_assert_eq!(
                Polygon::new(points.clone()).map(|_| ()),
                reference::validate(&points)
            );
        }

        #[test]
        fn broad_phase_check_matches_on_random_loops(
            points in proptest::collection::vec((-10.0f64..10.0, -10.0f64..10.0), 3..40)
        ) {
            let points: Vec<DVec2> = points.into_iter().map(|(x, y)| v(x, y)).collect();
            prop_assert_eq!(
                find_self_intersection(&points),
                reference::self_intersection(&points)
            );
        }

        #[test]
        fn broad_phase_check_matches_on_stars(poly in star_polygon(), k in 0usize..12, x in -6.0f64..6.0, y in -6.0f64..6.0) {
            // A valid star, then one vertex moved anywhere: often a crossing.
            let mut points = poly.vertices().to_vec();
            let n = points.len();
            points[k % n] = v(x, y);
            prop_assert_eq!(
                find_self_intersection(&points),
                reference::self_intersection(&points)
            );
            prop_assert_eq!(
                Polygon::new(points.clone()).map(|_| ()),
                reference::validate(&points)
            );
        }
    }
}
