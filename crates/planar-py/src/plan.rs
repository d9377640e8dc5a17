//! `planar.plan` and `planar.Plan`: an obstacle-avoiding, timed motion of a
//! scene (planar-planner), its waypoints and continuous trajectory as NumPy
//! arrays, and its pictures (still and animated).

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use planar_collision::Scene;
use planar_planner::{Method, Plan, PlanError, PlanErrorKind, Planner, PlannerOptions};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::scene::PyScene;
use crate::{NoPathError, invalid, one_line};

/// The most samples of one ``Plan.sample`` call.
const MAX_SAMPLES: usize = 10_000_000;

/// A planned motion: the timed waypoints (the samples ``planar plan``
/// writes), the continuous trajectory they sample, and the geometric path.
///
/// ``t`` (N,) seconds, ``q`` (N, n) joint vectors and ``qd`` (N, n) joint
/// velocities (internal units, per second); ``duration`` in seconds;
/// ``path`` (m, n) the path's vertices; ``sample(dt)`` the trajectory at
/// any step with accelerations. Shows as SVG in a notebook (the motion
/// over the scene); ``animate()`` gives the arm moving.
#[pyclass(name = "Plan", module = "planar", frozen)]
pub(crate) struct PyPlan {
    plan: Plan,
    scene: Arc<Scene>,
    title: String,
}

impl PyPlan {
    fn waypoint_rows<'py>(
        &self,
        py: Python<'py>,
        field: impl Fn(&planar_planner::Waypoint) -> &[f64],
    ) -> Bound<'py, PyArray2<f64>> {
        let n = self.scene.robot().dof();
        let w = &self.plan.waypoints;
        let mut a = Array2::zeros((w.len(), n));
        for (i, p) in w.iter().enumerate() {
            for (j, &v) in field(p).iter().enumerate().take(n) {
                a[[i, j]] = v;
            }
        }
        a.into_pyarray(py)
    }

    fn timed(&self) -> Vec<(f64, Vec<f64>)> {
        self.plan
            .waypoints
            .iter()
            .map(|w| (w.t, w.q.clone()))
            .collect()
    }
}

#[pymethods]
impl PyPlan {
    /// The motion's duration, seconds (the last waypoint's ``t``).
    #[getter]
    fn duration(&self) -> f64 {
        self.plan.waypoints.last().map_or(0.0, |w| w.t)
    }

    /// Waypoint times, (N,), seconds from the start, non-decreasing.
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let t: Vec<f64> = self.plan.waypoints.iter().map(|w| w.t).collect();
        t.into_pyarray(py)
    }

    /// Waypoint joint vectors, (N, n), internal units.
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.waypoint_rows(py, |w| &w.q)
    }

    /// Waypoint joint velocities, (N, n), internal units per second.
    #[getter]
    fn qd<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.waypoint_rows(py, |w| &w.qd)
    }

    /// The geometric path's vertices, (m, n), internal units: every
    /// straight motion between consecutive ones is certified free.
    #[getter]
    fn path<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let n = self.scene.robot().dof();
        let p = &self.plan.path;
        let mut a = Array2::zeros((p.len(), n));
        for (i, q) in p.iter().enumerate() {
            for (j, &v) in q.iter().enumerate().take(n) {
                a[[i, j]] = v;
            }
        }
        a.into_pyarray(py)
    }

    /// Which part of the planner found the path (``"paper"``, ``"rrt"``,
    /// ...).
    #[getter]
    fn stage(&self) -> &'static str {
        self.plan.stage.name()
    }

    /// Wall-clock planning time, seconds (not deterministic).
    #[getter]
    fn elapsed(&self) -> f64 {
        self.plan.elapsed.as_secs_f64()
    }

    /// The continuous trajectory sampled every ``dt`` seconds from 0, and at
    /// the duration: a tuple ``(t, q, qd, qdd)`` of (M,) and three (M, n)
    /// arrays (internal units, per second, per second squared).
    ///
    /// Raises ``InvalidInputError`` unless ``dt`` is a finite number > 0
    /// giving at most 10,000,000 samples.
    fn sample<'py>(&self, py: Python<'py>, dt: f64) -> PyResult<Bound<'py, PyTuple>> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(invalid(format!("dt: {dt} must be a finite number > 0")));
        }
        let duration = self.plan.trajectory.duration();
        let steps = (duration / dt).floor();
        if steps.is_nan() || steps >= MAX_SAMPLES as f64 {
            return Err(invalid(format!(
                "dt: {dt} s gives more than {MAX_SAMPLES} samples of the {duration} s motion"
            )));
        }
        let mut times: Vec<f64> = (0..=steps as usize).map(|k| k as f64 * dt).collect();
        if times.last().is_some_and(|&t| t < duration) {
            times.push(duration);
        }
        let n = self.scene.robot().dof();
        let trajectory = &self.plan.trajectory;
        let (q, qd, qdd) = py.detach(|| {
            let mut q = Array2::zeros((times.len(), n));
            let mut qd = Array2::zeros((times.len(), n));
            let mut qdd = Array2::zeros((times.len(), n));
            for (i, &t) in times.iter().enumerate() {
                let s = trajectory.at(t);
                for j in 0..n {
                    q[[i, j]] = s.q[j];
                    qd[[i, j]] = s.qd[j];
                    qdd[[i, j]] = s.qdd[j];
                }
            }
            (q, qd, qdd)
        });
        (
            Array1::from(times).into_pyarray(py),
            q.into_pyarray(py),
            qd.into_pyarray(py),
            qdd.into_pyarray(py),
        )
            .into_pyobject(py)
    }

    /// The picture of ``planar render SCENE --plan PLAN.json``: the scene,
    /// the end point's trace and the arm at up to 12 waypoints; SVG text.
    fn svg(&self) -> String {
        let qs: Vec<Vec<f64>> = self.plan.waypoints.iter().map(|w| w.q.clone()).collect();
        planar_cli::pictures::scene_plan_svg(&self.scene, &qs, &self.title)
    }

    /// The picture a notebook shows: ``svg()``.
    fn _repr_svg_(&self) -> String {
        self.svg()
    }

    /// The animated picture of ``planar render SCENE --plan PLAN.json
    /// --animate``: the arm moving along the timed motion (SMIL, looping
    /// over the duration; plays in any browser). Returns the SVG text and
    /// writes it to ``path`` if given.
    #[pyo3(signature = (path=None))]
    fn animate(&self, path: Option<PathBuf>) -> PyResult<String> {
        let svg =
            planar_cli::pictures::animated_scene_plan_svg(&self.scene, &self.timed(), &self.title);
        if let Some(path) = path {
            std::fs::write(&path, &svg)
                .map_err(|e| invalid(format!("{}: cannot write: {e}", path.display())))?;
        }
        Ok(svg)
    }

    /// The plan as ``planar plan`` writes it (JSON: ``status``, ``robot``,
    /// ``waypoints`` with ``t``, and ``q`` and ``qd`` in file units, degrees
    /// for revolute joints), for ``planar render --plan`` and other tools.
    fn to_json(&self) -> PyResult<String> {
        #[derive(serde::Serialize)]
        struct Out<'a> {
            status: &'static str,
            robot: &'a str,
            waypoints: Vec<W>,
        }
        #[derive(serde::Serialize)]
        struct W {
            t: f64,
            q: Vec<f64>,
            qd: Vec<f64>,
        }
        let robot = self.scene.robot();
        let tidy = |v: Vec<f64>| -> Vec<f64> {
            v.into_iter()
                .map(|x| if x == 0.0 { 0.0 } else { x })
                .collect()
        };
        let out = Out {
            status: "ok",
            robot: robot.name(),
            waypoints: self
                .plan
                .waypoints
                .iter()
                .map(|w| W {
                    t: w.t,
                    q: tidy(robot.q_to_file_units(&w.q)),
                    qd: tidy(robot.q_to_file_units(&w.qd)),
                })
                .collect(),
        };
        serde_json::to_string(&out).map_err(invalid)
    }

    fn __len__(&self) -> usize {
        self.plan.waypoints.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Plan(duration={}, waypoints={}, stage={:?})",
            self.duration(),
            self.plan.waypoints.len(),
            self.plan.stage.name()
        )
    }
}

/// The reason of a ``NoPathError``: the planner's sentence, with what to
/// try where the search, not the scene, gave out.
fn no_path_message(reason: &PlanError) -> String {
    match reason {
        PlanError::Timeout { .. } => format!("{reason}; try a larger timeout or another seed"),
        PlanError::SearchExhausted { .. } => format!("{reason}; try another seed"),
        _ => reason.to_string(),
    }
}

/// Plans an obstacle-avoiding, timed motion from the scene's start to its
/// goal (Section 4), as ``planar plan`` does: the same seed gives the same
/// plan.
///
/// ``seed``: the planner's random choices; ``timeout``: the budget,
/// seconds; ``method``: ``"full"`` (the paper's method, then RRT-Connect),
/// ``"paper"``, ``"rrt"`` or ``"astar"``. Runs with the GIL released.
///
/// Returns a ``Plan``. Raises ``NoPathError`` when the scene has no plan
/// (the goal out of reach or in collision, or none found in the budget;
/// the message says which), ``InvalidInputError`` for a bad argument,
/// ``RuntimeError`` for an internal error (a bug: please report it).
#[pyfunction]
#[pyo3(signature = (scene, seed=1, timeout=5.0, method="full"))]
pub(crate) fn plan(
    py: Python<'_>,
    scene: &PyScene,
    seed: u64,
    timeout: f64,
    method: &str,
) -> PyResult<PyPlan> {
    if !(timeout.is_finite() && timeout > 0.0 && timeout <= 1e9) {
        return Err(invalid(format!(
            "timeout: {timeout} must be a number of seconds > 0 (at most 1e9)"
        )));
    }
    let method = Method::ALL
        .into_iter()
        .find(|m| m.name() == method)
        .ok_or_else(|| {
            invalid(format!(
                "method: unknown method `{method}` (expected full, paper, rrt or astar)"
            ))
        })?;
    let options = PlannerOptions {
        seed,
        timeout: Duration::from_secs_f64(timeout),
        method,
        ..PlannerOptions::default()
    };
    options.validate().map_err(invalid)?;
    let shared = scene.scene.clone();
    let result = py.detach(|| Planner::new(shared.clone(), options).plan());
    match result {
        Ok(plan) => Ok(PyPlan {
            plan,
            scene: shared,
            title: scene.title.clone(),
        }),
        Err(e) if e.kind() == PlanErrorKind::InvalidInput => Err(invalid(e)),
        Err(e) if e.kind() == PlanErrorKind::Internal => Err(
            pyo3::exceptions::PyRuntimeError::new_err(one_line(&e.to_string())),
        ),
        Err(reason) => Err(NoPathError::new_err(one_line(&no_path_message(&reason)))),
    }
}
