//! One projection attempt: the paper's method with given free choices.
//! [`Solver::attempt`] places the last revolute joint by the orientation
//! (Section 2.2, with the optional second peel) and [`Solver::chain`]
//! solves a position chain: its free joints steered one after the other
//! from the base (Eqs. (3)–(4)), its last two joints in closed form by the
//! private `tail` module (Section 2.3 step 3).

use planar_geometry::{DVec2, Transform2};
use planar_kinematics::Joint;

use super::IkMethod;
use super::joint::{single, steer};
use super::{Solver, Target};
use crate::angles::{Tol, fit_angle, fit_angle_eps};
use crate::reach::ChainReach;
use crate::tail::{self, Heading};

/// Free choices of one projection attempt.
pub(super) struct Choices<'a> {
    /// lambda per joint (free joints, and strokes after joint o).
    pub(super) lambda: &'a [f64],
    /// Take the other side of the target, per joint.
    pub(super) flip: &'a [bool],
    /// Set the joint to `min + lambda (max - min)` instead of steering it.
    pub(super) uniform: &'a [bool],
    /// Keep the free joints at `prefer` instead of steering them.
    pub(super) hold: bool,
    /// With `hold`: choose the tail's branch by the distance of the whole
    /// joint vector from `prefer` ([`SeedPolicy::Nearest`]), not by the
    /// tail's own two joints.
    ///
    /// [`SeedPolicy::Nearest`]: super::SeedPolicy::Nearest
    pub(super) nearest: bool,
    /// Pose mode: also choose the heading after joint o - 1 (the second
    /// peel) ...
    pub(super) peel: bool,
    /// ... at this fraction of the interval joint o allows.
    pub(super) mu: f64,
    /// Steer revolute joints first by direction (present the target where
    /// the rest of the chain reaches best), then by distance.
    pub(super) aim_first: bool,
    /// Pose mode: solve the reversed chain (see
    /// [`Reversed`](super::reversed::Reversed)).
    pub(super) reversed: bool,
    /// Slacks of the closed form (tight, or loose to decide `unreachable`).
    pub(super) tol: Tol,
}

/// A chain to solve: its joints, base pose and reach estimates.
#[derive(Clone, Copy)]
pub(super) struct Chain<'a> {
    pub(super) joints: &'a [Joint],
    pub(super) base: Transform2,
    pub(super) reach: &'a ChainReach,
}

impl Solver {
    /// The forward chain with reach `reach`.
    fn forward<'a>(&'a self, reach: &'a ChainReach) -> Chain<'a> {
        Chain {
            joints: self.robot.joints(),
            base: self.robot.base(),
            reach,
        }
    }

    /// One projection attempt; fills `q` and reports whether the chain closed
    /// within limits (not yet verified by FK).
    pub(super) fn attempt(
        &self,
        target: &Target,
        choices: &Choices<'_>,
        prefer: &[f64],
        q: &mut [f64],
    ) -> bool {
        let joints = self.robot.joints();
        let n = joints.len();
        match (*target, &self.pose) {
            (Target::Position(p), _) => self
                .chain(
                    self.forward(&self.position),
                    n,
                    p,
                    None,
                    choices,
                    prefer,
                    q,
                    None,
                )
                .is_some(),
            (Target::Pose { position, phi }, _) if choices.reversed && self.reversed.is_some() => {
                self.attempt_reversed(position, phi, choices, prefer, q)
            }
            (Target::Pose { position, .. }, None) => {
                // No revolute joint: the orientation is fixed (checked in
                // `disprove`); meet the position.
                self.chain(
                    self.forward(&self.position),
                    n,
                    position,
                    None,
                    choices,
                    prefer,
                    q,
                    None,
                )
                .is_some()
            }
            (Target::Pose { position, phi }, Some(setup)) => {
                let o = setup.o;
                // Headings after each joint from o on, backwards from phi.
                let later_turn: f64 = joints[o + 1..].iter().map(|j| j.theta(0.0)).sum();
                let c_o = phi - later_turn;
                let mut wrist = position;
                let mut c = c_o;
                for (k, j) in joints.iter().enumerate().skip(o + 1) {
                    c += j.theta(0.0);
                    let s = j.min() + choices.lambda[k] * (j.max() - j.min());
                    let s = if choices.hold { prefer[k] } else { s };
                    q[k] = s;
                    wrist -= s * DVec2::new(c.cos(), c.sin());
                }
                let jo = &joints[o];
                wrist -= jo.h(0.0) * DVec2::new(c_o.cos(), c_o.sin());
                let (lo, hi) = (c_o - jo.max(), c_o - jo.min());
                let peel = choices.peel && o >= 3 && joints[o - 1].is_revolute();
                let c_before = if peel {
                    // Second peel: choose the heading after joint o - 1 inside
                    // the interval joint o allows, which fixes the centre of
                    // joint o - 1 too; the chain [0, o - 1) meets that.
                    let j = &joints[o - 1];
                    let eta = if choices.hold {
                        let seeded: f64 = self.robot.base().angle
                            + joints[..o]
                                .iter()
                                .zip(prefer)
                                .map(|(j, &v)| j.theta(v))
                                .sum::<f64>();
                        fit_angle(seeded, lo, hi, seeded).unwrap_or(0.5 * (lo + hi))
                    } else {
                        lo + choices.mu * (hi - lo).min(std::f64::consts::TAU)
                    };
                    let inner = wrist - j.h(0.0) * DVec2::new(eta.cos(), eta.sin());
                    let heading: Heading = Some((eta - j.max(), eta - j.min()));
                    let Some(reach) = &setup.reach_peeled else {
                        return false;
                    };
                    // Held at the seed: each tail branch judged with the
                    // values joints o - 1 and o then take.
                    let rest = |c: f64| {
                        let v = fit_angle_eps(
                            eta - c,
                            j.min(),
                            j.max(),
                            prefer[o - 1],
                            choices.tol.angle,
                        )?;
                        Some((v - prefer[o - 1]).powi(2))
                    };
                    let Some(c) = self.chain(
                        self.forward(reach),
                        o - 1,
                        inner,
                        heading,
                        choices,
                        prefer,
                        q,
                        Some(&rest),
                    ) else {
                        return false;
                    };
                    let Some(v) =
                        fit_angle_eps(eta - c, j.min(), j.max(), prefer[o - 1], choices.tol.angle)
                    else {
                        return false;
                    };
                    q[o - 1] = v;
                    eta
                } else {
                    let heading: Heading = Some((lo, hi));
                    // Held at the seed: each tail branch judged with the
                    // value joint o then takes.
                    let rest = |c: f64| {
                        let v = fit_angle_eps(
                            c_o - c,
                            jo.min(),
                            jo.max(),
                            prefer[o],
                            choices.tol.angle,
                        )?;
                        Some((v - prefer[o]).powi(2))
                    };
                    let Some(c) = self.chain(
                        self.forward(&setup.reach),
                        o,
                        wrist,
                        heading,
                        choices,
                        prefer,
                        q,
                        Some(&rest),
                    ) else {
                        return false;
                    };
                    c
                };
                match fit_angle_eps(
                    c_o - c_before,
                    jo.min(),
                    jo.max(),
                    prefer[o],
                    choices.tol.angle,
                ) {
                    Some(v) => {
                        q[o] = v;
                        true
                    }
                    None => false,
                }
            }
        }
    }

    /// Solves the position chain [0, k) for its end (the centre of joint k,
    /// or the end point) to reach `target`, with the heading after joint
    /// k - 1 in `heading`. Returns that heading.
    ///
    /// Which branch of the closed-form tail: held at the seed and judged
    /// whole (`choices.hold` and `choices.nearest`), the one whose joint
    /// vector is nearest
    /// `prefer` (squared Euclidean distance, internal units): the tail's
    /// two joints plus `rest(heading)`, the squared move of the joints the
    /// caller sets from the heading (joint o in pose mode; `None` from
    /// `rest` rules the branch out, as joint o's limits do). Otherwise the
    /// branch nearest `prefer` in the tail's own two joints (L1).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn chain(
        &self,
        chain: Chain<'_>,
        k: usize,
        target: DVec2,
        heading: Heading,
        choices: &Choices<'_>,
        prefer: &[f64],
        q: &mut [f64],
        rest: Option<&dyn Fn(f64) -> Option<f64>>,
    ) -> Option<f64> {
        let Chain {
            joints,
            base,
            reach,
        } = chain;
        let mut centre = base.translation;
        let mut c = base.angle;
        let heading_ok = |h: f64| {
            heading
                .is_none_or(|(lo, hi)| crate::angles::angle_fits_eps(h, lo, hi, choices.tol.angle))
        };
        match k {
            0 => {
                return ((target - centre).length() <= choices.tol.length && heading_ok(c))
                    .then_some(c);
            }
            1 => {
                return single(
                    &joints[0],
                    centre,
                    c,
                    target,
                    heading,
                    prefer[0],
                    choices.tol,
                    &mut q[0],
                );
            }
            _ => {}
        }
        for i in 0..k - 2 {
            let joint = &joints[i];
            let v = if choices.hold {
                prefer[i]
            } else if choices.uniform[i] {
                joint.min() + choices.lambda[i] * (joint.max() - joint.min())
            } else {
                let (dmin, dmax) = reach.estimate[i + 1];
                let want = dmin + choices.lambda[i] * (dmax - dmin);
                let aim = (self.options.method != IkMethod::Paper)
                    .then(|| (reach.direction[i + 1], reach.direction_unit[i + 1]));
                steer(
                    joint,
                    centre,
                    c,
                    target,
                    want,
                    (dmin, dmax),
                    aim,
                    choices.aim_first,
                    choices.flip[i],
                    prefer[i],
                )
            };
            q[i] = v;
            c += joint.theta(v);
            centre += joint.h(v) * DVec2::new(c.cos(), c.sin());
        }
        let sols = tail::solve(
            &joints[k - 2],
            &joints[k - 1],
            centre,
            c,
            target,
            heading,
            [prefer[k - 2], prefer[k - 1]],
            choices.tol,
        );
        let best = if choices.hold && choices.nearest {
            // The nearest whole configuration (the free joints are the
            // seed's, the same for every branch).
            sols.iter()
                .filter_map(|s| {
                    let more = rest.map_or(Some(0.0), |f| f(s.heading))?;
                    let d = (s.qa - prefer[k - 2]).powi(2) + (s.qb - prefer[k - 1]).powi(2);
                    Some((d + more, s))
                })
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .map(|(_, s)| s)?
        } else {
            sols.iter().min_by(|a, b| {
                let da = (a.qa - prefer[k - 2]).abs() + (a.qb - prefer[k - 1]).abs();
                let db = (b.qa - prefer[k - 2]).abs() + (b.qb - prefer[k - 1]).abs();
                da.total_cmp(&db)
            })?
        };
        q[k - 2] = best.qa;
        q[k - 1] = best.qb;
        Some(best.heading)
    }
}
