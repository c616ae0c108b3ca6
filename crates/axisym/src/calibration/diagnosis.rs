//! When a calibration failed: the checks run on every fit, their bounds,
//! and what each failure tells the user to do.

use super::accuracy::Accuracy;
use super::identifiability::Spectrum;
use super::parameters::ErrorModel;
use super::setup::Setup;
use nalgebra::{DMatrix, DVector};

/// Largest condition number `σ_1/σ_r` of the scaled identification
/// Jacobian (the directions the data see) for a fit to count as well
/// determined. Beyond it the weakest direction is known 10⁵ times less
/// well, relative to its effect, than the best one: a change of the
/// measurement noise by one part moves it by 10⁵ parts, and the fit is at
/// the mercy of the prior, of the noise and of any error outside the model.
pub const CONDITION_LIMIT: f64 = 1e5;

/// The residual standard deviation per axis may exceed
/// [`super::Options::noise`] by this factor before the fit counts as not
/// fitting the data.
pub const NOISE_FACTOR: f64 = 3.0;

/// The predicted RMS TCP error over the region may exceed `√3 σ` (the
/// measurement noise as a TCP error, with `σ` the larger of the residual
/// standard deviation and a fifth of [`super::Options::noise`]) by this
/// factor before the calibration counts as too inaccurate on poses not
/// measured.
pub const ACCURACY_FACTOR: f64 = 3.0;

/// A reason to distrust a calibration. [`super::Calibration::failures`]
/// lists every one that applies; none means the fit converged, the data
/// determine the parameters, the residual is at the expected noise and the
/// accuracy predicted over the region is close to it.
///
/// ```
/// let f = axisym::calibration::Failure::NotConverged { iterations: 100 };
/// assert!(f.to_string().contains("100"));
/// ```
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Failure {
    /// Levenberg–Marquardt stopped before the cost stopped decreasing.
    NotConverged {
        /// Iterations made.
        iterations: usize,
    },
    /// The condition number exceeds [`CONDITION_LIMIT`] in a least-squares
    /// fit (without a prior; with one, the weakly seen directions are held
    /// near the drawing and [`Failure::Inaccurate`] says what they cost).
    IllConditioned {
        /// The condition number.
        condition: f64,
        /// The bound.
        limit: f64,
        /// The parameters with the largest components of the weakest
        /// direction.
        parameters: Vec<String>,
    },
    /// The residual standard deviation exceeds [`NOISE_FACTOR`] times the
    /// expected noise.
    ResidualAboveNoise {
        /// The residual standard deviation per axis (m).
        sigma: f64,
        /// The expected noise per axis (m).
        noise: f64,
        /// The rows with the largest residuals, largest first (numbered from 1,
        /// or by [`super::Options::row_numbers`]).
        rows: Vec<usize>,
    },
    /// The TCP error predicted over the region, clear of singularities
    /// ([`super::Accuracy::clear_rms`]), exceeds [`ACCURACY_FACTOR`] times
    /// the noise level.
    Inaccurate {
        /// Predicted RMS over the region clear of singularities (m).
        predicted: f64,
        /// The noise level it is compared with, `√3 σ` (m).
        level: f64,
        /// The parameters that contribute most, with their standard
        /// deviations (m or rad).
        parameters: Vec<(String, f64)>,
    },
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::NotConverged { iterations } => write!(
                f,
                "the fit did not converge in {iterations} iterations: the nominal model may be \
                 far from the robot, or the readings belong to another assembly; check the \
                 robot file and the units (--degrees)"
            ),
            Failure::IllConditioned {
                condition,
                limit,
                parameters,
            } => write!(
                f,
                "the measurements hardly see some parameters: condition number {condition:.3e} \
                 (bound {limit:.0e}), weakest direction mostly {}; measure at poses chosen by \
                 `--plan` (or fix these parameters with --fix)",
                parameters.join(", ")
            ),
            Failure::ResidualAboveNoise { sigma, noise, rows } => write!(
                f,
                "the calibrated model does not fit the measurements: residual {sigma:.3e} m per \
                 axis, more than {NOISE_FACTOR} times the expected noise {noise:.3e} m (--noise); \
                 largest residuals at rows {}: check them (outliers: --outliers 5), the readings' \
                 units and the robot file",
                rows.iter()
                    .map(|r| r.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            Failure::Inaccurate {
                predicted,
                level,
                parameters,
            } => write!(
                f,
                "poses not measured will be worse than the fit: predicted TCP error {predicted:.3e} \
                 m RMS over the region (clear of singularities), more than {ACCURACY_FACTOR} times the noise level \
                 {level:.3e} m; weakly determined: {}; measure at poses chosen by `--plan` over \
                 the region of use",
                parameters
                    .iter()
                    .map(|(n, s)| format!("{n} ± {s:.1e}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        }
    }
}

/// What [`diagnose`] looks at.
pub(super) struct Diagnosis<'a> {
    pub(super) model: &'a ErrorModel,
    pub(super) setup: &'a Setup,
    /// Whether the fit converged, and in how many iterations.
    pub(super) converged: bool,
    pub(super) iterations: usize,
    /// The spectrum of the measurements alone.
    pub(super) spectrum: &'a Spectrum,
    /// The residual standard deviation per axis (m).
    pub(super) sigma: Option<f64>,
    /// The residuals' lengths (m) and their rows.
    pub(super) residuals: &'a [f64],
    pub(super) rows: &'a [usize],
    pub(super) noise: f64,
    pub(super) predicted: Option<&'a Accuracy>,
    /// Every parameter's standard deviation (by the model's index).
    pub(super) std_devs: &'a [Option<f64>],
    pub(super) cov: Option<&'a DMatrix<f64>>,
    pub(super) prior: bool,
}

/// Every [`Failure`] that applies.
pub(super) fn diagnose(d: &Diagnosis) -> Vec<Failure> {
    let mut out = Vec::new();
    if !d.converged {
        out.push(Failure::NotConverged {
            iterations: d.iterations,
        });
    }
    let values = &d.spectrum.values;
    // with a prior the weak directions are held by it: what matters is
    // the accuracy they leave, checked below
    if let (Some(&first), Some(&last), false) = (values.first(), values.last(), d.prior) {
        let condition = first / last;
        if condition > CONDITION_LIMIT {
            let v = d
                .spectrum
                .directions
                .last()
                .map(|x| x.2.clone())
                .unwrap_or_else(|| DVector::zeros(d.setup.free.len()));
            let mut comps: Vec<(usize, f64)> = v.iter().copied().enumerate().collect();
            comps.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
            let parameters = comps
                .iter()
                .take(4)
                .filter(|c| c.1.abs() > 0.1)
                .map(|c| d.model.parameters()[d.setup.free[c.0]].name.clone())
                .collect();
            out.push(Failure::IllConditioned {
                condition,
                limit: CONDITION_LIMIT,
                parameters,
            });
        }
    }
    let sigma = d.sigma;
    if let Some(s) = sigma {
        if s > NOISE_FACTOR * d.noise {
            let norms = d.residuals;
            let mut order: Vec<usize> = (0..norms.len()).collect();
            order.sort_by(|&a, &b| norms[b].total_cmp(&norms[a]));
            out.push(Failure::ResidualAboveNoise {
                sigma: s,
                noise: d.noise,
                rows: order.iter().take(5).map(|&k| d.rows[k]).collect(),
            });
        }
    }
    if let (Some(p), Some(cov)) = (d.predicted, d.cov) {
        let level = 3f64.sqrt() * sigma.unwrap_or(0.0).max(0.2 * d.noise);
        // the poses clear of singularities, where a plan measures: near
        // one the error grows whatever the calibration (said apart)
        let predicted = if p.poses > p.near_singular {
            p.clear_rms
        } else {
            p.rms
        };
        if predicted > ACCURACY_FACTOR * level {
            // the parameters with the largest TCP effect of their
            // uncertainty: column norm × standard deviation (scaled)
            let mut contrib: Vec<(usize, f64)> = (0..d.setup.free.len())
                .map(|k| (k, cov[(k, k)].max(0.0)))
                .collect();
            contrib.sort_by(|a, b| b.1.total_cmp(&a.1));
            let parameters = contrib
                .iter()
                .take(4)
                .filter_map(|&(k, _)| {
                    let i = d.setup.free[k];
                    d.std_devs[i].map(|s| (d.model.parameters()[i].name.clone(), s))
                })
                .collect();
            out.push(Failure::Inaccurate {
                predicted,
                level,
                parameters,
            });
        }
    }
    out
}
