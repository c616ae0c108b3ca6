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

use super::closure::Geometry;
use super::error::CalibrationError;
use super::identifiability::{self, Gauge, Observability};
use super::jacobian::tcp_jacobian;
use super::measurement::Measurement;
use super::parameters::ErrorModel;
use crate::fk::{self, FkSeed};
use crate::{Manipulator, ManipulatorSpec};
use nalgebra::{DMatrix, DVector};

/// How to identify.
///
/// ```
/// let o = axisym::calibration::Options::default();
/// assert!(o.fix.is_empty() && o.outliers.is_none());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Parameters to keep at their nominal values, by name or prefix
    /// (`arm1.link2.a`, `arm3.*`; see [`ErrorModel::select`]).
    pub fix: Vec<String>,
    /// Largest number of Levenberg–Marquardt iterations (per fit).
    pub max_iterations: usize,
    /// Drop the measurements whose residual after the fit exceeds this
    /// many times the median residual, and fit again (until none is
    /// dropped, at most 5 rounds). `None`: keep every measurement.
    pub outliers: Option<f64>,
    /// Skip the rows that cannot be used (non-finite values, readings that
    /// do not assemble, a TCP far from the model) instead of failing, and
    /// report them in [`Calibration::skipped`].
    pub skip_bad_rows: bool,
    /// A measured TCP farther than this times the manipulator's scale from
    /// where the nominal model puts its readings is rejected as unreachable.
    pub gross: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            fix: Vec::new(),
            max_iterations: 100,
            outliers: None,
            skip_bad_rows: false,
            gross: 0.1,
        }
    }
}

/// A row that was not used, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct SkippedRow {
    /// The row (from 1).
    pub row: usize,
    /// Why.
    pub error: CalibrationError,
}

/// The TCP errors of the used measurements under one model.
#[derive(Debug, Clone, PartialEq)]
pub struct Residuals {
    /// The rows (from 1) of the used measurements, in input order.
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
    /// Its standard deviation from the covariance `s² (JᵀJ)⁺` (m or rad);
    /// `None` for a fixed parameter or when there are no redundant
    /// measurements.
    pub std_dev: Option<f64>,
    /// Whether the fit could move it (not fixed by the user, seen by the
    /// data).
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
    /// Rows dropped as outliers (from 1).
    pub dropped: Vec<usize>,
    /// Rows skipped as unusable.
    pub skipped: Vec<SkippedRow>,
    /// Levenberg–Marquardt iterations, over every round.
    pub iterations: usize,
    /// Residual standard deviation per axis (m): `sqrt(SSR / (3n − r))`.
    pub sigma: Option<f64>,
}

/// Identifies the parameters of [`ErrorModel::new`]`(nominal)` from
/// measurements.
///
/// See the [module](super) documentation for an example.
///
/// # Errors
///
/// [`CalibrationError::NonFinite`], [`CalibrationError::NotAssembled`] or
/// [`CalibrationError::Unreachable`] naming the first bad row (unless
/// [`Options::skip_bad_rows`]), [`CalibrationError::TooFewMeasurements`],
/// [`CalibrationError::UnknownParameter`] for a name to fix,
/// [`CalibrationError::LostAssembly`] when the fit leaves the measurements'
/// assembly, [`CalibrationError::Model`] when the result is not a valid
/// manipulator.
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
    if options.outliers.is_some_and(|k| !(k > 1.0)) {
        return Err(CalibrationError::InvalidOption {
            option: "outliers",
            rule: "a factor above 1 times the median residual",
        });
    }
    let model = ErrorModel::new(nominal);
    let fixed = model.select(&options.fix)?;
    let nominal_values = model.values(nominal.spec());
    let scale = nominal.scale();

    // usable rows and their nominal poses
    let mut rows = Vec::new();
    let mut skipped = Vec::new();
    for (k, meas) in measurements.iter().enumerate() {
        match start_pose(nominal, meas, k + 1, options.gross * scale) {
            Ok(pose) => rows.push(Row {
                number: k + 1,
                meas: *meas,
                pose,
                nominal: pose,
            }),
            Err(error) if options.skip_bad_rows => skipped.push(SkippedRow { row: k + 1, error }),
            Err(error) => return Err(error),
        }
    }
    let geometry = Geometry::new(&model, &nominal_values);
    let before = Residuals::new(
        rows.iter().map(|r| r.number).collect(),
        rows.iter().map(|r| error_of(&r.meas, r.pose)).collect(),
    );

    let mut values = nominal_values.clone();
    let mut dropped = Vec::new();
    let mut iterations = 0;
    let mut round = 0;
    let (setup, fit) = loop {
        // every round starts from the nominal model: a round with outliers
        // may have pulled the parameters far along weakly seen directions
        values.copy_from_slice(&nominal_values);
        for row in rows.iter_mut() {
            row.pose = row.nominal;
        }
        let setup = Setup::new(&model, &geometry, &rows, &fixed, &nominal_values)?;
        let fit = fit(
            &model,
            &setup,
            &mut values,
            &mut rows,
            options.max_iterations,
            scale,
        )?;
        iterations += fit.iterations;
        round += 1;
        let Some(factor) = options.outliers else {
            break (setup, fit);
        };
        let mut norms: Vec<f64> = fit.errors.iter().map(|e| norm3(*e)).collect();
        norms.sort_by(f64::total_cmp);
        let median = norms[norms.len() / 2];
        let limit = factor * median;
        let keep: Vec<bool> = fit.errors.iter().map(|e| !(norm3(*e) > limit)).collect();
        if keep.iter().all(|&k| k) || round >= 5 {
            break (setup, fit);
        }
        let mut kept = Vec::new();
        for (row, k) in rows.into_iter().zip(keep) {
            if k {
                kept.push(row);
            } else {
                dropped.push(row.number);
            }
        }
        rows = kept;
    };
    let used: Vec<usize> = rows.iter().map(|r| r.number).collect();
    let after = Residuals::new(used.clone(), fit.errors.clone());

    // covariance in the identifiable subspace
    let m_rows = 3 * rows.len();
    let r = fit.spectrum.directions.len();
    let ssr: f64 = fit
        .errors
        .iter()
        .map(|e| e.iter().map(|v| v * v).sum::<f64>())
        .sum();
    let sigma = (m_rows > r).then(|| (ssr / (m_rows - r) as f64).sqrt());
    let nf = setup.free.len();
    let mut var = vec![0.0; nf];
    for (s, _, v) in &fit.spectrum.directions {
        for (i, vi) in v.iter().enumerate() {
            var[i] += vi * vi / (s * s);
        }
    }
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
        estimates[i].std_dev = sigma.map(|s| s * var[k].sqrt() / setup.scales[k]);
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
    let observability = Observability::from_singular_values(&fit.spectrum.values, m_rows);
    let mut gauges = setup.gauges.clone();
    for (n, u) in fit.spectrum.unexcited.iter().enumerate() {
        gauges.push(setup.unnamed(&model, u, n + 1));
    }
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
    })
}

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
        Ok(Setup::from_jacobian(model, &j, fixed, nominal, rows.len()))
    }

    pub(crate) fn from_jacobian(
        model: &ErrorModel,
        j: &DMatrix<f64>,
        fixed: &[usize],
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

struct Fit {
    errors: Vec<[f64; 3]>,
    spectrum: identifiability::Spectrum,
    iterations: usize,
}

/// Levenberg–Marquardt from `values`; updates `values` and the rows' poses.
fn fit(
    model: &ErrorModel,
    setup: &Setup,
    values: &mut [f64],
    rows: &mut [Row],
    max_iterations: usize,
    scale: f64,
) -> Result<Fit, CalibrationError> {
    let residual = |rows: &[Row]| -> DVector<f64> {
        DVector::from_iterator(
            3 * rows.len(),
            rows.iter().flat_map(|r| error_of(&r.meas, r.pose)),
        )
    };
    let mut r = residual(rows);
    let mut cost = r.norm_squared();
    let mut lambda: Option<f64> = None;
    let mut iterations = 0;
    let mut null_all = setup.null.clone();
    let lost = CalibrationError::LostAssembly {
        row: rows.first().map_or(0, |r| r.number),
    };
    loop {
        let g = Geometry::new(model, values);
        let jp = setup.reduce(&stacked(&g, rows)?, &null_all);
        let mut spec = identifiability::spectrum(&jp, &null_all).ok_or_else(|| lost.clone())?;
        if iterations == 0 {
            // directions these data do not excite stay fixed too
            null_all.extend(spec.unexcited.iter().cloned());
        }
        let done = iterations >= max_iterations || cost == 0.0;
        if done {
            spec.unexcited = null_all[setup.null.len()..].to_vec();
            return Ok(Fit {
                errors: rows.iter().map(|r| error_of(&r.meas, r.pose)).collect(),
                spectrum: spec,
                iterations,
            });
        }
        let s1 = spec.values.first().copied().unwrap_or(0.0);
        let mut lam = *lambda.get_or_insert(1e-6 * s1 * s1);
        let mut accepted = false;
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
            let poses: Option<Vec<[f64; 4]>> = rows
                .iter()
                .map(|row| gt.pose(row.meas.q, row.pose, scale))
                .collect();
            let Some(poses) = poses else {
                lam *= nu;
                nu *= 2.0;
                continue;
            };
            let rt = DVector::from_iterator(
                3 * rows.len(),
                rows.iter()
                    .zip(&poses)
                    .flat_map(|(row, p)| error_of(&row.meas, *p)),
            );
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
                break;
            }
            lam *= nu;
            nu *= 2.0;
        }
        lambda = Some(lam);
        iterations += 1;
        if !accepted || converged {
            let g = Geometry::new(model, values);
            let jp = setup.reduce(&stacked(&g, rows)?, &null_all);
            let mut spec = identifiability::spectrum(&jp, &null_all).ok_or_else(|| lost.clone())?;
            spec.unexcited = null_all[setup.null.len()..].to_vec();
            return Ok(Fit {
                errors: rows.iter().map(|r| error_of(&r.meas, r.pose)).collect(),
                spectrum: spec,
                iterations,
            });
        }
    }
}
