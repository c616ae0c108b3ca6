//! Calibration from Python: `axisym.calibrate` (identify the geometry and
//! encoder offsets from measured TCPs) and `axisym.plan_measurements`.

use crate::{float64, PyManipulator};
use axisym::calibration::{self, Measurement, Options, PlanOptions, Region};
use numpy::{IntoPyArray, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// An (N, 3) float array as rows.
fn rows3(py: Python<'_>, value: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<[f64; 3]>> {
    let (shape, values) = float64(py, value)?;
    match shape.as_slice() {
        [_, 3] => Ok(values.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()),
        _ => Err(PyValueError::new_err(format!(
            "`{what}` must be an (N, 3) array; got shape {shape:?}"
        ))),
    }
}

fn matrix<'py>(py: Python<'py>, rows: &[[f64; 3]]) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    Ok(flat.into_pyarray(py).reshape([rows.len(), 3])?.into_any())
}

/// Identifies a robot's geometry and encoder offsets from measurements.
///
/// ``q`` is an (N, 3) array of joint readings (rad), ``tcp`` an (N, 3) array
/// of the TCP measured there in the base frame (m). ``fix`` lists parameter
/// names (``"arm1.link2.a"``, ``"arm2.offset"``, prefixes ending in ``*``)
/// kept at their nominal values; ``outliers`` drops the row with the
/// largest residual while it exceeds that many times the median, fitting
/// again after each; ``skip_bad_rows``
/// skips unusable rows instead of raising. ``noise`` is the measurement
/// noise to expect per axis (m); ``tolerance`` (m) and ``tolerance_angle``
/// (degrees) the drawing's build tolerance, the prior of the fit
/// (``tolerance=0``: plain least squares).
///
/// Returns a dict: ``manipulator`` (the calibrated ``Manipulator``),
/// ``toml`` (its robot file), ``rows`` (the rows used, from 1),
/// ``before`` / ``after`` (dicts of ``rms``, ``max``, ``max_row`` and
/// ``errors``, an (n, 3) array, model minus measurement), ``parameters``
/// (a list of dicts: ``name``, ``nominal``, ``value``, ``std_dev``,
/// ``free``), ``gauges`` (the unidentifiable directions: ``name``,
/// ``description``, ``components``), ``observability`` (``condition``,
/// ``product``, ``smallest``, ``noise_amplification``,
/// ``singular_values``), ``sigma``, ``dropped`` and ``skipped`` (rows and
/// reasons), ``predicted`` (the TCP error to expect on poses not measured:
/// ``rms``, the median of its distribution, ``range``, its 10 % and 90 %
/// quantiles, ``mean_square_root``, ``max``, ``max_at``, ``poses``,
/// ``near_singular``, ``near_singular_rms``, ``clear_rms``,
/// ``model_error``; or ``None``), ``covariance`` (``parameters``,
/// ``matrix``, ``sigma``, ``noise``, ``model_error``: what the report JSON
/// keeps), ``failed`` and ``failures`` (why not to trust it, with hints).
/// With ``predict_q`` (joint readings) or ``predict_tcp`` (TCPs), an
/// (n, 3) array of poses, also ``predictions``: ``sigma`` (the RMS of the
/// predicted TCP error, m), ``bound90`` (the 90 % quantile of its length)
/// and ``status`` per pose, as ``axisym calibrate --predict`` writes them
/// (NaN where the status is not ``ok``).
///
/// Raises ``ValueError`` naming the row for bad input.
///
/// >>> m = axisym.Manipulator.preset("tau-triangular")
/// >>> p = axisym.plan_measurements(m, 30, candidates=300)
/// >>> r = axisym.calibrate(m, p["q"], p["tcp"])
/// >>> r["after"]["rms"] < 1e-9
/// True
#[pyfunction]
#[pyo3(signature = (robot, q, tcp, fix = None, outliers = None, skip_bad_rows = false, noise = 50e-6, tolerance = 0.5e-3, tolerance_angle = 0.1, predict_q = None, predict_tcp = None))]
#[allow(clippy::too_many_arguments)]
pub fn calibrate<'py>(
    py: Python<'py>,
    robot: &PyManipulator,
    q: &Bound<'py, PyAny>,
    tcp: &Bound<'py, PyAny>,
    fix: Option<Vec<String>>,
    outliers: Option<f64>,
    skip_bad_rows: bool,
    noise: f64,
    tolerance: f64,
    tolerance_angle: f64,
    predict_q: Option<Bound<'py, PyAny>>,
    predict_tcp: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    if !(tolerance >= 0.0 && tolerance.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "`tolerance` must be a length >= 0 (m), not {tolerance}"
        )));
    }
    let q = rows3(py, q, "q")?;
    let tcp = rows3(py, tcp, "tcp")?;
    if q.len() != tcp.len() {
        return Err(PyValueError::new_err(format!(
            "`q` has {} rows but `tcp` has {}",
            q.len(),
            tcp.len()
        )));
    }
    let measurements: Vec<Measurement> = q
        .iter()
        .zip(&tcp)
        .map(|(q, tcp)| Measurement { q: *q, tcp: *tcp })
        .collect();
    let options = Options {
        fix: fix.unwrap_or_default(),
        outliers,
        skip_bad_rows,
        noise,
        prior: (tolerance > 0.0).then(|| calibration::Prior {
            length: tolerance,
            angle: tolerance_angle.to_radians(),
            ..calibration::Prior::default()
        }),
        ..Options::default()
    };
    let nominal = &robot.inner;
    let cal = py
        .detach(|| calibration::identify(nominal, &measurements, &options))
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let out = PyDict::new(py);
    let toml = axisym::robot_file::to_toml(&cal.spec);
    out.set_item(
        "manipulator",
        PyManipulator {
            inner: cal.manipulator.clone(),
        },
    )?;
    out.set_item("toml", toml)?;
    out.set_item("rows", cal.after.rows.clone())?;
    for (key, r) in [("before", &cal.before), ("after", &cal.after)] {
        let d = PyDict::new(py);
        d.set_item("rms", r.rms)?;
        d.set_item("max", r.max)?;
        d.set_item("max_row", r.max_row)?;
        d.set_item("errors", matrix(py, &r.errors)?)?;
        out.set_item(key, d)?;
    }
    let params = cal
        .estimates
        .iter()
        .map(|e| {
            let d = PyDict::new(py);
            d.set_item("name", &e.name)?;
            d.set_item("nominal", e.nominal)?;
            d.set_item("value", e.value)?;
            d.set_item("std_dev", e.std_dev)?;
            d.set_item("free", e.free)?;
            Ok(d)
        })
        .collect::<PyResult<Vec<_>>>()?;
    out.set_item("parameters", params)?;
    let gauges = cal
        .gauges
        .iter()
        .map(|g| {
            let d = PyDict::new(py);
            d.set_item("name", &g.name)?;
            d.set_item("description", &g.description)?;
            d.set_item("components", g.components.clone())?;
            Ok(d)
        })
        .collect::<PyResult<Vec<_>>>()?;
    out.set_item("gauges", gauges)?;
    out.set_item("observability", observability(py, &cal.observability)?)?;
    out.set_item("sigma", cal.sigma)?;
    out.set_item("dropped", cal.dropped.clone())?;
    let skipped: Vec<(usize, String)> = cal
        .skipped
        .iter()
        .map(|s| (s.row, s.error.to_string()))
        .collect();
    out.set_item("skipped", skipped)?;
    match &cal.predicted {
        Some(p) => {
            let d = PyDict::new(py);
            d.set_item("rms", p.rms)?;
            d.set_item("range", p.range.to_vec())?;
            d.set_item("mean_square_root", p.mean_square_root)?;
            d.set_item("max", p.max)?;
            d.set_item("max_at", p.max_at.to_vec())?;
            d.set_item("poses", p.poses)?;
            d.set_item("near_singular", p.near_singular)?;
            d.set_item("near_singular_rms", p.near_singular_rms)?;
            d.set_item("clear_rms", p.clear_rms)?;
            d.set_item("model_error", p.model_error)?;
            out.set_item("predicted", d)?;
        }
        None => out.set_item("predicted", py.None())?,
    }
    match &cal.covariance {
        Some(c) => {
            let d = PyDict::new(py);
            let n = c.parameters.len();
            let rows: Vec<Vec<f64>> = c.matrix.chunks(n.max(1)).map(<[f64]>::to_vec).collect();
            d.set_item("parameters", c.parameters.clone())?;
            d.set_item("matrix", rows)?;
            d.set_item("sigma", c.sigma)?;
            d.set_item("noise", c.noise)?;
            d.set_item("model_error", c.model_error)?;
            out.set_item("covariance", d)?;
        }
        None => out.set_item("covariance", py.None())?,
    }
    // the predictions at the poses asked for, as `axisym calibrate --predict`
    let poses = match (predict_q, predict_tcp) {
        (Some(_), Some(_)) => {
            return Err(PyValueError::new_err(
                "give `predict_q` or `predict_tcp`, not both",
            ))
        }
        (Some(v), None) => Some((rows3(py, &v, "predict_q")?, true)),
        (None, Some(v)) => Some((rows3(py, &v, "predict_tcp")?, false)),
        (None, None) => None,
    };
    if let Some((poses, joints)) = poses {
        let predictor = cal
            .covariance
            .as_ref()
            .ok_or_else(|| PyValueError::new_err("no prediction without redundant measurements"))?
            .predictor(&cal.manipulator)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let (mut sigma, mut bound, mut status) = (Vec::new(), Vec::new(), Vec::new());
        for p in &poses {
            let r = if joints {
                predictor.at_q(*p)
            } else {
                predictor.at_tcp(*p)
            };
            match r {
                Ok(x) => {
                    sigma.push(x.sigma);
                    bound.push(x.bound90);
                    status.push("ok");
                }
                Err(e) => {
                    sigma.push(f64::NAN);
                    bound.push(f64::NAN);
                    status.push(e.status());
                }
            }
        }
        let d = PyDict::new(py);
        d.set_item("sigma", sigma)?;
        d.set_item("bound90", bound)?;
        d.set_item("status", status)?;
        out.set_item("predictions", d)?;
    }
    out.set_item("failed", cal.failed())?;
    let failures: Vec<String> = cal.failures.iter().map(|f| f.to_string()).collect();
    out.set_item("failures", failures)?;
    Ok(out)
}

fn observability<'py>(
    py: Python<'py>,
    o: &calibration::Observability,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("condition", o.condition)?;
    d.set_item("product", o.product)?;
    d.set_item("smallest", o.smallest)?;
    d.set_item("noise_amplification", o.noise_amplification)?;
    d.set_item("singular_values", o.singular_values.clone())?;
    Ok(d)
}

/// Chooses ``n`` joint configurations to measure for a calibration: on
/// home's assembly, within the robot's limits, away from singularities,
/// maximising the product of the singular values of the identification
/// Jacobian (a DETMAX exchange over ``candidates`` candidates).
///
/// ``region`` is ``None`` (the workspace box over ±90° of azimuth about
/// home) or a dict with any of ``r``, ``z`` (m) and ``azimuth`` (rad), each
/// a ``(min, max)`` pair.
///
/// Returns a dict: ``q`` (an (n, 3) array of readings), ``tcp`` (the TCP the
/// nominal model predicts, (n, 3)), ``phi`` (yaw, (n,)), ``observability``
/// and ``candidates`` (how many were usable).
///
/// >>> m = axisym.Manipulator.preset("symmetric-parallel")
/// >>> axisym.plan_measurements(m, 12, candidates=300)["q"].shape
/// (12, 3)
#[pyfunction]
#[pyo3(signature = (robot, n, candidates = 10_000, region = None, fix = None))]
pub fn plan_measurements<'py>(
    py: Python<'py>,
    robot: &PyManipulator,
    n: usize,
    candidates: usize,
    region: Option<&Bound<'py, PyDict>>,
    fix: Option<Vec<String>>,
) -> PyResult<Bound<'py, PyDict>> {
    let m = &robot.inner;
    let mut reg = Region::of(m);
    if let Some(d) = region {
        for (key, value) in d.iter() {
            let key: String = key.extract()?;
            let pair: (f64, f64) = value.extract()?;
            match key.as_str() {
                "r" => reg.r = [pair.0, pair.1],
                "z" => reg.z = [pair.0, pair.1],
                "azimuth" => reg.azimuth = [pair.0, pair.1],
                other => {
                    return Err(PyValueError::new_err(format!(
                        "unknown region key `{other}` (r, z or azimuth)"
                    )))
                }
            }
        }
    }
    let options = PlanOptions {
        region: Some(reg),
        candidates,
        fix: fix.unwrap_or_default(),
        ..PlanOptions::default()
    };
    let p = py
        .detach(|| calibration::plan(m, n, &options))
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let out = PyDict::new(py);
    let q: Vec<[f64; 3]> = p.configurations.iter().map(|c| c.q).collect();
    let tcp: Vec<[f64; 3]> = p.configurations.iter().map(|c| c.tcp).collect();
    let phi: Vec<f64> = p.configurations.iter().map(|c| c.phi).collect();
    out.set_item("q", matrix(py, &q)?)?;
    out.set_item("tcp", matrix(py, &tcp)?)?;
    out.set_item("phi", phi.into_pyarray(py))?;
    out.set_item("observability", observability(py, &p.observability)?)?;
    out.set_item("candidates", p.candidates)?;
    Ok(out)
}

/// Adds the functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(calibrate, m)?)?;
    m.add_function(wrap_pyfunction!(plan_measurements, m)?)?;
    Ok(())
}
