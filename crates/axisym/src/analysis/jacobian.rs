//! Jacobians by implicit differentiation of the four independent length
//! equations.
//!
//! Row `k` of the system is the residual of one independent link (the
//! coupled arm's two links, then one link of each other arm; parallelogram
//! partners have the same equation):
//!
//! ```text
//! r_k(x, y, z, φ, q) = (|P_k − U_k|² − l_k²) / (2 l_k) = 0        (eq. 6)
//! ```
//!
//! in metres. Its differential is `A·d(x, y, z, φ) + B·dq = 0` with
//! `A = ∂r/∂(x, y, z, φ)` (4×4; the position columns are the unit link
//! directions, dimensionless; the yaw column is in m/rad) and
//! `B = ∂r/∂q` (4×3, m/rad; row `k` has one entry, in its arm's column,
//! `−a r sin q_d / l`). So
//!
//! * **inverse**: the TCP moves by `dp = d(x, y, z)`, the arms and the yaw
//!   follow: `C·(dq, dφ) = −A_xyz·dp` with `C = [B | A_φ]`, giving
//!   `∂q/∂(x, y, z)` (3×3, rad/m) and the yaw gradient `∂φ/∂(x, y, z)`
//!   (rad/m). `C` loses rank at the inverse (Type 1) singularities: `det C`
//!   is, up to sign, `B_1 B_2 B_3 B_4 · df/dφ` (f of eq. 14/15), zero when an
//!   arm and its link are collinear or when two yaw roots merge;
//! * **forward**: the arms move by `dq`, the platform follows:
//!   `A·(dp, dφ) = −B·dq`, giving `∂(x, y, z)/∂q` (3×3, m/rad) and `∂φ/∂q`
//!   (dimensionless). `A` loses rank at the direct (Type 2) singularities.
//!
//! Where both exist, `∂(x, y, z)/∂q` is the inverse of `∂q/∂(x, y, z)`.
//! Everything is on the stack (nalgebra fixed-size matrices).

use super::configuration::{AnalysisError, Configuration};
use super::differentials::relative_distance;
use super::singularities;
use crate::manipulator::Manipulator;
use crate::model::singularity::Singularity;
use nalgebra::{Matrix3, Matrix4x3, RowVector3};

/// Below this relative distance of `C` (inverse) or `A` (direct) to the
/// nearest singular matrix, `σ_min/σ_max`, the Jacobian is not computed and
/// the configuration is reported as singular: the solve would lose all its
/// digits. The solvers refuse poses long before (see
/// [`crate::ARM_LINK_SINGULAR`]).
pub const JACOBIAN_SINGULAR: f64 = 1e-12;

pub use super::differentials::{differentials, Differentials};

/// The inverse-kinematics Jacobian: how the arms and the yaw follow the TCP.
///
/// ```
/// use axisym::analysis::{jacobian, Configuration};
/// let m = axisym::presets::get("tau-quadrilateral").unwrap();
/// let tcp = [1.3, 0.1, -0.1];
/// let sol = axisym::ik::solve(&m, tcp).unwrap();
/// let c = Configuration::new(tcp, sol);
/// let j = jacobian::ik_jacobian(&m, &c).unwrap();
/// // moving the TCP by 1 µm along x moves q1 by about j.dq_dx[(0, 0)] µrad
/// let dx = 1e-6;
/// let moved = axisym::ik::solve(&m, [tcp[0] + dx, tcp[1], tcp[2]]).unwrap();
/// let fd = (moved.q[0] - sol.q[0]) / dx;
/// assert!((fd - j.dq_dx[(0, 0)]).abs() < 1e-4 * (1.0 + fd.abs()));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkJacobian {
    /// `∂q_i/∂(x, y, z)_k` (rad/m): row i is arm i, column k is x, y, z.
    pub dq_dx: Matrix3<f64>,
    /// The yaw gradient `∂φ/∂(x, y, z)` (rad/m).
    pub dphi_dx: RowVector3<f64>,
}

/// The forward-kinematics Jacobian: how the platform follows the arms.
///
/// ```
/// use axisym::analysis::{jacobian, Configuration};
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let c = Configuration::from(m.home());
/// let fk = jacobian::fk_jacobian(&m, &c).unwrap();
/// let ik = jacobian::ik_jacobian(&m, &c).unwrap();
/// // the two are inverses of each other
/// assert!((fk.dx_dq * ik.dq_dx - nalgebra::Matrix3::identity()).amax() < 1e-9);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FkJacobian {
    /// `∂(x, y, z)_k/∂q_i` (m/rad): row k is x, y, z, column i is arm i.
    pub dx_dq: Matrix3<f64>,
    /// `∂φ/∂q_i` (dimensionless).
    pub dphi_dq: RowVector3<f64>,
}

/// The inverse-kinematics Jacobian at a configuration.
///
/// The configuration should close (come from the IK or FK); the result is
/// the derivative of the solution through it.
///
/// # Errors
///
/// [`AnalysisError::NonFinite`] for a non-finite configuration;
/// [`AnalysisError::Singular`] with [`Singularity::ArmLinkCollinear`] or
/// [`Singularity::YawRootsMerge`] where `C` is singular (relative distance
/// below [`JACOBIAN_SINGULAR`]).
pub fn ik_jacobian(m: &Manipulator, c: &Configuration) -> Result<IkJacobian, AnalysisError> {
    c.check()?;
    let d = differentials(m, c);
    ik_from(m, c, &d, relative_distance(&d.inverse_matrix()))
}

pub(crate) fn ik_from(
    m: &Manipulator,
    c: &Configuration,
    d: &Differentials,
    distance: f64,
) -> Result<IkJacobian, AnalysisError> {
    let singular = || {
        let (arm_link, slope) = singularities::detail(m, c);
        let merge = singularities::yaw_merge(m, d);
        let s = if arm_link.sin_qd <= merge.abs() {
            Singularity::ArmLinkCollinear {
                arm: arm_link.arm,
                link: arm_link.link,
                sin_qd: arm_link.sin_qd,
            }
        } else {
            Singularity::YawRootsMerge { slope: slope.abs() }
        };
        AnalysisError::Singular(s)
    };
    if !(distance >= JACOBIAN_SINGULAR) {
        return Err(singular());
    }
    let rhs: Matrix4x3<f64> = -d.pose.fixed_view::<4, 3>(0, 0);
    let x = d.inverse_matrix().lu().solve(&rhs).ok_or_else(singular)?;
    if !x.iter().all(|v| v.is_finite()) {
        return Err(singular());
    }
    Ok(IkJacobian {
        dq_dx: x.fixed_view::<3, 3>(0, 0).into_owned(),
        dphi_dx: x.fixed_view::<1, 3>(3, 0).into_owned(),
    })
}

/// The forward-kinematics Jacobian at a configuration.
///
/// # Errors
///
/// [`AnalysisError::NonFinite`] for a non-finite configuration;
/// [`AnalysisError::Singular`] with [`Singularity::Direct`] where `A` is
/// singular (relative distance below [`JACOBIAN_SINGULAR`]).
pub fn fk_jacobian(m: &Manipulator, c: &Configuration) -> Result<FkJacobian, AnalysisError> {
    c.check()?;
    let d = differentials(m, c);
    let distance = relative_distance(&d.scaled_pose(m.scale));
    fk_from(m, &d, distance)
}

pub(crate) fn fk_from(
    m: &Manipulator,
    d: &Differentials,
    distance: f64,
) -> Result<FkJacobian, AnalysisError> {
    let singular = || {
        let det = d.scaled_pose(m.scale).determinant().abs();
        AnalysisError::Singular(Singularity::Direct {
            det: if det.is_finite() { det } else { 0.0 },
        })
    };
    if !(distance >= JACOBIAN_SINGULAR) {
        return Err(singular());
    }
    let rhs: Matrix4x3<f64> = -d.joints;
    let x = d.pose.lu().solve(&rhs).ok_or_else(singular)?;
    if !x.iter().all(|v| v.is_finite()) {
        return Err(singular());
    }
    Ok(FkJacobian {
        dx_dq: x.fixed_view::<3, 3>(0, 0).into_owned(),
        dphi_dq: x.fixed_view::<1, 3>(3, 0).into_owned(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn determinant_of_c_factors_into_arm_terms_and_the_yaw_slope() {
        // det C = ±B1 B2 B3 B4 · df/dφ: the inverse singularities are exactly
        // the single arms' arm–link collinearities and the yaw-root merges.
        for name in crate::presets::names() {
            let m = crate::presets::get(name).unwrap();
            let c = Configuration::from(m.home());
            let d = differentials(&m, &c);
            let det = d.inverse_matrix().determinant();
            let b: f64 = (0..4)
                .map(|k| d.joints[(k, m.constraints[k].arm)])
                .product();
            let (_, slope) = super::super::singularities::detail(&m, &c);
            let predicted = b * slope;
            assert!(
                (det.abs() - predicted.abs()).abs() < 1e-9 * det.abs(),
                "{name}: {det} vs {predicted}"
            );
        }
    }
}
