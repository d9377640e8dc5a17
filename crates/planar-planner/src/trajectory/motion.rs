//! The trajectory as a product: [`Trajectory`], its state at any time
//! ([`Trajectory::at`], [`Trajectory::at_into`]) and its geometric path as
//! polynomials ([`Trajectory::path_sections`]).

use super::path::{Piece, Section};
use super::topp::Profile;

/// A continuous, time-optimal trajectory along a smoothed path: position,
/// velocity and acceleration at any time (internal units, seconds).
///
/// With the `serde` feature it serialises as its internal representation
/// (the blended path's pieces, the time law's grids, the sampling), and
/// deserialises only when that representation has the shape a planner
/// produces (else an error, never a trajectory whose methods panic).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "super::serde_repr::TrajectoryRepr")
)]
pub struct Trajectory {
    /// The sections between stops (at least one), each with its time law.
    pub(super) sections: Vec<(Section, Profile)>,
    /// Uniform slow-down applied for a jerk limit (1: none).
    pub(super) scale: f64,
    pub(super) dof: usize,
    /// The sampling step of each section and the rest at each stop
    /// between sections (the longer neighbouring step), seconds.
    pub(super) steps: Vec<(usize, f64)>,
    pub(super) dwells: Vec<f64>,
}

/// A configuration of a trajectory with its derivatives.
#[derive(Debug, Clone, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TrajectoryState {
    /// Joint values, internal units.
    pub q: Vec<f64>,
    /// Joint velocities, internal units per second.
    pub qd: Vec<f64>,
    /// Joint accelerations, internal units per second squared.
    pub qdd: Vec<f64>,
}

impl TrajectoryState {
    /// The state of `dof` joints at 0, at rest: a buffer for
    /// [`Trajectory::at_into`].
    pub fn zeros(dof: usize) -> TrajectoryState {
        TrajectoryState {
            q: vec![0.0; dof],
            qd: vec![0.0; dof],
            qdd: vec![0.0; dof],
        }
    }
}

impl Trajectory {
    /// The motion's duration, seconds.
    pub fn duration(&self) -> f64 {
        let sections: f64 = self.sections.iter().map(|(_, p)| p.duration()).sum();
        self.scale * sections + self.dwells.iter().sum::<f64>()
    }

    /// How many times the arm stops between the start and the end.
    pub fn stops(&self) -> usize {
        self.sections.len().saturating_sub(1)
    }

    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// The state at time `t`, seconds (clamped to [0, duration]): q, qd
    /// and qdd in internal units. At t <= 0 it is the start exactly, at
    /// t >= the duration the end exactly, at rest; at a stop between
    /// sections, the stop at rest. Allocates the state; a loop that reads
    /// many times keeps one buffer with [`Trajectory::at_into`].
    pub fn at(&self, t: f64) -> TrajectoryState {
        let mut state = TrajectoryState::zeros(self.dof);
        self.at_into(t, &mut state);
        state
    }

    /// Writes the state at time `t` into `state`, as [`Trajectory::at`]
    /// gives it, without allocating: the vectors are resized to the
    /// trajectory's [`dof`](Trajectory::dof) (which allocates only where a
    /// vector's capacity is smaller, as on the first call with
    /// [`TrajectoryState::default`]), then overwritten.
    pub fn at_into(&self, t: f64, state: &mut TrajectoryState) {
        let n = self.dof;
        let TrajectoryState { q, qd, qdd } = state;
        for v in [&mut *q, &mut *qd, &mut *qdd] {
            v.resize(n, 0.0);
        }
        let at_rest = |q: &mut Vec<f64>, at: &[f64], qd: &mut Vec<f64>, qdd: &mut Vec<f64>| {
            q.copy_from_slice(at);
            qd.fill(0.0);
            qdd.fill(0.0);
        };
        let (Some((first, _)), Some((last, _))) = (self.sections.first(), self.sections.last())
        else {
            // No section: not a trajectory a planner or the `serde` feature
            // produces.
            q.fill(0.0);
            qd.fill(0.0);
            qdd.fill(0.0);
            return;
        };
        // `max` takes 0 for NaN.
        let t = t.max(0.0);
        if t == 0.0
            && let Some(start) = first.start()
        {
            return at_rest(q, start, qd, qdd);
        }
        if t >= self.duration()
            && let Some(end) = last.end()
        {
            return at_rest(q, end, qd, qdd);
        }
        let mut rest = t;
        let sections = self.sections.len();
        for (i, (section, profile)) in self.sections.iter().enumerate() {
            let length = self.scale * profile.duration();
            if rest < length || i + 1 == sections {
                let (s, sd, sdd) = profile.at((rest / self.scale).min(profile.duration()));
                let (k, u) = section.locate(s);
                // q, dq/ds into qd and d2q/ds2 into qdd, then by the chain rule.
                section.eval_at(k, u, q, qd, qdd);
                let (sd, sdd) = (sd / self.scale, sdd / (self.scale * self.scale));
                for (d1, d2) in qd.iter_mut().zip(qdd.iter_mut()) {
                    *d2 = *d1 * sdd + *d2 * sd * sd;
                    *d1 *= sd;
                }
                return;
            }
            rest -= length;
            let dwell = self.dwells.get(i).copied().unwrap_or(0.0);
            if rest <= dwell
                && let Some(end) = section.end()
            {
                return at_rest(q, end, qd, qdd);
            }
            rest -= dwell;
        }
    }
}

/// One piece of a trajectory's geometric path in the power basis of the
/// path parameter s: q(s) = c0 + c1 (s - start) + c2 (s - start)^2 on
/// [start, end] (internal units; s is the parameter the time law follows,
/// the joint-space length along straight pieces).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PathPiece {
    /// s where the piece starts.
    pub start: f64,
    /// s where it ends.
    pub end: f64,
    /// c0, c1 and c2, one value per joint each.
    pub coefficients: [Vec<f64>; 3],
}

impl Trajectory {
    /// The smoothed geometric path the time law follows, one list of pieces
    /// per section between stops (a single section unless a corner could
    /// not be blended), s starting at 0 in each: what another time law
    /// (TOPP-RA's reference implementation, say) can be given to time the
    /// same path.
    pub fn path_sections(&self) -> Vec<Vec<PathPiece>> {
        self.sections
            .iter()
            .map(|(section, _)| {
                section
                    .pieces
                    .iter()
                    .zip(section.starts.windows(2))
                    .map(|(piece, s)| {
                        let len = s[1] - s[0];
                        let inv = if len > 0.0 { 1.0 / len } else { 0.0 };
                        let coefficients = match piece {
                            Piece::Line { a, b } => [
                                a.clone(),
                                a.iter().zip(b).map(|(x, y)| (y - x) * inv).collect(),
                                vec![0.0; a.len()],
                            ],
                            Piece::Blend { p0, c, p1 } => [
                                p0.clone(),
                                p0.iter().zip(c).map(|(x, y)| 2.0 * (y - x) * inv).collect(),
                                p0.iter()
                                    .zip(c)
                                    .zip(p1)
                                    .map(|((x, y), z)| (x - 2.0 * y + z) * inv * inv)
                                    .collect(),
                            ],
                        };
                        PathPiece {
                            start: s[0],
                            end: s[1],
                            coefficients,
                        }
                    })
                    .collect()
            })
            .collect()
    }

    /// How long the arm rests at each stop between sections, seconds.
    pub fn dwells(&self) -> &[f64] {
        &self.dwells
    }

    /// The uniform slow-down applied for a jerk limit (1: none): the
    /// sections take this many times their time-optimal durations.
    pub fn slow_down(&self) -> f64 {
        self.scale
    }
}

impl Trajectory {
    /// A trajectory of `sections` (at least one) of `dof` joints, not yet
    /// sampled ([`Trajectory::set_sampling`]).
    pub(super) fn new(sections: Vec<(Section, Profile)>, dof: usize) -> Trajectory {
        Trajectory {
            sections,
            scale: 1.0,
            dof,
            steps: Vec::new(),
            dwells: Vec::new(),
        }
    }

    /// The trajectory that rests at `q` for a duration of 0 (a plan whose
    /// start meets the goal): one section of one straight piece of length
    /// 0, a time law of one point, one sample.
    pub(super) fn resting(q: Vec<f64>) -> Trajectory {
        let dof = q.len();
        let piece = Piece::Line { a: q.clone(), b: q };
        let profile = Profile {
            s: vec![0.0],
            x: vec![0.0],
            u: Vec::new(),
            t: vec![0.0],
        };
        let mut trajectory = Trajectory::new(vec![(Section::new(vec![piece]), profile)], dof);
        trajectory.steps = vec![(0, 0.0)];
        trajectory
    }
}
