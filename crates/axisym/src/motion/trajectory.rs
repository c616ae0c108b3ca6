//! The timed trajectory: samples at the servo period, each a solved pose,
//! and the summary of the timing.

use super::binding::Binding;
use alloc::vec::Vec;

/// One output sample: a pose solved by the IK, and its time derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time (s), a whole number of periods.
    pub t: f64,
    /// The path parameter (m).
    pub s: f64,
    /// `ṡ` (m/s).
    pub sd: f64,
    /// `s̈` (m/s²).
    pub sdd: f64,
    /// The TCP on the path (m).
    pub tcp: [f64; 3],
    /// The TCP's velocity `ṗ = p' ṡ` (m/s).
    pub tcp_velocity: [f64; 3],
    /// The TCP's acceleration `p̈ = p' s̈ + p'' ṡ²` (m/s²).
    pub tcp_acceleration: [f64; 3],
    /// The yaw φ (rad).
    pub phi: f64,
    /// Joint readings (rad), from the IK: the pose closes every link.
    pub q: [f64; 3],
    /// `q̇ = q' ṡ` (rad/s).
    pub qd: [f64; 3],
    /// `q̈ = q' s̈ + q'' ṡ²` (rad/s²).
    pub qdd: [f64; 3],
    /// Drive torques (N·m) when the robot has a mass model.
    pub tau: Option<[f64; 3]>,
}

/// The largest fraction of each limit reached on the samples (0 where the
/// limit is not set). Velocity and acceleration from the samples' `qd`,
/// `qdd` and from finite differences of `q` at the period (the larger);
/// jerk from differences of `qdd`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Peaks {
    /// `max |q̇_k| / v_k`.
    pub velocity: [f64; 3],
    /// `max |q̈_k| / a_k`.
    pub acceleration: [f64; 3],
    /// `max |q⃛_k| / j_k`.
    pub jerk: [f64; 3],
    /// `max |τ_k| / τ_k,max`.
    pub torque: [f64; 3],
    /// `max |ṗ| / feed`.
    pub feed: f64,
    /// `max |p̈| / tcp_acceleration`.
    pub tcp_acceleration: f64,
}

impl Peaks {
    /// The largest fraction over every limit.
    pub fn max(&self) -> f64 {
        self.velocity
            .iter()
            .chain(&self.acceleration)
            .chain(&self.jerk)
            .chain(&self.torque)
            .chain([&self.feed, &self.tcp_acceleration])
            .fold(0.0_f64, |m, v| m.max(*v))
    }
}

/// A stretch of the path and the limit that binds the time-optimal timing
/// there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BindingRun {
    /// Start (m of s).
    pub from: f64,
    /// End (m of s).
    pub to: f64,
    /// What binds.
    pub binding: Binding,
}

/// What the timing found.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// The trajectory's duration (s): a whole number of periods.
    pub duration: f64,
    /// The time-optimal (second-order) duration of the motion under the
    /// limits as the timing ended up using them: with jerk limits, after
    /// the jerk passes tightened them locally (so not the cost of the jerk
    /// limit; see [`Summary::second_order_optimum`]); before the jerk
    /// smoothing's window, the rounding to the period, and the dwells (s).
    pub optimal_duration: f64,
    /// The second-order time-optimal duration under the limits as given
    /// (velocity, acceleration, TCP, torque; the first TOPP-RA timing of
    /// each stretch, before any jerk smoothing or tightening), plus the
    /// dwells (s): what the trajectory would last without a jerk limit,
    /// before the rounding to the period.
    pub second_order_optimum: f64,
    /// With jerk limits, what they cost: `duration / second_order_optimum
    /// − 1` (0.59 for +59 %); `None` without.
    pub jerk_cost: Option<f64>,
    /// With jerk limits, a lower bound of the third-order (jerk-limited)
    /// time-optimal duration (s): per stretch between stops, the larger of
    /// its second-order optimum and the time each joint needs to move its
    /// net displacement from rest to rest under its own velocity,
    /// acceleration and jerk limits (the 7-segment profile), summed, plus
    /// the dwells. `None` without jerk limits.
    pub third_order_lower_bound: Option<f64>,
    /// The time at rest at the path's dwells ([`super::Path::dwells`]),
    /// within [`Summary::duration`] (s).
    pub dwell_time: f64,
    /// The path's length (m of s).
    pub length: f64,
    /// Gridpoints of the timing.
    pub grid_points: usize,
    /// The smoothing window of the jerk pass (s; 0 without jerk limits).
    pub jerk_window: f64,
    /// Jerk passes run (0 without jerk limits).
    pub jerk_passes: usize,
    /// The uniform time stretch of the motion applied last (≥ 1: rounding
    /// to the period, and whatever the checks on the samples asked for;
    /// the dwells are not stretched).
    pub time_stretch: f64,
    /// The limit that binds, stretch by stretch along the path.
    pub binding: Vec<BindingRun>,
    /// The largest fraction of each limit on the samples.
    pub peaks: Peaks,
    /// Along the grid: `(s, ṡ_max, ṡ_opt)`: the path-speed bound of the
    /// velocity and feed limits (m/s, infinite where there is none) and the
    /// time-optimal path speed under all the limits, before the jerk pass
    /// and the final stretch.
    pub speed_curve: Vec<[f64; 3]>,
}

/// A timed trajectory: samples from rest at the start to rest at the end.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// The samples, one a period, the first at t = 0 and the last at
    /// [`Summary::duration`].
    pub samples: Vec<Sample>,
    /// The summary.
    pub summary: Summary,
}
