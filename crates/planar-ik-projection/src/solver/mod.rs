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
//! direction first; ranked per robot when the solver is built), then, for
//! pose targets, three attempts that also choose the heading before the
//! last revolute joint (the second peel), repairs the
//! first attempt with a few Levenberg–Marquardt steps, searches the free
//! choices with a seeded generator, and as a last resort runs limit-clamped
//! damped least squares from random starts. Every answer is verified by
//! forward kinematics and polished by Newton steps if it misses by more than
//! 1e-9. A target is `unreachable` only with a proof that no joint vector
//! within limits comes within the tolerance ([`IkOptions::tolerance`]) of it:
//! beyond the chain's provable maximum reach, inside its provable minimum,
//! an orientation outside the sum of the revolute limits, or — where the
//! chain has no free joint (n <= 3 in pose mode, n <= 2 in position mode) —
//! after an exhaustive branch and bound over the joint box.
//! `docs/ik-projection.md` has the details.
//!
//! # Layout
//!
//! The solver's type, options and public entry points are here; each job
//! has its own file:
//!
//! - `outcome.rs`: what a solve is given and returns ([`Target`],
//!   [`Outcome`], [`Solution`], [`Unreachable`], [`IkStage`], and
//!   [`SeedError`] for a seed that cannot be used);
//! - `disprove.rs`: proofs of unreachability, and the exhaustive search
//!   where the chain has no free choice;
//! - `projection.rs`: stage 1, the first attempts and their strategies;
//! - `repair.rs`, `search.rs`, `fallback.rs`: stages 2 to 4;
//! - `verify.rs`: verification by forward kinematics and the polish;
//! - `attempt.rs`: one projection attempt (posture by the last joint, the
//!   position chain);
//! - `reversed.rs`: the reversed chain for pose targets;
//! - `joint.rs`: the per-joint helpers (`steer`, `single`).

mod attempt;
mod decide;
mod disprove;
mod fallback;
mod joint;
mod projection;
mod repair;
mod reversed;
mod search;
mod verify;

use std::ops::ControlFlow;
use std::sync::{Arc, OnceLock};

use planar_geometry::{Transform2, wrap_angle};
use planar_kinematics::{Joint, JointKind, Robot};

use crate::dls::DlsOptions;
use crate::reach::ChainReach;
use disprove::Proven;
use reversed::Reversed;

pub(crate) use crate::outcome::check_seed;
pub use crate::outcome::{IkStage, NotSolved, Outcome, SeedError, Solution, Target, Unreachable};
pub use crate::tolerance::{RESOLUTION, Tolerance};

/// Searched attempts tried before the repair.
const QUICK_SEARCH: usize = 8;

/// Which method the solver runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum IkMethod {
    /// The paper's projection first, then the repair, search, fallback and
    /// exhaustive stages: every reachable target solved, every unreachable
    /// one proven.
    #[default]
    Complete,
    /// The paper's method alone: one projection attempt with its own
    /// choices (`lambda = 1`, the stretched sub-chain), no search, no
    /// fallback.
    Paper,
}

/// What seeded mode ([`Solver::solve_seeded`], and
/// [`Solver::solve_reusing`] with a seed) returns. Either way the seed is
/// first clamped into the limits (call it s), and distances are Euclidean
/// over the whole joint vector in internal units (radians, length units).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SeedPolicy {
    /// The first answer of the stages, the first attempt holding the free
    /// joints (those the closed form does not set) at s and closing the
    /// chain with the branch of the closed-form tail (the last two joints
    /// of the position chain) nearest s in those two joints (L1), the
    /// joint that takes up the orientation then set from it; when that
    /// attempt does not close, the later stages' first answer, which need
    /// not be near s. The cheapest (a seeded solve costs about what an
    /// unseeded one does); what the planner and the workspace's membership
    /// tests use.
    #[default]
    Held,
    /// The nearer of two candidates, each verified by FK: (1) the first
    /// attempt holding the free joints at s, with every branch of the
    /// closed-form tail (both elbows, the representative of each angle
    /// within its limits nearest s) judged by the distance of the whole
    /// joint vector from s, the joints the tail's heading sets (the one
    /// taking up the orientation) included; (2) the continuation from s:
    /// up to [`IkOptions::repair_iterations`] Levenberg–Marquardt steps
    /// from s within the limits (the repair's active set). When neither is
    /// met, the stages of `Held` answer. Where the chain has no free joint
    /// (n <= 3 in pose mode, n <= 2 in position mode, all revolute, or
    /// the others fixed by their limits) the branches are all the
    /// solutions, so the answer is the nearest solution within the limits;
    /// with free joints it is the nearest of those found (the solutions
    /// through s's free joints, and where the continuation from s
    /// converges). Costs the continuation's steps on top of `Held`. The
    /// paper's method alone ([`IkMethod::Paper`]) answers as with `Held`.
    Nearest,
}

/// Tuning of the solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkOptions {
    /// Which method: the complete solver or the paper's method alone.
    pub method: IkMethod,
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
    /// proof of unreachability leaves). The solver widens its position
    /// part to at least [`Tolerance::resolution`] of the robot
    /// ([`Tolerance::attainable_for`]; [`Solver::options`] shows the value
    /// used): 1e-6 length units are below f64's resolution for an arm
    /// whose coordinates reach 1e10.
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
    /// Whether a target the search did not meet is decided by the exact
    /// boundary curves of its workspace (module `decide`: the curves are
    /// enumerated once per solver, on first need; a proof of
    /// unreachability, or witnesses to continue from). `false` leaves
    /// such a target to the search and the fallback alone.
    pub boundary_proofs: bool,
    /// What seeded mode returns: the first answer of the stages
    /// ([`SeedPolicy::Held`], the default) or the nearest of the held
    /// attempt's branches and the continuation from the seed
    /// ([`SeedPolicy::Nearest`], what `planar ik --seed-q` uses).
    pub seed_policy: SeedPolicy,
}

impl Default for IkOptions {
    fn default() -> IkOptions {
        IkOptions {
            method: IkMethod::Complete,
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
            boundary_proofs: true,
            seed_policy: SeedPolicy::Held,
        }
    }
}

impl IkOptions {
    /// The paper's method alone (see [`IkMethod::Paper`]).
    pub fn paper() -> IkOptions {
        IkOptions {
            method: IkMethod::Paper,
            lambda: 1.0,
            ..IkOptions::default()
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

/// The inverse-kinematics solver for one robot. Build once, solve many
/// targets (it is `Sync`: share it across threads).
#[derive(Debug, Clone)]
pub struct Solver {
    robot: Robot,
    options: IkOptions,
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
    /// The boundary curves of the position workspace, on first need
    /// (`None`: incomplete).
    position_curves: OnceLock<Option<Arc<crate::boundary::BoundaryCurves>>>,
    /// The orientation-free part of the constant-orientation curves, on
    /// first need (`None`: incomplete).
    oriented_families: OnceLock<Option<Arc<crate::oriented::OrientedFamilies>>>,
}

impl Solver {
    /// A solver for `robot` with default options.
    pub fn new(robot: &Robot) -> Solver {
        Solver::with_options(robot, IkOptions::default())
    }

    /// A solver for `robot` with `options` (its tolerance widened to what
    /// the robot's arithmetic supports, [`Tolerance::attainable_for`]).
    pub fn with_options(robot: &Robot, options: IkOptions) -> Solver {
        let options = IkOptions {
            tolerance: options.tolerance.attainable_for(robot),
            ..options
        };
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
            position_curves: OnceLock::new(),
            oriented_families: OnceLock::new(),
        };
        if options.method != IkMethod::Paper {
            solver.strategies = [solver.rank_strategies(true), solver.rank_strategies(false)];
        }
        solver
    }

    /// A solver for the chain of this robot's joints from `from` on, based
    /// at the origin (the frame after joint `from - 1`), with `options`.
    /// The sub-chain reaches are this solver's own, so this costs far less
    /// than [`Solver::with_options`] on the sub-chain; the reversed-chain
    /// strategy is left out. `None` when `from` leaves no joint.
    pub fn for_joints_from(&self, from: usize, options: IkOptions) -> Option<Solver> {
        let joints = self.robot.joints().get(from..)?.to_vec();
        if joints.is_empty() {
            return None;
        }
        let robot = Robot::new(self.robot.name(), Transform2::IDENTITY, joints).ok()?;
        let options = IkOptions {
            tolerance: options.tolerance.attainable_for(&robot),
            ..options
        };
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
            position_curves: OnceLock::new(),
            oriented_families: OnceLock::new(),
            robot,
        };
        if options.method != IkMethod::Paper {
            solver.strategies = [solver.rank_strategies(true), solver.rank_strategies(false)];
        }
        Some(solver)
    }

    /// This solver's robot with other `options`: what the solver derived
    /// from the robot alone (sub-chain reaches, proven bounds) is kept, so
    /// this is much cheaper than [`Solver::with_options`] on a long chain.
    pub fn with_options_of(&self, options: IkOptions) -> Solver {
        let options = IkOptions {
            tolerance: options.tolerance.attainable_for(&self.robot),
            ..options
        };
        let slots = self.default_lambda.len();
        let mut solver = Solver {
            options,
            default_lambda: vec![options.lambda; slots],
            ..self.clone()
        };
        if options.method == IkMethod::Paper {
            solver.strategies = [[(false, false), (false, true)]; 2];
        } else if (self.options.method == IkMethod::Paper) || self.options.lambda != options.lambda
        {
            // The ranking depends on the first attempt's choices.
            solver.strategies = [solver.rank_strategies(true), solver.rank_strategies(false)];
        }
        solver
    }

    /// The robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The options.
    pub fn options(&self) -> &IkOptions {
        &self.options
    }

    /// Solves `target`, preferring joint values near the limit midpoints.
    pub fn solve(&self, target: &Target) -> Outcome {
        self.solve_near(target, None, Vec::new())
    }

    /// Solves every target, on `threads` threads (at least 1; 0 means all
    /// the machine's cores), in input order: `out[i]` is exactly
    /// `self.solve(&targets[i])`, whatever the thread count. The targets
    /// are cut into one contiguous chunk per thread (std's scoped threads:
    /// no pool, no dependency), so a batch much larger than the thread
    /// count keeps every core busy.
    pub fn solve_batch(&self, targets: &[Target], threads: usize) -> Vec<Outcome> {
        let threads = if threads == 0 {
            std::thread::available_parallelism().map_or(1, |n| n.get())
        } else {
            threads
        };
        let chunk = targets.len().div_ceil(threads.max(1)).max(1);
        if threads <= 1 || targets.len() <= chunk {
            return targets.iter().map(|t| self.solve(t)).collect();
        }
        std::thread::scope(|scope| {
            let handles: Vec<_> = targets
                .chunks(chunk)
                .map(|part| {
                    scope.spawn(move || part.iter().map(|t| self.solve(t)).collect::<Vec<_>>())
                })
                .collect();
            handles
                .into_iter()
                .flat_map(|h| match h.join() {
                    Ok(part) => part,
                    Err(panic) => std::panic::resume_unwind(panic),
                })
                .collect()
        })
    }

    /// As [`Solver::solve`], or [`Solver::solve_seeded`] with a `seed`, the
    /// answer's joint vector built in `buffer`'s allocation (its contents do
    /// not matter). A batch that hands each answer's vector back solves its
    /// common targets (those the first attempt answers) without allocating.
    /// The outcome is exactly that of `solve` or `solve_seeded`.
    ///
    /// ```
    /// use planar_geometry::DVec2;
    /// use planar_ik_projection::{Outcome, Solver, Target};
    ///
    /// let solver = Solver::new(&planar_kinematics::paper_robot());
    /// let mut buffer = Vec::new();
    /// for x in [70.0, 80.0, 90.0] {
    ///     let target = Target::Position(DVec2::new(x, 80.0));
    ///     let outcome = solver.solve_reusing(&target, None, buffer);
    ///     assert_eq!(outcome, solver.solve(&target));
    ///     buffer = match outcome {
    ///         Outcome::Solved(s) => s.q,
    ///         _ => Vec::new(),
    ///     };
    /// }
    /// ```
    pub fn solve_reusing(
        &self,
        target: &Target,
        seed: Option<&[f64]>,
        buffer: Vec<f64>,
    ) -> Outcome {
        match seed {
            Some(s) if check_seed(&self.robot, s).is_ok() => {
                self.solve_near(target, Some(s), buffer)
            }
            _ => self.solve_near(target, None, buffer),
        }
    }

    /// Seeded mode: solves `target` preferring a solution near `seed`
    /// (internal units; continuity along a path). What is returned exactly
    /// is [`IkOptions::seed_policy`]'s: by default ([`SeedPolicy::Held`])
    /// the first attempt keeps the free joints at the seed and closes the
    /// chain with the tail's branch nearest it in the tail's two joints,
    /// and failing that the later stages answer; with
    /// [`SeedPolicy::Nearest`], the nearer of the held attempt's best
    /// branch judged over the whole joint vector and the continuation from
    /// the seed: the nearest solution within the limits where the chain
    /// has no free joint (a 3R arm's pose, a 2R arm's position).
    ///
    /// The seed must hold one finite value per joint; values outside the
    /// limits are clamped. A seed that does not (the wrong length, a NaN or
    /// an infinite value) is not used: the outcome is exactly that of
    /// [`Solver::solve`]. [`Solver::try_solve_seeded`] refuses such a seed
    /// with a [`SeedError`] instead.
    pub fn solve_seeded(&self, target: &Target, seed: &[f64]) -> Outcome {
        self.try_solve_seeded(target, seed)
            .unwrap_or_else(|_| self.solve(target))
    }

    /// Seeded mode with the seed checked: as [`Solver::solve_seeded`], but
    /// a seed that is not one finite value per joint is refused.
    ///
    /// # Errors
    /// [`SeedError::Length`] when `seed` does not have one value per joint,
    /// [`SeedError::NonFinite`] when a value is NaN or infinite; the target
    /// is not looked at then.
    ///
    /// # Example
    /// ```
    /// use planar_geometry::DVec2;
    /// use planar_ik_projection::{SeedError, Solver, Target};
    /// use planar_kinematics::{QLengthError, paper_robot};
    ///
    /// let robot = paper_robot();
    /// let solver = Solver::new(&robot);
    /// let target = Target::Position(DVec2::new(81.2017, 88.6496));
    /// assert_eq!(
    ///     solver.try_solve_seeded(&target, &[0.0; 2]),
    ///     Err(SeedError::Length(QLengthError { expected: 5, found: 2 }))
    /// );
    /// let seed = robot.mid_configuration();
    /// assert!(solver.try_solve_seeded(&target, &seed).unwrap().solution().is_some());
    /// ```
    pub fn try_solve_seeded(&self, target: &Target, seed: &[f64]) -> Result<Outcome, SeedError> {
        check_seed(&self.robot, seed)?;
        Ok(self.solve_near(target, Some(seed), Vec::new()))
    }

    /// The pipeline behind [`Solver::solve`] and [`Solver::solve_seeded`]:
    /// the cheap proofs, then the stages in order until one answers. A
    /// seed has passed [`check_seed`].
    /// `buffer` becomes the first attempt's joint vector.
    fn solve_near(&self, target: &Target, seed: Option<&[f64]>, buffer: Vec<f64>) -> Outcome {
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
        if self.options.method != IkMethod::Paper
            && let Some(reason) = self.peeled_far(target)
        {
            return Outcome::Unreachable(reason);
        }
        let prefer: std::borrow::Cow<'_, [f64]> = match seed {
            Some(s) => self.robot.clamp(s).into(),
            None => (&self.mid[..]).into(),
        };
        let prefer = &prefer[..];
        let mut q = buffer;
        q.clear();
        q.extend_from_slice(prefer);
        let mut attempts = 0u32;
        // 0. Seeded, nearest: the held attempt judged whole and the
        // continuation from the seed, the nearer of the two.
        if seed.is_some()
            && self.options.seed_policy == SeedPolicy::Nearest
            && self.options.method != IkMethod::Paper
            && let Some(s) = self.nearest_seeded(target, prefer, &mut attempts)
        {
            return Outcome::Solved(s);
        }
        // 1. The projection method (`projection.rs`).
        let closed =
            match self.first_attempts(target, seed.is_some(), prefer, &mut q, &mut attempts) {
                ControlFlow::Break(outcome) => return outcome,
                ControlFlow::Continue(closed) => closed,
            };
        // The closed form found no branch, even with slack. With no free
        // choice the joint box is small (at most three joints): search it
        // exhaustively (`disprove.rs`).
        if self.free_count(target) == 0
            && !closed
            && self.options.proof_cells > 0
            && let Some(outcome) = self.exhaustive(target, attempts)
        {
            return outcome;
        }
        // 2. A few searched attempts first: a projection attempt costs a
        // fraction of the repair's Levenberg-Marquardt steps
        // (`search.rs`).
        let mut rng = planar_kinematics::seeded_rng(0x5eed_1c0f);
        let quick = QUICK_SEARCH.min(self.options.search_attempts);
        let mut repair_from = q.clone();
        if let Some(s) = self.search_with(&mut rng, quick, target, prefer, &mut q, &mut attempts) {
            return Outcome::Solved(s);
        }
        // 3. Repair: the first attempt's free joints are usually close
        // (`repair.rs`).
        if let Some(s) = self.repair(target, &mut repair_from, attempts) {
            return Outcome::Solved(s);
        }
        // 4. The exact decision by the workspace's boundary curves
        // (`decide.rs`): a proof, or a target enclosed by curves, with
        // witnesses near it.
        match self.decide(target, attempts) {
            Some(decide::Decision::Solved(s)) => return Outcome::Solved(s),
            Some(decide::Decision::Unreachable(proof)) => return Outcome::Unreachable(proof),
            // Enclosed by curves: the exhaustive search of the joint box
            // proves or finds (`disprove.rs`).
            Some(decide::Decision::Open) => {
                if self.options.proof_cells > 0
                    && let Some(outcome) = self.exhaustive(target, attempts)
                {
                    return outcome;
                }
            }
            None => {}
        }
        // 5. The rest of the search.
        let rest = self.options.search_attempts - quick;
        if let Some(s) = self.search_with(&mut rng, rest, target, prefer, &mut q, &mut attempts) {
            return Outcome::Solved(s);
        }
        // 4. Numeric fallback (`fallback.rs`).
        match self.fallback(target, prefer, attempts) {
            Some(s) => Outcome::Solved(s),
            None => Outcome::Failed,
        }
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

    /// How far `q` is from `target`: the position error (length units) and
    /// the orientation error (radians, wrapped; 0 for a position target),
    /// as a [`Tolerance`] to compare with one ([`Tolerance::admits`]).
    pub fn errors(&self, target: &Target, q: &[f64]) -> Tolerance {
        let end = self.robot.fk(q);
        match *target {
            Target::Pose { position, phi } => Tolerance {
                position: end.translation.distance(position),
                orientation: wrap_angle(phi - end.angle).abs(),
            },
            Target::Position(position) => Tolerance {
                position: end.translation.distance(position),
                orientation: 0.0,
            },
        }
    }
}
