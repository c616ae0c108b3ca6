//! `POST /api/program`: a G-code program timed on the current robot, as
//! `axisym trajectory --gcode` times it: the same reader
//! (`axisym::motion::gcode`), the same limits (the robot file's
//! `[drives]`), the same planner and period, so the same samples bit for
//! bit; with each line's programmed feed, the feed the joints allow on it
//! and the arm that sets it.
//!
//! The body is JSON, `{"program": "G21 G90 …", "velocity": [3, 3, 3],
//! "acceleration": [30, 30, 30], "blend": 0.0005, "period": 0.001, "start":
//! [x, y, z], "origin": [x, y, z]}`: all but `program` optional, in metres,
//! seconds and radians (`blend` as the command line's `--blend`, default
//! 0.5 mm or the program's `G64 P`; `start` default home). The limits are
//! those of `axisym trajectory`'s flags (`velocity`, `acceleration`,
//! `jerk` per arm in rad/s, rad/s², rad/s³; `torque` in N·m; `feed` in m/s
//! and `tcp_acceleration` in m/s²), each not given taken from the robot
//! file's `[drives]`. An answer holds at most [`MAX_PROGRAM_SAMPLES`]
//! samples: a longer one is refused before a sample is solved (give a
//! longer `period`).

use crate::error::ApiError;
use crate::params::MAX_MAGNITUDE;
use crate::robot::Robot;
use axisym::motion::gcode::{self, GcodePath};
use axisym::motion::{self, MotionError, MotionLimits, PlanOptions};
use serde::{Deserialize, Serialize};

/// The most samples of one answer: 100 s of motion at 1 ms (about 30 MB of
/// JSON).
pub const MAX_PROGRAM_SAMPLES: usize = 100_000;

/// The request's body.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProgramRequest {
    /// The program's text (LinuxCNC's dialect, as `axisym trajectory
    /// --gcode` reads it).
    pub program: String,
    /// The joints' velocity limits (rad/s), default the robot file's.
    pub velocity: Option<[f64; 3]>,
    /// The joints' acceleration limits (rad/s²), default the robot file's.
    pub acceleration: Option<[f64; 3]>,
    /// The joints' jerk limits (rad/s³), default the robot file's (none:
    /// the time-optimal timing).
    pub jerk: Option<[f64; 3]>,
    /// The drives' torque limits (N·m; with a mass model).
    pub torque: Option<[f64; 3]>,
    /// The TCP's speed limit (m/s) besides the programmed feeds.
    pub feed: Option<f64>,
    /// The TCP's acceleration limit (m/s²).
    pub tcp_acceleration: Option<f64>,
    /// The corners' blend tolerance (m); default 0.5 mm, or the program's
    /// `G64 P`.
    pub blend: Option<f64>,
    /// The servo period of the samples (s), default 1 ms.
    pub period: Option<f64>,
    /// Where the robot is when the program begins (m, robot frame),
    /// default home.
    pub start: Option<[f64; 3]>,
    /// Where the program's zero is in the robot frame (m), default the
    /// robot's origin.
    pub origin: Option<[f64; 3]>,
}

/// One line of the program that moves: what it asks and what the joints
/// allow.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProgramLine {
    /// The source line (from 1).
    pub line: usize,
    /// Its motion code (`G0`, `G1`, `G2`, `G3`).
    pub code: &'static str,
    /// The programmed feed (m/s); none for a rapid.
    pub programmed_feed: Option<f64>,
    /// The largest TCP speed (m/s) that the joints' velocity limits allow
    /// all along the line.
    pub allowed_feed: Option<f64>,
    /// The arm (from 1) whose velocity limit sets `allowed_feed`.
    pub limited_by_arm: Option<usize>,
    /// Where the line's motion starts and ends along the path (m of `s`).
    pub from: f64,
    /// … and ends.
    pub to: f64,
    /// The dwell (G4 P…, s) right after the line, at rest at its end.
    pub dwell: Option<f64>,
    /// Whether the line was programmed in exact stop (G61): at rest at its
    /// end.
    pub exact_stop: bool,
}

/// A program timed: the samples (one entry per sample in each array) and
/// the lines.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProgramTiming {
    /// The program's moves.
    pub moves: usize,
    /// The length of its path (m).
    pub length: f64,
    /// The trajectory's duration (s).
    pub duration: f64,
    /// The second-order time-optimal duration of the limits as given (no
    /// jerk limit), with the dwells (s).
    pub second_order_optimum: f64,
    /// With jerk limits, what they cost: `duration / second_order_optimum
    /// − 1`.
    pub jerk_cost: Option<f64>,
    /// With jerk limits, a lower bound on the third-order optimum (s).
    pub third_order_lower_bound: Option<f64>,
    /// The time at rest at the program's dwells (s).
    pub dwell_time: f64,
    /// The second-order optimum after the jerk passes tightened the limits
    /// (s), the library's `Summary::optimal_duration`.
    pub optimal_duration: f64,
    /// The period of the samples (s).
    pub period: f64,
    /// The joints' velocity limits (rad/s) the lines' allowed feeds are of.
    pub velocity_limit: Option<[f64; 3]>,
    /// Time (s).
    pub t: Vec<f64>,
    /// Arc length along the path (m).
    pub s: Vec<f64>,
    /// The TCP (m).
    pub tcp: Vec<[f64; 3]>,
    /// The yaw φ (rad).
    pub phi: Vec<f64>,
    /// The readings (rad).
    pub q: Vec<[f64; 3]>,
    /// Their rates (rad/s).
    pub qd: Vec<[f64; 3]>,
    /// Per line that moves.
    pub lines: Vec<ProgramLine>,
    /// Which limit binds along the path: `[from, to, what]` (m of `s`).
    pub binding: Vec<(f64, f64, String)>,
}

/// The largest blend tolerance taken (m): beyond it a corner is not a
/// corner of any program a robot of this size runs.
const MAX_BLEND: f64 = 1.0;

/// Reads the request's body.
///
/// # Errors
///
/// [`ApiError::BadRequest`] for JSON that is not a [`ProgramRequest`].
pub fn request(text: &str) -> Result<ProgramRequest, ApiError> {
    serde_json::from_str(text)
        .map_err(|e| ApiError::BadRequest(format!("bad JSON for a program: {e}")))
}

/// Times the program on `robot`.
///
/// # Errors
///
/// [`ApiError::BadParameter`] for a blend, period, start or origin out of
/// range; [`ApiError::Program`] for a program the reader refuses (naming
/// its line), a path the robot cannot follow (saying where), or a
/// trajectory of more than [`MAX_PROGRAM_SAMPLES`] samples.
pub fn time(robot: &Robot, request: &ProgramRequest) -> Result<ProgramTiming, ApiError> {
    let m = &robot.manipulator;
    let blend = request.blend.unwrap_or(gcode::DEFAULT_BLEND);
    if !(blend.is_finite() && (0.0..=MAX_BLEND).contains(&blend)) {
        return Err(ApiError::parameter(
            "blend",
            format!("{blend} m: a tolerance from 0 to {MAX_BLEND} m"),
        ));
    }
    for (name, point) in [("start", request.start), ("origin", request.origin)] {
        if let Some(p) = point {
            if !p.iter().all(|v| v.is_finite() && v.abs() <= MAX_MAGNITUDE) {
                return Err(ApiError::parameter(
                    name,
                    format!("{p:?}: each coordinate a finite number of at most {MAX_MAGNITUDE} m"),
                ));
            }
        }
    }
    let program_error = |e: &dyn std::fmt::Display| ApiError::Program(format!("the program, {e}"));
    let program = gcode::read(
        &request.program,
        request.start.unwrap_or(m.home().tcp),
        request.origin.unwrap_or([0.0; 3]),
    )
    .map_err(|e| program_error(&e))?;
    let path = GcodePath::new(&program, blend).map_err(|e| program_error(&e))?;
    let asked = MotionLimits {
        velocity: request.velocity,
        acceleration: request.acceleration,
        jerk: request.jerk,
        torque: request.torque,
        feed: request.feed,
        tcp_acceleration: request.tcp_acceleration,
        position: None,
    };
    let limits = asked.or(&MotionLimits::from_drives(&m.spec().drives));
    let options = PlanOptions {
        period: request.period.unwrap_or(PlanOptions::default().period),
        max_samples: MAX_PROGRAM_SAMPLES,
        ..PlanOptions::default()
    };
    // with a mass model: the torques computed and limited, as on the
    // command line
    let dynamics = match m.spec().mass {
        Some(_) => Some(
            axisym::dynamics::Dynamics::new(m)
                .map_err(|e| ApiError::Program(format!("the robot's mass model: {e}")))?,
        ),
        None => None,
    };
    let inverse = dynamics.as_ref().map(|d| d as &dyn motion::InverseDynamics);
    let traj = motion::plan(m, &path.path, &limits, &options, inverse).map_err(|e| match e {
        MotionError::InvalidOption {
            option: "period", ..
        } => ApiError::parameter("period", e.to_string()),
        MotionError::TooManySamples { .. } => ApiError::Program(format!(
            "{e}: the explorer answers at most {MAX_PROGRAM_SAMPLES} samples; give a longer period, \
             or time the program with `axisym trajectory --gcode`"
        )),
        MotionError::MissingLimit { .. } => ApiError::Program(format!(
            "{e}: give the velocity and acceleration limits, or a robot file with [drives]"
        )),
        MotionError::InvalidLimit { .. } | MotionError::LimitTooSmall { .. } => {
            ApiError::BadRequest(e.to_string())
        }
        e => program_error(&e),
    })?;
    let lines = path
        .line_feeds(m, &program, limits.velocity)
        .into_iter()
        .map(|f| ProgramLine {
            line: f.line,
            code: f.code,
            programmed_feed: f.programmed,
            allowed_feed: f.allowed,
            limited_by_arm: f.limiting_arm,
            from: f.from,
            to: f.to,
            dwell: f.dwell,
            exact_stop: f.exact_stop,
        })
        .collect();
    let samples = &traj.samples;
    Ok(ProgramTiming {
        moves: program.moves.len(),
        length: program.length(),
        duration: traj.summary.duration,
        second_order_optimum: traj.summary.second_order_optimum,
        jerk_cost: traj.summary.jerk_cost,
        third_order_lower_bound: traj.summary.third_order_lower_bound,
        dwell_time: traj.summary.dwell_time,
        optimal_duration: traj.summary.optimal_duration,
        period: options.period,
        velocity_limit: limits.velocity,
        t: samples.iter().map(|x| x.t).collect(),
        s: samples.iter().map(|x| x.s).collect(),
        tcp: samples.iter().map(|x| x.tcp).collect(),
        phi: samples.iter().map(|x| x.phi).collect(),
        q: samples.iter().map(|x| x.q).collect(),
        qd: samples.iter().map(|x| x.qd).collect(),
        lines,
        binding: traj
            .summary
            .binding
            .iter()
            .map(|b| (b.from, b.to, b.binding.to_string()))
            .collect(),
    })
}
