#![allow(missing_docs, clippy::unwrap_used)]
//! Size of the boundary enumeration per robot:
//! `cargo run --release -p planar-workspace --example families ROBOT...`.

use planar_geometry::DVec2;
use planar_kinematics::Robot;
use planar_workspace::BoundaryCurves;

fn main() {
    for path in std::env::args().skip(1) {
        let robot = Robot::load(&path).unwrap();
        let t = std::time::Instant::now();
        let curves = BoundaryCurves::new(&robot);
        let built = t.elapsed();
        let base = robot.base().translation;
        let t = std::time::Instant::now();
        let mut total = 0;
        for k in 0..36 {
            let a = (k as f64 * 10.0).to_radians();
            total += curves
                .on_ray(&robot, base, DVec2::new(a.cos(), a.sin()))
                .len();
        }
        println!(
            "{}: {} families (complete {}), built in {built:?}; {:.1} candidates per ray, {:?} per ray",
            robot.name(),
            curves.len(),
            curves.is_complete(),
            total as f64 / 36.0,
            t.elapsed() / 36
        );
    }
}
