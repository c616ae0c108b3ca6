//! Everything about one pose at once: [`analyze`].

use super::configuration::{AnalysisError, Configuration};
use super::{jacobian, merit, singularities};
use crate::manipulator::Manipulator;
use crate::model::singularity::Singularity;
use crate::model::solution::YawSeed;
use crate::solvers::ik::semi_numerical;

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
    let sol = semi_numerical::solve(m, tcp, seed)?;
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
