//! The uncertainty a calibration leaves, and the TCP error it predicts at
//! any pose: what `axisym calibrate --predict` writes.
//!
//! At a pose with identification Jacobian `J` (3 × the free parameters,
//! [`super::jacobian`]) the calibrated TCP differs from the real one by
//! `J δp + m`: `δp` the error of the estimate, with covariance `C` from
//! the fit ([`super::Estimate::std_dev`] has its diagonal), and `m` the
//! model error, what the model cannot fit (see [`Covariance::model_error`]).
//! The predicted TCP error there is Gaussian with covariance
//!
//! ```text
//! Σ = J C Jᵀ + s_m² I
//! ```
//!
//! and [`PosePrediction`] gives its root mean square `√tr Σ` (`sigma`) and
//! the 90 % quantile of its length ([`super::bound90`], `bound90`).
//!
//! A [`Covariance`] names its parameters, so it applies to the calibrated
//! robot read back from its file ([`Covariance::predictor`]): the report
//! of `axisym calibrate` keeps it (`covariance` in the JSON), and
//! `--covariance REPORT.json` brings it back.

use super::bound::bound90;
use super::closure::Geometry;
use super::error::CalibrationError;
use super::jacobian::tcp_jacobian;
use super::parameters::ErrorModel;
use crate::analysis::Configuration;
use crate::fk::{self, FkSeed};
use crate::{FkError, IkError, Manipulator};
use nalgebra::{DMatrix, Matrix3};

/// The covariance of a calibration's parameter error and the model error
/// it found, in parameter units.
///
/// ```
/// use axisym::calibration::{Covariance, Measurement};
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let c = Covariance {
///     parameters: vec!["arm1.offset".into()],
///     matrix: vec![1e-8],
///     sigma: 1e-5,
///     noise: 5e-5,
///     model_error: 0.0,
/// };
/// let p = c.predictor(&m).unwrap().at_q(m.home().q).unwrap();
/// // a 0.1 mrad offset error moves the TCP by about a tenth of a millimetre
/// assert!(p.sigma > 1e-5 && p.sigma < 1e-3 && p.bound90 > p.sigma);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Covariance {
    /// The free parameters, by name ([`ErrorModel::parameters`]), in the
    /// order of the matrix.
    pub parameters: Vec<String>,
    /// Their error covariance (m², m·rad, rad²), row by row, n × n.
    pub matrix: Vec<f64>,
    /// The residual standard deviation per axis the fit estimated (m).
    pub sigma: f64,
    /// The expected measurement noise per axis ([`super::Options::noise`], m).
    pub noise: f64,
    /// The model error per axis (m): `√(σ² − noise²)` when the fit's own
    /// residuals are larger than the measurement noise explains (beyond
    /// chance: `σ²` above `noise² (1 + 3 √(2/ν))`, `ν` the residual degrees
    /// of freedom), 0 otherwise. Something the model does not have (a bent
    /// link, backlash, a wrong noise figure) is there on every pose: it is
    /// added to every prediction, and said so.
    pub model_error: f64,
}

/// The TCP error predicted at one pose.
///
/// ```
/// let p = axisym::calibration::PosePrediction {
///     tcp: [1.0, 0.0, 0.0], q: [0.0; 3], phi: 0.0, sigma: 1e-5, bound90: 1.4e-5,
/// };
/// assert!(p.bound90 > p.sigma);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PosePrediction {
    /// The pose's TCP on the calibrated model (m).
    pub tcp: [f64; 3],
    /// Its joint readings (rad).
    pub q: [f64; 3],
    /// Its yaw (rad).
    pub phi: f64,
    /// `√tr Σ`: the RMS of the TCP error there (m).
    pub sigma: f64,
    /// The 90 % quantile of the error's length (m).
    pub bound90: f64,
}

/// Why there is no prediction at a pose.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PoseError {
    /// The inverse kinematics of the TCP failed.
    #[error("{0}")]
    Ik(#[from] IkError),
    /// The forward kinematics of the readings failed.
    #[error("{0}")]
    Fk(#[from] FkError),
    /// The identification Jacobian does not exist there (a direct
    /// singularity).
    #[error("the pose is at a direct singularity: the TCP error is unbounded there")]
    Singular,
}

impl PoseError {
    /// The status word, as the command line writes it (`unreachable`,
    /// `singular`, …).
    ///
    /// ```
    /// assert_eq!(axisym::calibration::PoseError::Singular.status(), "singular");
    /// ```
    pub fn status(&self) -> &'static str {
        match self {
            PoseError::Ik(e) => e.status(),
            PoseError::Fk(e) => e.status(),
            PoseError::Singular => "singular",
        }
    }
}

impl Covariance {
    /// The model error `s_m` that the fit's residual `sigma` and the
    /// expected `noise` imply with `dof` residual degrees of freedom (see
    /// [`Covariance::model_error`]).
    pub(crate) fn model_error_of(sigma: f64, noise: f64, dof: f64) -> f64 {
        let chance = if dof > 0.0 {
            3.0 * (2.0 / dof).sqrt()
        } else {
            f64::INFINITY
        };
        if sigma * sigma > noise * noise * (1.0 + chance) {
            (sigma * sigma - noise * noise).sqrt()
        } else {
            0.0
        }
    }

    /// Checks it against a manipulator and prepares the predictions there.
    ///
    /// # Errors
    ///
    /// [`CalibrationError::UnknownParameter`] for a parameter the
    /// manipulator does not have, [`CalibrationError::Mismatch`] for a
    /// matrix that is not n × n, [`CalibrationError::InvalidOption`] for a
    /// non-finite or negative figure.
    pub fn predictor(&self, m: &Manipulator) -> Result<Predictor, CalibrationError> {
        let n = self.parameters.len();
        if self.matrix.len() != n * n {
            return Err(CalibrationError::Mismatch {
                expected: n * n,
                found: self.matrix.len(),
            });
        }
        let ok = |v: f64| v.is_finite() && v >= 0.0;
        if !self.matrix.iter().all(|v| v.is_finite())
            || !ok(self.sigma)
            || !ok(self.noise)
            || !ok(self.model_error)
        {
            return Err(CalibrationError::InvalidOption {
                option: "covariance",
                rule: "finite figures, σ, noise and model error ≥ 0",
            });
        }
        let model = ErrorModel::new(m);
        let index = self
            .parameters
            .iter()
            .map(|name| {
                model
                    .index(name)
                    .ok_or_else(|| CalibrationError::UnknownParameter {
                        name: name.clone(),
                        example: model.parameters()[0].name.clone(),
                    })
            })
            .collect::<Result<Vec<usize>, _>>()?;
        let values = model.values(m.spec());
        let matrix = DMatrix::from_row_slice(n, n, &self.matrix);
        let matrix = (&matrix + matrix.transpose()) * 0.5;
        Ok(Predictor {
            m: m.clone(),
            geometry: Geometry::new(&model, &values),
            index,
            matrix,
            model_error: self.model_error,
        })
    }
}

/// A [`Covariance`] on a manipulator: predictions at any pose.
#[derive(Debug, Clone)]
pub struct Predictor {
    m: Manipulator,
    geometry: Geometry,
    index: Vec<usize>,
    matrix: DMatrix<f64>,
    model_error: f64,
}

impl Predictor {
    /// The prediction at a TCP (its IK on home's assembly).
    ///
    /// # Errors
    ///
    /// [`PoseError::Ik`], [`PoseError::Singular`].
    pub fn at_tcp(&self, tcp: [f64; 3]) -> Result<PosePrediction, PoseError> {
        let sol = crate::ik::solve(&self.m, tcp)?;
        self.at_configuration(&Configuration::new(tcp, sol))
    }

    /// The prediction at joint readings (their FK on home's assembly).
    ///
    /// # Errors
    ///
    /// [`PoseError::Fk`], [`PoseError::Singular`].
    pub fn at_q(&self, q: [f64; 3]) -> Result<PosePrediction, PoseError> {
        let x = fk::solve(&self.m, q, FkSeed::Home)?;
        self.at_configuration(&Configuration {
            tcp: x.tcp,
            q,
            phi: x.phi,
        })
    }

    /// The prediction at a configuration of the manipulator.
    ///
    /// # Errors
    ///
    /// [`PoseError::Singular`].
    pub fn at_configuration(&self, c: &Configuration) -> Result<PosePrediction, PoseError> {
        let sigma = self.covariance_at(c).ok_or(PoseError::Singular)?;
        let bound = bound90(&sigma).ok_or(PoseError::Singular)?;
        Ok(PosePrediction {
            tcp: c.tcp,
            q: c.q,
            phi: c.phi,
            sigma: sigma.trace().max(0.0).sqrt(),
            bound90: bound,
        })
    }

    /// The Jacobian over the covariance's parameters (3 × n, parameter
    /// units) at a configuration; `None` at a direct singularity.
    pub(crate) fn jacobian(&self, c: &Configuration) -> Option<DMatrix<f64>> {
        let pose = [c.tcp[0], c.tcp[1], c.tcp[2], c.phi];
        let j = tcp_jacobian(&self.geometry, c.q, pose)?;
        Some(DMatrix::from_fn(3, self.index.len(), |r, k| {
            j[(r, self.index[k])]
        }))
    }

    /// `Σ = J C Jᵀ + s_m² I` at a configuration.
    pub(crate) fn covariance_at(&self, c: &Configuration) -> Option<Matrix3<f64>> {
        let j = self.jacobian(c)?;
        let s = &j * &self.matrix * j.transpose();
        let mut out = Matrix3::from_fn(|r, k| 0.5 * (s[(r, k)] + s[(k, r)]));
        for k in 0..3 {
            out[(k, k)] += self.model_error * self.model_error;
        }
        out.iter().all(|v| v.is_finite()).then_some(out)
    }

    /// The parameter covariance (n × n, parameter units).
    pub(crate) fn matrix(&self) -> &DMatrix<f64> {
        &self.matrix
    }

    /// The model error per axis (m).
    pub(crate) fn model_error(&self) -> f64 {
        self.model_error
    }

    /// The manipulator.
    pub(crate) fn manipulator(&self) -> &Manipulator {
        &self.m
    }
}
