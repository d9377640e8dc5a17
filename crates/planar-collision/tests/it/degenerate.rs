//! Degenerate cases: touching the zone exactly, collinear edges, zero-length
//! links, either winding, k = 0, non-finite joint values.

use planar_collision::{BroadPhase, CollisionChecker, Proximity, Violation};
use planar_geometry::Transform2;
use planar_kinematics::{Joint, Robot};

use crate::common::{poly, revolute_robot, v};

fn both(checker: CollisionChecker) -> [CollisionChecker; 2] {
    let brute = checker.clone().with_broad_phase(BroadPhase::BruteForce);
    [checker, brute]
}

/// A 10-long link along the x axis; a block whose lower edge is at height 2.
fn block_checker(k: f64) -> CollisionChecker {
    let block = poly(&[(2.0, 2.0), (8.0, 2.0), (8.0, 4.0), (2.0, 4.0)]);
    CollisionChecker::new(revolute_robot(&[10.0]), vec![block], k).unwrap()
}

#[test]
fn touching_the_zone_exactly_is_free() {
    for c in both(block_checker(2.0)) {
        assert!(c.is_free(&[0.0]));
        let cl = c.clearance(&[0.0]);
        assert_eq!(cl.distance(), 2.0);
        assert_eq!(cl.margin(), 0.0);
    }
    // A hair more and it is not.
    for c in both(block_checker(2.0 + 1e-12)) {
        assert_eq!(
            c.check(&[0.0]),
            Err(Violation::Obstacle(Proximity {
                link: 0,
                obstacle: 0,
                distance: 2.0
            }))
        );
    }
}

#[test]
fn touching_a_vertex_exactly_is_free() {
    // The link ends 2 below the block's corner (2, 2): at (2, 0).
    let block = poly(&[(2.0, 2.0), (8.0, 2.0), (8.0, 4.0), (2.0, 4.0)]);
    let c = CollisionChecker::new(revolute_robot(&[2.0]), vec![block], 2.0).unwrap();
    assert!(c.is_free(&[0.0]));
    assert_eq!(c.clearance(&[0.0]).distance(), 2.0);
}

#[test]
fn collinear_edges() {
    // A redundant vertex on the lower edge, which the link runs along at
    // distance exactly k.
    let p = poly(&[(0.0, 2.0), (3.0, 2.0), (6.0, 2.0), (6.0, 5.0), (0.0, 5.0)]);
    let c = CollisionChecker::new(revolute_robot(&[10.0]), vec![p.clone()], 2.0).unwrap();
    assert!(c.is_free(&[0.0]));
    assert_eq!(c.clearance(&[0.0]).distance(), 2.0);
    // k = 0: the link lying along the edge (collinear, overlapping) touches
    // the boundary only: free. With any k > 0 it is not.
    let on_edge = poly(&[(2.0, 0.0), (4.0, 0.0), (6.0, 0.0), (6.0, 3.0), (2.0, 3.0)]);
    for c in
        both(CollisionChecker::new(revolute_robot(&[10.0]), vec![on_edge.clone()], 0.0).unwrap())
    {
        assert!(c.is_free(&[0.0]));
        assert_eq!(c.clearance(&[0.0]).distance(), 0.0);
    }
    let c = CollisionChecker::new(revolute_robot(&[10.0]), vec![on_edge], 0.1).unwrap();
    assert!(!c.is_free(&[0.0]));
}

#[test]
fn k_zero_touching_is_free_entering_is_not() {
    let block = poly(&[(2.0, 0.0), (8.0, 0.0), (8.0, 3.0), (2.0, 3.0)]);
    let robot = revolute_robot(&[10.0]);
    for c in both(CollisionChecker::new(robot, vec![block], 0.0).unwrap()) {
        // Along the lower edge: touching.
        assert!(c.is_free(&[0.0]));
        // Tilted up: through the block.
        assert!(!c.is_free(&[0.1]));
        // Tilted down: clear.
        assert!(c.is_free(&[-0.1]));
    }
    // A link ending exactly on a corner, from outside, at k = 0.
    let block = poly(&[(5.0, 0.0), (7.0, 0.0), (7.0, 2.0), (5.0, 2.0)]);
    let c = CollisionChecker::new(revolute_robot(&[5.0]), vec![block.clone()], 0.0).unwrap();
    assert!(c.is_free(&[0.0]));
    // Through the corner diagonally into the block.
    let c = CollisionChecker::new(revolute_robot(&[8.0]), vec![block], 0.0).unwrap();
    assert!(!c.is_free(&[0.2]));
}

#[test]
fn link_wholly_inside_an_obstacle() {
    // Link 2 (from (10, 0), folded up) ends inside a big block without
    // crossing an edge... it cannot: link 1 must cross first. So start the
    // arm inside instead: a base on the boundary at k = 0, the link inside.
    let block = poly(&[(0.0, -5.0), (20.0, -5.0), (20.0, 5.0), (0.0, 5.0)]);
    let robot = revolute_robot(&[3.0, 3.0]);
    let c = CollisionChecker::new(robot, vec![block.clone()], 0.0).unwrap();
    assert!(!c.is_free(&[0.0, 0.0]));
    assert_eq!(c.interference(&[0.0, 0.0]).len(), 2);
    // A k > 0 scene with the base deep inside: every link is at distance 0.
    let robot = Robot::new(
        "inside",
        Transform2::new(0.0, v(10.0, 0.0)),
        vec![
            Joint::revolute_deg(1.0, [-90.0, 90.0]).unwrap(),
            Joint::revolute_deg(1.0, [-90.0, 90.0]).unwrap(),
        ],
    )
    .unwrap();
    let c = CollisionChecker::new(robot, vec![block], 1.0).unwrap();
    assert_eq!(c.base_violation(), Some((0, 0.0)));
    let all = c.interference(&[0.0, 0.0]);
    assert_eq!(all.len(), 2);
    assert!(all.iter().all(|p| p.distance == 0.0));
    assert_eq!(c.clearance(&[0.0, 0.0]).distance(), 0.0);
}

#[test]
fn zero_length_link_is_a_point() {
    // Joint 1 revolute with link 0 (a point at the base), joint 2 prismatic
    // at h = 0 (a point at the same place), joint 3 a real link.
    let robot = Robot::new(
        "points",
        Transform2::new(0.0, v(0.0, 0.0)),
        vec![
            Joint::revolute_deg(0.0, [-180.0, 180.0]).unwrap(),
            Joint::prismatic_deg(0.0, [0.0, 5.0]).unwrap(),
            Joint::revolute_deg(4.0, [-180.0, 180.0]).unwrap(),
        ],
    )
    .unwrap();
    // An obstacle 3 to the left of the base.
    let left = poly(&[(-6.0, -1.0), (-3.0, -1.0), (-3.0, 1.0), (-6.0, 1.0)]);
    for c in both(CollisionChecker::new(robot.clone(), vec![left.clone()], 1.0).unwrap()) {
        let q = [0.0, 0.0, 0.0];
        let links = c.links(&q);
        assert_eq!(links[0].length(), 0.0);
        assert_eq!(links[1].length(), 0.0);
        assert!(c.is_free(&q));
        // The nearest link is the first (the point at the base), at 3.
        assert_eq!(
            c.clearance(&q).nearest,
            Some(Proximity {
                link: 0,
                obstacle: 0,
                distance: 3.0
            })
        );
    }
    // With k = 3.5 the point links are inside the zone; link 1 comes first.
    let c = CollisionChecker::new(robot, vec![left], 3.5).unwrap();
    assert_eq!(c.base_violation(), Some((0, 3.0)));
    assert_eq!(
        c.check(&[0.0, 0.0, 0.0]),
        Err(Violation::Obstacle(Proximity {
            link: 0,
            obstacle: 0,
            distance: 3.0
        }))
    );
}

#[test]
fn clockwise_and_counter_clockwise_agree() {
    let ccw = poly(&[(4.0, 1.0), (6.0, 1.0), (6.0, 3.0), (4.0, 3.0)]);
    let cw = poly(&[(4.0, 3.0), (6.0, 3.0), (6.0, 1.0), (4.0, 1.0)]);
    let robot = revolute_robot(&[5.0, 5.0]);
    let a = CollisionChecker::new(robot.clone(), vec![ccw], 0.5).unwrap();
    let b = CollisionChecker::new(robot.clone(), vec![cw], 0.5).unwrap();
    let mut free = 0;
    for q in robot.sample_seeded(3, 500) {
        // The same verdicts; distances equal up to rounding (the edges run
        // the other way).
        assert_eq!(a.is_free(&q), b.is_free(&q));
        let (ca, cb) = (a.clearance(&q), b.clearance(&q));
        assert!(
            (ca.distance() - cb.distance()).abs() <= 1e-12,
            "{ca:?} {cb:?}"
        );
        free += usize::from(a.is_free(&q));
    }
    assert!(free > 50 && free < 450, "{free}");
}

#[test]
fn non_finite_joint_values() {
    let c = block_checker(1.0);
    assert_eq!(c.check(&[f64::NAN]), Err(Violation::NonFinite { link: 0 }));
    assert!(!c.is_free(&[f64::INFINITY]));
    let cl = c.clearance(&[f64::NAN]);
    assert!(cl.distance().is_nan());
    assert!(!cl.is_free());
    // Without obstacles, still not free.
    let c = CollisionChecker::new(revolute_robot(&[1.0]), vec![], 1.0).unwrap();
    assert!(!c.is_free(&[f64::NAN]));
    assert!(c.is_free(&[0.3]));
    assert_eq!(c.clearance(&[0.3]).distance(), f64::INFINITY);
}

#[test]
fn bad_safety_distance() {
    let robot = revolute_robot(&[1.0]);
    assert!(CollisionChecker::new(robot.clone(), vec![], -1.0).is_err());
    assert!(CollisionChecker::new(robot.clone(), vec![], f64::NAN).is_err());
    assert!(CollisionChecker::new(robot, vec![], f64::INFINITY).is_err());
}
