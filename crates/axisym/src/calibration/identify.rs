//! Identification: Levenberg–Marquardt on the TCP residuals.
//!
//! The residual of a measurement is `fk(q; p) − x`: the TCP that the model
//! with parameters `p` gives the readings `q`, minus the measured one. It is
//! what the measuring instrument sees, so with independent, isotropic
//! measurement noise least squares on it is the maximum-likelihood
//! estimate, and the RMS reported is in the units a user checks. (Residuals
//! of the link-closure equations with one unknown yaw per measurement would
//! avoid solving the forward kinematics but weigh the rows by how the links
//! happen to be inclined.) The forward kinematics of each row is Newton on
//! the four closure equations started from the row's pose at the previous
//! parameters — at the nominal ones, the library's forward kinematics of
//! the reading, on home's assembly — so every row stays on its assembly
//! while the parameters move.
//!
//! The rounds (outliers dropped one at a time, the noise that weighs the
//! prior refitted until it agrees with the residuals) are here; one fit is
//! in the module `fit`, what it moves in `setup`, the robot's spread about
//! the drawing in `spread`, the checks in `diagnosis`.

use super::accuracy::{self, Accuracy};
use super::closure::Geometry;
use super::covariance::Covariance;
use super::diagnosis::{diagnose, Diagnosis, Failure};
use super::error::{CalibrationError, SkippedRow};
use super::fit::{fit_staged, PriorRows, Stage, SIGMA_AGREEMENT};
use super::identifiability::{Gauge, Observability};
use super::measurement::Measurement;
use super::parameters::ErrorModel;
use super::prior::Prior;
use super::region::Region;
use super::rows::{error_of, norm3, start_pose, Row};
use super::setup::{carried_thetas, structural_rank, Setup};
use super::spread::Spread;
use crate::{Manipulator, ManipulatorSpec};
use nalgebra::DMatrix;

/// How to identify.
///
/// ```
/// let o = axisym::calibration::Options::default();
/// assert!(o.fix.is_empty() && o.outliers.is_none());
/// assert!(o.prior.is_some() && o.noise == 50e-6);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Parameters to keep at their nominal values, by name or prefix
    /// (`arm1.link2.a`, `arm3.*`; see [`ErrorModel::select`]).
    pub fix: Vec<String>,
    /// Largest number of Levenberg–Marquardt iterations (per fit).
    pub max_iterations: usize,
    /// Drop the measurement with the largest residual while it exceeds
    /// this many times the median residual, fitting again after each (so
    /// one outlier costs one row; at most a quarter of the rows).
    /// `None`: keep every measurement.
    pub outliers: Option<f64>,
    /// Skip the rows that cannot be used (non-finite values, readings that
    /// do not assemble, a TCP far from the model) instead of failing, and
    /// report them in [`Calibration::skipped`].
    pub skip_bad_rows: bool,
    /// A measured TCP farther than this times the manipulator's scale from
    /// where the nominal model puts its readings is rejected as unreachable.
    pub gross: f64,
    /// The expected measurement noise, standard deviation per axis (m):
    /// the first weight of the prior, and the level a residual must stay
    /// near ([`Failure::ResidualAboveNoise`]). Default 50 µm.
    pub noise: f64,
    /// The drawing's build tolerance as a prior (a MAP fit, see
    /// [`Prior`]); `None`: plain least squares. Default
    /// [`Prior::default`].
    pub prior: Option<Prior>,
    /// Where the accuracy is predicted ([`Calibration::predicted`]);
    /// `None`: [`Region::of`] the nominal manipulator.
    pub region: Option<Region>,
    /// The number each measurement goes by in errors, skipped and dropped
    /// rows, residuals and failures, one per measurement (e.g. its line in
    /// a file, as `axisym calibrate` gives them); `None`: its position,
    /// from 1.
    pub row_numbers: Option<Vec<usize>>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            fix: Vec::new(),
            max_iterations: 100,
            outliers: None,
            skip_bad_rows: false,
            gross: 0.1,
            noise: 50e-6,
            prior: Some(Prior::default()),
            region: None,
            row_numbers: None,
        }
    }
}

/// The TCP errors of the used measurements under one model.
#[derive(Debug, Clone, PartialEq)]
pub struct Residuals {
    /// The rows of the used measurements, in input order (from 1, or by
    /// [`Options::row_numbers`]).
    pub rows: Vec<usize>,
    /// Their errors, model minus measurement (m).
    pub errors: Vec<[f64; 3]>,
    /// `sqrt(mean |e|²)` (m).
    pub rms: f64,
    /// The largest `|e|` (m).
    pub max: f64,
    /// The row (from 1) with the largest error.
    pub max_row: usize,
}

impl Residuals {
    fn new(rows: Vec<usize>, errors: Vec<[f64; 3]>) -> Self {
        let norms: Vec<f64> = errors.iter().map(|e| norm3(*e)).collect();
        let rms = (norms.iter().map(|n| n * n).sum::<f64>() / norms.len().max(1) as f64).sqrt();
        let (k, max) = norms
            .iter()
            .copied()
            .enumerate()
            .fold((0, 0.0), |acc, (k, n)| if n > acc.1 { (k, n) } else { acc });
        Residuals {
            max_row: rows.get(k).copied().unwrap_or(0),
            rows,
            errors,
            rms,
            max,
        }
    }

    /// `|e|` of every used row (m).
    pub fn norms(&self) -> Vec<f64> {
        self.errors.iter().map(|e| norm3(*e)).collect()
    }
}

/// One parameter's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// Its name ([`ErrorModel::parameters`]).
    pub name: String,
    /// The nominal value (m or rad).
    pub nominal: f64,
    /// The calibrated value.
    pub value: f64,
    /// Its standard deviation (m or rad) from the covariance of the
    /// estimate's error: `s² (JᵀJ)⁺` over the identifiable directions for
    /// least squares; with a prior, the posterior `H⁻¹ = (σ⁻² JᵀJ + T⁻²)⁻¹`
    /// widened or narrowed along the directions the prior holds by the
    /// robot's spread about the drawing estimated from the fit,
    /// `H⁻¹ + H⁻¹ (K − I) T⁻² H⁻¹` (see the calibration chapter of the
    /// guide); `None` for a fixed parameter or when there are no redundant
    /// measurements.
    pub std_dev: Option<f64>,
    /// Whether the fit could move it (not fixed by the user or by the
    /// offset/θ gauge, seen by the data).
    pub free: bool,
    /// The norm of its column of the identification Jacobian at the nominal
    /// parameters (m/m or m/rad), by which the fit scales it; 0 when not
    /// free. A gauge direction `t` (in parameter units) is kept at its
    /// nominal value in this metric: `Σ t_i · norm_i² · (value_i −
    /// nominal_i) = 0`.
    pub column_norm: f64,
}

/// The outcome of [`identify`].
#[derive(Debug, Clone)]
pub struct Calibration {
    /// The calibrated description: geometry, offsets, home recomputed (the
    /// same readings), description saying how it was obtained.
    pub spec: ManipulatorSpec,
    /// It, validated.
    pub manipulator: Manipulator,
    /// Every parameter.
    pub estimates: Vec<Estimate>,
    /// The directions fixed at their nominal values.
    pub gauges: Vec<Gauge>,
    /// Figures of the used measurements at the calibrated parameters.
    pub observability: Observability,
    /// Errors of the nominal model.
    pub before: Residuals,
    /// Errors of the calibrated model.
    pub after: Residuals,
    /// Rows dropped as outliers (from 1), in the order they were dropped.
    pub dropped: Vec<usize>,
    /// Rows skipped as unusable.
    pub skipped: Vec<SkippedRow>,
    /// Levenberg–Marquardt iterations, over every round.
    pub iterations: usize,
    /// Residual standard deviation per axis (m): `sqrt(SSR / (3n − r))`,
    /// with `r` the effective number of parameters the data determine.
    pub sigma: Option<f64>,
    /// The covariance of the parameters' error and the model error the
    /// fit found: what predicts the TCP error at any pose
    /// ([`Covariance::predictor`]); `None` without redundant measurements.
    pub covariance: Option<Covariance>,
    /// The TCP error to expect on poses not measured, over
    /// [`Options::region`]; `None` without redundant measurements or when
    /// no configuration of the region is usable.
    pub predicted: Option<Accuracy>,
    /// Why the calibration should not be trusted; empty when it succeeded.
    pub failures: Vec<Failure>,
}

impl Calibration {
    /// Whether any [`Failure`] applies.
    pub fn failed(&self) -> bool {
        !self.failures.is_empty()
    }
}

/// Identifies the parameters of [`ErrorModel::new`]`(nominal)` from
/// measurements.
///
/// The encoder offset of an arm and the `θ` of its links are one direction
/// for a TCP measurement (only `q + offset + θ` is seen): the offset carries
/// it, the `θ` of the arm's first distinct link stays nominal (on the
/// coupled arm the other link's `θ` carries their difference). Fixing an
/// arm's offset (`fix`) frees that `θ` instead.
///
/// See the [module](super) documentation for an example.
///
/// # Errors
///
/// [`CalibrationError::NonFinite`], [`CalibrationError::NotAssembled`] or
/// [`CalibrationError::Unreachable`] naming the first bad row (unless
/// [`Options::skip_bad_rows`]), [`CalibrationError::TooFewMeasurements`],
/// [`CalibrationError::TooManySkipped`] when skipping left too few,
/// [`CalibrationError::UnknownParameter`] for a name to fix,
/// [`CalibrationError::LostAssembly`] when the fit leaves the measurements'
/// assembly, [`CalibrationError::Model`] when the result is not a valid
/// manipulator, [`CalibrationError::InvalidOption`].
pub fn identify(
    nominal: &Manipulator,
    measurements: &[Measurement],
    options: &Options,
) -> Result<Calibration, CalibrationError> {
    if !(options.gross > 0.0) {
        return Err(CalibrationError::InvalidOption {
            option: "gross",
            rule: "a positive fraction of the scale",
        });
    }
    if options
        .outliers
        .is_some_and(|k| !(k > 1.0 && k.is_finite()))
    {
        return Err(CalibrationError::InvalidOption {
            option: "outliers",
            rule: "a finite factor above 1 times the median residual",
        });
    }
    if !(options.noise > 0.0 && options.noise.is_finite()) {
        return Err(CalibrationError::InvalidOption {
            option: "noise",
            rule: "a positive, finite standard deviation (m)",
        });
    }
    if let Some(p) = &options.prior {
        p.check()?;
    }
    let region = options.region.unwrap_or_else(|| Region::of(nominal));
    region.check()?;
    if options
        .row_numbers
        .as_ref()
        .is_some_and(|r| r.len() != measurements.len())
    {
        return Err(CalibrationError::InvalidOption {
            option: "row_numbers",
            rule: "one number per measurement",
        });
    }
    let number = |k: usize| options.row_numbers.as_ref().map_or(k + 1, |r| r[k]);
    let model = ErrorModel::new(nominal);
    let user_fixed = model.select(&options.fix)?;
    let carried = carried_thetas(&model, &user_fixed);
    let mut fixed = user_fixed.clone();
    fixed.extend(carried.iter().copied());
    let nominal_values = model.values(nominal.spec());
    let scale = nominal.scale();

    // usable rows and their nominal poses
    let mut rows = Vec::new();
    let mut skipped = Vec::new();
    for (k, meas) in measurements.iter().enumerate() {
        match start_pose(nominal, meas, number(k), options.gross * scale) {
            Ok(pose) => rows.push(Row {
                number: number(k),
                meas: *meas,
                pose,
                nominal: pose,
            }),
            Err(error) if options.skip_bad_rows => skipped.push(SkippedRow {
                row: number(k),
                error,
            }),
            Err(error) => return Err(error),
        }
    }
    let identifiable = structural_rank(&model, &fixed, &nominal_values);
    if !skipped.is_empty() && (rows.is_empty() || 3 * rows.len() < identifiable) {
        return Err(CalibrationError::TooManySkipped {
            usable: rows.len(),
            total: measurements.len(),
            needed: identifiable.div_ceil(3).max(1),
            skipped,
        });
    }
    let geometry = Geometry::new(&model, &nominal_values);
    let before = Residuals::new(
        rows.iter().map(|r| r.number).collect(),
        rows.iter().map(|r| error_of(&r.meas, r.pose)).collect(),
    );

    let mut values = nominal_values.clone();
    let mut dropped = Vec::new();
    let mut iterations = 0;
    let max_drops = rows.len() / 4;
    let (setup, fit, sigma_w) = loop {
        // every round starts from the nominal model: a round with an
        // outlier may have pulled the parameters along weakly seen
        // directions
        values.copy_from_slice(&nominal_values);
        for row in rows.iter_mut() {
            row.pose = row.nominal;
        }
        let setup = Setup::new(&model, &geometry, &rows, &fixed, &carried, &nominal_values)?;
        let weights = options.prior.map(|p| {
            setup
                .free
                .iter()
                .map(|&i| 1.0 / p.of(model.parameters()[i].kind))
                .collect::<Vec<f64>>()
        });
        // the prior weighs the data by the noise: estimated from the
        // residuals, refitted until it agrees with the weight used
        let mut sigma_w = options.noise;
        let mut rounds = 0;
        let fit = loop {
            let prior = weights.as_ref().map(|w| PriorRows {
                nominal: &nominal_values,
                weights: w.iter().map(|w| w * sigma_w).collect(),
            });
            let (f, lost) = fit_staged(
                &Stage {
                    model: &model,
                    setup: &setup,
                    nominal: &nominal_values,
                    min_rows: identifiable.div_ceil(3).max(1),
                    max_iterations: options.max_iterations,
                    scale,
                    prior: prior.as_ref(),
                    noise: options.noise,
                },
                &mut values,
                &mut rows,
            )?;
            for row in lost {
                let error = CalibrationError::LostAssembly { row };
                if !options.skip_bad_rows {
                    return Err(error);
                }
                skipped.push(SkippedRow { row, error });
            }
            iterations += f.iterations;
            rounds += 1;
            let Some(s) = f.sigma else { break f };
            if prior.is_none() || rounds >= 8 {
                break f;
            }
            let next = s.max(1e-12 * scale);
            if (next / sigma_w - 1.0).abs() < SIGMA_AGREEMENT {
                break f;
            }
            sigma_w = next;
        };
        let Some(factor) = options.outliers else {
            break (setup, fit, sigma_w);
        };
        let norms: Vec<f64> = fit.errors.iter().map(|e| norm3(*e)).collect();
        let mut sorted = norms.clone();
        sorted.sort_by(f64::total_cmp);
        let median = sorted[sorted.len() / 2];
        let worst = norms
            .iter()
            .copied()
            .enumerate()
            .fold((0, 0.0), |acc, (k, n)| if n > acc.1 { (k, n) } else { acc });
        if !(worst.1 > factor * median) || dropped.len() >= max_drops {
            break (setup, fit, sigma_w);
        }
        dropped.push(rows.remove(worst.0).number);
    };
    let used: Vec<usize> = rows.iter().map(|r| r.number).collect();
    let after = Residuals::new(used.clone(), fit.errors.clone());
    let sigma = fit.sigma;
    let prior_used = options.prior.is_some();

    // covariance of the scaled free parameters: σ² Σ v vᵀ / s² over the
    // directions of the fit (with a prior: the posterior, the prior rows
    // weighed by the σ used, which agrees with the one estimated to
    // SIGMA_AGREEMENT; the estimate itself, as it is the noise: the σ used
    // was estimated at the previous round's prior weight, a little too
    // strong from a start at `noise`, and comes out ~15 % too large)
    let nf = setup.free.len();
    let sigma_c = if prior_used {
        Some(sigma.unwrap_or(sigma_w))
    } else {
        sigma
    };
    let cov = sigma_c.map(|s| {
        let mut c = DMatrix::zeros(nf, nf);
        for (sv, _, v) in &fit.full.directions {
            c += v * v.transpose() * (s * s / (sv * sv));
        }
        c
    });
    // with a prior, what the estimate's error is when the robot departs
    // from the drawing by other than its tolerance
    let spread = match (&options.prior, &cov) {
        (Some(p), Some(c)) => Some(Spread::estimate(
            &model,
            &setup,
            p,
            c,
            &values,
            &nominal_values,
        )),
        _ => None,
    };
    let cov = match (cov, &spread) {
        (Some(c), Some(s)) => Some(s.error_covariance(&c)),
        (c, _) => c,
    };
    let mut estimates: Vec<Estimate> = model
        .parameters()
        .iter()
        .enumerate()
        .map(|(i, p)| Estimate {
            name: p.name.clone(),
            nominal: nominal_values[i],
            value: values[i],
            std_dev: None,
            free: false,
            column_norm: 0.0,
        })
        .collect();
    for (k, &i) in setup.free.iter().enumerate() {
        estimates[i].free = true;
        estimates[i].column_norm = setup.scales[k];
        estimates[i].std_dev = cov
            .as_ref()
            .map(|c| c[(k, k)].max(0.0).sqrt() / setup.scales[k]);
    }

    let mut spec = model.apply(nominal, &values)?;
    spec.description = format!(
        "{} calibrated by `axisym calibrate` from {} measurements ({} used): TCP error RMS \
         {:.3e} m before, {:.3e} m after; largest {:.3e} m before, {:.3e} m after.{}",
        nominal.name(),
        measurements.len(),
        rows.len(),
        before.rms,
        after.rms,
        before.max,
        after.max,
        if nominal.spec().description.is_empty() {
            String::new()
        } else {
            format!(" Nominal: {}", nominal.spec().description)
        }
    );
    let manipulator = Manipulator::new(spec.clone())?;
    let m_rows = 3 * rows.len();
    let observability = Observability::from_singular_values(&fit.data.values, m_rows);
    let mut gauges = setup.gauges.clone();
    for (n, u) in fit.unexcited.iter().enumerate() {
        let mut g = setup.unnamed(&model, u, n + 1);
        if prior_used {
            g.description = "a combination these measurements do not see to first order at \
                             the nominal parameters (a special geometry, or too little variety \
                             in the poses): held near the drawing by the prior"
                .into();
        }
        gauges.push(g);
    }
    // in parameter units, named, with the model error the residuals show
    let covariance = match (&cov, sigma_c) {
        (Some(c), Some(s)) => {
            let nf = setup.free.len();
            let mut matrix = Vec::with_capacity(nf * nf);
            for r in 0..nf {
                for k in 0..nf {
                    matrix.push(c[(r, k)] / (setup.scales[r] * setup.scales[k]));
                }
            }
            Some(Covariance {
                parameters: setup
                    .free
                    .iter()
                    .map(|&i| model.parameters()[i].name.clone())
                    .collect(),
                matrix,
                sigma: s,
                noise: options.noise,
                model_error: Covariance::model_error_of(s, options.noise, fit.residual_dof),
            })
        }
        _ => None,
    };
    let predicted = covariance
        .as_ref()
        .and_then(|c| c.predictor(&manipulator).ok())
        .and_then(|p| accuracy::predict(&p, &region));
    let std_devs: Vec<Option<f64>> = estimates.iter().map(|e| e.std_dev).collect();
    let failures = diagnose(&Diagnosis {
        model: &model,
        setup: &setup,
        converged: fit.converged,
        iterations: fit.iterations,
        spectrum: &fit.data,
        sigma: fit.sigma,
        residuals: &after.norms(),
        rows: &after.rows,
        noise: options.noise,
        predicted: predicted.as_ref(),
        std_devs: &std_devs,
        cov: cov.as_ref(),
        prior: prior_used,
    });
    Ok(Calibration {
        spec,
        manipulator,
        estimates,
        gauges,
        observability,
        before,
        after,
        dropped,
        skipped,
        iterations,
        sigma,
        covariance,
        predicted,
        failures,
    })
}
