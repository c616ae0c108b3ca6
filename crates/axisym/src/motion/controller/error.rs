//! Why TCP limits or a post-processed program could not be made.

use crate::model::error::IkError;

/// Why [`super::VolumeBounds::over`], [`super::VolumeBounds::tcp_limits`]
/// or [`super::post()`] refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ControllerError {
    /// The work volume is not a box of finite corners, min below max.
    #[error(
        "the work volume [{min:?}, {max:?}] must have finite corners with min < max on every axis"
    )]
    InvalidVolume {
        /// Its lower corner (m).
        min: [f64; 3],
        /// Its upper corner (m).
        max: [f64; 3],
    },
    /// A point of the work volume out of reach.
    #[error("the work volume has a point out of reach, TCP [{:.4}, {:.4}, {:.4}] m: {reason}", tcp[0], tcp[1], tcp[2])]
    VolumeUnreachable {
        /// The point (m).
        tcp: [f64; 3],
        /// Why the IK failed there.
        reason: IkError,
    },
    /// A point of the work volume beyond a joint's range of travel.
    #[error("the work volume takes arm {arm} to {q:.4} rad at TCP [{:.4}, {:.4}, {:.4}] m, beyond its range [{:.4}, {:.4}] rad", tcp[0], tcp[1], tcp[2], range[0], range[1])]
    VolumeOutsideRange {
        /// The point (m).
        tcp: [f64; 3],
        /// The arm (from 1).
        arm: usize,
        /// Its reading there (rad).
        q: f64,
        /// Its range (rad).
        range: [f64; 2],
    },
    /// A point of the work volume too near a singularity: the joints'
    /// rates are unbounded there.
    #[error("the work volume comes too near a singularity at TCP [{:.4}, {:.4}, {:.4}] m (‖∂q/∂p‖ = {norm:.3e} rad/m)", tcp[0], tcp[1], tcp[2])]
    VolumeSingular {
        /// The point (m).
        tcp: [f64; 3],
        /// The largest row norm of the IK Jacobian there (rad/m).
        norm: f64,
    },
    /// The drives have no velocity or acceleration limit.
    #[error("the robot's [drives] table gives no `{field}`: it is needed to derive the TCP limits and the feeds")]
    MissingDrive {
        /// `velocity` or `acceleration`.
        field: &'static str,
    },
    /// An option out of its range.
    #[error("`{option}` = {value}: must be {rule}")]
    InvalidOption {
        /// The option.
        option: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        rule: &'static str,
    },
    /// A move the robot cannot reach along it.
    #[error("line {line}: the move leaves the workspace at TCP [{:.4}, {:.4}, {:.4}] m: {reason}", tcp[0], tcp[1], tcp[2])]
    Unreachable {
        /// The source line.
        line: usize,
        /// Where (m).
        tcp: [f64; 3],
        /// Why the IK failed.
        reason: IkError,
    },
    /// A move that leaves the work volume the limits were derived for.
    #[error("line {line}: the move leaves the work volume at TCP [{:.4}, {:.4}, {:.4}] m (the configuration's axis limits, [{:.4}, {:.4}] × [{:.4}, {:.4}] × [{:.4}, {:.4}] m)", tcp[0], tcp[1], tcp[2], min[0], max[0], min[1], max[1], min[2], max[2])]
    OutsideVolume {
        /// The source line.
        line: usize,
        /// Where (m).
        tcp: [f64; 3],
        /// The volume's lower corner (m).
        min: [f64; 3],
        /// The volume's upper corner (m).
        max: [f64; 3],
    },
    /// A move through a singularity: the joints' rates are unbounded there.
    #[error("line {line}: the move meets a singularity at TCP [{:.4}, {:.4}, {:.4}] m", tcp[0], tcp[1], tcp[2])]
    Singular {
        /// The source line.
        line: usize,
        /// Where (m).
        tcp: [f64; 3],
    },
    /// A move that takes a joint beyond its range somewhere along it.
    #[error("line {line}: the move takes arm {arm} to {q_degrees:.3}° at TCP [{:.4}, {:.4}, {:.4}] m, beyond its range [{:.3}°, {:.3}°]", tcp[0], tcp[1], tcp[2], range_degrees[0], range_degrees[1])]
    PositionLimit {
        /// The source line.
        line: usize,
        /// Where (m).
        tcp: [f64; 3],
        /// The arm (from 1).
        arm: usize,
        /// Its reading there (degrees, as a controller shows it).
        q_degrees: f64,
        /// Its range (degrees).
        range_degrees: [f64; 2],
    },
    /// A move through a point where the given TCP acceleration leaves a
    /// joint no room for the velocity-product term (outside the volume the
    /// limits were derived for).
    #[error("line {line}: at TCP [{:.4}, {:.4}, {:.4}] m the axes' acceleration limit {acceleration:.4} m/s² alone takes arm {arm}'s acceleration limit: the configuration's limits were not derived for this point", tcp[0], tcp[1], tcp[2])]
    NoRoom {
        /// The source line.
        line: usize,
        /// Where (m).
        tcp: [f64; 3],
        /// The arm (from 1).
        arm: usize,
        /// The axes' acceleration limit given (m/s²).
        acceleration: f64,
    },
}

impl ControllerError {
    /// Whether this is a program (or volume) the robot cannot run: a move
    /// out of reach, through a singularity, beyond a joint's range or the
    /// work volume (exit 1 on the command line), rather than bad input.
    pub fn is_path_error(&self) -> bool {
        matches!(
            self,
            Self::Unreachable { .. }
                | Self::Singular { .. }
                | Self::PositionLimit { .. }
                | Self::OutsideVolume { .. }
                | Self::NoRoom { .. }
                | Self::VolumeUnreachable { .. }
                | Self::VolumeOutsideRange { .. }
                | Self::VolumeSingular { .. }
        )
    }
}
