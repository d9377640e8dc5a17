//! The safety zone outline: on random convex and concave polygons, every
//! outline point lies at distance k from the polygon, and the covering
//! polygons hold every point closer than k.

use planar_collision::{Piece, SafetyZone};
use planar_geometry::DVec2;
use proptest::prelude::*;

use crate::common::cases;
use crate::common::{poly, star_polygon, v};

/// Points along every piece of every loop.
fn outline_points(zone: &SafetyZone) -> Vec<DVec2> {
    zone.polylines(1e-3).into_iter().flatten().collect()
}

fn contains(polygons: &[Vec<DVec2>], p: DVec2) -> bool {
    // Even-odd over all loops (holes included).
    let mut inside = false;
    for ring in polygons {
        let n = ring.len();
        let mut j = n - 1;
        for i in 0..n {
            let (a, b) = (ring[i], ring[j]);
            if (a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x {
                inside = !inside;
            }
            j = i;
        }
    }
    inside
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(128)))]

    #[test]
    fn outline_is_at_distance_k(p in star_polygon(3.0, 2.0), k in 0.05f64..2.0) {
        let zone = SafetyZone::new(&p, k);
        prop_assert!(!zone.loops().is_empty());
        prop_assert!(!zone.loops()[0].is_hole);
        for point in outline_points(&zone) {
            let d = p.distance_to_point(point);
            prop_assert!((d - k).abs() <= 1e-3 * k.max(1.0), "{} at {}", d, point);
        }
        // Arcs have radius k.
        for l in zone.loops() {
            for piece in l.pieces() {
                if let Piece::Arc { radius, .. } = piece {
                    prop_assert!((radius - k).abs() <= 1e-6 * k.max(1.0), "radius {}", radius);
                }
            }
        }
    }

    #[test]
    fn covering_polygons_hold_the_zone(
        p in star_polygon(3.0, 2.0),
        k in 0.05f64..2.0,
        points in proptest::collection::vec((-8.0f64..8.0, -8.0f64..8.0), 64),
    ) {
        let cover = SafetyZone::covering_polygons(&p, k, 0.01);
        let exact = SafetyZone::new(&p, k).polylines(1e-4);
        for (x, y) in points {
            let q = v(x, y);
            let d = p.distance_to_point(q);
            if d < k {
                prop_assert!(contains(&cover, q), "{} at distance {} < {}", q, d, k);
            }
            if d > k + 0.011 {
                prop_assert!(!contains(&cover, q), "{} at distance {}", q, d);
            }
            if (d - k).abs() > 1e-3 {
                prop_assert_eq!(contains(&exact, q), d < k);
            }
        }
    }
}

#[test]
fn concave_u_keeps_its_notch_or_fills_it() {
    // Notch 2 wide, 2 deep: k = 0.5 keeps a notch, k = 1.5 fills it.
    let u = poly(&[
        (0.0, 0.0),
        (4.0, 0.0),
        (4.0, 3.0),
        (3.0, 3.0),
        (3.0, 1.0),
        (1.0, 1.0),
        (1.0, 3.0),
        (0.0, 3.0),
    ]);
    let small = SafetyZone::new(&u, 0.5).polylines(1e-3);
    assert!(!contains(&small, v(2.0, 2.5)));
    let big = SafetyZone::new(&u, 1.5).polylines(1e-3);
    assert!(contains(&big, v(2.0, 2.5)));
    // k = 0: the polygon itself.
    let zero = SafetyZone::new(&u, 0.0);
    assert_eq!(zero.loops().len(), 1);
    assert_eq!(zero.loops()[0].vertices.len(), 8);
}

#[test]
fn c_shape_encloses_a_hole() {
    // A ring-like C whose mouth (0.5 wide) closes at k = 0.5, leaving free
    // space inside as a hole.
    let c = poly(&[
        (0.0, 0.0),
        (10.0, 0.0),
        (10.0, 10.0),
        (5.25, 10.0),
        (5.25, 9.0),
        (9.0, 9.0),
        (9.0, 1.0),
        (1.0, 1.0),
        (1.0, 9.0),
        (4.75, 9.0),
        (4.75, 10.0),
        (0.0, 10.0),
    ]);
    let zone = SafetyZone::new(&c, 0.5);
    assert_eq!(zone.loops().len(), 2, "{:?}", zone.loops().len());
    assert!(zone.loops()[1].is_hole);
    let rings = zone.polylines(1e-3);
    assert!(contains(&rings, v(5.0, 9.5)), "the mouth is filled");
    assert!(!contains(&rings, v(5.0, 5.0)), "the inside is free");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(256)))]

    /// Any scale, any k: no panic, and the outline stays at distance k.
    #[test]
    fn any_scale_and_distance(p in star_polygon(3.0, 2.0), scale in -3.0f64..4.0, k in 0.001f64..20.0) {
        let s = 10f64.powf(scale);
        let scaled = planar_geometry::Polygon::new(p.vertices().iter().map(|&v| s * v).collect()).unwrap();
        let k = k * s;
        let zone = SafetyZone::new(&scaled, k);
        prop_assert!(!zone.loops().is_empty());
        for point in zone.polylines(1e-4 * k) {
            for q in point {
                let d = scaled.distance_to_point(q);
                prop_assert!((d - k).abs() <= 1e-3 * k, "{} vs {}", d, k);
            }
        }
    }
}
