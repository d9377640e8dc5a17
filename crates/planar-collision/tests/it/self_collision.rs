//! Widths and self-collision: configuration checks agree exactly with the
//! brute-force all-pairs reference and with an independent one; clearances
//! agree with brute force; the certified motion check never calls a motion
//! free that a dense sampling finds in self-collision or within a width of
//! an obstacle; the pair motion bound holds; the rules on adjacency, zero
//! lengths and robots that always collide.

use planar_collision::{
    Blocking, BroadPhase, CollisionChecker, Goal, MotionCheck, Scene, SceneError, Violation,
};
use planar_geometry::Transform2;
use planar_kinematics::{Joint, Robot};
use proptest::prelude::*;

use crate::common::{
    Bezier, cases, lerp, non_adjacent_pairs, poly, q_from_fractions, reference_free, required,
    segments, wide_scene_strategy,
};

/// A chain of revolute joints (limits +-180) with the given links and
/// widths, self-collision on with `gap`.
fn wide_chain(links: &[f64], widths: &[f64], gap: f64) -> Robot {
    let joints = links
        .iter()
        .zip(widths)
        .map(|(&l, &w)| {
            Joint::revolute_deg(l, [-180.0, 180.0])
                .unwrap()
                .with_width(w)
                .unwrap()
        })
        .collect();
    Robot::new("chain", Transform2::IDENTITY, joints)
        .unwrap()
        .with_self_collision(gap)
        .unwrap()
}

fn deg(q: &[f64]) -> Vec<f64> {
    q.iter().map(|d| d.to_radians()).collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(256)))]

    /// The hierarchy and brute force give the same answers, to the bit:
    /// the same first violation, clearance and interference.
    #[test]
    fn checks_agree_with_brute_force_exactly(
        checker in wide_scene_strategy(),
        f in proptest::collection::vec(0.0f64..=1.0, 9),
    ) {
        let brute = checker.clone().with_broad_phase(BroadPhase::BruteForce);
        let q = q_from_fractions(checker.robot(), &f);
        prop_assert_eq!(checker.check(&q), brute.check(&q));
        prop_assert_eq!(checker.is_free(&q), brute.is_free(&q));
        prop_assert_eq!(checker.clearance(&q), brute.clearance(&q));
        prop_assert_eq!(checker.self_interference(&q), brute.self_interference(&q));
        prop_assert_eq!(checker.nearest_pair(&q), brute.nearest_pair(&q));
    }

    /// Against an independent reference (the geometry crate's distances,
    /// every pair): the verdict, the pair reported, and the nearest pair.
    #[test]
    fn checks_agree_with_an_independent_reference(
        checker in wide_scene_strategy(),
        f in proptest::collection::vec(0.0f64..=1.0, 9),
    ) {
        let robot = checker.robot();
        let q = q_from_fractions(robot, &f);
        if let Some(free) = reference_free(&checker, &q, 1e-9) {
            prop_assert_eq!(checker.is_free(&q), free);
            prop_assert_eq!(checker.check(&q).is_ok(), free);
        }
        let segs = segments(robot, &q);
        let pairs = non_adjacent_pairs(robot);
        prop_assert_eq!(checker.self_pair_count(), pairs.len());
        // The nearest pair by margin, to 1e-9.
        let reference = pairs
            .iter()
            .map(|&(i, j)| segs[i].distance_to_segment(&segs[j]) - required(robot, i, j))
            .fold(f64::INFINITY, f64::min);
        match checker.nearest_pair(&q) {
            Some(p) => {
                prop_assert!((p.margin() - reference).abs() < 1e-9, "{:?} vs {}", p, reference);
                prop_assert!((p.distance - segs[p.first].distance_to_segment(&segs[p.second])).abs() < 1e-9);
                prop_assert!(pairs.contains(&(p.first, p.second)));
            }
            None => prop_assert!(pairs.is_empty()),
        }
        // A reported self-collision is one.
        if let Err(Violation::SelfCollision(p)) = checker.check(&q) {
            prop_assert!(pairs.contains(&(p.first, p.second)));
            let d = segs[p.first].distance_to_segment(&segs[p.second]);
            prop_assert!(d <= required(robot, p.first, p.second) + 1e-9);
        }
    }

}

/// A long chain (10 to 40 links, so that the hierarchy is 4 to 6 levels
/// deep and most pairs meet at seams between runs of several links):
/// links 0.5 to 1.5, one in five of length zero, widths 0 to 0.3 (half of
/// them 0), self_distance 0 or up to 0.1; the joint values near a common
/// bend (a curl, as in the horns) with some spread, so that both free and
/// self-colliding configurations come up.
fn long_chain_and_q() -> impl Strategy<Value = (Robot, Vec<f64>, Vec<f64>)> {
    (10usize..41)
        .prop_flat_map(|n| {
            (
                proptest::collection::vec((0.5f64..1.5, 0u8..5, 0.0f64..0.3, any::<bool>()), n),
                prop_oneof![Just(0.0), 0.0f64..0.1],
                -40.0f64..40.0,
                0.0f64..60.0,
                proptest::collection::vec(-1.0f64..1.0, 2 * n),
            )
        })
        .prop_map(|(joints, gap, bend, spread, noise)| {
            let n = joints.len();
            let links: Vec<f64> = joints
                .iter()
                .map(|&(l, zero, _, _)| if zero == 0 { 0.0 } else { l })
                .collect();
            let widths: Vec<f64> = joints
                .iter()
                .map(|&(_, _, w, wide)| if wide { w } else { 0.0 })
                .collect();
            let robot = wide_chain(&links, &widths, gap);
            let q = |k: usize| -> Vec<f64> {
                (0..n)
                    .map(|i| {
                        (bend + spread * noise[k * n + i])
                            .clamp(-180.0, 180.0)
                            .to_radians()
                    })
                    .collect()
            };
            (robot, q(0), q(1))
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(64)))]

    /// On long chains, where the seams between runs of many links carry
    /// most pairs, the hierarchy and brute force agree to the bit: the
    /// first violation, the verdict, the nearest pair, every pair in
    /// self-collision, and the first blocked sample of a motion.
    #[test]
    fn long_chains_agree_with_brute_force_exactly((robot, qa, qb) in long_chain_and_q()) {
        let checker = CollisionChecker::new(robot, Vec::new(), 0.0).unwrap();
        let brute = checker.clone().with_broad_phase(BroadPhase::BruteForce);
        for q in [&qa, &qb] {
            prop_assert_eq!(checker.check(q), brute.check(q));
            prop_assert_eq!(checker.is_free(q), brute.is_free(q));
            prop_assert_eq!(checker.nearest_pair(q), brute.nearest_pair(q));
            prop_assert_eq!(checker.self_interference(q), brute.self_interference(q));
        }
        prop_assert_eq!(
            checker.first_blocked_sample(&qa, &qb, 20),
            brute.first_blocked_sample(&qa, &qb, 20)
        );
    }
}

proptest! {
    // Each case samples its motion densely: fewer cases by default.
    #![proptest_config(ProptestConfig::with_cases(cases(128)))]

    #[test]
    fn never_calls_a_self_colliding_motion_free(
        checker in wide_scene_strategy(),
        fa in proptest::collection::vec(0.0f64..=1.0, 9),
        fb in proptest::collection::vec(0.0f64..=1.0, 9),
        shrink in 0.02f64..1.0,
    ) {
        let qa = q_from_fractions(checker.robot(), &fa);
        let qb = lerp(&qa, &q_from_fractions(checker.robot(), &fb), shrink);
        let verdict = checker.check_motion(&qa, &qb);
        let sampled = (0..=2000)
            .map(|i| i as f64 / 2000.0)
            .find(|&t| reference_free(&checker, &lerp(&qa, &qb, t), 1e-9) == Some(false));
        match verdict {
            MotionCheck::Free { .. } => {
                prop_assert!(sampled.is_none(), "free, but collides at t = {:?}", sampled);
            }
            MotionCheck::Blocked { t, cause, .. } => {
                prop_assert!((0.0..=1.0).contains(&t));
                if let Some(ts) = sampled {
                    prop_assert!(ts >= t - 1e-9, "collides at {} before the reported {}", ts, t);
                }
                if let Blocking::SelfCollision(p) = cause {
                    prop_assert!(p.margin() <= 2.0 * checker.touch_tolerance());
                }
            }
        }
    }

    #[test]
    fn never_calls_a_self_colliding_curve_free(
        checker in wide_scene_strategy(),
        fa in proptest::collection::vec(0.0f64..=1.0, 9),
        fc in proptest::collection::vec(0.0f64..=1.0, 9),
        fb in proptest::collection::vec(0.0f64..=1.0, 9),
        shrink in 0.02f64..1.0,
    ) {
        let curve = Bezier::from_fractions(checker.robot(), &fa, &fc, &fb, shrink);
        let verdict = curve.check(&checker);
        let sampled = curve.first_sampled_collision(&checker, 2000);
        match verdict {
            MotionCheck::Free { .. } => {
                prop_assert!(sampled.is_none(), "free, but collides at t = {:?}", sampled);
            }
            MotionCheck::Blocked { t, .. } => {
                if let Some(ts) = sampled {
                    prop_assert!(ts >= t - 1e-9, "collides at {} before the reported {}", ts, t);
                }
            }
        }
    }

    /// The distance of every non-adjacent pair changes no faster than its
    /// bound V_ij (which counts only the joints between the two links).
    #[test]
    fn pair_motion_bound_holds(
        checker in wide_scene_strategy(),
        fa in proptest::collection::vec(0.0f64..=1.0, 9),
        fb in proptest::collection::vec(0.0f64..=1.0, 9),
    ) {
        let robot = checker.robot();
        let qa = q_from_fractions(robot, &fa);
        let qb = q_from_fractions(robot, &fb);
        let pairs = non_adjacent_pairs(robot);
        let bounds: Vec<f64> = pairs
            .iter()
            .map(|&(i, j)| checker.pair_motion_bound(&qa, &qb, i, j))
            .collect();
        let steps = 400;
        let dt = 1.0 / steps as f64;
        let distances = |q: &[f64]| -> Vec<f64> {
            let s = segments(robot, q);
            pairs.iter().map(|&(i, j)| s[i].distance_to_segment(&s[j])).collect()
        };
        let mut prev = distances(&qa);
        for k in 1..=steps {
            let now = distances(&lerp(&qa, &qb, k as f64 * dt));
            for (p, ((a, b), v)) in prev.iter().zip(&now).zip(&bounds).enumerate() {
                prop_assert!((b - a).abs() <= v * dt * (1.0 + 1e-9) + 1e-9,
                    "pair {:?} changed {} > {}", pairs[p], (b - a).abs(), v * dt);
            }
            prev = now;
        }
    }
}

#[test]
fn adjacent_links_are_never_checked_and_zero_links_join_their_neighbours() {
    // Link 3 folded flat onto link 2: adjacent, free (link 1 is 0.5 away).
    let robot = wide_chain(&[1.0, 1.0, 0.5], &[0.2; 3], 0.0);
    let checker = CollisionChecker::new(robot, vec![], 0.0).unwrap();
    assert!(checker.is_free(&deg(&[0.0, 90.0, 180.0])));
    // Folded twice, link 3 lies on link 1: in self-collision.
    let robot = wide_chain(&[1.0, 1.0, 1.0], &[0.2; 3], 0.0);
    let checker = CollisionChecker::new(robot, vec![], 0.0).unwrap();
    let q = deg(&[0.0, 180.0, 180.0]);
    match checker.check(&q) {
        Err(Violation::SelfCollision(p)) => {
            assert_eq!((p.first, p.second), (0, 2));
            assert_eq!(p.distance, 0.0);
            assert!((p.required - 0.2).abs() < 1e-15);
        }
        other => panic!("{other:?}"),
    }
    // A zero-length link between two links makes them adjacent.
    let robot = wide_chain(&[1.0, 0.0, 1.0], &[0.2; 3], 0.0);
    let checker = CollisionChecker::new(robot, vec![], 0.0).unwrap();
    assert_eq!(checker.self_pair_count(), 0);
    assert!(checker.is_free(&deg(&[0.0, 90.0, 90.0])));
    // Off: links move in parallel planes.
    let off = wide_chain(&[1.0, 1.0, 1.0], &[0.2; 3], 0.0).without_self_collision();
    let checker = CollisionChecker::new(off, vec![], 0.0).unwrap();
    assert!(checker.is_free(&q));
    assert_eq!(checker.self_pair_count(), 0);
    assert!(checker.clearance(&q).nearest_pair.is_none());
}

#[test]
fn touching_is_a_self_collision() {
    let touching = planar_collision::LinkPair {
        first: 0,
        second: 2,
        distance: 1.0,
        required: 1.0,
    };
    assert!(touching.collides());
    assert!(
        !planar_collision::LinkPair {
            distance: 1.0 + 1e-15,
            ..touching
        }
        .collides()
    );
}

#[test]
fn pairs_must_be_strictly_apart_by_the_widths_and_self_distance() {
    // Link 3 turned back parallel to link 1, 1 apart (link 2 of length 1
    // at right angles): distance 1.
    let q = deg(&[0.0, 90.0, 90.0]);
    for (widths, gap, free) in [
        ([0.0; 3], 0.0, true),
        ([0.98, 0.0, 0.98], 0.0, true),
        ([1.02, 0.0, 1.02], 0.0, false),
        ([0.9, 0.0, 0.9], 0.12, false),
        ([0.8, 0.0, 0.9], 0.1, true),
    ] {
        let robot = wide_chain(&[1.0, 1.0, 1.0], &widths, gap);
        let checker = CollisionChecker::new(robot, vec![], 0.0).unwrap();
        assert_eq!(checker.is_free(&q), free, "{widths:?} {gap}");
        let c = checker.clearance(&q);
        let p = c.nearest_pair.unwrap();
        assert_eq!((p.first, p.second), (0, 2));
        assert!((p.distance - 1.0).abs() < 1e-12);
        assert_eq!(c.is_free(), free);
    }
}

#[test]
fn widths_keep_links_from_obstacles() {
    // A block 1 above a straight arm of width w: free while w / 2 + k <= 1.
    let block = poly(&[(0.5, 1.0), (1.5, 1.0), (1.5, 2.0), (0.5, 2.0)]);
    for (w, k, free) in [
        (1.8, 0.0, true),
        (2.0, 0.0, true),
        (2.2, 0.0, false),
        (1.6, 0.3, false),
    ] {
        let robot = wide_chain(&[2.0], &[w], 0.0).without_self_collision();
        let checker = CollisionChecker::new(robot, vec![block.clone()], k).unwrap();
        assert_eq!(checker.is_free(&[0.0]), free, "w {w} k {k}");
        let c = checker.clearance(&[0.0]);
        assert!((c.margin() - (1.0 - k - w / 2.0)).abs() < 1e-12, "{c:?}");
        assert_eq!(c.nearest_half_width, w / 2.0);
        // A sweep into the block stops where the capsule meets it.
        let sweep = checker.check_motion(&[-0.5], &[0.5]);
        assert!(!sweep.is_free());
    }
    // The sweep from below: the capsule's edge reaches the block first.
    let robot = wide_chain(&[2.0], &[1.0], 0.0).without_self_collision();
    let checker = CollisionChecker::new(robot, vec![block], 0.0).unwrap();
    match checker.check_motion(&[-0.5], &[0.5]) {
        MotionCheck::Blocked {
            t,
            cause: Blocking::Obstacle(p),
            ..
        } => {
            assert!(checker.is_free(&lerp(&[-0.5], &[0.5], t)));
            assert!((p.distance - 0.5).abs() < 1e-6, "{p:?}");
            assert!(!checker.is_free(&lerp(&[-0.5], &[0.5], t + 1e-6)));
        }
        other => panic!("{other:?}"),
    }
}

/// Link 3 swings down across link 1: the motion stops where the pair
/// first comes within the tolerance, and not before.
#[test]
fn motion_into_a_self_collision_is_blocked_where_it_starts() {
    let robot = wide_chain(&[1.0, 1.0, 1.5], &[0.02; 3], 0.0);
    let checker = CollisionChecker::new(robot, vec![], 0.0).unwrap();
    // Link 2 folded back over link 1; link 3 from pointing down-left past
    // the base to pointing straight down through link 1.
    let qa = deg(&[0.0, 150.0, 60.0]);
    let qb = deg(&[0.0, 150.0, 120.0]);
    assert!(checker.is_free(&qa) && !checker.is_free(&qb));
    let MotionCheck::Blocked {
        t,
        cause: Blocking::SelfCollision(p),
        ..
    } = checker.check_motion(&qa, &qb)
    else {
        panic!("link 3 crosses link 1");
    };
    assert_eq!((p.first, p.second), (0, 2));
    assert!(t > 0.0 && t < 1.0);
    assert!(checker.is_free(&lerp(&qa, &qb, t)));
    assert!(!checker.is_free(&lerp(&qa, &qb, t + 1e-6)));
    // Short of it, free.
    assert!(
        checker
            .check_motion(&qa, &lerp(&qa, &qb, 0.9 * t))
            .is_free()
    );
}

#[test]
fn robots_in_self_collision_everywhere_are_named() {
    // Links 1 and 3 are 2 wide with a link of 0.5 between them: they
    // always overlap.
    let robot = wide_chain(&[1.0, 0.5, 1.0, 1.0], &[2.0, 0.1, 2.0, 0.1], 0.0);
    let checker = CollisionChecker::new(robot.clone(), vec![], 0.0).unwrap();
    let p = checker.always_colliding_pair().unwrap();
    assert_eq!((p.first, p.second), (0, 2));
    assert_eq!(p.distance, 0.5);
    for q in robot.sample_seeded(3, 200) {
        assert!(!checker.is_free(&q));
    }
    let e = Scene::new(robot, vec![], 0.0, vec![0.0; 4], Goal::Q(vec![0.1; 4])).unwrap_err();
    assert!(
        matches!(
            e,
            SceneError::StartInSelfCollision {
                first: 1,
                second: 3,
                always: Some(_),
                ..
            }
        ),
        "{e:?}"
    );
    let text = e.to_string();
    assert!(
        text.contains("links 1 and 3 are in self-collision"),
        "{text}"
    );
    assert!(text.contains("at every configuration"), "{text}");
    // A pair apart somewhere is not named.
    let fine = wide_chain(&[1.0, 0.5, 1.0, 1.0], &[0.4, 0.1, 0.4, 0.1], 0.0);
    let checker = CollisionChecker::new(fine, vec![], 0.0).unwrap();
    assert!(checker.always_colliding_pair().is_none());
}

#[test]
fn start_in_self_collision_is_an_error_naming_the_links() {
    let robot = wide_chain(&[1.0, 1.0, 1.0, 1.0], &[0.1; 4], 0.0);
    let start = deg(&[0.0, 180.0, 180.0, 0.0]);
    let e = Scene::new(robot, vec![], 0.0, start, Goal::Q(vec![0.0; 4])).unwrap_err();
    assert_eq!(
        e,
        SceneError::StartInSelfCollision {
            first: 1,
            second: 3,
            distance: 0.0,
            required: 0.1,
            always: None
        }
    );
    assert_eq!(
        e.to_string(),
        "key `start.q`: links 1 and 3 are in self-collision (distance 0, they must be more than 0.1 apart)"
    );
}

/// Joints between the base and a pair do not change its distance: a motion
/// of the first joint alone never stops on the pairs, however close.
#[test]
fn joints_before_a_pair_do_not_move_it() {
    let robot = wide_chain(&[1.0, 0.3, 1.0], &[0.0; 3], 0.0);
    let checker = CollisionChecker::new(robot, vec![], 0.0).unwrap();
    // Link 3 folded back 0.3 from link 1, the whole arm turned a full turn.
    let qa = deg(&[-180.0, 90.0, 90.0]);
    let qb = deg(&[180.0, 90.0, 90.0]);
    assert!(checker.pair_motion_bound(&qa, &qb, 0, 2) < 1e-12);
    match checker.check_motion(&qa, &qb) {
        MotionCheck::Free { steps } => assert!(steps <= 3, "{steps}"),
        other => panic!("{other:?}"),
    }
}

/// The hierarchy measures far fewer pairs than brute force on the long
/// self-collision horns: per configuration check at free configurations
/// near the start, and per step of a motion check. (The figures are
/// printed: `cargo test -p planar-collision pair_evaluations --
/// --nocapture`.)
#[test]
fn pair_evaluations_on_the_horns_are_far_below_all_pairs() {
    use planar_collision::{take_box_tests, take_pair_evaluations};
    // A small deterministic generator (splitmix64) for the perturbations.
    let mut state = 7u64;
    let mut uniform = move || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        (z ^ (z >> 31)) as f64 / u64::MAX as f64
    };
    for name in ["horn-25-self", "horn-30-self", "horn-30-continuous"] {
        let scene = Scene::load(crate::common::scenes_dir().join(format!("{name}.toml"))).unwrap();
        let checker = scene.checker();
        let n = scene.robot().dof();
        let all = checker.self_pair_count();
        assert_eq!(all, (n - 1) * (n - 2) / 2);
        let start = scene.start().to_vec();
        let mut near = |spread: f64| -> Vec<f64> {
            start
                .iter()
                .map(|&v| v + spread * (2.0 * uniform() - 1.0))
                .collect()
        };
        // Configuration checks.
        let mut configs = 0u64;
        let (mut measured, mut boxes) = (0u64, 0u64);
        while configs < 200 {
            let q = near(0.05);
            take_pair_evaluations();
            take_box_tests();
            if checker.is_free(&q) {
                configs += 1;
                measured += take_pair_evaluations();
                boxes += take_box_tests();
            }
        }
        let per_check = measured as f64 / configs as f64;
        let boxes_per_check = boxes as f64 / configs as f64;
        // Motion checks between free configurations.
        let (mut motions, mut steps, mut motion_pairs, mut motion_boxes) = (0u64, 0u64, 0u64, 0u64);
        while motions < 50 {
            let (qa, qb) = (near(0.05), near(0.05));
            if !(checker.is_free(&qa) && checker.is_free(&qb)) {
                continue;
            }
            take_pair_evaluations();
            take_box_tests();
            let verdict = checker.check_motion(&qa, &qb);
            motion_pairs += take_pair_evaluations();
            motion_boxes += take_box_tests();
            motions += 1;
            steps += match verdict {
                MotionCheck::Free { steps } | MotionCheck::Blocked { steps, .. } => steps as u64,
            };
        }
        let per_motion = motion_pairs as f64 / motions as f64;
        let per_step = motion_pairs as f64 / steps as f64;
        let boxes_per_step = motion_boxes as f64 / steps as f64;
        eprintln!(
            "{name}: {n} links, {all} pairs (n^2/2 = {}); per configuration check: {per_check:.1} pair distances, {boxes_per_check:.1} box tests; per motion check: {per_motion:.1} pair distances, {:.1} box tests over {:.1} steps ({per_step:.2} and {boxes_per_step:.1} per step)",
            n * n / 2,
            motion_boxes as f64 / motions as f64,
            steps as f64 / motions as f64
        );
        // Brute force measures every pair, at every step.
        assert!(
            per_check + boxes_per_check < 0.5 * all as f64,
            "{name}: {per_check} + {boxes_per_check} of {all}"
        );
        assert!(
            per_step + boxes_per_step < 0.5 * all as f64,
            "{name}: {per_step} + {boxes_per_step} of {all}"
        );
    }
}
