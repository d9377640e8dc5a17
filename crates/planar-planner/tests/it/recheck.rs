//! An independent re-check of a plan, as an outside checker would do it.

use planar_collision::{Goal, Scene};
use planar_kinematics::Target;
use planar_planner::{Plan, timing};

/// Samples per motion between consecutive waypoints.
const DENSE: usize = 40;

/// Re-checks `plan` in `scene`; panics with the reason on any violation.
pub fn recheck(scene: &Scene, plan: &Plan) {
    let robot = scene.robot();
    let checker = scene.checker();
    let k = scene.safety_distance();
    let w = &plan.waypoints;
    assert!(!w.is_empty(), "no waypoints");
    assert_eq!(w[0].t, 0.0);
    assert_eq!(
        w[0].q.as_slice(),
        scene.start(),
        "first waypoint is the start"
    );
    // The goal, by FK.
    let last = &w[w.len() - 1].q;
    let end = robot.fk(last);
    match scene.goal() {
        Goal::Target(Target::Pose { position, phi }) => {
            assert!(end.translation.distance(*position) <= 1e-6, "goal position");
            let d = planar_geometry::wrap_angle(end.angle - phi).abs();
            assert!(d.to_degrees() <= 1e-6, "goal orientation off by {d}");
        }
        Goal::Target(Target::Position(p)) => {
            assert!(end.translation.distance(*p) <= 1e-6, "goal position")
        }
        Goal::Q(q) => {
            // A continuous joint's goal value is met modulo 2 pi.
            for ((a, b), joint) in last.iter().zip(q).zip(robot.joints()) {
                let d = if joint.is_continuous() {
                    planar_geometry::wrap_angle(a - b)
                } else {
                    a - b
                };
                assert!(d.abs() <= 1e-9, "goal q: {a} for {b}");
            }
        }
    }
    // Limits, collisions densely (reference distances), monotone time.
    for pair in w.windows(2) {
        assert!(pair[1].t >= pair[0].t, "time goes back");
        for s in 0..=DENSE {
            let u = s as f64 / DENSE as f64;
            let q: Vec<f64> = pair[0]
                .q
                .iter()
                .zip(&pair[1].q)
                .map(|(a, b)| a + u * (b - a))
                .collect();
            assert!(robot.within_limits(&q, 1e-12), "limits at {q:?}");
            for (l, row) in checker.distance_table(&q).iter().enumerate() {
                for (o, &d) in row.iter().enumerate() {
                    assert!(
                        d >= k - 1e-9,
                        "link {l} within {d} of obstacle {o} (k = {k}) at t = {}",
                        pair[0].t
                    );
                }
            }
        }
    }
    // Velocities and accelerations by finite differences.
    let timing::JointRates {
        velocity: vmax,
        acceleration: amax,
    } = timing::limits(robot);
    let n = robot.dof();
    let mut velocities: Vec<(f64, Vec<f64>)> = Vec::new();
    for pair in w.windows(2) {
        let dt = pair[1].t - pair[0].t;
        let dq: Vec<f64> = (0..n).map(|i| pair[1].q[i] - pair[0].q[i]).collect();
        if dt == 0.0 {
            assert!(dq.iter().all(|&d| d == 0.0), "a jump in zero time");
            continue;
        }
        let v: Vec<f64> = dq.iter().map(|d| d / dt).collect();
        for i in 0..n {
            assert!(
                v[i].abs() <= vmax[i] * (1.0 + 1e-9),
                "joint {i} velocity {}",
                v[i]
            );
        }
        velocities.push((dt, v));
    }
    // At rest before the first and after the last interval.
    let rest = vec![0.0; n];
    let first_dt = velocities.first().map_or(1.0, |v| v.0);
    let last_dt = velocities.last().map_or(1.0, |v| v.0);
    let mut seq = vec![(first_dt, rest.clone())];
    seq.extend(velocities);
    seq.push((last_dt, rest));
    for pair in seq.windows(2) {
        let (dt0, v0) = &pair[0];
        let (dt1, v1) = &pair[1];
        for i in 0..n {
            let dv = (v1[i] - v0[i]).abs();
            for dt in [*dt0, *dt1, 0.5 * (dt0 + dt1)] {
                assert!(
                    dv / dt <= amax[i] * (1.0 + 1e-9),
                    "joint {i} acceleration {} > {}",
                    dv / dt,
                    amax[i]
                );
            }
        }
    }
}
