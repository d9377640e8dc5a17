//! The sampling stage's searches and the shortening after them: which
//! search runs (RRT-Connect or the projection planner), the projection
//! planner's task-space goal hooks, RRT towards a goal whose free
//! configurations are rare, and the shortening every searched path gets.

use planar_collision::CollisionChecker;

use super::*;

impl Planner {
    /// [`PlannerOptions::shortcut_attempts`] for this arm.
    pub(super) fn shortcut_attempts(&self) -> usize {
        let dof = self.scene.robot().dof().max(10);
        // A long chain certifies its shortcuts once (smooth::shortcut), so
        // an attempt costs it little more than its sampled check.
        let per = if dof >= smooth::LONG_CHAIN { 20 } else { 10 };
        self.options.shortcut_attempts.saturating_mul(per) / dof
    }

    /// The end moved along the goal's self-motion where that is faster,
    /// shortcuts, the end again, then the greedy pass.
    pub(super) fn shorten(
        &self,
        checker: &CollisionChecker,
        goal: &goal::GoalSpec,
        path: Vec<Vec<f64>>,
        rng: &mut rand::rngs::Xoshiro256PlusPlus,
        budget: &Budget,
        proven: &mut smooth::Proven,
    ) -> Vec<Vec<f64>> {
        let spacing = self.sample_spacing();
        let retarget = |path: Vec<Vec<f64>>, proven: &mut smooth::Proven| {
            let goal::GoalSpec::Target { target, .. } = goal else {
                return path;
            };
            // The goal configuration nearest to a vertex: damped least
            // squares from it (the smallest joint motion), checked like
            // every goal configuration.
            let nearest = |q: &[f64]| {
                let g = planar_ik_projection::dls_solve(
                    self.scene.robot(),
                    target,
                    Some(q),
                    &local_dls(),
                )?;
                (goal.met_by(&self.solver, &g) && self.scene.checker().is_free(&g))
                    .then(|| self.space.toward(q, &g))
            };
            smooth::retarget_end(checker, &self.cost, path, spacing, nearest, budget, proven)
        };
        let path = retarget(path, proven);
        let path = smooth::shortcut(
            checker,
            &self.cost,
            path,
            self.shortcut_attempts(),
            spacing,
            rng,
            budget,
            proven,
        );
        let path = retarget(path, proven);
        smooth::greedy(checker, &path, spacing, budget, proven)
    }

    /// The spacing of the sampled motion checks, workspace units.
    pub(super) fn sample_spacing(&self) -> f64 {
        (self.options.rrt.resolution * self.scene.robot().max_reach()).max(f64::MIN_POSITIVE)
    }

    /// Whether the sampling stage runs the projection planner
    /// ([`crate::kpiece`]) rather than RRT-Connect: always for
    /// [`Method::Kpiece`]; for [`Method::Full`] on self-collision arms of
    /// at least [`PROJECTION_MIN_JOINTS`] joints and other arms of at
    /// least [`PROJECTION_MIN_JOINTS_WALLS`], where it wins (measured,
    /// docs/planner.md); never for [`Method::Rrt`].
    pub(super) fn uses_projection(&self) -> bool {
        match self.options.method {
            Method::Kpiece => true,
            Method::Full => {
                let least = if self.scene.checker().self_collision() {
                    PROJECTION_MIN_JOINTS
                } else {
                    PROJECTION_MIN_JOINTS_WALLS
                };
                self.scene.robot().dof() >= least
            }
            _ => false,
        }
    }

    /// The projection planner ([`kpiece::plan`]) from the start branch to
    /// the goal branches (none where free goal configurations are rare);
    /// a task-space goal is also met by configurations found from the
    /// tree's nodes that come near it (see [`Planner::goal_near`]).
    pub(super) fn projection_search(
        &self,
        checker: &CollisionChecker,
        goal: &goal::GoalSpec,
        start_branch: &[Vec<f64>],
        branches: &[Vec<Vec<f64>>],
        rng: &mut rand::rngs::Xoshiro256PlusPlus,
        budget: &Budget,
    ) -> Option<Vec<Vec<f64>>> {
        let target = match goal {
            goal::GoalSpec::Target { target, .. } => Some(*target),
            _ => None,
        };
        let mut find =
            |q: &[f64]| -> Option<Vec<f64>> { self.goal_near(checker, goal, target.as_ref()?, q) };
        let mut hook = target.as_ref().map(|t| kpiece::TargetGoal {
            point: t.position(),
            find: &mut find,
        });
        kpiece::plan(
            checker,
            &self.space,
            start_branch,
            branches,
            hook.as_mut(),
            &self.options.kpiece,
            rng,
            budget,
        )
    }

    /// A free configuration meeting the task-space `target` near `q`
    /// (free for `checker` and for the scene's exact checker): damped
    /// least squares from `q` (the least joint motion, so the straight
    /// motion from `q` is short and likely free), else the IK seeded by
    /// `q`.
    pub(super) fn goal_near(
        &self,
        checker: &CollisionChecker,
        goal: &goal::GoalSpec,
        target: &planar_ik_projection::Target,
        q: &[f64],
    ) -> Option<Vec<f64>> {
        let exact = self.scene.checker();
        let ok = |g: &[f64]| {
            goal.met_by(&self.solver, g)
                && self.scene.robot().within_limits(g, 0.0)
                && exact.is_free(g)
                && checker.is_free(g)
        };
        let local = local_dls();
        if let Some(g) =
            planar_ik_projection::dls_solve(self.scene.robot(), target, Some(q), &local)
            && ok(&g)
        {
            return Some(self.space.toward(q, &g));
        }
        let planar_ik_projection::Outcome::Solved(s) = self.quick().solve_seeded(target, q) else {
            return None;
        };
        ok(&s.q).then(|| self.space.toward(q, &s.q))
    }

    /// RRT from the start towards a task-space goal whose free
    /// configurations are rare (see [`rrt::plan_to_target`]); shortcut.
    pub(super) fn towards_rare_goal(
        &self,
        checker: &CollisionChecker,
        goal: &goal::GoalSpec,
        start_branch: &[Vec<f64>],
        rng: &mut rand::rngs::Xoshiro256PlusPlus,
        budget: &Budget,
        proven: &mut smooth::Proven,
    ) -> Option<Vec<Vec<f64>>> {
        let target = goal.target(self.scene.robot());
        let solver = self.quick();
        let mut find = |q: &[f64]| -> Option<Vec<f64>> {
            let planar_ik_projection::Outcome::Solved(s) = solver.solve_seeded(&target, q) else {
                return None;
            };
            if checker.is_free(&s.q) {
                return Some(s.q);
            }
            self.compensator
                .repair_within(checker, &target, &s.q, budget, &Work::unlimited())
                .filter(|r| checker.is_free(r))
        };
        // Damped least squares from the node: the smallest joint motion
        // that moves the end point there, spread over the whole arm.
        let local = local_dls();
        let robot = self.scene.robot();
        let mut toward = |q: &[f64], point: planar_geometry::DVec2| -> Option<Vec<f64>> {
            planar_ik_projection::dls_solve(
                robot,
                &planar_ik_projection::Target::Position(point),
                Some(q),
                &local,
            )
        };
        let path = rrt::plan_to_target(
            checker,
            &self.space,
            start_branch,
            target.position(),
            &mut find,
            &mut toward,
            &self.options.rrt,
            rng,
            budget,
        )?;
        Some(self.shorten(checker, goal, path, rng, budget, proven))
    }
}

/// Damped least squares from a nearby configuration (a tree node, a path
/// vertex): no restarts, at most 30 iterations, so the answer is the
/// smallest joint motion that meets the target from there, or none.
fn local_dls() -> planar_ik_projection::DlsOptions {
    planar_ik_projection::DlsOptions {
        restarts: 0,
        iterations: 30,
        ..planar_ik_projection::DlsOptions::default()
    }
}
