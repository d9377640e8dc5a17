//! The planner: goal analysis, the paper's method first, then RRT-Connect,
//! shortcutting, a certified re-check of every motion and the time
//! parameterisation; plans and the reasons there is none.

use std::sync::Arc;
use std::time::{Duration, Instant};

use planar_collision::{CollisionChecker, Goal, MotionCheck, Scene};
use planar_ik_projection::Solver;
use planar_kinematics::seeded_rng;

use crate::astar;
use crate::budget::{Budget, Work};
use crate::compensator::Compensator;
use crate::error::PlanError;
use crate::goal::{self, GoalConfigs};
use crate::kpiece;
use crate::options::{Method, PlannerOptions};
use crate::paper::PaperContext;
use crate::rrt;
use crate::smooth;
use crate::space::Space;
use crate::timing::{PathError, Waypoint};
use crate::trajectory::{Trajectory, smooth_trajectory};

mod sampling;

/// The planner keeps every link at least k + PLANNING_MARGIN x (the
/// robot's maximum reach, at least 1) from every obstacle where the start
/// and a goal configuration allow (else exactly k): a hair of room for
/// checkers with other geometry.
pub const PLANNING_MARGIN: f64 = 1e-6;

/// The least joint count for which [`Method::Full`] searches with the
/// projection planner ([`crate::kpiece`]) rather than RRT-Connect, on arms
/// whose links may not cross: on the 15- to 30-link self-collision horns
/// it plans where RRT-Connect mostly runs out of time; on 10 links
/// RRT-Connect is as fast (docs/planner.md).
pub const PROJECTION_MIN_JOINTS: usize = 15;

/// The least joint count for which [`Method::Full`] searches with the
/// projection planner on arms whose links may cross (walls only): from
/// 25 links on, RRT-Connect's trees grow large and the projection planner
/// takes 0.65x (horn-25) and 0.4x (horn-30) of its CPU time; on 15 and
/// 20 links and OMPL's 20-link corridor RRT-Connect is cheaper
/// (docs/planner.md).
pub const PROJECTION_MIN_JOINTS_WALLS: usize = 25;

/// Which part of the planner found the path. With the `serde` feature it
/// serialises as its [`name`](Stage::name).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum Stage {
    /// The start already meets the goal.
    AtGoal,
    /// The paper's method (interpolation and the improved IK).
    Paper,
    /// The paper's method through a via point of the end point.
    PaperVia,
    /// A straight joint-space motion to a goal configuration.
    Direct,
    /// RRT-Connect.
    Rrt,
    /// A* on the grid.
    #[cfg_attr(feature = "serde", serde(rename = "astar"))]
    AStar,
    /// The projection planner ([`crate::kpiece`]).
    Kpiece,
}

impl Stage {
    /// A short name.
    pub fn name(self) -> &'static str {
        match self {
            Stage::AtGoal => "at-goal",
            Stage::Paper => "paper",
            Stage::PaperVia => "paper-via",
            Stage::Direct => "direct",
            Stage::Rrt => "rrt",
            Stage::AStar => "astar",
            Stage::Kpiece => "kpiece",
        }
    }
}

/// A plan: the geometric path and its timed waypoints. Two plans are
/// equal when everything but [`Plan::elapsed`] is: the same scene, seed
/// and options give equal plans.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Plan {
    /// The path's vertices, internal units, from the start to a
    /// configuration meeting the goal; every straight motion between two
    /// consecutive vertices is certified free by
    /// [`CollisionChecker::check_motion`](planar_collision::CollisionChecker::check_motion).
    pub path: Vec<Vec<f64>>,
    /// The timed waypoints: samples of the trajectory at equal steps of
    /// at most 10 ms, with their velocities; every straight motion between
    /// two of them is certified free (see [`crate::trajectory`]).
    pub waypoints: Vec<Waypoint>,
    /// The continuous trajectory the waypoints sample: the path with its
    /// corners blended, timed by TOPP-RA; position, velocity and
    /// acceleration at any time.
    pub trajectory: Trajectory,
    /// Which part of the planner found the path.
    pub stage: Stage,
    /// Wall-clock planning time (not part of the deterministic output).
    pub elapsed: Duration,
}

impl PartialEq for Plan {
    /// Everything but the wall-clock `elapsed`.
    fn eq(&self, other: &Plan) -> bool {
        self.path == other.path
            && self.waypoints == other.waypoints
            && self.trajectory == other.trajectory
            && self.stage == other.stage
    }
}

/// Plans motions in one scene. Build once (it prepares the IK solvers and
/// the checker with the planning margin), plan many times: the scene's own
/// task with [`Planner::plan`], any other start and goal in the same scene
/// with [`Planner::plan_between`]. Owns its scene (shared through an
/// [`Arc`]), and is `Send + Sync`: one planner can serve several threads.
#[derive(Debug, Clone)]
pub struct Planner {
    scene: Arc<Scene>,
    solver: Solver,
    /// The scene's checker with k widened by [`PLANNING_MARGIN`] x the
    /// reach (at least 1).
    margin: Option<CollisionChecker>,
    /// The IK with a small budget, for the many solves of goal sampling
    /// and retreats; built when first needed.
    quick: std::sync::OnceLock<Solver>,
    compensator: Compensator,
    space: Space,
    /// What shortcutting lowers: the path's time at the velocity limits.
    cost: smooth::TimeCost,
    options: PlannerOptions,
}

impl Planner {
    /// A planner for `scene` (a [`Scene`], or an [`Arc`] of one to share it).
    pub fn new(scene: impl Into<Arc<Scene>>, options: PlannerOptions) -> Planner {
        let scene: Arc<Scene> = scene.into();
        let solver = Solver::new(scene.robot());
        Planner {
            compensator: Compensator::from_solver(&solver),
            solver,
            margin: CollisionChecker::new(
                scene.robot().clone(),
                scene.obstacles().to_vec(),
                scene.safety_distance() + PLANNING_MARGIN * scene.robot().max_reach().max(1.0),
            )
            .ok(),
            quick: std::sync::OnceLock::new(),
            space: Space::new(scene.robot()),
            cost: smooth::TimeCost::new(&crate::timing::limits(scene.robot()).velocity),
            scene,
            options,
        }
    }

    fn quick(&self) -> &Solver {
        self.quick.get_or_init(|| {
            self.solver
                .with_options_of(crate::compensator::quick_options())
        })
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The shared scene.
    pub fn shared_scene(&self) -> &Arc<Scene> {
        &self.scene
    }

    /// The options.
    pub fn options(&self) -> &PlannerOptions {
        &self.options
    }

    /// The weighted joint space the sampling planners search.
    pub fn space(&self) -> &Space {
        &self.space
    }

    /// Plans from the scene's start to its goal with the configured method.
    ///
    /// # Errors
    /// [`PlanError`] with the reason: a goal that no free configuration meets
    /// (answered quickly, before any search), a failed method, or the
    /// budget exhausted.
    pub fn plan(&self) -> Result<Plan, PlanError> {
        self.plan_in(&self.scene)
    }

    /// Plans from `start` to `goal` (internal units: radians for revolute
    /// joints) in the planner's scene, reusing what the planner built: the
    /// IK solvers, the checker and its broad phase.
    ///
    /// # Errors
    /// [`PlanError::InvalidTask`] for a start or goal of the wrong length or
    /// with non-finite values, a start outside the limits or in collision;
    /// otherwise as [`Planner::plan`].
    pub fn plan_between(&self, start: &[f64], goal: Goal) -> Result<Plan, PlanError> {
        let task = self.scene.with_task(start.to_vec(), goal)?;
        self.plan_in(&task)
    }

    /// Plans `scene`'s task; `scene` has this planner's robot, obstacles
    /// and safety distance.
    ///
    /// The deadline only cancels: every stage stops by its count of work,
    /// and where any loop saw the deadline passed (its answer may then
    /// differ from the one it would have computed with more time), or a
    /// plan is complete only after it, the answer is [`PlanError::Timeout`].
    /// So a plan returned is the one any machine returns.
    fn plan_in(&self, scene: &Scene) -> Result<Plan, PlanError> {
        self.options.validate()?;
        let started = Instant::now();
        let budget = Budget::new(self.options.timeout);
        let result = self.search(scene, &budget, started);
        let late = match &result {
            Ok(_) => budget.expired(),
            Err(_) => budget.cancelled(),
        };
        if late {
            return Err(PlanError::Timeout {
                ms: self.options.timeout.as_millis(),
            });
        }
        result
    }

    /// [`Planner::plan_in`]'s stages, each bounded by its work budget;
    /// an answer given after `budget` was seen expired is replaced by
    /// [`PlanError::Timeout`] by the caller.
    fn search(&self, scene: &Scene, budget: &Budget, started: Instant) -> Result<Plan, PlanError> {
        let timeout = PlanError::Timeout {
            ms: self.options.timeout.as_millis(),
        };
        let exact = scene.checker();
        let start = scene.start().to_vec();
        // Plan against the safety distance widened by a hair, where the
        // start allows: plans then keep a margin against other geometry
        // kernels; the goal and the output are judged with the exact k.
        let mut checker = match &self.margin {
            Some(m) if m.is_free(&start) => m,
            _ => exact,
        };
        let mut rng = seeded_rng(self.options.seed);
        let goal = goal::analyse(scene, &self.solver)?;
        if goal.met_by(&self.solver, &start) {
            return self.finish(vec![start], Stage::AtGoal, started);
        }

        // 1. The paper's method. Where it fails, the part it planned seeds
        // the start tree of RRT-Connect.
        let mut start_branch = vec![start.clone()];
        if matches!(self.options.method, Method::Full | Method::Paper) {
            // The stage stops by its count of IK solves (never the clock),
            // so the prefix that seeds RRT is the same on every machine.
            let work = Work::new(self.options.paper.max_solves);
            let mut prefix = vec![start.clone()];
            let attempt = PaperContext {
                checker,
                solver: &self.solver,
                compensator: &self.compensator,
                options: &self.options.paper,
                budget,
                work: &work,
            }
            .plan_into(&mut prefix, &[], &goal);
            start_branch = prefix.clone();
            match attempt.map(|()| prefix) {
                Ok(path) => {
                    let mut proven = smooth::Proven::default();
                    let path = if self.options.method == Method::Full {
                        smooth::greedy(checker, &path, self.sample_spacing(), budget, &mut proven)
                    } else {
                        path
                    };
                    return self.certified(path, Stage::Paper, started, &proven);
                }
                Err(failure) => {
                    if self.options.method == Method::Full
                        && let Some(path) = self.paper_via(scene, &goal, &mut rng, budget)
                    {
                        let mut proven = smooth::Proven::default();
                        let path = smooth::greedy(
                            checker,
                            &path,
                            self.sample_spacing(),
                            budget,
                            &mut proven,
                        );
                        return self.certified(path, Stage::PaperVia, started, &proven);
                    }
                    if self.options.method == Method::Paper {
                        return Err(if budget.expired() {
                            timeout
                        } else {
                            PlanError::PaperFailed(failure)
                        });
                    }
                }
            }
        }

        // 2. Goal configurations: several, collision-free.
        let goals = match goal::configurations(
            scene,
            self.quick(),
            &self.compensator,
            &goal,
            self.options.goal_configurations,
            &mut rng,
            budget,
        ) {
            Ok(g) => g,
            Err(_) if budget.expired() => return Err(timeout),
            Err(e @ (PlanError::NoFreeGoalConfiguration { .. } | PlanError::GoalNotSolved))
                if matches!(
                    self.options.method,
                    Method::Full | Method::Rrt | Method::Kpiece
                ) =>
            {
                // Free goal configurations are rare: look for them from
                // the start tree's nodes that come near the goal: the
                // projection planner's on the arms it searches (up to its
                // expansions), else RRT's (up to `rrt.max_nodes` nodes).
                let mut proven = smooth::Proven::default();
                if self.uses_projection() {
                    return match self.projection_search(
                        checker,
                        &goal,
                        &start_branch,
                        &[],
                        &mut rng,
                        budget,
                    ) {
                        Some(path) => {
                            let path =
                                self.shorten(checker, &goal, path, &mut rng, budget, &mut proven);
                            self.certified(path, Stage::Kpiece, started, &proven)
                        }
                        None => Err(e),
                    };
                }
                let found = self.towards_rare_goal(
                    checker,
                    &goal,
                    &start_branch,
                    &mut rng,
                    budget,
                    &mut proven,
                );
                return match found {
                    Some(path) => self.certified(path, Stage::Rrt, started, &proven),
                    None => Err(e),
                };
            }
            Err(e) => return Err(e),
        };
        let GoalConfigs { mut configs } = goals;
        if !std::ptr::eq(checker, exact) {
            if configs.iter().any(|g| checker.is_free(g)) {
                configs.retain(|g| checker.is_free(g));
            } else {
                checker = exact;
            }
        }

        if self.options.method == Method::AStar {
            return match astar::plan(
                checker,
                &self.space,
                &start,
                &configs,
                &self.options.astar,
                budget,
            ) {
                Ok(path) => self.certified(path, Stage::AStar, started, &smooth::Proven::default()),
                Err(_) if budget.expired() => Err(timeout),
                Err(e) => Err(PlanError::AStarFailed(e)),
            };
        }

        // 3. A straight motion to a goal configuration, nearest first.
        let mut order: Vec<usize> = (0..configs.len()).collect();
        order.sort_by(|&a, &b| {
            self.space
                .distance2(&start, &configs[a])
                .total_cmp(&self.space.distance2(&start, &configs[b]))
        });
        for &i in &order {
            // The goal configuration's image nearest the start: continuous
            // joints go the short way round.
            let end = self.space.toward(&start, &configs[i]);
            if checker.check_motion(&start, &end).is_free() {
                let proven = smooth::Proven::default();
                return self.certified(vec![start, end], Stage::Direct, started, &proven);
            }
        }

        // 4. RRT-Connect from the start to the goal configurations, each
        // with its branch pulled back along the arm's axis; then shortcuts.
        let reach = scene.robot().max_reach();
        // Each retreat is bounded by its steps and depth.
        let unlimited = Work::unlimited();
        let retreating = PaperContext {
            checker,
            solver: self.quick(),
            compensator: &self.compensator,
            options: &self.options.paper,
            budget,
            work: &unlimited,
        };
        let branches: Vec<Vec<Vec<f64>>> = configs
            .iter()
            .map(|g| retreating.retreat(g, self.options.retreat * reach))
            .collect();
        let projection = self.uses_projection();
        let found = if projection {
            self.projection_search(checker, &goal, &start_branch, &branches, &mut rng, budget)
        } else {
            rrt::plan(
                checker,
                &self.space,
                &start_branch,
                &branches,
                &self.options.rrt,
                &mut rng,
                budget,
            )
        };
        let stage = if projection {
            Stage::Kpiece
        } else {
            Stage::Rrt
        };
        match found {
            Some(path) => {
                let mut proven = smooth::Proven::default();
                let path = self.shorten(checker, &goal, path, &mut rng, budget, &mut proven);
                self.certified(path, stage, started, &proven)
            }
            None if budget.expired() => Err(timeout),
            None if projection => Err(PlanError::ProjectionExhausted {
                expansions: self.options.kpiece.max_expansions,
            }),
            None => Err(PlanError::SearchExhausted {
                nodes: self.options.rrt.max_nodes,
            }),
        }
    }

    /// The paper's method through one via point of the end point: free
    /// points of the workspace drawn at random (outside every safety zone
    /// by a margin), each tried as start -> via -> goal, all of them within
    /// one [`PaperOptions::max_solves`].
    fn paper_via(
        &self,
        scene: &Scene,
        goal: &goal::GoalSpec,
        rng: &mut rand::rngs::Xoshiro256PlusPlus,
        budget: &Budget,
    ) -> Option<Vec<Vec<f64>>> {
        use rand::RngExt;
        let robot = scene.robot();
        let base = robot.base().translation;
        let reach = robot.max_reach();
        let margin = scene.safety_distance() + 0.05 * reach;
        let work = Work::new(self.options.paper.max_solves);
        for _ in 0..self.options.paper.via_attempts {
            if work.exhausted() || budget.expired() {
                break;
            }
            let r = reach * rng.random_range(0.2f64..0.95).sqrt();
            let a = rng.random_range(0.0..std::f64::consts::TAU);
            let via = base + r * planar_geometry::DVec2::from_angle(a);
            if scene
                .obstacles()
                .iter()
                .any(|o| o.contains_point(via) || o.distance_to_point(via) < margin)
            {
                continue;
            }
            let context = PaperContext {
                checker: scene.checker(),
                solver: &self.solver,
                compensator: &self.compensator,
                options: &self.options.paper,
                budget,
                work: &work,
            };
            if let Ok(path) = context.plan_through(scene.start(), &[via], goal) {
                return Some(path);
            }
        }
        None
    }

    /// Re-checks every motion of the path (certified) and times it; the
    /// motions in `proven` (these very values) were certified by the
    /// checker that planned them and are not checked again. That checker
    /// is the scene's, or the same with a wider safety distance (the
    /// planning margin): a motion it proves free keeps the wider distance
    /// from every obstacle, so it is proven free in the scene too.
    fn certified(
        &self,
        path: Vec<Vec<f64>>,
        stage: Stage,
        started: Instant,
        proven: &smooth::Proven,
    ) -> Result<Plan, PlanError> {
        let path = self.space.simplify(path);
        let checker = self.scene.checker();
        for w in path.windows(2) {
            if proven.contains(&w[0], &w[1]) {
                continue;
            }
            if let MotionCheck::Blocked { t, cause, .. } = checker.check_motion(&w[0], &w[1]) {
                // Every accepted edge was checked when it was made; this is a
                // bug, reported rather than emitted.
                return Err(PlanError::Internal(format!(
                    "a planned motion is blocked at t = {t} ({cause:?})"
                )));
            }
        }
        self.finish(path, stage, started)
    }

    fn finish(
        &self,
        path: Vec<Vec<f64>>,
        stage: Stage,
        started: Instant,
    ) -> Result<Plan, PlanError> {
        let (trajectory, waypoints) = smooth_trajectory(
            self.scene.checker(),
            self.scene.robot(),
            &path,
            &self.options.timing,
            &self.options.trajectory,
        )
        .map_err(|e| match e {
            e @ PathError::TooLong { .. } => PlanError::MotionTooLong(e),
            e @ PathError::LimitTooFine { .. } => PlanError::LimitTooFine(e),
            // The planner's own vertices have one finite value per joint;
            // a time law that breaks the limits is a bug, reported.
            e => PlanError::Internal(format!("the planned path cannot be timed: {e}")),
        })?;
        Ok(Plan {
            path,
            waypoints,
            trajectory,
            stage,
            elapsed: started.elapsed(),
        })
    }
}
