//! The vector-projection solver (the paper's Section 2) and what makes it
//! complete: a search over its free choices and a numeric fallback.
//!
//! # The paper's method, as built here
//!
//! 1. **Posture by the last joint** (Section 2.2): in pose mode the end
//!    orientation phi fixes the heading of the last revolute joint o (the
//!    last joint, unless prismatic joints follow it), so the centre of joint
//!    o is known from the target: C_o = P - h_o u(c_o) - (strokes of the
//!    prismatic joints after o). The first o joints then only meet that
//!    position, with the heading c_{o-1} restricted to c_o - [min_o, max_o]
//!    so that joint o can take up the difference.
//! 2. **Projection constraint for the free joints** (Eqs. (3)–(4), Fig. 2):
//!    joints 1..k-2 of the position chain are set one after the other, from
//!    the base. For joint i the remaining distance |T - C_{i+1}| must be one
//!    the rest of the chain can span. Pointing link i at T (the maximum
//!    projection point) gives the smallest remaining distance, pointing it
//!    away (the maximum inverse projection point) the largest; in between,
//!    the law of cosines gives the angle at which the remaining distance is
//!    a chosen value d* in the sub-chain's range [d_min, d_max]
//!    (`d* = d_min + lambda (d_max - d_min)`). The paper keeps the rest of the
//!    chain stretched (`lambda = 1`); limits clamp the angle.
//! 3. **Circle construction for the last two joints** (Section 2.3 step 3):
//!    the private `tail` module intersects "Round 1" and "Round 2" in closed
//!    form.
//! 4. **Check the limits**, as the paper does after step 3.
//!
//! # Beyond the paper
//!
//! The greedy choice can fail where a solution exists (the paper
//! "re-adjusts" without saying how). The solver therefore tries two of four
//! strategies first (forward or reversed chain, steering by distance or by
//! direction first; ranked per robot when the solver is built), repairs the
//! first attempt with a few Levenberg–Marquardt steps, searches the free
//! choices with a seeded generator, and as a last resort runs limit-clamped
//! damped least squares from random starts. Every answer is verified by
//! forward kinematics and polished by Newton steps if it misses by more than
//! 1e-9. A target is `unreachable` only with a proof that no joint vector
//! within limits comes within the tolerance ([`Options::tolerance`]) of it:
//! beyond the chain's provable maximum reach, inside its provable minimum,
//! an orientation outside the sum of the revolute limits, or — where the
//! chain has no free joint (n <= 3 in pose mode, n <= 2 in position mode) —
//! after an exhaustive branch and bound over the joint box.
//! `docs/ik-projection.md` has the details.

use std::sync::OnceLock;

use planar_geometry::{DVec2, Transform2, wrap_angle};
use planar_kinematics::{Joint, JointKind, Robot, seeded_rng};
use rand::RngExt;

use crate::angles::fit_angle;
use crate::angles::{Tol, fit_angle_eps};
use crate::dls::{self, DlsOptions};
use crate::proof::{self, Verdict};
use crate::reach::ChainReach;
use crate::tail::{self, Heading};

/// How closely an answer must meet its target, and how much room a proof
/// of unreachability leaves: a target is `unreachable` only when no joint
/// vector within limits comes within this tolerance of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Largest position error, length units.
    pub position: f64,
    /// Largest orientation error, radians (pose targets).
    pub orientation: f64,
}

impl Tolerance {
    /// The output tolerance of `docs/formats.md` (`planar ik`): 1e-6
    /// length units and 1e-6 degrees.
    pub const OUTPUT: Tolerance = Tolerance {
        position: 1e-6,
        orientation: 1e-6 * std::f64::consts::PI / 180.0,
    };

    /// This tolerance, capped at `fraction` of `robot`'s reach (position)
    /// and `fraction` radians (orientation): for robots so small that a
    /// tolerance in length units would be a sizeable part of them.
    pub fn relative_to(self, robot: &Robot, fraction: f64) -> Tolerance {
        Tolerance {
            position: self
                .position
                .min(fraction * robot.max_reach())
                .max(f64::MIN_POSITIVE),
            orientation: self.orientation.min(fraction).max(f64::MIN_POSITIVE),
        }
    }
}

/// The position tolerance answers are polished to: 1e-9 of the reach, but
/// never looser than 1e-7 absolute (well inside the output tolerance for
/// robots of any size).
pub(crate) fn tight_position_tolerance(robot: &Robot) -> f64 {
    (1e-9 * robot.max_reach()).clamp(f64::MIN_POSITIVE, 1e-7)
}

/// What the end of the arm must meet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Target {
    /// Position and orientation: `phi` in radians, world frame.
    Pose {
        /// End point, world frame, length units.
        position: DVec2,
        /// End orientation c_n, radians (any representative).
        phi: f64,
    },
    /// Position only; the orientation is free.
    Position(DVec2),
}

impl Target {
    /// The target position.
    pub fn position(&self) -> DVec2 {
        match *self {
            Target::Pose { position, .. } | Target::Position(position) => position,
        }
    }
}

/// Which stage of the solver found the answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Stage {
    /// The paper's projection method with its default choices, first try.
    Projection,
    /// A few Levenberg–Marquardt steps from the first attempt's
    /// configuration (its free joints, the rest at the preference).
    Repair,
    /// The projection method with searched choices (lambda, sides).
    Search,
    /// The damped-least-squares fallback.
    Fallback,
    /// The exhaustive search of the joint box, where the chain has no free
    /// choice (see [`Options::proof_cells`]).
    Exhaustive,
}

/// A joint vector meeting the target.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Joint values, internal units (radians, lengths), within limits.
    pub q: Vec<f64>,
    /// |FK(q) - target| in length units.
    pub position_error: f64,
    /// Orientation error in radians (0 in position mode).
    pub orientation_error: f64,
    /// The stage that found it.
    pub stage: Stage,
    /// Whether the Newton polish was needed (the closed form missed by more
    /// than 1e-9).
    pub polished: bool,
    /// Largest change the polish made to a joint value (internal units; 0
    /// when not polished).
    pub correction: f64,
    /// Number of projection attempts made (1 when the first succeeded).
    pub attempts: u32,
}

/// Why a target is provably out of reach.
#[derive(Debug, Clone, PartialEq)]
pub enum Unreachable {
    /// Farther from the base (or, in pose mode, the wrist point farther from
    /// the base) than the chain can stretch.
    TooFar {
        /// Distance to be spanned.
        distance: f64,
        /// Provable maximum span.
        reach: f64,
    },
    /// Closer than the chain can fold.
    TooClose {
        /// Distance to be spanned.
        distance: f64,
        /// Provable minimum span.
        minimum: f64,
    },
    /// The orientation is outside what the revolute joints' limits allow.
    Orientation,
    /// No branch of the closed-form solution (complete where the chain has
    /// no free joint) meets the target within the limits.
    Exhaustive,
}

impl std::fmt::Display for Unreachable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Unreachable::TooFar { distance, reach } => {
                write!(f, "distance {distance} exceeds the maximum reach {reach}")
            }
            Unreachable::TooClose { distance, minimum } => {
                write!(
                    f,
                    "distance {distance} is below the minimum reach {minimum}"
                )
            }
            Unreachable::Orientation => write!(f, "orientation outside the joint limits"),
            Unreachable::Exhaustive => write!(f, "no closed-form branch within the limits"),
        }
    }
}

/// The result of one solve.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// A joint vector meeting the target within limits.
    Solved(Solution),
    /// Proven out of reach.
    Unreachable(Unreachable),
    /// Not solved within the budget; reachability undecided.
    Failed,
}

impl Outcome {
    /// The solution, if solved.
    pub fn solution(&self) -> Option<&Solution> {
        match self {
            Outcome::Solved(s) => Some(s),
            _ => None,
        }
    }
}

/// Tuning of the solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// The paper's method alone: one projection attempt with its own choices
    /// (`lambda = 1`, the stretched sub-chain), no search, no fallback.
    pub paper_only: bool,
    /// lambda of the first attempt, in [0, 1].
    pub lambda: f64,
    /// Levenberg–Marquardt steps of the repair after a failed first attempt
    /// (0: no repair).
    pub repair_iterations: usize,
    /// Searched projection attempts after the first.
    pub search_attempts: usize,
    /// The damped-least-squares fallback's budget.
    pub fallback: DlsOptions,
    /// How closely an answer must meet the target (and the room every
    /// proof of unreachability leaves).
    pub tolerance: Tolerance,
    /// Levenberg–Marquardt steps spent on the fallback's best start when it
    /// ended within 1% of the reach: singular answers (targets on the
    /// workspace's boundary) converge only linearly.
    pub boundary_polish: usize,
    /// Cells the exhaustive search of the joint box may spend where the
    /// chain has no free choice (n <= 3 in pose mode, n <= 2 in position
    /// mode): it proves a target out of reach or finds it. 0 turns it off.
    pub proof_cells: usize,
    /// Cells each proof of the distances the chain spans may spend (the
    /// bounds behind `TooFar` and `TooClose` beyond the simple ones,
    /// computed once per solver on first need). 0 turns them off, for
    /// callers that only need answers.
    pub span_cells: usize,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            paper_only: false,
            lambda: 0.6,
            repair_iterations: 20,
            search_attempts: 400,
            fallback: DlsOptions {
                restarts: 200,
                ..DlsOptions::default()
            },
            tolerance: Tolerance::OUTPUT,
            boundary_polish: 2_000,
            proof_cells: 20_000,
            span_cells: 20_000,
        }
    }
}

impl Options {
    /// The paper's method alone (see [`Options::paper_only`]).
    pub fn paper() -> Options {
        Options {
            paper_only: true,
            lambda: 1.0,
            ..Options::default()
        }
    }
}

/// Pose-mode set-up: the joint that takes up the orientation.
#[derive(Debug, Clone)]
struct PoseSetup {
    /// Index of the last revolute joint.
    o: usize,
    /// Reach of the position chain [0, o).
    reach: ChainReach,
    /// Reach of the chain [0, o - 1), for the second peel.
    reach_peeled: Option<ChainReach>,
}

/// A chain to solve: its joints, base pose and reach estimates.
#[derive(Clone, Copy)]
struct Chain<'a> {
    joints: &'a [Joint],
    base: Transform2,
    reach: &'a ChainReach,
}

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
struct Reversed {
    joints: Vec<Joint>,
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
    fn new(robot: &Robot) -> Option<Reversed> {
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
            units.push(Joint::prismatic(0.0, [lo, hi]).ok()?);
            maps.push(Some((n - 1, 1.0)));
        }
        for k in (1..n).rev() {
            let (jk, jprev) = (&joints[k], &joints[k - 1]);
            match (jk.kind(), jprev.kind()) {
                (JointKind::Revolute { .. }, JointKind::Revolute { link }) => {
                    let [lo, hi] = jk.file_limits();
                    units.push(Joint::revolute(link, [-hi, -lo]).ok()?);
                    maps.push(Some((k, -1.0)));
                }
                (JointKind::Revolute { .. }, JointKind::Prismatic { .. }) => {
                    let [lo, hi] = jk.file_limits();
                    units.push(Joint::revolute(0.0, [-hi, -lo]).ok()?);
                    maps.push(Some((k, -1.0)));
                    units.push(Joint::prismatic(0.0, jprev.file_limits()).ok()?);
                    maps.push(Some((k - 1, 1.0)));
                }
                (JointKind::Prismatic { angle }, JointKind::Revolute { link }) => {
                    units.push(Joint::prismatic(-angle.to_degrees(), [link, link]).ok()?);
                    maps.push(None);
                }
                (JointKind::Prismatic { angle }, JointKind::Prismatic { .. }) => {
                    units.push(Joint::prismatic(-angle.to_degrees(), jprev.file_limits()).ok()?);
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

/// The inverse-kinematics solver for one robot. Build once, solve many
/// targets (it is `Sync`: share it across threads).
#[derive(Debug, Clone)]
pub struct Solver {
    robot: Robot,
    options: Options,
    pose: Option<PoseSetup>,
    position: ChainReach,
    /// sum of the fixed angles of prismatic joints.
    fixed_turn: f64,
    /// (sum of lower, sum of upper) limits of the revolute joints.
    revolute_span: (f64, f64),
    /// The reversed chain, for pose targets of all-revolute robots.
    reversed: Option<Reversed>,
    /// Limit midpoints: the preference without a seed.
    mid: Vec<f64>,
    /// `options.lambda` per joint, and `false` per joint: the first
    /// attempt's choices, kept to avoid allocating them per solve.
    default_lambda: Vec<f64>,
    no_flags: Vec<bool>,
    /// The two best first-attempt strategies (reversed, aim first) for pose
    /// and for position targets, ranked per robot on a small seeded sample.
    strategies: [[(bool, bool); 2]; 2],
    /// Proven span bounds, computed on first need.
    proven: OnceLock<Proven>,
}

/// Provable (lower, upper) bounds of the distance from the base to the end
/// (`position`) and, in pose mode, to the centre of joint o (`pose`).
#[derive(Debug, Clone, Copy)]
struct Proven {
    position: (f64, f64),
    pose: Option<(f64, f64)>,
}

/// Free choices of one projection attempt.
struct Choices<'a> {
    /// lambda per joint (free joints, and strokes after joint o).
    lambda: &'a [f64],
    /// Take the other side of the target, per joint.
    flip: &'a [bool],
    /// Set the joint to `min + lambda (max - min)` instead of steering it.
    uniform: &'a [bool],
    /// Keep the free joints at `prefer` instead of steering them.
    hold: bool,
    /// Pose mode: also choose the heading after joint o - 1 (the second
    /// peel) ...
    peel: bool,
    /// ... at this fraction of the interval joint o allows.
    mu: f64,
    /// Steer revolute joints first by direction (present the target where
    /// the rest of the chain reaches best), then by distance.
    aim_first: bool,
    /// Pose mode: solve the reversed chain (see [`Reversed`]).
    reversed: bool,
    /// Slacks of the closed form (tight, or loose to decide `unreachable`).
    tol: Tol,
}

impl Solver {
    /// A solver for `robot` with default options.
    pub fn new(robot: &Robot) -> Solver {
        Solver::with_options(robot, Options::default())
    }

    /// A solver for `robot` with `options`.
    pub fn with_options(robot: &Robot, options: Options) -> Solver {
        let joints = robot.joints();
        let o = joints.iter().rposition(Joint::is_revolute);
        let pose = o.map(|o| PoseSetup {
            o,
            reach: ChainReach::new(robot.joints(), o),
            reach_peeled: (o >= 3).then(|| ChainReach::new(robot.joints(), o - 1)),
        });
        let fixed_turn = joints
            .iter()
            .filter_map(|j| match j.kind() {
                JointKind::Prismatic { angle } => Some(angle),
                JointKind::Revolute { .. } => None,
            })
            .sum();
        let revolute_span = joints
            .iter()
            .filter(|j| j.is_revolute())
            .fold((0.0, 0.0), |(a, b), j| (a + j.min(), b + j.max()));
        let reversed = Reversed::new(robot);
        // One choice slot per unit of the longest chain solved (the reversed
        // chain may have more units than the robot has joints).
        let slots = reversed
            .as_ref()
            .map_or(0, |r| r.joints.len())
            .max(robot.dof());
        let mut solver = Solver {
            robot: robot.clone(),
            options,
            pose,
            position: ChainReach::new(robot.joints(), robot.dof()),
            fixed_turn,
            revolute_span,
            reversed,
            mid: robot.mid_configuration(),
            default_lambda: vec![options.lambda; slots],
            no_flags: vec![false; slots],
            strategies: [[(false, false), (false, true)]; 2],
            proven: OnceLock::new(),
        };
        if !options.paper_only {
            solver.strategies = [solver.rank_strategies(true), solver.rank_strategies(false)];
        }
        solver
    }

    /// A solver for the chain of this robot's joints from `from` on, based
    /// at the origin (the frame after joint `from - 1`), with `options`.
    /// The sub-chain reaches are this solver's own, so this costs far less
    /// than [`Solver::with_options`] on the sub-chain; the reversed-chain
    /// strategy is left out. `None` when `from` leaves no joint.
    pub fn for_joints_from(&self, from: usize, options: Options) -> Option<Solver> {
        let joints = self.robot.joints().get(from..)?.to_vec();
        if joints.is_empty() {
            return None;
        }
        let robot = Robot::new(self.robot.name(), Transform2::IDENTITY, joints).ok()?;
        let pose = self.pose.as_ref().and_then(|p| {
            let o = p.o.checked_sub(from)?;
            Some(PoseSetup {
                o,
                reach: p.reach.starting_at(from),
                reach_peeled: (o >= 3)
                    .then(|| p.reach_peeled.as_ref().map(|r| r.starting_at(from)))
                    .flatten(),
            })
        });
        let sub = robot.joints();
        let fixed_turn = sub
            .iter()
            .filter_map(|j| match j.kind() {
                JointKind::Prismatic { angle } => Some(angle),
                JointKind::Revolute { .. } => None,
            })
            .sum();
        let revolute_span = sub
            .iter()
            .filter(|j| j.is_revolute())
            .fold((0.0, 0.0), |(a, b), j| (a + j.min(), b + j.max()));
        let slots = robot.dof();
        let mut solver = Solver {
            options,
            pose,
            position: self.position.starting_at(from),
            fixed_turn,
            revolute_span,
            reversed: None,
            mid: robot.mid_configuration(),
            default_lambda: vec![options.lambda; slots],
            no_flags: vec![false; slots],
            strategies: [[(false, false), (false, true)]; 2],
            proven: OnceLock::new(),
            robot,
        };
        if !options.paper_only {
            solver.strategies = [solver.rank_strategies(true), solver.rank_strategies(false)];
        }
        Some(solver)
    }

    /// This solver's robot with other `options`: what the solver derived
    /// from the robot alone (sub-chain reaches, proven bounds) is kept, so
    /// this is much cheaper than [`Solver::with_options`] on a long chain.
    pub fn with_options_of(&self, options: Options) -> Solver {
        let slots = self.default_lambda.len();
        let mut solver = Solver {
            options,
            default_lambda: vec![options.lambda; slots],
            ..self.clone()
        };
        if options.paper_only {
            solver.strategies = [[(false, false), (false, true)]; 2];
        } else if self.options.paper_only || self.options.lambda != options.lambda {
            // The ranking depends on the first attempt's choices.
            solver.strategies = [solver.rank_strategies(true), solver.rank_strategies(false)];
        }
        solver
    }

    /// The forward chain with reach `reach`.
    fn forward<'a>(&'a self, reach: &'a ChainReach) -> Chain<'a> {
        Chain {
            joints: self.robot.joints(),
            base: self.robot.base(),
            reach,
        }
    }

    /// The two strategies (reversed chain, aim first) that close the most
    /// first attempts on 64 seeded FK targets of this robot.
    fn rank_strategies(&self, pose: bool) -> [(bool, bool); 2] {
        let n = self.robot.dof();
        let prefer = self.robot.mid_configuration();
        let lambda = &self.default_lambda[..];
        let no = &self.no_flags[..];
        let mut q = vec![0.0; n];
        let mut candidates = vec![(false, false), (false, true)];
        if pose && self.reversed.is_some() {
            candidates.extend([(true, false), (true, true)]);
        }
        let mut score = vec![0usize; candidates.len()];
        for sample in self.robot.sample_seeded(0x7a11, 64) {
            let end = self.robot.fk(&sample);
            let target = if pose {
                Target::Pose {
                    position: end.translation,
                    phi: end.angle,
                }
            } else {
                Target::Position(end.translation)
            };
            for (k, &(reversed, aim_first)) in candidates.iter().enumerate() {
                let choices = Choices {
                    lambda,
                    flip: no,
                    uniform: no,
                    hold: false,
                    peel: false,
                    mu: 0.5,
                    aim_first,
                    reversed,
                    tol: Tol::TIGHT,
                };
                q.copy_from_slice(&prefer);
                if self.attempt(&target, &choices, &prefer, &mut q) {
                    score[k] += 1;
                }
            }
        }
        let mut order: Vec<usize> = (0..candidates.len()).collect();
        // Stable: ties keep the forward, distance-first order.
        order.sort_by_key(|&k| std::cmp::Reverse(score[k]));
        [candidates[order[0]], candidates[order[1]]]
    }

    /// The robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The options.
    pub fn options(&self) -> &Options {
        &self.options
    }

    /// Solves `target`, preferring joint values near the limit midpoints.
    pub fn solve(&self, target: &Target) -> Outcome {
        self.solve_near(target, None)
    }

    /// Seeded mode: solves `target` preferring the solution nearest `seed`
    /// (internal units; continuity along a path). The first attempt keeps
    /// the free joints at the seed and closes the chain with the tail.
    pub fn solve_seeded(&self, target: &Target, seed: &[f64]) -> Outcome {
        self.solve_near(target, Some(seed))
    }

    fn solve_near(&self, target: &Target, seed: Option<&[f64]>) -> Outcome {
        let n = self.robot.dof();
        // A target that is not a point of the plane has no answer to find.
        let target = &match *target {
            Target::Pose { position, phi } if position.is_finite() && phi.is_finite() => {
                // One representative of the orientation, however many turns
                // it was given with.
                Target::Pose {
                    position,
                    phi: wrap_angle(phi),
                }
            }
            Target::Position(position) if position.is_finite() => *target,
            _ => return Outcome::Failed,
        };
        if let Some(reason) = self.disprove(target) {
            return Outcome::Unreachable(reason);
        }
        let prefer: std::borrow::Cow<'_, [f64]> = match seed {
            Some(s) if s.len() == n => self.robot.clamp(s).into(),
            _ => (&self.mid[..]).into(),
        };
        let prefer = &prefer[..];
        let mut q = prefer.to_vec();
        let mut attempts = 0u32;
        let default_lambda = &self.default_lambda[..];
        let no_flip = &self.no_flags[..];
        // 1. The projection method, first try (held at the seed in seeded mode).
        let [(reversed, aim_first), (reversed2, aim_first2)] = match target {
            Target::Pose { .. } => self.strategies[0],
            Target::Position(_) => self.strategies[1],
        };
        let first = Choices {
            lambda: default_lambda,
            flip: no_flip,
            uniform: no_flip,
            hold: seed.is_some(),
            peel: false,
            mu: 0.5,
            aim_first,
            reversed: reversed && seed.is_none(),
            tol: Tol::TIGHT,
        };
        attempts += 1;
        let mut closed = false;
        q.copy_from_slice(prefer);
        if self.attempt(target, &first, prefer, &mut q) {
            closed = true;
            if let Some(s) = self.finish(target, &mut q, Stage::Projection, attempts) {
                return Outcome::Solved(s);
            }
        }
        if !self.options.paper_only && self.free_count(target) > 0 {
            // The second-best strategy.
            let other = Choices {
                hold: false,
                aim_first: aim_first2,
                reversed: reversed2,
                ..first
            };
            let mut q2 = prefer.to_vec();
            attempts += 1;
            if self.attempt(target, &other, prefer, &mut q2)
                && let Some(s) = self.finish(target, &mut q2, Stage::Projection, attempts)
            {
                return Outcome::Solved(s);
            }
        }
        if seed.is_some() {
            let steer = Choices {
                hold: false,
                ..first
            };
            attempts += 1;
            if self.attempt(target, &steer, prefer, &mut q)
                && let Some(s) = self.finish(target, &mut q, Stage::Projection, attempts)
            {
                return Outcome::Solved(s);
            }
        }
        if self.options.paper_only {
            return Outcome::Failed;
        }
        // A loose pass: slacks wider than the output tolerance, so that a
        // target rounded in its last digit, or made with a joint at its
        // limit, is met within tolerance (polished, then verified).
        let loose = Choices {
            hold: false,
            reversed: false,
            tol: Tol::LOOSE,
            ..first
        };
        let mut q3 = prefer.to_vec();
        attempts += 1;
        let loose_closed = self.attempt(target, &loose, prefer, &mut q3);
        if loose_closed && let Some(s) = self.finish(target, &mut q3, Stage::Projection, attempts) {
            return Outcome::Solved(s);
        }
        if self.free_count(target) == 0 && !closed && !loose_closed && self.options.proof_cells > 0
        {
            // The closed form found no branch, even with slack. With no
            // free choice the joint box is small (at most three joints):
            // search it exhaustively, which either finds an answer within
            // the tolerance or proves there is none.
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
                Verdict::Met(mut q) => {
                    if let Some(s) = self.finish(target, &mut q, Stage::Exhaustive, attempts) {
                        return Outcome::Solved(s);
                    }
                }
                Verdict::Impossible => return Outcome::Unreachable(Unreachable::Exhaustive),
                Verdict::Undecided => {}
            }
        }
        // 2. Repair: the first attempt's free joints are usually close.
        let (tight, tight_angle) = self.tight();
        let tol = self.options.tolerance;
        if self.options.repair_iterations > 0 {
            let met = dls::refine(
                &self.robot,
                target,
                &mut q,
                self.options.repair_iterations,
                tight,
                tight_angle,
            );
            // Over-determined targets have no exact solution: when the
            // repair came close, let `finish` balance the errors.
            let (pe, oe) = self.errors(target, &q);
            if (met || (pe <= 10.0 * tol.position && oe <= 10.0 * tol.orientation))
                && let Some(s) = self.finish(target, &mut q, Stage::Repair, attempts)
            {
                return Outcome::Solved(s);
            }
        }
        // 3. Search the free choices.
        let mut rng = seeded_rng(0x5eed_1c0f);
        let slots = self.no_flags.len();
        let mut lambda = vec![0.0; slots];
        let mut flip = vec![false; slots];
        let mut uniform = vec![false; slots];
        let joints = self.robot.joints();
        for _ in 0..self.options.search_attempts {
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
                peel: rng.random::<f64>() < 0.7,
                mu: rng.random::<f64>(),
                aim_first: rng.random::<bool>(),
                reversed: rng.random::<bool>(),
                tol: Tol::TIGHT,
            };
            attempts += 1;
            q.copy_from_slice(prefer);
            if self.attempt(target, &choices, prefer, &mut q)
                && let Some(s) = self.finish(target, &mut q, Stage::Search, attempts)
            {
                return Outcome::Solved(s);
            }
        }
        // 4. Numeric fallback.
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
        let (pe, oe) = self.errors(target, &q);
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
        if let Some(s) = self.finish(target, &mut q, Stage::Fallback, attempts) {
            return Outcome::Solved(s);
        }
        Outcome::Failed
    }

    /// Number of values chosen freely (not by the closed-form tail) for
    /// targets of this kind.
    fn free_count(&self, target: &Target) -> usize {
        let n = self.robot.dof();
        match (target, &self.pose) {
            (Target::Pose { .. }, Some(p)) => (n - 1 - p.o) + p.o.saturating_sub(2),
            _ => n.saturating_sub(2),
        }
    }

    /// The tolerances answers are polished to: 1e-9 of the reach (1e-7 at
    /// most) and 1e-9 rad, or half the solver's tolerance where that is
    /// tighter.
    fn tight(&self) -> (f64, f64) {
        let tol = self.options.tolerance;
        (
            tight_position_tolerance(&self.robot).min(0.5 * tol.position),
            1e-9f64.min(0.5 * tol.orientation),
        )
    }

    /// Provable bounds of the distances the position chain and, in pose
    /// mode, the chain before joint o span: computed once, on first need,
    /// by the branch and bound of [`proof::span_bounds`].
    fn proven(&self) -> &Proven {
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
    fn disprove(&self, target: &Target) -> Option<Unreachable> {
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

    /// Verifies `q` by FK and polishes it if it misses by more than 1e-9
    /// (1e-7 absolute at most, or half the tolerance). On success the
    /// solution takes `q`'s buffer.
    fn finish(
        &self,
        target: &Target,
        q: &mut Vec<f64>,
        stage: Stage,
        attempts: u32,
    ) -> Option<Solution> {
        let (tight, tight_angle) = self.tight();
        if !self.robot.within_limits(q, 0.0) {
            return None;
        }
        let (pe, oe) = self.errors(target, q);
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
        let (pe2, oe2) = self.errors(target, &polished);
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

    /// (position error, orientation error in radians) of `q`.
    pub fn errors(&self, target: &Target, q: &[f64]) -> (f64, f64) {
        let end = self.robot.fk(q);
        match *target {
            Target::Pose { position, phi } => (
                end.translation.distance(position),
                wrap_angle(phi - end.angle).abs(),
            ),
            Target::Position(position) => (end.translation.distance(position), 0.0),
        }
    }

    /// One projection attempt; fills `q` and reports whether the chain closed
    /// within limits (not yet verified by FK).
    fn attempt(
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
                .chain(self.forward(&self.position), n, p, None, choices, prefer, q)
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
                    let Some(c) = self.chain(
                        self.forward(reach),
                        o - 1,
                        inner,
                        heading,
                        choices,
                        prefer,
                        q,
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
                    let Some(c) = self.chain(
                        self.forward(&setup.reach),
                        o,
                        wrist,
                        heading,
                        choices,
                        prefer,
                        q,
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

    /// A pose attempt on the reversed chain (see [`Reversed`]).
    fn attempt_reversed(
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
        let mut scratch: Vec<f64> = rev.maps.iter().enumerate().map(to_rev).collect();
        scratch.extend_from_within(..);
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

    /// Solves the position chain [0, k) for its end (the centre of joint k,
    /// or the end point) to reach `target`, with the heading after joint
    /// k - 1 in `heading`. Returns that heading.
    #[allow(clippy::too_many_arguments)]
    fn chain(
        &self,
        chain: Chain<'_>,
        k: usize,
        target: DVec2,
        heading: Heading,
        choices: &Choices<'_>,
        prefer: &[f64],
        q: &mut [f64],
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
                let aim = (!self.options.paper_only).then_some(reach.direction[i + 1]);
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
        let best = sols.iter().min_by(|a, b| {
            let da = (a.qa - prefer[k - 2]).abs() + (a.qb - prefer[k - 1]).abs();
            let db = (b.qa - prefer[k - 2]).abs() + (b.qb - prefer[k - 1]).abs();
            da.total_cmp(&db)
        })?;
        q[k - 2] = best.qa;
        q[k - 1] = best.qb;
        Some(best.heading)
    }
}

/// A chain of one joint reaching `target`; sets `q` and returns the heading.
#[allow(clippy::too_many_arguments)]
fn single(
    joint: &Joint,
    centre: DVec2,
    c: f64,
    target: DVec2,
    heading: Heading,
    prefer: f64,
    tol: Tol,
    q: &mut f64,
) -> Option<f64> {
    let w = target - centre;
    let fits =
        |h: f64| heading.is_none_or(|(lo, hi)| crate::angles::angle_fits_eps(h, lo, hi, tol.angle));
    match joint.kind() {
        JointKind::Revolute { link } => {
            if (w.length() - link).abs() > tol.length {
                return None;
            }
            let v = if link > 0.0 && w.length() > 0.0 {
                fit_angle_eps(
                    w.y.atan2(w.x) - c,
                    joint.min(),
                    joint.max(),
                    prefer,
                    tol.angle,
                )?
            } else {
                // theta only turns the heading: meet the interval.
                tail::turn_for_heading(joint.min(), joint.max(), heading, c, prefer, tol)?
            };
            *q = v;
            let h = c + v;
            fits(h).then_some(h)
        }
        JointKind::Prismatic { angle } => {
            let h = c + angle;
            let e = DVec2::new(h.cos(), h.sin());
            let s = w.dot(e);
            if w.perp_dot(e).abs() > tol.length
                || s < joint.min() - tol.length
                || s > joint.max() + tol.length
            {
                return None;
            }
            *q = s.clamp(joint.min(), joint.max());
            fits(h).then_some(h)
        }
    }
}

/// Chooses a free joint's value so that the remaining distance |T - C_{i+1}|
/// is as near `want` as its limits allow (Fig. 2: between the maximum
/// projection point and the maximum inverse projection point). `flip` takes
/// the other of the two symmetric solutions. With `aim` (the direction, relative
/// to the new heading, in which the rest of the chain reaches most
/// comfortably), the side is chosen to face the target that way, and a
/// zero-length link is turned to aim the rest of the chain at the target.
#[allow(clippy::too_many_arguments)]
fn steer(
    joint: &Joint,
    centre: DVec2,
    c: f64,
    target: DVec2,
    want: f64,
    range: (f64, f64),
    aim: Option<f64>,
    aim_first: bool,
    flip: bool,
    prefer: f64,
) -> f64 {
    let v = target - centre;
    let dist = v.length();
    let (lo, hi) = (joint.min(), joint.max());
    match joint.kind() {
        JointKind::Revolute { link } => {
            if dist <= 0.0 {
                return prefer.clamp(lo, hi);
            }
            let toward = v.y.atan2(v.x) - c;
            if link <= 0.0 {
                // The distance does not depend on theta: aim the rest.
                return match aim {
                    Some(psi) => fit_angle(toward - psi, lo, hi, prefer).unwrap_or_else(|| {
                        let miss = |t: f64| wrap_angle(toward - psi - t).abs();
                        if miss(lo) <= miss(hi) { lo } else { hi }
                    }),
                    None => prefer.clamp(lo, hi),
                };
            }
            if let (Some(psi), true) = (aim, aim_first) {
                // Present the target to the rest of the chain in its
                // comfortable direction, if the distance that leaves is one
                // it can span: |v|^2 = h^2 + 2 h r cos(psi) + r^2.
                let disc = dist * dist - link * link * psi.sin().powi(2);
                if disc >= 0.0 {
                    let r = -link * psi.cos() + disc.sqrt();
                    if r >= range.0 && r <= range.1 {
                        let theta = toward - (r * psi.sin()).atan2(link + r * psi.cos());
                        if let Some(t) = fit_angle(theta, lo, hi, prefer) {
                            return t;
                        }
                    }
                }
            }
            let cos =
                ((dist * dist + link * link - want * want) / (2.0 * link * dist)).clamp(-1.0, 1.0);
            let delta = cos.acos();
            let a = fit_angle(toward + delta, lo, hi, prefer);
            let b = fit_angle(toward - delta, lo, hi, prefer);
            // How far the target, seen from C_{i+1} and relative to the new
            // heading, is from the comfortable direction (or the preference).
            // The link's direction for toward +- delta is the direction to
            // the target turned by +-delta: no trigonometry needed.
            let u = v / dist;
            let sin = (1.0 - cos * cos).max(0.0).sqrt();
            let aim_unit = aim.map(|psi| DVec2::new(psi.cos(), psi.sin()));
            let score = |t: f64, side: f64| match aim_unit {
                Some(w) => {
                    let d = DVec2::new(u.x * cos - side * u.y * sin, u.y * cos + side * u.x * sin);
                    let r = v - link * d;
                    // -cos of the angle between r and the comfortable
                    // direction d rotated by psi.
                    let comfy = DVec2::new(d.x * w.x - d.y * w.y, d.x * w.y + d.y * w.x);
                    -r.dot(comfy) / r.length().max(f64::MIN_POSITIVE)
                }
                None => (t - prefer).abs(),
            };
            let pick = |x: f64, y: f64| {
                let near_x = score(x, 1.0) <= score(y, -1.0);
                if near_x != flip { x } else { y }
            };
            match (a, b) {
                (Some(x), Some(y)) => pick(x, y),
                (Some(x), None) | (None, Some(x)) => x,
                (None, None) => {
                    // Neither fits: the limit whose remaining distance is
                    // nearest `want`.
                    let miss = |t: f64| {
                        let p = centre + link * DVec2::new((c + t).cos(), (c + t).sin());
                        ((target - p).length() - want).abs()
                    };
                    if miss(lo) <= miss(hi) { lo } else { hi }
                }
            }
        }
        JointKind::Prismatic { angle } => {
            let h = c + angle;
            let e = DVec2::new(h.cos(), h.sin());
            let along = v.dot(e);
            let perp = v.perp_dot(e).abs();
            let root = (want * want - perp * perp).max(0.0).sqrt();
            let (x, y) = (along + root, along - root);
            let miss = |s: f64| ((target - (centre + s * e)).length() - want).abs();
            let (x, y) = (x.clamp(lo, hi), y.clamp(lo, hi));
            let (mx, my) = (miss(x), miss(y));
            let tie = (mx - my).abs() <= 1e-12 * (1.0 + want);
            if tie {
                let near_x = (x - prefer).abs() <= (y - prefer).abs();
                if near_x != flip { x } else { y }
            } else if mx < my {
                x
            } else {
                y
            }
        }
    }
}
