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
    /// Two roots of eq. (14)/(15) of the coupled arm merge, `df/dφ = 0`
    /// (f = q_j(φ) − q_k(φ)). `slope` is |df/dφ|. Two solutions of the
    /// inverse kinematics meet here (the TCP stays put while the coupled arm
    /// and the yaw move), so it is of the inverse kind,
    /// [`SingularityKind::Inverse`]: the IK Jacobian ∂q/∂(x, y, z) is
    /// unbounded, the forward one is regular (see [`crate::analysis`]).
    YawRootsMerge {
        /// |df/dφ|, 0 at the singularity.
        slope: f64,
    },
    /// Direct (Type 2) singularity: the forward Jacobian ∂(length equations)/∂(x, y, z, φ)
    /// loses rank, and the platform gains a degree of freedom with the arms locked.
    /// `det` is |det| of that Jacobian with unit rows and the yaw column
    /// divided by the manipulator's scale.
    Direct {
        /// |det|, 0 at the singularity.
        det: f64,
    },
}

impl core::fmt::Display for Singularity {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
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

/// The kind of a singularity, after Gosselin & Angeles (the paper's ref.
/// \[10\]), for the four independent length equations `r(x, y, z, φ, q) = 0`
/// with the yaw as an unknown of the inverse problem.
///
/// ```
/// use axisym::{Singularity, SingularityKind};
/// let s = Singularity::YawRootsMerge { slope: 0.0 };
/// assert_eq!(s.kind(), SingularityKind::Inverse);
/// assert_eq!(Singularity::Direct { det: 0.0 }.kind(), SingularityKind::Direct);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum SingularityKind {
    /// Type 1: `∂r/∂(q, φ)` loses rank. The arms (and the yaw) can move while
    /// the TCP stays put, and two IK solutions meet: an arm and its link are
    /// collinear ([`Singularity::ArmLinkCollinear`]) or two yaw roots merge
    /// ([`Singularity::YawRootsMerge`]). Where the reachable workspace ends
    /// because the links are too short, the IK runs into one of these.
    Inverse,
    /// Type 2: `∂r/∂(x, y, z, φ)` loses rank ([`Singularity::Direct`]). The
    /// platform can move with the arms locked, and two assembly modes of the
    /// forward kinematics meet.
    Direct,
    /// Type 3: both at once.
    Combined,
}

impl SingularityKind {
    /// `"inverse"`, `"direct"` or `"combined"`.
    ///
    /// ```
    /// assert_eq!(axisym::SingularityKind::Combined.name(), "combined");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            SingularityKind::Inverse => "inverse",
            SingularityKind::Direct => "direct",
            SingularityKind::Combined => "combined",
        }
    }
}

impl core::fmt::Display for SingularityKind {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

impl Singularity {
    /// Whether this is an inverse (Type 1) or a direct (Type 2) singularity.
    ///
    /// ```
    /// use axisym::{Singularity, SingularityKind};
    /// let s = Singularity::ArmLinkCollinear { arm: 2, link: 1, sin_qd: 0.0 };
    /// assert_eq!(s.kind(), SingularityKind::Inverse);
    /// ```
    pub fn kind(&self) -> SingularityKind {
        match self {
            Singularity::ArmLinkCollinear { .. } | Singularity::YawRootsMerge { .. } => {
                SingularityKind::Inverse
            }
            Singularity::Direct { .. } => SingularityKind::Direct,
        }
    }
}

/// Below this |sin q_d| a pose is reported as an arm–link (Type 1) singularity.
/// There the arm angle's sensitivity to a length error is ~1/sqrt(ε), so the
/// result could no longer be trusted to the documented accuracy.
pub const ARM_LINK_SINGULAR: f64 = 1e-7;

/// Below this |df/dφ| a pose is reported as a yaw-root-merge (inverse,
/// Type 1) singularity.
pub const YAW_MERGE_SINGULAR: f64 = 1e-7;

/// Below this |det| of the scaled forward Jacobian (rows: unit link
/// directions, yaw column divided by the scale) a configuration is reported
/// as a direct singularity.
pub const DIRECT_SINGULAR: f64 = 1e-9;
