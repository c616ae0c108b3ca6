//! The length equations and their partial derivatives at a configuration:
//! the raw material of the Jacobians and the singularity distances.

use super::configuration::Configuration;
#[cfg(feature = "std")]
use crate::formulas::determinant::det4;
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use nalgebra::{Matrix4, Matrix4x3, Vector4};

/// The length equations and their partial derivatives at one configuration.
///
/// ```
/// use axisym::analysis::{jacobian, Configuration};
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let d = jacobian::differentials(&m, &Configuration::from(m.home()));
/// assert!(d.residual.amax() < 1e-12); // home closes
/// // the position columns are unit link directions
/// assert!((d.pose.fixed_view::<1, 3>(0, 0).norm() - 1.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Differentials {
    /// `r_k = (|P_k − U_k|² − l_k²)/(2 l_k)` (m) of the four independent
    /// links: the coupled arm's two, then one of each other arm.
    pub residual: Vector4<f64>,
    /// `A = ∂r/∂(x, y, z, φ)`: columns x, y, z dimensionless, φ in m/rad.
    pub pose: Matrix4<f64>,
    /// `B = ∂r/∂(q1, q2, q3)` (m/rad), columns in the robot file's arm order.
    pub joints: Matrix4x3<f64>,
}

/// Computes the [`Differentials`] at a configuration (no check that it closes).
///
/// ```
/// use axisym::analysis::{jacobian, Configuration};
/// let m = axisym::presets::get("symmetric-parallel").unwrap();
/// let d = jacobian::differentials(&m, &Configuration::from(m.home()));
/// // every row of B has exactly one non-zero entry: the link's own arm
/// for row in 0..4 {
///     assert_eq!(d.joints.row(row).iter().filter(|v| **v != 0.0).count(), 1);
/// }
/// ```
pub fn differentials(m: &Manipulator, c: &Configuration) -> Differentials {
    // One pass over the links, each sine and cosine computed once; the
    // arithmetic is that of `solvers::residuals` (A and the residual) and of
    // the platform joint (B), so the values are the same to the bit.
    let (s, co) = c.phi.sin_cos();
    let mut residual = Vector4::zeros();
    let mut pose = Matrix4::zeros();
    let mut joints = Matrix4x3::zeros();
    for (row, k) in m.constraints.iter().enumerate() {
        let [mx, my, _] = k.m;
        let rx = co * mx - s * my;
        let ry = s * mx + co * my;
        let (sp, cp) = (c.q[k.arm] + k.theta).sin_cos();
        let d = [
            c.tcp[0] + rx - k.a * cp,
            c.tcp[1] + ry - k.a * sp,
            c.tcp[2] + k.dz,
        ];
        let l = k.l;
        residual[row] = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - l * l) / (2.0 * l);
        pose[(row, 0)] = d[0] / l;
        pose[(row, 1)] = d[1] / l;
        pose[(row, 2)] = d[2] / l;
        pose[(row, 3)] = (d[0] * -ry + d[1] * rx) / (l * m.scale) * m.scale;
        // d = P − U and ∂d/∂q = (a sin ψ, −a cos ψ, 0)
        let p = k.platform_joint(c.tcp, co, s);
        let dx = p[0] - k.a * cp;
        let dy = p[1] - k.a * sp;
        joints[(row, k.arm)] = k.a * (dx * sp - dy * cp) / k.l;
    }
    Differentials {
        residual,
        pose,
        joints,
    }
}

impl Differentials {
    /// `C = [B | A_φ] = ∂r/∂(q1, q2, q3, φ)` (m/rad), the matrix of the
    /// inverse problem.
    pub fn inverse_matrix(&self) -> Matrix4<f64> {
        let mut c = Matrix4::zeros();
        c.fixed_view_mut::<4, 3>(0, 0).copy_from(&self.joints);
        c.set_column(3, &self.pose.column(3));
        c
    }

    /// `A` with its yaw column divided by the manipulator's `scale`: every
    /// entry dimensionless. Its `|det|` is what the solvers compare with
    /// [`crate::fk::DIRECT_SINGULAR`].
    pub fn scaled_pose(&self, scale: f64) -> Matrix4<f64> {
        let mut a = self.pose;
        for row in 0..4 {
            a[(row, 3)] /= scale;
        }
        a
    }
}

/// Absolute slack of [`relative_distance_lower_bound`] against a computed
/// [`relative_distance`]: the SVD is backward stable, so its ratio is within
/// a few hundred ulps of the exact one, and so is the bound's determinant.
#[cfg(feature = "std")]
pub(crate) const LOWER_BOUND_SLACK: f64 = 1e-12;

/// A lower bound of [`relative_distance`] without the SVD, from the
/// determinant and the Frobenius norm: `σ_4 = |det|/(σ_1 σ_2 σ_3)`,
/// `σ_1 σ_2 σ_3 ≤ (‖M‖_F²/3)^{3/2}` (the arithmetic–geometric mean
/// inequality) and `σ_1 ≤ ‖M‖_F` give
/// `σ_4/σ_1 ≥ 3^{3/2} |det M| / ‖M‖_F⁴`, less [`LOWER_BOUND_SLACK`] for
/// rounding. NaN (comparisons fail) for a non-finite matrix. (Used by the
/// workspace scan, which needs `std`.)
#[cfg(feature = "std")]
pub(crate) fn relative_distance_lower_bound(m: &Matrix4<f64>) -> f64 {
    let f2: f64 = m.iter().map(|v| v * v).sum();
    // by 2×2 minors (its rounding, a few ulps of ‖M‖_F⁴, is inside the slack)
    let columns: [[f64; 4]; 4] = (*m).into();
    // 3^{3/2} = 5.19615…, rounded down
    5.196 * det4(&columns).abs() / (f2 * f2) - LOWER_BOUND_SLACK
}

/// `σ_min/σ_max` of a 4×4 matrix (0 for a non-finite one): its relative
/// 2-norm distance to the nearest singular matrix.
pub(crate) fn relative_distance(m: &Matrix4<f64>) -> f64 {
    if !m.iter().all(|v| v.is_finite()) {
        return 0.0;
    }
    let Some(svd) = m.try_svd(false, false, f64::EPSILON, 200) else {
        return 0.0;
    };
    let s = svd.singular_values;
    let max = s.max();
    let min = s.min();
    if max > 0.0 {
        (min / max).max(0.0)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solvers::residuals::residuals;

    /// The one-pass [`differentials`] gives the values of the residuals'
    /// Jacobian and of the platform joints to the bit (what it replaced).
    #[test]
    fn one_pass_is_the_old_composition_to_the_bit() {
        for name in crate::presets::names() {
            let m = crate::presets::get(name).unwrap();
            let h = m.home();
            for k in 0..200 {
                let t = k as f64 * 0.01;
                let tcp = [
                    h.tcp[0] + 0.3 * t.sin(),
                    h.tcp[1] - 0.2 * t,
                    h.tcp[2] + 0.1 * t.cos(),
                ];
                let c = Configuration {
                    tcp,
                    q: [h.q[0] + 0.1 * t, h.q[1] - 0.05 * t, h.q[2] + 0.02 * t],
                    phi: h.phi + 0.3 * t,
                };
                let (residual, mut pose) = residuals(&m, c.q, c.tcp, c.phi);
                for row in 0..4 {
                    pose[(row, 3)] *= m.scale;
                }
                let (sin_phi, cos_phi) = c.phi.sin_cos();
                let mut joints = Matrix4x3::zeros();
                for (row, k) in m.constraints.iter().enumerate() {
                    let p = k.platform_joint(c.tcp, cos_phi, sin_phi);
                    let (sp, cp) = (c.q[k.arm] + k.theta).sin_cos();
                    let dx = p[0] - k.a * cp;
                    let dy = p[1] - k.a * sp;
                    joints[(row, k.arm)] = k.a * (dx * sp - dy * cp) / k.l;
                }
                let d = differentials(&m, &c);
                let bits = |v: &[f64]| {
                    v.iter()
                        .map(|x| x.to_bits())
                        .collect::<alloc::vec::Vec<_>>()
                };
                assert_eq!(
                    bits(d.residual.as_slice()),
                    bits(residual.as_slice()),
                    "{name}"
                );
                assert_eq!(bits(d.pose.as_slice()), bits(pose.as_slice()), "{name}");
                assert_eq!(bits(d.joints.as_slice()), bits(joints.as_slice()), "{name}");
            }
        }
    }
}
