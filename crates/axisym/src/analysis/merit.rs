//! Figures of merit at a pose: the conditioning of the IK Jacobian and the
//! parasitic yaw of eq. (13).
//!
//! **Conditioning.** The matrix is the IK Jacobian `J = ∂q/∂(x, y, z)`
//! (3×3, rad/m; [`IkJacobian::dq_dx`]). Its singular values
//! `σ1 ≥ σ2 ≥ σ3` are in rad/m: the largest and smallest arm-angle rates per
//! unit TCP speed over all directions. Every input of `J` is a length and
//! every output an angle, so its condition number `σ1/σ3` is dimensionless
//! and needs no characteristic length: 1 is isotropic, ∞ singular.
//!
//! **Parasitic yaw**, eq. (13): `φ(x, y, z) = atan2(y, x) + φ_m + φ_p(x, y, z)`,
//! `φ_m` the mean of `φ − atan2(y, x)` over the reachable part of the plane
//! y = 0. By the axis symmetry `φ − atan2(y, x)` is the same in every radial
//! half-plane, so `φ_m` is the mean over the half-plane (r, z) of a
//! [workspace scan](super::workspace::Workspace); `φ_p` is what is left.

use super::jacobian::IkJacobian;
use crate::formulas::arm::wrap;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use nalgebra::Matrix3;

/// The singular values and the condition number of the IK Jacobian.
///
/// ```
/// use axisym::analysis::{jacobian, merit::Conditioning, Configuration};
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let j = jacobian::ik_jacobian(&m, &Configuration::from(m.home())).unwrap();
/// let c = Conditioning::of(&j).unwrap();
/// let [s1, s2, s3] = c.singular_values;
/// assert!(s1 >= s2 && s2 >= s3 && s3 > 0.0);
/// assert!((c.condition - s1 / s3).abs() < 1e-12 * c.condition);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conditioning {
    /// `σ1 ≥ σ2 ≥ σ3` of `∂q/∂(x, y, z)` (rad/m).
    pub singular_values: [f64; 3],
    /// `σ1/σ3` (dimensionless, ≥ 1).
    pub condition: f64,
}

impl Conditioning {
    /// Of the IK Jacobian; `None` if it is rank-deficient or not finite.
    pub fn of(j: &IkJacobian) -> Option<Self> {
        Self::of_matrix(&j.dq_dx)
    }

    /// Of any 3×3 matrix; `None` if it is rank-deficient or not finite.
    ///
    /// ```
    /// let m = nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 4.0, 2.0));
    /// let c = axisym::analysis::merit::Conditioning::of_matrix(&m).unwrap();
    /// for (s, expected) in c.singular_values.iter().zip([4.0, 2.0, 1.0]) {
    ///     assert!((s - expected).abs() < 1e-14);
    /// }
    /// assert!((c.condition - 4.0).abs() < 1e-14);
    /// ```
    pub fn of_matrix(j: &Matrix3<f64>) -> Option<Self> {
        if !j.iter().all(|v| v.is_finite()) {
            return None;
        }
        let svd = j.try_svd(false, false, f64::EPSILON, 200)?;
        let mut s = [
            svd.singular_values[0],
            svd.singular_values[1],
            svd.singular_values[2],
        ];
        s.sort_by(|a, b| b.total_cmp(a));
        let condition = s[0] / s[2];
        if !(s[2] > 0.0) || !condition.is_finite() {
            return None;
        }
        Some(Conditioning {
            singular_values: s,
            condition,
        })
    }
}

/// `φ − atan2(y, x)` (rad, wrapped to (−π, π]): the yaw relative to the
/// radial direction of the TCP (0 on the axis, where atan2(0, 0) = 0).
///
/// ```
/// let off = axisym::analysis::merit::yaw_offset([0.0, 2.0, 0.0], 1.8);
/// assert!((off - (1.8 - core::f64::consts::FRAC_PI_2)).abs() < 1e-15);
/// ```
pub fn yaw_offset(tcp: [f64; 3], phi: f64) -> f64 {
    wrap(phi - tcp[1].atan2(tcp[0]))
}

/// The decomposition of eq. (13) for one manipulator: its `φ_m`.
///
/// A plain value: compute it once (a workspace scan) and pass it along.
///
/// ```
/// use axisym::analysis::merit::ParasiticYaw;
/// let m = axisym::presets::get("tau-quadrilateral").unwrap();
/// let yaw = ParasiticYaw::of(&m, 40).unwrap();
/// let h = m.home();
/// // home's yaw is φ_m + φ_p at home, φ_p small for this design
/// assert!(yaw.phi_p(h.tcp, h.phi).abs() < 0.2);
/// assert!((yaw.phi_m() + yaw.phi_p(h.tcp, h.phi) - h.phi).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParasiticYaw {
    phi_m: f64,
}

impl ParasiticYaw {
    /// From a known `φ_m` (rad).
    ///
    /// ```
    /// let yaw = axisym::analysis::merit::ParasiticYaw::new(0.1);
    /// assert!((yaw.phi_p([1.0, 0.0, 0.0], 0.15) - 0.05).abs() < 1e-15);
    /// ```
    pub fn new(phi_m: f64) -> Self {
        ParasiticYaw { phi_m: wrap(phi_m) }
    }

    /// `φ_m` (rad).
    pub fn phi_m(&self) -> f64 {
        self.phi_m
    }

    /// `φ_p(x, y, z) = φ − atan2(y, x) − φ_m` (rad, wrapped to (−π, π]) for
    /// a TCP and its yaw.
    pub fn phi_p(&self, tcp: [f64; 3], phi: f64) -> f64 {
        wrap(yaw_offset(tcp, phi) - self.phi_m)
    }
}
