//! The `k` peer's mapping: for every robot in `configs/robots/`, the k chain's
//! forward kinematics equals ours at random joint vectors (inside and outside
//! the limits), and every answer the k peer returns passes `Prepared::verify`.

use k::{UnitQuaternion, Vector3};
use planar_benches::k_peer::{KPeer, k_chain, k_end_pose};
use planar_benches::{Peer, Prepared, all_robots, targets};
use planar_geometry::wrap_angle;

#[test]
fn k_chain_fk_matches_ours() {
    let robots = all_robots();
    assert!(!robots.is_empty(), "no robots in configs/robots");
    for robot in robots {
        let arm = k_chain(&robot);
        assert_eq!(arm.dof(), robot.dof(), "{}: dof", robot.name());
        // Limits carried over, in our units.
        for (kj, j) in arm.iter_joints().zip(robot.joints()) {
            let limits = kj.limits.expect("k joint has limits");
            assert_eq!(
                (limits.min, limits.max),
                (j.min(), j.max()),
                "{}",
                robot.name()
            );
        }
        let mut qs = robot.sample_seeded(3, 200);
        // Beyond the limits too (unchecked, three times as far from the
        // midpoint), so the mapping is tested on its own.
        let mid = robot.mid_configuration();
        let wide: Vec<Vec<f64>> = robot
            .sample_seeded(4, 100)
            .iter()
            .map(|q| q.iter().zip(&mid).map(|(v, m)| m + 3.0 * (v - m)).collect())
            .collect();
        qs.extend(wide);
        for q in &qs {
            arm.set_joint_positions_unchecked(q);
            let ours = robot.fk(q);
            // Both of k's FK routes: the end transform and update_transforms.
            let from_update = *arm.update_transforms().last().expect("nodes");
            for end in [arm.end_transform(), from_update] {
                let t = end.translation.vector;
                let scale = robot.max_reach().max(1.0);
                assert!(
                    (t.x - ours.translation.x).abs() <= 1e-9 * scale
                        && (t.y - ours.translation.y).abs() <= 1e-9 * scale
                        && t.z.abs() <= 1e-9 * scale,
                    "{}: position at q = {q:?}: k {t:?}, ours {:?}",
                    robot.name(),
                    ours.translation
                );
                let expected = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), ours.angle);
                assert!(
                    end.rotation.angle_to(&expected) <= 1e-9,
                    "{}: rotation at q = {q:?}",
                    robot.name()
                );
            }
            let (x, y, yaw) = k_end_pose(&arm);
            assert!(
                (x - ours.translation.x).abs() <= 1e-9 * robot.max_reach().max(1.0)
                    && (y - ours.translation.y).abs() <= 1e-9 * robot.max_reach().max(1.0)
                    && wrap_angle(yaw - ours.angle).abs() <= 1e-9,
                "{}: end pose at q = {q:?}",
                robot.name()
            );
            assert_eq!(arm.joint_positions(), *q, "positions are our units");
        }
    }
}

#[test]
fn k_answers_pass_verify() {
    for robot in all_robots() {
        let prepared = Prepared::new(&robot, Peer::K);
        // k's own answers, unfiltered: the first start k reports converged.
        let raw = KPeer::new(&robot);
        for pose in [true, false] {
            let ts = targets(&robot, pose, 50);
            let mut solved = 0;
            for t in &ts {
                if let Some(q) = prepared.solve(t) {
                    assert!(
                        prepared.verify(t, &q),
                        "{}: k answer {q:?} fails verify for {t:?}",
                        robot.name()
                    );
                    solved += 1;
                }
                // A position-only solve of a pose target (robots of < 3
                // joints) may miss the orientation; only `verify` filters it.
                if pose && robot.dof() < 3 {
                    continue;
                }
                if let Some(q) = raw.solve(t, |_| true) {
                    assert!(
                        prepared.verify(t, &q),
                        "{}: k converged to {q:?}, which fails verify for {t:?}",
                        robot.name()
                    );
                }
            }
            eprintln!(
                "{} {}: k solved {solved}/50",
                robot.name(),
                if pose { "pose" } else { "position" }
            );
            // The targets are reachable (FK of within-limit vectors): k must
            // find some, or the mapping (or the conversion back) is wrong.
            assert!(solved > 0, "{}: k solved none", robot.name());
        }
    }
}
