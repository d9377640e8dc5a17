//! `planar.Robot`: a robot loaded from its TOML file or text, forward
//! kinematics over NumPy batches, its picture and its pickle.

use std::path::PathBuf;
use std::sync::Arc;

use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyUntypedArrayMethods};
use planar_geometry::wrap_angle;
use planar_kinematics::Robot;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::{float_array, invalid};

/// Rows of a batch below which the GIL is kept (releasing it costs more).
const DETACH_ROWS: usize = 4096;

/// A planar serial manipulator: a base pose and a chain of revolute and
/// prismatic joints, as its robot file describes it (docs/formats.md).
///
/// Joint values are in internal units: radians for revolute joints, the
/// file's length unit for prismatic ones (files give degrees; the loader
/// converts). Load with ``Robot.load(path)`` or ``Robot.from_toml(text)``.
/// Robots pickle (as JSON of their model, exact to the bit) and show as
/// SVG in a notebook.
#[pyclass(name = "Robot", module = "planar", frozen)]
pub(crate) struct PyRobot {
    pub(crate) robot: Arc<Robot>,
    /// The picture's title: the file's name, or the robot's.
    pub(crate) title: String,
}

impl PyRobot {
    pub(crate) fn new(robot: Robot, title: String) -> PyRobot {
        PyRobot {
            robot: Arc::new(robot),
            title,
        }
    }

    /// `q` checked to be one value per joint, as the CLI words it.
    pub(crate) fn check_len(&self, name: &str, found: usize) -> PyResult<()> {
        let expected = self.robot.dof();
        if found != expected {
            return Err(invalid(format!(
                "{name}: has {found} values, robot `{}` has {expected} joints",
                self.robot.name()
            )));
        }
        Ok(())
    }
}

/// The end pose of `q` as [x, y, phi], phi wrapped into (-pi, pi].
fn pose(robot: &Robot, q: &[f64]) -> [f64; 3] {
    let t = robot.fk(q);
    [t.translation.x, t.translation.y, wrap_angle(t.angle)]
}

#[pymethods]
impl PyRobot {
    /// Loads and validates a robot file (TOML, docs/formats.md).
    ///
    /// Raises ``InvalidInputError`` with the command line's message (the
    /// file, the key and the value at fault) for a file that cannot be read
    /// or is not a valid robot.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<PyRobot> {
        let robot = Robot::load(&path).map_err(invalid)?;
        let title = path.file_name().map_or_else(
            || path.display().to_string(),
            |f| f.to_string_lossy().into_owned(),
        );
        Ok(PyRobot::new(robot, title))
    }

    /// A robot from the text of a robot file (TOML).
    ///
    /// Raises ``InvalidInputError`` naming the key and value at fault.
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<PyRobot> {
        let robot = Robot::from_toml_str(text).map_err(invalid)?;
        let title = robot.name().to_string();
        Ok(PyRobot::new(robot, title))
    }

    /// The robot of the paper (Table 1): five revolute joints.
    #[staticmethod]
    fn paper() -> PyRobot {
        PyRobot::new(planar_kinematics::paper_robot(), "paper-5dof".to_string())
    }

    /// The robot's name (the file's ``name``).
    #[getter]
    fn name(&self) -> &str {
        self.robot.name()
    }

    /// The number of joints, n.
    #[getter]
    fn n_joints(&self) -> usize {
        self.robot.dof()
    }

    /// The largest distance the end point can be from the base, length
    /// units.
    #[getter]
    fn max_reach(&self) -> f64 {
        self.robot.max_reach()
    }

    /// The joint limits, an (n, 2) array of [min, max], internal units
    /// (radians; lengths for prismatic joints). A continuous joint reports
    /// [-pi, pi].
    #[getter]
    fn limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let n = self.robot.dof();
        let mut a = Array2::zeros((n, 2));
        for (i, j) in self.robot.joints().iter().enumerate() {
            a[[i, 0]] = j.min();
            a[[i, 1]] = j.max();
        }
        a.into_pyarray(py)
    }

    /// Which joints are revolute, an (n,) array of bools (the others are
    /// prismatic).
    #[getter]
    fn revolute<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        let v: Vec<bool> = self
            .robot
            .joints()
            .iter()
            .map(|j| j.is_revolute())
            .collect();
        v.into_pyarray(py)
    }

    /// The midpoints of the joint limits, (n,): the configuration
    /// ``planar render ROBOT`` draws.
    fn mid_configuration<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.robot.mid_configuration().into_pyarray(py)
    }

    /// Forward kinematics: the end pose [x, y, phi] of ``q``.
    ///
    /// ``q`` is one joint vector of shape (n,), giving a (3,) array, or a
    /// batch of shape (N, n), giving (N, 3); float64 (ints are converted;
    /// any strides). x and y are length units, phi the end orientation in
    /// radians wrapped into (-pi, pi]. Values outside the joint limits are
    /// computed as given. Raises ``InvalidInputError`` for another shape.
    fn fk<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let q = float_array(q, "q")?;
        let n = self.robot.dof();
        let shape = q.shape().to_vec();
        let data = q.as_slice()?;
        match shape.as_slice() {
            [len] => {
                self.check_len("q", *len)?;
                Ok(Array1::from(pose(&self.robot, data).to_vec())
                    .into_pyarray(py)
                    .into_any())
            }
            [rows, len] => {
                self.check_len("q: each row", *len)?;
                let robot = &self.robot;
                let run = || {
                    let mut out = Vec::with_capacity(rows * 3);
                    if n == 0 {
                        let p = pose(robot, &[]);
                        (0..*rows).for_each(|_| out.extend_from_slice(&p));
                    } else {
                        crate::fk::fk_rows(robot, data, &mut out);
                        for phi in out.iter_mut().skip(2).step_by(3) {
                            *phi = wrap_angle(*phi);
                        }
                    }
                    out
                };
                let out = if *rows >= DETACH_ROWS {
                    py.detach(run)
                } else {
                    run()
                };
                let a = Array2::from_shape_vec((*rows, 3), out)
                    .map_err(|e| invalid(format!("q: {e}")))?;
                Ok(a.into_pyarray(py).into_any())
            }
            _ => Err(invalid(format!(
                "q: must have shape (n,) or (N, n) with n = {n}, not {shape:?}"
            ))),
        }
    }

    /// The joint centres of one joint vector ``q`` (n,): an (n + 1, 2)
    /// array of points, the base, the centres of joints 2..n and the end
    /// point (the arm's segments are consecutive rows).
    fn joint_centres<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = float_array(q, "q")?;
        if q.ndim() != 1 {
            return Err(invalid(format!(
                "q: must have shape (n,), not {:?}",
                q.shape()
            )));
        }
        self.check_len("q", q.len())?;
        let centres = self.robot.joint_centres(q.as_slice()?);
        let mut a = Array2::zeros((centres.len(), 2));
        for (i, c) in centres.iter().enumerate() {
            a[[i, 0]] = c.x;
            a[[i, 1]] = c.y;
        }
        Ok(a.into_pyarray(py))
    }

    /// The picture of ``planar render ROBOT [--q Q]``: the arm at ``q``
    /// (n,), or at the limit midpoints, with its reach circle and legend;
    /// SVG text.
    #[pyo3(signature = (q=None))]
    fn svg(&self, q: Option<&Bound<'_, PyAny>>) -> PyResult<String> {
        match q {
            None => Ok(planar_cli::pictures::robot_svg(
                &self.robot,
                None,
                &self.title,
            )),
            Some(q) => {
                let q = float_array(q, "q")?;
                if q.ndim() != 1 {
                    return Err(invalid(format!(
                        "q: must have shape (n,), not {:?}",
                        q.shape()
                    )));
                }
                self.check_len("q", q.len())?;
                let values = q.as_slice()?;
                if let Some(v) = values.iter().find(|v| !v.is_finite()) {
                    return Err(invalid(format!("q: {v} is not a finite number")));
                }
                Ok(planar_cli::pictures::robot_svg(
                    &self.robot,
                    Some(values),
                    &self.title,
                ))
            }
        }
    }

    /// The picture a notebook shows: ``svg()``.
    fn _repr_svg_(&self) -> PyResult<String> {
        self.svg(None)
    }

    fn __repr__(&self) -> String {
        format!(
            "Robot({:?}, n_joints={})",
            self.robot.name(),
            self.robot.dof()
        )
    }

    /// The robot's model as JSON (internal units), what pickles carry.
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&*self.robot).map_err(invalid)
    }

    /// A robot from ``to_json``'s text, validated again.
    #[staticmethod]
    #[pyo3(signature = (text, title=None))]
    fn from_json(text: &str, title: Option<String>) -> PyResult<PyRobot> {
        let robot: Robot = serde_json::from_str(text).map_err(invalid)?;
        let title = title.unwrap_or_else(|| robot.name().to_string());
        Ok(PyRobot::new(robot, title))
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.get();
        let rebuild = py.get_type::<PyRobot>().getattr("from_json")?;
        let args = (this.to_json()?, this.title.clone());
        (rebuild, args).into_pyobject(py)
    }
}
