//! The elastic energy at a pose, assembled arm by arm in the 9 coordinates
//! (platform 6, arm angles 3), and condensed onto the platform.
//!
//! A link of direction `e` (unit, from `U` to `P`) and platform offset
//! `r = P − T` lengthens, for a platform translation `δt`, small rotation
//! `δθ` and arm rotation `δq_k`, by
//!
//! ```text
//! δl = e·(δt + δθ × r − ∂U/∂q_k δq_k) = D·(δt, δθ, δq_k)
//! D  = (e, r × e, −e·∂U/∂q_k),          ∂U/∂q_k = (−U_y, U_x, 0)
//! ```
//!
//! With rigid arms each link stores `½ k δl²`, `k = EA/l`. With an elastic
//! arm, its links and its beam are springs in series: the arm's links'
//! tensions `f` stretch the links by `diag(1/k) f` and bend the beam by
//! `E C Eᵀ f` (`E`'s rows `(e, d × e)` in the beam's frame, `C` its tip
//! compliance, see `beam`), so the arm stores
//! `½ δlᵀ (diag(1/k) + E C Eᵀ)⁻¹ δl`: the beam's six coordinates
//! condensed exactly. Arm k's energy involves only `δq_k` of the arm
//! angles, so each arm gives a 7×7 block `[P b; bᵀ c]`, and the drive
//! adds `½ κ_k δq_k²`. The 9×9 stiffness is their sum; condensing each
//! `δq_k` (a Schur complement, the arm angles free) gives the Cartesian
//! stiffness
//!
//! ```text
//! K = Σ_k (P_k − b_k b_kᵀ / (c_k + κ_k))          (rigid drive: P_k)
//! ```
//!
//! exactly, with no derivative taken numerically.

use super::beam::MAX_ARM_LINKS;
use super::error::StiffnessError;
use super::model::Stiffness;
use crate::analysis::{AnalysisError, Configuration};
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use nalgebra::{Matrix4, Matrix6, SMatrix, SVector, Vector3, Vector6};

/// One arm's share of the 9×9 stiffness: its platform block `p`, its
/// coupling `b` to its own arm angle and that angle's `c` (without the
/// drive).
#[derive(Debug, Clone, Copy)]
pub(crate) struct ArmBlock {
    pub(crate) p: Matrix6<f64>,
    pub(crate) b: Vector6<f64>,
    pub(crate) c: f64,
}

impl Stiffness {
    /// The three arms' blocks at a closed configuration.
    pub(crate) fn blocks(
        &self,
        m: &Manipulator,
        conf: &Configuration,
    ) -> Result<[ArmBlock; 3], StiffnessError> {
        self.check(m)?;
        conf.check().map_err(StiffnessError::Configuration)?;
        let tcp = Vector3::from(conf.tcp);
        let mut out = [ArmBlock {
            p: Matrix6::zeros(),
            b: Vector6::zeros(),
            c: 0.0,
        }; 3];
        for (arm, block) in out.iter_mut().enumerate() {
            let (first, n) = self.arms[arm];
            let links = &m.arms()[arm].links;
            let q = conf.q[arm];
            let mut rows = [SVector::<f64, 7>::zeros(); MAX_ARM_LINKS];
            let mut beam_rows = [Vector6::<f64>::zeros(); MAX_ARM_LINKS];
            for (j, link) in links.iter().enumerate().take(n) {
                let u = Vector3::from(link.upper_joint(q));
                let p = Vector3::from(link.platform_joint(conf.tcp, conf.phi));
                let d = p - u;
                let len = d.norm();
                if !(len > 0.0 && len.is_finite()) {
                    return Err(StiffnessError::Configuration(AnalysisError::NonFinite {
                        what: "tcp",
                    }));
                }
                let e = d / len;
                let rxe = (p - tcp).cross(&e);
                let du = Vector3::new(-u.y, u.x, 0.0);
                rows[j] = SVector::<f64, 7>::from_column_slice(&[
                    e.x,
                    e.y,
                    e.z,
                    rxe.x,
                    rxe.y,
                    rxe.z,
                    -e.dot(&du),
                ]);
                if let Some(beams) = &self.beams {
                    let beam = &beams[arm];
                    let (s, c) = (q + beam.beta).sin_cos();
                    let eb = Vector3::new(c * e.x + s * e.y, -s * e.x + c * e.y, e.z);
                    let dxe = beam.offsets[j].cross(&eb);
                    beam_rows[j] = Vector6::new(eb.x, eb.y, eb.z, dxe.x, dxe.y, dxe.z);
                }
            }
            let mut k7 = SMatrix::<f64, 7, 7>::zeros();
            match &self.beams {
                None => {
                    for (j, row) in rows.iter().enumerate().take(n) {
                        k7 += row * row.transpose() * self.k[first + j];
                    }
                }
                Some(beams) => {
                    // the series flexibility of links and beam, padded to 4×4
                    let mut s = Matrix4::<f64>::identity();
                    for i in 0..n {
                        let w = beams[arm].compliance * beam_rows[i];
                        for j in 0..n {
                            s[(i, j)] = beam_rows[j].dot(&w);
                        }
                        s[(i, i)] += 1.0 / self.k[first + i];
                    }
                    let s = (s + s.transpose()) * 0.5;
                    let chol = s
                        .cholesky()
                        .ok_or(StiffnessError::Singular { rcond: 0.0 })?;
                    let keff = chol.inverse();
                    for i in 0..n {
                        for j in 0..n {
                            k7 += rows[i] * rows[j].transpose() * keff[(i, j)];
                        }
                    }
                }
            }
            block.p = k7.fixed_view::<6, 6>(0, 0).into_owned();
            block.b = k7.fixed_view::<6, 1>(0, 6).into_owned();
            block.c = k7[(6, 6)];
        }
        Ok(out)
    }

    /// The 9×9 stiffness in the coordinates `(δx, δy, δz, δθx, δθy, δθz,
    /// δq1, δq2, δq3)` at a closed configuration (N/m, N/rad, N·m/rad;
    /// rotations about the TCP, in the base frame), the drives included.
    /// With rigid drives the arm angles are held: their rows and columns
    /// are those of the identity and take no part.
    ///
    /// ```
    /// use axisym::analysis::Configuration;
    /// use axisym::{PerArm, StiffnessModel};
    /// let m = axisym::presets::get("tau-triangular").unwrap();
    /// let model = StiffnessModel {
    ///     link_ea: Some(PerArm::All(2.0e7)), drive: Some(PerArm::All(1.0e5)), ..Default::default()
    /// };
    /// let s = axisym::stiffness::Stiffness::with_model(&m, &model).unwrap();
    /// let k9 = s.joint_matrix(&m, &Configuration::from(m.home())).unwrap();
    /// assert!((k9 - k9.transpose()).amax() < 1e-9 * k9.amax());
    /// ```
    ///
    /// # Errors
    ///
    /// [`StiffnessError::Configuration`] for a configuration not finite,
    /// [`StiffnessError::OtherManipulator`].
    pub fn joint_matrix(
        &self,
        m: &Manipulator,
        conf: &Configuration,
    ) -> Result<SMatrix<f64, 9, 9>, StiffnessError> {
        let blocks = self.blocks(m, conf)?;
        let mut k9 = SMatrix::<f64, 9, 9>::zeros();
        for (arm, block) in blocks.iter().enumerate() {
            let mut view = k9.fixed_view_mut::<6, 6>(0, 0);
            view += block.p;
            match self.drive {
                Some(kd) => {
                    k9.fixed_view_mut::<6, 1>(0, 6 + arm).copy_from(&block.b);
                    k9.fixed_view_mut::<1, 6>(6 + arm, 0)
                        .copy_from(&block.b.transpose());
                    k9[(6 + arm, 6 + arm)] = block.c + kd[arm];
                }
                None => k9[(6 + arm, 6 + arm)] = 1.0,
            }
        }
        Ok(k9)
    }

    /// The condensed 6×6 Cartesian stiffness at a closed configuration (not
    /// yet checked for singularity).
    pub(crate) fn condensed(
        &self,
        m: &Manipulator,
        conf: &Configuration,
    ) -> Result<Matrix6<f64>, StiffnessError> {
        let blocks = self.blocks(m, conf)?;
        let mut k = Matrix6::zeros();
        for (arm, block) in blocks.iter().enumerate() {
            k += block.p;
            if let Some(kd) = self.drive {
                k -= block.b * block.b.transpose() / (block.c + kd[arm]);
            }
        }
        Ok((k + k.transpose()) * 0.5)
    }
}
