//! IkStage 3, [`IkStage::Search`]: further projection attempts with the free
//! choices (lambda, sides, steering, strategy, the second peel) drawn from
//! a seeded generator.

use planar_kinematics::JointKind;
use rand::RngExt;

use super::attempt::Choices;
use super::{IkStage, Solution, Solver, Target};
use crate::angles::Tol;

impl Solver {
    /// The search stage: `count` projection attempts with random choices
    /// drawn from `rng` (the search continues where an earlier call with
    /// the same generator stopped; the solver takes
    /// [`IkOptions::search_attempts`](super::IkOptions::search_attempts) in
    /// all, a few before the repair and the rest after it), each from
    /// `prefer`, in the buffer `q`; each counts in `attempts`. The first
    /// that verifies is the answer.
    pub(super) fn search_with(
        &self,
        rng: &mut rand::rngs::Xoshiro256PlusPlus,
        count: usize,
        target: &Target,
        prefer: &[f64],
        q: &mut Vec<f64>,
        attempts: &mut u32,
    ) -> Option<Solution> {
        let slots = self.no_flags.len();
        let mut lambda = vec![0.0; slots];
        let mut flip = vec![false; slots];
        let mut uniform = vec![false; slots];
        let joints = self.robot.joints();
        for _ in 0..count {
            for (i, ((l, f), u)) in lambda
                .iter_mut()
                .zip(flip.iter_mut())
                .zip(uniform.iter_mut())
                .enumerate()
            {
                *l = rng.random::<f64>();
                *f = rng.random::<bool>();
                // A zero-length revolute link does not change the distance:
                // search its angle directly; others now and then too.
                let zero_link = joints.get(i).is_some_and(
                    |j| matches!(j.kind(), JointKind::Revolute { link } if link == 0.0),
                );
                *u = zero_link || rng.random::<f64>() < 0.2;
            }
            let choices = Choices {
                lambda: &lambda,
                flip: &flip,
                uniform: &uniform,
                hold: false,
                nearest: false,
                peel: rng.random::<f64>() < 0.7,
                mu: rng.random::<f64>(),
                aim_first: rng.random::<bool>(),
                reversed: rng.random::<bool>(),
                tol: Tol::TIGHT,
            };
            *attempts += 1;
            q.copy_from_slice(prefer);
            if self.attempt(target, &choices, prefer, q)
                && let Some(s) = self.finish(target, q, IkStage::Search, *attempts)
            {
                return Some(s);
            }
        }
        None
    }
}
