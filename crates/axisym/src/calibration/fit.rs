//! The fit: Levenberg–Marquardt on the TCP residuals of the usable rows,
//! with its robust starts (rows next to a fold set aside and taken back,
//! the nearer half first when the whole misses), and the residual
//! standard deviation with the effective number of parameters.
//!
//! The steps are Levenberg–Marquardt steps in column-scaled coordinates,
//! computed from the SVD of the Jacobian with the unidentifiable directions
//! projected out, so the parameters never move along them.

use super::closure::Geometry;
use super::diagnosis::NOISE_FACTOR;
use super::error::CalibrationError;
use super::identifiability;
use super::parameters::ErrorModel;
use super::rows::{error_of, norm3, stacked, Row};
use super::setup::Setup;
use nalgebra::{DMatrix, DVector};

/// The prior's rows: `w_k (p_k − p_k⁰)` for every free parameter, with
/// `w_k = σ / t_k`.
pub(crate) struct PriorRows<'a> {
    pub(super) nominal: &'a [f64],
    pub(super) weights: Vec<f64>,
}

pub(crate) struct Fit {
    pub(super) errors: Vec<[f64; 3]>,
    /// The spectrum the fit used (with the prior's rows, if any).
    pub(super) full: identifiability::Spectrum,
    /// The spectrum of the measurements alone, the unexcited directions
    /// projected out.
    pub(super) data: identifiability::Spectrum,
    /// Directions the measurements do not excite at the nominal
    /// parameters (scaled coordinates): fixed in a least-squares fit, left
    /// to the prior otherwise.
    pub(super) unexcited: Vec<DVector<f64>>,
    pub(super) iterations: usize,
    pub(super) converged: bool,
    /// The rows (indices) whose pose could not follow the last steps tried
    /// when the fit stopped without an accepted step: next to a fold of
    /// their assembly at the parameters reached.
    pub(super) lost: Vec<usize>,
    /// Residual standard deviation per axis, with the effective number of
    /// parameters `Σ |J_d v|² / s²` over the fit's directions.
    pub(super) sigma: Option<f64>,
    /// The residual degrees of freedom, `3n` less the effective number of
    /// parameters.
    pub(super) residual_dof: f64,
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
pub(super) fn fit_staged(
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
pub(super) struct Stage<'a> {
    pub(super) model: &'a ErrorModel,
    pub(super) setup: &'a Setup,
    pub(super) nominal: &'a [f64],
    /// Fewest rows that can identify the model: no row is set aside below.
    pub(super) min_rows: usize,
    pub(super) max_iterations: usize,
    pub(super) scale: f64,
    pub(super) prior: Option<&'a PriorRows<'a>>,
    /// The expected measurement noise ([`super::identify::Options::noise`]).
    pub(super) noise: f64,
}

/// How closely the noise weighing the prior must agree with the one the
/// fit's residuals give (relative) before the fit stops refitting.
pub(super) const SIGMA_AGREEMENT: f64 = 0.05;

/// Rounds of setting rows aside and taking them back.
pub(super) const STAGES: usize = 4;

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
pub(super) fn fit_aside(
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
pub(super) fn continued_pose(st: &Stage, values: &[f64], row: &Row) -> Option<[f64; 4]> {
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
pub(super) fn fit(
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
    let residual_dof = nd as f64 - dof;
    let sigma = (residual_dof > 0.5).then(|| (ssr / residual_dof).sqrt());
    Ok(Fit {
        errors,
        full,
        data,
        unexcited: null_data[setup.null.len()..].to_vec(),
        iterations,
        converged,
        lost: stuck,
        sigma,
        residual_dof,
    })
}
