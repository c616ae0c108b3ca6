//! `axisym.design(...)`: the design module (`axisym::design`) in one call.

use crate::PyManipulator;
use axisym::design::{
    parameters, DesignProblem, Evaluation, Figure, Keep, Objective, Optimiser, Parameter,
    ParameterId, Region,
};
use numpy::IntoPyArray;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The figures and violations of one evaluation as a dict.
fn evaluation<'py>(py: Python<'py>, e: &Evaluation) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    if let Some(f) = e.figures {
        d.set_item("yaw_span", f.yaw_span)?;
        d.set_item("yaw_rms", f.yaw_rms)?;
        d.set_item("worst_condition", f.worst_condition)?;
        d.set_item("best_condition", f.best_condition)?;
        d.set_item("gci", f.gci)?;
        d.set_item("reachable", f.reachable)?;
        d.set_item("column_margin", f.column_margin)?;
        d.set_item("cone_margin", f.cone_margin)?;
    }
    d.set_item("feasible", e.feasible())?;
    let violations: Vec<String> = e.violations.iter().map(|v| v.to_string()).collect();
    d.set_item("violations", violations)?;
    Ok(d)
}

/// Chooses the joint layout of a manipulator for least parasitic yaw (or
/// best conditioning) over a task region: the library's ``design`` module
/// (multi-start Nelder–Mead, home pose fixed, link lengths from home).
///
/// ``region`` is ``(r0, r1)`` (the radial sweep at y = z = 0, ``samples``
/// poses) or ``(r0, r1, z0, z1)`` (a box of the half-plane, ``samples`` ×
/// ``rows`` poses), metres, any sequence or 1-D array. ``objective`` is
/// ``"yaw-span"``, ``"yaw-rms"``, ``"condition"``, ``"gci"`` or
/// ``"reachable"``; ``keep`` a list of ``"tcp-at-joint"``, ``"parallel"``,
/// ``"triangular"``; ``free`` a list of parameter names (``"a32"``,
/// ``"px31"``, …) with the default bounds, default: the joints of the links
/// in no parallelogram. Deterministic for a seed whatever the thread count;
/// the GIL is released while it runs.
///
/// Returns a dict: ``robot`` (the designed ``Manipulator``), ``toml`` (its
/// robot file), ``feasible``, ``parameters`` (names), ``start`` and
/// ``values`` (NumPy arrays of their values), ``before`` and ``after``
/// (dicts of the figures in radians: ``yaw_span``, ``yaw_rms``,
/// ``worst_condition``, ``gci``, ``reachable``, …, and ``violations``),
/// ``evaluations``, ``outcome`` (``"improved"``; ``"no-improvement"`` or
/// ``"insensitive"``: the start layout kept, unchanged, because no candidate
/// improved the objective or it depends on no free parameter). Raises ``ValueError`` for a problem that cannot be run
/// (a region out of reach, r0 ≥ r1, an unknown parameter, …).
#[pyfunction]
#[pyo3(signature = (robot, region, *, objective = "yaw-span", max_condition = 100.0, keep = Vec::new(), free = None, evaluations = 2000, seed = 1, starts = None, samples = 151, rows = 5))]
#[allow(clippy::too_many_arguments)]
pub fn design<'py>(
    py: Python<'py>,
    robot: &PyManipulator,
    region: Vec<f64>,
    objective: &str,
    max_condition: f64,
    keep: Vec<String>,
    free: Option<Vec<String>>,
    evaluations: usize,
    seed: u64,
    starts: Option<usize>,
    samples: usize,
    rows: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let m = robot.inner.clone();
    let region = match region.as_slice() {
        &[r0, r1] => Region::Sweep {
            r: [r0, r1],
            z: 0.0,
            samples,
        },
        &[r0, r1, z0, z1] => Region::Grid {
            r: [r0, r1],
            z: [z0, z1],
            nr: samples,
            nz: rows,
        },
        other => {
            return Err(PyValueError::new_err(format!(
                "region is (r0, r1) or (r0, r1, z0, z1), got {} numbers",
                other.len()
            )))
        }
    };
    let keep = keep
        .iter()
        .map(|k| k.parse::<Keep>())
        .collect::<Result<Vec<_>, _>>()
        .map_err(value_error)?;
    let mut problem = DesignProblem::new(m.clone(), region);
    problem.objective = Objective::Single(objective.parse::<Figure>().map_err(value_error)?);
    problem.constraints.max_condition = Some(max_condition);
    problem.keep = keep;
    if let Some(names) = free {
        let mut list: Vec<Parameter> = Vec::new();
        for name in names {
            let id: ParameterId = name.parse().map_err(value_error)?;
            let p = parameters::default_bounds(&m, id).ok_or_else(|| {
                value_error(axisym::design::DesignError::NoSuchParameter {
                    id,
                    clustering: m.structure().clustering(),
                    links: m.arms().iter().map(|a| a.links.len()).collect(),
                })
            })?;
            list.push(p);
        }
        problem.parameters = Some(list);
    }
    let optimiser = Optimiser {
        evaluations,
        seed,
        starts,
    };
    let result = py
        .detach(|| problem.solve(&optimiser))
        .map_err(value_error)?;
    let d = PyDict::new(py);
    d.set_item("toml", axisym::robot_file::to_toml(&result.spec))?;
    d.set_item(
        "robot",
        Py::new(
            py,
            PyManipulator {
                inner: result.manipulator.clone(),
            },
        )?,
    )?;
    d.set_item("feasible", result.feasible())?;
    let names: Vec<String> = result.parameters.iter().map(|p| p.id.to_string()).collect();
    d.set_item("parameters", names)?;
    d.set_item("start", result.start.clone().into_pyarray(py))?;
    d.set_item("values", result.values.clone().into_pyarray(py))?;
    d.set_item("before", evaluation(py, &result.before)?)?;
    d.set_item("after", evaluation(py, &result.after)?)?;
    d.set_item("evaluations", result.evaluations)?;
    let outcome = match result.outcome {
        axisym::design::Outcome::Improved => "improved",
        axisym::design::Outcome::NoImprovement => "no-improvement",
        _ => "insensitive",
    };
    d.set_item("outcome", outcome)?;
    Ok(d)
}
