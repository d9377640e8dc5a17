//! Verification and polish of every answer: each joint vector a stage
//! produces is checked against the limits and by forward kinematics, and
//! polished by Newton (Levenberg–Marquardt) steps if it misses the target
//! by more than 1e-9 of the reach; only what then meets the tolerance
//! becomes a [`Solution`].

use super::{IkStage, Solution, Solver, Target};
use crate::dls;
use crate::tolerance::tight_position_tolerance;

impl Solver {
    /// The tolerances answers are polished to: 1e-9 of the reach (1e-7 at
    /// most) and 1e-9 rad, or half the solver's tolerance where that is
    /// tighter.
    pub(super) fn tight(&self) -> (f64, f64) {
        let tol = self.options.tolerance;
        (
            tight_position_tolerance(&self.robot).min(0.5 * tol.position),
            1e-9f64.min(0.5 * tol.orientation),
        )
    }

    /// Verifies `q` by FK and polishes it if it misses by more than 1e-9
    /// (1e-7 absolute at most, or half the tolerance). On success the
    /// solution takes `q`'s buffer.
    pub(super) fn finish(
        &self,
        target: &Target,
        q: &mut Vec<f64>,
        stage: IkStage,
        attempts: u32,
    ) -> Option<Solution> {
        let (tight, tight_angle) = self.tight();
        if !self.robot.within_limits(q, 0.0) {
            return None;
        }
        let errors = self.errors(target, q);
        let (pe, oe) = (errors.position, errors.orientation);
        if pe <= tight && oe <= tight_angle {
            return Some(Solution {
                q: std::mem::take(q),
                position_error: pe,
                orientation_error: oe,
                stage,
                polished: false,
                correction: 0.0,
                attempts,
            });
        }
        let mut polished = q.to_vec();
        let weight = self.robot.max_reach().max(f64::MIN_POSITIVE);
        let mut met = dls::refine_weighted(
            &self.robot,
            target,
            &mut polished,
            8,
            tight,
            tight_angle,
            weight,
        );
        let tol = self.options.tolerance;
        if !met {
            // An over-determined target (rounded input, a zero-length link)
            // has no exact solution: balance its position and orientation
            // errors against the tolerance.
            met = dls::refine_weighted(
                &self.robot,
                target,
                &mut polished,
                20,
                0.5 * tol.position,
                0.5 * tol.orientation,
                tol.position / tol.orientation,
            );
        }
        let errors = self.errors(target, &polished);
        let (pe2, oe2) = (errors.position, errors.orientation);
        let correction = polished
            .iter()
            .zip(q.iter())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        // Up to the tolerance, less a margin for the checker's own
        // rounding.
        let within = |pe: f64, oe: f64| pe <= 0.95 * tol.position && oe <= 0.95 * tol.orientation;
        let (q, pe, oe, correction) = if met || within(pe2, oe2) {
            (polished, pe2, oe2, correction)
        } else {
            (q.to_vec(), pe, oe, 0.0)
        };
        within(pe, oe).then_some(Solution {
            q,
            position_error: pe,
            orientation_error: oe,
            stage,
            polished: true,
            correction,
            attempts,
        })
    }
}
