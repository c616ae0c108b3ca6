//! `axisym.inverse_dynamics` and `axisym.export_mjcf`: the drive torques
//! along a timed trajectory, and the MuJoCo model (`axisym::dynamics`).

use crate::batch::Status;
use crate::{float64, py_type, PyManipulator};
use axisym::analysis::Configuration;
use axisym::dynamics::Dynamics;
use axisym::fk::PathFk;
use numpy::{IntoPyArray, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;

static DYNAMICS_RESULT: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// The values of an (N, 3) or (3,) array-like, row-major.
fn rows(py: Python<'_>, value: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<f64>> {
    let (shape, values) = float64(py, value)?;
    match shape.as_slice() {
        [3] | [_, 3] => Ok(values),
        _ => Err(PyValueError::new_err(format!(
            "`{what}` must be one triple (3 numbers) or an (N, 3) array; got shape {shape:?}"
        ))),
    }
}

fn dynamics_of(robot: &PyManipulator) -> PyResult<Dynamics> {
    Dynamics::new(&robot.inner)
        .map_err(|e| PyValueError::new_err(format!("robot `{}`: {e}", robot.inner.name())))
}

/// The drive torques (N·m, on each arm about +z, readings' sense) along a
/// timed trajectory: row i's arm angles ``q`` (rad), rates ``qd`` (rad/s)
/// and accelerations ``qdd`` (rad/s²), each (N, 3) (or one triple), with the
/// robot's ``[mass]`` model. The platform's pose of each row comes from the
/// forward kinematics seeded by the previous row (a path).
///
/// Returns a ``DynamicsResult``: ``tau`` (N, 3), ``xyz`` (N, 3), ``phi``
/// (N,), ``status`` and ``ok`` as the other batches (a failed row — FK or
/// a direct singularity — is NaN with its status; nothing raises for it).
/// ValueError when the robot has no ``[mass]`` or the shapes differ.
///
/// >>> import numpy as np
/// >>> m = axisym.Manipulator.from_toml(axisym.Manipulator.preset("tau-triangular").to_toml()
/// ...     + "\n[mass]\nplatform_mass = 2.0\n")
/// >>> r = axisym.inverse_dynamics(m, [m.home.q], np.zeros((1, 3)), np.zeros((1, 3)))
/// >>> bool(r.ok[0]) and bool(np.abs(r.tau).max() > 0)
/// True
#[pyfunction]
pub fn inverse_dynamics<'py>(
    py: Python<'py>,
    robot: &PyManipulator,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    qdd: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let d = dynamics_of(robot)?;
    let (q, qd, qdd) = (
        rows(py, q, "q")?,
        rows(py, qd, "qd")?,
        rows(py, qdd, "qdd")?,
    );
    if qd.len() != q.len() || qdd.len() != q.len() {
        return Err(PyValueError::new_err(format!(
            "q, qd and qdd must have the same number of rows; got {}, {} and {}",
            q.len() / 3,
            qd.len() / 3,
            qdd.len() / 3
        )));
    }
    let m = &robot.inner;
    let n = q.len() / 3;
    let (tau, xyz, phi, status) = py.detach(|| {
        let mut tau = vec![f64::NAN; 3 * n];
        let mut xyz = vec![f64::NAN; 3 * n];
        let mut phi = vec![f64::NAN; n];
        let mut status = vec![Status::Ok as u8; n];
        let mut path = PathFk::new(m);
        let triple = |v: &[f64], i: usize| [v[3 * i], v[3 * i + 1], v[3 * i + 2]];
        for i in 0..n {
            let qi = triple(&q, i);
            let result = path.solve(qi).map_err(|e| e.status()).and_then(|sol| {
                let c = Configuration {
                    tcp: sol.tcp,
                    phi: sol.phi,
                    q: qi,
                };
                d.inverse(m, &c, triple(&qd, i), triple(&qdd, i))
                    .map(|t| (sol, t))
                    .map_err(|e| e.status())
            });
            match result {
                Ok((sol, t)) => {
                    tau[3 * i..3 * i + 3].copy_from_slice(&t);
                    xyz[3 * i..3 * i + 3].copy_from_slice(&sol.tcp);
                    phi[i] = sol.phi;
                }
                Err(keyword) => status[i] = Status::from_keyword(keyword) as u8,
            }
        }
        (tau, xyz, phi, status)
    });
    let tau = tau.into_pyarray(py).reshape([n, 3])?;
    let xyz = xyz.into_pyarray(py).reshape([n, 3])?;
    py_type(py, &DYNAMICS_RESULT, "DynamicsResult")?
        .bind(py)
        .call1((tau, xyz, phi.into_pyarray(py), status.into_pyarray(py)))
}

/// The MuJoCo model (MJCF XML) of the robot with its ``[mass]`` model
/// (none: massless), assembled at home: arms on hinges ``q1..q3`` (``qpos``
/// is the reading), links on ball joints, the platform on a free joint, the
/// closed chains as ``<equality><connect>``, motors ``drive1..3``. See
/// docs/guide/dynamics.md.
///
/// >>> m = axisym.Manipulator.preset("symmetric-parallel")
/// >>> axisym.export_mjcf(m).count("<connect ")
/// 6
#[pyfunction]
pub fn export_mjcf(robot: &PyManipulator) -> PyResult<String> {
    let m = &robot.inner;
    let mass = m.spec().mass.clone().unwrap_or_default();
    let d = Dynamics::with_mass(m, &mass).map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(d.mjcf(m))
}

/// Adds the functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(inverse_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(export_mjcf, m)?)?;
    Ok(())
}
