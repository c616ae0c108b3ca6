//! `axisym.trajectory(...)`: the motion planner (`axisym::motion`) in one
//! call, NumPy in and out.

use crate::PyManipulator;
use axisym::motion::gcode::{self, GcodePath};
use axisym::motion::{plan, MotionLimits, Path, PlanOptions};
use numpy::{IntoPyArray, PyArray2, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pyo3::types::PyList;

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

fn rows<'py>(py: Python<'py>, v: Vec<[f64; 3]>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let n = v.len();
    let flat: Vec<f64> = v.into_iter().flatten().collect();
    flat.into_pyarray(py).reshape([n, 3])
}

/// Times a TCP path under the drives' limits and samples it at the servo
/// period (the library's ``motion`` module: TOPP-RA, a jerk pass with
/// ``jerk``, every sample a pose solved by the IK).
///
/// ``waypoints`` is an (n, 3) array of TCP positions (m), joined by the
/// natural cubic spline (chord-length parameter), or with ``blend`` (m) by
/// a polyline whose corners are rounded within that distance (0: stop at
/// each corner). The limits are per arm, in rad/s, rad/s², rad/s³ and N·m
/// (``velocity``, ``acceleration``, ``jerk``, ``torque``), and of the TCP
/// (``feed`` in m/s, ``tcp_acceleration`` in m/s²); any not given comes
/// from the robot file's ``[drives]``. With the robot file's ``[mass]``, the
/// samples carry the drive torques (``tau``) and ``torque`` limits them. ``grid`` is the number of
/// gridpoints (default: chosen from the path), ``max_condition`` the bound
/// on the IK Jacobian's condition number along the path.
///
/// Returns a dict of NumPy arrays, one row a sample: ``t`` (n,), ``s`` (n,),
/// ``tcp`` (n, 3), ``phi`` (n,), ``q``, ``qd``, ``qdd`` (n, 3), ``tau``
/// (n, 3, only with a mass model), and ``summary`` (a dict: ``duration``,
/// ``optimal_duration`` (the second-order optimum after the jerk pass
/// tightened the limits), ``second_order_optimum`` (of the limits as
/// given, plus any dwells), ``jerk_cost`` (``duration /
/// second_order_optimum - 1``, ``None`` without a jerk limit),
/// ``third_order_lower_bound`` (``None`` without), ``dwell_time``,
/// ``grid_points``, ``jerk_window``, ``time_stretch``, ``peaks`` with the
/// largest fraction of each limit, ``binding``).
/// Raises ``ValueError`` for bad input (naming the waypoint or the limit)
/// and for a path the robot cannot follow (saying where along it).
#[pyfunction]
#[pyo3(signature = (robot, waypoints, *, velocity = None, acceleration = None, jerk = None, torque = None, feed = None, tcp_acceleration = None, period = 1e-3, blend = None, grid = None, max_condition = 1e3))]
#[allow(clippy::too_many_arguments)]
pub fn trajectory<'py>(
    py: Python<'py>,
    robot: &PyManipulator,
    waypoints: &Bound<'py, PyAny>,
    velocity: Option<[f64; 3]>,
    acceleration: Option<[f64; 3]>,
    jerk: Option<[f64; 3]>,
    torque: Option<[f64; 3]>,
    feed: Option<f64>,
    tcp_acceleration: Option<f64>,
    period: f64,
    blend: Option<f64>,
    grid: Option<usize>,
    max_condition: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let (shape, values) = crate::float64(py, waypoints)?;
    let points: Vec<[f64; 3]> = match shape.as_slice() {
        [_, 3] => values.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
        _ => {
            return Err(PyValueError::new_err(format!(
                "`waypoints` must be an (n, 3) array; got shape {shape:?}"
            )))
        }
    };
    let limits = MotionLimits {
        velocity,
        acceleration,
        jerk,
        torque,
        feed,
        tcp_acceleration,
        position: None,
    };
    let options = PlanOptions {
        grid,
        period,
        max_condition,
        ..PlanOptions::default()
    };
    let path = match blend {
        None => Path::spline(&points),
        Some(tolerance) => Path::blended(&points, tolerance),
    }
    .map_err(value_error)?;
    timed(py, robot, &path, limits, options)
}

/// Times `path` under `limits` (those not given from the robot file's
/// `[drives]`) and returns the samples and the summary as a dict (the
/// GIL released while it plans).
fn timed<'py>(
    py: Python<'py>,
    robot: &PyManipulator,
    path: &Path,
    limits: MotionLimits,
    options: PlanOptions,
) -> PyResult<Bound<'py, PyDict>> {
    let m = &robot.inner;
    let limits = limits.or(&MotionLimits::from_drives(&m.spec().drives));
    let traj = py
        .detach(|| {
            // the robot's [mass] was validated with the robot file
            let dynamics = m
                .spec()
                .mass
                .as_ref()
                .and_then(|_| axisym::dynamics::Dynamics::new(m).ok());
            let inverse = dynamics
                .as_ref()
                .map(|d| d as &dyn axisym::motion::InverseDynamics);
            plan(m, path, &limits, &options, inverse)
        })
        .map_err(value_error)?;
    let s = &traj.samples;
    let d = PyDict::new(py);
    d.set_item(
        "t",
        s.iter().map(|x| x.t).collect::<Vec<_>>().into_pyarray(py),
    )?;
    d.set_item(
        "s",
        s.iter().map(|x| x.s).collect::<Vec<_>>().into_pyarray(py),
    )?;
    d.set_item("tcp", rows(py, s.iter().map(|x| x.tcp).collect())?)?;
    d.set_item(
        "phi",
        s.iter().map(|x| x.phi).collect::<Vec<_>>().into_pyarray(py),
    )?;
    d.set_item("q", rows(py, s.iter().map(|x| x.q).collect())?)?;
    d.set_item("qd", rows(py, s.iter().map(|x| x.qd).collect())?)?;
    d.set_item("qdd", rows(py, s.iter().map(|x| x.qdd).collect())?)?;
    if s.iter().all(|x| x.tau.is_some()) && !s.is_empty() {
        d.set_item(
            "tau",
            rows(py, s.iter().map(|x| x.tau.unwrap_or_default()).collect())?,
        )?;
    }
    let summary = PyDict::new(py);
    let sm = &traj.summary;
    summary.set_item("duration", sm.duration)?;
    summary.set_item("optimal_duration", sm.optimal_duration)?;
    summary.set_item("second_order_optimum", sm.second_order_optimum)?;
    summary.set_item("jerk_cost", sm.jerk_cost)?;
    summary.set_item("third_order_lower_bound", sm.third_order_lower_bound)?;
    summary.set_item("dwell_time", sm.dwell_time)?;
    summary.set_item("length", sm.length)?;
    summary.set_item("grid_points", sm.grid_points)?;
    summary.set_item("jerk_window", sm.jerk_window)?;
    summary.set_item("jerk_passes", sm.jerk_passes)?;
    summary.set_item("time_stretch", sm.time_stretch)?;
    let peaks = PyDict::new(py);
    peaks.set_item("velocity", sm.peaks.velocity.to_vec())?;
    peaks.set_item("acceleration", sm.peaks.acceleration.to_vec())?;
    peaks.set_item("jerk", sm.peaks.jerk.to_vec())?;
    peaks.set_item("torque", sm.peaks.torque.to_vec())?;
    peaks.set_item("feed", sm.peaks.feed)?;
    peaks.set_item("tcp_acceleration", sm.peaks.tcp_acceleration)?;
    summary.set_item("peaks", peaks)?;
    let binding: Vec<(f64, f64, String)> = sm
        .binding
        .iter()
        .map(|r| (r.from, r.to, r.binding.to_string()))
        .collect();
    summary.set_item("binding", binding)?;
    d.set_item("summary", summary)?;
    Ok(d)
}

/// Times a G-code program (LinuxCNC dialect, read by the library's
/// ``motion::gcode``, as ``axisym trajectory --gcode`` does): its
/// programmed feeds are TCP speed limits on their lines, corners are
/// blended within ``blend`` (m, default 0.5 mm, or the program's G64 P).
/// ``start`` is where the robot is when it begins (m, default home),
/// ``origin`` where the program's zero is in the robot's frame (m). The
/// limits are those of :func:`trajectory`.
///
/// Returns the dict of :func:`trajectory` (the same samples, bit for bit,
/// as the command line writes), with ``gcode``: a list, per line, of dicts
/// ``line``, ``code``, ``programmed_feed``, ``allowed_feed`` (m/s, the
/// largest TCP speed the joints' velocity limits allow all along the line),
/// ``limited_by_arm``, ``from`` and ``to`` (m of ``s``), ``dwell`` (the G4
/// seconds at rest after the line, or ``None``) and ``exact_stop`` (the
/// line in G61: at rest at its end). G4 dwells rest for their seconds and
/// G61 stops at the end of each move until G64. Raises
/// ``ValueError`` naming the line for a program it cannot read or time.
#[pyfunction]
#[pyo3(signature = (robot, program, *, start = None, origin = None, velocity = None, acceleration = None, jerk = None, torque = None, feed = None, tcp_acceleration = None, period = 1e-3, blend = None, grid = None, max_condition = 1e3))]
#[allow(clippy::too_many_arguments)]
pub fn trajectory_gcode<'py>(
    py: Python<'py>,
    robot: &PyManipulator,
    program: &str,
    start: Option<[f64; 3]>,
    origin: Option<[f64; 3]>,
    velocity: Option<[f64; 3]>,
    acceleration: Option<[f64; 3]>,
    jerk: Option<[f64; 3]>,
    torque: Option<[f64; 3]>,
    feed: Option<f64>,
    tcp_acceleration: Option<f64>,
    period: f64,
    blend: Option<f64>,
    grid: Option<usize>,
    max_condition: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let m = &robot.inner;
    let text = gcode::read(
        program,
        start.unwrap_or(m.home().tcp),
        origin.unwrap_or([0.0; 3]),
    )
    .map_err(value_error)?;
    let path = GcodePath::new(&text, blend.unwrap_or(gcode::DEFAULT_BLEND)).map_err(value_error)?;
    let limits = MotionLimits {
        velocity,
        acceleration,
        jerk,
        torque,
        feed,
        tcp_acceleration,
        position: None,
    };
    let options = PlanOptions {
        grid,
        period,
        max_condition,
        ..PlanOptions::default()
    };
    let d = timed(py, robot, &path.path, limits, options)?;
    let velocity = limits
        .or(&MotionLimits::from_drives(&m.spec().drives))
        .velocity;
    let lines = PyList::empty(py);
    for f in path.line_feeds(m, &text, velocity) {
        let line = PyDict::new(py);
        line.set_item("line", f.line)?;
        line.set_item("code", f.code)?;
        line.set_item("programmed_feed", f.programmed)?;
        line.set_item("allowed_feed", f.allowed)?;
        line.set_item("limited_by_arm", f.limiting_arm)?;
        line.set_item("from", f.from)?;
        line.set_item("to", f.to)?;
        line.set_item("dwell", f.dwell)?;
        line.set_item("exact_stop", f.exact_stop)?;
        lines.append(line)?;
    }
    d.set_item("gcode", lines)?;
    Ok(d)
}
