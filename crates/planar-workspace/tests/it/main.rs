//! Integration tests of planar-workspace: witnesses re-checked by FK, and
//! Monte Carlo samples (independent seeds) inside the intervals of their own
//! rays.
#![allow(clippy::unwrap_used, missing_docs, unreachable_pub)]

use planar_geometry::{DVec2, wrap_angle};
use planar_kinematics::Robot;
use planar_workspace::{Interval, Options, Workspace, area, monte_carlo_radii};

fn config_robot(name: &str) -> Robot {
    Robot::load(format!(
        "{}/../../configs/robots/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn check_witnesses(robot: &Robot, alpha: f64, intervals: &[Interval], phi: Option<f64>) {
    let base = robot.base().translation;
    let mut previous = f64::NEG_INFINITY;
    for interval in intervals {
        assert!(interval.r[0] <= interval.r[1]);
        assert!(interval.r[0] > previous, "sorted and separated");
        previous = interval.r[1];
        for (r, q) in interval.r.iter().zip(&interval.witness) {
            assert!(robot.within_limits(q, 0.0));
            let end = robot.fk(q);
            let point = base + *r * DVec2::new(alpha.cos(), alpha.sin());
            assert!(
                end.translation.distance(point) <= 1e-6,
                "witness misses r = {r}"
            );
            if let Some(phi) = phi {
                assert!(wrap_angle(end.angle - phi).abs() <= 1e-6f64.to_radians());
            }
        }
    }
}

#[test]
fn samples_fall_inside_the_intervals_of_their_rays() {
    for name in ["paper-5dof", "planar-3r", "mixed-rprpr"] {
        let robot = config_robot(name);
        let ws = Workspace::new(&robot, None, Options::default());
        let mut misses = 0;
        let samples = monte_carlo_radii(&robot, 60, 777);
        for &(alpha, r) in &samples {
            let intervals = ws.ray(alpha);
            check_witnesses(&robot, alpha, &intervals, None);
            let inside = intervals
                .iter()
                .any(|i| r >= i.r[0] - 1e-6 && r <= i.r[1] + 1e-6);
            if !inside {
                misses += 1;
            }
        }
        assert_eq!(misses, 0, "{name}: samples outside every interval");
    }
}

#[test]
fn stretched_arm_and_area() {
    let robot = config_robot("paper-5dof");
    let ws = Workspace::new(&robot, None, Options::default());
    let rays: Vec<Vec<Interval>> = (0..36)
        .map(|k| ws.ray((k as f64 * 10.0).to_radians()))
        .collect();
    // Straight ahead the arm reaches its full 135 cm.
    assert!((rays[0].last().unwrap().r[1] - 135.0).abs() < 1e-6);
    // Joint 1 turns +-70 and the rest fold back: behind the base nothing.
    assert!(rays[18].is_empty() || rays[18][0].r[1] < 135.0);
    let a = area(&rays);
    assert!(a > 0.0 && a < std::f64::consts::PI * 135.0 * 135.0);
}

#[test]
fn constant_orientation_witnesses_hold_the_orientation() {
    let robot = config_robot("planar-3r");
    let phi = 30f64.to_radians();
    let ws = Workspace::new(&robot, Some(phi), Options::default());
    for k in 0..12 {
        let alpha = (k as f64 * 30.0).to_radians();
        let intervals = ws.ray(alpha);
        check_witnesses(&robot, alpha, &intervals, Some(phi));
    }
}
