//! The safety zone as a region: obstacle 1 expanded by k (the paper's zone
//! 2), i.e. every point within distance k of the polygon, bounded by line
//! pieces parallel to the edges and circular arcs of radius k around the
//! convex corners.
//!
//! The outline is the rounded parallel offset of the polygon computed by
//! [`cavalier_contours`], which keeps the arcs exact (as bulges) and handles
//! concave polygons, whose offset pieces overlap in the notches and may
//! close off holes (a C-shaped obstacle whose mouth is narrower than 2k
//! encloses a hole of free space). This is for drawing and for planners
//! that want the zone as a shape; the collision predicate itself never uses
//! it, but measures distances to the polygon exactly
//! ([`CollisionChecker`](crate::CollisionChecker)).
//!
//! Outline vertices carry a *bulge* `b = tan(theta / 4)` for the piece that
//! starts there, theta being the arc's signed sweep (counter-clockwise
//! positive): `b = 0` is a straight piece, `|b| <= 1` an arc of at most half
//! a circle.

use core::f64::consts::PI;

use cavalier_contours::polyline::{
    PlineCreation, PlineOffsetOptions, PlineSource, PlineSourceMut, PlineVertex, Polyline,
    seg_arc_radius_and_center,
};
use planar_geometry::{DVec2, Polygon};

/// One vertex of a zone outline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArcVertex {
    /// The vertex.
    pub point: DVec2,
    /// Bulge of the piece from this vertex to the next: 0 for a straight
    /// piece, `tan(sweep / 4)` for an arc (positive counter-clockwise).
    pub bulge: f64,
}

/// A closed outline loop of a safety zone.
#[derive(Debug, Clone, PartialEq)]
pub struct ZoneLoop {
    /// The vertices in order (the last joins back to the first): the outer
    /// loop runs counter-clockwise, holes clockwise.
    pub vertices: Vec<ArcVertex>,
    /// Whether this loop bounds a hole (free space enclosed by the zone).
    pub is_hole: bool,
}

/// An arc or straight piece of an outline, resolved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Piece {
    /// A straight piece to `to`.
    Line {
        /// End point.
        to: DVec2,
    },
    /// A circular arc to `to`.
    Arc {
        /// End point.
        to: DVec2,
        /// Centre of the circle.
        centre: DVec2,
        /// Radius.
        radius: f64,
        /// Signed sweep angle, radians (positive counter-clockwise), within
        /// [-pi, pi].
        sweep: f64,
    },
}

impl ZoneLoop {
    /// The pieces of the loop, each from the previous piece's end (the first
    /// from `vertices[0]`), the last closing the loop.
    pub fn pieces(&self) -> Vec<Piece> {
        let n = self.vertices.len();
        (0..n)
            .map(|i| {
                let v1 = self.vertices[i];
                let v2 = self.vertices[(i + 1) % n];
                if v1.bulge == 0.0 || v1.point == v2.point {
                    return Piece::Line { to: v2.point };
                }
                let (radius, centre) = seg_arc_radius_and_center(
                    PlineVertex::new(v1.point.x, v1.point.y, v1.bulge),
                    PlineVertex::new(v2.point.x, v2.point.y, 0.0),
                );
                Piece::Arc {
                    to: v2.point,
                    centre: DVec2::new(centre.x, centre.y),
                    radius,
                    sweep: 4.0 * v1.bulge.atan(),
                }
            })
            .collect()
    }

    /// The loop as a polygon, each arc replaced by chords whose vertices lie
    /// on the arc and which stray from it by at most `max_error` (length
    /// units, > 0): the polygon lies within the zone, within `max_error` of
    /// its boundary.
    pub fn polyline(&self, max_error: f64) -> Vec<DVec2> {
        let mut out = Vec::new();
        let mut at = self.vertices.first().map_or(DVec2::ZERO, |v| v.point);
        for piece in self.pieces() {
            out.push(at);
            match piece {
                Piece::Line { to } => at = to,
                Piece::Arc {
                    to,
                    centre,
                    radius,
                    sweep,
                } => {
                    let pieces = chord_count(radius, sweep, max_error);
                    let start = (at - centre).to_angle();
                    for j in 1..pieces {
                        let a = start + sweep * j as f64 / pieces as f64;
                        out.push(centre + radius * DVec2::from_angle(a));
                    }
                    at = to;
                }
            }
        }
        out
    }
}

/// Number of chords for an arc so that each chord's sagitta is at most
/// `max_error`.
fn chord_count(radius: f64, sweep: f64, max_error: f64) -> usize {
    let e = if max_error > 0.0 {
        max_error
    } else {
        1e-3 * radius
    };
    if e >= radius {
        return 1;
    }
    // Sagitta of a chord spanning angle a: r (1 - cos(a / 2)).
    let max_angle = 2.0 * (1.0 - e / radius).acos();
    let n = (sweep.abs() / max_angle).ceil();
    if n.is_finite() {
        (n as usize).clamp(1, 4096)
    } else {
        1
    }
}

/// The safety zone of one obstacle: its outline loops.
#[derive(Debug, Clone, PartialEq)]
pub struct SafetyZone {
    distance: f64,
    loops: Vec<ZoneLoop>,
}

impl SafetyZone {
    /// The zone of `polygon` expanded by `distance` (k, length units). For
    /// `k = 0` (or a negative or NaN `k`) the zone is the polygon itself.
    pub fn new(polygon: &Polygon, distance: f64) -> SafetyZone {
        let as_loop = || ZoneLoop {
            vertices: oriented_ccw(polygon)
                .into_iter()
                .map(|point| ArcVertex { point, bulge: 0.0 })
                .collect(),
            is_hole: false,
        };
        if !(distance > 0.0 && distance.is_finite()) {
            return SafetyZone {
                distance: 0.0,
                loops: vec![as_loop()],
            };
        }
        // cavalier_contours compares positions with fixed epsilons tuned for
        // coordinates of order 1 to 1000: map the polygon to a box about 100
        // across (centred on the origin), offset there, and map back. Bulges
        // are scale-invariant.
        let bbox = polygon.aabb();
        let centre = 0.5 * (bbox.mins + bbox.maxs);
        let size = (bbox.maxs - bbox.mins).length().max(distance);
        let factor = 100.0 / size;
        let mut pline: Polyline<f64> = Polyline::with_capacity(polygon.len(), true);
        for v in polygon.vertices() {
            let p = (*v - centre) * factor;
            pline.add(p.x, p.y, 0.0);
        }
        // Outward is to the right of a counter-clockwise boundary.
        let k = distance * factor;
        let offset = if polygon.is_ccw() { -k } else { k };
        let mut loops: Vec<(f64, ZoneLoop)> = pline
            .parallel_offset_opt(offset, &PlineOffsetOptions::default())
            .into_iter()
            .filter(|p: &Polyline<f64>| p.vertex_count() >= 2)
            .map(|p| {
                let area = p.area();
                let mut vertices: Vec<ArcVertex> = p
                    .iter_vertexes()
                    .map(|v| ArcVertex {
                        point: DVec2::new(v.x, v.y) / factor + centre,
                        bulge: v.bulge,
                    })
                    .collect();
                if area < 0.0 {
                    reverse(&mut vertices);
                }
                (
                    area.abs(),
                    ZoneLoop {
                        vertices,
                        is_hole: false,
                    },
                )
            })
            .collect();
        if loops.is_empty() {
            // Not expected for an outward offset; fall back to the polygon.
            return SafetyZone {
                distance,
                loops: vec![as_loop()],
            };
        }
        // The zone is connected: the largest loop is its outer boundary and
        // any other loop a hole, run clockwise.
        loops.sort_by(|a, b| b.0.total_cmp(&a.0));
        for (_, hole) in loops.iter_mut().skip(1) {
            hole.is_hole = true;
            reverse(&mut hole.vertices);
        }
        SafetyZone {
            distance,
            loops: loops.into_iter().map(|(_, l)| l).collect(),
        }
    }

    /// The outline of the zone of `polygon` expanded by `distance`, as
    /// polygons (outer loop first, counter-clockwise; holes clockwise) that
    /// **cover** the zone's interior: the outline of the zone expanded by
    /// `max_error` more, with chords within `max_error` of its arcs. Every
    /// point at a distance below `distance` from `polygon` is inside (and
    /// no point farther than `distance + max_error`).
    pub fn covering_polygons(polygon: &Polygon, distance: f64, max_error: f64) -> Vec<Vec<DVec2>> {
        let e = if max_error > 0.0 { max_error } else { 1e-3 };
        SafetyZone::new(polygon, distance.max(0.0) + e)
            .loops()
            .iter()
            .map(|l| l.polyline(e))
            .collect()
    }

    /// The expansion distance k (0 for the polygon itself).
    pub fn distance(&self) -> f64 {
        self.distance
    }

    /// The outline loops: the outer boundary first, then any holes.
    pub fn loops(&self) -> &[ZoneLoop] {
        &self.loops
    }

    /// Every loop as a polygon with its arcs replaced by chords (see
    /// [`ZoneLoop::polyline`]): within the zone, within `max_error` of its
    /// boundary.
    pub fn polylines(&self, max_error: f64) -> Vec<Vec<DVec2>> {
        self.loops.iter().map(|l| l.polyline(max_error)).collect()
    }

    /// The bounding box `(min, max)` of the zone (of its outline, arcs
    /// included).
    pub fn bounds(&self) -> (DVec2, DVec2) {
        let mut lo = DVec2::splat(f64::INFINITY);
        let mut hi = DVec2::splat(f64::NEG_INFINITY);
        for l in &self.loops {
            let mut at = l.vertices.first().map_or(DVec2::ZERO, |v| v.point);
            for piece in l.pieces() {
                lo = lo.min(at);
                hi = hi.max(at);
                if let Piece::Arc {
                    to,
                    centre,
                    radius,
                    sweep,
                } = piece
                {
                    // The arc's extreme points at multiples of pi / 2 within
                    // its sweep.
                    let start = (at - centre).to_angle();
                    for quarter in 0..4 {
                        let a = quarter as f64 * PI / 2.0;
                        if angle_within(start, sweep, a) {
                            let p = centre + radius * DVec2::from_angle(a);
                            lo = lo.min(p);
                            hi = hi.max(p);
                        }
                    }
                    at = to;
                } else if let Piece::Line { to } = piece {
                    at = to;
                }
            }
        }
        (lo, hi)
    }
}

/// Whether direction `a` lies within the arc starting at direction `start`
/// and sweeping `sweep` (signed).
fn angle_within(start: f64, sweep: f64, a: f64) -> bool {
    let rel = (a - start).rem_euclid(2.0 * PI);
    if sweep >= 0.0 {
        rel <= sweep
    } else {
        rel == 0.0 || rel >= 2.0 * PI + sweep
    }
}

/// Reverses a closed outline in place: the vertex order, and the bulge of
/// each piece (which now starts at its other end, with the opposite sweep).
fn reverse(vertices: &mut Vec<ArcVertex>) {
    let n = vertices.len();
    if n < 2 {
        return;
    }
    let bulges: Vec<f64> = vertices.iter().map(|v| v.bulge).collect();
    let points: Vec<DVec2> = vertices.iter().map(|v| v.point).collect();
    // Piece i runs from points[i] to points[i + 1] with bulge b_i. Reversed,
    // the new vertex j is points[n - 1 - j]; its piece runs to
    // points[n - 2 - j], which is old piece n - 2 - j backwards.
    *vertices = (0..n)
        .map(|j| {
            let point = points[n - 1 - j];
            let old_piece = (2 * n - 2 - j) % n;
            ArcVertex {
                point,
                bulge: -bulges[old_piece],
            }
        })
        .collect();
}

/// The polygon's vertices, counter-clockwise.
fn oriented_ccw(polygon: &Polygon) -> Vec<DVec2> {
    let mut v = polygon.vertices().to_vec();
    if !polygon.is_ccw() {
        v.reverse();
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Polygon {
        match Polygon::new(vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(2.0, 2.0),
            DVec2::new(0.0, 2.0),
        ]) {
            Ok(p) => p,
            Err(e) => panic!("{e}"),
        }
    }

    #[test]
    fn square_offset_is_rounded() {
        let zone = SafetyZone::new(&square(), 1.0);
        assert_eq!(zone.loops().len(), 1);
        let outer = &zone.loops()[0];
        assert!(!outer.is_hole);
        // Four straight pieces and four quarter arcs.
        let arcs: Vec<_> = outer
            .pieces()
            .into_iter()
            .filter_map(|p| match p {
                Piece::Arc { radius, sweep, .. } => Some((radius, sweep)),
                Piece::Line { .. } => None,
            })
            .collect();
        assert_eq!(arcs.len(), 4);
        for (r, s) in arcs {
            assert!((r - 1.0).abs() < 1e-9, "{r}");
            assert!((s - PI / 2.0).abs() < 1e-9, "{s}");
        }
        let (lo, hi) = zone.bounds();
        assert!(lo.distance(DVec2::new(-1.0, -1.0)) < 1e-9, "{lo}");
        assert!(hi.distance(DVec2::new(3.0, 3.0)) < 1e-9, "{hi}");
    }

    #[test]
    fn reverse_round_trips() {
        let zone = SafetyZone::new(&square(), 1.0);
        let mut v = zone.loops()[0].vertices.clone();
        reverse(&mut v);
        reverse(&mut v);
        assert_eq!(v, zone.loops()[0].vertices);
    }
}
