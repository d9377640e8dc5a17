//! The exact decision of a target the search did not meet: the boundary
//! curves of the workspace the target lives in (the constant-orientation
//! workspace at its phi for a pose target, the free-orientation workspace
//! for a position target; [`crate::oriented`], [`crate::boundary`]).
//!
//! # The proof
//! W is compact and every point of its boundary lies on the curves (the
//! enumeration is complete). A segment from the target x to a point y
//! that meets no curve holds no boundary point, so membership is the same
//! all along it: when y is provably out of reach (beyond the maximum
//! reach, or inside the proven minimum of [`Solver::disprove`]), so is x.
//! The tolerance: no curve passes within tol.position + reach
//! tol.orientation of x (a conservative test,
//! [`crate::boundary::BoundaryCurves::near`]), so the disc of that radius
//! about x holds no boundary point either, and being connected and outside
//! at its centre it misses W. An answer within the tolerance would end
//! within tol.position of x at an orientation within tol.orientation of
//! phi; turning its joints back to phi moves the end by at most the reach
//! times that, into W and into the disc: so no joint vector comes within
//! the tolerance of x. The segments tried are the ray from x away from the base
//! and seven more directions round it, each to beyond the maximum reach,
//! and the segment to the point whose distance from the base is provably
//! too small (the base itself for a position target, the point that puts
//! the last joint's centre on the base for a pose target), when that point
//! is proven out of reach.
//!
//! # The witnesses
//! Where no segment is free the target may be reachable: the crossings of
//! the radial ray nearest it carry configurations reaching the boundary
//! near it, and continuation from them (seeded solves at points stepping
//! from the crossing to the target) finds a solution where the segment
//! between them lies in W.

use std::sync::Arc;

use planar_geometry::DVec2;
use planar_kinematics::{JointKind, Target};

use super::{Solver, Unreachable};
use crate::boundary::{BoundaryCurves, Candidate};
use crate::oriented::{OrientedCurves, OrientedFamilies};

/// The most movable joints for which the solver enumerates the boundary
/// curves (see [`Solver::decide`]); chains with more are left to the
/// search and the fallback, as before.
pub(crate) const MAX_CURVE_JOINTS: usize = 14;

/// The curves of a target's workspace.
pub(super) enum Curves {
    /// The free-orientation workspace (position targets).
    Position(Arc<BoundaryCurves>),
    /// The constant-orientation workspace at the target's phi.
    Oriented(OrientedCurves),
}

impl Curves {
    fn on_segment(&self, solver: &Solver, origin: DVec2, u: DVec2, len: f64) -> Vec<Candidate> {
        match self {
            Curves::Position(c) => c.on_segment(&solver.robot, origin, u, len),
            Curves::Oriented(c) => c.on_segment(&solver.robot, origin, u, len),
        }
    }

    fn meets_segment(&self, solver: &Solver, origin: DVec2, u: DVec2, len: f64) -> bool {
        match self {
            Curves::Position(c) => c.meets_segment(&solver.robot, origin, u, len),
            Curves::Oriented(c) => c.meets_segment(&solver.robot, origin, u, len),
        }
    }

    fn near(&self, solver: &Solver, point: DVec2, margin: f64) -> bool {
        match self {
            Curves::Position(c) => c.near(&solver.robot, point, margin),
            Curves::Oriented(c) => c.near(point, margin),
        }
    }
}

/// What the decision found.
pub(super) enum Decision {
    /// Met, by continuation from a crossing.
    Solved(super::Solution),
    /// Proven out of reach.
    Unreachable(Unreachable),
    /// Neither: the target is enclosed by curves.
    Open,
}

impl Solver {
    /// The position workspace's curves, enumerated on first need; `None`
    /// where the enumeration is incomplete.
    fn position_curves(&self) -> Option<Arc<BoundaryCurves>> {
        self.position_curves
            .get_or_init(|| {
                if !self.curves_affordable() {
                    return None;
                }
                let curves = BoundaryCurves::new(&self.robot);
                curves.is_complete().then(|| Arc::new(curves))
            })
            .clone()
    }

    /// Whether the enumeration is worth starting: at most
    /// [`MAX_CURVE_JOINTS`] movable joints. Its work grows like 3^n, and
    /// past some 14 joints it runs into its budget (about a second) and
    /// ends incomplete: a long chain would pay that on its first hard
    /// target for nothing.
    fn curves_affordable(&self) -> bool {
        let movable = self.robot.joints().iter().filter(|j| j.min() < j.max());
        movable.count() <= MAX_CURVE_JOINTS
    }

    /// The orientation-free part of the constant-orientation curves, on
    /// first need; `None` where incomplete.
    fn oriented_families(&self) -> Option<Arc<OrientedFamilies>> {
        self.oriented_families
            .get_or_init(|| {
                if !self.curves_affordable() {
                    return None;
                }
                let families = OrientedFamilies::new(&self.robot);
                families.is_complete().then(|| Arc::new(families))
            })
            .clone()
    }

    /// The curves of `target`'s workspace, `None` where they are not
    /// complete.
    pub(super) fn curves_for(&self, target: &Target) -> Option<Curves> {
        match *target {
            Target::Position(_) => self.position_curves().map(Curves::Position),
            Target::Pose { phi, .. } => {
                let curves = self.oriented_families()?.at_lean(&self.robot, phi);
                curves.is_complete().then_some(Curves::Oriented(curves))
            }
        }
    }

    /// The exact decision (see the module docs): a solution found by
    /// continuation from the boundary's crossings near the target, a proof
    /// that it is out of reach, or `Open` (enclosed by curves, and no
    /// continuation met it). `None` where the curves are not complete (a
    /// budget ran out) or turned off.
    ///
    /// In order: the radial ray's crossings (none, and no curve near the
    /// target: the proof); continuation from the two nearest (most targets
    /// that get here and are reachable are met so); the seven other
    /// directions and the segment to the too-close point; continuation
    /// from the next crossings, on the ray towards the base as well.
    pub(super) fn decide(&self, target: &Target, attempts: u32) -> Option<Decision> {
        if !self.options.boundary_proofs {
            return None;
        }
        let curves = self.curves_for(target)?;
        let x = target.position();
        let base = self.robot.base().translation;
        let reach = self.robot.max_reach();
        let tol = self.options.tolerance;
        // The tolerance of the answer, the orientation's (turning the end
        // by tol.orientation moves it by at most the reach times that), and
        // room for rounding.
        let margin = 2.0 * tol.position + 2.0 * tol.orientation * reach + 1e-12 * reach;
        let offset = x - base;
        let radial = offset.try_normalize().unwrap_or(DVec2::X);
        // Long enough to end beyond the maximum reach: |y - base| >= len -
        // |x - base|.
        let len = offset.length() + reach + 2.0 * margin;
        // The disc the proof must clear is smaller: an answer within the
        // tolerance puts the end within tol.position of x at an
        // orientation within tol.orientation of phi, and turning the
        // joints back by that moves the end by at most the reach times it,
        // to a point of W_phi; so W_phi misses the disc of radius
        // tol.position + reach tol.orientation (with room for rounding)
        // about an unreachable x. The doubled margin left a snake-12 box
        // target 4e-6 from the nearest curve unproven (issue 21).
        let room = tol.position + tol.orientation * reach + 1e-12 * reach;
        let clear = !curves.near(self, x, room);
        let mut outward = curves.on_segment(self, x, radial, len);
        if clear && outward.is_empty() {
            return Some(Decision::Unreachable(Unreachable::Exhaustive));
        }
        outward.sort_by(|a, b| a.r.total_cmp(&b.r));
        // One direct step from the nearest crossings first: cheap, and it
        // meets most reachable targets that get here.
        for witness in outward.iter().take(2) {
            if let Some(s) = self.continue_from(target, witness, 1, attempts) {
                return Some(Decision::Solved(s));
            }
        }
        if clear {
            for k in [1, 7, 2, 6, 3, 5, 4] {
                let u =
                    DVec2::from_angle(f64::from(k) * std::f64::consts::FRAC_PI_4).rotate(radial);
                if !curves.meets_segment(self, x, u, len) {
                    return Some(Decision::Unreachable(Unreachable::Exhaustive));
                }
            }
            // To the point that is provably too close, if there is one.
            if let Some(y) = self.too_close_point(target)
                && let Some(proof) = self.disprove(&match *target {
                    Target::Pose { phi, .. } => Target::Pose { position: y, phi },
                    Target::Position(_) => Target::Position(y),
                })
                && matches!(proof, Unreachable::TooClose { .. })
            {
                let d = y - x;
                let meets = d
                    .try_normalize()
                    .is_some_and(|u| curves.meets_segment(self, x, u, d.length()));
                if !meets {
                    return Some(Decision::Unreachable(proof));
                }
            }
        }
        let mut inward = curves.on_segment(self, x, -radial, len);
        inward.sort_by(|a, b| a.r.total_cmp(&b.r));
        let rest = outward.iter().take(1).chain(inward.iter().take(1));
        for witness in rest {
            if let Some(s) = self.continue_from(target, witness, 4, attempts) {
                return Some(Decision::Solved(s));
            }
        }
        Some(Decision::Open)
    }

    /// The point whose distance from the base a [`Unreachable::TooClose`]
    /// proof would judge: the base for a position target; for a pose
    /// target whose last joint is revolute, the point that puts that
    /// joint's centre on the base.
    fn too_close_point(&self, target: &Target) -> Option<DVec2> {
        let base = self.robot.base().translation;
        match *target {
            Target::Position(_) => Some(base),
            Target::Pose { phi, .. } => {
                let p = self.pose.as_ref()?;
                if p.o + 1 != self.robot.dof() {
                    return None;
                }
                let JointKind::Revolute { link } = self.robot.joints()[p.o].kind() else {
                    return None;
                };
                Some(base + link * DVec2::from_angle(phi))
            }
        }
    }
}

impl Solver {
    /// Continuation from a boundary crossing's configuration to `target`:
    /// Levenberg–Marquardt steps (up to 30 each) at `steps` points stepping
    /// from the crossing to the target, then verification
    /// ([`super::IkStage::Repair`]). `None` where the last is not met.
    pub(super) fn continue_from(
        &self,
        target: &Target,
        witness: &Candidate,
        steps: u32,
        attempts: u32,
    ) -> Option<super::Solution> {
        let (tight, tight_angle) = self.tight();
        let mut q = witness.q.clone();
        let start = self.robot.fk(&q).translation;
        let end = target.position();
        for k in 1..=steps {
            let t = f64::from(k) / f64::from(steps);
            let position = start.lerp(end, t);
            let step = match *target {
                Target::Pose { phi, .. } => Target::Pose { position, phi },
                Target::Position(_) => Target::Position(position),
            };
            crate::dls::refine(&self.robot, &step, &mut q, 30, tight, tight_angle);
        }
        self.finish(target, &mut q, super::IkStage::Repair, attempts)
    }
}

impl Solver {
    /// Builds now what the proofs of unreachability build on first need:
    /// the boundary curves of the position workspace and the
    /// orientation-free part of the constant-orientation ones (when
    /// [`IkOptions::boundary_proofs`](super::IkOptions::boundary_proofs)),
    /// and the proven span bounds. A solve never needs this call; it moves
    /// the one-time cost out of the first target that needs it (a batch
    /// timed per target, a latency-bound caller).
    pub fn prepare_proofs(&self) {
        self.prepare_proofs_inner();
    }

    /// The exhaustive search of the joint box alone (module `proof`, at most
    /// [`IkOptions::proof_cells`](super::IkOptions::proof_cells) cells):
    /// a solution within the tolerance, a proof that none exists
    /// ([`Unreachable::Exhaustive`]), or `Failed` when the cells ran out
    /// (or the target is not finite). Cheap for a target far from the
    /// workspace (whole cells are ruled out at once) and for short
    /// chains; the cost grows with the dimension of the box and the
    /// nearness of the boundary. The workspace decides its base point
    /// with it.
    pub fn search_joint_box(&self, target: &Target) -> super::Outcome {
        let target = match *target {
            Target::Pose { position, phi } if position.is_finite() && phi.is_finite() => {
                Target::Pose {
                    position,
                    phi: planar_geometry::wrap_angle(phi),
                }
            }
            Target::Position(position) if position.is_finite() => *target,
            _ => return super::Outcome::Failed,
        };
        if self.options.proof_cells == 0 {
            return super::Outcome::Failed;
        }
        self.exhaustive(&target, 0)
            .unwrap_or(super::Outcome::Failed)
    }

    fn prepare_proofs_inner(&self) {
        if self.options.boundary_proofs {
            let _ = self.position_curves();
            if self.pose.is_some() {
                let _ = self.oriented_families();
            }
        }
        if self.options.span_cells > 0 {
            let _ = self.proven();
        }
    }
}
