//! The four independent length equations as residuals of the forward
//! problem, with their Jacobian: shared by the forward kinematics, the
//! numerical IK, the construction of a manipulator (home's assembly) and the
//! analysis.

use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use nalgebra::{Matrix4, Vector4};

/// The four length residuals `(|P − U|² − l²)/(2l)` (m) and their Jacobian
/// with respect to (x, y, z, φ), the yaw column divided by the scale.
pub(crate) fn residuals(
    m: &Manipulator,
    q: [f64; 3],
    tcp: [f64; 3],
    phi: f64,
) -> (Vector4<f64>, Matrix4<f64>) {
    let (s, c) = phi.sin_cos();
    let mut r = Vector4::zeros();
    let mut jac = Matrix4::zeros();
    for (row, constraint) in m.constraints.iter().enumerate() {
        let [mx, my, _] = constraint.m;
        let rx = c * mx - s * my;
        let ry = s * mx + c * my;
        let psi = q[constraint.arm] + constraint.theta;
        let (sp, cp) = psi.sin_cos();
        let d = [
            tcp[0] + rx - constraint.a * cp,
            tcp[1] + ry - constraint.a * sp,
            tcp[2] + constraint.dz,
        ];
        let l = constraint.l;
        r[row] = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - l * l) / (2.0 * l);
        jac[(row, 0)] = d[0] / l;
        jac[(row, 1)] = d[1] / l;
        jac[(row, 2)] = d[2] / l;
        jac[(row, 3)] = (d[0] * -ry + d[1] * rx) / (l * m.scale);
    }
    (r, jac)
}
