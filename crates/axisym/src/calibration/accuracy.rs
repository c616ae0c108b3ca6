//! The accuracy to expect from a calibration on poses that were not
//! measured: the TCP error predicted from the parameter covariance over a
//! region.
//!
//! At a configuration with identification Jacobian `J` the predicted TCP
//! error has covariance `Σ = J C Jᵀ + s_m² I` (see the module
//! `covariance`: `C` the parameter error's, `s_m` the model error). It is
//! evaluated at configurations spread over a region (a Halton sequence
//! uniform in volume, on home's assembly of the calibrated model): the
//! poses a user will use there, every one within the robot's limits,
//! regular and with a condition number of the IK Jacobian up to
//! [`USE_CONDITION`] (the bound the trajectory planner keeps to by
//! default), *including* those nearer a singularity than the plan's
//! margin ([`SINGULAR_MARGIN`] of home's distance), where the error grows.
//! Those are counted apart too ([`Accuracy::near_singular`]) with their
//! own figure, and the others' ([`Accuracy::clear_rms`]). The
//! instrument's own noise on a check measurement comes on top.
//!
//! The RMS over the region that one calibration leaves is `δpᵀ M δp` under
//! the root (plus `3 s_m²`), `M` the mean of `JᵀJ` over the configurations:
//! a random quantity, `Σ λ_i z_i²` with `λ_i` the eigenvalues of
//! `C^½ M C^½` and `z_i` independent standard normal deviates. Its mean is
//! `tr(M C)`, but when a few weakly determined directions carry most of it
//! (a few large `λ_i`) its spread is wide and skewed: with one dominant
//! direction the RMS is `|z|` times the root mean square, below 0.67 of it
//! half of the time. So the prediction is its distribution, evaluated from
//! [`DRAWS`] fixed pseudo-random draws of `z`: the median
//! ([`Accuracy::rms`], the value a user's check is as likely to fall above
//! as below) and the 10 % and 90 % quantiles ([`Accuracy::range`]).

use super::covariance::Predictor;
use super::region::{halton, Region, SingularMargin, SINGULAR_MARGIN};
use crate::analysis::{jacobian, merit::Conditioning, singularities, workspace, Configuration};
use nalgebra::{DMatrix, SymmetricEigen};

/// Configurations the prediction is evaluated at (at most).
pub const PREDICTION_POSES: usize = 256;

/// Draws of the parameter error by which the distribution of the RMS is
/// evaluated (fixed: the prediction is reproducible).
pub const DRAWS: usize = 4096;

/// The largest condition number of the IK Jacobian at a pose a user will
/// use ([`crate::motion::PlanOptions::max_condition`]'s default): the
/// prediction over a region counts the poses up to it.
pub const USE_CONDITION: f64 = 1e2;

/// The TCP error predicted over a region.
///
/// ```
/// let a = axisym::calibration::Accuracy {
///     rms: 1e-5, range: [0.6e-5, 1.7e-5], mean_square_root: 1.1e-5,
///     max: 3e-5, max_at: [1.0, 0.0, 0.0], poses: 200,
///     near_singular: 20, near_singular_rms: 2.5e-5, clear_rms: 0.9e-5, model_error: 0.0,
/// };
/// assert!(a.range[0] <= a.rms && a.rms <= a.range[1] && a.max >= a.mean_square_root);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Accuracy {
    /// The RMS TCP error over the region to expect (m): the median of its
    /// distribution over the estimate's uncertainty (see the module
    /// `accuracy`), what a check on poses not used is as likely to exceed
    /// as not. Over every pose a user will use there, those near a
    /// singularity included.
    pub rms: f64,
    /// Its 10 % and 90 % quantiles (m): four checks in five fall between.
    pub range: [f64; 2],
    /// `sqrt(mean tr Σ)` over the configurations (m): the root of the
    /// expected mean square, at least [`Self::rms`] (much more when a few
    /// weakly determined directions dominate).
    pub mean_square_root: f64,
    /// The largest `sqrt(tr Σ)` (m): the predicted RMS error at the
    /// worst configuration.
    pub max: f64,
    /// Where that is (TCP, m).
    pub max_at: [f64; 3],
    /// Configurations it was evaluated at.
    pub poses: usize,
    /// How many of them are nearer a singularity than the plan's margin
    /// ([`SINGULAR_MARGIN`] of home's scaled distance).
    pub near_singular: usize,
    /// `sqrt(mean tr Σ)` over those alone (m; 0 when there are none).
    pub near_singular_rms: f64,
    /// The RMS over the others, the region without the poses near
    /// singularities (m): the median of its distribution, as [`Self::rms`];
    /// the poses a plan measures at, and what [`super::Failure::Inaccurate`]
    /// compares with the noise. 0 when every pose is near a singularity.
    pub clear_rms: f64,
    /// The model error per axis included ([`super::Covariance::model_error`], m).
    pub model_error: f64,
}

/// The prediction of `predictor` (on the calibrated manipulator) over
/// `region`. `None` when no configuration of the region is usable.
pub(crate) fn predict(predictor: &Predictor, region: &Region) -> Option<Accuracy> {
    let m = predictor.manipulator();
    let cov = predictor.matrix();
    let nf = cov.nrows();
    let me2 = 3.0 * predictor.model_error().powi(2);
    let mut sum = 0.0;
    let mut n = 0;
    let (mut near_n, mut near_sum) = (0usize, 0.0);
    let mut max = (0.0, [0.0; 3]);
    let mut gram = DMatrix::<f64>::zeros(nf, nf);
    let mut gram_clear = DMatrix::<f64>::zeros(nf, nf);
    let margin = SingularMargin::of(m, SINGULAR_MARGIN);
    for k in 1..=8 * PREDICTION_POSES {
        if n >= PREDICTION_POSES {
            break;
        }
        let tcp = region.point(halton(k, 2), halton(k, 3), halton(k, 5));
        let Ok(sol) = crate::ik::solve(m, tcp) else {
            continue;
        };
        let c = Configuration::new(tcp, sol);
        let Some(near) = usable(m, &c, &margin) else {
            continue;
        };
        let Some(js) = predictor.jacobian(&c) else {
            continue;
        };
        let var = (&js * cov * js.transpose()).trace().max(0.0) + me2;
        if !var.is_finite() {
            continue;
        }
        let jtj = js.transpose() * &js;
        sum += var;
        n += 1;
        if near {
            near_n += 1;
            near_sum += var;
        } else {
            gram_clear += &jtj;
        }
        gram += jtj;
        if var > max.0 {
            max = (var, tcp);
        }
    }
    if n == 0 {
        return None;
    }
    gram /= n as f64;
    let mean = sum / n as f64;
    let [low, median, high] = quantiles(&gram, cov, mean - me2, me2);
    let clear = n - near_n;
    let clear_rms = if clear > 0 {
        gram_clear /= clear as f64;
        let clear_mean = (sum - near_sum) / clear as f64;
        quantiles(&gram_clear, cov, clear_mean - me2, me2)[1]
    } else {
        0.0
    };
    Some(Accuracy {
        rms: median,
        range: [low, high],
        mean_square_root: mean.sqrt(),
        max: max.0.sqrt(),
        max_at: max.1,
        poses: n,
        near_singular: near_n,
        near_singular_rms: if near_n > 0 {
            (near_sum / near_n as f64).sqrt()
        } else {
            0.0
        },
        clear_rms,
        model_error: predictor.model_error(),
    })
}

/// Whether a user will use `c` (within the limits, regular, condition
/// number up to [`USE_CONDITION`]): `Some(near)` with `near` whether it is
/// nearer a singularity than `margin`, `None` when not used.
pub(crate) fn usable(
    m: &crate::Manipulator,
    c: &Configuration,
    margin: &SingularMargin,
) -> Option<bool> {
    if workspace::check_limits(m, c, &m.spec().limits)
        .violated()
        .is_some()
    {
        return None;
    }
    let r = singularities::report(m, c).ok()?;
    if r.kind().is_some() {
        return None;
    }
    let k = Conditioning::of(&jacobian::ik_jacobian(m, c).ok()?)?.condition;
    if !(k <= USE_CONDITION) {
        return None;
    }
    Some(r.inverse < margin.inverse || r.direct < margin.direct)
}

/// The 10 %, 50 % and 90 % quantiles of `sqrt(Σ λ_i z_i² + extra)`, `λ_i`
/// the eigenvalues of `C^½ M C^½` (whose sum is `mean`), from [`DRAWS`]
/// fixed draws of `z`; all three `sqrt(mean + extra)` when the eigenvalues
/// cannot be computed.
fn quantiles(gram: &DMatrix<f64>, cov: &DMatrix<f64>, mean: f64, extra: f64) -> [f64; 3] {
    let fallback = [(mean + extra).sqrt(); 3];
    // C^½ from C's eigen-decomposition (C is symmetric, positive
    // semi-definite up to rounding)
    let ce = SymmetricEigen::new(cov.clone());
    let half = DMatrix::from_diagonal(&ce.eigenvalues.map(|v| v.max(0.0).sqrt()));
    let root = &ce.eigenvectors * half * ce.eigenvectors.transpose();
    let s = &root * gram * &root;
    let s = (&s + s.transpose()) * 0.5;
    let lambda: Vec<f64> = SymmetricEigen::new(s)
        .eigenvalues
        .iter()
        .map(|v| v.max(0.0))
        .filter(|v| *v > 0.0)
        .collect();
    if lambda.is_empty() || lambda.iter().any(|v| !v.is_finite()) {
        return fallback;
    }
    let mut state = 0x5EED_CA11_B4A7_E5A1_u64;
    let mut uniform = || {
        // splitmix64
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut samples: Vec<f64> = (0..DRAWS)
        .map(|_| {
            let mut total = 0.0;
            let mut spare: Option<f64> = None;
            for l in &lambda {
                // Box–Muller, both deviates used
                let z = match spare.take() {
                    Some(z) => z,
                    None => {
                        let u = uniform().max(1e-300);
                        let v = uniform();
                        let r = (-2.0 * u.ln()).sqrt();
                        let (s, c) = (2.0 * std::f64::consts::PI * v).sin_cos();
                        spare = Some(r * s);
                        r * c
                    }
                };
                total += l * z * z;
            }
            total
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    // the draws' mean matches tr(M C) = Σ λ only up to sampling: scaled to
    // it, so the quantiles are exact relative to the mean
    let drawn = samples.iter().sum::<f64>() / DRAWS as f64;
    let k = if drawn > 0.0 { mean / drawn } else { 1.0 };
    [0.1, 0.5, 0.9]
        .map(|p| (k * samples[((p * DRAWS as f64) as usize).min(DRAWS - 1)] + extra).sqrt())
}
