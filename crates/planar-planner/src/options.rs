//! What a plan is asked for: the [`Method`] and the [`PlannerOptions`]
//! (seed, budget, the stages' own options, timing), their defaults and
//! their checks.

use std::time::Duration;

use crate::astar::AStarOptions;
use crate::error::OptionsError;
use crate::kpiece::KpieceOptions;
use crate::paper::PaperOptions;
use crate::rrt::RrtOptions;
use crate::timing::Timing;
use crate::trajectory::TrajectoryOptions;

/// The default seed of [`PlannerOptions`] (and of `planar plan`).
pub const DEFAULT_SEED: u64 = 1;

/// The default planning budget of [`PlannerOptions`], milliseconds.
pub const DEFAULT_TIMEOUT_MS: u64 = 5000;

/// Which planner to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// The paper's method first; where it fails, RRT-Connect from the start
    /// to several goal configurations (the projection planner of
    /// [`crate::kpiece`] for self-collision arms of
    /// [`PROJECTION_MIN_JOINTS`](crate::PROJECTION_MIN_JOINTS) joints or
    /// more, other arms of
    /// [`PROJECTION_MIN_JOINTS_WALLS`](crate::PROJECTION_MIN_JOINTS_WALLS));
    /// then shortcutting (the default).
    #[default]
    Full,
    /// The paper's method alone (Section 4.2): no fallback, no shortcuts.
    Paper,
    /// RRT-Connect and shortcutting, without trying the paper's method.
    Rrt,
    /// A* on a joint-space grid (the paper's comparison baseline).
    AStar,
    /// The bidirectional projection planner ([`crate::kpiece`]) and
    /// shortcutting, without trying the paper's method. Library only: not
    /// a `--method` name of `planar plan`.
    Kpiece,
}

impl Method {
    /// Every method `planar plan --method` names, in the order the
    /// benchmarks report them.
    /// ([`Method::Kpiece`], library only, is not among them.)
    pub const ALL: [Method; 4] = [Method::Paper, Method::Full, Method::Rrt, Method::AStar];

    /// A short name: `paper`, `full`, `rrt`, `astar`, `kpiece`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Full => "full",
            Method::Paper => "paper",
            Method::Rrt => "rrt",
            Method::AStar => "astar",
            Method::Kpiece => "kpiece",
        }
    }
}

/// Options of a [`Planner`](crate::Planner).
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerOptions {
    /// Seed of every random choice: the same seed gives the same plan.
    pub seed: u64,
    /// The wall-clock deadline, a pure cancellation: a plan not complete
    /// within it is [`PlanError::Timeout`](crate::PlanError::Timeout), never a different plan. What is
    /// computed is bounded by counts of work, never by the clock:
    /// [`PaperOptions::max_solves`], [`PaperOptions::via_attempts`],
    /// [`RrtOptions::max_nodes`], [`KpieceOptions::max_expansions`],
    /// [`AStarOptions::max_expansions`],
    /// [`PlannerOptions::goal_configurations`] and
    /// [`PlannerOptions::shortcut_attempts`]; so the same scene, seed and
    /// options give the same plan on any machine and under any load.
    pub timeout: Duration,
    /// Which planner.
    pub method: Method,
    /// Time parameterisation: limits, sampling step.
    pub timing: Timing,
    /// The smoothing of the path and TOPP-RA's grid.
    pub trajectory: TrajectoryOptions,
    /// The paper's method.
    pub paper: PaperOptions,
    /// RRT-Connect.
    pub rrt: RrtOptions,
    /// A* on a grid.
    pub astar: AStarOptions,
    /// The projection planner.
    pub kpiece: KpieceOptions,
    /// How many distinct collision-free goal configurations the sampling
    /// planners aim at (for pose and position goals).
    pub goal_configurations: usize,
    /// Random shortcut attempts after a sampling planner, for an arm of up
    /// to 10 joints; a longer arm gets fewer in proportion (every attempt
    /// checks all its links), twice that on a long chain (at least
    /// `smooth::LONG_CHAIN`, 15, joints, whose shortcuts are certified
    /// only once: horn-25-self's motions 7% shorter), and a quarter of them
    /// in a row without a shortcut ends the search.
    pub shortcut_attempts: usize,
    /// How far each goal configuration's branch pulls the end point back
    /// along the last link, as a fraction of the maximum reach (0: none).
    pub retreat: f64,
}

impl PlannerOptions {
    /// Checks every field a search depends on.
    ///
    /// # Errors
    /// The first field out of its domain (a NaN or zero step would
    /// otherwise burn the whole budget).
    pub fn validate(&self) -> Result<(), OptionsError> {
        let positive = [
            ("rrt.range", self.rrt.range),
            ("rrt.resolution", self.rrt.resolution),
            ("paper.step", self.paper.step),
            ("paper.angle_step", self.paper.angle_step),
            ("astar.resolution", self.astar.resolution),
            ("kpiece.range", self.kpiece.range),
            ("kpiece.resolution", self.kpiece.resolution),
            ("kpiece.cell_size", self.kpiece.cell_size),
            ("kpiece.local_range", self.kpiece.local_range),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(OptionsError::NotPositive { field, value });
            }
        }
        for (field, value) in [
            ("astar.goal_radius", self.astar.goal_radius),
            ("retreat", self.retreat),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(OptionsError::Negative { field, value });
            }
        }
        for (field, value) in [
            ("kpiece.min_valid_fraction", self.kpiece.min_valid_fraction),
            (
                "kpiece.continuous_min_valid_fraction",
                self.kpiece.continuous_min_valid_fraction,
            ),
            ("kpiece.border_fraction", self.kpiece.border_fraction),
            (
                "kpiece.failed_expansion_factor",
                self.kpiece.failed_expansion_factor,
            ),
            ("kpiece.goal_bias", self.kpiece.goal_bias),
            ("kpiece.local_fraction", self.kpiece.local_fraction),
        ] {
            if !(0.0..=1.0).contains(&value) {
                return Err(OptionsError::NotAFraction { field, value });
            }
        }
        for (field, value, least) in [
            ("rrt.max_nodes", self.rrt.max_nodes, 2),
            ("paper.max_solves", self.paper.max_solves, 1),
            ("kpiece.max_expansions", self.kpiece.max_expansions, 1),
        ] {
            if value < least {
                return Err(OptionsError::TooFew {
                    field,
                    value,
                    least,
                });
            }
        }
        Ok(())
    }
}

impl Default for PlannerOptions {
    fn default() -> PlannerOptions {
        PlannerOptions {
            seed: DEFAULT_SEED,
            timeout: Duration::from_millis(DEFAULT_TIMEOUT_MS),
            method: Method::Full,
            timing: Timing::default(),
            trajectory: TrajectoryOptions::default(),
            paper: PaperOptions::default(),
            rrt: RrtOptions::default(),
            astar: AStarOptions::default(),
            kpiece: KpieceOptions::default(),
            goal_configurations: 4,
            shortcut_attempts: 1500,
            retreat: 0.5,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The continuous arms' least valid fraction is checked like the
    /// others: a fraction, named in the error.
    #[test]
    fn the_continuous_least_valid_fraction_is_validated() {
        let mut options = PlannerOptions::default();
        assert!(options.validate().is_ok());
        options.kpiece.continuous_min_valid_fraction = 1.5;
        match options.validate() {
            Err(OptionsError::NotAFraction { field, value }) => {
                assert_eq!(field, "kpiece.continuous_min_valid_fraction");
                assert_eq!(value, 1.5);
            }
            other => panic!("{other:?}"),
        }
    }
}
