//! What a solve is given and what it returns: the [`Target`] (and the
//! seed, checked by [`check_seed`]), and the [`Outcome`] — a [`Solution`]
//! (with the [`IkStage`] that found it), a proof that the target is
//! [`Unreachable`], or `Failed` — or a [`SeedError`] for a seed that cannot
//! be used.

use planar_kinematics::{QLengthError, Robot};

pub use planar_kinematics::Target;

/// Which stage of the solver found the answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum IkStage {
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
    /// choice (see [`IkOptions::proof_cells`](crate::IkOptions::proof_cells)).
    Exhaustive,
}

/// A joint vector meeting the target.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Solution {
    /// Joint values, internal units (radians, lengths), within limits.
    pub q: Vec<f64>,
    /// |FK(q) - target| in length units.
    pub position_error: f64,
    /// Orientation error in radians (0 in position mode).
    pub orientation_error: f64,
    /// The stage that found it.
    pub stage: IkStage,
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
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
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
    /// No joint vector within the limits meets the target: the exhaustive
    /// search of the joint box found none (chains with no free choice, and
    /// targets enclosed by the workspace's boundary curves), or a segment
    /// from the target to a point out of reach meets no boundary curve of
    /// its workspace (the constant-orientation one at its phi for a pose
    /// target; module `solver/decide.rs`, docs/ik-projection.md item 11).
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
            Unreachable::Exhaustive => write!(f, "no joint vector within the limits reaches it"),
        }
    }
}

// The cause of the planner's `PlanError::GoalUnreachable`.
impl std::error::Error for Unreachable {}

/// The result of one solve.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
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

    /// The outcome as a `Result`, for `?`: the solution, or why there is
    /// none ([`NotSolved`], an error).
    ///
    /// # Errors
    /// [`NotSolved::Unreachable`] with the proof, or [`NotSolved::Failed`].
    pub fn into_result(self) -> Result<Solution, NotSolved> {
        match self {
            Outcome::Solved(s) => Ok(s),
            Outcome::Unreachable(why) => Err(NotSolved::Unreachable(why)),
            Outcome::Failed => Err(NotSolved::Failed),
        }
    }
}

/// Why [`Outcome::into_result`] has no solution.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum NotSolved {
    /// Proven out of reach.
    Unreachable(Unreachable),
    /// Not solved within the budget; reachability undecided.
    Failed,
}

impl std::fmt::Display for NotSolved {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NotSolved::Unreachable(why) => write!(f, "the target is out of reach: {why}"),
            NotSolved::Failed => f.write_str(
                "the target was not solved within the budget (its reachability is undecided)",
            ),
        }
    }
}

impl std::error::Error for NotSolved {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            NotSolved::Unreachable(why) => Some(why),
            NotSolved::Failed => None,
        }
    }
}

/// Why a joint-vector seed was refused ([`Solver::try_solve_seeded`],
/// [`try_dls_solve`](crate::dls::try_dls_solve)): a seed must hold one
/// finite value per joint, in internal units (values outside the limits
/// are clamped, not refused).
///
/// [`Solver::try_solve_seeded`]: crate::Solver::try_solve_seeded
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeedError {
    /// The seed does not have one value per joint: the joint-vector
    /// length error every crate shares.
    Length(QLengthError),
    /// A seed value is NaN or infinite.
    NonFinite {
        /// Index of the first such value, from 0.
        index: usize,
    },
}

impl std::fmt::Display for SeedError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SeedError::Length(e) => write!(f, "seed: {e}"),
            SeedError::NonFinite { index } => {
                write!(f, "seed value {index} (from 0) is not finite")
            }
        }
    }
}

impl std::error::Error for SeedError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            SeedError::Length(e) => Some(e),
            SeedError::NonFinite { .. } => None,
        }
    }
}

/// Checks that `seed` holds one finite value per joint of `robot`.
pub(crate) fn check_seed(robot: &Robot, seed: &[f64]) -> Result<(), SeedError> {
    robot.check_q(seed).map_err(SeedError::Length)?;
    match seed.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(SeedError::NonFinite { index }),
        None => Ok(()),
    }
}
