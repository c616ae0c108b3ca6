//! Why a design problem cannot be run.

use super::names::{Keep, ParameterId};
use crate::{IkError, ModelError, WhyNot};

/// Why a design problem cannot be run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DesignError {
    /// A range of the region is empty (`lower ≥ upper`) or not finite.
    #[error("the region's {what} range {lower}..{upper} is empty: the lower end must be below the upper one")]
    EmptyRange {
        /// `r` or `z`.
        what: &'static str,
        /// Lower end.
        lower: f64,
        /// Upper end.
        upper: f64,
    },
    /// The region is malformed otherwise.
    #[error("bad region: {what}")]
    BadRegion {
        /// What is wrong.
        what: String,
    },
    /// A pose of the region is out of the start manipulator's reach.
    #[error("the region is outside the reach of `{robot}`: r = {:.4} m, z = {:.4} m is {} ({reason})", tcp[0], tcp[2], reason.status())]
    RegionOutsideReach {
        /// The start manipulator.
        robot: String,
        /// The first pose out of reach.
        tcp: [f64; 3],
        /// The IK's error there.
        reason: IkError,
    },
    /// A parameter name does not parse.
    #[error("`{name}` is not a parameter name: write a field (a, theta, h, px, py, pz, l), then the arm and link numbers from 1, e.g. `px31`")]
    BadParameterName {
        /// The name given.
        name: String,
    },
    /// A parameter names a link the manipulator does not have.
    #[error("there is no parameter `{id}` on this {clustering} manipulator: its arms have {links:?} links")]
    NoSuchParameter {
        /// The parameter.
        id: ParameterId,
        /// The clustering, e.g. `2/2/2`.
        clustering: String,
        /// Number of links of each arm.
        links: Vec<usize>,
    },
    /// A field is freed twice (also through a parallelogram partner, or
    /// `l` and `pz` of one link).
    #[error("the parameter `{id}` moves a field that another parameter moves already")]
    DuplicateParameter {
        /// The second one.
        id: ParameterId,
    },
    /// Bounds that are not finite or not increasing.
    #[error("bounds {lower}..{upper} of `{id}` must be finite with lower < upper")]
    BadBounds {
        /// The parameter.
        id: ParameterId,
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
    /// The start manipulator's value lies outside the bounds.
    #[error("bounds {lower}..{upper} of `{id}` exclude the start value {value}")]
    StartOutsideBounds {
        /// The parameter.
        id: ParameterId,
        /// The start value.
        value: f64,
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
    /// A property to keep does not hold for the start manipulator.
    #[error("cannot keep `{keep}`: the start manipulator does not have it ({why})")]
    KeepNotHeld {
        /// The property.
        keep: Keep,
        /// Why its method does not apply.
        why: WhyNot,
    },
    /// A freed parameter is one that a kept property derives.
    #[error("`{id}` follows from keeping `{keep}` and cannot be free")]
    ParameterDerivedByKeep {
        /// The parameter.
        id: ParameterId,
        /// The property.
        keep: Keep,
    },
    /// An unknown property name.
    #[error("`{name}` is not a property to keep: tcp-at-joint, parallel or triangular")]
    BadKeep {
        /// The name given.
        name: String,
    },
    /// An unknown objective name.
    #[error("`{name}` is not an objective: yaw-span, yaw-rms, condition, gci or reachable")]
    BadObjective {
        /// The name given.
        name: String,
    },
    /// No free parameter.
    #[error("no free parameter")]
    NoParameters,
    /// A budget of zero evaluations.
    #[error("the number of evaluations must be at least 1")]
    NoEvaluations,
    /// A constraint that makes no sense.
    #[error("bad constraint: {what}")]
    BadConstraint {
        /// What is wrong.
        what: String,
    },
    /// The start manipulator with the constraints' limits is not valid.
    #[error("the start manipulator is not valid with these limits: {0}")]
    InvalidStart(ModelError),
}
