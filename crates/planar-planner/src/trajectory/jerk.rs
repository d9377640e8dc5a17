//! Jerk limits: a trajectory slowed down uniformly until the
//! finite-difference jerk of its samples meets every joint's `max_jerk`.

use planar_kinematics::Robot;

use super::Trajectory;
use super::samples::waypoint_samples;
use crate::timing::{Waypoint, equal_steps, third_difference};

/// How many times [`jerk_scale`] slows a trajectory down before it gives up.
pub(super) const JERK_ROUNDS: usize = 64;

/// Why [`jerk_scale`] could not meet the jerk limits.
pub(super) enum JerkFailure {
    /// Slowed down, the motion needs more waypoints than a plan may have.
    TooLong,
    /// Still over a limit after [`JERK_ROUNDS`] slow-downs.
    NotMet,
}

/// Slows `trajectory` down uniformly until the finite-difference jerk of
/// its samples (over four waypoints at equal steps) meets every joint's
/// `max_jerk` (scaled by `safety`).
pub(super) fn jerk_scale(
    robot: &Robot,
    trajectory: &mut Trajectory,
    dt_max: f64,
    safety: f64,
) -> Result<(), JerkFailure> {
    let jerk: Vec<(usize, f64)> = robot
        .joints()
        .iter()
        .enumerate()
        .filter_map(|(i, j)| j.max_jerk().map(|l| (i, safety * l)))
        .collect();
    if jerk.is_empty() {
        return Ok(());
    }
    for round in 0..JERK_ROUNDS {
        if !trajectory.set_sampling(dt_max) {
            return Err(JerkFailure::TooLong);
        }
        let samples: Vec<Waypoint> = waypoint_samples(trajectory)
            .into_iter()
            .map(|s| s.0)
            .collect();
        let mut worst: f64 = 0.0;
        for w in samples.windows(4) {
            let Some(dt) = equal_steps(w) else { continue };
            for &(i, limit) in &jerk {
                let j = third_difference(w, i) / (dt * dt * dt);
                worst = worst.max(j.abs() / limit);
            }
        }
        if worst <= 1.0 {
            return Ok(());
        }
        // Jerk of the steps falls with the square of the slow-down (the
        // acceleration jumps shrink, the steps stay near dt_max); after a
        // few rounds, as fast as it may fall (with the first power).
        let factor = if round < 8 { worst.sqrt() } else { worst };
        trajectory.scale *= factor * 1.01;
    }
    Err(JerkFailure::NotMet)
}
