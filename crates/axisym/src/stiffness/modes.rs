//! The natural frequencies and mode shapes of the elastic structure about a
//! pose: the generalized eigenproblem `K u = ω² M u` in the 9 coordinates.
//!
//! `M` is the mass matrix of the [`MassModel`] in the coordinates of
//! [`Stiffness::joint_matrix`] (`½ u̇ᵀ M u̇` the kinetic energy of small
//! vibrations about the pose):
//!
//! * each **link** a uniform rod between `U` and `P`,
//!   `T = m/6 (|U̇|² + U̇·Ṗ + |Ṗ|²)` (the rod's exact kinetic energy, the
//!   dynamics' model), with `U̇ = ∂U/∂q_k q̇_k` (the link's upper end moves
//!   with the rigid arm; an elastic arm's beam is massless) and
//!   `Ṗ = ṫ + ω × r`;
//! * each **arm** its inertia `J_k` on `q_k`;
//! * the **platform** its mass at its centre of mass `c`,
//!   `½ m |ṫ + ω × R c|²`, and `½ I_z ω_z²` (the model has no tilt
//!   inertia), the **payload** a point mass at the TCP.
//!
//! Coordinates without mass (the tilt of a platform with no tilt inertia,
//! the arms with rigid drives) follow the others quasi-statically: with
//! `K = L Lᵀ` (Cholesky, the scaled coordinates), the eigenvalues `μ` of
//! `L⁻¹ M L⁻ᵀ` are `1/ω²`, and a massless direction has `μ = 0` (an
//! infinite frequency, left out). A mode `u = L⁻ᵀ y / √μ` is
//! mass-normalised, `uᵀ M u = 1`.

use super::cartesian::cartesian;
use super::error::StiffnessError;
use super::model::Stiffness;
use crate::analysis::Configuration;
use crate::construction::build::check_mass;
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::mass::MassModel;
use nalgebra::{SMatrix, SVector, SymmetricEigen, Vector3};

type M9 = SMatrix<f64, 9, 9>;
type J39 = SMatrix<f64, 3, 9>;

/// Eigenvalues `μ` under this fraction of the largest are massless
/// directions (their frequency is infinite).
pub const MASSLESS: f64 = 1e-12;

/// The vibration modes at one pose, lowest frequency first.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Modes {
    count: usize,
    frequencies: [f64; 9],
    shapes: [[f64; 9]; 9],
}

impl Modes {
    /// The natural frequencies (Hz), lowest first: one per coordinate
    /// that carries mass.
    pub fn frequencies(&self) -> &[f64] {
        &self.frequencies[..self.count]
    }

    /// The lowest natural frequency (Hz); `None` when nothing has mass.
    pub fn lowest(&self) -> Option<f64> {
        self.frequencies().first().copied()
    }

    /// Mode `i`'s shape in `(x, y, z, rx, ry, rz, q1, q2, q3)` (m, rad),
    /// mass-normalised (`uᵀ M u = 1` kg·m²… in these units), its largest
    /// scaled component positive.
    pub fn shape(&self, i: usize) -> Option<[f64; 9]> {
        (i < self.count).then(|| self.shapes[i])
    }
}

/// A platform point's velocity map, `ṗ = ṫ + ω × r`.
fn platform_point(r: Vector3<f64>) -> J39 {
    let mut j = J39::zeros();
    for i in 0..3 {
        j[(i, i)] = 1.0;
    }
    // ω × r = −r × ω: the skew of −r
    j[(0, 4)] = r.z;
    j[(0, 5)] = -r.y;
    j[(1, 3)] = -r.z;
    j[(1, 5)] = r.x;
    j[(2, 3)] = r.y;
    j[(2, 4)] = -r.x;
    j
}

impl Stiffness {
    /// The mass matrix at a closed configuration, in the coordinates of
    /// [`Stiffness::joint_matrix`] (see the module docs). With rigid
    /// drives the arm angles carry no mass.
    ///
    /// # Errors
    ///
    /// [`StiffnessError::InvalidMass`] naming the field,
    /// [`StiffnessError::Configuration`] for a configuration not finite.
    pub fn mass_matrix(
        &self,
        m: &Manipulator,
        conf: &Configuration,
        mass: &MassModel,
    ) -> Result<SMatrix<f64, 9, 9>, StiffnessError> {
        self.check(m)?;
        let count = self.k.len();
        check_mass(mass, count).map_err(StiffnessError::InvalidMass)?;
        conf.check().map_err(StiffnessError::Configuration)?;
        let tcp = Vector3::from(conf.tcp);
        let mut mm = M9::zeros();
        let mut index = 0;
        for (arm, a) in m.arms().iter().enumerate() {
            for link in &a.links {
                let rod = mass.link_mass_of(index, count);
                index += 1;
                let u = link.upper_joint(conf.q[arm]);
                let p = Vector3::from(link.platform_joint(conf.tcp, conf.phi));
                let jp = platform_point(p - tcp);
                let mut ju = J39::zeros();
                if self.drive.is_some() {
                    ju[(0, 6 + arm)] = -u[1];
                    ju[(1, 6 + arm)] = u[0];
                }
                let cross = ju.transpose() * jp;
                mm += (ju.transpose() * ju + jp.transpose() * jp) * (rod / 3.0)
                    + (cross + cross.transpose()) * (rod / 6.0);
            }
            if self.drive.is_some() {
                mm[(6 + arm, 6 + arm)] += mass.arm_inertia[arm];
            }
        }
        let (s, c) = conf.phi.sin_cos();
        let [cx, cy, cz] = mass.platform_com;
        let jc = platform_point(Vector3::new(c * cx - s * cy, s * cx + c * cy, cz));
        mm += jc.transpose() * jc * mass.platform_mass;
        let jt = platform_point(Vector3::zeros());
        mm += jt.transpose() * jt * mass.payload;
        mm[(5, 5)] += mass.platform_inertia_z;
        Ok((mm + mm.transpose()) * 0.5)
    }

    /// The natural frequencies and mode shapes at a closed configuration
    /// with a mass model.
    ///
    /// ```
    /// use axisym::analysis::Configuration;
    /// use axisym::{MassModel, PerArm, StiffnessModel};
    /// let m = axisym::presets::get("tau-triangular").unwrap();
    /// let model = StiffnessModel {
    ///     link_ea: Some(PerArm::All(2.0e7)), drive: Some(PerArm::All(2.0e5)), ..Default::default()
    /// };
    /// let s = axisym::stiffness::Stiffness::with_model(&m, &model)?;
    /// let mass = MassModel { arm_inertia: [0.05; 3], platform_mass: 2.0, ..Default::default() };
    /// let modes = s.modes(&m, &Configuration::from(m.home()), &mass)?;
    /// assert_eq!(modes.frequencies().len(), 6); // 3 translations + 3 arms
    /// assert!(modes.lowest().unwrap() > 1.0); // Hz
    /// # Ok::<(), axisym::stiffness::StiffnessError>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`StiffnessError::Singular`] where the structure has no finite
    /// stiffness, and those of [`Stiffness::mass_matrix`].
    pub fn modes(
        &self,
        m: &Manipulator,
        conf: &Configuration,
        mass: &MassModel,
    ) -> Result<Modes, StiffnessError> {
        let mm = self.mass_matrix(m, conf, mass)?;
        // the platform must be stiff first (the same check as `at`)
        cartesian(self.condensed(m, conf)?, m.scale())?;
        let k = self.joint_matrix(m, conf)?;
        // scaled coordinates (rotations and arm angles times the scale):
        // u = S ũ, K̃ = S K S, M̃ = S M S
        let sc = SVector::<f64, 9>::from_fn(|i, _| if i < 3 { 1.0 } else { 1.0 / m.scale() });
        let kt = M9::from_fn(|i, j| k[(i, j)] * sc[i] * sc[j]);
        let mt = M9::from_fn(|i, j| mm[(i, j)] * sc[i] * sc[j]);
        let chol = kt
            .cholesky()
            .ok_or(StiffnessError::Singular { rcond: 0.0 })?;
        let l = chol.l();
        let x = l
            .solve_lower_triangular(&mt)
            .ok_or(StiffnessError::Singular { rcond: 0.0 })?;
        let a = l
            .solve_lower_triangular(&x.transpose())
            .ok_or(StiffnessError::Singular { rcond: 0.0 })?;
        let a = (a + a.transpose()) * 0.5;
        let eigen = SymmetricEigen::new(a);
        let mut order = [0usize, 1, 2, 3, 4, 5, 6, 7, 8];
        order.sort_by(|i, j| eigen.eigenvalues[*j].total_cmp(&eigen.eigenvalues[*i]));
        let largest = eigen.eigenvalues[order[0]];
        let mut modes = Modes {
            count: 0,
            frequencies: [0.0; 9],
            shapes: [[0.0; 9]; 9],
        };
        if !(largest > 0.0) {
            return Ok(modes);
        }
        for &i in &order {
            let mu = eigen.eigenvalues[i];
            if !(mu > MASSLESS * largest) {
                break;
            }
            let y = eigen.eigenvectors.column(i).into_owned();
            let ut = l
                .tr_solve_lower_triangular(&y)
                .ok_or(StiffnessError::Singular { rcond: 0.0 })?
                / mu.sqrt();
            let big = (0..9)
                .max_by(|a, b| ut[*a].abs().total_cmp(&ut[*b].abs()))
                .unwrap_or(0);
            let sign = if ut[big] < 0.0 { -1.0 } else { 1.0 };
            modes.frequencies[modes.count] = 1.0 / (core::f64::consts::TAU * mu.sqrt());
            modes.shapes[modes.count] = [0, 1, 2, 3, 4, 5, 6, 7, 8].map(|r| sign * ut[r] * sc[r]);
            modes.count += 1;
        }
        Ok(modes)
    }
}
