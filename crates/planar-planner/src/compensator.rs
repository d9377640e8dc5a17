//! The improved IK of Section 4.2 with the Delta compensation of
//! Eqs. (9)-(10): [`Compensator`] turns joints away from a safety zone and
//! re-solves the rest of the chain. The [`paper`](crate::paper) module's
//! documentation says how the equations are read; the paper's method, the
//! goal analysis (goal configurations free of the zones) and the sampling
//! planners' goal search all use it.

use std::sync::OnceLock;

use planar_collision::{CollisionChecker, Violation};
use planar_geometry::{DVec2, Segment, Transform2, wrap_angle};
use planar_ik_projection::{DlsOptions, IkOptions, Outcome, Solver, Target};
use planar_kinematics::Robot;

use crate::budget::{Budget, Work};
use crate::tolerance::{ORIENTATION_TOLERANCE, POSITION_TOLERANCE};

/// The improved IK: turns joints away from a safety zone and re-solves the
/// rest of the chain (see the [`paper`](crate::paper) module's reading of Eqs. (9)-(10)). Holds one IK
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
