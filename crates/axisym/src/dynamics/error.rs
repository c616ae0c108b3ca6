//! Why the dynamics could not be computed.

use crate::analysis::AnalysisError;
use crate::model::error::ModelError;

/// Why a [`Dynamics`](super::Dynamics) could not be built, or a pose's
/// torques not computed. Never a NaN torque instead.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DynamicsError {
    /// The robot has no `[mass]` table (use
    /// [`Dynamics::with_mass`](super::Dynamics::with_mass)).
    #[error("the robot has no [mass] table: no mass model for its dynamics")]
    NoMassModel,
    /// The mass model given to
    /// [`Dynamics::with_mass`](super::Dynamics::with_mass) is invalid (the
    /// robot file's checks: a negative or non-finite value, or a `link_mass`
    /// of the wrong length), naming the field.
    #[error(transparent)]
    InvalidMass(ModelError),
    /// A joint velocity or acceleration is NaN or infinite.
    #[error("the joint {what} is not finite")]
    NonFinite {
        /// `velocity` or `acceleration`.
        what: &'static str,
    },
    /// The configuration cannot be analysed: not finite, or at a direct
    /// (Type 2) singularity, where the platform's velocity map does not
    /// exist ([`AnalysisError::Singular`] with
    /// [`Singularity::Direct`](crate::Singularity::Direct)).
    #[error(transparent)]
    Configuration(AnalysisError),
    /// The link forces of a manipulator with more links than
    /// [`RESOLVED_LINKS`](super::RESOLVED_LINKS): the tensions are not
    /// determined by the platform's six equations.
    #[error("the link forces of {links} links are not determined (six are)")]
    LinkCount {
        /// The manipulator's links.
        links: usize,
    },
    /// The [`Dynamics`](super::Dynamics) was built for a manipulator with a
    /// different number of links than the one passed.
    #[error("the dynamics were built for {built} links, the manipulator has {given}")]
    OtherManipulator {
        /// Links of the manipulator the dynamics were built for.
        built: usize,
        /// Links of the manipulator passed.
        given: usize,
    },
}

impl DynamicsError {
    /// The status keyword of the command line (as
    /// [`AnalysisError::status`]): `singular`, or `invalid`.
    ///
    /// ```
    /// use axisym::dynamics::DynamicsError;
    /// assert_eq!(DynamicsError::NonFinite { what: "velocity" }.status(), "invalid");
    /// ```
    pub fn status(&self) -> &'static str {
        match self {
            DynamicsError::Configuration(e) => e.status(),
            _ => "invalid",
        }
    }
}
