//! The inverse dynamics: `τ = M(q) q̈ + c(q, q̇) + g(q)` by d'Alembert's
//! principle over the mass model's points, with the exact velocity and
//! acceleration maps of [`super::kinematics`].

use super::error::DynamicsError;
use super::kinematics::{platform_motion, PlatformMotion};
use super::model::Dynamics;
use crate::analysis::Configuration;
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use nalgebra::{Matrix3, Vector3, Vector4};

/// The terms of the equation of motion at a configuration and joint
/// velocity: `τ = M q̈ + coriolis + gravity` (N·m, readings' sense).
///
/// ```
/// use axisym::analysis::Configuration;
/// use axisym::dynamics::Dynamics;
/// let m = axisym::presets::get("tau-quadrilateral").unwrap();
/// let mass = axisym::MassModel {
///     arm_inertia: [0.1; 3], link_mass: vec![0.3], platform_mass: 1.5,
///     ..Default::default()
/// };
/// let d = Dynamics::with_mass(&m, &mass).unwrap();
/// let c = Configuration::from(m.home());
/// let (qd, qdd) = ([0.5, -0.4, 0.3], [2.0, 1.0, -3.0]);
/// let t = d.terms(&m, &c, qd).unwrap();
/// let tau = d.inverse(&m, &c, qd, qdd).unwrap();
/// let sum = t.mass_matrix * nalgebra::Vector3::from(qdd)
///     + nalgebra::Vector3::from(t.coriolis) + nalgebra::Vector3::from(t.gravity);
/// for k in 0..3 { assert!((sum[k] - tau[k]).abs() < 1e-12 * (1.0 + tau[k].abs())); }
/// // M is symmetric positive definite
/// assert!((t.mass_matrix - t.mass_matrix.transpose()).amax() < 1e-12);
/// assert!(t.mass_matrix.cholesky().is_some());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Terms {
    /// `M(q)` (kg·m²): `T = ½ q̇ᵀ M q̇`, symmetric, positive definite when
    /// every arm has inertia or the links and platform carry mass.
    pub mass_matrix: Matrix3<f64>,
    /// `c(q, q̇)` (N·m): the Coriolis and centrifugal torques, quadratic in
    /// `q̇`.
    pub coriolis: [f64; 3],
    /// `g(q) = ∂V/∂q` (N·m): the torques that hold the robot at rest
    /// against gravity.
    pub gravity: [f64; 3],
}

/// The generalised accelerations of one d'Alembert pass: joint and
/// platform velocities (for the centripetal terms), accelerations, gravity.
struct Pass {
    qd: [f64; 3],
    qdd: [f64; 3],
    xd: Vector4<f64>,
    xdd: Vector4<f64>,
    gravity: f64,
}

impl Dynamics {
    /// The drive torques `τ` (N·m, on each arm about +z, readings' sense)
    /// that give the joint accelerations `qdd` (rad/s²) at joint velocities
    /// `qd` (rad/s) at a closed configuration `c`.
    ///
    /// ```
    /// use axisym::analysis::Configuration;
    /// use axisym::dynamics::Dynamics;
    /// let m = axisym::presets::get("symmetric-quadrilateral").unwrap();
    /// // arm inertias alone: τ = J q̈
    /// let mass = axisym::MassModel { arm_inertia: [0.25, 0.5, 0.75], ..Default::default() };
    /// let d = Dynamics::with_mass(&m, &mass).unwrap();
    /// let tau = d.inverse(&m, &Configuration::from(m.home()), [1.0; 3], [1.0, 2.0, 3.0]).unwrap();
    /// assert_eq!(tau, [0.25, 1.0, 2.25]);
    /// ```
    ///
    /// # Errors
    ///
    /// [`DynamicsError::NonFinite`] for a non-finite `qd` or `qdd`,
    /// [`DynamicsError::Configuration`] for a non-finite configuration or at
    /// a direct singularity, [`DynamicsError::OtherManipulator`] for a
    /// manipulator other than the one the dynamics were built for.
    pub fn inverse(
        &self,
        m: &Manipulator,
        c: &Configuration,
        qd: [f64; 3],
        qdd: [f64; 3],
    ) -> Result<[f64; 3], DynamicsError> {
        self.check(m)?;
        if !qdd.iter().all(|v| v.is_finite()) {
            return Err(DynamicsError::NonFinite {
                what: "acceleration",
            });
        }
        let motion = platform_motion(m, c, qd)?;
        let xdd = motion.velocity_map * Vector3::from(qdd) + motion.bias;
        let pass = Pass {
            qd,
            qdd,
            xd: motion.velocity,
            xdd,
            gravity: self.mass.gravity,
        };
        Ok(self.generalised_force(m, c, &motion, &pass))
    }

    /// `M(q)`, the Coriolis/centrifugal torques and the gravity torques at
    /// a closed configuration with joint velocities `qd` (see [`Terms`]).
    ///
    /// # Errors
    ///
    /// As [`Dynamics::inverse`].
    pub fn terms(
        &self,
        m: &Manipulator,
        c: &Configuration,
        qd: [f64; 3],
    ) -> Result<Terms, DynamicsError> {
        self.check(m)?;
        let motion = platform_motion(m, c, qd)?;
        let zero = Vector4::zeros();
        let mut mass_matrix = Matrix3::zeros();
        for j in 0..3 {
            let mut qdd = [0.0; 3];
            qdd[j] = 1.0;
            let pass = Pass {
                qd: [0.0; 3],
                qdd,
                xd: zero,
                xdd: motion.velocity_map.column(j).into_owned(),
                gravity: 0.0,
            };
            let column = self.generalised_force(m, c, &motion, &pass);
            mass_matrix.set_column(j, &Vector3::from(column));
        }
        let coriolis = self.generalised_force(
            m,
            c,
            &motion,
            &Pass {
                qd,
                qdd: [0.0; 3],
                xd: motion.velocity,
                xdd: motion.bias,
                gravity: 0.0,
            },
        );
        let gravity = self.generalised_force(
            m,
            c,
            &motion,
            &Pass {
                qd: [0.0; 3],
                qdd: [0.0; 3],
                xd: zero,
                xdd: zero,
                gravity: self.mass.gravity,
            },
        );
        // symmetric by construction up to rounding: make it exactly so
        let mass_matrix = (mass_matrix + mass_matrix.transpose()) * 0.5;
        Ok(Terms {
            mass_matrix,
            coriolis,
            gravity,
        })
    }

    /// The generalised force of the inertia and gravity forces of every
    /// point of the model for one [`Pass`]: `Σ J_pᵀ m_p (a_p + g e_z)` plus
    /// the arms' `J_k q̈_k` and the platform's `I_z φ̈ ∂φ/∂q`, with each rod
    /// as its equivalent points (`m/6` at either end, `2m/3` at the middle).
    fn generalised_force(
        &self,
        m: &Manipulator,
        c: &Configuration,
        motion: &PlatformMotion,
        pass: &Pass,
    ) -> [f64; 3] {
        let Pass {
            qd,
            qdd,
            xd,
            xdd,
            gravity,
        } = pass;
        let (s, co) = c.phi.sin_cos();
        let arms = c.q.map(f64::sin_cos);
        let (phid, phidd) = (xd[3], xdd[3]);
        // acceleration of the platform point with offset r = R(φ) Mp (xy):
        // ẗ + φ̈ (−r_y, r_x) − φ̇² (r_x, r_y), plus gravity's +g on z
        let platform_point = |rx: f64, ry: f64| {
            [
                xdd[0] - phidd * ry - phid * phid * rx,
                xdd[1] + phidd * rx - phid * phid * ry,
                xdd[2] + gravity,
            ]
        };
        let mut tau = [0.0; 3];
        // the platform's generalised force (x, y, z, φ), mapped by Gᵀ at the end
        let mut w = Vector4::zeros();
        let on_platform = |w: &mut Vector4<f64>, f: [f64; 3], rx: f64, ry: f64| {
            w[0] += f[0];
            w[1] += f[1];
            w[2] += f[2];
            w[3] += -ry * f[0] + rx * f[1];
        };
        for (link, mass) in m.links.iter().zip(&self.link_mass) {
            if *mass == 0.0 {
                continue;
            }
            let i = link.arm;
            let (sq, cq) = arms[i];
            let cp = cq * link.cos_theta - sq * link.sin_theta;
            let sp = sq * link.cos_theta + cq * link.sin_theta;
            // U = (a cos ψ, a sin ψ, h); ∂U/∂q = (−a sin ψ, a cos ψ, 0)
            let (ux, uy) = (link.a * cp, link.a * sp);
            let a_u = [
                -uy * qdd[i] - qd[i] * qd[i] * ux,
                ux * qdd[i] - qd[i] * qd[i] * uy,
                *gravity,
            ];
            let [mx, my, _] = link.m;
            let rx = co * mx - s * my;
            let ry = s * mx + co * my;
            let a_p = platform_point(rx, ry);
            let (third, sixth) = (mass / 3.0, mass / 6.0);
            let f_u = [0, 1, 2].map(|k| third * a_u[k] + sixth * a_p[k]);
            let f_p = [0, 1, 2].map(|k| third * a_p[k] + sixth * a_u[k]);
            tau[i] += -uy * f_u[0] + ux * f_u[1];
            on_platform(&mut w, f_p, rx, ry);
        }
        let mass = &self.mass;
        if mass.platform_mass != 0.0 {
            let [mx, my, _] = mass.platform_com;
            let rx = co * mx - s * my;
            let ry = s * mx + co * my;
            let f = platform_point(rx, ry).map(|v| mass.platform_mass * v);
            on_platform(&mut w, f, rx, ry);
        }
        if mass.payload != 0.0 {
            let f = platform_point(0.0, 0.0).map(|v| mass.payload * v);
            on_platform(&mut w, f, 0.0, 0.0);
        }
        w[3] += mass.platform_inertia_z * phidd;
        let mapped = motion.velocity_map.transpose() * w;
        for k in 0..3 {
            tau[k] += mapped[k] + mass.arm_inertia[k] * qdd[k];
        }
        tau
    }
}
