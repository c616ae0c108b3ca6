//! The mechanical energy of the mass model: the independent check of the
//! inverse dynamics (`Σ τ_k q̇_k = d/dt (T + V)`).

use super::error::DynamicsError;
use super::kinematics::platform_motion;
use super::model::Dynamics;
use crate::analysis::Configuration;
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;

impl Dynamics {
    /// The kinetic energy `T` and the potential energy `V` (J) at a closed
    /// configuration with joint velocities `qd`, summed body by body from
    /// the model's definition (not from [`Dynamics::terms`]): the arms'
    /// `½ J q̇²`, each rod's `m/6 (|v_a|² + v_a·v_b + |v_b|²)` and
    /// `m g (z_a + z_b)/2`, the platform's `½ m |v_c|² + ½ I_z φ̇²` and
    /// `m g z_c`, the payload's `½ m |v|²` and `m g z`. `V` is 0 where
    /// every point is at z = 0 of the fixed frame.
    ///
    /// ```
    /// use axisym::analysis::Configuration;
    /// let m = axisym::presets::get("tau-triangular").unwrap();
    /// let mass = axisym::MassModel { payload: 2.0, ..Default::default() };
    /// let d = axisym::dynamics::Dynamics::with_mass(&m, &mass).unwrap();
    /// let c = Configuration::from(m.home());
    /// let (t, v) = d.energy(&m, &c, [0.0; 3]).unwrap();
    /// assert_eq!(t, 0.0);
    /// assert!((v - 2.0 * 9.81 * c.tcp[2]).abs() < 1e-12);
    /// ```
    ///
    /// # Errors
    ///
    /// As [`Dynamics::inverse`].
    pub fn energy(
        &self,
        m: &Manipulator,
        c: &Configuration,
        qd: [f64; 3],
    ) -> Result<(f64, f64), DynamicsError> {
        self.check(m)?;
        let motion = platform_motion(m, c, qd)?;
        let xd = motion.velocity;
        let (s, co) = c.phi.sin_cos();
        let g = self.mass.gravity;
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        // velocity of the platform point with offset r = R(φ) Mp (xy)
        let platform_point = |rx: f64, ry: f64| [xd[0] - xd[3] * ry, xd[1] + xd[3] * rx, xd[2]];
        let mut kinetic = 0.0;
        let mut potential = 0.0;
        for (j, w) in self.mass.arm_inertia.iter().zip(qd) {
            kinetic += 0.5 * j * w * w;
        }
        for (link, mass) in m.links.iter().zip(&self.link_mass) {
            let psi = c.q[link.arm] + link.theta;
            let (sp, cp) = psi.sin_cos();
            let w = qd[link.arm];
            let v_a = [-link.a * sp * w, link.a * cp * w, 0.0];
            let [mx, my, mz] = link.m;
            let rx = co * mx - s * my;
            let ry = s * mx + co * my;
            let v_b = platform_point(rx, ry);
            kinetic += mass / 6.0 * (dot(v_a, v_a) + dot(v_a, v_b) + dot(v_b, v_b));
            let z_a = mz - link.dz; // h
            let z_b = c.tcp[2] + mz;
            potential += mass * g * (z_a + z_b) / 2.0;
        }
        let p = &self.mass;
        let [cx, cy, cz] = p.platform_com;
        let v_c = platform_point(co * cx - s * cy, s * cx + co * cy);
        kinetic +=
            0.5 * p.platform_mass * dot(v_c, v_c) + 0.5 * p.platform_inertia_z * xd[3] * xd[3];
        potential += p.platform_mass * g * (c.tcp[2] + cz);
        let v_t = platform_point(0.0, 0.0);
        kinetic += 0.5 * p.payload * dot(v_t, v_t);
        potential += p.payload * g * c.tcp[2];
        Ok((kinetic, potential))
    }
}
