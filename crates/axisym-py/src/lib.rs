//! The native part of the `axisym` Python package (`axisym._axisym`):
//! PyO3 bindings of the axisym library for NumPy users.
//!
//! Only [`Manipulator`](PyManipulator) lives here; the small value types it
//! returns (`IkResult`, `FkResult`, `IkPose`, `FkPose`, `Arm`, `Link`,
//! `Home`, `RobotFileError`) are plain Python classes in
//! `python/axisym/_types.py` (picklable, so a Dask or Ray worker can send
//! them back). The docstrings below are what `help(axisym.Manipulator)`
//! shows, so they are written for Python users.
//!
//! Batches release the GIL and run on all cores (see [`batch`]).

pub mod batch;
mod calibration;
mod design;
mod dynamics;
pub mod fk_all;
mod motion;

use axisym::ik::Method;
use axisym::{presets, robot_file, Manipulator};
use batch::{Seeding, Status, STATUS_NAMES};
use numpy::{IntoPyArray, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyPermissionError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyList;
use pyo3::types::{PyDict, PyTuple};
use std::io::ErrorKind;
use std::path::{Path, PathBuf};

/// The Python module of the value types.
const TYPES: &str = "axisym._types";

/// A Python class from `axisym._types`, imported once.
fn py_type<'py>(
    py: Python<'py>,
    cell: &'static PyOnceLock<Py<PyAny>>,
    name: &str,
) -> PyResult<&'static Py<PyAny>> {
    cell.get_or_try_init(py, || Ok(py.import(TYPES)?.getattr(name)?.unbind()))
}

static IK_RESULT: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static FK_RESULT: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static IK_POSE: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static FK_POSE: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static LINK: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static ARM: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static HOME: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static ROBOT_FILE_ERROR: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static IK_ALL: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static FK_ALL: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static JACOBIAN: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static FROM_TOML: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static ASARRAY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// An input of poses or angles: one triple, or `n` triples row-major.
enum Triples {
    One([f64; 3]),
    Many(Vec<f64>),
}

/// Converts any array-like to float64: a 1-D input of three numbers is one
/// triple, an (N, 3) input is a batch.
fn triples(py: Python<'_>, value: &Bound<'_, PyAny>, what: &str) -> PyResult<Triples> {
    let (shape, values) = float64(py, value)?;
    match shape.as_slice() {
        [3] => Ok(Triples::One([values[0], values[1], values[2]])),
        [_, 3] => Ok(Triples::Many(values)),
        _ => Err(PyValueError::new_err(format!(
            "`{what}` must be one triple (3 numbers) or an (N, 3) array; got shape {shape:?}"
        ))),
    }
}

/// `numpy.asarray(value, dtype=numpy.float64)`: its shape and its values in
/// row-major order (one copy; any strides).
pub(crate) fn float64(
    py: Python<'_>,
    value: &Bound<'_, PyAny>,
) -> PyResult<(Vec<usize>, Vec<f64>)> {
    let f = ASARRAY.get_or_try_init(py, || {
        Ok::<_, PyErr>(py.import("numpy")?.getattr("asarray")?.unbind())
    })?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", "float64")?;
    let array = f
        .bind(py)
        .call((value,), Some(&kwargs))?
        .cast_into::<PyArrayDyn<f64>>()?;
    let shape = array.shape().to_vec();
    let data = array.readonly();
    let values = match data.as_slice() {
        Ok(slice) => slice.to_vec(),
        Err(_) => data.as_array().iter().copied().collect(),
    };
    Ok((shape, values))
}

fn parse_method(name: &str) -> PyResult<Method> {
    name.parse::<Method>()
        .map_err(|e| PyValueError::new_err(e.to_string()))
}

fn seeding(path: bool, independent: bool) -> PyResult<Seeding> {
    match (path, independent) {
        (false, false) => Ok(Seeding::Chunks),
        (true, false) => Ok(Seeding::Path),
        (false, true) => Ok(Seeding::Independent),
        (true, true) => Err(PyValueError::new_err(
            "`path=True` and `independent=True` exclude each other",
        )),
    }
}

/// Raises `axisym.RobotFileError(message, path, line, column, field)`.
fn robot_file_error(py: Python<'_>, e: &robot_file::RobotFileError, path: Option<&Path>) -> PyErr {
    // The command line's message (crates/axisym-cli/src/robot.rs): the file
    // part, then the library's "line L, column C: field: message".
    let message = match path {
        Some(p) => format!("robot file `{}`, {e}", p.display()),
        None => e.to_string(),
    };
    let raise = || -> PyResult<PyErr> {
        let cls = py_type(py, &ROBOT_FILE_ERROR, "RobotFileError")?.bind(py);
        let path = path.map(|p| p.display().to_string());
        let value = cls.call1((message.clone(), path, e.line, e.column, e.field.clone()))?;
        Ok(PyErr::from_value(value))
    };
    raise().unwrap_or_else(|err| err)
}

/// Reads a robot file, with the command line's message on failure.
fn read_robot_file(path: &Path) -> PyResult<String> {
    std::fs::read_to_string(path).map_err(|e| {
        let message = format!("cannot read robot file `{}`: {e}", path.display());
        match e.kind() {
            ErrorKind::NotFound => PyFileNotFoundError::new_err(message),
            ErrorKind::PermissionDenied => PyPermissionError::new_err(message),
            _ => PyOSError::new_err(message),
        }
    })
}

fn triple<'py>(py: Python<'py>, v: [f64; 3]) -> PyResult<Bound<'py, PyTuple>> {
    PyTuple::new(py, v)
}

/// A validated, immutable 3-DOF axis-symmetric parallel manipulator
/// (SCARA-Tau 3/2/1, Symmetric SCARA 2/2/2, 4/1/1), with its inverse and
/// forward kinematics.
///
/// Build one with ``Manipulator.preset(name)`` (see ``Manipulator.presets()``)
/// or ``Manipulator.from_toml(path_or_text)`` (a robot file, see docs/guide/robot-files.md).
/// It is validated once, when it is built, and never changes; it can be
/// pickled (as its robot file), so it travels to Dask or Ray workers.
///
/// Units: metres and radians. Arms, ``q`` columns and ``coupled_arm`` count
/// from 0 (``q[:, 0]`` is q1, the first arm's angle); error messages count
/// arms and links from 1, as the robot file and the paper do.
///
/// Examples
/// --------
/// >>> import numpy as np, axisym
/// >>> m = axisym.Manipulator.preset("tau-triangular")
/// >>> r = m.ik(np.array([[1.2, 0.0, 0.0], [9.0, 0.0, 0.0]]))
/// >>> r.status_names().tolist()
/// ['ok', 'unreachable']
#[pyclass(frozen, module = "axisym", name = "Manipulator")]
pub struct PyManipulator {
    inner: Manipulator,
}

#[pymethods]
impl PyManipulator {
    /// A built-in manipulator by name (``Manipulator.presets()`` lists them).
    ///
    /// Raises ``ValueError`` for an unknown name.
    ///
    /// >>> axisym.Manipulator.preset("symmetric-parallel").clustering
    /// '2/2/2'
    #[staticmethod]
    fn preset(name: &str) -> PyResult<Self> {
        presets::get(name)
            .map(|inner| PyManipulator { inner })
            .ok_or_else(|| {
                PyValueError::new_err(format!(
                    "unknown preset `{name}`; the presets are: {}",
                    presets::names().collect::<Vec<_>>().join(", ")
                ))
            })
    }

    /// The names of the built-in manipulators, in the order of
    /// ``axisym presets``.
    ///
    /// >>> axisym.Manipulator.presets()[0]
    /// 'tau-triangular'
    #[staticmethod]
    fn presets() -> Vec<&'static str> {
        presets::names().collect()
    }

    /// A manipulator from a robot file (TOML; format in docs/guide/robot-files.md).
    ///
    /// ``source`` is a path (``str`` or ``os.PathLike``) or the file's text:
    /// a ``str`` that names an existing file is read; a ``str`` with a newline
    /// or an ``=`` is parsed as TOML text; any other ``str`` is a missing
    /// file (``FileNotFoundError``). An ``os.PathLike`` is always a path.
    ///
    /// Raises ``axisym.RobotFileError`` (a ``ValueError``) when the file does
    /// not parse or describes no valid manipulator. Its message is the
    /// command line's: "robot file `PATH`, line L, column C: field: message"
    /// for a file, "line L, column C: field: message" for text; the
    /// attributes ``path``, ``line``, ``column`` and ``field`` hold the parts.
    /// Raises ``OSError`` (``FileNotFoundError``, ...) when a file cannot be
    /// read.
    ///
    /// >>> text = axisym.Manipulator.preset("tau-triangular").to_toml()
    /// >>> axisym.Manipulator.from_toml(text).name
    /// 'tau-triangular'
    #[staticmethod]
    fn from_toml(py: Python<'_>, source: &Bound<'_, PyAny>) -> PyResult<Self> {
        let (text, path) = if let Ok(s) = source.extract::<String>() {
            if !s.contains('\n') && Path::new(&s).is_file() {
                let path = PathBuf::from(&s);
                (read_robot_file(&path)?, Some(path))
            } else if !s.contains('\n') && !s.contains('=') {
                return Err(PyFileNotFoundError::new_err(format!(
                    "no robot file `{s}` (and the text is not a robot file: it has no `=`)"
                )));
            } else {
                (s, None)
            }
        } else {
            let path: PathBuf = source.extract()?;
            (read_robot_file(&path)?, Some(path))
        };
        let inner = py
            .detach(|| robot_file::parse(&text))
            .map_err(|e| robot_file_error(py, &e, path.as_deref()))?;
        Ok(PyManipulator { inner })
    }

    /// The robot file (TOML text) of this manipulator; floats are written
    /// shortest round-trip, so ``Manipulator.from_toml(m.to_toml())`` is the
    /// same manipulator bit for bit.
    fn to_toml(&self) -> String {
        robot_file::to_toml(self.inner.spec())
    }

    /// The manipulator's name.
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// Its free-text description ('' when none).
    #[getter]
    fn description(&self) -> &str {
        &self.inner.spec().description
    }

    /// The link clustering as the paper writes it: '3/2/1', '2/2/2' or '4/1/1'.
    #[getter]
    fn clustering(&self) -> String {
        self.inner.structure().clustering()
    }

    /// The arm (from 0) with two independent link constraints, whose two
    /// links determine the yaw.
    #[getter]
    fn coupled_arm(&self) -> usize {
        self.inner.structure().coupled_arm()
    }

    /// The vertical parallelograms as ``(arm, (link, link, ...))`` pairs,
    /// counted from 0.
    #[getter]
    fn parallelograms(&self) -> Vec<(usize, Vec<usize>)> {
        self.inner.structure().parallelograms()
    }

    /// The length scale of every tolerance: the longest link or upper-arm
    /// distance (m).
    #[getter]
    fn scale(&self) -> f64 {
        self.inner.scale()
    }

    /// The three arms, in robot-file order, as ``axisym.Arm(mode, links)``
    /// named tuples; ``mode`` is 'right' or 'left' and ``links`` a tuple of
    /// ``axisym.Link(a, h, l, p, theta)`` (metres, radians; ``p`` is the
    /// platform joint in the tool frame).
    #[getter]
    fn arms<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyAny>>> {
        let link_cls = py_type(py, &LINK, "Link")?.bind(py);
        let arm_cls = py_type(py, &ARM, "Arm")?.bind(py);
        self.inner
            .arms()
            .iter()
            .map(|arm| {
                let links = arm
                    .links
                    .iter()
                    .map(|l| link_cls.call1((l.a, l.h, l.l, triple(py, l.p)?, l.theta)))
                    .collect::<PyResult<Vec<_>>>()?;
                arm_cls.call1((arm.mode.to_string(), PyTuple::new(py, links)?))
            })
            .collect()
    }

    /// The home configuration solved to machine precision, as
    /// ``axisym.Home(tcp, phi, q)``.
    #[getter]
    fn home<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let h = self.inner.home();
        py_type(py, &HOME, "Home")?
            .bind(py)
            .call1((triple(py, h.tcp)?, h.phi, triple(py, h.q)?))
    }

    /// Inverse kinematics: TCP positions to arm angles q1, q2, q3 and the
    /// parasitic yaw phi.
    ///
    /// Parameters
    /// ----------
    /// xyz : array_like, shape (N, 3) or (3,)
    ///     TCP positions (m). Anything ``numpy.asarray`` takes; converted to
    ///     float64. A 1-D input of three numbers (a tuple, say) is a single
    ///     pose; an (N, 3) input is a batch (N may be 0 or 1).
    /// method : str, default 'auto'
    ///     An ``axisym.METHODS`` name: 'auto' (the fastest exact method that
    ///     applies to this manipulator: one of the paper's closed forms
    ///     'tcp-at-joint', 'parallel', 'triangular' where the geometry allows,
    ///     else 'semi-numerical'), 'semi-numerical' (paper §V-B, the command
    ///     line's and the Rust batch API's method), 'polynomial' (every real
    ///     root of the degree-8 yaw polynomial, the valid one nearest the
    ///     seed) or 'numerical' (Levenberg–Marquardt on all four unknowns, the baseline).
    ///     Unknown names raise ``ValueError``; a method that does not apply
    ///     gives rows of status 'invalid'.
    /// path : bool, default False, keyword only
    ///     How a batch is seeded. False: the rows are cut into chunks of 1024
    ///     in order, each chunk is solved as a path (each row starts from the
    ///     previous row's yaw, the chunk's first row from the paper's seed),
    ///     and the chunks run in parallel on all cores with the GIL released
    ///     (the Rust batch API ``axisym::batch::ik_path``). The results do not
    ///     depend on the number of threads. True: one path over all rows on
    ///     one thread, exactly as ``axisym ik`` solves a CSV file, so the
    ///     results equal the command line's bit for bit. Either way, after a
    ///     failed row the next starts again from the paper's seed.
    /// independent : bool, default False, keyword only
    ///     True: every row from the paper's seed, in parallel, as single-pose
    ///     calls would; for scattered poses that have nothing to do with each
    ///     other. Not with ``path``. With 'semi-numerical' or 'auto' the rows
    ///     run four at a time in SIMD lanes (``axisym::batch::ik``): the same
    ///     statuses as single-pose calls, q and phi within 1e-12 rad of them
    ///     (not bit for bit).
    ///
    /// Returns
    /// -------
    /// axisym.IkResult, for a batch
    ///     ``q`` (N, 3) and ``phi`` (N,) float64 (rad, wrapped to (-pi, pi]),
    ///     ``status`` (N,) uint8 codes (``axisym.STATUS[code]`` is the name:
    ///     0 'ok', 1 'unreachable', 2 'singular', 3 'no-convergence',
    ///     4 'invalid', 5 'other-assembly'), and ``ok`` (N,) bool. Rows that fail hold NaN in
    ///     ``q`` and ``phi`` and a non-zero status: a NaN is never a value of
    ///     an ok row. ``r.masked()`` gives an (N, 4) masked array of
    ///     q1, q2, q3, phi; ``r.status_names()`` the names. No exception is
    ///     raised for a row that fails (NaN or infinite inputs are
    ///     'invalid').
    /// axisym.IkPose, for a single pose
    ///     ``q`` (a tuple) and ``phi``, or None for both when it fails;
    ///     ``status`` (name), ``ok`` and ``message`` (why it failed, '' when
    ///     ok). Solved from the paper's seed, like the first row of a batch.
    ///
    /// Examples
    /// --------
    /// >>> m = axisym.Manipulator.preset("tau-triangular")
    /// >>> r = m.ik(np.column_stack([np.linspace(0.5, 2.0, 151),
    /// ...                           np.zeros(151), np.zeros(151)]))
    /// >>> bool(r.ok.all()), r.q.shape
    /// (True, (151, 3))
    /// >>> m.ik((1.2, 0.0, 0.0)).status
    /// 'ok'
    #[pyo3(signature = (xyz, method = "auto", *, path = false, independent = false))]
    fn ik<'py>(
        &self,
        py: Python<'py>,
        xyz: &Bound<'py, PyAny>,
        method: &str,
        path: bool,
        independent: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let method = parse_method(method)?;
        let seeding = seeding(path, independent)?;
        match triples(py, xyz, "xyz")? {
            Triples::One(tcp) => {
                let result = batch::ik_one(&self.inner, method, tcp);
                let cls = py_type(py, &IK_POSE, "IkPose")?.bind(py);
                match result {
                    Ok(sol) => cls.call1((triple(py, sol.q)?, sol.phi, "ok", "")),
                    Err(e) => cls.call1((py.None(), py.None(), e.status(), e.to_string())),
                }
            }
            Triples::Many(xyz) => {
                let rows = py.detach(|| batch::ik(&self.inner, method, &xyz, seeding));
                let n = rows.phi.len();
                let q = rows.values.into_pyarray(py).reshape([n, 3])?;
                let phi = rows.phi.into_pyarray(py);
                let status = rows.status.into_pyarray(py);
                py_type(py, &IK_RESULT, "IkResult")?
                    .bind(py)
                    .call1((q, phi, status))
            }
        }
    }

    /// Every solution of the inverse kinematics, in every working mode and
    /// assembly (the polynomial method, no initial guess): up to 32 per pose.
    ///
    /// Parameters
    /// ----------
    /// xyz : array_like, shape (N, 3) or (3,)
    ///     TCP positions (m); a 1-D input of three numbers is one pose.
    ///
    /// Returns
    /// -------
    /// axisym.IkAllResult
    ///     Flat arrays over all M solutions: ``pose`` (M,) int64, the input
    ///     row each belongs to (non-decreasing); ``q`` (M, 3); ``phi`` (M,);
    ///     ``modes`` (M,) str, the arms' working modes as letters in arm order
    ///     ('R', 'L', 'M' for a coupled arm whose two links are in different
    ///     modes); ``home_branch`` (M,) bool, the solutions on home's branch
    ///     (the one ``ik`` returns is among them). Per pose: ``count`` (N,)
    ///     and ``status`` (N,) codes: 'ok', 'unreachable' when the pose has no
    ///     solution in any mode, 'invalid' for a NaN or infinite TCP.
    ///     ``r.solutions(i)`` gives pose i's solutions as named tuples. For a
    ///     single pose N is 1. Runs in parallel with the GIL released; no
    ///     seed, so the result depends on nothing but the poses.
    ///
    /// >>> m = axisym.Manipulator.preset("tau-triangular")
    /// >>> r = m.ik_all((1.2, 0.0, 0.0))
    /// >>> bool(r.home_branch.any()), r.status_names().tolist()
    /// (True, ['ok'])
    fn ik_all<'py>(&self, py: Python<'py>, xyz: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let xyz = match triples(py, xyz, "xyz")? {
            Triples::One(tcp) => tcp.to_vec(),
            Triples::Many(xyz) => xyz,
        };
        let all = py.detach(|| batch::ik_all(&self.inner, &xyz));
        let m = all.phi.len();
        let q = all.q.into_pyarray(py).reshape([m, 3])?;
        py_type(py, &IK_ALL, "IkAllResult")?.bind(py).call1((
            all.pose.into_pyarray(py),
            q,
            all.phi.into_pyarray(py),
            PyList::new(py, all.modes)?,
            all.home_branch.into_pyarray(py),
            all.status.into_pyarray(py),
            all.count.into_pyarray(py),
        ))
    }

    /// Every assembly of the platform for each row of arm angles: the
    /// forward kinematics by elimination (no seed), ``fk --all``.
    ///
    /// Parameters
    /// ----------
    /// q : array_like, shape (3,) or (N, 3)
    ///     Arm angles q1, q2, q3 (rad).
    ///
    /// Returns
    /// -------
    /// axisym.FkAllResult
    ///     Flat arrays over all M solutions: ``pose`` (M,) int64, the input
    ///     row each belongs to (non-decreasing); ``xyz`` (M, 3); ``phi``
    ///     (M,); ``assembly`` (M,) str, 'home', 'other' (assembled across a
    ///     singularity from home) or 'singular'; ``home`` (M,) bool; ``det``
    ///     (M,), the forward Jacobian's signed determinant. Per row:
    ///     ``count`` (N,) and ``status`` (N,) codes: 'ok', 'unreachable'
    ///     when no assembly exists (proven), 'invalid' for a NaN or infinite
    ///     angle. Home's assembly comes first in each row. Runs in parallel
    ///     with the GIL released.
    ///
    /// >>> m = axisym.Manipulator.preset("tau-triangular")
    /// >>> r = m.fk_all(m.home.q)
    /// >>> r.assembly.tolist()[0], r.status_names().tolist()
    /// ('home', ['ok'])
    fn fk_all<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let q = match triples(py, q, "q")? {
            Triples::One(q) => q.to_vec(),
            Triples::Many(q) => q,
        };
        let all = py.detach(|| fk_all::fk_all(&self.inner, &q));
        let m = all.phi.len();
        let xyz = all.tcp.into_pyarray(py).reshape([m, 3])?;
        py_type(py, &FK_ALL, "FkAllResult")?.bind(py).call1((
            all.pose.into_pyarray(py),
            xyz,
            all.phi.into_pyarray(py),
            PyList::new(py, all.assembly)?,
            all.det.into_pyarray(py),
            all.status.into_pyarray(py),
            all.count.into_pyarray(py),
        ))
    }

    /// The inverse-kinematics Jacobian at every pose: how the arm angles and
    /// the yaw follow the TCP, by implicit differentiation of the link
    /// equations at the IK solution.
    ///
    /// ``xyz``, ``method``, ``path`` and ``independent`` are as for ``ik``
    /// (a 1-D input of three numbers is a batch of one here).
    ///
    /// Returns
    /// -------
    /// axisym.JacobianResult
    ///     ``q`` (N, 3) and ``phi`` (N,): the IK solutions; ``dq_dx``
    ///     (N, 3, 3), ``dq_dx[n, i, k]`` = dq_i/dx_k (rad/m, arms by rows,
    ///     x, y, z by columns); ``dphi_dx`` (N, 3), the yaw's gradient
    ///     (rad/m); ``status`` (N,) and ``ok`` (N,) as ``IkResult``: a row
    ///     whose IK fails, or whose Jacobian does not exist (an inverse
    ///     singularity: 'singular'), is NaN in the Jacobian.
    ///
    /// >>> m = axisym.Manipulator.preset("tau-triangular")
    /// >>> j = m.jacobian([[1.2, 0.1, 0.0]])
    /// >>> j.dq_dx.shape, bool(j.ok[0])
    /// ((1, 3, 3), True)
    #[pyo3(signature = (xyz, method = "auto", *, path = false, independent = false))]
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        xyz: &Bound<'py, PyAny>,
        method: &str,
        path: bool,
        independent: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let method = parse_method(method)?;
        let seeding = seeding(path, independent)?;
        let xyz = match triples(py, xyz, "xyz")? {
            Triples::One(tcp) => tcp.to_vec(),
            Triples::Many(xyz) => xyz,
        };
        let (rows, jac) = py.detach(|| batch::jacobian(&self.inner, method, &xyz, seeding));
        let n = rows.phi.len();
        let jac = jac.into_pyarray(py).reshape([n, 4, 3])?;
        py_type(py, &JACOBIAN, "JacobianResult")?.bind(py).call1((
            rows.values.into_pyarray(py).reshape([n, 3])?,
            rows.phi.into_pyarray(py),
            jac,
            rows.status.into_pyarray(py),
        ))
    }

    /// Forward kinematics: arm angles q1, q2, q3 to the TCP position and the
    /// yaw phi.
    ///
    /// Parameters
    /// ----------
    /// q : array_like, shape (N, 3) or (3,)
    ///     Arm angles (rad), one row per configuration; a 1-D input of three
    ///     numbers is a single configuration.
    /// path : bool, default False, keyword only
    ///     As for ``ik``: False solves chunks of 1024 rows as paths in
    ///     parallel (each row seeded with the previous row's pose, a chunk's
    ///     first row from home; ``axisym::batch::fk_path``); True is one path
    ///     over all rows, exactly as ``axisym fk`` solves a CSV file.
    /// independent : bool, default False, keyword only
    ///     True: every row from home's anchors, in parallel
    ///     (``axisym::batch::fk``). Not with ``path``.
    ///
    /// Returns
    /// -------
    /// axisym.FkResult, for a batch
    ///     ``xyz`` (N, 3) and ``phi`` (N,) float64, ``status`` (N,) uint8
    ///     codes and ``ok`` (N,) bool, as ``IkResult``; failed rows hold NaN
    ///     and a non-zero status ('unreachable' when no assembly exists,
    ///     'other-assembly' when assemblies exist but none is home's — see
    ///     ``fk_all`` —, 'singular', 'invalid').
    /// axisym.FkPose, for a single configuration
    ///     ``xyz`` (a tuple) and ``phi``, or None when it fails; ``status``,
    ///     ``ok`` and ``message``. Solved from home.
    ///
    /// Examples
    /// --------
    /// >>> m = axisym.Manipulator.preset("tau-triangular")
    /// >>> pose = m.fk(m.home.q)
    /// >>> pose.ok, round(pose.xyz[0], 9)
    /// (True, 1.2)
    #[pyo3(signature = (q, *, path = false, independent = false))]
    fn fk<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        path: bool,
        independent: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let seeding = seeding(path, independent)?;
        match triples(py, q, "q")? {
            Triples::One(q) => {
                let cls = py_type(py, &FK_POSE, "FkPose")?.bind(py);
                match batch::fk_one(&self.inner, q) {
                    Ok(pose) => cls.call1((triple(py, pose.tcp)?, pose.phi, "ok", "")),
                    Err(e) => cls.call1((py.None(), py.None(), e.status(), e.to_string())),
                }
            }
            Triples::Many(q) => {
                let rows = py.detach(|| batch::fk(&self.inner, &q, seeding));
                let n = rows.phi.len();
                let xyz = rows.values.into_pyarray(py).reshape([n, 3])?;
                let phi = rows.phi.into_pyarray(py);
                let status = rows.status.into_pyarray(py);
                py_type(py, &FK_RESULT, "FkResult")?
                    .bind(py)
                    .call1((xyz, phi, status))
            }
        }
    }

    /// The largest |link-length error| (m) over all six links, parallelogram
    /// partners included: how well a configuration (q, xyz, phi) closes.
    ///
    /// ``q`` and ``xyz`` are (N, 3) and ``phi`` (N,) for a batch (returns an
    /// (N,) float64 array), or a triple, a triple and a number for one
    /// configuration (returns a float). A row with a NaN or infinite input
    /// gives NaN (so the failed rows of an ``IkResult`` give NaN too).
    ///
    /// >>> m = axisym.Manipulator.preset("tau-triangular")
    /// >>> r = m.ik([[1.1, 0.2, 0.05]])
    /// >>> bool(m.max_closure_error(r.q, [[1.1, 0.2, 0.05]], r.phi)[0] < 1e-12)
    /// True
    fn max_closure_error<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        xyz: &Bound<'py, PyAny>,
        phi: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (phi_shape, phi_values) = float64(py, phi)?;
        match (triples(py, q, "q")?, triples(py, xyz, "xyz")?) {
            (Triples::One(q), Triples::One(tcp)) if phi_shape.is_empty() => {
                let out = batch::max_closure_error(&self.inner, &q, &tcp, &phi_values);
                Ok(out[0].into_pyobject(py)?.into_any())
            }
            (Triples::Many(q), Triples::Many(tcp))
                if q.len() == tcp.len() && phi_shape == [q.len() / 3] =>
            {
                let out =
                    py.detach(|| batch::max_closure_error(&self.inner, &q, &tcp, &phi_values));
                Ok(out.into_pyarray(py).into_any())
            }
            _ => Err(PyValueError::new_err(
                "`q`, `xyz` and `phi` must be (N, 3), (N, 3) and (N,) arrays, or a triple, a \
                 triple and a number",
            )),
        }
    }

    /// The reachable workspace in the radial half-plane (r, z): axis
    /// symmetry makes it the same in every half-plane. A grid of
    /// ``resolution`` × ``resolution`` cells over a rectangle that contains
    /// every reachable TCP, each cell's centre solved by the IK (on all cores,
    /// without the GIL), limited by the link lengths, home's branch and the
    /// robot file's ``[limits]`` (``column_radius``, ``joint_cone``, which the
    /// keyword arguments override).
    ///
    /// Returns
    /// -------
    /// dict
    ///     ``r`` (n,) and ``z`` (n,): the cells' centres (m); ``status``
    ///     (n, n) int8, rows z and columns r, a code of ``cell_status``
    ///     (``reachable``, ``unreachable``, ``singular``, ``collision``,
    ///     ``joint-limit``, ``disconnected``); ``reachable`` (n, n) bool;
    ///     ``phi``, ``phi_p`` (rad, eq. 13), ``condition`` (the IK Jacobian's,
    ///     dimensionless) and ``singularity`` (scaled distance) as (n, n)
    ///     float64, NaN exactly where the IK does not solve the cell (status
    ///     ``unreachable`` or ``singular``); ``phi_m`` (rad, or None) and
    ///     ``area`` (m², of the reachable cells).
    ///
    /// >>> m = axisym.Manipulator.preset("tau-triangular")
    /// >>> w = m.workspace(40)
    /// >>> w["status"].shape, bool(w["reachable"].any()), w["area"] > 0
    /// ((40, 40), True, True)
    #[pyo3(signature = (resolution = 200, *, column_radius = None, joint_cone = None))]
    fn workspace<'py>(
        &self,
        py: Python<'py>,
        resolution: usize,
        column_radius: Option<f64>,
        joint_cone: Option<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        use axisym::analysis::workspace::{
            CellStatus, Workspace, WorkspaceOptions, MAX_RESOLUTION,
        };
        if !(2..=MAX_RESOLUTION).contains(&resolution) {
            return Err(PyValueError::new_err(format!(
                "resolution must be 2 to {MAX_RESOLUTION} cells per side, it is {resolution}"
            )));
        }
        let own = self.inner.spec().limits;
        let limits = axisym::Limits {
            column_radius: column_radius.or(own.column_radius),
            joint_cone: joint_cone.or(own.joint_cone),
        };
        let options = WorkspaceOptions {
            resolution,
            bounds: None,
            limits: Some(limits),
        };
        let w = py.detach(|| Workspace::scan(&self.inner, &options));
        let n = w.resolution();
        let statuses = [
            CellStatus::Reachable,
            CellStatus::Unreachable,
            CellStatus::Singular,
            CellStatus::Collision,
            CellStatus::JointLimit,
            CellStatus::Disconnected,
        ];
        let code = |s: CellStatus| statuses.iter().position(|&t| t == s).unwrap_or(0) as i8;
        let cells = w.cells();
        let figure = |f: fn(&axisym::analysis::workspace::CellFigures) -> f64| -> Vec<f64> {
            cells
                .iter()
                .map(|c| c.figures.as_ref().map_or(f64::NAN, f))
                .collect()
        };
        let grid = |v: Vec<f64>| v.into_pyarray(py).reshape([n, n]);
        let out = PyDict::new(py);
        out.set_item(
            "r",
            (0..n).map(|i| w.r(i)).collect::<Vec<_>>().into_pyarray(py),
        )?;
        out.set_item(
            "z",
            (0..n).map(|j| w.z(j)).collect::<Vec<_>>().into_pyarray(py),
        )?;
        let status: Vec<i8> = cells.iter().map(|c| code(c.status)).collect();
        out.set_item("status", status.into_pyarray(py).reshape([n, n])?)?;
        let reachable: Vec<bool> = cells
            .iter()
            .map(|c| c.status == CellStatus::Reachable)
            .collect();
        out.set_item("reachable", reachable.into_pyarray(py).reshape([n, n])?)?;
        out.set_item(
            "cell_status",
            PyList::new(py, statuses.iter().map(|s| s.name()))?,
        )?;
        out.set_item("phi", grid(figure(|f| f.phi))?)?;
        out.set_item("phi_p", grid(figure(|f| f.phi_p))?)?;
        out.set_item("condition", grid(figure(|f| f.condition))?)?;
        out.set_item("singularity", grid(figure(|f| f.singularity))?)?;
        let summary = w.summary();
        out.set_item("phi_m", summary.phi_m)?;
        out.set_item("area", summary.area)?;
        Ok(out)
    }

    fn __repr__(&self) -> String {
        format!(
            "<axisym.Manipulator '{}': {}, coupled arm {}>",
            self.inner.name(),
            self.inner.structure().clustering(),
            self.inner.structure().coupled_arm()
        )
    }

    /// Pickles as the robot file's text.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let f = py_type(py, &FROM_TOML, "_manipulator_from_toml")?.bind(py);
        PyTuple::new(
            py,
            [f.clone(), PyTuple::new(py, [self.to_toml()])?.into_any()],
        )
    }
}

/// The status names indexed by code, and the method names.
#[pymodule]
fn _axisym(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyManipulator>()?;
    m.add_function(wrap_pyfunction!(design::design, m)?)?;
    m.add_function(wrap_pyfunction!(motion::trajectory, m)?)?;
    m.add_function(wrap_pyfunction!(motion::trajectory_gcode, m)?)?;
    m.add("STATUS", PyTuple::new(m.py(), STATUS_NAMES)?)?;
    m.add("METHODS", PyTuple::new(m.py(), batch::method_names())?)?;
    m.add("CHUNK", batch::CHUNK)?;
    calibration::register(m)?;
    dynamics::register(m)?;
    // Keep the codes and the names in step.
    debug_assert_eq!(STATUS_NAMES[Status::Invalid as usize], "invalid");
    Ok(())
}
