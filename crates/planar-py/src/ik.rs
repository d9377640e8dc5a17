//! `planar.IkSolver`: the vector-projection IK (planar-ik-projection) over
//! NumPy batches of targets, with the GIL released, on all cores.

use std::sync::Arc;

use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyUntypedArrayMethods};
use planar_geometry::DVec2;
use planar_ik_projection::{Outcome, Solver, Target};
use pyo3::basic::CompareOp;
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::robot::PyRobot;
use crate::{FAILED, OK, UNREACHABLE, float_array, invalid};

/// Rows solved by one task of the thread pool.
const CHUNK: usize = 2048;

/// Rows below which the batch is solved on the calling thread.
const SERIAL_ROWS: usize = 256;

/// The inverse kinematics of one robot (the paper's vector-projection
/// method, Section 2), built once and used for any number of batches.
///
/// ``IkSolver(robot)``; then ``solver.solve(targets)`` for an (N, 3) array
/// of poses [x, y, phi] (length units, radians) or an (N, 2) array of
/// positions [x, y]. The batch runs with the GIL released on all cores;
/// answers come in input order and do not depend on the thread count.
#[pyclass(name = "IkSolver", module = "planar", frozen)]
pub(crate) struct PyIkSolver {
    solver: Arc<Solver>,
    robot: Py<PyRobot>,
}

/// The answers of ``IkSolver.solve``: ``status`` (N,) uint8 codes
/// (``planar.OK``, ``planar.UNREACHABLE``, ``planar.FAILED``) and ``q``
/// (N, n) float64 joint vectors, internal units, NaN where the status is
/// not OK. A single target (shape (3,) or (2,)) gives a 0-d ``status`` and
/// a (n,) ``q``.
#[pyclass(name = "IkResult", module = "planar", frozen, get_all)]
pub(crate) struct IkResult {
    /// Status codes, uint8: OK (0), UNREACHABLE (1), FAILED (2).
    status: Py<PyAny>,
    /// Joint vectors, internal units; NaN rows where not OK.
    q: Py<PyAny>,
}

#[pymethods]
impl IkResult {
    /// Boolean mask of the solved targets (``status == OK``).
    #[getter]
    fn ok<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.status.bind(py).rich_compare(OK, CompareOp::Eq)
    }

    fn __len__(&self, py: Python<'_>) -> PyResult<usize> {
        self.status.bind(py).len().or(Ok(1))
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let status = self.status.bind(py);
        let np = py.import("numpy")?;
        let count = |code: u8| -> PyResult<usize> {
            np.call_method1(
                "count_nonzero",
                (status.rich_compare(code, CompareOp::Eq)?,),
            )?
            .extract()
        };
        Ok(format!(
            "IkResult(ok={}, unreachable={}, failed={})",
            count(OK)?,
            count(UNREACHABLE)?,
            count(FAILED)?
        ))
    }
}

/// Solves one row into `q_out`, returning its status code.
fn solve_row(
    solver: &Solver,
    target: &[f64],
    position_only: bool,
    seed: Option<&[f64]>,
    buffer: &mut Vec<f64>,
    q_out: &mut [f64],
) -> u8 {
    if target.iter().any(|v| !v.is_finite()) {
        q_out.fill(f64::NAN);
        return FAILED;
    }
    let position = DVec2::new(target[0], target[1]);
    let goal = if position_only || target.len() == 2 {
        Target::Position(position)
    } else {
        Target::Pose {
            position,
            phi: target[2],
        }
    };
    let outcome = solver.solve_reusing(&goal, seed, std::mem::take(buffer));
    match outcome {
        Outcome::Solved(s) => {
            q_out.copy_from_slice(&s.q);
            *buffer = s.q;
            OK
        }
        Outcome::Unreachable(_) => {
            q_out.fill(f64::NAN);
            UNREACHABLE
        }
        Outcome::Failed => {
            q_out.fill(f64::NAN);
            FAILED
        }
    }
}

/// Where the seeds come from: none, one for all rows, or one per row.
#[derive(Clone, Copy)]
enum Seeds<'a> {
    None,
    One(&'a [f64]),
    PerRow(&'a [f64]),
}

impl Seeds<'_> {
    fn get(&self, row: usize, n: usize) -> Option<&[f64]> {
        match self {
            Seeds::None => None,
            Seeds::One(s) => Some(s),
            Seeds::PerRow(s) => Some(&s[row * n..(row + 1) * n]),
        }
    }
}

#[pymethods]
impl PyIkSolver {
    /// The solver of ``robot`` (a ``planar.Robot``), with the default
    /// options (those of ``planar ik``).
    #[new]
    fn new(py: Python<'_>, robot: Py<PyRobot>) -> PyIkSolver {
        let r = robot.get().robot.clone();
        let solver = py.detach(|| Solver::new(&r));
        PyIkSolver {
            solver: Arc::new(solver),
            robot,
        }
    }

    /// The robot solved for.
    #[getter]
    fn robot(&self, py: Python<'_>) -> Py<PyRobot> {
        self.robot.clone_ref(py)
    }

    /// Solves a batch of targets.
    ///
    /// ``targets``: float64 array (ints are converted; any strides) of shape
    /// (N, 3), poses [x, y, phi] (length units, phi in radians), or (N, 2),
    /// positions [x, y]; a single (3,) or (2,) target is a batch of one.
    /// ``position_only=True`` ignores phi of (N, 3) targets. ``seed``: a
    /// joint vector (n,) for every target, or (N, n) one per target
    /// (internal units, finite; values outside the limits are clamped):
    /// the solver then prefers the solution nearest it.
    ///
    /// Returns an ``IkResult``: ``status`` (N,) of ``planar.OK``,
    /// ``planar.UNREACHABLE`` (proven out of reach) or ``planar.FAILED``
    /// (not solved; also any target with a NaN or infinite value), and
    /// ``q`` (N, n), NaN where not OK. Answers are those of ``planar ik``
    /// and of the Rust ``Solver::solve``, in input order.
    ///
    /// Raises ``InvalidInputError`` for a wrong shape or seed, ``TypeError``
    /// for an array that is not numbers.
    #[pyo3(signature = (targets, position_only=false, seed=None))]
    fn solve<'py>(
        &self,
        py: Python<'py>,
        targets: &Bound<'py, PyAny>,
        position_only: bool,
        seed: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<IkResult> {
        let targets = float_array(targets, "targets")?;
        let n = self.solver.robot().dof();
        let (rows, width, single) = match targets.shape() {
            &[w] if w == 2 || w == 3 => (1, w, true),
            &[rows, w] if w == 2 || w == 3 => (rows, w, false),
            other => {
                return Err(invalid(format!(
                    "targets: must have shape (N, 3) (poses x, y, phi) or (N, 2) (positions x, y), not {other:?}"
                )));
            }
        };
        let seed = seed.map(|s| float_array(s, "seed")).transpose()?;
        let seeds = match &seed {
            None => Seeds::None,
            Some(s) => {
                let values = s.as_slice()?;
                match s.shape() {
                    &[len] if len == n => Seeds::One(values),
                    &[r, len] if r == rows && len == n => Seeds::PerRow(values),
                    other => {
                        return Err(invalid(format!(
                            "seed: must have shape ({n},) or ({rows}, {n}) (one joint vector, or one per target), not {other:?}"
                        )));
                    }
                }
            }
        };
        if let Some(s) = &seed
            && let Some(v) = s.as_slice()?.iter().find(|v| !v.is_finite())
        {
            return Err(invalid(format!("seed: {v} is not a finite number")));
        }
        let data = targets.as_slice()?;
        let solver = &*self.solver;
        let run = || {
            let mut status = vec![0u8; rows];
            let mut q = vec![0.0f64; rows * n];
            let solve_chunk = |(k, (status, q)): (usize, (&mut [u8], &mut [f64]))| {
                let mut buffer = Vec::with_capacity(n);
                let first = k * CHUNK;
                for (i, s) in status.iter_mut().enumerate() {
                    let row = first + i;
                    let target = &data[row * width..(row + 1) * width];
                    let q_out = &mut q[i * n..(i + 1) * n];
                    *s = solve_row(
                        solver,
                        target,
                        position_only,
                        seeds.get(row, n),
                        &mut buffer,
                        q_out,
                    );
                }
            };
            if n == 0 {
                // A robot without joints: every target is out of reach or
                // at the base; solved one by one, nothing to split.
                for (row, s) in status.iter_mut().enumerate() {
                    let target = &data[row * width..(row + 1) * width];
                    *s = solve_row(
                        solver,
                        target,
                        position_only,
                        None,
                        &mut Vec::new(),
                        &mut [],
                    );
                }
            } else if rows < SERIAL_ROWS {
                solve_chunk((0, (&mut status[..], &mut q[..])));
            } else {
                status
                    .par_chunks_mut(CHUNK)
                    .zip(q.par_chunks_mut(CHUNK * n))
                    .enumerate()
                    .for_each(solve_chunk);
            }
            (status, q)
        };
        let (status, q) = if rows < SERIAL_ROWS {
            run()
        } else {
            py.detach(run)
        };
        let (status, q): (Bound<'py, PyAny>, Bound<'py, PyAny>) = if single {
            let s = Array1::from(status).into_pyarray(py);
            (
                s.call_method1("reshape", ((),))?,
                PyArray1::from_vec(py, q).into_any(),
            )
        } else {
            (
                PyArray1::from_vec(py, status).into_any(),
                Array2::from_shape_vec((rows, n), q)
                    .map_err(|e| invalid(format!("q: {e}")))?
                    .into_pyarray(py)
                    .into_any(),
            )
        };
        Ok(IkResult {
            status: status.unbind(),
            q: q.unbind(),
        })
    }

    fn __repr__(&self) -> String {
        format!("IkSolver(Robot({:?}))", self.solver.robot().name())
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
        let py = slf.py();
        let cls = py.get_type::<PyIkSolver>();
        (cls, (slf.get().robot.clone_ref(py),)).into_pyobject(py)
    }
}
