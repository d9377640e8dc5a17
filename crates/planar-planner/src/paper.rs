//! The paper's method (Section 4.2): the end point's path from the start to
//! the goal by linear interpolation, the IK at each point seeded by the
//! previous configuration, the interference judgment of 4.2 1) at every
//! point and along every motion, and the improved IK with the Delta
//! compensation of Eqs. (9)-(10) where a point interferes.
//!
//! # Reading of Eqs. (9)-(10)
//!
//! Eq. (9), Delta = |p| - sum a_i h_i, is the part of the target vector p
//! that the arm's projection on it does not cover (a_i the cosine between
//! link i and p). When a link l interferes with obstacle o, the paper turns
//! the first n-1 joints away from the safety zone and asks that the
//! projection still meet the target, with the last link's projection
//! a_n h_n fixed by the end orientation (Eq. (10)). Here
//! ([`Compensator::repair`]):
//!
//! 1. for the joints j = 1, ..., min(l, n-1), from the base (the paper's
//!    "beginning with joint 1"), joint j is turned by 3, 6, 12, 20, 30
//!    degrees, first in the direction that moves link l away from the
//!    obstacle (the sign of d dist(centroid of o, link l) / d theta_j),
//!    then the other way; the joints before it stay;
//! 2. the turn changes the projection of joints 1..j on the target vector,
//!    and so Delta; the joints after j take up the new Delta: the
//!    projection IK is solved for the sub-chain j+1..n towards the target
//!    expressed in joint j's frame (seeded by their current values, so in
//!    pose mode the last link keeps its heading and its projection
//!    a_n h_n, Eq. (10));
//! 3. the first turn that gives a free configuration meeting the target is
//!    taken; otherwise the configuration whose first violation is farthest
//!    from the base is turned again (three rounds).
//!
//! "Once the obstruction interference situations occur, we should repeat
//! the trajectory planning": where the straight joint motion between two
//! consecutive configurations interferes (the certified motion check), the
//! step of the end point's path is halved and planned again, up to
//! [`PaperOptions::max_depth`] times.
//!
//! The method fails where the straight end-point path enters a safety zone
//! (a concave trap, Fig. 10: no configuration reaches a point inside the
//! zone) or where no turn of the joints clears the arm.

use planar_collision::CollisionChecker;
use planar_geometry::{DVec2, wrap_angle};
use planar_ik_projection::{Outcome, Solver, Target};
use planar_kinematics::Robot;

use crate::budget::{Budget, Work};
use crate::compensator::Compensator;
use crate::error::PaperFailure;
use crate::goal::GoalSpec;

/// IkOptions of the paper's method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperOptions {
    /// Step of the end point's path as a fraction of the robot's maximum
    /// reach.
    pub step: f64,
    /// Largest orientation change per step for pose goals, radians.
    pub angle_step: f64,
    /// How many times a step may be halved after interference.
    pub max_depth: usize,
    /// Via points of the end point tried (full planner only) when the
    /// straight path fails; 0 by default (on the scenes of `configs/` they
    /// cost more than they found). All of them together get one
    /// [`max_solves`](PaperOptions::max_solves).
    pub via_attempts: usize,
    /// The method's work budget: at most this many IK solves (one per point
    /// of the end point's path, and one per joint turn the improved IK
    /// tries) before it stops with [`PaperFailure::WorkSpent`]; in the full
    /// planner the part planned so far then seeds RRT-Connect. A count, not
    /// a time, so the method stops at the same point on every machine.
    /// Default 20,000 (the scenes of `configs/` use at most 3,391, corridor-20).
    pub max_solves: usize,
}

impl Default for PaperOptions {
    fn default() -> PaperOptions {
        PaperOptions {
            step: 0.04,
            angle_step: 6f64.to_radians(),
            max_depth: 5,
            via_attempts: 0,
            max_solves: 20_000,
        }
    }
}

/// `q` with every continuous joint's value moved by whole turns to within
/// pi of `from`'s (kept as it is where it already is), so that the straight
/// motion from `from` goes the short way round; other joints as they are.
pub(crate) fn unwrap_toward(robot: &Robot, from: &[f64], mut q: Vec<f64>) -> Vec<f64> {
    for ((joint, x), &a) in robot.joints().iter().zip(q.iter_mut()).zip(from) {
        if joint.is_continuous() && (*x - a).abs() > std::f64::consts::PI {
            *x = a + wrap_angle(*x - a);
        }
    }
    q
}

/// The end point's straight path, as targets by fraction s in [0, 1].
struct Line {
    from: DVec2,
    to: DVec2,
    /// (start heading, heading change) for pose goals.
    heading: Option<(f64, f64)>,
    goal: Target,
}

impl Line {
    fn at(&self, s: f64) -> Target {
        if s >= 1.0 {
            return self.goal;
        }
        let position = self.from + s * (self.to - self.from);
        match self.heading {
            Some((phi0, dphi)) => Target::Pose {
                position,
                phi: phi0 + s * dphi,
            },
            None => Target::Position(position),
        }
    }
}

/// What every step of the paper's method works with: the checker, the IK
/// and the improved IK, the method's options and the budget.
pub(crate) struct PaperContext<'a> {
    /// The collision checker (the planning margin included).
    pub(crate) checker: &'a CollisionChecker,
    /// The IK, seeded by the previous configuration.
    pub(crate) solver: &'a Solver,
    /// The improved IK of Eqs. (9)-(10).
    pub(crate) compensator: &'a Compensator,
    /// Steps and depths.
    pub(crate) options: &'a PaperOptions,
    /// The deadline (a cancellation).
    pub(crate) budget: &'a Budget,
    /// The IK solves left ([`PaperOptions::max_solves`] for the paper
    /// stage).
    pub(crate) work: &'a Work,
}

impl PaperContext<'_> {
    /// The paper's method: the path's vertices from `start` to a
    /// configuration meeting the goal, every consecutive motion certified
    /// free, the end point moving along straight legs through the `vias`
    /// (position targets; none for the paper's own straight path) to the
    /// goal.
    ///
    /// # Errors
    /// [`PaperFailure`] where the method stops.
    pub(crate) fn plan_through(
        &self,
        start: &[f64],
        vias: &[DVec2],
        goal: &GoalSpec,
    ) -> Result<Vec<Vec<f64>>, PaperFailure> {
        let mut path = vec![start.to_vec()];
        self.plan_into(&mut path, vias, goal)?;
        Ok(path)
    }

    /// [`PaperContext::plan_through`] extending `path` (which holds the
    /// start): on failure `path` keeps the part planned, every motion of it
    /// certified.
    ///
    /// # Errors
    /// [`PaperFailure`] where the method stops.
    pub(crate) fn plan_into(
        &self,
        path: &mut Vec<Vec<f64>>,
        vias: &[DVec2],
        goal: &GoalSpec,
    ) -> Result<(), PaperFailure> {
        let start = path.first().cloned().unwrap_or_default();
        let robot = self.checker.robot();
        let target = goal.target(robot);
        let legs = vias
            .iter()
            .map(|&p| Target::Position(p))
            .chain(std::iter::once(target));
        for leg in legs {
            let Some(from) = path.last() else {
                return Err(PaperFailure::NoSolution { s: 0.0 });
            };
            let begin = robot.fk(from);
            let to = leg.position();
            let heading = match leg {
                Target::Pose { phi, .. } => Some((begin.angle, wrap_angle(phi - begin.angle))),
                Target::Position(_) => None,
            };
            let line = Line {
                from: begin.translation,
                to,
                heading,
                goal: leg,
            };
            let step = (self.options.step * robot.max_reach()).max(f64::MIN_POSITIVE);
            let by_distance = (begin.translation.distance(to) / step).ceil();
            let by_angle = heading.map_or(0.0, |(_, d)| {
                (d.abs() / self.options.angle_step.max(1e-3)).ceil()
            });
            let steps = by_distance.max(by_angle).clamp(1.0, 10_000.0) as usize;
            let mut s0 = 0.0;
            for i in 1..=steps {
                let s1 = i as f64 / steps as f64;
                self.advance(&line, path, s0, s1, self.options.max_depth)
                    .map_err(|failure| {
                        // Out of work, whatever the last attempt said: the
                        // method stops here on every machine.
                        if self.work.exhausted() && failure != PaperFailure::Timeout {
                            PaperFailure::WorkSpent {
                                solves: self.options.max_solves,
                                s: s0,
                            }
                        } else {
                            failure
                        }
                    })?;
                s0 = s1;
            }
        }
        if let GoalSpec::Q(q) = goal {
            let last = path.last().cloned().unwrap_or_else(|| start.clone());
            // The goal's image nearest the last configuration: a continuous
            // joint's goal value is met modulo 2 pi.
            let q = unwrap_toward(robot, &last, q.clone());
            if !self.checker.check_motion(&last, &q).is_free() {
                return Err(PaperFailure::Blocked { s0: 1.0, s1: 1.0 });
            }
            path.push(q);
        }
        Ok(())
    }

    /// The arm pulled back along its own axis from `from`: the end point
    /// moves straight back against the last link's direction by
    /// `distance`, by the paper's method (position targets, the IK seeded
    /// by the previous configuration, the improved IK where it interferes).
    /// Returns the configurations reached, `from` first, as far as the
    /// method got; every consecutive motion is certified free. The sampling
    /// planner grows its goal tree from these branches: a goal deep in a
    /// notch or behind a slot is left the way the arm came in.
    pub(crate) fn retreat(&self, from: &[f64], distance: f64) -> Vec<Vec<f64>> {
        let robot = self.checker.robot();
        let centres = robot.joint_centres(from);
        let n = centres.len();
        let mut path = vec![from.to_vec()];
        if n < 2 {
            return path;
        }
        let axis = centres[n - 1] - centres[n - 2];
        let Some(dir) = axis.try_normalize() else {
            return path;
        };
        let begin = centres[n - 1];
        let to = begin - distance * dir;
        let line = Line {
            from: begin,
            to,
            heading: None,
            goal: Target::Position(to),
        };
        let step = (self.options.step * robot.max_reach()).max(f64::MIN_POSITIVE);
        let steps = (distance / step).ceil().clamp(1.0, 1000.0) as usize;
        let mut s0 = 0.0;
        for i in 1..=steps {
            let s1 = i as f64 / steps as f64;
            if self.advance(&line, &mut path, s0, s1, 2).is_err() {
                break;
            }
            s0 = s1;
        }
        path
    }

    /// The configuration for one point of the end point's path: the IK
    /// seeded by `seed`, repaired by the improved IK where it interferes.
    fn solve_point(&self, target: &Target, seed: &[f64], s: f64) -> Result<Vec<f64>, PaperFailure> {
        if !self.work.spend() {
            return Err(PaperFailure::WorkSpent {
                solves: self.options.max_solves,
                s,
            });
        }
        let q = match self.solver.solve_seeded(target, seed) {
            Outcome::Solved(sol) => sol.q,
            _ => return Err(PaperFailure::NoSolution { s }),
        };
        match self.checker.check(&q) {
            Ok(()) => Ok(q),
            Err(v) => self
                .compensator
                .repair_within(self.checker, target, &q, self.budget, self.work)
                .ok_or_else(|| PaperFailure::Interference {
                    s,
                    what: v.to_string(),
                }),
        }
    }

    /// Extends `path` (ending at the configuration for s0) to s1, halving
    /// the step where the motion interferes, at most `depth` times.
    fn advance(
        &self,
        line: &Line,
        path: &mut Vec<Vec<f64>>,
        s0: f64,
        s1: f64,
        depth: usize,
    ) -> Result<(), PaperFailure> {
        if self.budget.expired() {
            return Err(PaperFailure::Timeout);
        }
        let Some(last) = path.last().cloned() else {
            return Err(PaperFailure::NoSolution { s: s0 });
        };
        // The IK answers continuous joints in [-pi, pi]: the solution's
        // image nearest the previous configuration, so that the motion goes
        // the short way round (never a spin of 2 pi between samples).
        let attempt = self
            .solve_point(&line.at(s1), &last, s1)
            .map(|q| unwrap_toward(self.checker.robot(), &last, q));
        let bisect = |path: &mut Vec<Vec<f64>>, failure: PaperFailure| {
            if depth == 0 {
                return Err(failure);
            }
            let mid = 0.5 * (s0 + s1);
            self.advance(line, path, s0, mid, depth - 1)?;
            self.advance(line, path, mid, s1, depth - 1)
        };
        match attempt {
            Ok(q) => {
                if self.checker.check_motion(&last, &q).is_free() {
                    path.push(q);
                    Ok(())
                } else {
                    bisect(path, PaperFailure::Blocked { s0, s1 })
                }
            }
            Err(failure @ PaperFailure::Interference { .. }) => {
                // A point inside a zone stays unreachable however the step is
                // cut; a nearer seed may still help once.
                if depth > 0 && s1 - s0 > 1e-3 {
                    bisect(path, failure)
                } else {
                    Err(failure)
                }
            }
            Err(failure @ PaperFailure::WorkSpent { .. }) => Err(failure),
            Err(failure) => bisect(path, failure),
        }
    }
}
