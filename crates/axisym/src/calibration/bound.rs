//! The quantiles of the length of a 3-D Gaussian error: `P(|e| ≤ b) = p`
//! for `e ~ N(0, Σ)`.
//!
//! With `Σ = V Λ Vᵀ`, `|e|² = Σ λ_i z_i²` for independent standard normal
//! `z_i` (a weighted sum of χ²₁ variables, the "generalised χ²"). Its
//! distribution follows from the polar form of a standard normal vector
//! `z = R ω`: the radius `R` is χ₃-distributed and independent of the
//! direction `ω`, uniform on the unit sphere. So
//!
//! ```text
//! P(|e| ≤ b) = mean over ω of F_χ₃(b / √(ωᵀ Λ ω)),
//! F_χ₃(r) = erf(r/√2) − √(2/π) r e^{−r²/2}
//! ```
//!
//! an integral of a smooth function over the sphere (no singular weights:
//! `ωᵀΛω ≥ λ_min`, and where it is small `F_χ₃` is 1). It is evaluated by
//! Gauss–Legendre quadrature in `cos θ` and the midpoint rule in the
//! azimuth (exact for trigonometric polynomials, so spectrally accurate
//! for this periodic integrand) on one octant, the others being its
//! mirror images; the quantile is the root of `P(b) − p` by bisection
//! between the bounds that a single and three equal eigenvalues give,
//! `√(χ²₁(p) λ_max) ≤ b ≤ √(χ²₃(p) λ_max)`. Checked against the closed
//! forms (isotropic: `√(χ²₃(p)) s`; one direction: `√(χ²₁(p)) s`) and
//! against sampling.

use nalgebra::{Matrix3, SymmetricEigen};

/// Gauss–Legendre nodes in `cos θ` on `[0, 1]`.
const POLAR: usize = 24;
/// Midpoint nodes in the azimuth on `[0, π/2]`.
const AZIMUTH: usize = 24;

/// `F_χ₃(r)`, the distribution function of the length of a standard
/// normal 3-vector.
fn chi3_cdf(r: f64) -> f64 {
    if r <= 0.0 {
        return 0.0;
    }
    let v = libm::erf(r / core::f64::consts::SQRT_2)
        - (2.0 / core::f64::consts::PI).sqrt() * r * (-0.5 * r * r).exp();
    v.clamp(0.0, 1.0)
}

/// The Gauss–Legendre nodes and weights on `[0, 1]` (Golub–Welsch: the
/// eigenvalues of the Jacobi matrix of the Legendre polynomials, the
/// weights from the first components of its eigenvectors).
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut j = nalgebra::DMatrix::<f64>::zeros(n, n);
    for k in 1..n {
        let b = k as f64 / ((4 * k * k - 1) as f64).sqrt();
        j[(k, k - 1)] = b;
        j[(k - 1, k)] = b;
    }
    let e = SymmetricEigen::new(j);
    (0..n)
        .map(|k| {
            let x = e.eigenvalues[k];
            let w = 2.0 * e.eigenvectors[(0, k)].powi(2);
            (0.5 * (x + 1.0), 0.5 * w)
        })
        .collect()
}

/// `P(|e| ≤ b)` for `e ~ N(0, diag(λ))`, on the quadrature of the module.
struct Sphere {
    /// `(ω_x², ω_y², ω_z², weight)` of every node of the octant, the
    /// weights summing to 1.
    nodes: Vec<[f64; 4]>,
}

impl Sphere {
    fn new() -> Self {
        let polar = gauss_legendre(POLAR);
        let mut nodes = Vec::with_capacity(POLAR * AZIMUTH);
        for &(u, wu) in &polar {
            let s2 = 1.0 - u * u;
            for k in 0..AZIMUTH {
                let a = (k as f64 + 0.5) * core::f64::consts::FRAC_PI_2 / AZIMUTH as f64;
                let (sa, ca) = a.sin_cos();
                nodes.push([s2 * ca * ca, s2 * sa * sa, u * u, wu / AZIMUTH as f64]);
            }
        }
        Sphere { nodes }
    }

    fn probability(&self, lambda: [f64; 3], b: f64) -> f64 {
        self.nodes
            .iter()
            .map(|n| {
                let s = lambda[0] * n[0] + lambda[1] * n[1] + lambda[2] * n[2];
                let f = if s > 0.0 { chi3_cdf(b / s.sqrt()) } else { 1.0 };
                n[3] * f
            })
            .sum()
    }
}

/// χ²₁ and χ²₃ quantiles at 90 %.
const CHI2_1_90: f64 = 2.705_543_454_095_404;
const CHI2_3_90: f64 = 6.251_388_631_170_325;

/// The 90 % quantile of `|e|` for `e ~ N(0, Σ)` (m): the radius of the
/// ball about the predicted TCP that holds the real one nine times in
/// ten. 0 for a zero covariance; `None` for a non-finite one.
///
/// ```
/// use nalgebra::Matrix3;
/// // isotropic: the 90 % quantile of a χ₃ variable times the deviation
/// let b = axisym::calibration::bound90(&(Matrix3::identity() * 1e-10)).unwrap();
/// assert!((b / 1e-5 - 6.2514_f64.sqrt()).abs() < 1e-4);
/// ```
pub fn bound90(sigma: &Matrix3<f64>) -> Option<f64> {
    if !sigma.iter().all(|v| v.is_finite()) {
        return None;
    }
    let sym = (sigma + sigma.transpose()) * 0.5;
    let e = SymmetricEigen::new(sym);
    let mut lambda = [0.0; 3];
    for (k, l) in lambda.iter_mut().enumerate() {
        *l = e.eigenvalues[k].max(0.0);
    }
    let top = lambda.iter().copied().fold(0.0_f64, f64::max);
    if top == 0.0 {
        return Some(0.0);
    }
    // relative to the largest: the integrand is then of order one
    let rel = lambda.map(|l| l / top);
    let sphere = Sphere::new();
    let (mut lo, mut hi) = (CHI2_1_90.sqrt(), CHI2_3_90.sqrt());
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if sphere.probability(rel, mid) < 0.9 {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-12 * hi {
            break;
        }
    }
    Some(0.5 * (lo + hi) * top.sqrt())
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn closed_forms() {
        // one direction: |e| = s |z|, 90 % at 1.644854 s
        let one = Matrix3::from_diagonal(&nalgebra::Vector3::new(4.0, 0.0, 0.0));
        let b = bound90(&one).unwrap();
        assert!((b / 2.0 - 1.644_853_626_951_472_2).abs() < 1e-6, "{b}");
        // two equal: |e|² = s² χ²₂, 90 % at s √(−2 ln 0.1)
        let two = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 1.0, 0.0));
        let b = bound90(&two).unwrap();
        assert!((b - (-2.0 * 0.1_f64.ln()).sqrt()).abs() < 1e-6, "{b}");
        let three = Matrix3::identity() * 9.0;
        let b = bound90(&three).unwrap();
        assert!((b / 3.0 - CHI2_3_90.sqrt()).abs() < 1e-6, "{b}");
        assert_eq!(bound90(&Matrix3::zeros()), Some(0.0));
        assert_eq!(bound90(&(Matrix3::identity() * f64::NAN)), None);
    }

    /// Against the fraction of 400 000 sampled errors inside the bound,
    /// on a rotated covariance with unequal axes.
    #[test]
    fn matches_sampling() {
        let r = nalgebra::Rotation3::from_euler_angles(0.3, -0.7, 1.1);
        let d = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 0.3, 0.02));
        let sigma = r.matrix() * d * r.matrix().transpose();
        let b = bound90(&sigma).unwrap();
        let chol = sigma.cholesky().unwrap().l();
        let mut state = 0x1234_5678_9abc_def0_u64;
        let mut uniform = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let n = 400_000;
        let mut inside = 0;
        for _ in 0..n {
            let mut z = nalgebra::Vector3::zeros();
            for k in 0..3 {
                let (u, v) = (uniform(), uniform());
                z[k] = (-2.0 * u.ln()).sqrt() * (2.0 * core::f64::consts::PI * v).cos();
            }
            if (chol * z).norm() <= b {
                inside += 1;
            }
        }
        let p = inside as f64 / n as f64;
        // the sampling's standard deviation is 0.00047
        assert!((p - 0.9).abs() < 0.002, "{p}");
    }
}
