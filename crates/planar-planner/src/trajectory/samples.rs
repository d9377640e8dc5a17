//! Sampling a trajectory: the waypoints of a plan (equal steps of at most
//! [`Timing::dt`](crate::Timing::dt) per section, a rest at each stop, the
//! ends exact), and [`Trajectory::sample`], the states at a fixed rate a
//! controller reads.

use std::iter::FusedIterator;

use super::{Trajectory, TrajectoryState};
use crate::timing::{Waypoint, max_waypoints};

impl Trajectory {
    /// Fixes the sampling: equal steps of at most `dt_max` per section, and
    /// at each stop a rest as long as the longer neighbouring step. `false`,
    /// with nothing changed, where that takes more waypoints than a plan
    /// may have ([`max_waypoints`]).
    pub(super) fn set_sampling(&mut self, dt_max: f64) -> bool {
        let limit = max_waypoints(self.dof) as f64;
        let mut total = 0.0;
        let mut steps = Vec::with_capacity(self.sections.len());
        for (_, p) in &self.sections {
            let duration = self.scale * p.duration();
            let count = (duration / dt_max).ceil().max(1.0);
            // A section's samples: its start, then one per step.
            total += count + 1.0;
            if crate::timing::exceeds(total, limit) {
                return false;
            }
            steps.push((count as usize, duration / count));
        }
        self.steps = steps;
        self.dwells = self.steps.windows(2).map(|w| w[0].1.max(w[1].1)).collect();
        true
    }
}

/// The waypoints of `trajectory` (see [`Trajectory::set_sampling`]), each
/// with the section and piece it lies on.
pub(super) fn waypoint_samples(trajectory: &Trajectory) -> Vec<(Waypoint, usize, usize)> {
    let mut out = Vec::new();
    let mut t0 = 0.0;
    let n = trajectory.dof;
    let (mut q, mut d1, mut d2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for (si, ((section, profile), &(count, dt))) in trajectory
        .sections
        .iter()
        .zip(&trajectory.steps)
        .enumerate()
    {
        if si > 0 {
            t0 += trajectory.dwells[si - 1];
        }
        for k in 0..=count {
            let t = k as f64 * dt;
            let (s, sd, _) = profile.at((t / trajectory.scale).min(profile.duration()));
            let (piece, u) = section.locate(s);
            section.eval_at(piece, u, &mut q, &mut d1, &mut d2);
            let exact = match k {
                // The section's start exactly (the start, or a stop).
                0 => section.start(),
                // The section's end exactly (the goal, or a stop).
                _ if k == count => section.end(),
                _ => None,
            };
            if let Some(exact) = exact {
                q.copy_from_slice(exact);
            }
            let qd = if k == 0 || k == count {
                vec![0.0; n]
            } else {
                d1.iter().map(|d| d * sd / trajectory.scale).collect()
            };
            out.push((
                Waypoint {
                    t: t0 + t,
                    q: q.clone(),
                    qd,
                },
                si,
                piece,
            ));
        }
        t0 += count as f64 * dt;
    }
    out
}

impl Trajectory {
    /// The states at times 0, `dt`, 2 `dt`, ... up to the duration, and one
    /// at the duration itself (the goal, exactly, at rest) where the last
    /// step falls short of it: `ceil(duration / dt) + 1` samples, each
    /// `(t, state)` with t in seconds and the state as [`Trajectory::at`]
    /// gives it (internal units). A trajectory of duration 0 (a plan whose
    /// start meets the goal) has one sample, the start. Each sample is
    /// computed when the iterator reaches it; for a loop that keeps one
    /// state buffer, call [`Trajectory::at_into`] at the times instead.
    ///
    /// # Panics
    /// Where `dt` is not a finite number of seconds above 0 (as
    /// [`Iterator::step_by`] panics on a step of 0).
    pub fn sample(&self, dt: f64) -> Samples<'_> {
        assert!(
            dt.is_finite() && dt > 0.0,
            "Trajectory::sample: the step must be finite and above 0 s, not {dt}"
        );
        let duration = self.duration();
        // The first step that reaches the duration (the last sample is the
        // duration itself), guarded against the rounding of the quotient.
        let ratio = (duration / dt).ceil();
        let mut last = if ratio >= (usize::MAX - 1) as f64 {
            usize::MAX - 1
        } else {
            ratio as usize
        };
        if last > 0 && (last - 1) as f64 * dt >= duration {
            last -= 1;
        }
        Samples {
            trajectory: self,
            dt,
            duration,
            next: 0,
            last,
        }
    }
}

/// The states of a [`Trajectory`] at a fixed rate, `(t, state)` with t in
/// seconds from the start: see [`Trajectory::sample`].
#[derive(Debug, Clone)]
pub struct Samples<'a> {
    trajectory: &'a Trajectory,
    /// The step, seconds.
    dt: f64,
    /// The trajectory's duration, seconds: the last sample's time.
    duration: f64,
    /// The index of the next sample.
    next: usize,
    /// The index of the last sample (at the duration).
    last: usize,
}

impl Iterator for Samples<'_> {
    type Item = (f64, TrajectoryState);

    fn next(&mut self) -> Option<(f64, TrajectoryState)> {
        if self.next > self.last {
            return None;
        }
        let k = self.next;
        self.next += 1;
        let t = if k == self.last {
            self.duration
        } else {
            (k as f64 * self.dt).min(self.duration)
        };
        Some((t, self.trajectory.at(t)))
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = (self.last + 1).saturating_sub(self.next);
        (left, Some(left))
    }
}

impl ExactSizeIterator for Samples<'_> {}

impl FusedIterator for Samples<'_> {}
