//! Integration tests of `planar-geometry` through its public API only,
//! combining the modules the way the kinematics crates use them.

mod serde;

use core::f64::consts::{FRAC_PI_2, PI, TAU};

use planar_geometry::{
    Circle, CircleIntersection, DVec2, Polygon, Segment, SegmentIntersection, Transform2,
    angle_diff, angle_in_range, angle_of, deg, parry, rad, wrap_angle,
};
use proptest::prelude::*;

fn v(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

/// Forward kinematics of a two-link arm by Eq. (1)/(2).
fn two_link_tip(theta1: f64, l1: f64, theta2: f64, l2: f64) -> DVec2 {
    (Transform2::unit(theta1, l1) * Transform2::unit(theta2, l2)).translation
}

#[test]
fn readme_style_round_trip() {
    assert_eq!(deg(rad(30.0)).round(), 30.0);
    assert_eq!(wrap_angle(-PI), PI);
    assert!((angle_diff(rad(350.0), rad(10.0)) - rad(-20.0)).abs() < 1e-12);
    let tip = two_link_tip(FRAC_PI_2, 2.0, -FRAC_PI_2, 1.0);
    assert!(tip.distance(v(1.0, 2.0)) < 1e-12);
}

#[test]
fn parry_types_are_the_same_glam() {
    // The re-exported parry uses the same DVec2 as this crate.
    let s = Segment::new(v(0.0, 0.0), v(1.0, 2.0));
    let ps: parry::shape::Segment = s.into();
    let back: Segment = ps.into();
    assert_eq!(back, s);
    let aabb: parry::bounding_volume::Aabb = s.aabb();
    assert_eq!(aabb.maxs, v(1.0, 2.0));
    let pose: parry::math::Pose = Transform2::new(0.5, v(1.0, 1.0)).into();
    assert!((pose.translation - v(1.0, 1.0)).length() < 1e-15);
}

#[test]
fn link_against_obstacle_after_motion() {
    let obstacle = match Polygon::new(vec![v(2.0, -1.0), v(3.0, -1.0), v(3.0, 1.0), v(2.0, 1.0)]) {
        Ok(p) => p,
        Err(e) => panic!("{e}"),
    };
    // A unit link from the origin, swept through a half turn.
    let link = Segment::new(DVec2::ZERO, v(2.5, 0.0));
    let hits: Vec<bool> = (0..=8)
        .map(|k| {
            let pose = Transform2::from_angle(f64::from(k) * PI / 8.0);
            obstacle.intersects_segment(&link.transformed(&pose))
        })
        .collect();
    // Only near angle 0 (k = 0, and k = 1 at 22.5 degrees: 2.5 cos = 2.31,
    // 2.5 sin = 0.96 < 1) does the link reach the obstacle.
    assert_eq!(
        hits,
        [true, true, false, false, false, false, false, false, false]
    );
}

#[test]
fn segment_intersection_is_public() {
    let a = Segment::new(v(0.0, 0.0), v(2.0, 0.0));
    let b = Segment::new(v(1.0, 0.0), v(3.0, 0.0));
    assert_eq!(
        a.intersect(&b),
        SegmentIntersection::Overlap { t0: 0.5, t1: 1.0 }
    );
}

/// Minimum of a convex function on [0, 1] by ternary search.
fn convex_min(f: impl Fn(f64) -> f64) -> f64 {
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

/// Reference segment distance: `t -> dist(s.point_at(t), o)` is convex.
fn reference_distance(s: &Segment, o: &Segment) -> f64 {
    convex_min(|t| o.distance_to_point(s.point_at(t)))
}

fn transform() -> impl Strategy<Value = Transform2> {
    (-PI..PI, -20.0f64..20.0, -20.0f64..20.0).prop_map(|(a, x, y)| Transform2::new(a, v(x, y)))
}

proptest! {
    /// Two-link inverse kinematics from a circle intersection reproduces the
    /// target through forward kinematics, for both elbow solutions.
    #[test]
    fn two_link_ik_by_circles(
        l1 in 0.2f64..3.0,
        l2 in 0.2f64..3.0,
        frac in 0.0f64..1.0,
        dir in -PI..PI,
    ) {
        let reach_lo = (l1 - l2).abs();
        let reach_hi = l1 + l2;
        let r = reach_lo + (reach_hi - reach_lo) * (0.01 + 0.98 * frac);
        let target = r * v(dir.cos(), dir.sin());
        let shoulder = Circle::new(DVec2::ZERO, l1);
        let wrist = Circle::new(target, l2);
        let elbows = match shoulder.intersect(&wrist) {
            CircleIntersection::Two(p, q) => [p, q],
            other => return Err(TestCaseError::fail(format!("{other:?}"))),
        };
        for elbow in elbows {
            let theta1 = angle_of(elbow);
            let theta2 = angle_diff(angle_of(target - elbow), theta1);
            let tip = two_link_tip(theta1, l1, theta2, l2);
            prop_assert!(tip.distance(target) < 1e-9, "{} vs {}", tip, target);
        }
        // The first (left) solution bends clockwise: the elbow is on the left
        // of the base-to-target line.
        prop_assert!(target.perp_dot(elbows[0]) >= 0.0);
    }

    /// Distances and containment do not change under a rigid motion.
    #[test]
    fn rigid_motion_invariance(
        t in transform(),
        ax in -4.0f64..4.0, ay in -4.0f64..4.0, bx in -4.0f64..4.0, by in -4.0f64..4.0,
    ) {
        let square = [v(-1.0, -1.0), v(1.0, -1.0), v(1.0, 1.0), v(0.0, 0.2), v(-1.0, 1.0)];
        let moved: Vec<DVec2> = square.iter().map(|&p| t.transform_point(p)).collect();
        let (Ok(p0), Ok(p1)) = (Polygon::new(square.to_vec()), Polygon::new(moved)) else {
            return Err(TestCaseError::fail("rejected polygon"));
        };
        let s = Segment::new(v(ax, ay), v(bx, by));
        let d0 = p0.distance_to_segment(&s);
        let d1 = p1.distance_to_segment(&s.transformed(&t));
        prop_assert!((d0 - d1).abs() < 1e-9, "{} vs {}", d0, d1);
        prop_assert!((p0.area() - p1.area()).abs() < 1e-9);
        prop_assert_eq!(p0.is_ccw(), p1.is_ccw());
    }

    /// Nearly parallel and collinear segments far from the origin: the
    /// distance matches a convex-minimisation reference, and is never more
    /// than parry's (parry treats nearly parallel segments approximately and
    /// can overestimate, e.g. by 5e-8 for a tilt of 1.4e-8 rad).
    #[test]
    fn near_parallel_far_away_matches_parry(
        origin_x in -1e4f64..1e4,
        origin_y in -1e4f64..1e4,
        angle in -PI..PI,
        len1 in 0.1f64..5.0,
        start2 in -6.0f64..6.0,
        len2 in 0.0f64..5.0,
        offset in prop_oneof![Just(0.0), -1e-3f64..1e-3, -1.0f64..1.0],
        tilt in prop_oneof![Just(0.0), -1e-6f64..1e-6],
    ) {
        let o = v(origin_x, origin_y);
        let u = v(angle.cos(), angle.sin());
        let n = u.perp();
        let s1 = Segment::new(o, o + len1 * u);
        let a2 = o + start2 * u + offset * n;
        let u2 = v((angle + tilt).cos(), (angle + tilt).sin());
        let s2 = Segment::new(a2, a2 + len2 * u2);
        let id = parry::math::Pose::IDENTITY;
        let reference = parry::query::distance(&id, &s1.to_parry(), &id, &s2.to_parry())
            .map_or(f64::NAN, |d| d.distance);
        let d = s1.distance_to_segment(&s2);
        prop_assert!(d <= reference + 1e-9, "{} vs parry {}", d, reference);
        let exact = reference_distance(&s1, &s2);
        prop_assert!((d - exact).abs() < 1e-9, "{} vs reference {}", d, exact);
        prop_assert_eq!(d, s2.distance_to_segment(&s1));
    }

    /// Joint-limit style arcs: an angle offset from `lo` by `x` in [0, width]
    /// is inside whatever multiple of a turn is added.
    #[test]
    fn arc_membership_ignores_turns(lo in -PI..PI, width in 0.0f64..TAU, x in 0.0f64..1.0, turns in -5i32..5) {
        let a = lo + x * width + f64::from(turns) * TAU;
        let inside = angle_in_range(a, lo, lo + width);
        // Allow rounding at the very ends of the arc.
        if x > 1e-9 && x < 1.0 - 1e-9 {
            prop_assert!(inside);
        }
        prop_assert!(angle_in_range(a, lo, lo + TAU));
    }
}

#[test]
fn the_length_of_a_segment_inside_a_polygon() {
    use planar_geometry::{DVec2, Polygon, Segment};
    // A U: the segment at y = 5 crosses both arms (2 each) and the notch.
    let u = Polygon::new(vec![
        DVec2::new(0.0, 0.0),
        DVec2::new(6.0, 0.0),
        DVec2::new(6.0, 10.0),
        DVec2::new(4.0, 10.0),
        DVec2::new(4.0, 2.0),
        DVec2::new(2.0, 2.0),
        DVec2::new(2.0, 10.0),
        DVec2::new(0.0, 10.0),
    ])
    .unwrap();
    let s = Segment::new(DVec2::new(-1.0, 5.0), DVec2::new(7.0, 5.0));
    assert!((u.length_inside(&s) - 4.0).abs() < 1e-12);
    // Along the bottom edge: on the boundary, not inside.
    let edge = Segment::new(DVec2::new(-1.0, 0.0), DVec2::new(7.0, 0.0));
    assert_eq!(u.length_inside(&edge), 0.0);
    // Wholly inside an arm, and outside.
    let inside = Segment::new(DVec2::new(0.5, 3.0), DVec2::new(1.5, 3.0));
    assert!((u.length_inside(&inside) - 1.0).abs() < 1e-12);
    let outside = Segment::new(DVec2::new(3.0, 3.0), DVec2::new(3.0, 9.0));
    assert_eq!(u.length_inside(&outside), 0.0);
}
