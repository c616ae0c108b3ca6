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
//! The steps are Levenberg–Marquardt steps in column-scaled coordinates,
//! computed from the SVD of the Jacobian with the unidentifiable directions
//! projected out, so the parameters never move along them.

use super::accuracy::{self, Accuracy};
use super::closure::Geometry;
use super::diagnosis::{Failure, ACCURACY_FACTOR, CONDITION_LIMIT, NOISE_FACTOR};
use super::error::{CalibrationError, SkippedRow};
use super::identifiability::{self, Gauge, Observability};
use super::jacobian::tcp_jacobian;
use super::measurement::Measurement;
use super::parameters::{ErrorModel, Kind};
use super::prior::Prior;
use super::region::Region;
use crate::fk::{self, FkSeed};
use crate::{Manipulator, ManipulatorSpec};
use nalgebra::{DMatrix, DVector};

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
    let g = Geometry::new(&model, &values);
    let predicted = cov
        .as_ref()
        .and_then(|c| accuracy::predict(&manipulator, &g, &setup.free, &setup.scales, c, &region));
    let failures = diagnose(&Diagnosis {
        model: &model,
        setup: &setup,
        fit: &fit,
        after: &after,
        noise: options.noise,
        predicted: predicted.as_ref(),
        estimates: &estimates,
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
        predicted,
        failures,
    })
}

/// Bounds of [`Spread`]'s factors.
const SPREAD_BOUNDS: [f64; 2] = [0.1, 10.0];

/// How far the robot departs from the drawing, as a factor `κ` of the
/// prior's tolerance for each kind of parameter (lengths, link angles,
/// encoder offsets), estimated from the fit (empirical Bayes), and the
/// error covariance of the MAP estimate that follows.
///
/// The posterior covariance `H⁻¹ = (A + P⁻¹)⁻¹` (`A = σ⁻² JᵀJ`, `P` the
/// prior's) is the estimate's expected squared error when the robot's
/// deviations from the drawing are as the prior says. When they are `κ`
/// times that (`D = κ² P`), the error of the same estimate has the
/// covariance `H⁻¹ (A + P⁻¹ D P⁻¹) H⁻¹ = H⁻¹ + H⁻¹ (K − I) P⁻¹ H⁻¹`
/// (`K` the diagonal of the `κ²`): wider along the directions the prior
/// holds when the robot is further off than the tolerance, narrower when
/// it is closer; the directions the data determine are unchanged. Per
/// parameter, with `f = 1 − var/t²` the part of its variance the data
/// determine, the fitted deviation `d` has `E[(d/t)²] = f² κ² + f (1 − f)`:
/// `κ²` of a kind is `(Σ (d/t)² − Σ f (1 − f)) / Σ f²` over its free
/// parameters, within [`SPREAD_BOUNDS`]; 1 (the prior as given) when the
/// data determine less than one parameter of the kind (`Σ f² < 1`).
struct Spread {
    /// `κ²` of every free parameter.
    kappa2: Vec<f64>,
    /// `1 / (t_k · scale_k)²`: the prior's information in scaled
    /// coordinates.
    information: Vec<f64>,
}

impl Spread {
    fn estimate(
        model: &ErrorModel,
        setup: &Setup,
        prior: &Prior,
        cov: &DMatrix<f64>,
        values: &[f64],
        nominal: &[f64],
    ) -> Self {
        let kinds = |i: usize| match model.parameters()[i].kind {
            Kind::Theta => 1,
            Kind::Offset => 2,
            _ => 0,
        };
        let mut sums = [[0.0_f64; 3]; 3];
        for (k, &i) in setup.free.iter().enumerate() {
            let t = prior.of(model.parameters()[i].kind);
            let var = cov[(k, k)].max(0.0) / (setup.scales[k] * setup.scales[k]);
            let f = (1.0 - var / (t * t)).clamp(0.0, 1.0);
            let d = (values[i] - nominal[i]) / t;
            let s = &mut sums[kinds(i)];
            s[0] += d * d;
            s[1] += f * (1.0 - f);
            s[2] += f * f;
        }
        let factor = sums.map(|[d2, ff, f2]| {
            if f2 >= 1.0 {
                ((d2 - ff) / f2).clamp(SPREAD_BOUNDS[0].powi(2), SPREAD_BOUNDS[1].powi(2))
            } else {
                1.0
            }
        });
        let kappa2 = setup.free.iter().map(|&i| factor[kinds(i)]).collect();
        let information = setup
            .free
            .iter()
            .enumerate()
            .map(|(k, &i)| {
                let t = prior.of(model.parameters()[i].kind);
                1.0 / (t * setup.scales[k]).powi(2)
            })
            .collect();
        Spread {
            kappa2,
            information,
        }
    }

    /// `H⁻¹ + H⁻¹ (K − I) P⁻¹ H⁻¹` from the posterior covariance `H⁻¹`.
    fn error_covariance(&self, posterior: &DMatrix<f64>) -> DMatrix<f64> {
        let n = posterior.nrows();
        let middle = DMatrix::from_fn(n, n, |r, c| {
            if r == c {
                (self.kappa2[r] - 1.0) * self.information[r]
            } else {
                0.0
            }
        });
        let c = posterior + posterior * middle * posterior;
        (&c + c.transpose()) * 0.5
    }
}

/// The `θ` kept nominal for the offset/θ gauge: that of the first distinct
/// link of every arm whose offset is free (and which is free itself).
fn carried_thetas(model: &ErrorModel, fixed: &[usize]) -> Vec<usize> {
    let offset0 = 7 * model.classes.len();
    let mut out = Vec::new();
    for arm in 0..3 {
        if fixed.contains(&(offset0 + arm)) {
            continue;
        }
        if let Some(c) = model.classes.iter().position(|c| c.arm == arm) {
            let theta = 7 * c + 1;
            if !fixed.contains(&theta) {
                out.push(theta);
            }
        }
    }
    out
}

/// What [`diagnose`] looks at.
struct Diagnosis<'a> {
    model: &'a ErrorModel,
    setup: &'a Setup,
    fit: &'a Fit,
    after: &'a Residuals,
    noise: f64,
    predicted: Option<&'a Accuracy>,
    estimates: &'a [Estimate],
    cov: Option<&'a DMatrix<f64>>,
    prior: bool,
}

/// Every [`Failure`] that applies.
fn diagnose(d: &Diagnosis) -> Vec<Failure> {
    let mut out = Vec::new();
    if !d.fit.converged {
        out.push(Failure::NotConverged {
            iterations: d.fit.iterations,
        });
    }
    let values = &d.fit.data.values;
    // with a prior the weak directions are held by it: what matters is
    // the accuracy they leave, checked below
    if let (Some(&first), Some(&last), false) = (values.first(), values.last(), d.prior) {
        let condition = first / last;
        if condition > CONDITION_LIMIT {
            let v = d
                .fit
                .data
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
    let sigma = d.fit.sigma;
    if let Some(s) = sigma {
        if s > NOISE_FACTOR * d.noise {
            let norms = d.after.norms();
            let mut order: Vec<usize> = (0..norms.len()).collect();
            order.sort_by(|&a, &b| norms[b].total_cmp(&norms[a]));
            out.push(Failure::ResidualAboveNoise {
                sigma: s,
                noise: d.noise,
                rows: order.iter().take(5).map(|&k| d.after.rows[k]).collect(),
            });
        }
    }
    if let (Some(p), Some(cov)) = (d.predicted, d.cov) {
        let level = 3f64.sqrt() * sigma.unwrap_or(0.0).max(0.2 * d.noise);
        if p.rms > ACCURACY_FACTOR * level {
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
                    let e = &d.estimates[d.setup.free[k]];
                    e.std_dev.map(|s| (e.name.clone(), s))
                })
                .collect();
            out.push(Failure::Inaccurate {
                predicted: p.rms,
                level,
                parameters,
            });
        }
    }
    out
}

#[derive(Clone, Copy)]
struct Row {
    number: usize,
    meas: Measurement,
    pose: [f64; 4],
    /// Its pose at the nominal parameters.
    nominal: [f64; 4],
}

fn norm3(e: [f64; 3]) -> f64 {
    (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt()
}

fn error_of(meas: &Measurement, pose: [f64; 4]) -> [f64; 3] {
    [
        pose[0] - meas.tcp[0],
        pose[1] - meas.tcp[1],
        pose[2] - meas.tcp[2],
    ]
}

/// The nominal pose of a row's readings, or why the row is unusable.
fn start_pose(
    m: &Manipulator,
    meas: &Measurement,
    row: usize,
    limit: f64,
) -> Result<[f64; 4], CalibrationError> {
    meas.check(row)?;
    let sol = fk::solve(m, meas.q, FkSeed::Home)
        .map_err(|error| CalibrationError::NotAssembled { row, error })?;
    let pose = [sol.tcp[0], sol.tcp[1], sol.tcp[2], sol.phi];
    let distance = norm3(error_of(meas, pose));
    if !(distance <= limit) {
        return Err(CalibrationError::Unreachable {
            row,
            distance,
            limit,
        });
    }
    Ok(pose)
}

/// The stacked identification Jacobian (3 rows per measurement).
fn stacked(g: &Geometry, rows: &[Row]) -> Result<DMatrix<f64>, CalibrationError> {
    let mut j = DMatrix::zeros(3 * rows.len(), g.len());
    for (k, row) in rows.iter().enumerate() {
        let jk = tcp_jacobian(g, row.meas.q, row.pose)
            .ok_or(CalibrationError::LostAssembly { row: row.number })?;
        j.view_mut((3 * k, 0), (3, g.len())).copy_from(&jk);
    }
    Ok(j)
}

/// The free parameters, their column scales and the fixed directions, from
/// the Jacobian at the nominal parameters.
pub(crate) struct Setup {
    /// Indices of the parameters the fit moves.
    pub free: Vec<usize>,
    /// Their column norms.
    pub scales: Vec<f64>,
    /// Orthonormal fixed directions in scaled coordinates over `free`.
    pub null: Vec<DVector<f64>>,
    /// The named ones, reported.
    pub gauges: Vec<Gauge>,
}

impl Setup {
    fn new(
        model: &ErrorModel,
        g: &Geometry,
        rows: &[Row],
        fixed: &[usize],
        carried: &[usize],
        nominal: &[f64],
    ) -> Result<Self, CalibrationError> {
        let identifiable = structural_rank(model, fixed, nominal);
        if rows.is_empty() || 3 * rows.len() < identifiable {
            return Err(CalibrationError::TooFewMeasurements {
                measurements: rows.len(),
                identifiable,
                needed: identifiable.div_ceil(3).max(1),
            });
        }
        let j = stacked(g, rows)?;
        Ok(Setup::from_jacobian(
            model,
            &j,
            fixed,
            carried,
            nominal,
            rows.len(),
        ))
    }

    pub(crate) fn from_jacobian(
        model: &ErrorModel,
        j: &DMatrix<f64>,
        fixed: &[usize],
        carried: &[usize],
        nominal: &[f64],
        measurements: usize,
    ) -> Self {
        let norms: Vec<f64> = (0..model.len()).map(|c| j.column(c).norm()).collect();
        let largest = norms.iter().copied().fold(0.0, f64::max);
        let mut free = Vec::new();
        let mut scales = Vec::new();
        let mut gauges = Vec::new();
        for (i, &n) in norms.iter().enumerate() {
            if fixed.contains(&i) {
                continue;
            }
            if n > 1e-12 * largest {
                free.push(i);
                scales.push(n);
            } else {
                gauges.push(Gauge {
                    name: model.parameters()[i].name.clone(),
                    description: format!(
                        "not seen by any of the {measurements} measurements: kept at its nominal value"
                    ),
                    components: vec![(model.parameters()[i].name.clone(), 1.0)],
                });
            }
        }
        let mut named = Vec::new();
        for (name, description, t) in model.gauge_templates(nominal) {
            let support_free = t
                .iter()
                .enumerate()
                .all(|(i, v)| *v == 0.0 || free.contains(&i));
            if !support_free {
                // the offset/θ gauge whose θ is held: reported, the offset
                // carries it
                let held: Vec<usize> = t
                    .iter()
                    .enumerate()
                    .filter(|(i, v)| **v != 0.0 && !free.contains(i))
                    .map(|(i, _)| i)
                    .collect();
                if held.len() == 1 && carried.contains(&held[0]) {
                    gauges.push(Gauge {
                        name,
                        description: format!(
                            "{description}: {} is kept at its nominal value, the offset \
                             carries the common angle",
                            model.parameters()[held[0]].name
                        ),
                        components: t
                            .iter()
                            .enumerate()
                            .filter(|(_, v)| **v != 0.0)
                            .map(|(i, v)| (model.parameters()[i].name.clone(), *v))
                            .collect(),
                    });
                }
                continue;
            }
            let ts = DVector::from_fn(free.len(), |k, _| t[free[k]] * scales[k]);
            named.push(ts);
            gauges.push(Gauge {
                name,
                description,
                components: t
                    .iter()
                    .enumerate()
                    .filter(|(_, v)| **v != 0.0)
                    .map(|(i, v)| (model.parameters()[i].name.clone(), *v))
                    .collect(),
            });
        }
        let null = identifiability::orthonormal(&named);
        Setup {
            free,
            scales,
            null,
            gauges,
        }
    }

    /// The scaled Jacobian over the free parameters with the directions
    /// `null` projected out.
    pub(crate) fn reduce(&self, j: &DMatrix<f64>, null: &[DVector<f64>]) -> DMatrix<f64> {
        let js = DMatrix::from_fn(j.nrows(), self.free.len(), |r, k| {
            j[(r, self.free[k])] / self.scales[k]
        });
        identifiability::project(&js, null)
    }

    /// An unexcited direction (scaled coordinates over `free`) as a gauge.
    pub(crate) fn unnamed(&self, model: &ErrorModel, u: &DVector<f64>, n: usize) -> Gauge {
        let mut comps: Vec<(String, f64)> = self
            .free
            .iter()
            .enumerate()
            .map(|(k, &i)| (model.parameters()[i].name.clone(), u[k] / self.scales[k]))
            .collect();
        comps.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
        let biggest = comps.first().map_or(0.0, |c| c.1.abs());
        comps.retain(|c| c.1.abs() >= 0.1 * biggest);
        Gauge {
            name: format!("unnamed {n}"),
            description: "a combination these measurements do not see to first order: a special \
                          geometry (e.g. the coupled arm's links triangular or parallel) or too \
                          little variety in the poses; kept at its nominal value"
                .into(),
            components: comps,
        }
    }
}

/// The number of parameters a perfect data set identifies: the free ones
/// less the gauges among them.
pub(crate) fn structural_rank(model: &ErrorModel, fixed: &[usize], nominal: &[f64]) -> usize {
    let free = model.len() - fixed.len();
    let gauges = model
        .gauge_templates(nominal)
        .iter()
        .filter(|(_, _, t)| {
            t.iter()
                .enumerate()
                .all(|(i, v)| *v == 0.0 || !fixed.contains(&i))
        })
        .count();
    free.saturating_sub(gauges)
}

/// The prior's rows: `w_k (p_k − p_k⁰)` for every free parameter, with
/// `w_k = σ / t_k`.
pub(crate) struct PriorRows<'a> {
    nominal: &'a [f64],
    weights: Vec<f64>,
}

pub(crate) struct Fit {
    errors: Vec<[f64; 3]>,
    /// The spectrum the fit used (with the prior's rows, if any).
    full: identifiability::Spectrum,
    /// The spectrum of the measurements alone, the unexcited directions
    /// projected out.
    data: identifiability::Spectrum,
    /// Directions the measurements do not excite at the nominal
    /// parameters (scaled coordinates): fixed in a least-squares fit, left
    /// to the prior otherwise.
    unexcited: Vec<DVector<f64>>,
    iterations: usize,
    converged: bool,
    /// The rows (indices) whose pose could not follow the last steps tried
    /// when the fit stopped without an accepted step: next to a fold of
    /// their assembly at the parameters reached.
    lost: Vec<usize>,
    /// Residual standard deviation per axis, with the effective number of
    /// parameters `Σ |J_d v|² / s²` over the fit's directions.
    sigma: Option<f64>,
}

/// [`fit_aside`], and when its residual is far above the expected noise
/// (the fit would fail, [`NOISE_FACTOR`]) a graduated start: on a robot
/// whose TCP moves by centimetres for a millimetre of build error, the
/// readings far from where the nominal model puts them are deep in the
/// nonlinear range, and a fit of all of them from the nominal model can
/// end in a local minimum (seen: `triangular-411-b` built ±1 mm off, its
/// readings up to 13 cm from the nominal model, stuck at 18 mm RMS). The
/// half of the rows nearest the nominal model is fitted first; then every
/// row gets its pose at those parameters by continuation from its
/// nominal pose, and all are fitted from there. The result with the
/// smaller residual standard deviation is kept.
fn fit_staged(
    st: &Stage,
    values: &mut [f64],
    rows: &mut Vec<Row>,
) -> Result<(Fit, Vec<usize>), CalibrationError> {
    let all = rows.clone();
    let (f, not_used) = fit_aside(st, values, rows)?;
    let failing = f.sigma.is_none_or(|s| s > NOISE_FACTOR * st.noise);
    if !failing || all.len() < 2 * st.min_rows {
        return Ok((f, not_used));
    }
    // the nearer half first
    let mut order: Vec<(f64, usize)> = all
        .iter()
        .enumerate()
        .map(|(k, r)| (norm3(error_of(&r.meas, r.nominal)), k))
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut near: Vec<Row> = order[..all.len() / 2]
        .iter()
        .map(|&(_, k)| Row {
            pose: all[k].nominal,
            ..all[k]
        })
        .collect();
    near.sort_by_key(|r| r.number);
    let mut v = st.nominal.to_vec();
    let (first, _) = fit_aside(st, &mut v, &mut near)?;
    let mut iterations = f.iterations + first.iterations;
    // then all, on the sheets continued from the nominal poses
    let mut lost = Vec::new();
    let mut every: Vec<Row> = Vec::new();
    for row in &all {
        match continued_pose(st, &v, row) {
            Some(pose) => every.push(Row { pose, ..*row }),
            None => lost.push(row.number),
        }
    }
    if every.len() < st.min_rows {
        return Ok((f, not_used));
    }
    let (g, mut g_not_used) = fit_aside(st, &mut v, &mut every)?;
    iterations += g.iterations;
    let better = match (g.sigma, f.sigma) {
        (Some(a), Some(b)) => a < b,
        (Some(_), None) => true,
        _ => false,
    };
    if !better {
        let mut f = f;
        f.iterations = iterations;
        return Ok((f, not_used));
    }
    values.copy_from_slice(&v);
    *rows = every;
    g_not_used.extend(lost);
    g_not_used.sort_unstable();
    let mut g = g;
    g.iterations = iterations;
    Ok((g, g_not_used))
}

/// What [`fit_staged`] fits with.
struct Stage<'a> {
    model: &'a ErrorModel,
    setup: &'a Setup,
    nominal: &'a [f64],
    /// Fewest rows that can identify the model: no row is set aside below.
    min_rows: usize,
    max_iterations: usize,
    scale: f64,
    prior: Option<&'a PriorRows<'a>>,
    /// The expected measurement noise ([`Options::noise`]).
    noise: f64,
}

/// How closely the noise weighing the prior must agree with the one the
/// fit's residuals give (relative) before the fit stops refitting.
const SIGMA_AGREEMENT: f64 = 0.05;

/// Rounds of setting rows aside and taking them back.
const STAGES: usize = 4;

/// [`fit`] with a robust start. A reading next to a fold of its assembly
/// (a direct singularity that the build errors moved next to it) has a
/// pose that moves much faster with the parameters than the linearisation
/// says, or ends: on the nominal model's sheet, far from the real
/// parameters, the fit can pull it onto the fold, where no step keeps its
/// pose and Levenberg–Marquardt stalls (seen: a random 2/2/2 manipulator
/// stuck at 8 mm RMS because of one reading 0.001 from a fold on the robot
/// as built). Such rows ([`Fit::lost`]) are set aside and the rest fitted
/// from the nominal model; each row set aside then gets its pose at the
/// fitted parameters by continuation from its nominal pose along the
/// straight line of parameters (the sheet continued from the nominal
/// model's, as for every other row) and is taken back for a fit of all. A
/// row lost again after being taken back, or whose pose does not continue,
/// is not used: its row number is returned.
fn fit_aside(
    st: &Stage,
    values: &mut [f64],
    rows: &mut Vec<Row>,
) -> Result<(Fit, Vec<usize>), CalibrationError> {
    let run = |values: &mut [f64], rows: &mut Vec<Row>| {
        fit(
            st.model,
            st.setup,
            values,
            rows,
            st.max_iterations,
            st.scale,
            st.prior,
        )
    };
    let mut f = run(values, rows)?;
    let mut iterations = f.iterations;
    let mut aside: Vec<Row> = Vec::new();
    let mut taken_back: Vec<usize> = Vec::new();
    let mut not_used: Vec<usize> = Vec::new();
    for _ in 0..STAGES {
        if f.lost.is_empty() {
            if aside.is_empty() {
                break;
            }
            // take them back on the sheet continued from the nominal pose
            for mut row in aside.drain(..) {
                match continued_pose(st, values, &row) {
                    Some(pose) => {
                        row.pose = pose;
                        taken_back.push(row.number);
                        rows.push(row);
                    }
                    None => not_used.push(row.number),
                }
            }
            rows.sort_by_key(|r| r.number);
        } else {
            if rows.len() - f.lost.len() < st.min_rows {
                break;
            }
            let lost: Vec<usize> = f.lost.iter().map(|&k| rows[k].number).collect();
            let (out, kept): (Vec<Row>, Vec<Row>) = std::mem::take(rows)
                .into_iter()
                .partition(|r| lost.contains(&r.number));
            *rows = kept;
            for row in out {
                if taken_back.contains(&row.number) {
                    not_used.push(row.number);
                } else {
                    aside.push(row);
                }
            }
            // the rest from the nominal model: the stalled fit may have
            // been pulled far along weakly seen directions
            values.copy_from_slice(st.nominal);
            for row in rows.iter_mut() {
                row.pose = row.nominal;
            }
        }
        f = run(values, rows)?;
        iterations += f.iterations;
    }
    not_used.extend(aside.iter().map(|r| r.number));
    not_used.sort_unstable();
    f.iterations = iterations;
    Ok((f, not_used))
}

/// A row's pose at `values`, continued from its nominal pose along the
/// straight line of parameters from the nominal ones (Newton at each step,
/// halving a step that does not converge); `None` when it ends at a fold.
fn continued_pose(st: &Stage, values: &[f64], row: &Row) -> Option<[f64; 4]> {
    let mut pose = row.nominal;
    let mut t = 0.0_f64;
    let mut h = 0.125_f64;
    let mut v = st.nominal.to_vec();
    while t < 1.0 {
        let next = (t + h).min(1.0);
        for (k, x) in v.iter_mut().enumerate() {
            *x = st.nominal[k] + next * (values[k] - st.nominal[k]);
        }
        match Geometry::new(st.model, &v).settled_pose(row.meas.q, pose, st.scale) {
            Some(p) => {
                pose = p;
                t = next;
                h = (2.0 * h).min(0.25);
            }
            None if h > 1.0 / 1024.0 => h /= 2.0,
            None => return None,
        }
    }
    Some(pose)
}

/// Levenberg–Marquardt from `values`; updates `values` and the rows' poses.
fn fit(
    model: &ErrorModel,
    setup: &Setup,
    values: &mut [f64],
    rows: &mut [Row],
    max_iterations: usize,
    scale: f64,
    prior: Option<&PriorRows>,
) -> Result<Fit, CalibrationError> {
    let nd = 3 * rows.len();
    let np = prior.map_or(0, |_| setup.free.len());
    let prior_part = |values: &[f64]| -> Vec<f64> {
        match prior {
            Some(p) => setup
                .free
                .iter()
                .enumerate()
                .map(|(k, &i)| p.weights[k] * (values[i] - p.nominal[i]))
                .collect(),
            None => Vec::new(),
        }
    };
    let residual = |rows: &[Row], poses: Option<&[[f64; 4]]>, values: &[f64]| -> DVector<f64> {
        let data = rows
            .iter()
            .enumerate()
            .flat_map(|(k, r)| error_of(&r.meas, poses.map_or(r.pose, |p| p[k])));
        DVector::from_iterator(nd + np, data.chain(prior_part(values)))
    };
    // the prior's rows in scaled coordinates, the fixed directions removed
    let prior_jacobian = |null: &[DVector<f64>]| -> Option<DMatrix<f64>> {
        prior.map(|p| {
            let d = DMatrix::from_fn(np, np, |r, c| {
                if r == c {
                    p.weights[r] / setup.scales[r]
                } else {
                    0.0
                }
            });
            identifiability::project(&d, null)
        })
    };
    let augmented = |jd: &DMatrix<f64>, null: &[DVector<f64>]| -> DMatrix<f64> {
        match prior_jacobian(null) {
            Some(jpr) => {
                let mut j = DMatrix::zeros(nd + np, jd.ncols());
                j.rows_mut(0, nd).copy_from(jd);
                j.rows_mut(nd, np).copy_from(&jpr);
                j
            }
            None => jd.clone(),
        }
    };
    let lost = CalibrationError::LostAssembly {
        row: rows.first().map_or(0, |r| r.number),
    };
    let mut r = residual(rows, None, values);
    let mut cost = r.norm_squared();
    let mut lambda: Option<f64> = None;
    let mut iterations = 0;
    // directions fixed in the fit: the named gauges, and without a prior
    // the directions the data do not excite at the start
    let mut null_fit = setup.null.clone();
    let mut null_data = setup.null.clone();
    let mut first = true;
    let mut stuck: Vec<usize> = Vec::new();
    let converged = loop {
        let g = Geometry::new(model, values);
        let j = stacked(&g, rows)?;
        if first {
            first = false;
            let jd = setup.reduce(&j, &setup.null);
            let spec = identifiability::spectrum(&jd, &setup.null).ok_or_else(|| lost.clone())?;
            null_data.extend(spec.unexcited.iter().cloned());
            if prior.is_none() {
                null_fit = null_data.clone();
            }
        }
        let jd = setup.reduce(&j, &null_fit);
        let jp = augmented(&jd, &null_fit);
        let spec = identifiability::spectrum(&jp, &null_fit).ok_or_else(|| lost.clone())?;
        if iterations >= max_iterations {
            break false;
        }
        if cost == 0.0 {
            break true;
        }
        let s1 = spec.values.first().copied().unwrap_or(0.0);
        let mut lam = *lambda.get_or_insert(1e-6 * s1 * s1);
        let mut accepted = false;
        stuck.clear();
        // Nielsen's update: grow the damping geometrically while steps fail
        let mut nu = 2.0;
        let mut converged = false;
        for _ in 0..12 {
            let mut delta = DVector::zeros(setup.free.len());
            for (s, u, v) in &spec.directions {
                let coef = -s / (s * s + lam) * u.dot(&r);
                delta.axpy(coef, v, 1.0);
            }
            let mut trial: Vec<f64> = values.to_vec();
            for (k, &i) in setup.free.iter().enumerate() {
                trial[i] += delta[k] / setup.scales[k];
            }
            let gt = Geometry::new(model, &trial);
            let poses: Vec<Option<[f64; 4]>> = rows
                .iter()
                .map(|row| gt.settled_pose(row.meas.q, row.pose, scale))
                .collect();
            if poses.iter().any(Option::is_none) {
                let new: Vec<usize> = poses
                    .iter()
                    .enumerate()
                    .filter(|(k, p)| p.is_none() && !stuck.contains(k))
                    .map(|(k, _)| k)
                    .collect();
                stuck.extend(new);
                lam *= nu;
                nu *= 2.0;
                continue;
            }
            let poses: Vec<[f64; 4]> = poses.into_iter().flatten().collect();
            let rt = residual(rows, Some(&poses), &trial);
            let ct = rt.norm_squared();
            // the reduction the linear model predicts
            let predicted = cost - (&r + &jp * &delta).norm_squared();
            if ct <= cost {
                let small_step = delta.norm() <= 1e-12 * (1.0 + values.len() as f64);
                converged = cost - ct <= 1e-12 * cost || small_step;
                let cost_before = cost;
                values.copy_from_slice(&trial);
                for (row, p) in rows.iter_mut().zip(poses) {
                    row.pose = p;
                }
                r = rt;
                cost = ct;
                let rho = if predicted > 0.0 {
                    (cost_before - ct) / predicted
                } else {
                    1.0
                };
                lam *= (1.0 - (2.0 * rho - 1.0).powi(3)).max(1.0 / 3.0);
                accepted = true;
                stuck.clear();
                break;
            }
            lam *= nu;
            nu *= 2.0;
        }
        lambda = Some(lam);
        iterations += 1;
        if converged {
            break true;
        }
        if !accepted {
            // no step lowers the cost: a minimum when the Gauss–Newton
            // step would gain next to nothing, or when the residual is at
            // the rounding level of the data
            let gain: f64 = spec
                .directions
                .iter()
                .map(|(_, u, _)| u.dot(&r).powi(2))
                .sum();
            let floor = (1e-12 * scale).powi(2) * nd as f64;
            break gain <= 1e-8 * cost || cost <= floor;
        }
    };
    let g = Geometry::new(model, values);
    let j = stacked(&g, rows)?;
    let jd = setup.reduce(&j, &null_fit);
    let full = identifiability::spectrum(&augmented(&jd, &null_fit), &null_fit)
        .ok_or_else(|| lost.clone())?;
    let data = identifiability::spectrum(&setup.reduce(&j, &null_data), &null_data)
        .ok_or_else(|| lost.clone())?;
    let errors: Vec<[f64; 3]> = rows.iter().map(|r| error_of(&r.meas, r.pose)).collect();
    let ssr: f64 = errors
        .iter()
        .map(|e| e.iter().map(|v| v * v).sum::<f64>())
        .sum();
    let dof: f64 = full
        .directions
        .iter()
        .map(|(s, _, v)| (&jd * v).norm_squared() / (s * s))
        .sum();
    let sigma = (nd as f64 > dof + 0.5).then(|| (ssr / (nd as f64 - dof)).sqrt());
    Ok(Fit {
        errors,
        full,
        data,
        unexcited: null_data[setup.null.len()..].to_vec(),
        iterations,
        converged,
        lost: stuck,
        sigma,
    })
}
