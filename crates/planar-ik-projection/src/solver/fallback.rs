//! IkStage 4, [`IkStage::Fallback`]: limit-clamped damped least squares from
//! the preference and random starts, the best start polished further when
//! it ended near a singular answer on the workspace's boundary.

use super::{IkStage, Solution, Solver, Target};
use crate::dls;

impl Solver {
    /// The fallback stage: [`dls::dls_best`] from `prefer` and random
    /// starts within the [`IkOptions::fallback`](super::IkOptions::fallback)
    /// budget, then verification.
    pub(super) fn fallback(
        &self,
        target: &Target,
        prefer: &[f64],
        attempts: u32,
    ) -> Option<Solution> {
        let (tight, tight_angle) = self.tight();
        let tol = self.options.tolerance;
        // The best start, if it did not converge to the tight tolerance
        // (a singular answer on the workspace's boundary converges only
        // linearly), is polished within the solver's own.
        let (mut q, _) = dls::dls_best(
            &self.robot,
            target,
            Some(prefer),
            &self.options.fallback,
            tight,
            tight_angle,
        );
        let errors = self.errors(target, &q);
        let (pe, oe) = (errors.position, errors.orientation);
        if self.options.boundary_polish > 0 && pe <= 1e-2 * self.robot.max_reach() && oe <= 1e-2 {
            // Close: a singular answer converges slowly but surely.
            dls::refine_weighted(
                &self.robot,
                target,
                &mut q,
                self.options.boundary_polish,
                0.5 * tol.position,
                0.5 * tol.orientation,
                tol.position / tol.orientation,
            );
        }
        self.finish(target, &mut q, IkStage::Fallback, attempts)
    }
}
