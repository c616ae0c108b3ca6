//! Why a path could not be timed: bad input (the caller's to fix), or a path
//! the robot cannot follow (with where along it, and why).

use crate::analysis::AnalysisError;
use crate::model::error::IkError;
use thiserror::Error;

/// Why a path could not be timed. Rows count the waypoints from 1; `s` is
/// the path parameter (m) where the problem starts.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum MotionError {
    /// Fewer than two waypoints.
    #[error("a path needs at least two waypoints, this one has {found}")]
    TooFewWaypoints {
        /// How many were given.
        found: usize,
    },
    /// A waypoint is NaN or infinite.
    #[error("waypoint {row}: not a finite position")]
    NonFiniteWaypoint {
        /// The waypoint (from 1).
        row: usize,
    },
    /// A waypoint repeats the one before it.
    #[error("waypoint {row} repeats waypoint {} (no segment between them)", row - 1)]
    DuplicateWaypoint {
        /// The repeated waypoint (from 1).
        row: usize,
    },
    /// An option is out of its range.
    #[error("`{option}` = {value}: must be {rule}")]
    InvalidOption {
        /// The option's name.
        option: &'static str,
        /// The value given.
        value: f64,
        /// What it must be.
        rule: &'static str,
    },
    /// A limit is not a positive finite number.
    #[error("{field}{arm}: must be a positive finite number, it is {value}", arm = match arm { Some(a) => alloc::format!(" of arm {a}"), None => alloc::string::String::new() })]
    InvalidLimit {
        /// `velocity`, `acceleration`, `jerk`, `torque`, `feed` or
        /// `tcp_acceleration`.
        field: &'static str,
        /// The arm (from 1), for a per-arm limit.
        arm: Option<usize>,
        /// The value given.
        value: f64,
    },
    /// A limit is positive but too small to time with ([`super::MIN_LIMIT`]):
    /// the squared path speeds it allows underflow, and the trajectory
    /// would take ages.
    #[error("{field}{arm} = {value:e}: too small to time with (at least {min:e} in its units, m, rad, s, N·m)", arm = match arm { Some(a) => alloc::format!(" of arm {a}"), None => alloc::string::String::new() })]
    LimitTooSmall {
        /// As [`MotionError::InvalidLimit`]'s.
        field: &'static str,
        /// The arm (from 1), for a per-arm limit.
        arm: Option<usize>,
        /// The value given.
        value: f64,
        /// The smallest accepted.
        min: f64,
    },
    /// A drive cannot hold the pose at rest where the path starts or ends:
    /// its torque limit is below the holding (gravity) torque there.
    #[error("drive {drive} cannot hold the pose at s = {s:.6} m: the holding torque there is {torque:.4} N·m, its torque limit {limit:.4} N·m")]
    HoldingTorque {
        /// Where along the path (m): an end, where it is at rest.
        s: f64,
        /// The drive (arm, from 1).
        drive: usize,
        /// The holding torque there (N·m, signed).
        torque: f64,
        /// The drive's torque limit (N·m).
        limit: f64,
    },
    /// A waypoint is finite but beyond 1e6 m, the largest length a robot
    /// file may give: its squares would swamp the path (and overflow).
    #[error("waypoint {row}: {value:e} m is out of range (every coordinate within ±{max:e} m)")]
    WaypointOutOfRange {
        /// The waypoint (from 1).
        row: usize,
        /// The coordinate given (m).
        value: f64,
        /// The bound (m).
        max: f64,
    },
    /// A kind of limit the timing needs is missing: without it the path
    /// could be followed infinitely fast.
    #[error("no {what} is given (robot file [drives] or the command line): the timing would be unbounded")]
    MissingLimit {
        /// What is missing.
        what: &'static str,
    },
    /// A torque limit is given but the robot has no mass model.
    #[error("a torque limit needs a mass model ([mass] in the robot file)")]
    NoMassModel,
    /// The grid asked for is too large (or too small) for the path.
    #[error("a grid of {requested} points: must be between {min} and {max}")]
    GridSize {
        /// The size asked for.
        requested: usize,
        /// The smallest allowed.
        min: usize,
        /// The largest allowed.
        max: usize,
    },
    /// The path leaves the workspace.
    #[error("the path leaves the workspace at s = {s:.6} m (TCP [{:.6}, {:.6}, {:.6}]): {reason}", tcp[0], tcp[1], tcp[2])]
    Unreachable {
        /// Where along the path (m).
        s: f64,
        /// The TCP there (m).
        tcp: [f64; 3],
        /// Why the IK failed.
        reason: IkError,
    },
    /// The path comes too close to a singularity.
    #[error("the path meets a singularity at s = {s:.6} m: condition number {condition:.3e} above the bound {bound:.3e}")]
    Singular {
        /// Where along the path (m).
        s: f64,
        /// The condition number there (bound of `‖J‖_F ‖J⁻¹‖_F`; infinite
        /// when the Jacobian does not exist).
        condition: f64,
        /// The bound.
        bound: f64,
    },
    /// The joint derivatives along the path do not exist there.
    #[error("the path meets a singularity at s = {s:.6} m: {reason}")]
    NoDerivative {
        /// Where along the path (m).
        s: f64,
        /// What the analysis found.
        reason: AnalysisError,
    },
    /// The IK along the path jumps: the path would change the yaw branch
    /// (assembly) between two gridpoints.
    #[error("the path would change assembly between s = {from:.6} m and s = {to:.6} m (the arms jump by {jump:.3e} rad)")]
    BranchChange {
        /// Start of the interval (m).
        from: f64,
        /// End of the interval (m).
        to: f64,
        /// The largest joint jump beyond the prediction (rad).
        jump: f64,
    },
    /// The trajectory would have more samples than allowed
    /// ([`super::PlanOptions::max_samples`]): refused before they are
    /// solved, and with jerk limits as soon as a lower bound of the
    /// duration is known, before the jerk passes.
    #[error("the trajectory would take {at_least}{duration:.3} s, {samples} samples at the period: more than {max}{cause}", at_least = if limit.is_some() { "at least " } else { "" }, cause = match limit { Some((l, a)) => alloc::format!(" (the {l} limit of arm {a} makes it so)"), None => alloc::string::String::new() })]
    TooManySamples {
        /// Its duration (s), or a lower bound of it.
        duration: f64,
        /// The samples it would have (at least).
        samples: f64,
        /// The most allowed.
        max: usize,
        /// The limit that makes it so long, when one does: `("jerk", 2)`
        /// for the jerk limit of arm 2 (`velocity`, `acceleration` or
        /// `jerk`, and the arm from 1).
        limit: Option<(&'static str, usize)>,
    },
    /// The path takes an arm beyond its range of travel
    /// ([`super::MotionLimits::position`]).
    #[error("the path takes arm {arm} to {q:.6} rad at s = {s:.6} m (TCP [{:.6}, {:.6}, {:.6}]), beyond its range [{:.6}, {:.6}] rad", tcp[0], tcp[1], tcp[2], range[0], range[1])]
    PositionLimit {
        /// Where along the path (m).
        s: f64,
        /// The TCP there (m).
        tcp: [f64; 3],
        /// The arm (from 1).
        arm: usize,
        /// Its reading there (rad).
        q: f64,
        /// Its range (rad).
        range: [f64; 2],
    },
    /// A G-code program that cannot be timed as written.
    #[error(transparent)]
    Gcode(#[from] super::gcode::GcodeError),
    /// No timing satisfies the limits there, not even at rest (a torque
    /// limit below the gravity torque, for example).
    #[error("no motion satisfies the limits at s = {s:.6} m (not even at rest there)")]
    Infeasible {
        /// Where along the path (m).
        s: f64,
    },
}

impl MotionError {
    /// Whether this is a path the robot cannot follow (exit 1 on the
    /// command line), rather than bad input (exit 2).
    ///
    /// ```
    /// use axisym::motion::MotionError;
    /// assert!(MotionError::Infeasible { s: 0.1 }.is_path_error());
    /// assert!(!MotionError::TooFewWaypoints { found: 1 }.is_path_error());
    /// ```
    pub fn is_path_error(&self) -> bool {
        matches!(
            self,
            MotionError::Unreachable { .. }
                | MotionError::Singular { .. }
                | MotionError::NoDerivative { .. }
                | MotionError::BranchChange { .. }
                | MotionError::Infeasible { .. }
                | MotionError::PositionLimit { .. }
                | MotionError::HoldingTorque { .. }
        )
    }
}
