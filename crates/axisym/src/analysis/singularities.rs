//! How far a configuration is from each kind of singularity.
//!
//! Two continuous, dimensionless distances, 0 at the singularity and at most
//! 1, both the relative 2-norm distance `σ_min/σ_max` of a matrix of the
//! length equations to the nearest singular matrix (see
//! [`jacobian`](super::jacobian) for the matrices):
//!
//! * `inverse`: of `C = ∂r/∂(q, φ)`, every column in m/rad, so no scaling is
//!   needed;
//! * `direct`: of `A = ∂r/∂(x, y, z, φ)` with the yaw column divided by the
//!   manipulator's [`scale`](crate::Manipulator::scale), which makes every
//!   entry dimensionless.
//!
//! And the measures that say *which* singularity. `det C` factors (up to
//! sign) into `B_3 B_4 · (B_1 A_2φ − B_2 A_1φ)`: the two single-link arms'
//! terms, zero when the arm and its link are collinear (`|sin q_d| = 0`,
//! eq. 12), and the coupled arm's 2×2 determinant, zero when two yaw roots
//! of eq. (14)/(15) merge (it is `B_1 B_2 · df/dφ`). The report gives the
//! smallest `|sin q_d|` over the single-link arms, the coupled arm's 2×2
//! determinant normalised to a sine (`yaw_merge`, in [−1, 1]), and `|det|`
//! of the scaled `A` (direct). [`SingularityReport::kind`] compares them
//! with the solvers' thresholds ([`ARM_LINK_SINGULAR`],
//! [`YAW_MERGE_SINGULAR`], [`DIRECT_SINGULAR`]).
//!
//! A link of the *coupled* arm collinear with the arm is not a singularity:
//! `B_1 = 0` leaves the 2×2 determinant at `−B_2 A_1φ`, the yaw and the
//! other link take up the motion, and `C` stays regular. The IK solver
//! still reports such a pose as `singular` (the link's working mode, which
//! it must check, is undefined there), so the solver's workspace ends there
//! while the Jacobians stay bounded.

use super::configuration::{AnalysisError, Configuration};
use super::differentials::{differentials, relative_distance, Differentials};
use crate::formulas::arm;
use crate::formulas::coupled::Coupled;
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::singularity::{
    Singularity, SingularityKind, ARM_LINK_SINGULAR, DIRECT_SINGULAR, YAW_MERGE_SINGULAR,
};

/// The link nearest to being collinear with its upper arm.
///
/// ```
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let c = axisym::analysis::Configuration::from(m.home());
/// let r = axisym::analysis::singularities::report(&m, &c).unwrap();
/// assert!(r.arm_link.arm >= 1 && r.arm_link.arm <= 3);
/// assert!(r.arm_link.sin_qd > 0.1);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmLinkMargin {
    /// The arm (from 1).
    pub arm: usize,
    /// The link (from 1, in the robot file's order).
    pub link: usize,
    /// |sin q_d| of eq. (12), 0 when the arm and the link are collinear in
    /// the horizontal projection.
    pub sin_qd: f64,
}

/// The distances of one configuration to the singularities.
///
/// ```
/// use axisym::analysis::{singularities, Configuration};
/// let m = axisym::presets::get("symmetric-quadrilateral").unwrap();
/// let r = singularities::report(&m, &Configuration::from(m.home())).unwrap();
/// assert!(r.kind().is_none()); // home is regular
/// assert!(r.nearest() > 0.0 && r.nearest() <= 1.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingularityReport {
    /// `σ_min/σ_max` of `C = ∂r/∂(q, φ)`: the scaled distance to an inverse
    /// (Type 1) singularity, in [0, 1].
    pub inverse: f64,
    /// `σ_min/σ_max` of `A = ∂r/∂(x, y, z, φ)` with the yaw column divided
    /// by the scale: the scaled distance to a direct (Type 2) singularity,
    /// in [0, 1].
    pub direct: f64,
    /// The link with the smallest |sin q_d| on the two arms with one
    /// independent link (a parallelogram's links share it): 0 at an
    /// arm–link (inverse) singularity.
    pub arm_link: ArmLinkMargin,
    /// The coupled arm's 2×2 determinant `B_1 A_2φ − B_2 A_1φ` divided by
    /// the norms of its rows: the sine of the angle between them, signed, in
    /// [−1, 1]; 0 where two yaw roots merge, and its sign flips across.
    pub yaw_merge: f64,
    /// `df/dφ` of the coupled arm (f = q_j(φ) − q_k(φ), eq. 14/15): what
    /// the IK solver compares with [`YAW_MERGE_SINGULAR`]. Signed; ±∞ where
    /// one of the coupled arm's links is collinear with the arm.
    pub yaw_slope: f64,
    /// `|det|` of `A` with the yaw column divided by the scale.
    pub direct_det: f64,
}

impl SingularityReport {
    /// The scaled distance to the nearest singularity of either kind:
    /// `min(inverse, direct)`.
    pub fn nearest(&self) -> f64 {
        self.inverse.min(self.direct)
    }

    /// The kind of singularity the configuration is at, or `None` for a
    /// regular one: inverse when `arm_link.sin_qd` <
    /// [`ARM_LINK_SINGULAR`] or `|yaw_merge|` < [`YAW_MERGE_SINGULAR`],
    /// direct when `direct_det` < [`DIRECT_SINGULAR`].
    ///
    /// ```
    /// use axisym::analysis::singularities::{ArmLinkMargin, SingularityReport};
    /// use axisym::SingularityKind;
    /// let mut r = SingularityReport {
    ///     inverse: 0.0, direct: 0.3,
    ///     arm_link: ArmLinkMargin { arm: 2, link: 1, sin_qd: 0.0 },
    ///     yaw_merge: 0.5, yaw_slope: 0.7, direct_det: 0.2,
    /// };
    /// assert_eq!(r.kind(), Some(SingularityKind::Inverse));
    /// r.direct_det = 0.0;
    /// assert_eq!(r.kind(), Some(SingularityKind::Combined));
    /// ```
    pub fn kind(&self) -> Option<SingularityKind> {
        let inverse =
            self.arm_link.sin_qd < ARM_LINK_SINGULAR || self.yaw_merge.abs() < YAW_MERGE_SINGULAR;
        let direct = self.direct_det < DIRECT_SINGULAR;
        match (inverse, direct) {
            (true, true) => Some(SingularityKind::Combined),
            (true, false) => Some(SingularityKind::Inverse),
            (false, true) => Some(SingularityKind::Direct),
            (false, false) => None,
        }
    }

    /// The singularities the configuration is at, by the same thresholds as
    /// [`SingularityReport::kind`]: the inverse one (arm–link before yaw
    /// merge) and the direct one.
    ///
    /// ```
    /// let m = axisym::presets::get("tau-triangular").unwrap();
    /// let c = axisym::analysis::Configuration::from(m.home());
    /// let r = axisym::analysis::singularities::report(&m, &c).unwrap();
    /// assert_eq!(r.singularities(), [None, None]);
    /// ```
    pub fn singularities(&self) -> [Option<Singularity>; 2] {
        let inverse = if self.arm_link.sin_qd < ARM_LINK_SINGULAR {
            Some(Singularity::ArmLinkCollinear {
                arm: self.arm_link.arm,
                link: self.arm_link.link,
                sin_qd: self.arm_link.sin_qd,
            })
        } else if self.yaw_merge.abs() < YAW_MERGE_SINGULAR {
            Some(Singularity::YawRootsMerge {
                slope: self.yaw_slope.abs(),
            })
        } else {
            None
        };
        let direct = (self.direct_det < DIRECT_SINGULAR).then_some(Singularity::Direct {
            det: self.direct_det,
        });
        [inverse, direct]
    }
}

/// The [`SingularityReport`] of a configuration.
///
/// # Errors
///
/// [`AnalysisError::NonFinite`] for a non-finite configuration.
pub fn report(m: &Manipulator, c: &Configuration) -> Result<SingularityReport, AnalysisError> {
    c.check()?;
    Ok(report_from(m, c, &differentials(m, c)))
}

pub(crate) fn report_from(
    m: &Manipulator,
    c: &Configuration,
    d: &Differentials,
) -> SingularityReport {
    let (arm_link, yaw_slope) = detail(m, c);
    let scaled = d.scaled_pose(m.scale);
    let det = scaled.determinant().abs();
    SingularityReport {
        inverse: relative_distance(&d.inverse_matrix()),
        direct: relative_distance(&scaled),
        arm_link,
        yaw_merge: yaw_merge(m, d),
        yaw_slope,
        direct_det: if det.is_finite() { det } else { 0.0 },
    }
}

/// The coupled arm's rows of `C`, (B_k, A_kφ) for its two links: the sine
/// of the angle between them.
pub(crate) fn yaw_merge(m: &Manipulator, d: &Differentials) -> f64 {
    let arm = m.constraints[0].arm;
    let (b1, a1) = (d.joints[(0, arm)], d.pose[(0, 3)]);
    let (b2, a2) = (d.joints[(1, arm)], d.pose[(1, 3)]);
    let norm = b1.hypot(a1) * b2.hypot(a2);
    let sine = (b1 * a2 - b2 * a1) / norm;
    if sine.is_finite() {
        sine.clamp(-1.0, 1.0)
    } else {
        0.0
    }
}

/// The smallest |sin q_d| over the links of the two single-link arms and
/// the coupled arm's signed df/dφ (±∞, never NaN, when a coupled link is
/// collinear).
pub(crate) fn detail(m: &Manipulator, c: &Configuration) -> (ArmLinkMargin, f64) {
    let (sin_phi, cos_phi) = c.phi.sin_cos();
    let mut worst = ArmLinkMargin {
        arm: 1,
        link: 1,
        sin_qd: f64::INFINITY,
    };
    for k in &m.constraints[2..] {
        let link = &m.arms()[k.arm].links[k.link];
        let p = k.platform_joint(c.tcp, cos_phi, sin_phi);
        let (_, sin_qd) = arm::mode_of(link, c.q[k.arm], p);
        let sin_qd = if sin_qd.is_finite() { sin_qd } else { 0.0 };
        if sin_qd < worst.sin_qd {
            worst = ArmLinkMargin {
                arm: k.arm + 1,
                link: k.link + 1,
                sin_qd,
            };
        }
    }
    let coupled = Coupled::new(&m.constraints, c.tcp);
    let (sq, cq) = c.q[m.constraints[0].arm].sin_cos();
    let slope = coupled.classify(cos_phi, sin_phi, sq, cq).slope;
    let slope = if slope.is_nan() { f64::INFINITY } else { slope };
    (worst, slope)
}
