//! The exact velocity and acceleration maps of the platform in the arm
//! angles: the kinematics the dynamics stand on.
//!
//! With `x = (x, y, z, φ)` the platform's pose and `r(x, q) = 0` the four
//! independent length equations (`r_k = (|d_k|² − l_k²)/(2 l_k)`,
//! `d_k = P_k − U_k`), one and two time derivatives give
//!
//! ```text
//! ṙ = A ẋ + B q̇ = 0                      (A = ∂r/∂x, B = ∂r/∂q)
//! r̈ = A ẍ + B q̈ + b(x, q, ẋ, q̇) = 0
//! b_k = (|ḋ_k|² + d_k · (q̇_i² U_k,xy − φ̇² R(φ) Mp_k,xy)) / l_k
//! ```
//!
//! where `U_k,xy = a (cos ψ, sin ψ, 0)`, `ψ = q_i + θ_k`, is the centripetal
//! part of `Ü_k`, `R(φ) Mp_k,xy` that of `P̈_k`, and
//! `ḋ_k = ṫ + φ̇ ∂P_k/∂φ − q̇_i ∂U_k/∂q_i`. `r` is quadratic in the joint
//! positions, so `b` is exact. One LU factorisation of `A` gives both maps:
//!
//! ```text
//! ẋ = G q̇,     G = −A⁻¹ B                (the FK Jacobian, 4×3)
//! ẍ = G q̈ + β, β = −A⁻¹ b                (β: the velocity-quadratic bias)
//! ```

use super::error::DynamicsError;
use crate::analysis::jacobian::{differentials, JACOBIAN_SINGULAR};
use crate::analysis::{AnalysisError, Configuration};
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::singularity::Singularity;
use nalgebra::{Matrix4x3, Vector3, Vector4};

/// The platform's velocity and acceleration maps at a configuration, for
/// given joint velocities.
///
/// ```
/// use axisym::analysis::Configuration;
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let c = Configuration::from(m.home());
/// let motion = axisym::dynamics::platform_motion(&m, &c, [0.3, -0.2, 0.1]).unwrap();
/// let fk = axisym::analysis::jacobian::fk_jacobian(&m, &c).unwrap();
/// // G's first three rows are the FK Jacobian
/// assert!((motion.velocity_map.fixed_view::<3, 3>(0, 0) - fk.dx_dq).amax() < 1e-12);
/// let xdd = motion.acceleration([0.0; 3]); // the bias β alone
/// let bias: [f64; 4] = motion.bias.into();
/// assert_eq!(xdd, bias);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlatformMotion {
    /// `G = ∂(x, y, z, φ)/∂q` (rows x, y, z in m/rad, φ dimensionless).
    pub velocity_map: Matrix4x3<f64>,
    /// `ẋ = G q̇`: the platform's velocity (m/s, rad/s).
    pub velocity: Vector4<f64>,
    /// `β`: the platform's acceleration at `q̈ = 0` (m/s², rad/s²), quadratic
    /// in `q̇`.
    pub bias: Vector4<f64>,
}

impl PlatformMotion {
    /// `ẍ = G q̈ + β`: the platform's acceleration `(ẍ, ÿ, z̈, φ̈)`.
    pub fn acceleration(&self, qdd: [f64; 3]) -> [f64; 4] {
        (self.velocity_map * Vector3::from(qdd) + self.bias).into()
    }
}

/// The [`PlatformMotion`] at a (closed) configuration with joint velocities
/// `qd` (rad/s, readings' sense).
///
/// # Errors
///
/// [`DynamicsError::NonFinite`] for a non-finite `qd`;
/// [`DynamicsError::Configuration`] for a non-finite configuration or at a
/// direct singularity ([`Singularity::Direct`]: the relative distance of `A`
/// to a singular matrix, bounded below by `3^{3/2} |det A| / ‖A‖_F⁴` with
/// the yaw column scaled, is under [`JACOBIAN_SINGULAR`]).
pub fn platform_motion(
    m: &Manipulator,
    c: &Configuration,
    qd: [f64; 3],
) -> Result<PlatformMotion, DynamicsError> {
    c.check().map_err(DynamicsError::Configuration)?;
    if !qd.iter().all(|v| v.is_finite()) {
        return Err(DynamicsError::NonFinite { what: "velocity" });
    }
    let d = differentials(m, c);
    let singular = |det: f64| {
        DynamicsError::Configuration(AnalysisError::Singular(Singularity::Direct {
            det: if det.is_finite() { det.abs() } else { 0.0 },
        }))
    };
    // the dimensionless A (yaw column / scale): its |det| and Frobenius norm
    let a = d.pose;
    let lu = a.lu();
    let det_scaled = lu.determinant() / m.scale;
    let f2: f64 = a
        .iter()
        .enumerate()
        .map(|(i, v)| {
            if i >= 12 {
                v * v / (m.scale * m.scale)
            } else {
                v * v
            }
        })
        .sum();
    // 3^{3/2} = 5.196…, rounded down: σ_min/σ_max ≥ this bound
    let bound = 5.196 * det_scaled.abs() / (f2 * f2);
    if !(bound >= JACOBIAN_SINGULAR) {
        return Err(singular(det_scaled));
    }
    // velocities first: G = −A⁻¹ B
    let rhs: Matrix4x3<f64> = -d.joints;
    let g = lu.solve(&rhs).ok_or_else(|| singular(det_scaled))?;
    let xd = g * Vector3::from(qd);
    // b of the second derivative, then β = −A⁻¹ b
    let (s, co) = c.phi.sin_cos();
    let mut b = Vector4::zeros();
    for (row, k) in m.constraints.iter().enumerate() {
        let [mx, my, _] = k.m;
        let rx = co * mx - s * my;
        let ry = s * mx + co * my;
        let (sp, cp) = (c.q[k.arm] + k.theta).sin_cos();
        let (ux, uy) = (k.a * cp, k.a * sp);
        let dv = [c.tcp[0] + rx - ux, c.tcp[1] + ry - uy, c.tcp[2] + k.dz];
        let w = qd[k.arm];
        let phid = xd[3];
        // ḋ = ṫ + φ̇ (−r_y, r_x, 0) − q̇ (−u_y, u_x, 0)
        let ddot = [
            xd[0] - phid * ry + w * uy,
            xd[1] + phid * rx - w * ux,
            xd[2],
        ];
        let centripetal_u = [w * w * ux, w * w * uy];
        let centripetal_p = [phid * phid * rx, phid * phid * ry];
        b[row] = (ddot[0] * ddot[0]
            + ddot[1] * ddot[1]
            + ddot[2] * ddot[2]
            + dv[0] * (centripetal_u[0] - centripetal_p[0])
            + dv[1] * (centripetal_u[1] - centripetal_p[1]))
            / k.l;
    }
    let bias = lu.solve(&(-b)).ok_or_else(|| singular(det_scaled))?;
    if !(g.iter().all(|v| v.is_finite()) && bias.iter().all(|v| v.is_finite())) {
        return Err(singular(det_scaled));
    }
    Ok(PlatformMotion {
        velocity_map: g,
        velocity: xd,
        bias,
    })
}
