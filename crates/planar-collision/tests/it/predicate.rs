//! The configuration predicate against a brute-force reference built on the
//! geometry crate's own distances, and the broad phase against brute force.

use planar_collision::{BroadPhase, CollisionChecker, Violation};
use proptest::prelude::*;

use crate::common::cases;
use crate::common::{q_from_fractions, reference_free, scene_strategy, segments, star_polygon};

fn fractions() -> impl Strategy<Value = Vec<f64>> {
    proptest::collection::vec(0.0f64..=1.0, 6)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(512)))]

    #[test]
    fn predicate_matches_brute_force(checker in scene_strategy(), f in fractions()) {
        let q = q_from_fractions(checker.robot(), &f);
        let ours = checker.is_free(&q);
        if let Some(reference) = reference_free(&checker, &q, 1e-9) {
            prop_assert_eq!(ours, reference, "q = {:?}", q);
        }
    }

    #[test]
    fn clearance_is_the_brute_force_minimum(checker in scene_strategy(), f in fractions()) {
        let q = q_from_fractions(checker.robot(), &f);
        let table = checker.distance_table(&q);
        let c = checker.clearance(&q);
        let min = table.iter().flatten().copied().fold(f64::INFINITY, f64::min);
        match c.nearest {
            None => prop_assert!(checker.obstacles().is_empty()),
            Some(p) => {
                prop_assert!((p.distance - min).abs() <= 1e-9, "{} vs {}", p.distance, min);
                prop_assert!((table[p.link][p.obstacle] - p.distance).abs() <= 1e-9);
            }
        }
        prop_assert_eq!(c.is_free(), checker.is_free(&q));
        prop_assert_eq!(c.margin(), c.distance() - checker.safety_distance());
    }

    #[test]
    fn first_violation_is_the_first_from_the_base(checker in scene_strategy(), f in fractions()) {
        let q = q_from_fractions(checker.robot(), &f);
        let all = checker.interference(&q);
        match checker.check(&q) {
            Ok(()) => prop_assert!(all.is_empty(), "{:?}", all),
            Err(Violation::Obstacle(p)) => {
                // The interference list is ordered by link then obstacle,
                // so its head is the first violation.
                prop_assert_eq!(all.first().copied(), Some(p));
                let table = checker.distance_table(&q);
                prop_assert!((table[p.link][p.obstacle] - p.distance).abs() <= 1e-9);
            }
            Err(other) => prop_assert!(false, "unexpected {:?}", other),
        }
        // Every listed pair really violates (k > 0: distance below k).
        let k = checker.safety_distance();
        if k > 0.0 {
            let segs = segments(checker.robot(), &q);
            for p in &all {
                let d = checker.obstacles()[p.obstacle].distance_to_segment(&segs[p.link]);
                prop_assert!(d < k + 1e-9, "{:?} at {}", p, d);
            }
        }
    }

    #[test]
    fn broad_phase_agrees_with_brute_force(checker in scene_strategy(), f in fractions()) {
        let q = q_from_fractions(checker.robot(), &f);
        let brute = checker.clone().with_broad_phase(BroadPhase::BruteForce);
        prop_assert_eq!(checker.broad_phase(), BroadPhase::Bvh);
        prop_assert_eq!(checker.check(&q), brute.check(&q));
        prop_assert_eq!(checker.clearance(&q), brute.clearance(&q));
        prop_assert_eq!(checker.interference(&q), brute.interference(&q));
    }

    #[test]
    fn winding_does_not_matter(checker in scene_strategy(), f in fractions()) {
        let q = q_from_fractions(checker.robot(), &f);
        let reversed: Vec<_> = checker
            .obstacles()
            .iter()
            .map(|p| {
                let mut v = p.vertices().to_vec();
                v.reverse();
                planar_geometry::Polygon::new(v).unwrap()
            })
            .collect();
        let other = CollisionChecker::new(checker.robot().clone(), reversed, checker.safety_distance()).unwrap();
        prop_assert_eq!(checker.is_free(&q), other.is_free(&q));
        let (a, b) = (checker.clearance(&q), other.clearance(&q));
        prop_assert!((a.distance() - b.distance()).abs() <= 1e-12 || a.distance() == b.distance());
    }
}

/// A scene with many edges: 100 star polygons of up to 9 vertices around a
/// long chain, checked with both broad phases on seeded configurations.
#[test]
fn many_edges_agree_with_brute_force() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::{Config, TestRunner};
    let mut runner = TestRunner::new_with_rng(
        Config::default(),
        proptest::test_runner::TestRng::deterministic_rng(
            proptest::test_runner::RngAlgorithm::ChaCha,
        ),
    );
    let strategy = proptest::collection::vec(star_polygon(1.0, 70.0), 100);
    let obstacles = strategy.new_tree(&mut runner).unwrap().current();
    let robot = crate::common::revolute_robot(&[8.0; 8]);
    let checker = CollisionChecker::new(robot, obstacles, 0.3);
    let Ok(checker) = checker else {
        return;
    };
    assert!(checker.edge_count() >= 300, "{}", checker.edge_count());
    let brute = checker.clone().with_broad_phase(BroadPhase::BruteForce);
    let mut free = 0;
    for q in checker.robot().sample_seeded(11, 400) {
        assert_eq!(checker.check(&q), brute.check(&q));
        assert_eq!(checker.clearance(&q), brute.clearance(&q));
        free += usize::from(checker.is_free(&q));
        if let Some(r) = reference_free(&checker, &q, 1e-9) {
            assert_eq!(checker.is_free(&q), r, "{q:?}");
        }
    }
    // Both kinds of configuration occur.
    assert!(free > 5 && free < 395, "{free} free of 400");
}
