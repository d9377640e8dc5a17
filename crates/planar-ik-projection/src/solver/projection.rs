//! IkStage 1, [`IkStage::Projection`]: the paper's method with its default
//! choices — the two strategies ranked best for the robot, the seed held
//! in seeded mode, then a pass with loose slacks — and the ranking of the
//! strategies when the solver is built.

use std::ops::ControlFlow;

use super::IkMethod;
use super::attempt::Choices;
use super::{IkStage, Outcome, Solution, Solver, Target};
use crate::angles::Tol;

/// Where in the interval joint o allows the peeled attempts of the
/// projection stage put the heading after joint o - 1 (0 = its lower end).
const PEEL_FRACTIONS: [f64; 3] = [0.5, 0.25, 0.75];

impl Solver {
    /// Whether pose attempts can take the second peel: the last revolute
    /// joint o has a revolute joint before it, and at least two joints
    /// before that.
    fn second_peel_applies(&self) -> bool {
        let joints = self.robot.joints();
        // `reach_peeled` exists exactly when o >= 3.
        self.pose
            .as_ref()
            .is_some_and(|p| p.reach_peeled.is_some() && joints[p.o - 1].is_revolute())
    }

    /// The projection stage: the first attempt with the best strategy for
    /// the robot (held at the seed in seeded mode), the second-best, in
    /// seeded mode the first steered, for pose targets three attempts with
    /// the second peel, and a loose pass. Each attempt
    /// counts in `attempts`; `q` is left at the first attempt's
    /// configuration (steered, in seeded mode), where the repair starts.
    /// Breaks with the answer, or with `Failed` for the paper's method
    /// alone; otherwise continues with whether any attempt closed the
    /// chain.
    pub(super) fn first_attempts(
        &self,
        target: &Target,
        seeded: bool,
        prefer: &[f64],
        q: &mut Vec<f64>,
        attempts: &mut u32,
    ) -> ControlFlow<Outcome, bool> {
        let default_lambda = &self.default_lambda[..];
        let no_flip = &self.no_flags[..];
        let [(reversed, aim_first), (reversed2, aim_first2)] = match target {
            Target::Pose { .. } => self.strategies[0],
            Target::Position(_) => self.strategies[1],
        };
        let first = Choices {
            lambda: default_lambda,
            flip: no_flip,
            uniform: no_flip,
            hold: seeded,
            nearest: false,
            peel: false,
            mu: 0.5,
            aim_first,
            reversed: reversed && !seeded,
            tol: Tol::TIGHT,
        };
        *attempts += 1;
        let mut closed = false;
        q.copy_from_slice(prefer);
        if self.attempt(target, &first, prefer, q) {
            closed = true;
            if let Some(s) = self.finish(target, q, IkStage::Projection, *attempts) {
                return ControlFlow::Break(Outcome::Solved(s));
            }
        }
        if (self.options.method != IkMethod::Paper) && self.free_count(target) > 0 {
            // The second-best strategy.
            let other = Choices {
                hold: false,
                aim_first: aim_first2,
                reversed: reversed2,
                ..first
            };
            let mut q2 = prefer.to_vec();
            *attempts += 1;
            if self.attempt(target, &other, prefer, &mut q2)
                && let Some(s) = self.finish(target, &mut q2, IkStage::Projection, *attempts)
            {
                return ControlFlow::Break(Outcome::Solved(s));
            }
        }
        if seeded {
            let steer = Choices {
                hold: false,
                ..first
            };
            *attempts += 1;
            if self.attempt(target, &steer, prefer, q)
                && let Some(s) = self.finish(target, q, IkStage::Projection, *attempts)
            {
                return ControlFlow::Break(Outcome::Solved(s));
            }
        }
        if self.options.method == IkMethod::Paper {
            return ControlFlow::Break(Outcome::Failed);
        }
        // Pose targets: the second peel (the heading after joint o - 1
        // chosen too) at the middle, a quarter and three quarters of the
        // interval joint o allows. Of the targets the attempts above miss,
        // these answer over half on the paper robot and the snake, each for
        // a fraction of what a searched attempt or the repair costs
        // (`docs/benchmarks.md`, "Inverse kinematics by stage").
        if matches!(target, Target::Pose { .. }) && self.second_peel_applies() {
            let mut q4 = prefer.to_vec();
            for mu in PEEL_FRACTIONS {
                let peeled = Choices {
                    hold: false,
                    peel: true,
                    mu,
                    aim_first: false,
                    reversed: false,
                    ..first
                };
                *attempts += 1;
                q4.copy_from_slice(prefer);
                if self.attempt(target, &peeled, prefer, &mut q4)
                    && let Some(s) = self.finish(target, &mut q4, IkStage::Projection, *attempts)
                {
                    return ControlFlow::Break(Outcome::Solved(s));
                }
            }
        }
        // A loose pass: slacks wider than the output tolerance, so that a
        // target rounded in its last digit, or made with a joint at its
        // limit, is met within tolerance (polished, then verified).
        let loose = Choices {
            hold: false,
            reversed: false,
            tol: Tol::LOOSE,
            ..first
        };
        let mut q3 = prefer.to_vec();
        *attempts += 1;
        let loose_closed = self.attempt(target, &loose, prefer, &mut q3);
        if loose_closed
            && let Some(s) = self.finish(target, &mut q3, IkStage::Projection, *attempts)
        {
            return ControlFlow::Break(Outcome::Solved(s));
        }
        ControlFlow::Continue(closed || loose_closed)
    }

    /// [`SeedPolicy::Nearest`](super::SeedPolicy::Nearest): the held
    /// attempt with every tail branch judged by the whole joint vector's
    /// distance from `prefer` (the clamped seed), and the continuation
    /// from `prefer` (the repair's Levenberg–Marquardt steps), each
    /// verified; the nearer of those met (the held attempt on a tie).
    pub(super) fn nearest_seeded(
        &self,
        target: &Target,
        prefer: &[f64],
        attempts: &mut u32,
    ) -> Option<Solution> {
        let no_flip = &self.no_flags[..];
        let held = Choices {
            lambda: &self.default_lambda[..],
            flip: no_flip,
            uniform: no_flip,
            hold: true,
            nearest: true,
            peel: false,
            mu: 0.5,
            aim_first: false,
            reversed: false,
            tol: Tol::TIGHT,
        };
        let distance = |q: &[f64]| -> f64 {
            q.iter()
                .zip(prefer)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
        };
        *attempts += 1;
        let mut q = prefer.to_vec();
        let first = if self.attempt(target, &held, prefer, &mut q) {
            self.finish(target, &mut q, IkStage::Projection, *attempts)
        } else {
            None
        };
        // The seed itself meets the target, or the chain has no free
        // joint (the branches were every solution): nothing is nearer.
        if let Some(s) = &first
            && (distance(&s.q) == 0.0 || self.free_count(target) == 0)
        {
            return first;
        }
        let mut from = prefer.to_vec();
        let continued = self.repair(target, &mut from, *attempts);
        match (first, continued) {
            (Some(a), Some(b)) => Some(if distance(&b.q) < distance(&a.q) {
                b
            } else {
                a
            }),
            (a, b) => a.or(b),
        }
    }

    /// The two strategies (reversed chain, aim first) that close the most
    /// first attempts on 64 seeded FK targets of this robot.
    pub(super) fn rank_strategies(&self, pose: bool) -> [(bool, bool); 2] {
        let n = self.robot.dof();
        let prefer = self.robot.mid_configuration();
        let lambda = &self.default_lambda[..];
        let no = &self.no_flags[..];
        let mut q = vec![0.0; n];
        let mut candidates = vec![(false, false), (false, true)];
        if pose && self.reversed.is_some() {
            candidates.extend([(true, false), (true, true)]);
        }
        let mut score = vec![0usize; candidates.len()];
        for sample in self.robot.sample_seeded(0x7a11, 64) {
            let end = self.robot.fk(&sample);
            let target = if pose {
                Target::Pose {
                    position: end.translation,
                    phi: end.angle,
                }
            } else {
                Target::Position(end.translation)
            };
            for (k, &(reversed, aim_first)) in candidates.iter().enumerate() {
                let choices = Choices {
                    lambda,
                    flip: no,
                    uniform: no,
                    hold: false,
                    nearest: false,
                    peel: false,
                    mu: 0.5,
                    aim_first,
                    reversed,
                    tol: Tol::TIGHT,
                };
                q.copy_from_slice(&prefer);
                if self.attempt(&target, &choices, &prefer, &mut q) {
                    score[k] += 1;
                }
            }
        }
        let mut order: Vec<usize> = (0..candidates.len()).collect();
        // Stable: ties keep the forward, distance-first order.
        order.sort_by_key(|&k| std::cmp::Reverse(score[k]));
        [candidates[order[0]], candidates[order[1]]]
    }
}
