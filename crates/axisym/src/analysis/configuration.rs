//! The input of every analysis: a closed [`Configuration`], and why a pose
//! could not be analysed ([`AnalysisError`]).

use crate::model::error::IkError;
use crate::model::singularity::Singularity;
use crate::model::solution::IkSolution;
use crate::model::spec::HomeConfiguration;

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

    pub(crate) fn check(&self) -> Result<(), AnalysisError> {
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
