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

use std::sync::OnceLock;

use planar_collision::{CollisionChecker, Violation};
use planar_geometry::{DVec2, Segment, Transform2, wrap_angle};
use planar_ik_projection::{DlsOptions, IkOptions, Outcome, Solver, Target};
use planar_kinematics::Robot;

use crate::budget::{Budget, Work};
use crate::goal::{GoalSpec, ORIENTATION_TOLERANCE, POSITION_TOLERANCE};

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

/// Why the paper's method stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PaperFailure {
    /// No configuration (even with the improved IK) meets the point of the
    /// end point's path at fraction `s` without interference.
    #[error(
        "at {:.0}% of the end point's straight path every configuration tried interferes ({what})",
        100.0 * .s
    )]
    Interference {
        /// Fraction of the end point's path.
        s: f64,
        /// The first violation of the IK's configuration.
        what: String,
    },
    /// The IK found no configuration for the point at `s`.
    #[error("the inverse kinematics found no configuration at {:.0}% of the end point's path", 100.0 * .s)]
    NoSolution {
        /// Fraction of the end point's path.
        s: f64,
    },
    /// The joint motion between the configurations at `s0` and `s1` stays
    /// blocked however far the step is halved.
    #[error(
        "the joint motion between {:.1}% and {:.1}% of the end point's path interferes",
        100.0 * .s0,
        100.0 * .s1
    )]
    Blocked {
        /// Start of the step.
        s0: f64,
        /// End of the step.
        s1: f64,
    },
    /// The budget ran out.
    #[error("the time budget ran out")]
    Timeout,
    /// The method used its [`PaperOptions::max_solves`] IK solves.
    #[error(
        "the paper's method used its {solves} IK solves (paper.max_solves) before {:.0}% of the end point's path",
        100.0 * .s
    )]
    WorkSpent {
        /// The work budget, IK solves.
        solves: usize,
        /// Fraction of the end point's path reached.
        s: f64,
    },
}

/// The improved IK: turns joints away from a safety zone and re-solves the
/// rest of the chain (see the [module documentation](self)). Holds one IK
/// solver per sub-chain j+1..n, built when first needed.
#[derive(Debug)]
pub struct Compensator {
    robot: Robot,
    /// The solver of the whole chain whose sub-chain reaches the suffix
    /// solvers share.
    base: OnceLock<Solver>,
    suffix: Vec<OnceLock<Option<Solver>>>,
}

impl Clone for Compensator {
    fn clone(&self) -> Compensator {
        let clone = Compensator::new(&self.robot);
        if let Some(base) = self.base.get() {
            let _ = clone.base.set(base.clone());
        }
        clone
    }
}

/// IK options for the many solves of the improved IK and of goal
/// sampling: a short search and a small numeric fallback, since another
/// seed or another turn is tried next anyway.
pub(crate) fn quick_options() -> IkOptions {
    IkOptions {
        search_attempts: 24,
        fallback: DlsOptions {
            restarts: 2,
            ..DlsOptions::default()
        },
        boundary_polish: 100,
        // Only answers count here: cheap proofs of unreachability (each
        // sub-chain solver computes its span bounds once; 20,000 cells
        // made them 80% of the paper scene's plan, 200 cells 1%, and a
        // target they still prove out of reach is not searched for).
        proof_cells: 500,
        span_cells: 200,
        ..IkOptions::default()
    }
}

/// Turns tried per joint, degrees.
const TURNS_DEG: [f64; 5] = [3.0, 6.0, 12.0, 20.0, 30.0];

impl Compensator {
    /// The compensator for `robot`.
    pub fn new(robot: &Robot) -> Compensator {
        Compensator {
            robot: robot.clone(),
            base: OnceLock::new(),
            suffix: (0..robot.dof()).map(|_| OnceLock::new()).collect(),
        }
    }

    /// The compensator of `solver`'s robot, its suffix solvers derived from
    /// `solver` (which saves building each from scratch).
    pub fn from_solver(solver: &Solver) -> Compensator {
        let compensator = Compensator::new(solver.robot());
        let _ = compensator.base.set(solver.clone());
        compensator
    }

    /// The solver of the sub-chain after joint `j` (base frame: identity).
    fn suffix(&self, j: usize) -> Option<&Solver> {
        let cell = self.suffix.get(j)?;
        cell.get_or_init(|| {
            let base = self
                .base
                .get_or_init(|| Solver::with_options(&self.robot, quick_options()));
            base.for_joints_from(j + 1, quick_options())
        })
        .as_ref()
    }

    /// The frame after joint `j` at `q` (base, then units 0..=j).
    fn frame(&self, q: &[f64], j: usize) -> Transform2 {
        let mut f = self.robot.base();
        for (joint, &v) in self.robot.joints().iter().zip(q).take(j + 1) {
            f = f.compose(&Transform2::unit(joint.theta(v), joint.h(v)));
        }
        f
    }

    /// Link `l`'s segment at `q`.
    fn link(&self, q: &[f64], l: usize) -> Option<Segment> {
        let c = self.robot.joint_centres(q);
        Some(Segment::new(*c.get(l)?, *c.get(l + 1)?))
    }

    /// Whether `q` meets `target` within the planner's tolerances and the
    /// limits.
    fn meets(&self, target: &Target, q: &[f64]) -> bool {
        let end = self.robot.fk(q);
        let pe = end.translation.distance(target.position());
        let oe = match *target {
            Target::Pose { phi, .. } => wrap_angle(phi - end.angle).abs(),
            Target::Position(_) => 0.0,
        };
        pe <= POSITION_TOLERANCE && oe <= ORIENTATION_TOLERANCE && self.robot.within_limits(q, 0.0)
    }

    /// The improved IK with the Delta compensation of Eqs. (9)-(10): from
    /// `q` (meeting `target`, interfering), a free configuration meeting
    /// `target`, or `None`.
    pub fn repair(
        &self,
        checker: &CollisionChecker,
        target: &Target,
        q: &[f64],
    ) -> Option<Vec<f64>> {
        self.repair_near(checker, target, q, q)
    }

    /// [`Compensator::repair`] within `budget`: past its deadline (which
    /// cancels the plan) no further joint is tried, nor once `work` (one
    /// unit per sub-chain IK solve) is spent.
    pub(crate) fn repair_within(
        &self,
        checker: &CollisionChecker,
        target: &Target,
        q: &[f64],
        budget: &Budget,
        work: &Work,
    ) -> Option<Vec<f64>> {
        self.repair_bounded(checker, target, q, q, Some(budget), work)
    }

    /// [`Compensator::repair`], choosing among the free configurations
    /// found (the smallest turn of each joint) the one nearest `near`.
    pub fn repair_near(
        &self,
        checker: &CollisionChecker,
        target: &Target,
        q: &[f64],
        near: &[f64],
    ) -> Option<Vec<f64>> {
        self.repair_bounded(checker, target, q, near, None, &Work::unlimited())
    }

    /// [`Compensator::repair_near`], stopping at `budget`'s deadline or
    /// when `work` runs out.
    fn repair_bounded(
        &self,
        checker: &CollisionChecker,
        target: &Target,
        q: &[f64],
        near: &[f64],
        budget: Option<&Budget>,
        work: &Work,
    ) -> Option<Vec<f64>> {
        let n = self.robot.dof();
        if n < 2 {
            return None;
        }
        let joints = self.robot.joints();
        let mut current = q.to_vec();
        for _round in 0..3 {
            let p = match checker.check(&current) {
                Ok(()) => return Some(current),
                Err(Violation::Obstacle(p)) => p,
                Err(_) => return None,
            };
            let obstacle = checker.obstacles().get(p.obstacle)?;
            let vs = obstacle.vertices();
            let centre = vs.iter().copied().sum::<DVec2>() / vs.len() as f64;
            let away = |qq: &[f64]| {
                self.link(qq, p.link)
                    .map_or(0.0, |s| s.distance_to_point(centre))
            };
            // The free candidates (one per joint: its smallest turn), and
            // the best interfering one: first violation farthest from the
            // base, then the largest distance.
            let mut free: Vec<Vec<f64>> = Vec::new();
            let mut best: Option<((usize, f64), Vec<f64>)> = None;
            for j in 0..=p.link.min(n - 2) {
                if budget.is_some_and(Budget::expired) {
                    return None;
                }
                let joint = &joints[j];
                if !joint.is_revolute() || joint.max() <= joint.min() {
                    continue;
                }
                let Some(solver) = self.suffix(j) else {
                    continue;
                };
                let e = 1e-6;
                let mut plus = current.clone();
                plus[j] += e;
                let mut minus = current.clone();
                minus[j] -= e;
                let sign = if away(&plus) >= away(&minus) {
                    1.0
                } else {
                    -1.0
                };
                'turns: for turn in TURNS_DEG {
                    for s in [sign, -sign] {
                        let mut trial = current.clone();
                        trial[j] = current[j] + s * turn.to_radians();
                        if !joint.is_continuous() {
                            trial[j] = trial[j].clamp(joint.min(), joint.max());
                        }
                        if trial[j] == current[j] {
                            continue;
                        }
                        let frame = self.frame(&trial, j).inverse();
                        let sub_target = match *target {
                            Target::Pose { position, phi } => Target::Pose {
                                position: frame.transform_point(position),
                                phi: phi + frame.angle,
                            },
                            Target::Position(position) => {
                                Target::Position(frame.transform_point(position))
                            }
                        };
                        if !work.spend() {
                            return None;
                        }
                        let Outcome::Solved(sol) =
                            solver.solve_seeded(&sub_target, &trial[j + 1..])
                        else {
                            continue;
                        };
                        trial[j + 1..].copy_from_slice(&sol.q);
                        if !self.meets(target, &trial) {
                            continue;
                        }
                        match checker.check(&trial) {
                            Ok(()) => {
                                free.push(trial);
                                break 'turns;
                            }
                            Err(Violation::Obstacle(v)) => {
                                let score = (v.link, v.distance);
                                if best.as_ref().is_none_or(|(b, _)| {
                                    score.0 > b.0 || (score.0 == b.0 && score.1 > b.1)
                                }) {
                                    best = Some((score, trial));
                                }
                            }
                            Err(_) => {}
                        }
                    }
                }
            }
            if !free.is_empty() {
                let d =
                    |a: &[f64]| -> f64 { a.iter().zip(near).map(|(x, y)| (x - y) * (x - y)).sum() };
                free.sort_by(|a, b| d(a).total_cmp(&d(b)));
                return free.into_iter().next();
            }
            current = best?.1;
        }
        None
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
