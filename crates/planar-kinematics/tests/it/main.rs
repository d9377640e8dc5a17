//! Integration tests of planar-kinematics: one test binary (fast to link).
#![allow(clippy::unwrap_used, missing_docs, unreachable_pub)]

mod fk;
mod load_errors;
mod serde;
mod snapshots;

#[test]
fn random_robots_are_valid_and_reproducible() {
    use planar_kinematics::{random_robot, seeded_rng};
    let mut a = seeded_rng(5);
    let mut b = seeded_rng(5);
    for _ in 0..200 {
        let robot = random_robot(&mut a, 2..=8).unwrap();
        assert!((2..=8).contains(&robot.dof()));
        assert_eq!(robot, random_robot(&mut b, 2..=8).unwrap());
        let q = robot.mid_configuration();
        assert!(robot.within_limits(&q, 0.0));
    }
}
