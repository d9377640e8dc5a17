//! `planar.workspace`: the polar workspace (planar-workspace, Section 3)
//! on equally spaced rays, computed on all cores with the GIL released.

use numpy::IntoPyArray;
use numpy::ndarray::{Array1, Array2, Array3};
use planar_workspace::{Interval, Workspace, WorkspaceOptions};
use pyo3::prelude::*;
use pyo3::types::PyList;
use rayon::prelude::*;

use crate::invalid;
use crate::robot::PyRobot;

/// The most rays of one call: every interval and witness is held in memory.
const MAX_RAYS: usize = 1_000_000;

/// The polar workspace on ``rays`` equally spaced rays from the base.
///
/// ``alpha`` (rays,): the ray angles, radians, 2 pi k / rays;
/// ``intervals``: one (k, 2) float64 array per ray of the reachable radius
/// intervals [r_min, r_max] along it (length units, from the base; k may
/// be 0); ``witnesses``: per ray a (k, 2, n) array of joint vectors
/// reaching each interval's ends; ``area``: the workspace's area from
/// these rays (sum over rays of (2 pi / rays) (r_max^2 - r_min^2) / 2, as
/// ``planar workspace --rays`` reports it); ``orientation``: the fixed end
/// orientation (radians) or None.
#[pyclass(name = "WorkspaceResult", module = "planar", frozen, get_all)]
pub(crate) struct WorkspaceResult {
    /// Ray angles, radians.
    alpha: Py<PyAny>,
    /// Per ray, a (k, 2) array of [r_min, r_max].
    intervals: Py<PyAny>,
    /// Per ray, a (k, 2, n) array of the endpoints' witnesses.
    witnesses: Py<PyAny>,
    /// Area, length units squared.
    area: f64,
    /// The fixed end orientation, radians, or None.
    orientation: Option<f64>,
}

#[pymethods]
impl WorkspaceResult {
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "WorkspaceResult(rays={}, area={})",
            self.alpha.bind(py).len()?,
            self.area
        ))
    }
}

/// The polar workspace of ``robot`` (Section 3): the reachable radius
/// intervals on ``rays`` equally spaced rays from the base, with witnesses,
/// and the area.
///
/// ``orientation`` (radians) fixes the end orientation: the
/// constant-orientation workspace. Runs on all cores with the GIL
/// released. Raises ``InvalidInputError`` for ``rays`` outside
/// 1..=1,000,000 or a non-finite orientation.
#[pyfunction]
#[pyo3(signature = (robot, rays=360, orientation=None))]
pub(crate) fn workspace(
    py: Python<'_>,
    robot: &PyRobot,
    rays: usize,
    orientation: Option<f64>,
) -> PyResult<WorkspaceResult> {
    if rays == 0 {
        return Err(invalid("rays: must be at least 1"));
    }
    if rays > MAX_RAYS {
        return Err(invalid(format!(
            "rays: {rays} is more than {MAX_RAYS}, the limit of one call"
        )));
    }
    let ws = Workspace::try_new(&robot.robot, orientation, WorkspaceOptions::default())
        .map_err(invalid)?;
    let alpha: Vec<f64> = (0..rays)
        .map(|k| std::f64::consts::TAU * k as f64 / rays as f64)
        .collect();
    let found: Vec<Vec<Interval>> = py.detach(|| alpha.par_iter().map(|&a| ws.ray(a)).collect());
    let area = planar_workspace::area(&found);
    let n = robot.robot.dof();
    let intervals = PyList::empty(py);
    let witnesses = PyList::empty(py);
    for ray in &found {
        let mut r = Array2::zeros((ray.len(), 2));
        let mut w = Array3::zeros((ray.len(), 2, n));
        for (i, interval) in ray.iter().enumerate() {
            r[[i, 0]] = interval.r[0];
            r[[i, 1]] = interval.r[1];
            for (end, q) in interval.witness.iter().enumerate() {
                for (j, &v) in q.iter().enumerate().take(n) {
                    w[[i, end, j]] = v;
                }
            }
        }
        intervals.append(r.into_pyarray(py))?;
        witnesses.append(w.into_pyarray(py))?;
    }
    Ok(WorkspaceResult {
        alpha: Array1::from(alpha).into_pyarray(py).into_any().unbind(),
        intervals: intervals.into_any().unbind(),
        witnesses: witnesses.into_any().unbind(),
        area,
        orientation,
    })
}
