//! An independent re-check of a plan, as an outside checker would do it:
//! the waypoints as docs/formats.md defines them (q linear between them,
//! finite differences), and the continuous trajectory they sample
//! (`Plan::trajectory`), read with `at(t)` between the waypoints.

use planar_collision::{Goal, Scene};
use planar_kinematics::Target;
use planar_planner::{Plan, TrajectoryState, timing};

/// Points per interval between consecutive waypoints at which the
/// straight motion between them and the trajectory itself are checked
/// (with the reference distances): `PLANAR_RECHECK_SAMPLES`, or 2 (the
/// interval's thirds; waypoints are at most 10 ms apart). `.ci/run` sets 40
/// for its deep run.
fn dense() -> usize {
    std::env::var("PLANAR_RECHECK_SAMPLES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2)
}

/// Asserts that no link of `q` is within the safety distance `k` of an
/// obstacle (the reference distances), nor outside the limits.
fn assert_free(scene: &Scene, q: &[f64], what: &str, t: f64) {
    let k = scene.safety_distance();
    assert!(
        scene.robot().within_limits(q, 1e-12),
        "{what}: limits at {q:?}, t = {t}"
    );
    for (l, row) in scene.checker().distance_table(q).iter().enumerate() {
        for (o, &d) in row.iter().enumerate() {
            assert!(
                d >= k - 1e-9,
                "{what}: link {l} within {d} of obstacle {o} (k = {k}) at t = {t}"
            );
        }
    }
}

/// Re-checks `plan` in `scene`; panics with the reason on any violation.
pub fn recheck(scene: &Scene, plan: &Plan) {
    let robot = scene.robot();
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
    // Monotone time; collisions and limits at every waypoint, and densely
    // (reference distances) on the straight motion between two and on the
    // trajectory itself, whose velocities and accelerations keep the
    // limits there too.
    let trajectory = &plan.trajectory;
    let timing::JointRates {
        velocity: vmax,
        acceleration: amax,
    } = timing::limits(robot);
    let dense = dense();
    let mut state = TrajectoryState::default();
    let mut chord = vec![0.0; robot.dof()];
    for (i, p) in w.iter().enumerate() {
        // The waypoints sample the trajectory.
        trajectory.at_into(p.t, &mut state);
        let scale = p.q.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        let trajectory_at = state.q.iter().zip(&state.qd);
        for (j, ((q, qd), (a, v))) in p.q.iter().zip(&p.qd).zip(trajectory_at).enumerate() {
            assert!(
                (a - q).abs() <= 1e-9 * scale,
                "waypoint {i}: q[{j}] {q} but the trajectory has {a} at t = {}",
                p.t
            );
            assert!(
                (v - qd).abs() <= 1e-9 * vmax[j].max(1.0),
                "waypoint {i}: qd[{j}] {qd} but the trajectory has {v} at t = {}",
                p.t
            );
        }
        assert_free(scene, &p.q, "waypoint", p.t);
        let Some(next) = w.get(i + 1) else { break };
        assert!(next.t >= p.t, "time goes back after waypoint {i}");
        for s in 1..=dense {
            let u = s as f64 / (dense + 1) as f64;
            for ((c, a), b) in chord.iter_mut().zip(&p.q).zip(&next.q) {
                *c = a + u * (b - a);
            }
            assert_free(scene, &chord, "between waypoints", p.t);
            let t = p.t + u * (next.t - p.t);
            trajectory.at_into(t, &mut state);
            assert_free(scene, &state.q, "the trajectory", t);
            for (j, (v, a)) in state.qd.iter().zip(&state.qdd).enumerate() {
                assert!(
                    v.abs() <= vmax[j] * (1.0 + 1e-9),
                    "the trajectory: joint {j} velocity {v} at t = {t}"
                );
                assert!(
                    a.abs() <= amax[j] * (1.0 + 1e-6),
                    "the trajectory: joint {j} acceleration {a} at t = {t}"
                );
            }
        }
    }
    // The trajectory ends where the waypoints do, at rest.
    let end = trajectory.at(trajectory.duration());
    assert_eq!(end.q, w[w.len() - 1].q, "the trajectory's end");
    assert!(end.qd.iter().all(|&v| v == 0.0), "at rest at the end");
    // Velocities and accelerations by finite differences.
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
