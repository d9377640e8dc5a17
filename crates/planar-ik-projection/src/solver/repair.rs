//! IkStage 2, [`IkStage::Repair`]: a few Levenberg–Marquardt steps from the
//! first attempt's configuration, whose free joints are usually close to
//! a solution when only the closed-form tail missed.

use super::{IkStage, Solution, Solver, Target};
use crate::dls;

impl Solver {
    /// The repair stage: [`IkOptions::repair_iterations`](super::IkOptions::repair_iterations)
    /// Levenberg–Marquardt steps on `q` (the first attempt's
    /// configuration), then verification. `None` when off (0 steps) or
    /// not met.
    pub(super) fn repair(
        &self,
        target: &Target,
        q: &mut Vec<f64>,
        attempts: u32,
    ) -> Option<Solution> {
        if self.options.repair_iterations == 0 {
            return None;
        }
        let (tight, tight_angle) = self.tight();
        let tol = self.options.tolerance;
        let met = dls::refine(
            &self.robot,
            target,
            q,
            self.options.repair_iterations,
            tight,
            tight_angle,
        );
        // Over-determined targets have no exact solution: when the
        // repair came close, let `finish` balance the errors.
        let errors = self.errors(target, q);
        let (pe, oe) = (errors.position, errors.orientation);
        if met || (pe <= 10.0 * tol.position && oe <= 10.0 * tol.orientation) {
            self.finish(target, q, IkStage::Repair, attempts)
        } else {
            None
        }
    }
}
