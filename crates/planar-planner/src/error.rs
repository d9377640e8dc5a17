//! The planner's errors, in one leaf module: [`PlanError`] (why
//! [`Planner::plan`](crate::Planner::plan) gives no plan, and of what
//! [`PlanErrorKind`]: no path, invalid input, or an internal error),
//! [`OptionsError`] (options that cannot be planned with), and the reasons
//! its stages give ([`PaperFailure`], [`AStarFailure`]).

use planar_collision::{SceneError, Violation};

use crate::timing::PathError;
use crate::unreachable::UnreachableGoal;

/// Why there is no plan: each reads as a sentence a user can act on.
/// [`PlanError::kind`] tells the three kinds apart: no path (the task
/// cannot be met, or not within the budget), invalid input (options, start
/// or goal), and an internal error (a bug, reported rather than emitted).
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// The goal point lies within an obstacle's safety zone: the end point
    /// cannot get there.
    #[error(
        "the goal point is inside the safety zone of obstacle {obstacle} (distance {distance} from it, safety distance {safety_distance}): move the goal or reduce safety_distance"
    )]
    GoalInZone {
        /// 1-based obstacle number.
        obstacle: usize,
        /// Distance from the goal point to the obstacle.
        distance: f64,
        /// k.
        safety_distance: f64,
    },
    /// The last link, whose position a pose goal fixes, lies within a
    /// safety zone.
    #[error(
        "at the goal pose the last link lies inside the safety zone of obstacle {obstacle}: change the goal orientation or position"
    )]
    GoalLinkInZone {
        /// 1-based obstacle number.
        obstacle: usize,
    },
    /// The inverse kinematics proved the goal out of reach: what is out of
    /// reach, in the goal's terms, and the proof.
    #[error("{0}")]
    GoalUnreachable(#[source] UnreachableGoal),
    /// A joint-vector goal outside the joint limits.
    #[error(
        "the goal q{joint} = {value}{unit} is outside its limits [{min}, {max}]{unit}: give a goal within the limits"
    )]
    GoalOutsideLimits {
        /// 1-based joint number.
        joint: usize,
        /// The value, in the caller's units: file units (degrees) for a
        /// scene from a file, internal units (radians) for one built in
        /// code ([`Scene::from_file`](planar_collision::Scene::from_file)).
        value: f64,
        /// Lower limit, the same units.
        min: f64,
        /// Upper limit, the same units.
        max: f64,
        /// ` deg` or ` rad` for a revolute joint, empty for a prismatic one.
        unit: &'static str,
    },
    /// A joint-vector goal that is in collision.
    #[error("the goal configuration is not collision-free: {0}; give a free goal")]
    GoalInCollision(#[source] Violation),
    /// Configurations meeting the goal were found, but none is free.
    #[error(
        "every one of the {found} configurations found that meet the goal collides with an obstacle, after the search for free ones used its attempts (the closest miss: {closest}): move the goal away from the obstacles"
    )]
    NoFreeGoalConfiguration {
        /// Goal configurations found.
        found: usize,
        /// The violation of the one that came closest to free (the least
        /// intrusion into the obstacles).
        #[source]
        closest: Violation,
    },
    /// The inverse kinematics found no configuration meeting the goal
    /// (without proving it out of reach).
    #[error(
        "the inverse kinematics found no joint vector within the limits that meets the goal: check that the goal is reachable"
    )]
    GoalNotSolved,
    /// The paper's method (alone) failed.
    #[error("the paper's method found no path: {0}")]
    PaperFailed(#[source] PaperFailure),
    /// A* exhausted its budget or the grid.
    #[error("A* on the joint-space grid found no path: {0}")]
    AStarFailed(#[source] AStarFailure),
    /// RRT-Connect grew its node limit without connecting.
    #[error(
        "RRT-Connect grew {nodes} nodes without connecting the start to the goal: the goal may be unreachable without collision"
    )]
    SearchExhausted {
        /// The node limit.
        nodes: usize,
    },
    /// The motion found takes longer at the joints' limits than a plan may
    /// last ([`PathError::TooLong`](crate::PathError::TooLong)): at most
    /// [`max_waypoints`](crate::timing::max_waypoints) waypoints (100,000
    /// for up to 10 joints), one every [`Timing::dt`](crate::Timing::dt) (10 ms).
    #[error("{0}: raise it, or plan a shorter motion")]
    MotionTooLong(#[source] PathError),
    /// A limit of a joint the motion moves is too small for waypoints
    /// [`Timing::dt`](crate::Timing::dt) apart to show (see
    /// [`check_resolution`](crate::timing::check_resolution)): their
    /// finite differences would carry the rounding of the joint's values.
    #[error("{0}: raise it, or keep the joint still")]
    LimitTooFine(#[source] PathError),
    /// A planned motion failed its final certification (a bug: reported
    /// rather than emitted).
    #[error("internal error: {0}; please report it with the scene")]
    Internal(String),
    /// The projection planner used its expansions without joining the
    /// start to the goal.
    #[error(
        "the projection planner made {expansions} expansions without connecting the start to the goal: the goal may be unreachable without collision"
    )]
    ProjectionExhausted {
        /// The expansion limit.
        expansions: usize,
    },
    /// The budget ran out.
    #[error("no path found within {ms} ms: the goal may be unreachable without collision")]
    Timeout {
        /// The budget, milliseconds.
        ms: u128,
    },
    /// The options cannot be planned with (an error of the caller, found
    /// before any search).
    #[error("invalid planner options: {0}")]
    InvalidOptions(#[from] OptionsError),
    /// A start or goal given to [`Planner::plan_between`](crate::Planner::plan_between) that does not fit
    /// the scene.
    #[error("invalid start or goal: {0}")]
    InvalidTask(#[from] SceneError),
}

/// What kind of error a [`PlanError`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PlanErrorKind {
    /// There is no path: the goal cannot be met (out of reach, in a zone, in
    /// collision, no free configuration), a stage gave up, or the budget ran
    /// out. `planar plan` prints it as `no_path`, exit 3.
    NoPath,
    /// The caller's input cannot be planned with: invalid options, a start
    /// or goal that does not fit the scene. `planar plan`: exit 2.
    InvalidInput,
    /// A bug: a planned motion failed its final certification or could not
    /// be timed. `planar plan`: exit 1.
    Internal,
}

impl PlanError {
    /// The kind of this error (see [`PlanErrorKind`]).
    pub fn kind(&self) -> PlanErrorKind {
        match self {
            PlanError::InvalidOptions(_) | PlanError::InvalidTask(_) => PlanErrorKind::InvalidInput,
            PlanError::Internal(_) => PlanErrorKind::Internal,
            _ => PlanErrorKind::NoPath,
        }
    }
}

/// A [`PlannerOptions`](crate::PlannerOptions) field that cannot be planned with.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OptionsError {
    /// A length, fraction or angle that must be positive and finite.
    #[error("{field} = {value} must be a positive finite number")]
    NotPositive {
        /// The field, as `rrt.range`.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A fraction or radius that must be finite and not negative.
    #[error("{field} = {value} must be a finite number >= 0")]
    Negative {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A fraction that must lie in [0, 1] (NaN is not one).
    #[error("{field} = {value} must be a number in [0, 1]")]
    NotAFraction {
        /// The field, as `kpiece.goal_bias`.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A count below its least useful value.
    #[error("{field} = {value} must be at least {least}")]
    TooFew {
        /// The field.
        field: &'static str,
        /// Its value.
        value: usize,
        /// The least value.
        least: usize,
    },
}

/// Why the paper's method stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PaperFailure {
    /// No configuration (even with the improved IK) meets the point of the
    /// end point's path at fraction `s` without interference.
    #[error(
        "at {:.0}% of the end point's straight path every configuration tried interferes ({what})",
        100.0 * .s
    )]
    Interference {
        /// Fraction of the end point's path.
        s: f64,
        /// The first violation of the IK's configuration.
        what: String,
    },
    /// The IK found no configuration for the point at `s`.
    #[error("the inverse kinematics found no configuration at {:.0}% of the end point's path", 100.0 * .s)]
    NoSolution {
        /// Fraction of the end point's path.
        s: f64,
    },
    /// The joint motion between the configurations at `s0` and `s1` stays
    /// blocked however far the step is halved.
    #[error(
        "the joint motion between {:.1}% and {:.1}% of the end point's path interferes",
        100.0 * .s0,
        100.0 * .s1
    )]
    Blocked {
        /// Start of the step.
        s0: f64,
        /// End of the step.
        s1: f64,
    },
    /// The budget ran out.
    #[error("the time budget ran out")]
    Timeout,
    /// The method used its [`PaperOptions::max_solves`](crate::PaperOptions::max_solves) IK solves.
    #[error(
        "the paper's method used its {solves} IK solves (paper.max_solves) before {:.0}% of the end point's path",
        100.0 * .s
    )]
    WorkSpent {
        /// The work budget, IK solves.
        solves: usize,
        /// Fraction of the end point's path reached.
        s: f64,
    },
}

/// Why A* stopped without a path.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AStarFailure {
    /// Every reachable grid node was expanded.
    #[error("every reachable grid node was expanded ({0} nodes)")]
    Exhausted(usize),
    /// The expansion cap was reached.
    #[error("the expansion limit of {0} nodes was reached")]
    Limit(usize),
    /// The budget ran out.
    #[error("the time budget ran out after {0} expansions")]
    Timeout(usize),
    /// The grid cannot index this many joints.
    #[error("the grid supports at most 12 joints")]
    TooManyJoints,
}
