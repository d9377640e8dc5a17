//! The exact method must not depend on the scale: arms whose links differ
//! by factors up to 1e6 (issue 24, item 4), and random robots at overall
//! scales from 1e-6 to 1e6. Every witness is checked by FK to the output
//! contract (min(1e-6, 1e-8 of the reach)), every independently sampled
//! reachable point must lie in an interval of its own ray (to 1e-10 of the
//! reach), and no radius may pass the maximum reach.

use planar_geometry::{DVec2, Transform2};
use planar_kinematics::{Joint, Robot};
use planar_workspace::{Interval, Workspace, WorkspaceOptions};

/// Checks the witnesses of one ray to the output contract and that no
/// radius lies beyond the maximum reach by more than that tolerance: the
/// number of failures.
fn bad_witnesses(robot: &Robot, alpha: f64, intervals: &[Interval]) -> usize {
    let base = robot.base().translation;
    let reach = robot.max_reach();
    let tol = 1e-6f64.min(1e-8 * reach);
    let u = DVec2::from_angle(alpha);
    let mut bad = 0;
    let mut previous = f64::NEG_INFINITY;
    for interval in intervals {
        if interval.r[0] > interval.r[1] || interval.r[0] <= previous {
            bad += 1;
        }
        previous = interval.r[1];
        for (r, q) in interval.r.iter().zip(&interval.witness) {
            let e = robot.fk(q).translation;
            if !robot.within_limits(q, 0.0) || e.distance(base + *r * u) > tol || *r > reach + tol {
                bad += 1;
            }
        }
    }
    bad
}

/// Whether radius `r` lies in one of `intervals`, to `tol`.
fn covered(intervals: &[Interval], r: f64, tol: f64) -> bool {
    intervals
        .iter()
        .any(|i| r >= i.r[0] - tol && r <= i.r[1] + tol)
}

/// An all-revolute arm on the identity base, limits +-170 degrees.
fn arm(links: &[f64]) -> Robot {
    let joints = links
        .iter()
        .map(|&l| Joint::revolute_deg(l, [-170.0, 170.0]).unwrap())
        .collect();
    Robot::new("ratio", Transform2::IDENTITY, joints).unwrap()
}

/// The polar angle and radius of FK(`q_deg`) (degrees): a reachable point
/// exactly on its own ray.
fn polar(robot: &Robot, q_deg: &[f64]) -> (f64, f64) {
    let q: Vec<f64> = q_deg.iter().map(|d| d.to_radians()).collect();
    let v = robot.fk(&q).translation - robot.base().translation;
    (v.y.atan2(v.x), v.length())
}

/// Links 1000, 1, 0.001: on the ray through the folded corner
/// q = (-170, -170, 0) the corner (r = 999.0142) was lost, leaving the
/// single point 1000.9857; the mirror ray was right.
#[test]
fn links_1000_1_0001_keep_the_folded_corner() {
    let robot = arm(&[1000.0, 1.0, 0.001]);
    let ws = Workspace::new(&robot, None, WorkspaceOptions::default());
    assert!(ws.is_exact());
    let (alpha, r) = polar(&robot, &[-170.0, -170.0, 0.0]);
    for (alpha, r) in [(alpha, r), (-alpha, r)] {
        let intervals = ws.ray(alpha);
        assert_eq!(bad_witnesses(&robot, alpha, &intervals), 0);
        assert!(
            covered(&intervals, r, 1e-10 * robot.max_reach()),
            "r = {r} outside {:?}",
            intervals.iter().map(|i| i.r).collect::<Vec<_>>()
        );
        assert_eq!(intervals.len(), 1);
        assert!((intervals[0].r[1] - 1_000.985_747).abs() < 1e-5);
    }
    // The ray, as printed.
    let alpha = 189.990_030_915_643_16f64.to_radians();
    let intervals = ws.ray(alpha);
    assert_eq!(bad_witnesses(&robot, alpha, &intervals), 0);
    assert!(intervals.len() == 1 && (intervals[0].r[0] - 999.014_22).abs() < 1e-5);
}

/// Links 1e6, 1, 1e-6: rays almost tangent to the arc of the last two
/// links about the elbow were empty, witnesses were off by up to 1.9e-4
/// and the 190 degree ray claimed a radius beyond the maximum reach.
#[test]
fn links_1e6_1_1e_6_have_exact_witnesses() {
    let robot = arm(&[1e6, 1.0, 1e-6]);
    let ws = Workspace::new(&robot, None, WorkspaceOptions::default());
    assert!(ws.is_exact());
    let (alpha, r) = polar(&robot, &[-170.0, -89.720_832_399_713_27, 170.0]);
    let intervals = ws.ray(alpha);
    assert_eq!(bad_witnesses(&robot, alpha, &intervals), 0);
    assert!(
        covered(&intervals, r, 1e-10 * robot.max_reach()),
        "r = {r} outside {:?}",
        intervals.iter().map(|i| i.r).collect::<Vec<_>>()
    );
    // Rays through the region where the elbow's arc leaves joint 1's range
    // (170 to 190 degrees), densely, and a full turn.
    let mut bad = 0;
    for k in 0..=400 {
        let alpha = (170.0 + 20.0 * k as f64 / 400.0f64).to_radians();
        bad += bad_witnesses(&robot, alpha, &ws.ray(alpha));
    }
    for k in 0..360 {
        let alpha = (k as f64 + 0.37f64).to_radians();
        bad += bad_witnesses(&robot, alpha, &ws.ray(alpha));
    }
    assert_eq!(bad, 0);
}

/// Links 1e-6, 1, 1e6: the first link was taken for a piece of length
/// zero, and the stretched arm's 1000001.000001 came out 2e-6 short.
#[test]
fn links_1e_6_1_1e6_reach_their_full_length() {
    let robot = arm(&[1e-6, 1.0, 1e6]);
    let ws = Workspace::new(&robot, None, WorkspaceOptions::default());
    assert!(ws.is_exact());
    let intervals = ws.ray(0.0);
    assert_eq!(bad_witnesses(&robot, 0.0, &intervals), 0);
    let reach = robot.max_reach();
    let last = intervals.last().unwrap().r[1];
    assert!((last - reach).abs() <= 1e-6, "{last} vs {reach}");
}

/// The gap tests (the IK) do not depend on the file's units: an R-R-P arm
/// of links 2.5e-10 and 7.7e-6 and a slide to 7.9e-6, at a fixed
/// orientation, is a band 2e-11 wide that a ray crosses at a grazing
/// angle. At this size the IK could not solve the middle of the crossing
/// and the ray was reported as its two ends; the same arm 1e5 times
/// larger was right. The IK now runs on the arm scaled to a reach near 1.
#[test]
fn gap_tests_do_not_depend_on_the_units() {
    let rrp = |s: f64| {
        Robot::new(
            "rrp",
            Transform2::IDENTITY,
            vec![
                Joint::revolute(
                    s * 2.458_873_346_235_977e-10,
                    [1.288_031_966_469_288_3, 1.375_298_429_069_005],
                )
                .unwrap(),
                Joint::revolute(s * 7.655_958_745_015_19e-6, [0.0, 5.141_589_546_490_616]).unwrap(),
                Joint::prismatic(
                    0.0,
                    [s * 2.905_098_616_022_868e-7, s * 7.946_468_606_617_477e-6],
                )
                .unwrap(),
            ],
        )
        .unwrap()
    };
    let (phi, alpha) = (-2.631_917_231_124_229, -2.631_933_823_409_971_4);
    for s in [1.0, 1e5, 1e-5, 1e10] {
        let robot = rrp(s);
        let ws = Workspace::new(&robot, Some(phi), WorkspaceOptions::default());
        let intervals = ws.ray(alpha);
        assert_eq!(bad_witnesses(&robot, alpha, &intervals), 0);
        let got: Vec<[f64; 2]> = intervals.iter().map(|i| [i.r[0] / s, i.r[1] / s]).collect();
        assert_eq!(got.len(), 1, "scale {s}: {got:?}");
        assert!(
            (got[0][0] - 1.040_483_435_75e-5).abs() < 1e-15,
            "scale {s}: {got:?}"
        );
        assert!(
            (got[0][1] - 1.128_494_392_95e-5).abs() < 1e-15,
            "scale {s}: {got:?}"
        );
    }
}

mod random_scales {
    use super::*;
    use planar_workspace::monte_carlo_radii;
    use proptest::prelude::*;

    /// A length of `scale` times 10^-e, e in [0, 6]: link ratios up to 1e6.
    fn length(scale: f64) -> impl Strategy<Value = f64> {
        (0.0f64..6.0).prop_map(move |e| scale * 10f64.powf(-e))
    }

    /// A joint at `scale`: revolute (a link of zero one time in ten) or
    /// prismatic, with wide or narrow limits.
    fn joint(scale: f64) -> impl Strategy<Value = Joint> {
        prop_oneof![
            4 => (
                prop_oneof![1 => Just(0.0), 9 => length(scale)],
                -180.0f64..150.0,
                5.0f64..300.0
            )
                .prop_map(|(link, lo, w)| Joint::revolute_deg(link, [lo, (lo + w).min(360.0)]).unwrap()),
            1 => (-90.0f64..90.0, length(scale), length(scale))
                .prop_map(|(a, lo, w)| Joint::prismatic_deg(a, [lo, lo + w]).unwrap()),
        ]
    }

    /// Random robots of 2 to 5 joints at an overall scale 10^k, k in
    /// [-6, 6], their links in ratios up to 1e6, on a base up to 20 times
    /// their reach from the origin.
    fn robot() -> impl Strategy<Value = Robot> {
        (-6.0f64..6.0).prop_flat_map(|k| {
            let scale = 10f64.powf(k);
            (
                prop::collection::vec(joint(scale), 2..=5),
                -3.0f64..3.0,
                -20.0f64..20.0,
                -20.0f64..20.0,
            )
                .prop_map(move |(joints, a, x, y)| {
                    let reach = Robot::new("random", Transform2::IDENTITY, joints.clone())
                        .unwrap()
                        .max_reach();
                    let base = Transform2::new(a, reach * DVec2::new(x, y));
                    Robot::new("random", base, joints).unwrap()
                })
        })
    }

    use planar_kinematics::proptest_cases as cases;

    proptest! {
        // PROPTEST_CASES overrides the count for a deep run.
        #![proptest_config(ProptestConfig { cases: cases(24), ..ProptestConfig::default() })]

        /// Scale-free checks of the exact method: every witness meets its
        /// radius to the output tolerance, no radius passes the maximum
        /// reach, and every sampled reachable point (FK of a uniform joint
        /// vector, an independent seed) lies in an interval of its own ray
        /// to 1e-9 of the reach.
        #[test]
        fn workspace_checks_hold_at_every_scale(robot in robot(), seed in 0u64..1000) {
            let ws = Workspace::new(&robot, None, WorkspaceOptions::default());
            let reach = robot.max_reach();
            for (alpha, r) in monte_carlo_radii(&robot, 24, seed) {
                let intervals = ws.ray(alpha);
                prop_assert_eq!(bad_witnesses(&robot, alpha, &intervals), 0,
                    "alpha {} {:?}", alpha, intervals);
                prop_assert!(
                    covered(&intervals, r, 1e-9 * reach),
                    "alpha {alpha}: r = {r} outside {:?}",
                    intervals.iter().map(|i| i.r).collect::<Vec<_>>()
                );
            }
        }

        /// The same at a fixed orientation (the reduction to the
        /// sub-chains' curves), with the witnesses' orientation checked.
        /// Samples are covered to 1e-8 of the reach (the default tolerance
        /// of a robot under 100 units): a workspace at one orientation is
        /// often a segment nearly radial from the base (a slide, then a link
        /// 1e-6 of it), which a ray meets at an angle of 1e-6 or so, and
        /// along such a ray the sample's own rounding across it (1e-16 of
        /// the reach) moves the crossing by 1e-16 / 1e-6 of the reach.
        #[test]
        fn oriented_checks_hold_at_every_scale(
            robot in robot(),
            phi in -3.1f64..3.1,
            seed in 0u64..1000,
        ) {
            let ws = Workspace::new(&robot, Some(phi), WorkspaceOptions::default());
            let reach = robot.max_reach();
            for (alpha, r) in crate::oriented::oriented_samples(&robot, phi, 16, seed) {
                let intervals = ws.ray(alpha);
                prop_assert_eq!(bad_witnesses(&robot, alpha, &intervals), 0,
                    "alpha {} {:?}", alpha, intervals);
                for q in intervals.iter().flat_map(|i| &i.witness) {
                    let turn = planar_geometry::wrap_angle(robot.fk(q).angle - phi);
                    prop_assert!(turn.abs() <= 1e-6f64.to_radians(), "orientation off by {turn}");
                }
                prop_assert!(
                    covered(&intervals, r, 1e-8 * reach),
                    "alpha {alpha}: r = {r} outside {:?}",
                    intervals.iter().map(|i| i.r).collect::<Vec<_>>()
                );
            }
        }
    }
}
