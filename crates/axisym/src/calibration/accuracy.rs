//! The accuracy to expect from a calibration on poses that were not
//! measured: the TCP error predicted from the parameter covariance.
//!
//! At a configuration with identification Jacobian `J` (3 × free
//! parameters) the calibrated TCP differs from the real one by `J δp`, with
//! `δp` the error of the estimate. With its covariance `C` (from the fit:
//! `σ² (JᵀJ)⁺`, or the posterior `(σ⁻² JᵀJ + T⁻²)⁻¹` with a prior), the
//! expected squared TCP error there is `tr(J C Jᵀ)`. It is evaluated at
//! configurations spread over a region (a Halton sequence uniform in
//! volume, on home's assembly of the calibrated model, within its limits,
//! not singular). The instrument's own noise on a check measurement comes
//! on top.

use super::closure::Geometry;
use super::jacobian::tcp_jacobian;
use super::region::{halton, Region, SingularMargin, SINGULAR_MARGIN};
use crate::analysis::Configuration;
use crate::Manipulator;
use nalgebra::DMatrix;

/// Configurations the prediction is evaluated at (at most).
pub const PREDICTION_POSES: usize = 256;

/// The TCP error predicted over a region.
///
/// ```
/// let a = axisym::calibration::Accuracy { rms: 1e-5, max: 3e-5, max_at: [1.0, 0.0, 0.0], poses: 200 };
/// assert!(a.max >= a.rms);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Accuracy {
    /// `sqrt(mean tr(J C Jᵀ))` over the configurations (m).
    pub rms: f64,
    /// The largest `sqrt(tr(J C Jᵀ))` (m): the predicted RMS error at the
    /// worst configuration.
    pub max: f64,
    /// Where that is (TCP, m).
    pub max_at: [f64; 3],
    /// Configurations it was evaluated at.
    pub poses: usize,
}

/// The prediction for the calibrated model `m` with parameter vector
/// `values`, `free` parameters with column scales `scales`, and covariance
/// `cov` of the scaled free parameters (`scale_k · δp_k`). `None` when no
/// configuration of the region is usable.
pub(crate) fn predict(
    m: &Manipulator,
    g: &Geometry,
    free: &[usize],
    scales: &[f64],
    cov: &DMatrix<f64>,
    region: &Region,
) -> Option<Accuracy> {
    let mut sum = 0.0;
    let mut n = 0;
    let mut max = (0.0, [0.0; 3]);
    let margin = SingularMargin::of(m, SINGULAR_MARGIN);
    for k in 1..=4 * PREDICTION_POSES {
        if n >= PREDICTION_POSES {
            break;
        }
        let tcp = region.point(halton(k, 2), halton(k, 3), halton(k, 5));
        let Ok(sol) = crate::ik::solve(m, tcp) else {
            continue;
        };
        let c = Configuration::new(tcp, sol);
        if !margin.admits(m, &c) {
            continue;
        }
        let Some(j) = tcp_jacobian(g, c.q, [tcp[0], tcp[1], tcp[2], c.phi]) else {
            continue;
        };
        let js = DMatrix::from_fn(3, free.len(), |r, k| j[(r, free[k])] / scales[k]);
        let var = (&js * cov * js.transpose()).trace();
        if !var.is_finite() {
            continue;
        }
        let var = var.max(0.0);
        sum += var;
        n += 1;
        if var > max.0 {
            max = (var, tcp);
        }
    }
    (n > 0).then(|| Accuracy {
        rms: (sum / n as f64).sqrt(),
        max: max.0.sqrt(),
        max_at: max.1,
        poses: n,
    })
}
