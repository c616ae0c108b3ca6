//! The robot's spread about the drawing, estimated from a MAP fit
//! (empirical Bayes), and the error covariance of the estimate that
//! follows: what [`super::Estimate::std_dev`] and the predictions use.

use super::parameters::{ErrorModel, Kind};
use super::prior::Prior;
use super::setup::Setup;
use nalgebra::DMatrix;

/// Bounds of [`Spread`]'s factors.
pub(super) const SPREAD_BOUNDS: [f64; 2] = [0.1, 10.0];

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
pub(super) struct Spread {
    /// `κ²` of every free parameter.
    kappa2: Vec<f64>,
    /// `1 / (t_k · scale_k)²`: the prior's information in scaled
    /// coordinates.
    information: Vec<f64>,
}

impl Spread {
    pub(super) fn estimate(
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
    pub(super) fn error_covariance(&self, posterior: &DMatrix<f64>) -> DMatrix<f64> {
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
