#![allow(missing_docs, clippy::unwrap_used)]
use planar_ik_projection::boundary::BoundaryCurves;
use planar_kinematics::Robot;
fn main() {
    let robot = Robot::load(std::env::args().nth(1).unwrap()).unwrap();
    let n = robot.dof();
    for t in 1..=n {
        let sub = Robot::new("s", robot.base(), robot.joints()[..t].to_vec()).unwrap();
        let t0 = std::time::Instant::now();
        let c = BoundaryCurves::new(&sub);
        println!(
            "t={t} families {} tails {} work {} ({:?})",
            c.len(),
            1usize << (n - 1 - t.min(n - 1)),
            c.len() << (n - 1 - t.min(n - 1)),
            t0.elapsed()
        );
    }
}
