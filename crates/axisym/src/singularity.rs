//! Singularities: where the kinematics loses or gains a degree of freedom.

/// A singular pose, with its scaled distance measure (dimensionless, 0 at the
/// singularity itself).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Singularity {
    /// Inverse (Type 1) singularity: an upper arm and its link are collinear
    /// in the horizontal projection, `q_d` of eq. (12) is 0 or π and the two
    /// working modes meet. `sin_qd` is |sin q_d|.
    ArmLinkCollinear {
        /// The arm (from 1).
        arm: usize,
        /// The link (from 1).
        link: usize,
        /// |sin q_d|, 0 at the singularity.
        sin_qd: f64,
    },
    /// Direct (Type 2) singularity of the coupled arm: two roots of eq.
    /// (14)/(15) merge, `df/dφ = 0` (f = q_j(φ) − q_k(φ)). `slope` is |df/dφ|.
    YawRootsMerge {
        /// |df/dφ|, 0 at the singularity.
        slope: f64,
    },
    /// Direct singularity: the forward Jacobian ∂(length equations)/∂(x, y, z, φ)
    /// loses rank, and the platform gains a degree of freedom with the arms locked.
    /// `det` is |det| of that Jacobian with unit rows and the yaw column
    /// divided by the manipulator's scale.
    Direct {
        /// |det|, 0 at the singularity.
        det: f64,
    },
}

impl std::fmt::Display for Singularity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Singularity::ArmLinkCollinear { arm, link, sin_qd } => write!(
                f,
                "arm {arm} and link {link} are collinear (|sin q_d| = {sin_qd:.2e})"
            ),
            Singularity::YawRootsMerge { slope } => {
                write!(f, "two yaw solutions merge (|df/dphi| = {slope:.2e})")
            }
            Singularity::Direct { det } => {
                write!(f, "the forward Jacobian loses rank (|det| = {det:.2e})")
            }
        }
    }
}

/// Below this |sin q_d| a pose is reported as an arm–link (Type 1) singularity.
/// There the arm angle's sensitivity to a length error is ~1/sqrt(ε), so the
/// result could no longer be trusted to the documented accuracy.
pub const ARM_LINK_SINGULAR: f64 = 1e-7;

/// Below this |df/dφ| a pose is reported as a yaw-root-merge (Type 2)
/// singularity.
pub const YAW_MERGE_SINGULAR: f64 = 1e-7;
