//! The forces the links carry: each rod's transverse load from its own
//! motion, its tension from the platform's Newton–Euler equations.

use super::error::DynamicsError;
use super::kinematics::platform_motion;
use super::model::Dynamics;
use crate::analysis::{AnalysisError, Configuration};
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::singularity::Singularity;
use nalgebra::{Matrix6, Vector6};

/// How many links [`Dynamics::link_forces`] resolves: six rods with ball
/// joints carry a level platform with exactly six unknown tensions.
pub const RESOLVED_LINKS: usize = 6;

/// The forces in the links at one instant (N, fixed frame F), in the
/// manipulator's link order (arm by arm, the file's order).
///
/// ```
/// use axisym::analysis::Configuration;
/// use axisym::dynamics::Dynamics;
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let mass = axisym::MassModel { platform_mass: 2.0, ..Default::default() };
/// let d = Dynamics::with_mass(&m, &mass).unwrap();
/// let f = d.link_forces(&m, &Configuration::from(m.home()), [0.0; 3], [0.0; 3]).unwrap();
/// // at rest the links hold the platform's weight
/// let lift: f64 = f.on_platform.iter().map(|v| v[2]).sum();
/// assert!((lift - 2.0 * 9.81).abs() < 1e-9);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkForces {
    /// The force each link exerts on the platform at its joint `P`.
    pub on_platform: [[f64; 3]; RESOLVED_LINKS],
    /// The force each link exerts on its arm at its joint `U`.
    pub on_arm: [[f64; 3]; RESOLVED_LINKS],
    /// Each link's tension (N): the force along it pulling its ends
    /// together at `P` (negative: compression). Massless links carry only
    /// this.
    pub tension: [f64; RESOLVED_LINKS],
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

impl Dynamics {
    /// The forces in the links for joint velocities `qd` and accelerations
    /// `qdd` at a closed configuration `c` (see [`LinkForces`]).
    ///
    /// Each rod (points `m/6` at `U` and `P`, `2m/3` at the middle) with a
    /// ball at either end: its moment about `U` gives the part of the force
    /// at `P` across the rod, `f⊥ = −(w_P + w_M/2)⊥` with `w = m_i (a_i +
    /// g e_z)`; the platform's three force and three moment equations (about
    /// the TCP; its products of inertia are taken as zero) give the six
    /// tensions. The force on the arm at `U` is `−(f_P + w_U + w_P + w_M)`
    /// with `f_P` the force on the platform, so the drive torques are again
    /// `τ_k = J_k q̈_k − Σ e_z·(U × force on the arm)` — the Newton–Euler
    /// counterpart of [`Dynamics::inverse`], which the tests compare.
    ///
    /// # Errors
    ///
    /// As [`Dynamics::inverse`]; [`DynamicsError::LinkCount`] for a
    /// manipulator with more than [`RESOLVED_LINKS`] links (its tensions
    /// are not determined); [`DynamicsError::Configuration`] with
    /// [`Singularity::Direct`] where the six links' lines do not hold the
    /// platform (the 6×6 system is singular).
    pub fn link_forces(
        &self,
        m: &Manipulator,
        c: &Configuration,
        qd: [f64; 3],
        qdd: [f64; 3],
    ) -> Result<LinkForces, DynamicsError> {
        self.check(m)?;
        if m.links.len() != RESOLVED_LINKS {
            return Err(DynamicsError::LinkCount {
                links: m.links.len(),
            });
        }
        if !qdd.iter().all(|v| v.is_finite()) {
            return Err(DynamicsError::NonFinite {
                what: "acceleration",
            });
        }
        let motion = platform_motion(m, c, qd)?;
        let xd = motion.velocity;
        let xdd = motion.acceleration(qdd);
        let g = self.mass.gravity;
        let (s, co) = c.phi.sin_cos();
        // ã of a platform point with offset r = R(φ) o (xy)
        let platform_point = |rx: f64, ry: f64| {
            [
                xdd[0] - xdd[3] * ry - xd[3] * xd[3] * rx,
                xdd[1] + xdd[3] * rx - xd[3] * xd[3] * ry,
                xdd[2] + g,
            ]
        };
        let mut system = Matrix6::zeros();
        let mut rhs = Vector6::zeros();
        let mut across = [[0.0; 3]; RESOLVED_LINKS];
        let mut loads = [[0.0; 3]; RESOLVED_LINKS];
        let mut axes = [[0.0; 3]; RESOLVED_LINKS];
        for (k, (link, mass)) in m.links.iter().zip(&self.link_mass).enumerate() {
            let i = link.arm;
            let (sp, cp) = (c.q[i] + link.theta).sin_cos();
            let (ux, uy) = (link.a * cp, link.a * sp);
            let a_u = [
                -uy * qdd[i] - qd[i] * qd[i] * ux,
                ux * qdd[i] - qd[i] * qd[i] * uy,
                g,
            ];
            let [mx, my, mz] = link.m;
            let rx = co * mx - s * my;
            let ry = s * mx + co * my;
            let a_p = platform_point(rx, ry);
            let d = [c.tcp[0] + rx - ux, c.tcp[1] + ry - uy, c.tcp[2] + link.dz];
            let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            let e = d.map(|v| v / l);
            // w_U, w_P, w_M of the three points; the transverse force at P
            let w_u = a_u.map(|v| mass / 6.0 * v);
            let w_p = a_p.map(|v| mass / 6.0 * v);
            let w_m: [f64; 3] =
                core::array::from_fn(|j| 2.0 * mass / 3.0 * (a_u[j] + a_p[j]) / 2.0);
            let half: [f64; 3] = core::array::from_fn(|j| w_p[j] + w_m[j] / 2.0);
            let along = half[0] * e[0] + half[1] * e[1] + half[2] * e[2];
            across[k] = core::array::from_fn(|j| -(half[j] - along * e[j]));
            loads[k] = core::array::from_fn(|j| w_u[j] + w_p[j] + w_m[j]);
            axes[k] = e;
            // f_k = −t_k e_k + f⊥_k; the platform's lever arm from the TCP
            let r = [rx, ry, mz];
            let moment = cross(r, e);
            for j in 0..3 {
                system[(j, k)] = e[j];
                system[(3 + j, k)] = moment[j];
            }
            let m_across = cross(r, across[k]);
            for j in 0..3 {
                rhs[j] += across[k][j];
                rhs[3 + j] += m_across[j];
            }
        }
        // what the links must supply: the platform's and payload's ã, the
        // moment about the TCP of the platform's, and its yaw inertia
        let p = &self.mass;
        let [cx, cy, cz] = p.platform_com;
        let (rcx, rcy) = (co * cx - s * cy, s * cx + co * cy);
        let f_c = platform_point(rcx, rcy).map(|v| p.platform_mass * v);
        let f_t = platform_point(0.0, 0.0).map(|v| p.payload * v);
        let m_c = cross([rcx, rcy, cz], f_c);
        for j in 0..3 {
            rhs[j] -= f_c[j] + f_t[j];
            rhs[3 + j] -= m_c[j];
        }
        rhs[5] -= p.platform_inertia_z * xdd[3];
        let lu = system.lu();
        let singular = || {
            DynamicsError::Configuration(AnalysisError::Singular(Singularity::Direct { det: 0.0 }))
        };
        let t = lu.solve(&rhs).ok_or_else(singular)?;
        if !t.iter().all(|v| v.is_finite()) {
            return Err(singular());
        }
        let mut forces = LinkForces {
            on_platform: [[0.0; 3]; RESOLVED_LINKS],
            on_arm: [[0.0; 3]; RESOLVED_LINKS],
            tension: [0.0; RESOLVED_LINKS],
        };
        for k in 0..RESOLVED_LINKS {
            let f: [f64; 3] = core::array::from_fn(|j| -t[k] * axes[k][j] + across[k][j]);
            forces.on_platform[k] = f;
            forces.on_arm[k] = core::array::from_fn(|j| -(f[j] + loads[k][j]));
            forces.tension[k] = t[k];
        }
        Ok(forces)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::mass::MassModel;
    use alloc::vec;

    /// The Newton–Euler torques from the link forces are the virtual-work
    /// torques of `inverse`.
    #[test]
    fn newton_euler_torques_are_the_inverse_dynamics() {
        let mass = MassModel {
            arm_inertia: [0.08, 0.05, 0.06],
            link_mass: vec![0.4, 0.35, 0.3, 0.45, 0.25, 0.5],
            platform_mass: 1.7,
            platform_com: [0.03, -0.02, 0.05],
            platform_inertia_z: 0.02,
            payload: 0.8,
            ..Default::default()
        };
        for name in crate::presets::names() {
            let m = crate::presets::get(name).unwrap();
            let d = Dynamics::with_mass(&m, &mass).unwrap();
            let h = m.home();
            let tcp = [h.tcp[0] + 0.03, h.tcp[1] - 0.02, h.tcp[2] + 0.01];
            let c = Configuration::new(tcp, crate::ik::solve(&m, tcp).unwrap());
            let (qd, qdd) = ([0.7, -0.4, 0.5], [3.0, -2.0, 1.5]);
            let tau = d.inverse(&m, &c, qd, qdd).unwrap();
            let f = d.link_forces(&m, &c, qd, qdd).unwrap();
            let mut newton_euler = [0.0; 3];
            for (k, link) in m.links.iter().enumerate() {
                let (sp, cp) = (c.q[link.arm] + link.theta).sin_cos();
                let u = [link.a * cp, link.a * sp, 0.0];
                newton_euler[link.arm] -= cross(u, f.on_arm[k])[2];
            }
            for k in 0..3 {
                newton_euler[k] += mass.arm_inertia[k] * qdd[k];
                assert!(
                    (newton_euler[k] - tau[k]).abs() < 1e-9 * (1.0 + tau[k].abs()),
                    "{name}: {newton_euler:?} vs {tau:?}"
                );
            }
        }
    }
}
