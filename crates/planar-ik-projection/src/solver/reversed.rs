//! The reversed chain, a strategy for pose targets of robots whose first
//! joint is revolute: the chain solved from the target frame back to the
//! base, so that the first joint (often wide) closes the loop instead of
//! the last one.

use planar_geometry::{DVec2, Transform2};
use planar_kinematics::{Joint, JointKind, Robot};

use super::Solver;
use super::attempt::{Chain, Choices};
use crate::angles::fit_angle_eps;
use crate::reach::ChainReach;
use crate::tail::Heading;

/// The chain reversed, for pose targets: from the target frame back to the
/// base (robots whose first joint is revolute).
///
/// B = E T_n^{-1} ... T_1^{-1}, and with T(theta, h)^{-1} = Trans(-h)
/// Rot(-theta) and Trans(-h) = Rot(pi) Trans(h) Rot(-pi) this is
/// E Rot(pi) [Trans(h_n) Rot(-theta_n) Trans(h_{n-1}) ... Trans(h_1)] Rot(-theta_1) Rot(-pi).
/// Regrouped into units Rot(-theta_k) Trans(h_{k-1}), that is a chain from
/// the wrist (heading phi + pi) which must reach the base with its final
/// heading in b + pi + [min_1, max_1]: joint 1 closes the loop. A unit that
/// would carry two variables (revolute k after prismatic k-1) is split into a
/// zero-length revolute unit and a prismatic one; a unit with none is a
/// prismatic unit of fixed stroke. For a long chain with a wide first joint
/// the closing heading interval is wide, where the forward chain's (from the
/// last joint's limits) is narrow.
#[derive(Debug, Clone)]
pub(super) struct Reversed {
    pub(super) joints: Vec<Joint>,
    /// Per reversed unit: the original joint it carries and the sign
    /// (q_original = sign * q_reversed), or `None` for a fixed unit.
    maps: Vec<Option<(usize, f64)>>,
    /// Whether the wrist is fixed (last joint revolute) or the first
    /// reversed unit slides from the end point.
    wrist_fixed: bool,
    /// Turn of dropped trailing zero-length fixed units, added to the
    /// closing heading.
    closing_turn: f64,
    reach: ChainReach,
}

impl Reversed {
    pub(super) fn new(robot: &Robot) -> Option<Reversed> {
        let joints = robot.joints();
        let n = joints.len();
        if n < 2 || !joints[0].is_revolute() {
            return None;
        }
        let mut units = Vec::new();
        let mut maps = Vec::new();
        let last = &joints[n - 1];
        let wrist_fixed = last.is_revolute();
        if !wrist_fixed {
            let [lo, hi] = last.file_limits();
            units.push(Joint::prismatic_deg(0.0, [lo, hi]).ok()?);
            maps.push(Some((n - 1, 1.0)));
        }
        for k in (1..n).rev() {
            let (jk, jprev) = (&joints[k], &joints[k - 1]);
            match (jk.kind(), jprev.kind()) {
                (JointKind::Revolute { .. }, JointKind::Revolute { link }) => {
                    let [lo, hi] = jk.file_limits();
                    units.push(Joint::revolute_deg(link, [-hi, -lo]).ok()?);
                    maps.push(Some((k, -1.0)));
                }
                (JointKind::Revolute { .. }, JointKind::Prismatic { .. }) => {
                    let [lo, hi] = jk.file_limits();
                    units.push(Joint::revolute_deg(0.0, [-hi, -lo]).ok()?);
                    maps.push(Some((k, -1.0)));
                    units.push(Joint::prismatic_deg(0.0, jprev.file_limits()).ok()?);
                    maps.push(Some((k - 1, 1.0)));
                }
                (JointKind::Prismatic { angle }, JointKind::Revolute { link }) => {
                    units.push(Joint::prismatic_deg(-angle.to_degrees(), [link, link]).ok()?);
                    maps.push(None);
                }
                (JointKind::Prismatic { angle }, JointKind::Prismatic { .. }) => {
                    units
                        .push(Joint::prismatic_deg(-angle.to_degrees(), jprev.file_limits()).ok()?);
                    maps.push(Some((k - 1, 1.0)));
                }
            }
        }
        // Trailing fixed units of zero length only turn the heading.
        let mut closing_turn = 0.0;
        while let (Some(None), Some(unit)) = (maps.last(), units.last()) {
            if unit.max_h() > 0.0 {
                break;
            }
            closing_turn += unit.theta(0.0);
            units.pop();
            maps.pop();
        }
        if units.len() < 2 {
            return None;
        }
        let reach = ChainReach::new(&units, units.len());
        Some(Reversed {
            joints: units,
            maps,
            wrist_fixed,
            closing_turn,
            reach,
        })
    }
}

impl Solver {
    /// A pose attempt on the reversed chain (see [`Reversed`]).
    pub(super) fn attempt_reversed(
        &self,
        position: DVec2,
        phi: f64,
        choices: &Choices<'_>,
        prefer: &[f64],
        q: &mut [f64],
    ) -> bool {
        let Some(rev) = &self.reversed else {
            return false;
        };
        let joints = self.robot.joints();
        let n = joints.len();
        let base = self.robot.base();
        let start_point = if rev.wrist_fixed {
            position - joints[n - 1].h(0.0) * DVec2::new(phi.cos(), phi.sin())
        } else {
            position
        };
        let start = Transform2::new(phi + std::f64::consts::PI, start_point);
        let (lo, hi) = (joints[0].min(), joints[0].max());
        let pi_b = base.angle + std::f64::consts::PI - rev.closing_turn;
        let heading: Heading = Some((pi_b + lo, pi_b + hi));
        let to_rev = |(k, map): (usize, &Option<(usize, f64)>)| match map {
            Some((orig, sign)) => sign * prefer[*orig],
            None => rev.joints[k].min(),
        };
        let m = rev.joints.len();
        // The reversed preference and joint vector, on the stack for up to
        // 32 joints (no allocation per attempt).
        let mut stack = [0.0f64; 64];
        let mut heap = Vec::new();
        let scratch: &mut [f64] = if 2 * m <= stack.len() {
            &mut stack[..2 * m]
        } else {
            heap.resize(2 * m, 0.0);
            &mut heap
        };
        for (k, map) in rev.maps.iter().enumerate() {
            let v = to_rev((k, map));
            scratch[k] = v;
            scratch[m + k] = v;
        }
        let (prefer_rev, q_rev) = scratch.split_at_mut(m);
        let prefer_rev: &[f64] = prefer_rev;
        let chain = Chain {
            joints: &rev.joints,
            base: start,
            reach: &rev.reach,
        };
        let Some(c) = self.chain(
            chain,
            m,
            base.translation,
            heading,
            choices,
            prefer_rev,
            q_rev,
            None,
        ) else {
            return false;
        };
        for (v, map) in q_rev.iter().zip(&rev.maps) {
            if let Some((orig, sign)) = map {
                q[*orig] = sign * v;
            }
        }
        match fit_angle_eps(c - pi_b, lo, hi, prefer[0], choices.tol.angle) {
            Some(v) => {
                q[0] = v;
                true
            }
            None => false,
        }
    }
}
