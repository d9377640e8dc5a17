//! Proofs that a target is out of reach: the cheap bounds checked before
//! any attempt (the chain's span, provable on first need, and the sum of
//! the revolute limits), and the exhaustive search of the joint box where
//! the chain has no free choice, which either proves the target
//! unreachable or finds it ([`IkStage::Exhaustive`]).

use planar_geometry::{DVec2, wrap_angle};
use planar_kinematics::JointKind;

use super::{IkStage, Outcome, Solver, Target, Unreachable};
use crate::proof::{self, Verdict};

/// Provable (lower, upper) bounds of the distance from the base to the end
/// (`position`) and, in pose mode, to the centre of joint o (`pose`).
#[derive(Debug, Clone, Copy)]
pub(super) struct Proven {
    position: (f64, f64),
    pose: Option<(f64, f64)>,
}

impl Solver {
    /// Provable bounds of the distances the position chain and, in pose
    /// mode, the chain before joint o span: computed once, on first need,
    /// by the branch and bound of [`proof::span_bounds`].
    pub(super) fn proven(&self) -> &Proven {
        self.proven.get_or_init(|| {
            let gap = 1e-6 * self.robot.max_reach();
            let joints = self.robot.joints();
            Proven {
                position: proof::span_bounds(joints, gap, self.options.span_cells),
                pose: self
                    .pose
                    .as_ref()
                    .map(|p| proof::span_bounds(&joints[..p.o], gap, self.options.span_cells)),
            }
        })
    }

    /// A proof that `target` is out of reach, if a cheap one exists.
    pub(super) fn disprove(&self, target: &Target) -> Option<Unreachable> {
        let base = self.robot.base();
        // Room for the tolerance: a target beyond the reach by less than
        // the tolerance is still met by the stretched arm; and for the
        // rounding of the bounds.
        let tol = self.options.tolerance;
        let margin = 2.0 * tol.position + 1e-12 * self.robot.max_reach();
        let span_check = |distance: f64, (lower, upper): (f64, f64)| {
            if distance > upper + margin {
                Some(Unreachable::TooFar {
                    distance,
                    reach: upper,
                })
            } else if distance < lower - margin {
                Some(Unreachable::TooClose {
                    distance,
                    minimum: lower,
                })
            } else {
                None
            }
        };
        // The trivial bounds first, then, where the distance lies outside
        // the estimated range (so a proof may exist), the proven ones.
        let outside = |distance: f64, (lo, hi): (f64, f64)| distance < lo || distance > hi;
        let distance = (target.position() - base.translation).length();
        if let Some(r) = span_check(distance, self.position.bound[0]) {
            return Some(r);
        }
        let proofs = self.options.span_cells > 0;
        if proofs
            && outside(distance, self.position.estimate[0])
            && let Some(r) = span_check(distance, self.proven().position)
        {
            return Some(r);
        }
        let Target::Pose { position, phi } = *target else {
            return None;
        };
        // The revolute angles must sum to phi - base - fixed turns (mod 2 pi).
        let need = phi - base.angle - self.fixed_turn;
        let (lo, hi) = self.revolute_span;
        let ori_tol = tol.orientation;
        if self.pose.is_none() {
            if wrap_angle(need).abs() > 2.0 * ori_tol {
                return Some(Unreachable::Orientation);
            }
        } else if !crate::angles::angle_fits(need, lo - 2.0 * ori_tol, hi + 2.0 * ori_tol) {
            return Some(Unreachable::Orientation);
        }
        // With no prismatic joint after o, the centre of joint o is fixed.
        if let Some(p) = &self.pose
            && p.o + 1 == self.robot.dof()
            && let JointKind::Revolute { link } = self.robot.joints()[p.o].kind()
        {
            let wrist = position - link * DVec2::new(phi.cos(), phi.sin());
            let d = (wrist - base.translation).length();
            // phi's tolerance moves the wrist too.
            let slack = 2.0 * ori_tol * link;
            let widen = |(lower, upper): (f64, f64)| (lower - slack, upper + slack);
            if let Some(r) = span_check(d, widen(p.reach.bound[0])) {
                return Some(r);
            }
            if proofs
                && outside(d, p.reach.estimate[0])
                && let Some(bounds) = self.proven().pose
                && let Some(r) = span_check(d, widen(bounds))
            {
                return Some(r);
            }
        }
        None
    }

    /// The peeled bound of a pose target: walking back from the target
    /// frame, the centre of joint j is C_j = x - sum_{i >= j} l_i u(c_i),
    /// with c_{n-1} = phi and each earlier heading in an interval that
    /// widens by the limits of the revolute joints passed (l_i a link, or
    /// a stroke within its limits). Projected on a direction d,
    /// (C_j - base) . d >= (x - base) . d - sum_i max l_i cos(c_i - d)
    /// over those intervals, a lower bound of |C_j - base|; when it exceeds
    /// the largest span of the joints before j (the sum of their largest
    /// lengths), no joint vector reaches the target: `TooFar` with that
    /// bound as the distance. Cheap (O(n) per direction) and sound for any
    /// chain; strong where the orientation points the last links away
    /// from the base.
    pub(super) fn peeled_far(&self, target: &Target) -> Option<Unreachable> {
        let Target::Pose { position, phi } = *target else {
            return None;
        };
        let joints = self.robot.joints();
        let n = joints.len();
        let base = self.robot.base().translation;
        let reach = self.robot.max_reach();
        let tol = self.options.tolerance;
        let margin = 2.0 * tol.position + 2.0 * tol.orientation * reach + 1e-12 * reach;
        let offset = position - base;
        let d = offset.try_normalize()?;
        let delta = d.y.atan2(d.x);
        // The largest span of joints[..j], j = 0..=n.
        let mut upper = vec![0.0; n + 1];
        for (j, joint) in joints.iter().enumerate() {
            upper[j + 1] = upper[j] + joint.max_h();
        }
        // Heading interval [lo, hi] of c_j (radians, unwrapped), walking back.
        let (mut lo, mut hi) = (phi, phi);
        let mut along = offset.dot(d);
        // max of cos(c - delta) over c in [lo, hi].
        let best_cos = |lo: f64, hi: f64| -> f64 {
            if hi - lo >= std::f64::consts::TAU || crate::angles::angle_fits(delta, lo, hi) {
                1.0
            } else {
                (lo - delta).cos().max((hi - delta).cos())
            }
        };
        for j in (0..n).rev() {
            let joint = joints[j];
            let c = best_cos(lo, hi);
            // The most that unit j can bring C_j towards the base along d.
            let pull = match joint.kind() {
                JointKind::Revolute { link } => link * c,
                JointKind::Prismatic { .. } => (joint.max() * c).max(joint.min() * c),
            };
            along -= pull.max(f64::NEG_INFINITY);
            if along > upper[j] + margin {
                return Some(Unreachable::TooFar {
                    distance: along,
                    reach: upper[j],
                });
            }
            // c_{j-1} = c_j - theta_j (revolute) or c_j - angle.
            match joint.kind() {
                JointKind::Revolute { .. } => {
                    lo -= joint.max();
                    hi -= joint.min();
                }
                JointKind::Prismatic { angle } => {
                    lo -= angle;
                    hi -= angle;
                }
            }
        }
        None
    }

    /// The exhaustive search of the joint box, for chains with no free
    /// choice (at most three joints) where the closed form found no
    /// branch, even with slack: it either finds an answer within the
    /// tolerance or proves there is none. `None` when undecided (or the
    /// answer found fails verification).
    pub(super) fn exhaustive(&self, target: &Target, attempts: u32) -> Option<Outcome> {
        let (position, phi) = match *target {
            Target::Pose { position, phi } => (position, Some(phi)),
            Target::Position(position) => (position, None),
        };
        match proof::search(
            self.robot.joints(),
            self.robot.base(),
            position,
            phi,
            self.options.tolerance,
            0.95,
            self.options.proof_cells,
        ) {
            Verdict::Met(mut q) => self
                .finish(target, &mut q, IkStage::Exhaustive, attempts)
                .map(Outcome::Solved),
            Verdict::Impossible => Some(Outcome::Unreachable(Unreachable::Exhaustive)),
            Verdict::Undecided => None,
        }
    }
}
