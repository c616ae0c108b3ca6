//! Motion: how fast the robot can follow a TCP path under its drives'
//! limits. Time-optimal timing (TOPP-RA) with joint velocity, acceleration,
//! torque and TCP limits, a jerk-limited pass, and samples at the servo
//! period, each a solved pose.
//!
//! | module | what |
//! |---|---|
//! | [`Path`] (`path`) | the TCP path from waypoints: natural cubic spline, or polyline with quintic corner blends; exact `p'`, `p''` |
//! | `joint_path` | the IK on a grid of `s` with the exact `q'`, `q''` of [`crate::analysis::path_derivatives`]; refused where out of reach, near a singularity, or jumping branch |
//! | `lp` | the 2-variable LPs, by Fourier–Motzkin elimination |
//! | `topp` | TOPP-RA: controllable sets backward, greedy forward |
//! | `time_law` | `s(t)`: piecewise quadratic, smoothed, stretched |
//! | [`plan()`] (`plan`) | the whole: timing, jerk passes, sampling, checks |
//! | [`MotionLimits`], [`PlanOptions`] (`limits`) | what must hold, and how |
//! | [`Trajectory`] (`trajectory`) | the samples and the summary |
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

mod error;
mod joint_path;
mod limits;
mod lp;
mod path;
mod plan;
mod time_law;
mod topp;
mod trajectory;

pub use error::MotionError;
pub use limits::{MotionLimits, PlanOptions, GRID_RANGE, MAX_SAMPLES};
pub use path::{Path, PathPoint};
pub use plan::{plan, InverseDynamics};
pub use trajectory::{BindingRun, Peaks, Sample, Summary, Trajectory};

/// What limits the timing on a stretch of the path (arms from 0 inside,
/// shown from 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Binding {
    /// The velocity limit of an arm.
    Velocity(u8),
    /// The acceleration limit of an arm.
    Acceleration(u8),
    /// The jerk limit of an arm.
    Jerk(u8),
    /// The torque limit of an arm.
    Torque(u8),
    /// The TCP speed limit.
    Feed,
    /// The TCP acceleration limit.
    TcpAcceleration,
    /// Braking for what comes later (the controllable set's edge).
    Braking,
}

impl core::fmt::Display for Binding {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Binding::Velocity(k) => write!(f, "velocity of arm {}", k + 1),
            Binding::Acceleration(k) => write!(f, "acceleration of arm {}", k + 1),
            Binding::Jerk(k) => write!(f, "jerk of arm {}", k + 1),
            Binding::Torque(k) => write!(f, "torque of arm {}", k + 1),
            Binding::Feed => f.write_str("TCP feed"),
            Binding::TcpAcceleration => f.write_str("TCP acceleration"),
            Binding::Braking => f.write_str("braking ahead"),
        }
    }
}
