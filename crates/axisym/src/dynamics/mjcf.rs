//! The MuJoCo model (MJCF) of a manipulator with its mass model, assembled
//! at home: for simulators, and the independent check of the dynamics.
//!
//! * one body per upper arm on a hinge about z at the origin (joint `q1`,
//!   `q2`, `q3`, in the readings' sense: `ref` is home's reading, so MuJoCo's
//!   `qpos` of the hinge is the reading), with the arm's inertia about the
//!   axis and a motor actuator (`drive1`…, its `ctrlrange` the `[drives]`
//!   torque when given);
//! * one body per link, child of its arm, on a ball joint at `U`: the
//!   slender rod as a rigid body, mass `m` at the middle, inertia `m l²/12`
//!   about the axes across it (what `m/6 (|v_a|² + v_a·v_b + |v_b|²)` is);
//! * the platform on a free joint, its frame at the TCP turned by home's
//!   yaw: mass `platform_mass` at `platform_com`, `platform_inertia_z`
//!   about the vertical, and the payload as a rigidly attached child body at
//!   the TCP;
//! * each link's far end tied to the platform at `P` by an
//!   `<equality><connect>`: the closed chains.
//!
//! MuJoCo refuses a moving body without mass or inertia, so every such
//! value below [`MJCF_EPSILON`] is raised to it (as is a rod's inertia about
//! its own axis, which the model does not have): a change of the torques of
//! that order.

use super::model::Dynamics;
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use alloc::format;
use alloc::string::String;
use core::fmt::Write as _;

/// The smallest mass (kg) and moment of inertia (kg·m²) of a moving body
/// in the exported model.
pub const MJCF_EPSILON: f64 = 1e-9;

fn at_least(v: f64) -> f64 {
    v.max(MJCF_EPSILON)
}

fn v3(v: [f64; 3]) -> String {
    format!("{:?} {:?} {:?}", v[0], v[1], v[2])
}

impl Dynamics {
    /// The MJCF (MuJoCo XML) of the manipulator with this mass model,
    /// assembled at home:
    ///
    /// * bodies `arm1`…`arm3` on hinges `q1`…`q3` about z (`ref` is home's
    ///   reading, so MuJoCo's `qpos` of a hinge is the reading), with the
    ///   arm's inertia; motors `drive1`…`drive3` (`ctrlrange` the `[drives]`
    ///   torque when given);
    /// * bodies `link{arm}_{link}`, children of their arm, on ball joints at
    ///   `U`: the rods as rigid bodies (mass at the middle, `m l²/12` across);
    /// * body `platform` on a free joint, its frame at the TCP turned by
    ///   home's yaw, the payload a rigidly attached child body at the TCP;
    /// * `<equality><connect>` between each link's far end and the platform
    ///   at `P`: the closed chains.
    ///
    /// Every mass or moment of inertia of a moving body below
    /// [`MJCF_EPSILON`] is raised to it (MuJoCo refuses less), including a
    /// rod's moment about its own axis.
    ///
    /// ```
    /// let m = axisym::presets::get("tau-triangular").unwrap();
    /// let mass = axisym::MassModel { link_mass: vec![0.3], platform_mass: 1.0, ..Default::default() };
    /// let d = axisym::dynamics::Dynamics::with_mass(&m, &mass).unwrap();
    /// let xml = d.mjcf(&m);
    /// assert!(xml.starts_with("<mujoco model=\"tau-triangular\">"));
    /// assert_eq!(xml.matches("<connect ").count(), 6); // one per link
    /// assert_eq!(xml.matches("<motor ").count(), 3);
    /// ```
    pub fn mjcf(&self, m: &Manipulator) -> String {
        let h = m.home();
        let mass = &self.mass;
        let (s, c) = h.phi.sin_cos();
        let mut x = String::new();
        let name: String = m
            .name()
            .chars()
            .map(|ch| {
                if ch.is_ascii_alphanumeric() || "-_.".contains(ch) {
                    ch
                } else {
                    '_'
                }
            })
            .collect();
        // `write!` into a String cannot fail
        let _ = writeln!(x, "<mujoco model=\"{name}\">");
        let _ = writeln!(
            x,
            "  <!-- exported by axisym at home: tcp {}, yaw {:?} rad, q {} (readings, rad). \
             SI units; see docs/guide/dynamics.md -->",
            v3(h.tcp),
            h.phi,
            v3(h.q)
        );
        let _ = writeln!(x, "  <compiler angle=\"radian\" autolimits=\"true\"/>");
        let _ = writeln!(
            x,
            "  <option gravity=\"0 0 {:?}\" integrator=\"implicitfast\"/>",
            -mass.gravity
        );
        let _ = writeln!(x, "  <worldbody>");
        let mut index = 0;
        for (i, arm) in m.arms().iter().enumerate() {
            let k = i + 1;
            let _ = writeln!(x, "    <body name=\"arm{k}\">");
            let _ = writeln!(
                x,
                "      <joint name=\"q{k}\" type=\"hinge\" axis=\"0 0 1\" ref=\"{:?}\"/>",
                h.q[i]
            );
            // only the moment about z acts (a hinge about z); MuJoCo wants
            // A + B ≥ C of the principal moments, so the others are equal
            let j_arm = at_least(mass.arm_inertia[i]);
            let _ = writeln!(
                x,
                "      <inertial pos=\"0 0 0\" mass=\"{:?}\" diaginertia=\"{j_arm:?} {j_arm:?} {j_arm:?}\"/>",
                MJCF_EPSILON
            );
            for (j, link) in arm.links.iter().enumerate() {
                let (sp, cp) = (h.q[i] + link.theta).sin_cos();
                let u = [link.a * cp, link.a * sp, link.h];
                let [mx, my, mz] = link.p;
                let p = [
                    h.tcp[0] + c * mx - s * my,
                    h.tcp[1] + s * mx + c * my,
                    h.tcp[2] + mz,
                ];
                let d = [p[0] - u[0], p[1] - u[1], p[2] - u[2]];
                let _ = writeln!(
                    x,
                    "      <geom type=\"capsule\" fromto=\"0 0 {:?} {}\" size=\"0.01\" contype=\"0\" conaffinity=\"0\" mass=\"0\"/>",
                    link.h,
                    v3(u)
                );
                let lm = self.link_mass[index];
                index += 1;
                // the rod's inertia about its centre: m l²/12 (I − e eᵀ),
                // and ε about its own axis e
                let l2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                let l = l2.sqrt();
                let e = d.map(|v| v / l);
                let across = lm * l2 / 12.0;
                let axial = MJCF_EPSILON;
                let inertia = |a: usize, b: usize| {
                    let delta = if a == b { 1.0 } else { 0.0 };
                    at_least(across) * (delta - e[a] * e[b]) + axial * e[a] * e[b]
                };
                let _ = writeln!(
                    x,
                    "      <body name=\"link{k}_{}\" pos=\"{}\">",
                    j + 1,
                    v3(u)
                );
                let _ = writeln!(
                    x,
                    "        <joint name=\"link{k}_{}\" type=\"ball\"/>",
                    j + 1
                );
                let _ = writeln!(
                    x,
                    "        <inertial pos=\"{}\" mass=\"{:?}\" fullinertia=\"{:?} {:?} {:?} {:?} {:?} {:?}\"/>",
                    v3(d.map(|v| v / 2.0)),
                    at_least(lm),
                    inertia(0, 0),
                    inertia(1, 1),
                    inertia(2, 2),
                    inertia(0, 1),
                    inertia(0, 2),
                    inertia(1, 2)
                );
                let _ = writeln!(
                    x,
                    "        <geom type=\"capsule\" fromto=\"0 0 0 {}\" size=\"0.006\" contype=\"0\" conaffinity=\"0\" mass=\"0\"/>",
                    v3(d)
                );
                let _ = writeln!(x, "      </body>");
            }
            let _ = writeln!(x, "    </body>");
        }
        let _ = writeln!(
            x,
            "    <body name=\"platform\" pos=\"{}\" euler=\"0 0 {:?}\">",
            v3(h.tcp),
            h.phi
        );
        let _ = writeln!(x, "      <freejoint name=\"platform\"/>");
        let iz = at_least(mass.platform_inertia_z);
        let _ = writeln!(
            x,
            "      <inertial pos=\"{}\" mass=\"{:?}\" diaginertia=\"{:?} {:?} {:?}\"/>",
            v3(mass.platform_com),
            at_least(mass.platform_mass),
            iz,
            iz,
            iz
        );
        let _ = writeln!(
            x,
            "      <geom type=\"sphere\" size=\"0.02\" contype=\"0\" conaffinity=\"0\" mass=\"0\"/>"
        );
        if mass.payload > 0.0 {
            let _ = writeln!(x, "      <body name=\"payload\">");
            let _ = writeln!(
                x,
                "        <inertial pos=\"0 0 0\" mass=\"{:?}\" diaginertia=\"{:?} {:?} {:?}\"/>",
                mass.payload, MJCF_EPSILON, MJCF_EPSILON, MJCF_EPSILON
            );
            let _ = writeln!(x, "      </body>");
        }
        let _ = writeln!(x, "    </body>");
        let _ = writeln!(x, "  </worldbody>");
        let _ = writeln!(x, "  <equality>");
        for (i, arm) in m.arms().iter().enumerate() {
            for (j, link) in arm.links.iter().enumerate() {
                let (sp, cp) = (h.q[i] + link.theta).sin_cos();
                let [mx, my, mz] = link.p;
                let d = [
                    h.tcp[0] + c * mx - s * my - link.a * cp,
                    h.tcp[1] + s * mx + c * my - link.a * sp,
                    h.tcp[2] + mz - link.h,
                ];
                let _ = writeln!(
                    x,
                    "    <connect name=\"link{}_{}\" body1=\"link{}_{}\" body2=\"platform\" anchor=\"{}\"/>",
                    i + 1,
                    j + 1,
                    i + 1,
                    j + 1,
                    v3(d)
                );
            }
        }
        let _ = writeln!(x, "  </equality>");
        let _ = writeln!(x, "  <actuator>");
        for k in 1..=3 {
            match m.spec().drives.torque {
                Some(t) => {
                    let _ = writeln!(
                        x,
                        "    <motor name=\"drive{k}\" joint=\"q{k}\" gear=\"1\" ctrlrange=\"{:?} {:?}\"/>",
                        -t[k - 1],
                        t[k - 1]
                    );
                }
                None => {
                    let _ = writeln!(
                        x,
                        "    <motor name=\"drive{k}\" joint=\"q{k}\" gear=\"1\"/>"
                    );
                }
            }
        }
        let _ = writeln!(x, "  </actuator>");
        let _ = writeln!(x, "</mujoco>");
        x
    }
}
