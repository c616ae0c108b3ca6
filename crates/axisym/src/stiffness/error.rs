//! Why a stiffness could not be built or evaluated.

use crate::analysis::AnalysisError;
use crate::model::error::ModelError;

/// Why a [`Stiffness`](super::Stiffness) could not be built, or a pose's
/// stiffness, deflection or modes not computed. Never a NaN instead.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StiffnessError {
    /// The robot has no `[stiffness]` table (use
    /// [`Stiffness::with_model`](super::Stiffness::with_model)).
    #[error("the robot has no [stiffness] table: no stiffness model")]
    NoStiffnessModel,
    /// The stiffness model is invalid (the robot file's checks), naming the
    /// field.
    #[error(transparent)]
    InvalidModel(ModelError),
    /// The mass model given for the modes is invalid, naming the field.
    #[error(transparent)]
    InvalidMass(ModelError),
    /// An arm carries more links than the stiffness handles.
    #[error("arm {arm} has {links} links; the stiffness handles up to {max}", max = super::beam::MAX_ARM_LINKS)]
    TooManyLinks {
        /// The arm (from 1).
        arm: usize,
        /// Its links.
        links: usize,
    },
    /// The [`Stiffness`](super::Stiffness) was built for a manipulator with
    /// a different number of links than the one passed.
    #[error("the stiffness was built for {built} links, the manipulator has {given}")]
    OtherManipulator {
        /// Links of the manipulator it was built for.
        built: usize,
        /// Links of the manipulator passed.
        given: usize,
    },
    /// The pose cannot be analysed: not finite, or out of reach (its IK
    /// failed).
    #[error(transparent)]
    Configuration(AnalysisError),
    /// A wrench component is NaN or infinite.
    #[error("the wrench is not finite")]
    NonFiniteWrench,
    /// The structure has no finite stiffness there (a direct singularity of
    /// the elastic structure): the reciprocal condition number of the
    /// scaled 6×6 stiffness (rotations times the manipulator's scale),
    /// bounded by `1 / (‖K‖_F ‖K⁻¹‖_F)`, is under
    /// [`STIFFNESS_SINGULAR`](super::STIFFNESS_SINGULAR), or it is not
    /// positive definite.
    #[error(
        "singular: the structure has no finite stiffness here (reciprocal condition {rcond:.3e})"
    )]
    Singular {
        /// The reciprocal condition bound (0 when not positive definite).
        rcond: f64,
    },
}

impl StiffnessError {
    /// The status keyword of the command line: `singular`, `unreachable`
    /// (and the IK's others), or `invalid`.
    ///
    /// ```
    /// use axisym::stiffness::StiffnessError;
    /// assert_eq!(StiffnessError::Singular { rcond: 0.0 }.status(), "singular");
    /// assert_eq!(StiffnessError::NonFiniteWrench.status(), "invalid");
    /// ```
    pub fn status(&self) -> &'static str {
        match self {
            StiffnessError::Singular { .. } => "singular",
            StiffnessError::Configuration(e) => e.status(),
            _ => "invalid",
        }
    }
}
