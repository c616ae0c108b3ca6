//! The Cartesian stiffness at the TCP: the 6×6 matrix, its compliance, the
//! translational stiffness's extremes and the deflection under a wrench.

use super::error::StiffnessError;
use super::model::Stiffness;
use crate::analysis::{AnalysisError, Configuration};
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use nalgebra::{Matrix3, Matrix6, SymmetricEigen, Vector6};

/// A pose is singular when the reciprocal condition bound of its scaled
/// 6×6 stiffness is under this (see [`StiffnessError::Singular`]).
pub const STIFFNESS_SINGULAR: f64 = 1e-12;

/// The stiffness of the platform at one pose, at the TCP, in the base frame.
///
/// Rows and columns in the order `x, y, z, rx, ry, rz`: a wrench
/// `(fx, fy, fz, mx, my, mz)` (N, N·m) at the TCP and the platform's
/// translation at the TCP and small rotation about it (m, rad),
/// `w = K u`, `u = C w`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartesianStiffness {
    /// `K` (N/m, N/rad, N·m/rad): symmetric, positive definite.
    pub matrix: Matrix6<f64>,
    /// `C = K⁻¹` (m/N, rad/N, rad/(N·m)).
    pub compliance: Matrix6<f64>,
    /// The translational stiffness under a force at the TCP (the
    /// platform free to rotate): `1/λ` of the eigenvalues `λ` of `C`'s
    /// translational 3×3 block, smallest first (N/m).
    pub translational: [f64; 3],
    /// Their directions (unit; each with its largest component positive).
    pub directions: [[f64; 3]; 3],
}

/// The platform's displacement under a wrench at the TCP, to first order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Deflection {
    /// The TCP's translation `(dx, dy, dz)` (m).
    pub translation: [f64; 3],
    /// The platform's small rotation `(drx, dry, drz)` about the base axes
    /// (rad): `drz` is the yaw, `drx` and `dry` the tilt.
    pub rotation: [f64; 3],
}

impl Deflection {
    /// The yaw `drz` (rad).
    pub fn yaw(&self) -> f64 {
        self.rotation[2]
    }

    /// The tilt, `|(drx, dry)|` (rad): the angle the platform's z axis
    /// turns by.
    pub fn tilt(&self) -> f64 {
        self.rotation[0].hypot(self.rotation[1])
    }
}

impl CartesianStiffness {
    /// The smallest translational stiffness (N/m).
    pub fn k_min(&self) -> f64 {
        self.translational[0]
    }

    /// The largest translational stiffness (N/m).
    pub fn k_max(&self) -> f64 {
        self.translational[2]
    }

    /// The direction of the smallest translational stiffness (unit).
    pub fn k_min_direction(&self) -> [f64; 3] {
        self.directions[0]
    }

    /// The direction of the largest translational stiffness (unit).
    pub fn k_max_direction(&self) -> [f64; 3] {
        self.directions[2]
    }

    /// The deflection under a wrench `(fx, fy, fz, mx, my, mz)` (N, N·m) at
    /// the TCP, `u = C w`.
    ///
    /// ```
    /// use axisym::{PerArm, StiffnessModel};
    /// let m = axisym::presets::get("tau-triangular").unwrap();
    /// let model = StiffnessModel { link_ea: Some(PerArm::All(2.0e7)), ..Default::default() };
    /// let s = axisym::stiffness::Stiffness::with_model(&m, &model)?;
    /// let k = s.at_tcp(&m, [1.1, 0.2, -0.1])?;
    /// let u = k.deflection([0.0, 0.0, -100.0, 0.0, 0.0, 0.0])?;
    /// assert!(u.translation[2] < 0.0); // pushed down, it gives downwards
    /// # Ok::<(), axisym::stiffness::StiffnessError>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`StiffnessError::NonFiniteWrench`].
    pub fn deflection(&self, wrench: [f64; 6]) -> Result<Deflection, StiffnessError> {
        if !wrench.iter().all(|v| v.is_finite()) {
            return Err(StiffnessError::NonFiniteWrench);
        }
        let u = self.compliance * Vector6::from(wrench);
        Ok(Deflection {
            translation: [u[0], u[1], u[2]],
            rotation: [u[3], u[4], u[5]],
        })
    }
}

impl Stiffness {
    /// The Cartesian stiffness at a closed configuration (from the IK or
    /// the FK).
    ///
    /// # Errors
    ///
    /// [`StiffnessError::Singular`] where the structure has no finite
    /// stiffness; [`StiffnessError::Configuration`] for a configuration not
    /// finite; [`StiffnessError::OtherManipulator`].
    pub fn at(
        &self,
        m: &Manipulator,
        conf: &Configuration,
    ) -> Result<CartesianStiffness, StiffnessError> {
        let k = self.condensed(m, conf)?;
        cartesian(k, m.scale())
    }

    /// The Cartesian stiffness at a TCP (its IK first).
    ///
    /// # Errors
    ///
    /// [`StiffnessError::Configuration`] with the IK's error (status
    /// `unreachable`, …), and those of [`Stiffness::at`].
    pub fn at_tcp(
        &self,
        m: &Manipulator,
        tcp: [f64; 3],
    ) -> Result<CartesianStiffness, StiffnessError> {
        let sol = crate::solvers::ik::solve(m, tcp)
            .map_err(|e| StiffnessError::Configuration(AnalysisError::Ik(e)))?;
        self.at(m, &Configuration::new(tcp, sol))
    }
}

/// `K`, checked, with its compliance and translational extremes; rotations
/// scaled by `scale` for the condition.
pub(crate) fn cartesian(k: Matrix6<f64>, scale: f64) -> Result<CartesianStiffness, StiffnessError> {
    let mut s = Vector6::repeat(1.0);
    for i in 3..6 {
        s[i] = 1.0 / scale;
    }
    let scaled = Matrix6::from_fn(|i, j| k[(i, j)] * s[i] * s[j]);
    if !scaled.iter().all(|v| v.is_finite()) {
        return Err(StiffnessError::Singular { rcond: 0.0 });
    }
    let chol = scaled
        .cholesky()
        .ok_or(StiffnessError::Singular { rcond: 0.0 })?;
    let inverse = chol.inverse();
    let rcond = 1.0 / (scaled.norm() * inverse.norm());
    if !(rcond >= STIFFNESS_SINGULAR) {
        return Err(StiffnessError::Singular {
            rcond: if rcond.is_finite() { rcond } else { 0.0 },
        });
    }
    let c = Matrix6::from_fn(|i, j| inverse[(i, j)] * s[i] * s[j]);
    let c = (c + c.transpose()) * 0.5;
    let ctt: Matrix3<f64> = c.fixed_view::<3, 3>(0, 0).into_owned();
    let eigen = SymmetricEigen::new(ctt);
    // compliance largest first: stiffness smallest first
    let mut order = [0usize, 1, 2];
    order.sort_by(|a, b| eigen.eigenvalues[*b].total_cmp(&eigen.eigenvalues[*a]));
    let mut translational = [0.0; 3];
    let mut directions = [[0.0; 3]; 3];
    for (slot, &i) in order.iter().enumerate() {
        let lambda = eigen.eigenvalues[i];
        if !(lambda > 0.0) {
            return Err(StiffnessError::Singular { rcond: 0.0 });
        }
        translational[slot] = 1.0 / lambda;
        let v = eigen.eigenvectors.column(i);
        let big = (0..3)
            .max_by(|a, b| v[*a].abs().total_cmp(&v[*b].abs()))
            .unwrap_or(0);
        let sign = if v[big] < 0.0 { -1.0 } else { 1.0 };
        let norm = v.norm();
        directions[slot] = [0, 1, 2].map(|r| sign * v[r] / norm);
    }
    Ok(CartesianStiffness {
        matrix: k,
        compliance: c,
        translational,
        directions,
    })
}
