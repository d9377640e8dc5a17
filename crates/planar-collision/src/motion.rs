//! Certified motion checks: whether the straight joint-space motion
//! q(t) = q_a + t (q_b - q_a), t in [0, 1], is free for every t, proven by
//! conservative advancement rather than sampled.
//!
//! # The bound
//!
//! Take a point p of link l (the segment from joint centre c_l to c_{l+1},
//! 0-based). Along the motion, p moves with velocity
//!
//! ```text
//! dp/dt = sum over revolute i <= l of  dtheta_i * perp(p - c_i)
//!       + sum over prismatic i <= l of (dh_i or s dh_i) * (unit direction of link i)
//! ```
//!
//! (a revolute joint i turns everything beyond its centre c_i; a prismatic
//! joint i stretches link i, carrying the links beyond it and the points of
//! link i itself by a fraction of dh_i). Here dtheta_i and dh_i are the
//! constant components of q_b - q_a. Since |p - c_i| never exceeds the chain
//! length L_{i,l} = h_i + ... + h_l (with h_m at its largest over the motion
//! for a prismatic joint m), in **every** configuration,
//!
//! ```text
//! |dp/dt| <= B_l = sum over revolute i <= l of |dtheta_i| L_{i,l}
//!                + sum over prismatic i <= l of |dh_i|.
//! ```
//!
//! So over a step from t to t + dt no point of link l moves farther than
//! B_l dt, and the link's distance to any obstacle (the minimum over its
//! points of their distance, a 1-Lipschitz function of each point) drops by
//! at most B_l dt. (Using the distance |p - c_i| at the current
//! configuration instead of L_{i,l} would not be sound: it grows as the arm
//! unfolds during the step.)
//!
//! # Advancement
//!
//! At t, with d_l the distance from link l to its nearest obstacle and
//! m_l = d_l - k_l its clearance (k_l = k + w_l / 2, w_l the link's width), link l is free up to
//! t + (m_l - tol/2) / B_l: it keeps a distance of at least k + tol/2
//! there. Each link keeps the parameter through which it is proven free,
//! and the check evaluates, at the smallest of them, only the links whose
//! proof ends there (a link far from every obstacle, or a slow one near the
//! base, is evaluated rarely). It starts at t = 0 and advances until every
//! link is proven through t = 1 (**free**), or until some link's clearance
//! at the current t is at most `tol` (**blocked** at t: the motion comes
//! within `tol` of the zone there, or is in it). A blocked answer is therefore never a free
//! motion called colliding by a wide margin, and a free answer is a proof:
//! every configuration of the motion keeps a distance of at least
//! k + tol/2 from every obstacle, which also covers the rounding of the
//! forward kinematics and distances (far below `tol`).
//!
//! With k = 0, a configuration at distance 0 (touching) cannot be advanced
//! from and is reported as blocked: the check is conservative there. The
//! interior-entry rule needs no separate proof: on a step every distance
//! stays positive, and entering an interior means first touching the
//! boundary.
//!
//! # Self-collision
//!
//! With [`Robot::self_collision`](planar_kinematics::Robot::self_collision)
//! on, the pairs of non-adjacent links advance too, on the hierarchy of
//! [`chain`](crate::chain): the distance between links i < j falls at most
//! at V_ij, which counts only the joints between them, and the pairs as a
//! whole are proven apart (by more than their required distance plus
//! tol/2) up to a parameter found by one traversal; when the motion gets
//! there the traversal runs again. A pair within `tol` of its required
//! distance at the current t blocks the motion
//! ([`Blocking::SelfCollision`]).
//!
//! # Joint limits
//!
//! Linear interpolation stays within the limits box when both ends are in
//! it; otherwise the first parameter where a joint leaves its range is
//! computed exactly, and the motion is checked up to there. A continuous
//! joint has no limits to leave.

use planar_kinematics::{JointKind, QLengthError};

use crate::chain::{LinkPair, PairAdvance, PairSpeeds};
use crate::checker::CollisionChecker;
use crate::report::Proximity;

/// Options of [`CollisionChecker::check_motion_with`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionOptions {
    /// The clearance (length units) below which a configuration stops the
    /// advancement; `None`, zero, negative or NaN use the checker's
    /// [`touch_tolerance`](CollisionChecker::touch_tolerance).
    pub tolerance: Option<f64>,
    /// The most advancement steps before giving up with
    /// [`Blocking::StepLimit`].
    pub max_steps: usize,
}

impl Default for MotionOptions {
    fn default() -> Self {
        MotionOptions {
            tolerance: None,
            max_steps: 100_000,
        }
    }
}

/// What stops a motion.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Blocking {
    /// Joint `joint` (0-based) leaves its limits at `t` (`t = 0`: the first
    /// configuration is outside them).
    Limits {
        /// 0-based joint index.
        joint: usize,
    },
    /// At `t`, the link is within the tolerance of the obstacle's safety
    /// zone, or inside it (`distance < k + w / 2`).
    Obstacle(Proximity),
    /// At `t`, two non-adjacent links are within the tolerance of their
    /// required distance, or closer (self-collision on).
    SelfCollision(LinkPair),
    /// A joint value is NaN or infinite; the 0-based index of the first
    /// such joint (equivalently, of the first link that has no position).
    NonFinite {
        /// 0-based joint index.
        link: usize,
    },
    /// The step budget ran out at `t` (a motion that runs very close to an
    /// obstacle over a long stretch); not proven either way.
    StepLimit,
}

/// The answer of a motion check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MotionCheck {
    /// Every configuration of the motion is free, proven.
    Free {
        /// Advancement steps taken (configurations evaluated).
        steps: usize,
    },
    /// The motion is not proven free. Every configuration q(s) with
    /// 0 <= s < t is free, proven; at `t` the motion is stopped by `cause`.
    Blocked {
        /// The motion parameter in [0, 1] where it stops: a lower bound on
        /// the first contact with a safety zone, if there is one.
        t: f64,
        /// Why.
        cause: Blocking,
        /// Advancement steps taken.
        steps: usize,
    },
}

impl MotionCheck {
    /// Whether the motion was proven free.
    #[must_use]
    pub fn is_free(&self) -> bool {
        matches!(self, MotionCheck::Free { .. })
    }
}

impl CollisionChecker {
    /// Checks the straight joint-space motion from `qa` to `qb` (internal
    /// units) with the default [`MotionOptions`]; see the
    /// [module documentation](crate::motion).
    ///
    /// # Panics
    /// If `qa` or `qb` does not have one value per joint
    /// ([`CollisionChecker::try_check_motion`] returns an error instead).
    pub fn check_motion(&self, qa: &[f64], qb: &[f64]) -> MotionCheck {
        self.check_motion_with(qa, qb, &MotionOptions::default())
    }

    /// [`CollisionChecker::check_motion`] for joint vectors from outside:
    /// their lengths checked first (a NaN value is `Blocked`, as always).
    ///
    /// # Errors
    /// [`QLengthError`] for a joint vector without one value per joint.
    pub fn try_check_motion(&self, qa: &[f64], qb: &[f64]) -> Result<MotionCheck, QLengthError> {
        self.robot().check_q(qa)?;
        self.robot().check_q(qb)?;
        Ok(self.check_motion(qa, qb))
    }

    /// The motion bound B_l of every link (length units per unit of the
    /// motion parameter t) for the straight motion from `qa` to `qb`.
    ///
    /// # Panics
    /// If `qa` or `qb` does not have one value per joint.
    pub fn motion_bounds(&self, qa: &[f64], qb: &[f64]) -> Vec<f64> {
        let joints = self.robot().joints();
        assert_eq!(qa.len(), joints.len(), "joint vector length");
        assert_eq!(qb.len(), joints.len(), "joint vector length");
        let (speed, largest) = straight_motion_rates(qa, qb);
        self.link_bounds(&speed, &largest)
    }

    /// The largest h of every link over a motion whose prismatic joint `i`
    /// is never longer than `largest[i]`.
    fn h_max(&self, largest: &[f64]) -> Vec<f64> {
        self.robot()
            .joints()
            .iter()
            .zip(largest)
            .map(|(j, &m)| match j.kind() {
                JointKind::Revolute { link } => link,
                JointKind::Prismatic { .. } => m,
            })
            .collect()
    }

    /// The motion bound B_l of every link for a motion whose joint `i`
    /// moves at most `speed[i]` per unit of t, with prismatic joint `i`
    /// never longer than `largest[i]`.
    fn link_bounds(&self, speed: &[f64], largest: &[f64]) -> Vec<f64> {
        let joints = self.robot().joints();
        let h_max = self.h_max(largest);
        (0..joints.len())
            .map(|l| {
                (0..=l)
                    .map(|i| {
                        if joints[i].is_revolute() {
                            speed[i] * h_max[i..=l].iter().sum::<f64>()
                        } else {
                            speed[i]
                        }
                    })
                    .sum()
            })
            .collect()
    }

    /// The pair bounds V_ij of [`chain`](crate::chain) for the same motion,
    /// with self-collision on.
    fn pair_speeds(&self, speed: &[f64], largest: &[f64]) -> Option<PairSpeeds> {
        self.chain()
            .map(|_| PairSpeeds::new(self.robot(), speed, &self.h_max(largest)))
    }

    /// The bound V_ij on how fast the distance between links `i < j` can
    /// fall per unit of t along the straight motion from `qa` to `qb`
    /// (length units; see [`chain`](crate::chain)): only the joints between
    /// the two links count.
    ///
    /// # Panics
    /// If `qa` or `qb` does not have one value per joint, or unless
    /// `i < j < dof`.
    pub fn pair_motion_bound(&self, qa: &[f64], qb: &[f64], i: usize, j: usize) -> f64 {
        let joints = self.robot().joints();
        assert_eq!(qa.len(), joints.len(), "joint vector length");
        assert_eq!(qb.len(), joints.len(), "joint vector length");
        assert!(i < j && j < joints.len(), "links i < j");
        let (speed, largest) = straight_motion_rates(qa, qb);
        PairSpeeds::new(self.robot(), &speed, &self.h_max(&largest)).bound(i, j)
    }

    /// Checks a curved joint-space motion q(t), t in [0, 1], by the same
    /// conservative advancement as [`CollisionChecker::check_motion`]:
    /// `at(t, q)` writes q(t), `speed[i]` bounds |dq_i/dt| over the whole
    /// curve and `largest[i]` bounds |q_i| (the length of prismatic joint
    /// i). With those bounds the motion bound of the module documentation
    /// holds for the curve, so a `Free` answer is a proof. The joint
    /// limits are checked at every configuration evaluated; between them
    /// staying within the limits is the caller's guarantee (a Bezier curve
    /// whose control points are within them, for instance).
    ///
    /// # Panics
    /// If `speed` or `largest` does not have one value per joint.
    pub fn check_curve(
        &self,
        at: &dyn Fn(f64, &mut [f64]),
        speed: &[f64],
        largest: &[f64],
        options: &MotionOptions,
    ) -> MotionCheck {
        let n = self.robot().dof();
        assert_eq!(speed.len(), n, "one speed per joint");
        assert_eq!(largest.len(), n, "one length per joint");
        let bounds = self.link_bounds(speed, largest);
        let pairs = self.pair_speeds(speed, largest);
        self.advance(
            &mut |t, q| at(t, q),
            &bounds,
            pairs.as_ref(),
            1.0,
            None,
            options,
        )
    }

    /// The configurations of the straight motion from `qa` to `qb` at
    /// t = k / `samples`, k = 1..=samples, judged one after the other: the
    /// first k that is not free (or leaves the joint limits), or `None`
    /// when all are free. A search heuristic, **not a proof**: a motion
    /// whose samples are free may still pass through an obstacle between
    /// them, which [`CollisionChecker::check_motion`] decides. The links
    /// are turned from one sample to the next by a fixed rotation each (the
    /// cumulative angles are linear in t), so a sample costs no
    /// trigonometry.
    ///
    /// # Panics
    /// If `qa` or `qb` does not have one value per joint.
    pub fn first_blocked_sample(&self, qa: &[f64], qb: &[f64], samples: usize) -> Option<usize> {
        let joints = self.robot().joints();
        let n = joints.len();
        assert_eq!(qa.len(), n, "joint vector length");
        assert_eq!(qb.len(), n, "joint vector length");
        let samples = samples.max(1);
        // The last sample within the limits.
        let mut last = samples;
        for (joint, (&a, &b)) in joints.iter().zip(qa.iter().zip(qb)) {
            if !(joint.within_limits(a, 0.0) && a.is_finite() && b.is_finite()) {
                return Some(1);
            }
            if !joint.within_limits(b, 0.0) {
                let bound = if b > joint.max() {
                    joint.max()
                } else {
                    joint.min()
                };
                let exit = ((bound - a) / (b - a)).clamp(0.0, 1.0);
                last = last.min((exit * samples as f64).floor() as usize);
            }
        }
        let base = self.robot().base();
        let inv = 1.0 / samples as f64;
        let mut c = base.angle;
        let mut dc = 0.0;
        let mut dir = Vec::with_capacity(n);
        let mut turn = Vec::with_capacity(n);
        let mut h = Vec::with_capacity(n);
        let mut dh = Vec::with_capacity(n);
        for (joint, (&a, &b)) in joints.iter().zip(qa.iter().zip(qb)) {
            c += joint.theta(a);
            dc += joint.theta(b) - joint.theta(a);
            dir.push(planar_geometry::DVec2::from_angle(c));
            turn.push(planar_geometry::DVec2::from_angle(dc * inv));
            h.push(joint.h(a));
            dh.push((joint.h(b) - joint.h(a)) * inv);
        }
        for k in 1..=samples {
            if k > last {
                return Some(k);
            }
            for j in 0..n {
                dir[j] = turn[j].rotate(dir[j]);
                h[j] += dh[j];
            }
            let mut p = base.translation;
            let links = dir.iter().zip(&h).map(|(d, &len)| {
                let a = p;
                p += len * *d;
                planar_geometry::Segment::new(a, p)
            });
            if !self.links_free(links) {
                return Some(k);
            }
        }
        None
    }

    /// Checks the straight joint-space motion from `qa` to `qb`.
    ///
    /// # Panics
    /// If `qa` or `qb` does not have one value per joint.
    pub fn check_motion_with(
        &self,
        qa: &[f64],
        qb: &[f64],
        options: &MotionOptions,
    ) -> MotionCheck {
        let joints = self.robot().joints();
        let n = joints.len();
        assert_eq!(qa.len(), n, "joint vector length");
        assert_eq!(qb.len(), n, "joint vector length");
        let blocked =
            |t: f64, cause: Blocking, steps: usize| MotionCheck::Blocked { t, cause, steps };

        // Joint limits: the first parameter where a joint leaves its box.
        let mut t_end = 1.0;
        let mut limit_joint = None;
        for (i, joint) in joints.iter().enumerate() {
            let (a, b) = (qa[i], qb[i]);
            if !(a.is_finite() && b.is_finite()) {
                return blocked(0.0, Blocking::NonFinite { link: i }, 0);
            }
            if !joint.within_limits(a, 0.0) {
                return blocked(0.0, Blocking::Limits { joint: i }, 0);
            }
            if !joint.within_limits(b, 0.0) {
                let bound = if b > joint.max() {
                    joint.max()
                } else {
                    joint.min()
                };
                let exit = ((bound - a) / (b - a)).clamp(0.0, 1.0);
                if exit < t_end {
                    t_end = exit;
                    limit_joint = Some(i);
                }
            }
        }

        let (speed, largest) = straight_motion_rates(qa, qb);
        let bounds = self.link_bounds(&speed, &largest);
        let pairs = self.pair_speeds(&speed, &largest);
        self.advance(
            &mut |t, q| {
                for (qi, (&a, &b)) in q.iter_mut().zip(qa.iter().zip(qb)) {
                    *qi = a + t * (b - a);
                }
            },
            &bounds,
            pairs.as_ref(),
            t_end,
            limit_joint,
            options,
        )
    }

    /// Conservative advancement of the motion `at` (q(t) written into its
    /// second argument) over [0, `t_end`], with link motion bounds
    /// `bounds` (and, with self-collision, pair bounds `pairs`); a motion
    /// that leaves joint `limit_joint`'s limits at `t_end` is blocked there
    /// (see the module documentation).
    #[allow(clippy::too_many_arguments)]
    fn advance(
        &self,
        at: &mut dyn FnMut(f64, &mut [f64]),
        bounds: &[f64],
        pairs: Option<&PairSpeeds>,
        t_end: f64,
        limit_joint: Option<usize>,
        options: &MotionOptions,
    ) -> MotionCheck {
        let joints = self.robot().joints();
        let n = joints.len();
        let blocked =
            |t: f64, cause: Blocking, steps: usize| MotionCheck::Blocked { t, cause, steps };
        let link_k = self.link_k();
        let tol = match options.tolerance {
            Some(t) if t > 0.0 => t,
            _ => self.touch_tolerance(),
        };
        // Per link: the parameter through which it is proven free, and the
        // distance it had where it was last evaluated (and when). A link is
        // evaluated again only when the motion reaches the end of its
        // proven stretch: links far from every obstacle, or slow ones near
        // the base, are evaluated rarely.
        let mut until = vec![0.0f64; n];
        let mut seen = vec![(0.0f64, 0.0f64); n];
        let mut q = vec![0.0; n];
        let mut segments = Vec::with_capacity(n);
        // The parameter through which every pair of links is proven apart
        // (with self-collision), and the hierarchy's boxes.
        let chain = self.chain().zip(pairs);
        let mut pairs_until = if chain.is_some() { 0.0 } else { f64::INFINITY };
        let mut boxes = Vec::new();
        let mut t = 0.0f64;
        let mut steps = 0;
        loop {
            if steps >= options.max_steps {
                return blocked(t, Blocking::StepLimit, steps);
            }
            steps += 1;
            at(t, &mut q);
            for (i, (joint, &qi)) in joints.iter().zip(&q).enumerate() {
                if !qi.is_finite() {
                    return blocked(t, Blocking::NonFinite { link: i }, steps);
                }
                if !joint.within_limits(qi, 0.0) {
                    return blocked(t, Blocking::Limits { joint: i }, steps);
                }
            }
            // The links up to the last one due, at t (every link when the
            // pairs are due).
            let pairs_due = pairs_until <= t;
            let last_due = if pairs_due {
                Some(n - 1)
            } else {
                (0..n).rev().find(|&l| until[l] <= t)
            };
            segments.clear();
            segments.extend(self.links_iter(&q).take(last_due.map_or(0, |l| l + 1)));
            for (link, s) in segments.iter().enumerate() {
                if !s.is_finite() {
                    return blocked(t, Blocking::NonFinite { link }, steps);
                }
                if until[link] > t {
                    continue;
                }
                // The link's start is outside every obstacle when the link
                // before it is at least the touching tolerance away from
                // all of them at t (known from its last evaluation).
                let clean = match link {
                    0 => self.base_clear(),
                    _ => {
                        let (at, distance) = seen[link - 1];
                        distance - bounds[link - 1] * (t - at) > self.touch_tolerance()
                    }
                };
                let bound = bounds[link];
                let k = link_k[link];
                // Obstacles farther than this cannot stop the link before
                // the end of the motion.
                let cap = k + tol + bound * (t_end - t);
                match self.nearest(s, cap, clean) {
                    Some((obstacle, distance)) => {
                        let margin = distance - k;
                        // NaN-safe: a NaN margin stops the motion.
                        if margin.is_nan() || margin <= tol {
                            let cause = Blocking::Obstacle(Proximity {
                                link,
                                obstacle,
                                distance,
                            });
                            return blocked(t, cause, steps);
                        }
                        // bound == 0 gives an infinite stretch: the link
                        // stays put.
                        until[link] = t + (margin - 0.5 * tol) / bound;
                        seen[link] = (t, distance);
                    }
                    None => {
                        until[link] = f64::INFINITY;
                        seen[link] = (t, cap);
                    }
                }
            }
            if let (true, Some((chain, speeds))) = (pairs_due, chain) {
                let horizon = t_end - t;
                let mut visitor = PairAdvance {
                    speeds,
                    tol,
                    step: horizon,
                    blocked: None,
                };
                self.walk_pairs(chain, &segments, &mut boxes, &mut visitor);
                if let Some(pair) = visitor.blocked {
                    return blocked(t, Blocking::SelfCollision(pair), steps);
                }
                pairs_until = if visitor.step >= horizon {
                    f64::INFINITY
                } else {
                    t + visitor.step
                };
            }
            t = until.iter().copied().fold(pairs_until, f64::min);
            if t >= t_end {
                return match limit_joint {
                    Some(joint) => blocked(t_end, Blocking::Limits { joint }, steps),
                    None => MotionCheck::Free { steps },
                };
            }
        }
    }
}

/// The rates of the straight motion from `qa` to `qb` over t in [0, 1]:
/// |dq_i/dt| = |qb_i - qa_i|, and the largest |q_i| along it (at an end).
fn straight_motion_rates(qa: &[f64], qb: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let speed = qa.iter().zip(qb).map(|(a, b)| (b - a).abs()).collect();
    let largest = qa
        .iter()
        .zip(qb)
        .map(|(a, b)| a.abs().max(b.abs()))
        .collect();
    (speed, largest)
}
