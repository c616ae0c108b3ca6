//! Kinematic analysis (paper §I, §V-A): Jacobians, singularities, figures
//! of merit, the parasitic yaw and the workspace.
//!
//! | module | what |
//! |---|---|
//! | [`jacobian`] | `∂q/∂(x, y, z)`, `∂φ/∂(x, y, z)`, `∂(x, y, z)/∂q`, `∂φ/∂q` by implicit differentiation of the four independent length equations |
//! | [`singularities`] | scaled distances to the inverse (Type 1) and direct (Type 2) singularities, and which one |
//! | [`merit`] | singular values and condition number of the IK Jacobian; `φ_m` and `φ_p` of eq. (13) |
//! | [`workspace`] | the reachable workspace in the half-plane (r, z) with the robot's limits, on a grid in parallel |
//!
//! Everything takes a [`Configuration`] (a closed pose: from the IK or the
//! FK) or a TCP, and returns values; nothing is cached in the manipulator.
//! The per-pose functions use fixed-size matrices only and do not allocate.
//!
//! ```
//! use axisym::analysis;
//! let m = axisym::presets::get("tau-quadrilateral").unwrap();
//! let a = analysis::analyze(&m, [1.2, 0.3, 0.1])?;
//! let [s1, _, s3] = a.conditioning.singular_values; // rad/m
//! assert!(a.conditioning.condition >= 1.0 && s1 >= s3);
//! assert!(a.singularity.kind().is_none() && a.singularity.nearest() > 1e-3);
//! // φ_p needs φ_m, which needs a workspace scan: compute it once.
//! let yaw = analysis::merit::ParasiticYaw::of(&m, 40).unwrap();
//! let phi_p = yaw.phi_p(a.configuration.tcp, a.configuration.phi);
//! assert!(phi_p.abs() < 0.5);
//! # Ok::<(), analysis::AnalysisError>(())
//! ```

pub mod jacobian;
pub mod merit;
pub mod singularities;
pub mod workspace;

use crate::error::IkError;
use crate::ik::{IkSolution, YawSeed};
use crate::model::{HomeConfiguration, Manipulator};
use crate::singularity::Singularity;

/// A configuration of the manipulator: TCP, yaw and arm angles.
///
/// ```
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let tcp = [1.0, 0.4, 0.0];
/// let c = axisym::analysis::Configuration::new(tcp, axisym::ik::solve(&m, tcp).unwrap());
/// assert!(m.max_closure_error(c.q, c.tcp, c.phi) < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Configuration {
    /// TCP position in F (m).
    pub tcp: [f64; 3],
    /// Platform yaw φ (rad).
    pub phi: f64,
    /// Arm angles q1, q2, q3 (rad).
    pub q: [f64; 3],
}

impl Configuration {
    /// From a TCP and its IK solution.
    pub fn new(tcp: [f64; 3], sol: IkSolution) -> Self {
        Configuration {
            tcp,
            phi: sol.phi,
            q: sol.q,
        }
    }

    fn check(&self) -> Result<(), AnalysisError> {
        if !self.tcp.iter().all(|v| v.is_finite()) {
            return Err(AnalysisError::NonFinite { what: "tcp" });
        }
        if !self.phi.is_finite() {
            return Err(AnalysisError::NonFinite { what: "phi" });
        }
        if !self.q.iter().all(|v| v.is_finite()) {
            return Err(AnalysisError::NonFinite { what: "q" });
        }
        Ok(())
    }
}

impl From<HomeConfiguration> for Configuration {
    fn from(h: HomeConfiguration) -> Self {
        Configuration {
            tcp: h.tcp,
            phi: h.phi,
            q: h.q,
        }
    }
}

/// Why a pose could not be analysed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AnalysisError {
    /// A value of the configuration is NaN or infinite.
    #[error("the configuration's `{what}` is not finite")]
    NonFinite {
        /// `tcp`, `phi` or `q`.
        what: &'static str,
    },
    /// The inverse kinematics of the TCP failed.
    #[error(transparent)]
    Ik(#[from] IkError),
    /// A Jacobian does not exist there.
    #[error("singular configuration: {0}")]
    Singular(Singularity),
}

impl AnalysisError {
    /// The status keyword of the command line (as [`IkError::status`]).
    ///
    /// ```
    /// use axisym::analysis::AnalysisError;
    /// assert_eq!(AnalysisError::NonFinite { what: "tcp" }.status(), "invalid");
    /// ```
    pub fn status(&self) -> &'static str {
        match self {
            AnalysisError::NonFinite { .. } => "invalid",
            AnalysisError::Ik(e) => e.status(),
            AnalysisError::Singular(_) => "singular",
        }
    }
}

/// Everything about one pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseAnalysis {
    /// The configuration analysed.
    pub configuration: Configuration,
    /// `∂q/∂(x, y, z)` and `∂φ/∂(x, y, z)`.
    pub ik: jacobian::IkJacobian,
    /// `∂(x, y, z)/∂q` and `∂φ/∂q`; `None` at a direct singularity.
    pub fk: Option<jacobian::FkJacobian>,
    /// Singular values and condition number of `∂q/∂(x, y, z)`.
    pub conditioning: merit::Conditioning,
    /// The distances to the singularities.
    pub singularity: singularities::SingularityReport,
}

/// Solves the IK of a TCP (from the paper's seed) and analyses the pose.
///
/// # Errors
///
/// [`AnalysisError::Ik`] when the IK fails, [`AnalysisError::Singular`]
/// when the IK Jacobian does not exist.
pub fn analyze(m: &Manipulator, tcp: [f64; 3]) -> Result<PoseAnalysis, AnalysisError> {
    analyze_with_seed(m, tcp, YawSeed::Reference)
}

/// As [`analyze`], with a yaw seed (e.g. the previous pose's on a path).
///
/// ```
/// use axisym::{analysis, ik::YawSeed};
/// let m = axisym::presets::get("symmetric-parallel").unwrap();
/// let a = analysis::analyze(&m, [1.5, 0.0, 0.0]).unwrap();
/// let b = analysis::analyze_with_seed(&m, [1.51, 0.0, 0.0], YawSeed::Near(a.configuration.phi)).unwrap();
/// assert!((b.configuration.phi - a.configuration.phi).abs() < 0.05);
/// ```
///
/// # Errors
///
/// As [`analyze`].
pub fn analyze_with_seed(
    m: &Manipulator,
    tcp: [f64; 3],
    seed: YawSeed,
) -> Result<PoseAnalysis, AnalysisError> {
    let sol = crate::ik::semi_numerical::solve(m, tcp, seed)?;
    analyze_configuration(m, &Configuration::new(tcp, sol))
}

/// Analyses a configuration (which should close: from the IK or the FK).
///
/// ```
/// let m = axisym::presets::get("triangular-411-a").unwrap();
/// let c = axisym::analysis::Configuration::from(m.home());
/// let a = axisym::analysis::analyze_configuration(&m, &c).unwrap();
/// assert!(a.fk.is_some());
/// ```
///
/// # Errors
///
/// [`AnalysisError::NonFinite`], or [`AnalysisError::Singular`] where the IK
/// Jacobian does not exist (an inverse singularity).
pub fn analyze_configuration(
    m: &Manipulator,
    c: &Configuration,
) -> Result<PoseAnalysis, AnalysisError> {
    c.check()?;
    let d = jacobian::differentials(m, c);
    let singularity = singularities::report_from(m, c, &d);
    let ik = jacobian::ik_from(m, c, &d, singularity.inverse)?;
    let fk = jacobian::fk_from(m, &d, singularity.direct).ok();
    let conditioning = merit::Conditioning::of(&ik).ok_or(AnalysisError::Singular(
        Singularity::ArmLinkCollinear {
            arm: singularity.arm_link.arm,
            link: singularity.arm_link.link,
            sin_qd: singularity.arm_link.sin_qd,
        },
    ))?;
    Ok(PoseAnalysis {
        configuration: *c,
        ik,
        fk,
        conditioning,
        singularity,
    })
}
