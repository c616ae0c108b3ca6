//! Motion: how fast the robot can follow a TCP path under its drives'
//! limits. Time-optimal timing (TOPP-RA) with joint velocity, acceleration,
//! torque and TCP limits, a jerk-limited pass, and samples at the servo
//! period, each a solved pose.
//!
//! | module | what |
//! |---|---|
//! | [`Path`] (`path`) | the TCP path from waypoints: natural cubic spline, or polyline with quintic corner blends; exact `p'`, `p''` |
//! | `joint_path` | the IK on a grid of `s` with the exact `q'`, `q''` of [`crate::analysis::path_derivatives()`]; refused where out of reach, near a singularity, or jumping branch |
//! | `lp` | the 2-variable LPs, by Fourier–Motzkin elimination |
//! | `topp` | TOPP-RA: controllable sets backward, greedy forward |
//! | `time_law` | `s(t)`: piecewise quadratic, smoothed, stretched |
//! | `jerk_pass` | the jerk pass: the smoothed law sampled, the limits tightened where it exceeds one |
//! | `jerk_scale` | the accelerations the jerk-limited timing starts from: scaled down where the smoothing window, not the path, would cost the time |
//! | `jerk_timing` | one stretch's jerk-limited timing: smoothed, then the jerk passes (widening the window first for the spanning candidate) |
//! | `jerk_bound` | the 7-segment rest-to-rest minimum time of one joint: the third-order optimum's lower bound, and the duration bounded before the jerk passes |
//! | `dwell` | the rests of the path's dwells between the stretches |
//! | `check` | the samples against every limit: the peaks, and the stretch they need |
//! | [`plan()`] (`plan`) | the whole: timing, jerk passes, sampling, checks; [`plan_with_progress()`] reports [`Progress`] (`progress`) |
//! | [`MotionLimits`], [`PlanOptions`] (`limits`) | what must hold, and how |
//! | [`Trajectory`] (`trajectory`) | the samples and the summary |
//! | `position` | the arms' ranges of travel, checked on the grid and on the samples |
//! | [`controller`] | for a Cartesian planner (LinuxCNC): TCP limits that keep the joints within theirs over a work volume, and the G-code post-processor |
//! | [`gcode`] | G-code programs: the reader, and a program as the path the timing takes |
//! | `torque` | the mass model's inverse dynamics ([`crate::dynamics::Dynamics`]) as the timing's [`InverseDynamics`] |
//!
//! ```
//! use axisym::motion::{plan, MotionLimits, Path, PlanOptions};
//! let m = axisym::presets::get("tau-quadrilateral").unwrap();
//! let path = Path::blended(&[[1.0, -0.3, 0.0], [1.4, -0.3, 0.0], [1.4, 0.3, 0.0]], 5e-3)?;
//! let limits = MotionLimits {
//!     velocity: Some([3.0; 3]),
//!     acceleration: Some([30.0; 3]),
//!     jerk: Some([600.0; 3]),
//!     ..Default::default()
//! };
//! let traj = plan(&m, &path, &limits, &PlanOptions::default(), None)?;
//! assert!(traj.summary.duration >= traj.summary.optimal_duration);
//! assert!(traj.summary.peaks.max() <= 1.0 + 1e-3);
//! # Ok::<(), axisym::motion::MotionError>(())
//! ```

// Per-arm loops index several arrays (limits, q', q'') with one k.
#![allow(clippy::needless_range_loop)]

mod binding;
mod check;
pub mod controller;
mod dwell;
mod error;
pub mod gcode;
mod jerk_bound;
mod jerk_pass;
mod jerk_scale;
mod jerk_timing;
mod joint_path;
mod limits;
mod lp;
mod path;
mod plan;
mod position;
mod progress;
mod time_law;
mod topp;
mod torque;
mod trajectory;

pub use binding::Binding;
pub use error::MotionError;
pub use limits::{MotionLimits, PlanOptions, GRID_RANGE, MAX_SAMPLES, MIN_LIMIT};
pub use path::{Path, PathPoint};
pub use plan::{plan, plan_with_progress, InverseDynamics};
pub use progress::Progress;
pub use trajectory::{BindingRun, Peaks, Sample, Summary, Trajectory};
