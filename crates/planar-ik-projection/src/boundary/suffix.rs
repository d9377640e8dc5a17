//! The suffix enumeration behind [`BoundaryCurves`](super::BoundaryCurves):
//! the critical configurations of the joints after a family's sweeping
//! joint (pieces aligned on one line, free prismatic joints across it),
//! with the second-order (inertia) tests that prune them.

use super::*;

/// The piece being accumulated during the suffix enumeration.
#[derive(Debug, Clone, Copy)]
pub(super) struct Piece {
    /// The free revolute joint at its start whose angle aligns it, or `None`
    /// for the first piece (from the sweeping joint).
    pub(super) anchor: Option<usize>,
    /// Frame angle (relative to the sweeping joint's frame) before the
    /// anchor turns.
    pub(super) before: f64,
    /// The piece's vector so far, in the anchor's turned frame, without the
    /// free prismatic joint's contribution.
    pub(super) a: DVec2,
    /// Rotation of the current frame relative to the anchor's turned frame.
    pub(super) rot: f64,
    /// A free prismatic joint in this piece: its index and unit direction
    /// in the anchor's turned frame.
    pub(super) pending: Option<(usize, DVec2)>,
    /// Earlier anchors whose pieces had length zero: they turn about the
    /// same centre as this anchor, so their ranges add to its own
    /// (placeholders at their minima).
    pub(super) slack: u64,
}

/// A critical configuration of the joints after the sweeping one.
#[derive(Debug, Clone)]
pub(super) struct SuffixFamily {
    /// Joint values (those before and at s are placeholders).
    pub(super) q: Vec<f64>,
    /// The end relative to p_s, in the sweeping frame.
    pub(super) end: DVec2,
    /// Outward normals (+n, -n) the suffix allows.
    pub(super) normals: [bool; 2],
    /// Anchors that turn with the sweep.
    pub(super) sweep_slack: u64,
}

/// Shared state of one suffix enumeration.
pub(super) struct Suffix<'r> {
    pub(super) robot: &'r Robot,
    pub(super) s: usize,
    pub(super) prismatic_sweep: bool,
    pub(super) q: Vec<f64>,
    pub(super) states: Vec<State>,
    /// Completed suffixes.
    pub(super) out: Vec<SuffixFamily>,
    pub(super) complete: bool,
    /// Anchors that turn with the sweep (the first piece had length zero).
    pub(super) sweep_slack: u64,
    /// Work left of the enumeration's budget ([`WORK_BUDGET`]).
    pub(super) budget: usize,
    pub(super) scale: f64,
}

/// What a closed piece hands on: the position of its end (relative to p_s,
/// sweeping frame), the frame angle there, the line, and the joints whose
/// turning merges into the next anchor's (zero-length pieces).
pub(super) type Next<'a, 'r> = &'a mut dyn FnMut(&mut Suffix<'r>, DVec2, f64, Option<DVec2>, u64);

/// Total range width of the joints in `mask`.
pub(super) fn width(robot: &Robot, mask: u64) -> f64 {
    robot
        .joints()
        .iter()
        .enumerate()
        .filter(|(k, _)| mask >> k & 1 == 1)
        .map(|(_, j)| j.max() - j.min())
        .sum()
}

/// Sets the joints in `mask` (placeholders at their minimum) to share
/// `extra` radians of turning beyond their minima, in order.
pub(super) fn distribute(robot: &Robot, q: &mut [f64], mask: u64, mut extra: f64) {
    for (k, joint) in robot.joints().iter().enumerate() {
        if mask >> k & 1 == 1 {
            let add = extra.clamp(0.0, joint.max() - joint.min());
            q[k] = joint.min() + add;
            extra -= add;
        }
    }
}

impl<'r> Suffix<'r> {
    /// Closes `piece` at an anchor or at the end (`at_end`): fixes the
    /// anchor's angle (two choices) and the free prismatic value, then
    /// calls `next`.
    pub(super) fn close(
        &mut self,
        piece: Piece,
        pos: DVec2,
        ell: Option<DVec2>,
        at_end: bool,
        next: Next<'_, 'r>,
    ) {
        let eps = POSITION_EPS * self.scale;
        let zero = ZERO_LENGTH * self.scale;
        let robot = self.robot;
        let Some(f) = piece.anchor else {
            // The first piece of a revolute sweep sets the line; the piece
            // before the first anchor of a prismatic sweep is free.
            let mut v = piece.a;
            let mut ell = ell;
            if let Some((j, d)) = piece.pending {
                if self.prismatic_sweep {
                    // Must slide along the sweep; a parallel slide only
                    // extends it (degenerate), any other is not critical.
                    if d.y.abs() <= ANGLE_EPS {
                        self.complete = false;
                    }
                    return;
                }
                let joint = robot.joints()[j];
                let Some(t) = fit_linear(-piece.a.dot(d), joint.min(), joint.max(), eps) else {
                    return;
                };
                self.q[j] = t;
                v = piece.a + t * d;
                ell = Some(if v.length() > zero {
                    v / v.length()
                } else {
                    d.perp()
                });
            } else if !self.prismatic_sweep {
                if v.length() <= zero {
                    if at_end {
                        // The end sits on the sweeping centre: a point.
                        next(self, pos, piece.rot, None, 0);
                        return;
                    }
                    // The next anchor sits on p_s and turns with the sweep.
                    next(self, pos, piece.rot, None, 0);
                    return;
                }
                ell = Some(v / v.length());
            }
            next(self, pos + v, piece.rot, ell, 0);
            return;
        };
        let joint = robot.joints()[f];
        let slack = width(robot, piece.slack);
        let Some(ell) = ell else {
            // The first piece had length zero: this anchor turns with the
            // sweep (its minimum is the placeholder) and sets the line.
            if piece.slack != 0 {
                self.complete = false;
                return;
            }
            self.q[f] = joint.min();
            let turned = piece.before + joint.min();
            if let Some((j, d)) = piece.pending {
                // As for a first piece: the slide is perpendicular to the
                // line through p_s.
                let pj = robot.joints()[j];
                let Some(t) = fit_linear(-piece.a.dot(d), pj.min(), pj.max(), eps) else {
                    return;
                };
                self.q[j] = t;
                let v = rotate(piece.a + t * d, turned);
                let line = if v.length() > zero {
                    v / v.length()
                } else {
                    rotate(d.perp(), turned)
                };
                self.sweep_slack |= 1 << f;
                next(self, pos + v, turned + piece.rot, Some(line), 0);
                self.sweep_slack &= !(1 << f);
                return;
            }
            if piece.a.length() <= zero {
                if at_end {
                    // The end sits on the sweeping centre: a point.
                    self.sweep_slack |= 1 << f;
                    next(self, pos, piece.before + joint.min() + piece.rot, None, 0);
                    self.sweep_slack &= !(1 << f);
                    return;
                }
                // Still on p_s: this anchor turns with the sweep as well.
                self.sweep_slack |= 1 << f;
                next(self, pos, piece.before + joint.min() + piece.rot, None, 0);
                self.sweep_slack &= !(1 << f);
                return;
            }
            let world = rotate(piece.a, turned);
            self.sweep_slack |= 1 << f;
            next(
                self,
                pos + world,
                turned + piece.rot,
                Some(world / world.length()),
                0,
            );
            self.sweep_slack &= !(1 << f);
            return;
        };
        let base_angle = match piece.pending {
            // Turn the slide perpendicular to the line.
            Some((_, d)) => angle_of(ell) + FRAC_PI_2 - angle_of(d) - piece.before,
            None => {
                if piece.a.length() <= zero {
                    // A piece of length zero: the anchor's angle does not
                    // move the next point; at the end it moves nothing, in
                    // the middle it merges with the next anchor's.
                    self.q[f] = joint.min();
                    let turned = piece.before + joint.min() + piece.rot;
                    next(self, pos, turned, Some(ell), piece.slack | 1 << f);
                    return;
                }
                angle_of(ell) - angle_of(piece.a) - piece.before
            }
        };
        let mut seen: Option<f64> = None;
        for flip in [0.0, PI] {
            let Some(total) = fit(
                base_angle + flip,
                joint.min(),
                joint.max() + slack,
                ANGLE_EPS,
            ) else {
                continue;
            };
            if seen.is_some_and(|s| (s - total).abs() <= ANGLE_EPS) {
                continue;
            }
            seen = Some(total);
            let mut v = piece.a;
            if let Some((j, d)) = piece.pending {
                let pj = robot.joints()[j];
                let Some(t) = fit_linear(-piece.a.dot(d), pj.min(), pj.max(), eps) else {
                    continue;
                };
                self.q[j] = t;
                v = piece.a + t * d;
            }
            let theta = total.clamp(joint.min(), joint.max());
            self.q[f] = theta;
            distribute(robot, &mut self.q, piece.slack, total - theta);
            let turned = piece.before + total;
            next(
                self,
                pos + rotate(v, turned),
                turned + piece.rot,
                Some(ell),
                0,
            );
        }
        distribute(robot, &mut self.q, piece.slack, 0.0);
    }

    /// Visits joint `j` (> s) with the current piece, the position of the
    /// piece's anchor relative to p_s and the line, if known.
    pub(super) fn visit(&mut self, j: usize, piece: Piece, pos: DVec2, ell: Option<DVec2>) {
        let n = self.robot.dof();
        if !self.spend(1) {
            return;
        }
        if j == n {
            self.close(piece, pos, ell, true, &mut |me, end, _, ell, _| {
                me.finish(end, ell);
            });
            return;
        }
        let joint = self.robot.joints()[j];
        let fixed = joint.min() == joint.max();
        for state in [State::Min, State::Max, State::Free] {
            if fixed && state != State::Min {
                continue;
            }
            if state == State::Free && j >= MAX_JOINTS {
                // The merge masks hold 64 joints (checked before the
                // enumeration starts; kept for the masks' sake).
                self.complete = false;
                continue;
            }
            self.states[j] = state;
            match (joint.kind(), state) {
                (JointKind::Revolute { link }, State::Min | State::Max) => {
                    let v = if state == State::Min {
                        joint.min()
                    } else {
                        joint.max()
                    };
                    self.q[j] = v;
                    let rot = piece.rot + v;
                    let next = Piece {
                        a: piece.a + link * dir(rot),
                        rot,
                        ..piece
                    };
                    self.visit(j + 1, next, pos, ell);
                }
                (JointKind::Prismatic { angle }, State::Min | State::Max) => {
                    let v = if state == State::Min {
                        joint.min()
                    } else {
                        joint.max()
                    };
                    self.q[j] = v;
                    let rot = piece.rot + angle;
                    let next = Piece {
                        a: piece.a + v * dir(rot),
                        rot,
                        ..piece
                    };
                    self.visit(j + 1, next, pos, ell);
                }
                (JointKind::Prismatic { angle }, State::Free) => {
                    let rot = piece.rot + angle;
                    if let Some((_, d)) = piece.pending {
                        // Two free slides in one piece: a higher-dimensional
                        // family when parallel, none otherwise.
                        if d.perp_dot(dir(rot)).abs() <= ANGLE_EPS {
                            self.complete = false;
                        }
                        continue;
                    }
                    let next = Piece {
                        rot,
                        pending: Some((j, dir(rot))),
                        ..piece
                    };
                    self.visit(j + 1, next, pos, ell);
                }
                (JointKind::Revolute { link }, State::Free) => {
                    // Joint j is a new anchor: close the current piece there.
                    self.close(
                        piece,
                        pos,
                        ell,
                        false,
                        &mut |me, centre, frame, ell, slack| {
                            let next = Piece {
                                anchor: Some(j),
                                before: frame,
                                a: DVec2::new(link, 0.0),
                                rot: 0.0,
                                pending: None,
                                slack,
                            };
                            me.visit(j + 1, next, centre, ell);
                        },
                    );
                }
            }
        }
        self.states[j] = State::Min;
        self.q[j] = joint.min();
    }

    /// Spends `cost` of the budget: `false`, and the enumeration marked
    /// incomplete (which stops it), when it is spent or was already.
    pub(super) fn spend(&mut self, cost: usize) -> bool {
        if !self.complete || self.budget < cost {
            self.budget = 0;
            self.complete = false;
            return false;
        }
        self.budget -= cost;
        true
    }

    /// Records a complete suffix after the sign test of its joints at
    /// limits.
    pub(super) fn finish(&mut self, end: DVec2, _ell: Option<DVec2>) {
        let n = self.robot.dof();
        if !self.spend(n - self.s) {
            return;
        }
        let normal = if self.prismatic_sweep {
            // Left normal of the slide direction, which is +x in the sweeping
            // frame.
            DVec2::new(0.0, 1.0)
        } else {
            if end.length() <= ZERO_LENGTH * self.scale {
                // The end stays on p_s: the family's image is that point,
                // which can be the whole workspace of a degenerate chain.
                if !self.spend(n + OVERHEAD) {
                    return;
                }
                self.out.push(SuffixFamily {
                    q: self.q.clone(),
                    end: DVec2::ZERO,
                    normals: [true, true],
                    sweep_slack: self.sweep_slack,
                });
                return;
            }
            end / end.length()
        };
        // Joint centres and columns of the suffix in the sweeping frame
        // (theta_s = 0, h_s = 0 for a prismatic sweep).
        let mut q = self.q.clone();
        q[self.s] = 0.0;
        let joints = self.robot.joints();
        // Start so that the sweeping frame is the reference (a prismatic
        // sweep's fixed angle is part of it).
        let mut c = -joints[self.s].theta(0.0);
        let mut p = DVec2::ZERO;
        let mut centres = Vec::with_capacity(n - self.s + 1);
        let mut frames = Vec::with_capacity(n - self.s);
        for (joint, &qi) in joints[self.s..].iter().zip(&q[self.s..]) {
            centres.push(p);
            c += joint.theta(qi);
            frames.push(c);
            p += joint.h(qi) * dir(c);
        }
        let e = p;
        let tol = 1e-9 * self.scale;
        let mut allowed = [true, true];
        for k in 1..(n - self.s) {
            let j = self.s + k;
            let joint = joints[j];
            let state = self.states[j];
            if state == State::Free || joint.min() == joint.max() {
                continue;
            }
            let column = match joint.kind() {
                JointKind::Revolute { .. } => (e - centres[k]).perp(),
                JointKind::Prismatic { .. } => dir(frames[k]),
            };
            let proj = normal.dot(column);
            for (sign, ok) in [1.0, -1.0].iter().zip(allowed.iter_mut()) {
                let v = sign * proj;
                let holds = match state {
                    State::Min => v <= tol,
                    State::Max => v >= -tol,
                    State::Free => true,
                };
                *ok &= holds;
            }
        }
        if allowed.iter().any(|&a| a) {
            // Second order: along free motions that do not move the end at
            // first order, n . e must not rise (outward +n) or fall (-n).
            let (neg, pos) = self.curvature_signs(&centres, &frames, e, normal);
            allowed[0] &= !pos;
            allowed[1] &= !neg;
        }
        if allowed.iter().any(|&a| a) && self.spend(n + OVERHEAD) {
            self.out.push(SuffixFamily {
                q: self.q.clone(),
                end,
                normals: allowed,
                sweep_slack: self.sweep_slack,
            });
        }
    }
}

impl Suffix<'_> {
    /// Whether the Hessian of n . e over the free joints, restricted to the
    /// motions that leave e still at first order, has a clearly negative
    /// and a clearly positive direction: `(negative, positive)`. Centres,
    /// frame angles and e are in the sweeping frame, from joint s on.
    pub(super) fn curvature_signs(
        &mut self,
        centres: &[DVec2],
        frames: &[f64],
        e: DVec2,
        n: DVec2,
    ) -> (bool, bool) {
        let joints = &self.robot.joints()[self.s..];
        let free: Vec<usize> = (0..joints.len())
            .filter(|&k| self.states[self.s + k] == State::Free)
            .collect();
        let m = free.len();
        if m < 2 || !self.spend(m * m) {
            return (false, false);
        }
        let t = n.perp();
        let column = |k: usize| match joints[k].kind() {
            JointKind::Revolute { .. } => (e - centres[k]).perp(),
            JointKind::Prismatic { .. } => dir(frames[k]),
        };
        let mut h = vec![0.0; m * m];
        for (a, &i) in free.iter().enumerate() {
            for (b, &j) in free.iter().enumerate() {
                let (lo, hi) = (i.min(j), i.max(j));
                h[a * m + b] = match (joints[lo].is_revolute(), joints[hi].is_revolute()) {
                    (true, true) => -n.dot(e - centres[hi]),
                    // The slide turns with an earlier revolute joint.
                    (true, false) => n.dot(dir(frames[hi]).perp()),
                    _ => 0.0,
                };
            }
        }
        let g: Vec<f64> = free.iter().map(|&k| t.dot(column(k))).collect();
        projected_inertia(&h, &g, m, 1e-9 * self.scale)
    }
}

/// The inertia of the symmetric m x m matrix `h` restricted to the
/// orthogonal complement of `g` (all of `h` when `g` is zero): whether it
/// has a pivot below `-tol` and one above `tol`, by a Householder basis and
/// symmetric elimination with diagonal pivoting (Sylvester's law of
/// inertia).
pub(super) fn projected_inertia(h: &[f64], g: &[f64], m: usize, tol: f64) -> (bool, bool) {
    let norm = g.iter().map(|x| x * x).sum::<f64>().sqrt();
    let (d, a) = if norm <= 1e-300 {
        (m, h.to_vec())
    } else {
        // P = I - 2 v v^T / (v . v) sends g to a multiple of e_1; the
        // complement is spanned by P's columns 1..m, so the restriction is
        // (P H P)[1.., 1..].
        let mut v: Vec<f64> = g.iter().map(|x| x / norm).collect();
        v[0] += if v[0] >= 0.0 { 1.0 } else { -1.0 };
        let vv: f64 = v.iter().map(|x| x * x).sum();
        let hv: Vec<f64> = (0..m)
            .map(|i| (0..m).map(|j| h[i * m + j] * v[j]).sum())
            .collect();
        let vhv: f64 = v.iter().zip(&hv).map(|(x, y)| x * y).sum();
        let d = m - 1;
        let mut a = vec![0.0; d * d];
        for i in 1..m {
            for j in 1..m {
                // (P H P)_ij with P = I - c v v^T, c = 2 / (v . v).
                let c = 2.0 / vv;
                a[(i - 1) * d + (j - 1)] =
                    h[i * m + j] - c * v[i] * hv[j] - c * hv[i] * v[j] + c * c * v[i] * v[j] * vhv;
            }
        }
        (d, a)
    };
    inertia(a, d, tol)
}

/// Whether a small symmetric matrix (row-major) has a clearly negative and
/// a clearly positive direction: elimination with the largest diagonal
/// pivot; a remaining block with a zero diagonal but a non-zero entry is
/// indefinite.
pub(super) fn inertia(mut a: Vec<f64>, d: usize, tol: f64) -> (bool, bool) {
    let (mut neg, mut pos) = (false, false);
    let mut alive: Vec<usize> = (0..d).collect();
    while !alive.is_empty() {
        let Some((at, &p)) = alive
            .iter()
            .enumerate()
            .max_by(|x, y| a[x.1 * d + x.1].abs().total_cmp(&a[y.1 * d + y.1].abs()))
        else {
            break;
        };
        let pivot = a[p * d + p];
        if pivot.abs() <= tol {
            // No usable diagonal: any sizeable entry left means +- directions.
            let big = alive
                .iter()
                .any(|&i| alive.iter().any(|&j| a[i * d + j].abs() > tol));
            if big {
                return (true, true);
            }
            break;
        }
        if pivot < 0.0 {
            neg = true;
        } else {
            pos = true;
        }
        alive.swap_remove(at);
        for &i in &alive {
            let f = a[i * d + p] / pivot;
            for &j in &alive {
                a[i * d + j] -= f * a[p * d + j];
            }
        }
    }
    (neg, pos)
}

pub(super) fn rotate(v: DVec2, a: f64) -> DVec2 {
    dir(a).rotate(v)
}

/// `t` inside `[lo, hi]` widened by `eps` (then clamped), if it is.
/// Whether the arc of `family` (the end at `centre + rot(frame + theta) w`,
/// theta over the sweeping joint's range widened by the joints that turn
/// with it, as [`BoundaryCurves::crossings`] sweeps it) passes within `m`
/// of `point`: the exact distance from a point to an arc, the circle's
/// where the point's direction from the centre lies in the arc's angular
/// range, else the nearer end's. The whole circle, as this test once was,
/// is near some point of every box target of a long chain (snake-12 has
/// thousands of arcs per orientation), which left targets 1e-4 from any
/// boundary unproven (issue 21).
pub(super) fn arc_near(
    robot: &Robot,
    family: &Family,
    centre: DVec2,
    frame: f64,
    (rho, aw): (f64, f64),
    point: DVec2,
    m: f64,
) -> bool {
    let v = point - centre;
    let dist = v.length();
    if (dist - rho).abs() > m {
        return false;
    }
    let joint = robot.joints()[family.s];
    let lo = joint.min();
    let hi = joint.max() + width(robot, family.sweep_slack);
    // A full turn, or a point so near the centre that its direction means
    // nothing: the circle's test stands.
    if hi - lo >= std::f64::consts::TAU || dist <= m {
        return true;
    }
    let at = |theta: f64| centre + rho * dir(frame + theta + aw);
    let theta = angle_of(v) - frame - aw;
    fit(theta, lo, hi, 0.0).is_some() || at(lo).distance(point) <= m || at(hi).distance(point) <= m
}

pub(super) fn fit_linear(t: f64, lo: f64, hi: f64, eps: f64) -> Option<f64> {
    (t >= lo - eps && t <= hi + eps).then(|| t.clamp(lo, hi))
}
