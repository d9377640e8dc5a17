//! `planar.Scene`: a scene file loaded (robot, obstacles, safety distance,
//! start, goal), its picture and its pickle.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1};
use planar_collision::{Goal, Scene};
use planar_kinematics::Target;
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};

use crate::invalid;
use crate::robot::PyRobot;

/// A task for the planner: a robot, polygonal obstacles with a safety
/// distance k, a start joint vector and a goal, as a scene file describes
/// it (docs/formats.md). Internal units (radians, lengths).
///
/// Load with ``Scene.load(path)`` or ``Scene.from_toml(text, base_dir)``;
/// plan with ``planar.plan(scene)``. Scenes pickle with their robot
/// embedded (JSON of the model, exact to the bit; no file is read when
/// unpickled) and show as SVG in a notebook.
#[pyclass(name = "Scene", module = "planar", frozen)]
pub(crate) struct PyScene {
    pub(crate) scene: Arc<Scene>,
    /// The picture's title: the file's name, or the robot's.
    pub(crate) title: String,
}

#[pymethods]
impl PyScene {
    /// Loads and validates a scene file (TOML) and the robot file it names.
    ///
    /// Raises ``InvalidInputError`` with the command line's message for a
    /// file that cannot be read or is not a valid scene (a start in
    /// collision, an obstacle that is not a simple polygon, ...).
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<PyScene> {
        let scene = Scene::load(&path).map_err(invalid)?;
        let title = path.file_name().map_or_else(
            || path.display().to_string(),
            |f| f.to_string_lossy().into_owned(),
        );
        Ok(PyScene {
            scene: Arc::new(scene),
            title,
        })
    }

    /// A scene from the text of a scene file; its ``robot`` path is
    /// resolved against ``base_dir`` (default: the current directory).
    #[staticmethod]
    #[pyo3(signature = (text, base_dir=None))]
    fn from_toml(text: &str, base_dir: Option<PathBuf>) -> PyResult<PyScene> {
        let dir = base_dir.unwrap_or_default();
        let scene = Scene::from_toml_str(text, Path::new(&dir)).map_err(invalid)?;
        let title = scene.robot().name().to_string();
        Ok(PyScene {
            scene: Arc::new(scene),
            title,
        })
    }

    /// The scene's robot.
    #[getter]
    fn robot(&self) -> PyRobot {
        let title = self.scene.robot().name().to_string();
        PyRobot::new(self.scene.robot().clone(), title)
    }

    /// The start joint vector, (n,), internal units.
    #[getter]
    fn start<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.scene.start().to_vec().into_pyarray(py)
    }

    /// The goal as ``(kind, values)``: ``("pose", [x, y, phi])``,
    /// ``("position", [x, y])`` or ``("q", q)``; radians.
    #[getter]
    fn goal<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let (kind, values) = match self.scene.goal() {
            Goal::Target(Target::Pose { position, phi }) => {
                ("pose", vec![position.x, position.y, *phi])
            }
            Goal::Target(Target::Position(p)) => ("position", vec![p.x, p.y]),
            Goal::Q(q) => ("q", q.clone()),
        };
        (kind, values.into_pyarray(py)).into_pyobject(py)
    }

    /// The safety distance k, length units.
    #[getter]
    fn safety_distance(&self) -> f64 {
        self.scene.safety_distance()
    }

    /// The obstacles: a list of (m, 2) arrays of polygon vertices.
    #[getter]
    fn obstacles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        for p in self.scene.obstacles() {
            let vs = p.vertices();
            let mut a = Array2::zeros((vs.len(), 2));
            for (i, v) in vs.iter().enumerate() {
                a[[i, 0]] = v.x;
                a[[i, 1]] = v.y;
            }
            list.append(a.into_pyarray(py))?;
        }
        Ok(list)
    }

    /// The picture of ``planar render SCENE``: the obstacles, their safety
    /// zones, the goal and the arm at the start; SVG text.
    fn svg(&self) -> String {
        planar_cli::pictures::scene_svg(&self.scene, &self.title)
    }

    /// The picture a notebook shows: ``svg()``.
    fn _repr_svg_(&self) -> String {
        self.svg()
    }

    fn __repr__(&self) -> String {
        format!(
            "Scene(robot={:?}, obstacles={}, safety_distance={})",
            self.scene.robot().name(),
            self.scene.obstacles().len(),
            self.scene.safety_distance()
        )
    }

    /// The scene as JSON (internal units, the robot embedded), what pickles
    /// carry.
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&*self.scene).map_err(invalid)
    }

    /// A scene from ``to_json``'s text, validated again.
    #[staticmethod]
    #[pyo3(signature = (text, title=None))]
    fn from_json(text: &str, title: Option<String>) -> PyResult<PyScene> {
        let scene: Scene = serde_json::from_str(text).map_err(invalid)?;
        let title = title.unwrap_or_else(|| scene.robot().name().to_string());
        Ok(PyScene {
            scene: Arc::new(scene),
            title,
        })
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let this = slf.get();
        let rebuild = py.get_type::<PyScene>().getattr("from_json")?;
        (rebuild, (this.to_json()?, this.title.clone())).into_pyobject(py)
    }
}
