//! The limits a timing must hold, and the planner's options.

use super::error::MotionError;
use crate::model::drives::Drives;

/// The limits of a timing: per arm (joint readings' sense) and of the TCP.
///
/// A speed limit (`velocity` or `feed`) and an acceleration limit
/// (`acceleration`, `tcp_acceleration` or `torque`) are required; `jerk`
/// needs `acceleration`.
///
/// ```
/// use axisym::motion::MotionLimits;
/// let drives = axisym::Drives { velocity: Some([3.0; 3]), ..Default::default() };
/// let limits = MotionLimits { acceleration: Some([20.0; 3]), ..MotionLimits::from_drives(&drives) };
/// assert!(limits.validate().is_ok());
/// assert!(MotionLimits::default().validate().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MotionLimits {
    /// `|q̇_k| ≤ velocity[k]` (rad/s).
    pub velocity: Option<[f64; 3]>,
    /// `|q̈_k| ≤ acceleration[k]` (rad/s²).
    pub acceleration: Option<[f64; 3]>,
    /// `|q⃛_k| ≤ jerk[k]` (rad/s³).
    pub jerk: Option<[f64; 3]>,
    /// `|τ_k| ≤ torque[k]` (N·m); needs a mass model.
    pub torque: Option<[f64; 3]>,
    /// TCP speed `|ṗ| ≤ feed` (m/s).
    pub feed: Option<f64>,
    /// TCP acceleration `|p̈| ≤ tcp_acceleration` (m/s²).
    pub tcp_acceleration: Option<f64>,
    /// `position[k][0] ≤ q_k ≤ position[k][1]` (rad): the arms' ranges of
    /// travel; a path that leaves them is refused
    /// ([`MotionError::PositionLimit`]).
    pub position: Option<[[f64; 2]; 3]>,
}

impl MotionLimits {
    /// The per-arm limits of a robot file's `[drives]`, no TCP limits.
    pub fn from_drives(drives: &Drives) -> Self {
        MotionLimits {
            velocity: drives.velocity,
            acceleration: drives.acceleration,
            jerk: drives.jerk,
            torque: drives.torque,
            feed: None,
            tcp_acceleration: None,
            position: drives.position,
        }
    }

    /// These limits, each one not given taken from `fallback` (the flags
    /// over the robot file's `[drives]`, for example).
    ///
    /// ```
    /// use axisym::motion::MotionLimits;
    /// let flags = MotionLimits { velocity: Some([1.0; 3]), ..Default::default() };
    /// let file = MotionLimits { velocity: Some([2.0; 3]), acceleration: Some([9.0; 3]), ..Default::default() };
    /// let both = flags.or(&file);
    /// assert_eq!((both.velocity, both.acceleration), (Some([1.0; 3]), Some([9.0; 3])));
    /// ```
    pub fn or(&self, fallback: &MotionLimits) -> MotionLimits {
        MotionLimits {
            velocity: self.velocity.or(fallback.velocity),
            acceleration: self.acceleration.or(fallback.acceleration),
            jerk: self.jerk.or(fallback.jerk),
            torque: self.torque.or(fallback.torque),
            feed: self.feed.or(fallback.feed),
            tcp_acceleration: self.tcp_acceleration.or(fallback.tcp_acceleration),
            position: self.position.or(fallback.position),
        }
    }

    /// The TCP speed limit where the path has its own (`path_feed`): the
    /// smaller of the two.
    pub(crate) fn feed_with(&self, path_feed: Option<f64>) -> Option<f64> {
        match (self.feed, path_feed) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    /// Checks every given limit and that the timing is bounded.
    ///
    /// # Errors
    ///
    /// [`MotionError::InvalidLimit`] naming the field and arm,
    /// [`MotionError::MissingLimit`].
    pub fn validate(&self) -> Result<(), MotionError> {
        let arms = [
            ("velocity", self.velocity),
            ("acceleration", self.acceleration),
            ("jerk", self.jerk),
            ("torque", self.torque),
        ];
        for (field, values) in arms {
            for (k, value) in values.iter().flatten().enumerate() {
                if !(value.is_finite() && *value > 0.0) {
                    return Err(MotionError::InvalidLimit {
                        field,
                        arm: Some(k + 1),
                        value: *value,
                    });
                }
                if *value < MIN_LIMIT {
                    return Err(MotionError::LimitTooSmall {
                        field,
                        arm: Some(k + 1),
                        value: *value,
                        min: MIN_LIMIT,
                    });
                }
            }
        }
        for (field, value) in [
            ("feed", self.feed),
            ("tcp_acceleration", self.tcp_acceleration),
        ] {
            if let Some(value) = value {
                if !(value.is_finite() && value > 0.0) {
                    return Err(MotionError::InvalidLimit {
                        field,
                        arm: None,
                        value,
                    });
                }
                if value < MIN_LIMIT {
                    return Err(MotionError::LimitTooSmall {
                        field,
                        arm: None,
                        value,
                        min: MIN_LIMIT,
                    });
                }
            }
        }
        for (k, [min, max]) in self.position.iter().flatten().enumerate() {
            if !(min.is_finite() && max.is_finite() && min < max) {
                return Err(MotionError::InvalidLimit {
                    field: "position",
                    arm: Some(k + 1),
                    value: if min.is_finite() { *max } else { *min },
                });
            }
        }
        if self.velocity.is_none() && self.feed.is_none() {
            return Err(MotionError::MissingLimit {
                what: "speed limit (joint velocity or TCP feed)",
            });
        }
        if self.acceleration.is_none() && self.tcp_acceleration.is_none() && self.torque.is_none() {
            return Err(MotionError::MissingLimit {
                what: "acceleration limit (joint acceleration, TCP acceleration or torque)",
            });
        }
        if self.jerk.is_some() && self.acceleration.is_none() {
            return Err(MotionError::MissingLimit {
                what: "joint acceleration limit to go with the jerk limit",
            });
        }
        Ok(())
    }
}

/// The smallest limit of any kind the timing takes (in the limit's units:
/// rad/s, rad/s², rad/s³, N·m, m/s, m/s²). A smaller one is refused
/// ([`MotionError::LimitTooSmall`]): the squared path speeds it allows
/// underflow, and a trajectory under it would last beyond
/// [`MAX_SAMPLES`] periods on any path a robot makes.
pub const MIN_LIMIT: f64 = 1e-9;

/// How the planner works: grid, servo period, singularity bound.
///
/// ```
/// let o = axisym::motion::PlanOptions::default();
/// assert_eq!(o.period, 1e-3);
/// assert!(o.grid.is_none());
/// assert_eq!(o.max_samples, axisym::motion::MAX_SAMPLES);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanOptions {
    /// Gridpoints of the timing over the whole path (`None`: chosen from the
    /// path's curvature and the joint path, see the module docs).
    pub grid: Option<usize>,
    /// The servo period (s) the output is sampled at.
    pub period: f64,
    /// Largest condition number of the IK Jacobian along the path (the bound
    /// `‖J‖_F ‖J⁻¹‖_F`); a path that comes closer to a singularity is
    /// refused.
    pub max_condition: f64,
    /// Most output samples (the duration over the period), 1 to
    /// [`MAX_SAMPLES`]: a longer trajectory is refused
    /// ([`MotionError::TooManySamples`]) before a sample is solved. A
    /// server answering strangers sets it lower than the default
    /// [`MAX_SAMPLES`], to bound the memory of one answer.
    pub max_samples: usize,
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            grid: None,
            period: 1e-3,
            max_condition: 1e3,
            max_samples: MAX_SAMPLES,
        }
    }
}

/// Fewest and most gridpoints a timing takes.
pub const GRID_RANGE: (usize, usize) = (16, 200_000);

/// Most output samples (the duration over the period) a trajectory may
/// have: 10⁷, 2.8 hours at 1 ms.
pub const MAX_SAMPLES: usize = 10_000_000;

impl PlanOptions {
    /// Checks the options.
    ///
    /// # Errors
    ///
    /// [`MotionError::InvalidOption`], [`MotionError::GridSize`].
    pub fn validate(&self) -> Result<(), MotionError> {
        if !(self.period.is_finite() && self.period > 0.0 && self.period <= 1.0) {
            return Err(MotionError::InvalidOption {
                option: "period",
                value: self.period,
                rule: "a time in (0, 1] s",
            });
        }
        if !(self.max_condition >= 1.0) {
            return Err(MotionError::InvalidOption {
                option: "max_condition",
                value: self.max_condition,
                rule: "a number ≥ 1",
            });
        }
        if !(1..=MAX_SAMPLES).contains(&self.max_samples) {
            return Err(MotionError::InvalidOption {
                option: "max_samples",
                value: self.max_samples as f64,
                rule: "a count from 1 to MAX_SAMPLES (10⁷)",
            });
        }
        if let Some(n) = self.grid {
            if !(GRID_RANGE.0..=GRID_RANGE.1).contains(&n) {
                return Err(MotionError::GridSize {
                    requested: n,
                    min: GRID_RANGE.0,
                    max: GRID_RANGE.1,
                });
            }
        }
        Ok(())
    }
}
